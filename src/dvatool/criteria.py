"""Acceptance criteria: limits from ``[criteria]`` checked against an analysis' figures.

:data:`CRITERIA` maps each ``[criteria]`` key to the figure it limits (``min_attenuation_db``
limits the figures ``attenuation_db[1]``, ``attenuation_db[2]``, ...). The figures come from the
analyses (:attr:`dvatool.analysis.Analysis.figures`, collected by
:meth:`dvatool.evaluation.Evaluation.figures`); an analysis that brings a key of its own
declares it in :attr:`~dvatool.analysis.Analysis.criteria`.

A figure is named ``base`` or ``base[key]`` (``key``: a mode number, an absorber name). A
scalar limit applies to ``base`` and to every ``base[...]`` figure present; a per-mode table
``{ 1 = 18.0 }`` applies to ``base[1]`` only. A limit whose figure was not computed (the
analysis that computes it did not run) gives a verdict ``not_evaluated``: it is reported, never
counted as passed, and does not by itself fail the run (``dvatool batch --strict`` makes it fail).
"""

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import BeforeValidator, model_serializer, model_validator
from pydantic.json_schema import SkipJsonSchema
from pydantic_core import PydanticCustomError

from dvatool.io.fields import Fraction, NotInFile, Positive, Section, as_number
from dvatool.io.problems import Problem, show_value
from dvatool.units import LENGTH, LEVEL, RATIO, USER_LIMIT, Quantity

if TYPE_CHECKING:
    from dvatool.config import Config

# --------------------------------------------------------------------------------------------
# The [criteria] section: schema and cross-key rules (its keys are those of CRITERIA below)
# --------------------------------------------------------------------------------------------


def _mode_key(key: Any) -> int | str:
    """A TOML table key naming a torsional mode ("1", "2", ...), or an error text."""
    text = str(key).strip()
    if text.isdecimal() and text == str(int(text)):
        number = int(text)
        if number >= 1:
            return number
        return f'mode "{key}" is the rigid-body mode (criteria apply to torsional modes 1, 2, ...)'
    return f'"{key}" is not a mode number (expected torsional modes 1, 2, ...)'


def _number_or_mode_table(value: Any) -> float | dict[int, float]:
    """A limit for every targeted mode (a number) or per mode (``{ 1 = 18.0, 2 = 15.0 }``)."""
    if not isinstance(value, dict):
        if isinstance(value, list):
            raise PydanticCustomError(
                "dva_mode_table",
                "expected a number or a table of mode = value, e.g. { 1 = 18.0, 2 = 15.0 } "
                "(got {value})",
                {"value": show_value(value)},
            )
        return as_number(value)
    if not value:
        raise PydanticCustomError(
            "dva_mode_table", "an empty table: give mode = value pairs, e.g. { 1 = 18.0 }", {}
        )
    table: dict[int, float] = {}
    problems: list[str] = []
    for key, item in value.items():
        mode = _mode_key(key)
        if isinstance(mode, str):
            problems.append(mode)
            continue
        try:
            table[mode] = as_number(item)
        except PydanticCustomError as exc:
            problems.append(f"mode {mode}: {exc.message()}")
    if problems:
        raise PydanticCustomError(
            "dva_mode_table",
            "; ".join(problems),
            {},
        )
    return dict(sorted(table.items()))


ModeLimit = Annotated[float | dict[int, float], BeforeValidator(_number_or_mode_table)]


