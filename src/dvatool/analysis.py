"""What a feature declares to take part in every command: its :class:`Analysis`.

Each feature package owns one module ``<feature>/analysis.py`` holding its analyses. An
analysis says when it applies to a config, computes its typed result from the
:class:`~dvatool.evaluation.Evaluation` of the config (``run(evaluation, **options)``,
reusing what the evaluation holds already: the design, the rings, the study), and turns that
result into everything the rest of the tool shows: the report object that prints as a table,
JSON or CSV, the files of ``--out`` and ``dvatool batch``, the named figures ``[criteria]``
judges, its warnings and its ``dvatool report`` section. :mod:`dvatool.registry` lists them,
one line per feature; the CLI, ``batch``, ``report`` and ``criteria`` iterate that list and
know no feature by name.

This module is a base layer: it imports nothing of dvatool at run time.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.criteria import Criterion
    from dvatool.evaluation import Evaluation
    from dvatool.io.blocks import Block
    from dvatool.io.files import OutputOptions

__all__ = ["Analysis", "always", "result_warnings"]


def always(config: Config) -> bool:
    """Applies to every config."""
    return True


def result_warnings(result: Any) -> list[str]:
    """The ``warnings`` list a result record carries (none when it has no such field)."""
    return list(getattr(result, "warnings", None) or [])


@dataclass(frozen=True)
class Analysis:
    """One analysis of a config.

    Parameters
    ----------
    name : its name in ``dvatool batch``'s records, the report's anchors and
        ``Evaluation.result(name)`` (``"design"``, ``"ring"``, ``"monte-carlo"``).
    title : the title of its report section.
    run : ``run(evaluation, **options) -> result``, the feature's own computation; may raise
        ``ConfigError`` or an arithmetic error (the commands turn both into exit 2).
        ``options`` are a command's own options (``dvatool corrugation --frequency``); the
        evaluation memoises one result per distinct options.
    applies : whether the config asks for it (``[absorbers.ring]`` for the ring).
    absent : why a config it does not apply to has none (the report lists it): a text, or a
        function of the config giving it.
    report : ``report(result, evaluation)``: the object printed on stdout (``payload()``,
        ``tables()``, :mod:`dvatool.io.render`).
    outputs : ``outputs(result, options, evaluation) -> {file name: bytes}``: the files of the
        command's ``--out`` and of ``dvatool batch``, byte for byte the same.
    figures : ``figures(result) -> {figure name: value}``: the figures ``[criteria]`` may
        limit (``attenuation_db[1]``); a text instead of a number says why there is none.
    warnings : ``warnings(result)``: what the command prints on stderr (and JSON lists).
    section : ``section(evaluation, result) -> [Block]``: its ``dvatool report`` section; None
        for an analysis with no section of its own.
    in_report : whether the report shows the section (default: ``applies``); ``dvatool
        design`` runs on every config, its section needs ``[[absorbers]]``.
    criteria : the ``[criteria]`` keys this analysis brings (added to
        :data:`dvatool.criteria.CRITERIA` when the analysis is registered).
    batch : ``dvatool batch`` runs it on every config it applies to.
    needs_model : it needs the wheelset's torsion model (``[[wheelset.modes]]`` or a shaft
        line); False for the analyses of an identify-only config (measurements and
        identification), which has none.
    """

    name: str
    title: str
    run: Callable[..., Any]
    applies: Callable[[Config], bool] = always
    absent: str | Callable[[Config], str] = ""
    report: Callable[[Any, Evaluation], Any] | None = None
    outputs: Callable[[Any, OutputOptions, Evaluation], dict[str, bytes]] | None = None
    figures: Callable[[Any], Mapping[str, float | str]] | None = None
    warnings: Callable[[Any], Sequence[str]] = result_warnings
    section: Callable[[Evaluation, Any], list[Block]] | None = None
    in_report: Callable[[Config], bool] | None = None
    criteria: tuple[Criterion, ...] = ()
    batch: bool = False
    needs_model: bool = True

    def reported(self, config: Config) -> bool:
        """Whether ``dvatool report`` shows this analysis' section for ``config``."""
        if self.section is None:
            return False
        return (self.in_report or self.applies)(config)

    def why_absent(self, config: Config) -> str:
        """Why ``config`` has no such analysis (for the report's summary)."""
        return self.absent(config) if callable(self.absent) else self.absent
