"""One evaluation of a config, shared by every command, ``batch`` and ``report``.

An :class:`Evaluation` holds the validated config and, computed once when first asked for,
everything the analyses share: the torsion model, the response stations, the designed
absorbers, the realised rings, the measurements, the material library, the sensitivity
study. Each analysis of :mod:`dvatool.registry` runs on it (``result(name)``), so that every
command, ``dvatool batch`` and ``dvatool report`` see the same design, the same rings and the
same stations. It is also the Python API of a notebook::

    import dvatool
    ev = dvatool.evaluate("configs/ltn_inrets_bench.toml")
    ev.design.modes[0].attenuation_db     # dvatool design
    ev.ring                               # dvatool ring (a config with [absorbers.ring])
    ev.figures()                          # the figures [criteria] limits
    ev                                    # in Jupyter: the tables of what was computed
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dvatool.registry import ANALYSES, analysis

if TYPE_CHECKING:
    from dvatool.analysis import Analysis
    from dvatool.config import Config
    from dvatool.criteria import Verdict
    from dvatool.design.run import DesignResult
    from dvatool.materials.models import MaterialLibrary
    from dvatool.measurements.data import Measurement
    from dvatool.model.wheelset import TorsionModel

__all__ = ["Evaluation", "evaluate"]


def _key(name: str, options: Mapping[str, Any]) -> tuple:
    """The memo key of a result: its name and its options (an option given as None is the
    analysis' default, the same result as not giving it)."""
    given = {k: v for k, v in options.items() if v is not None}
    return (name, tuple(sorted((k, repr(v)) for k, v in given.items())))


NO_MODEL = (
    "no wheelset description ([[wheelset.modes]] or a shaft line): an identify-only config "
    "(dvatool identify --write-config gives the modes)"
)


class Evaluation:
    """The evaluation of one config.

    Parameters
    ----------
    config : the validated config (:func:`dvatool.config.load_config`).
    file : its path, as messages name it.
    text : the file's text (the report echoes it).
    seed : results known already, by analysis name: ``"measurements"`` (the measured curves,
        as ``dvatool batch`` reads them where it reads the config), ``"materials"`` (a
        library with ``--materials`` files), or any analysis' result.
    """

    def __init__(
        self,
        config: Config,
        file: str | Path = "<config>",
        *,
        text: str = "",
        seed: Mapping[str, Any] | None = None,
    ) -> None:
        self.config = config
        self.file = str(file)
        self.text = text
        self.implausible: list[str] = []  # the input's plausibility warnings (a command's)
        self._results: dict[tuple, Any] = {}
        for name, value in (seed or {}).items():
            if value is not None:
                self._results[_key(name, {})] = value

    # ---- what every analysis shares ------------------------------------------------------

    @property
    def stations(self) -> tuple[str, ...]:
        """The response stations: ``[wheelset] response_station`` (a name or a list), by
        default the first wheel. Every analysis evaluates at each of them."""
        from dvatool.design.run import response_stations

        return tuple(response_stations(self.config))

    @property
    def model(self) -> TorsionModel:
        """The torsion model (modal data, or the shaft line's FE modes), built once."""
        return self.result("model")

    @property
    def design(self) -> DesignResult:
        """``dvatool design``: the designed absorbers and their attenuation."""
        return self.result("design")

    @property
    def measurements(self) -> list[Measurement]:
        """The config's ``[[measurements]]``, read (none for a config without)."""
        if not self.config.measurements:
            return []
        return self.result("measurements")

    @property
    def materials(self) -> MaterialLibrary:
        """The material library: shipped, then the config's ``[materials]``."""
        return self.result("materials")

    # ---- the analyses --------------------------------------------------------------------

    def has(self, name: str, **options: Any) -> bool:
        """Whether the result of ``name`` (with ``options``) was computed already."""
        return _key(name, options) in self._results

    def result(self, name: str, **options: Any) -> Any:
        """The result of the analysis ``name`` (with a command's ``options``), computed by
        its ``run`` on the first ask only (an analysis raises ``ConfigError`` for input it
        cannot evaluate)."""
        key = _key(name, options)
        if key not in self._results:
            self._results[key] = analysis(name).run(self, **options)
        return self._results[key]

    def __getattr__(self, attribute: str) -> Any:
        """``ev.ring``, ``ev.monte_carlo``, ...: the result of that analysis."""
        if attribute.startswith("_"):
            raise AttributeError(attribute)
        name = attribute.replace("_", "-")
        if name in ANALYSES:
            return self.result(name)
        raise AttributeError(
            f"{type(self).__name__!r} has no attribute {attribute!r} "
            f"(analyses: {', '.join(n.replace('-', '_') for n in ANALYSES)})"
        )

    def applicable(self, *, batch: bool = False) -> list[Analysis]:
        """The analyses that apply to the config, in registry order (``batch``: those
        ``dvatool batch`` runs)."""
        return [a for a in ANALYSES.values() if (a.batch or not batch) and self._applies(a)]

    def _applies(self, a: Analysis) -> bool:
        """``a`` applies to the config and, if it needs one, the config has a torsion model."""
        return a.applies(self.config) and (self.described or not a.needs_model)

    @property
    def described(self) -> bool:
        """Whether the config describes the wheelset (modes or a shaft line); an
        identify-only config (``[[measurements]]``, no description) does not."""
        ws = self.config.wheelset
        return ws.modes is not None or ws.stations is not None

    def report(self, name: str, **options: Any) -> Any:
        """The object ``dvatool <name>`` prints (table, JSON or CSV) for its result."""
        a = analysis(name)
        if a.report is None:
            raise ValueError(f"analysis {name!r} has no report")
        return a.report(self.result(name, **options), self)

    def outputs(self, name: str, options: Any, **run_options: Any) -> dict[str, bytes]:
        """The files of ``dvatool <name> --out`` (and of ``dvatool batch``)."""
        a = analysis(name)
        if a.outputs is None:
            return {}
        return a.outputs(self.result(name, **run_options), options, self)

    def warnings(self, names: Iterable[str] | None = None) -> list[str]:
        """The warnings of the analyses ``names`` (default: those computed so far)."""
        out: list[str] = []
        for n in self._names(names):
            out += analysis(n).warnings(self.result(n))
        return list(dict.fromkeys(out))

    def figures(self, names: Iterable[str] | None = None) -> dict[str, float | str]:
        """The named figures ``[criteria]`` limits, of the analyses ``names`` (default: the
        ones ``dvatool batch`` runs on this config); a figure two analyses give keeps the
        value on the safe side of its criterion."""
        from dvatool.criteria import merge_figures

        chosen = [a.name for a in self.applicable(batch=True)] if names is None else names
        out: dict[str, float | str] = {}
        for n in chosen:
            a = analysis(n)
            if a.figures is not None:
                merge_figures(out, a.figures(self.result(n)))
        return out

    def verdicts(self, names: Iterable[str] | None = None) -> list[Verdict]:
        """The ``[criteria]`` verdicts on :meth:`figures`."""
        from dvatool.criteria import evaluate_criteria

        return evaluate_criteria(self.config.criteria, self.figures(names), self.absent())

    def absent(self) -> dict[str, str]:
        """Why each analysis that does not apply to the config has no result, by name."""
        out = {}
        for a in ANALYSES.values():
            if not self._applies(a):
                why = a.why_absent(self.config) if not a.applies(self.config) else NO_MODEL
                if why:
                    out[a.name] = why
        return out

    def _names(self, names: Iterable[str] | None) -> list[str]:
        if names is not None:
            return list(names)
        done = {k[0] for k in self._results}
        return [n for n in ANALYSES if n in done]

    # ---- display -------------------------------------------------------------------------

    def _computed(self) -> list[tuple[str, Any]]:
        out = []
        for key, value in self._results.items():
            name, options = key
            a = ANALYSES.get(name)
            if a is not None and a.report is not None and not options:
                out.append((name, a.report(value, self)))
        return out

    def __repr__(self) -> str:
        title = self.config.name or self.file
        done = ", ".join(k[0] for k in self._results) or "nothing yet"
        return (
            f"<Evaluation of {title!r} ({self.file}): stations {', '.join(self.stations)}; "
            f"computed: {done}>"
        )

    def _repr_html_(self) -> str:
        from html import escape

        from dvatool.io.blocks import tables

        parts = [f"<h3>{escape(self.config.name or self.file)}</h3>"]
        parts.append(f"<p>response stations: {escape(', '.join(self.stations))}</p>")
        for name, report in self._computed():
            for t in tables(report, name):
                head = "".join(f"<th>{escape(h)}</th>" for h in t.headers)
                rows = "".join(
                    "<tr>" + "".join(f"<td>{escape(c)}</td>" for c in row) + "</tr>"
                    for row in t.rows
                )
                parts.append(
                    f"<table><caption>{escape(t.title)}</caption><thead><tr>{head}</tr>"
                    f"</thead><tbody>{rows}</tbody></table>"
                )
        if len(parts) == 2:
            parts.append("<p>nothing computed yet: ask for ev.design, ev.ring, ...</p>")
        return "\n".join(parts)


def evaluate(
    config: Config | str | Path,
    file: str | Path | None = None,
    *,
    seed: Mapping[str, Any] | None = None,
) -> Evaluation:
    """The :class:`Evaluation` of a config: a path to a TOML file (read and validated;
    ``ConfigError`` on bad input) or a validated :class:`~dvatool.config.Config`."""
    if isinstance(config, str | Path):
        from dvatool.config import load_config

        path = Path(config)
        text = path.read_text(encoding="utf-8-sig")
        return Evaluation(load_config(path), file or path, text=text, seed=seed)
    return Evaluation(config, file or config.source, seed=seed)