class CriteriaSpec(Section):
    """Acceptance criteria (``[criteria]``), evaluated by :func:`evaluate_criteria` below."""

    min_attenuation_db: Annotated[  # the designed (ideal) absorbers
        ModeLimit | None, Quantity(LEVEL, unchecked=USER_LIMIT)
    ] = None
    min_realised_attenuation_db: Annotated[  # the rings at design temperature
        ModeLimit | None, Quantity(LEVEL, unchecked=USER_LIMIT)
    ] = None
    min_worst_case_attenuation_db: Annotated[  # over temperature / scatter
        ModeLimit | None, Quantity(LEVEL, unchecked=USER_LIMIT)
    ] = None
    min_yield: Annotated[  # Monte Carlo fraction meeting the requirement
        Fraction | None, Quantity(RATIO, unchecked=USER_LIMIT)
    ] = None
    max_ring_outer_radius: Annotated[  # outer radius R of every ring
        Positive | None, Quantity(LENGTH, unchecked=USER_LIMIT)
    ] = None
    # the limits of keys that registered analyses bring (Analysis.criteria), by key; filled
    # from those keys by the validator below, so no key of the file itself
    registered: Annotated[
        SkipJsonSchema[dict[str, ModeLimit]],
        NotInFile("read from the criteria.<key> of a registered analysis"),
    ] = {}

    @model_validator(mode="before")
    @classmethod
    def _registered_keys(cls, data: Any) -> Any:
        """Keys of a registered analysis' criteria go to ``registered``; others stay where
        they are (a field, or an unknown key: an error naming it)."""
        if not isinstance(data, dict):
            return data
        data = dict(data)
        data.pop("registered", None)  # not a key of the file
        extra = {k: data.pop(k) for k in list(data) if k in CRITERIA and k not in cls.model_fields}
        if extra:
            data["registered"] = extra
        return data

    @model_serializer(mode="wrap")
    def _flat(self, handler: Any) -> Any:
        """Dumped as the file has it: a registered analysis' keys beside the fields."""
        out = handler(self)
        if isinstance(out, dict):
            out.update(out.pop("registered", None) or {})
        return out

    def limit(self, key: str) -> Any:
        """The limit given for ``key`` (a field or a registered analysis' key), or None."""
        if key in type(self).model_fields and key != "registered":
            return getattr(self, key)
        return self.registered.get(key)


def criteria_problems(config: "Config") -> list[Problem]:
    """Rules of ``[criteria]``: a per-mode limit must name a mode that an absorber targets."""
    if config.criteria is None:
        return []
    targeted = sorted({a.mode for a in config.absorbers})
    have = (
        f"absorbers target mode(s) {', '.join(str(m) for m in targeted)}"
        if targeted
        else "the file has no [[absorbers]]"
    )
    out: list[Problem] = []
    for key in (
        "min_attenuation_db",
        "min_realised_attenuation_db",
        "min_worst_case_attenuation_db",
    ):
        limit = getattr(config.criteria, key)
        if not isinstance(limit, dict):
            continue
        for mode in limit:
            if mode not in targeted:
                out.append(
                    Problem(f"criteria.{key}.{mode}", f"no absorber targets mode {mode} ({have})")
                )
    return out


# --------------------------------------------------------------------------------------------
# Registries and evaluation
# --------------------------------------------------------------------------------------------

Figures = Mapping[str, float | str]  # a str: why the figure has no value
Status = Literal["pass", "fail", "not_evaluated"]


@dataclass(frozen=True)
class Criterion:
    """One ``[criteria]`` key: the figure it limits, which way, and who computes it."""

    key: str  # config key, e.g. "min_attenuation_db"
    figure: str  # base figure name, e.g. "attenuation_db"
    sense: Literal["min", "max"]
    unit: str  # display unit ("dB", "m", "")
    computed_by: str  # analysis (and command) that computes the figure
    per: str = ""  # what a table key or a figure's [key] selects: "mode", "absorber"
    # a registered analysis' key: the metadata of its limit (dimension for ``dvatool scale``);
    # a field of CriteriaSpec declares its own on the field
    quantity: Quantity | None = None


CRITERIA: dict[str, Criterion] = {}


def register_criterion(criterion: Criterion) -> Criterion:
    """Add a criterion: a field of :class:`CriteriaSpec`, or the key a registered analysis
    brings (:attr:`dvatool.analysis.Analysis.criteria`; its limit is read by
    :class:`CriteriaSpec` into ``registered``)."""
    CRITERIA[criterion.key] = criterion
    return criterion


