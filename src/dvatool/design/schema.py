"""The ``[[absorbers]]`` and ``[design]`` sections: the absorbers to design, and their rules.

An absorber is designed at a station for a torsional mode by a method (Den Hartog, an
optimising method, or ``given`` values to evaluate an existing one); docs/input-format.md
("Absorbers", "Absorber optimisation") documents every key.
"""

from typing import TYPE_CHECKING, Annotated, Literal

from dvatool.io.fields import Boolean, NonNegative, Positive, PositiveInt, Section, Text
from dvatool.io.problems import Problem, did_you_mean, show_value
from dvatool.units import (
    COUNT,
    COUNTED,
    INERTIA,
    INERTIA_RATIO,
    KG_CM2,
    LOSS_FACTOR,
    NOT_REVIEWED,
    PERCENT,
    RATIO,
    TORSIONAL_DAMPING,
    TORSIONAL_STIFFNESS,
    Quantity,
)

if TYPE_CHECKING:
    from dvatool.config import Config


AbsorberMethod = Literal["den-hartog", "given", "h-infinity", "h2", "loss-factor"]
OPTIMISING_METHODS = ("h-infinity", "h2", "loss-factor")
MAX_FREQUENCY_SCATTER = 0.5


class RobustSpec(Section):
    """``robust = { frequency_scatter = 0.05 }``: design for the worst host frequency."""

    frequency_scatter: Annotated[  # relative: host torsional frequencies x (1 +/- this)
        Positive,
        Quantity(RATIO, unchecked="a relative scatter: optimisation_problems bounds it"),
    ]


class DesignSpec(Section):
    """``[design]``: how several optimised absorbers are combined."""

    joint: Boolean = True  # one-by-one pass, then a joint polish of all optimised absorbers


class AbsorberSpec(Section):
    name: Text | None = None
    mode: Annotated[PositiveInt, Quantity(COUNT, unchecked=COUNTED)]  # 1 = first torsional
    station: Text
    method: AbsorberMethod = "den-hartog"
    inertia_ratio: Annotated[
        Positive | None,
        Quantity(
            INERTIA_RATIO, plausible=(0.0, 0.2), what="an absorber inertia ratio", slips=(PERCENT,)
        ),
    ] = None
    inertia: Annotated[  # method "given"
        Positive | None,
        Quantity(INERTIA, plausible=(1e-7, 100.0), what="an absorber inertia", slips=(KG_CM2,)),
    ] = None
    stiffness: Annotated[  # method "given"
        Positive | None, Quantity(TORSIONAL_STIFFNESS, unchecked=NOT_REVIEWED)
    ] = None
    damping: Annotated[  # method "given"
        NonNegative | None, Quantity(TORSIONAL_DAMPING, unchecked=NOT_REVIEWED)
    ] = None
    loss_factor: Annotated[  # "given": hysteretic part; "loss-factor": eta
        NonNegative | None,
        Quantity(LOSS_FACTOR, plausible=(0.0, 2.0), what="a loss factor", slips=(PERCENT,)),
    ] = None
    damping_model: Literal["hysteretic", "voigt"] | None = None  # "loss-factor" only
    robust: RobustSpec | None = None  # optimising methods only
    # ``ring``: the viscoelastic ring realising the absorber, a key the ring feature adds
    # (:class:`dvatool.ring.schema.AbsorberSpec`, the absorber table of dvatool.config.Config)


# --------------------------------------------------------------------------------------------
# Cross-key rules
# --------------------------------------------------------------------------------------------


def absorber_problems(config: "Config", stations: list[str]) -> list[Problem]:
    """Rules of every absorber: a known station, a unique name, the keys its method needs."""
    out: list[Problem] = []
    names: dict[str, int] = {}
    for i, a in enumerate(config.absorbers):
        where = f"absorbers[{i}]"
        if a.station not in stations:
            out.append(
                Problem(
                    f"{where}.station",
                    f'unknown station "{a.station}"{did_you_mean(a.station, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
        name = absorber_name(a, i)
        if name in names:
            out.append(
                Problem(
                    f"{where}.name",
                    f'duplicate absorber name "{name}" (already absorbers[{names[name]}])',
                )
            )
        names[name] = i
        if a.method == "den-hartog" or a.method in OPTIMISING_METHODS:
            if a.inertia_ratio is None:
                out.append(
                    Problem(
                        f"{where}.inertia_ratio", f'missing required key for method "{a.method}"'
                    )
                )
            for key in ("inertia", "stiffness", "damping"):
                if getattr(a, key) is not None:
                    out.append(
                        Problem(
                            f"{where}.{key}",
                            f'not used by method "{a.method}" (it designs the absorber); use '
                            'method = "given" to evaluate an existing one',
                        )
                    )
        elif a.method == "given":
            for key in ("stiffness", "damping"):
                if getattr(a, key) is None:
                    out.append(Problem(f"{where}.{key}", 'missing required key for method "given"'))
            if (a.inertia is None) == (a.inertia_ratio is None):
                out.append(
                    Problem(
                        f"{where}.inertia",
                        'method "given" needs exactly one of inertia or inertia_ratio',
                    )
                )
        out += optimisation_problems(a, where)
    return out


def optimisation_problems(a: AbsorberSpec, where: str) -> list[Problem]:
    """Rules of the optimising methods' keys (docs/input-format.md, "Absorber optimisation")."""
    out: list[Problem] = []
    if a.method == "loss-factor":
        if a.loss_factor is None:
            out.append(
                Problem(
                    f"{where}.loss_factor",
                    'missing required key for method "loss-factor" (the material\'s eta, e.g. 0.6)',
                )
            )
        elif a.loss_factor == 0.0:
            out.append(
                Problem(
                    f"{where}.loss_factor",
                    'must be > 0 for method "loss-factor" (an undamped absorber has no '
                    "optimum) (got 0.0)",
                )
            )
    elif a.method != "given" and a.loss_factor is not None:
        out.append(
            Problem(
                f"{where}.loss_factor",
                f'not used by method "{a.method}"; use method = "loss-factor" for a '
                f"material-constrained design (got {show_value(a.loss_factor)})",
            )
        )
    if a.damping_model is not None and a.method != "loss-factor":
        out.append(
            Problem(
                f"{where}.damping_model",
                f'only for method "loss-factor" (got {show_value(a.damping_model)} with '
                f'method "{a.method}")',
            )
        )
    if a.robust is not None:
        if a.method not in OPTIMISING_METHODS:
            out.append(
                Problem(
                    f"{where}.robust",
                    f"needs an optimising method ({', '.join(OPTIMISING_METHODS)}), not "
                    f'"{a.method}"',
                )
            )
        elif a.robust.frequency_scatter > MAX_FREQUENCY_SCATTER:
            out.append(
                Problem(
                    f"{where}.robust.frequency_scatter",
                    f"must be <= {MAX_FREQUENCY_SCATTER} (a relative scatter, 0.05 = 5 %) "
                    f"(got {show_value(a.robust.frequency_scatter)})",
                )
            )
    return out


def absorber_name(spec: AbsorberSpec, index: int) -> str:
    """An ``[[absorbers]]`` entry's name: its ``name``, else ``A<index + 1>`` (what every
    command calls it)."""
    return spec.name or f"A{index + 1}"


def absorber_names(config: "Config") -> list[str]:
    """The name of every ``[[absorbers]]`` entry (:func:`absorber_name`)."""
    return [absorber_name(a, i) for i, a in enumerate(config.absorbers)]
