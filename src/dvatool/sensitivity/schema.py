"""The ``[sensitivity]`` section: threshold, Monte Carlo size and parameter scatter, and its rules.

Each parameter of :data:`dvatool.sensitivity.study.PARAMETERS` may scatter by a relative normal
or uniform distribution of its factor (docs/sensitivity.md); the temperature by an absolute
uniform range.
"""

from typing import TYPE_CHECKING, Annotated, Any

from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

from dvatool.io.fields import (
    NonNegative,
    Number,
    PositiveInt,
    Section,
    Whole,
    as_non_negative,
    as_number,
    element,
)
from dvatool.io.problems import Problem, show_value
from dvatool.units import (
    COUNT,
    COUNTED,
    LEVEL,
    RELATIVE,
    SCATTER,
    TEMPERATURE,
    USER_LIMIT,
    Quantity,
)

if TYPE_CHECKING:
    from dvatool.config import Config


def _scatter_width(value: Any) -> float | tuple[float, float]:
    """A number (relative width) or a pair [low, high] of numbers."""
    if isinstance(value, list | tuple):
        if len(value) != 2:
            raise PydanticCustomError(
                "dva_pair",
                "expected a number or a pair [low, high] (got an array of {count})",
                {"count": len(value)},
            )
        low, high = (element(i, as_number, v) for i, v in enumerate(value))
        if high < low:
            raise PydanticCustomError(
                "dva_pair",
                "low must be <= high (got [{low}, {high}])",
                {"low": show_value(low), "high": show_value(high)},
            )
        return (low, high)
    return as_non_negative(value)


ScatterWidth = Annotated[float | tuple[float, float], BeforeValidator(_scatter_width)]


class ScatterSpec(Section):
    """One parameter's distribution in a Monte Carlo run (docs/sensitivity.md)."""

    normal: Annotated[  # relative standard deviation of the factor
        NonNegative | None, Quantity(RELATIVE, unchecked=SCATTER)
    ] = None
    uniform: Annotated[  # relative half-width, or [low, high]
        ScatterWidth | None, Quantity(RELATIVE, unchecked=SCATTER)
    ] = None


class ScatterSection(Section):
    """``[sensitivity.scatter]``: the parameters of dvatool.sensitivity.study.PARAMETERS."""

    inertia: ScatterSpec | None = None
    stiffness: ScatterSpec | None = None
    damping: ScatterSpec | None = None
    frequency: ScatterSpec | None = None
    host_damping: ScatterSpec | None = None
    temperature: Annotated[  # absolute (needs a ring material): its dimension wins
        ScatterSpec | None, Quantity(TEMPERATURE, unchecked=SCATTER)
    ] = None


class SensitivitySpec(Section):
    threshold_db: Annotated[Number, Quantity(LEVEL, unchecked=USER_LIMIT)] = 15.0
    samples: Annotated[  # Monte Carlo samples of dvatool batch (CLI: --monte-carlo)
        PositiveInt, Quantity(COUNT, unchecked=COUNTED)
    ] = 10_000
    seed: Annotated[  # Monte Carlo seed of dvatool batch (CLI: --seed)
        Whole, Quantity(COUNT, unchecked=COUNTED)
    ] = 0
    scatter: ScatterSection = ScatterSection()


NORMAL_LIMIT = 0.25  # relative normal scatter; factors are truncated at +-4 sigma (> 0)


def sensitivity_problems(config: "Config") -> list[Problem]:
    """Rules of the scatter distributions: exactly one kind each, factors that stay positive."""
    if config.sensitivity is None:
        return []
    out: list[Problem] = []
    scatter = config.sensitivity.scatter
    for name in ScatterSection.model_fields:
        spec = getattr(scatter, name)
        if spec is None:
            continue
        where = f"sensitivity.scatter.{name}"
        if (spec.normal is None) == (spec.uniform is None):
            out.append(Problem(where, "give exactly one of normal = ... or uniform = ..."))
            continue
        if name == "temperature":
            if spec.normal is not None or not isinstance(spec.uniform, tuple):
                out.append(
                    Problem(
                        where,
                        "temperature is absolute: give uniform = [low, high] in degC",
                    )
                )
            continue
        if spec.normal is not None and spec.normal > NORMAL_LIMIT:
            out.append(
                Problem(
                    f"{where}.normal",
                    f"must be <= {NORMAL_LIMIT} (a relative standard deviation; factors are "
                    f"truncated at 4 sigma and must stay > 0) (got {show_value(spec.normal)})",
                )
            )
        if isinstance(spec.uniform, float) and spec.uniform >= 1.0:
            out.append(
                Problem(
                    f"{where}.uniform",
                    "must be < 1 (a relative half-width: factors 1 - w .. 1 + w must stay > 0) "
                    f"(got {show_value(spec.uniform)})",
                )
            )
        if isinstance(spec.uniform, tuple) and spec.uniform[0] <= 0.0:
            out.append(
                Problem(
                    f"{where}.uniform",
                    "factors [low, high] must be > 0 "
                    f"(got [{show_value(spec.uniform[0])}, {show_value(spec.uniform[1])}])",
                )
            )
    return out


def has_scatter(config: "Config") -> bool:
    """The config gives a Monte Carlo scatter (``[sensitivity.scatter]`` with a parameter)."""
    spec = config.sensitivity
    return spec is not None and any(
        getattr(spec.scatter, k) is not None for k in type(spec.scatter).model_fields
    )