def figure_unit(name: str) -> str:
    """The unit of a named figure (``attenuation_db[2]`` -> ``dB``), "" for none."""
    base = name.split("[")[0]
    return next((c.unit for c in CRITERIA.values() if c.figure == base), "")


def merge_figures(into: dict[str, float | str], new: Mapping[str, float | str]) -> None:
    """Add ``new`` figures; a figure two analyses compute keeps the value on the safe side of
    its criterion (the lower of two worst cases, the larger of two radii). A figure may be a
    string: the reason why the analysis that computes it could not give a value."""
    senses = {c.figure: c.sense for c in CRITERIA.values()}
    for name, value in new.items():
        old = into.get(name)
        if isinstance(value, str) and isinstance(old, str):
            if value not in old.split("; "):  # two analyses' reasons: both
                into[name] = f"{old}; {value}"
            continue
        if isinstance(value, str) and old is not None:
            continue  # a reason why it was not evaluated never replaces a value
        if old is not None and not isinstance(old, str):
            sense = senses.get(name.split("[")[0], "min")
            value = min(old, value) if sense == "min" else max(old, value)
        into[name] = value


def merged_figures(*parts: Mapping[str, float | str]) -> dict[str, float | str]:
    """The figures of several analyses in one mapping, by :func:`merge_figures`."""
    out: dict[str, float | str] = {}
    for part in parts:
        merge_figures(out, part)
    return out


def figure_name(base: str, key: object | None = None) -> str:
    return base if key is None else f"{base}[{key}]"


_FIGURE = re.compile(r"^(?P<base>[^\[]+)(?:\[(?P<key>[^\]]*)\])?$")


def natural_order(name: str) -> tuple[Any, ...]:
    """Sort key putting attenuation_db[2] before attenuation_db[10]."""
    match = _FIGURE.match(name)
    key = (match.group("key") if match else None) or ""
    return (
        name.split("[")[0],
        0 if key.isdecimal() else 1,
        int(key) if key.isdecimal() else 0,
        key,
    )


@dataclass(frozen=True)
class Verdict:
    """The outcome of one limit on one figure."""

    criterion: str
    figure: str
    limit: float
    value: float | None
    status: Status
    sense: Literal["min", "max"]
    unit: str
    per: str = ""
    computed_by: str = ""
    reason: str = ""  # why a computed figure has no value (status not_evaluated)

    @property
    def name(self) -> str:
        """``min_attenuation_db[mode 1]``: the criterion and what it was applied to."""
        match = _FIGURE.match(self.figure)
        key = match.group("key") if match else None
        if key is None:
            return self.criterion
        return f"{self.criterion}[{self.per} {key}]" if self.per else f"{self.criterion}[{key}]"

    @property
    def margin(self) -> float | None:
        """How far inside the limit the figure is (negative: failed by that much)."""
        if self.value is None or not math.isfinite(self.value):
            return None
        return self.value - self.limit if self.sense == "min" else self.limit - self.value

    def _show(self, value: float) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"{value:.4g}{unit}" if self.unit != "dB" else f"{value:.2f}{unit}"

    def message(self) -> str:
        """One line: the verdict, the figure, the limit and by how much."""
        if self.status == "not_evaluated" and self.reason:
            return f"{self.name}: not evaluated: {self.reason}"
        if self.status == "not_evaluated":
            return (
                f"{self.name}: not evaluated: the figure {self.figure} was not computed "
                f"(it comes from the {self.computed_by} analysis, which did not run here)"
            )
        if self.value is None or not math.isfinite(self.value):
            return f"{self.name}: failed: the figure {self.figure} is not a finite number"
        op_ok, op_bad = (">=", "<") if self.sense == "min" else ("<=", ">")
        margin = self.margin or 0.0
        if self.status == "pass":
            return (
                f"{self.name}: {self._show(self.value)} {op_ok} {self._show(self.limit)} "
                f"(margin {self._show(margin)})"
            )
        word = "short by" if self.sense == "min" else "over by"
        return (
            f"{self.name}: {self._show(self.value)} {op_bad} {self._show(self.limit)} "
            f"required ({word} {self._show(-margin)})"
        )

    def record(self) -> dict[str, Any]:
        return {
            "criterion": self.criterion,
            "name": self.name,
            "figure": self.figure,
            "limit": self.limit,
            "value": self.value,
            "margin": self.margin,
            "status": self.status,
            **({"reason": self.reason} if self.reason else {}),
        }


def _judge(
    criterion: Criterion,
    figure: str,
    limit: float,
    figures: Figures,
    absent: Mapping[str, str] | None = None,
) -> Verdict:
    value = figures.get(figure)
    reason = ""
    why = (absent or {}).get(criterion.computed_by)
    if value is None and why:
        value = f"the {criterion.computed_by} analysis does not apply to this config ({why})"
    if isinstance(value, str):  # the analysis ran but gives no value, for this reason
        reason, value = value, None
    if value is None:
        status: Status = "not_evaluated"
    elif not math.isfinite(value):
        status = "fail"
    elif criterion.sense == "min":
        status = "pass" if value >= limit else "fail"
    else:
        status = "pass" if value <= limit else "fail"
    return Verdict(
        criterion=criterion.key,
        figure=figure,
        limit=float(limit),
        value=None if value is None else float(value),
        status=status,
        sense=criterion.sense,
        unit=criterion.unit,
        per=criterion.per,
        computed_by=criterion.computed_by,
        reason=reason,
    )


def evaluate_criteria(
    criteria: Any, figures: Figures, absent: Mapping[str, str] | None = None
) -> list[Verdict]:
    """Every limit of a ``[criteria]`` section against ``figures``, in registry order.

    Parameters
    ----------
    criteria : ``config.CriteriaSpec`` or None (no criteria: no verdicts).
    figures : named figures of every analysis that ran (``Evaluation.figures``).
    absent : why an analysis does not apply to the config, by name (a limit on its figure
        is then "not evaluated" for that reason, not "did not run here").
    """
    if criteria is None:
        return []
    verdicts: list[Verdict] = []
    for key, criterion in CRITERIA.items():
        limit = criteria.limit(key) if hasattr(criteria, "limit") else getattr(criteria, key, None)
        if limit is None:
            continue
        if isinstance(limit, Mapping):
            for target, value in sorted(limit.items()):
                verdicts.append(
                    _judge(criterion, figure_name(criterion.figure, target), value, figures, absent)
                )
            continue
        names = sorted(
            (n for n in figures if n == criterion.figure or n.startswith(criterion.figure + "[")),
            key=natural_order,
        )
        for name in names or [criterion.figure]:
            verdicts.append(_judge(criterion, name, limit, figures, absent))
    return verdicts


def overall(verdicts: list[Verdict], *, strict: bool = False) -> Literal["pass", "fail"]:
    """``fail`` if any verdict failed (or, with ``strict``, was not evaluated)."""
    bad = {"fail", "not_evaluated"} if strict else {"fail"}
    return "fail" if any(v.status in bad for v in verdicts) else "pass"


register_criterion(Criterion("min_attenuation_db", "attenuation_db", "min", "dB", "design", "mode"))
register_criterion(
    Criterion("min_realised_attenuation_db", "realised_attenuation_db", "min", "dB", "ring", "mode")
)
register_criterion(
    Criterion(
        "min_worst_case_attenuation_db",
        "worst_case_attenuation_db",
        "min",
        "dB",
        "sensitivity",
        "mode",
    )
)
register_criterion(Criterion("min_yield", "yield", "min", "", "sensitivity (Monte Carlo)"))
register_criterion(
    Criterion("max_ring_outer_radius", "ring_outer_radius", "max", "m", "ring", "absorber")
)
