"""The ``ring`` table of an absorber (``absorbers[i].ring``): a viscoelastic ring realising it.

An elastomer layer of thickness h between two metal half-rings on the axle; the schema gives the
space it may take and the temperatures it must work at (docs/ring.md). Its rules check the
geometry and temperatures here and, once the material library is known, the materials.
"""

from typing import TYPE_CHECKING, Annotated, Literal

from dvatool.design.schema import AbsorberSpec as DesignAbsorberSpec
from dvatool.io.fields import Number, Positive, PositiveInt, Section, Text, range_problems
from dvatool.io.problems import Problem, did_you_mean, show_value
from dvatool.units import (
    CM,
    COUNT,
    COUNTED,
    KELVIN,
    LENGTH,
    MM,
    RATIO,
    TEMPERATURE,
    Quantity,
)

if TYPE_CHECKING:
    from dvatool.config import Config


RingTuning = Literal["worst-case", "material-optimum", "equal-peak"]
MAX_RINGS = 4
AUTO = "auto"  # every elastomer of the library


class RingRobustSpec(Section):
    """``robust = { frequency_scatter = 0.05 }`` of a ring: the worst case is also over the host
    torsional frequencies scaled by 1 +/- this."""

    frequency_scatter: Annotated[
        Positive, Quantity(RATIO, unchecked="a relative scatter: ring_problems bounds it")
    ]


SERVICE_TEMPERATURE = Quantity(
    TEMPERATURE, plausible=(-60.0, 150.0), what="a temperature", slips=(KELVIN,)
)


class RingSpec(Section):
    material: Text | list[Text]  # elastomer of the layer, "auto" or a list to choose from
    ring_material: Text = "steel"  # metal of the two half-rings
    axle_radius: Annotated[  # r_i
        Positive,
        Quantity(LENGTH, plausible=(0.01, 0.15), what="an axle radius", slips=(MM, CM)),
    ]
    max_outer_radius: Annotated[  # clearance for R
        Positive,
        Quantity(LENGTH, plausible=(0.01, 0.4), what="a ring outer radius", slips=(MM, CM)),
    ]
    max_width: Annotated[  # free axle length for L
        Positive,
        Quantity(LENGTH, plausible=(0.003, 0.5), what="a ring width", slips=(MM, CM)),
    ]
    layer_thickness: Annotated[  # allowed [h_min, h_max]
        tuple[Positive, Positive],
        Quantity(LENGTH, plausible=(1e-4, 0.05), what="a layer thickness", slips=(MM,)),
    ]
    temperature: Annotated[Number, SERVICE_TEMPERATURE] = 20.0  # design temperature
    temperature_range: Annotated[  # service range
        tuple[Number, Number] | None, SERVICE_TEMPERATURE
    ] = None
    temperature_points: Annotated[  # points of the temperature sweep
        PositiveInt, Quantity(COUNT, unchecked=COUNTED)
    ] = 15
    tuning: RingTuning | None = (
        None  # default: worst-case with a temperature_range, robust or count > 1
    )
    count: Annotated[  # rings side by side sharing the absorber's inertia (1-4)
        PositiveInt, Quantity(COUNT, unchecked=COUNTED)
    ] = 1
    robust: RingRobustSpec | None = None  # host frequency scatter (worst-case tuning)

    @property
    def resolved_tuning(self) -> str:
        """The tuning used: as given, else worst-case with a temperature range, a scatter or
        several rings, else material-optimum."""
        if self.tuning is not None:
            return self.tuning
        if self.temperature_range is not None or self.robust is not None or self.count > 1:
            return "worst-case"
        return "material-optimum"

    @property
    def frequency_scatter(self) -> float:
        """delta of the host scatter, 0 without ``robust``. [-]"""
        return 0.0 if self.robust is None else self.robust.frequency_scatter

    @property
    def selecting(self) -> bool:
        """A material to choose (``"auto"`` or a list), not one given."""
        return isinstance(self.material, list) or self.material == AUTO


class AbsorberSpec(DesignAbsorberSpec):
    # an ``[[absorbers]]`` entry: the design's keys, and the ring that realises it
    ring: RingSpec | None = None  # viscoelastic ring realising the absorber (dvatool ring)


def _unit_slip(ring: RingSpec, key: str) -> str:
    """``got [2, 20] m; a layer thickness is 0.0001–0.05 m: is this in mm ([0.002, 0.02] m)?``
    when the value(s) of ``key`` lie outside the field's plausible range (its
    :class:`~dvatool.units.Quantity`, as :mod:`dvatool.plausibility` warns), else ""."""
    from dvatool.plausibility import Plausible, range_text

    meta = RingSpec.model_fields[key].metadata
    p = Plausible.of(key, next(m for m in meta if isinstance(m, Quantity)))
    value = getattr(ring, key)
    values = [float(v) for v in value] if isinstance(value, tuple) else [float(value)]

    def shown(numbers: list[float]) -> str:
        text = ", ".join(f"{v:.4g}" for v in numbers)
        return f"[{text}] m" if isinstance(value, tuple) else f"{text} m"

    if all(p.low <= v <= p.high for v in values):
        return ""
    text = f"got {shown(values)}; {p.what} is {range_text(p)}"
    for slip in p.slips:
        si = [slip.to_si(v) for v in values]
        if all(p.low <= v <= p.high for v in si):
            return f"{text}: is this in {slip.unit} ({shown(si)})?"
    return f"{text}: check the unit"


def _radius_problems(where: str, ring: RingSpec) -> list[Problem]:
    """No room for the thinnest layer inside ``max_outer_radius``: blamed on ``axle_radius``
    or ``layer_thickness`` when its value is implausible (a unit slip, the likely cause; the
    plausibility warning would not be seen, as the file is rejected), else on
    ``max_outer_radius``, naming the layer."""
    reach = ring.axle_radius + ring.layer_thickness[0]
    consequence = (
        f"(axle_radius + the thinnest layer is then {reach:g} m, not inside "
        f"max_outer_radius = {show_value(ring.max_outer_radius)} m)"
    )
    slips = [(key, _unit_slip(ring, key)) for key in ("axle_radius", "layer_thickness")]
    out = [Problem(f"{where}.{key}", f"{text} {consequence}") for key, text in slips if text]
    return out or [
        Problem(
            f"{where}.max_outer_radius",
            "must exceed axle_radius + the thinnest layer, layer_thickness[0] "
            f"({ring.axle_radius:g} + {ring.layer_thickness[0]:g} = {reach:g} m; got "
            f"{show_value(ring.max_outer_radius)})",
        )
    ]


def ring_problems(config: "Config") -> list[Problem]:
    """Rules of every absorber's ring: a designed absorber, a layer that fits, real temperatures."""
    out: list[Problem] = []
    for i, a in enumerate(config.absorbers):
        ring = a.ring
        if ring is None:
            continue
        where = f"absorbers[{i}].ring"
        if a.method == "given":
            out.append(
                Problem(
                    f"{where}",
                    "a ring is designed from inertia_ratio with the material's loss factor: "
                    'use method = "den-hartog" (not "given")',
                )
            )
        h_lo, h_hi = ring.layer_thickness
        if h_hi < h_lo:
            out.append(
                Problem(
                    f"{where}.layer_thickness",
                    f"must be [min, max] with min <= max (got [{show_value(h_lo)}, "
                    f"{show_value(h_hi)}])",
                )
            )
        if ring.axle_radius + h_lo >= ring.max_outer_radius:
            out += _radius_problems(where, ring)
        out += range_problems(f"{where}.temperature_range", ring.temperature_range, "the range")
        if ring.count > MAX_RINGS:
            out.append(
                Problem(
                    f"{where}.count",
                    f"must be 1-{MAX_RINGS} rings side by side (got {ring.count})",
                )
            )
        if ring.count > 1 and ring.resolved_tuning != "worst-case":
            out.append(
                Problem(
                    f"{where}.count",
                    "several rings are tuned jointly by the worst-case tuning: use tuning = "
                    f'"worst-case" (got count = {ring.count} with tuning = '
                    f'"{ring.resolved_tuning}")',
                )
            )
        if ring.robust is not None:
            if ring.resolved_tuning != "worst-case":
                out.append(
                    Problem(
                        f"{where}.robust",
                        f"the host scatter is part of the worst-case tuning: use tuning = "
                        f'"worst-case" (got "{ring.resolved_tuning}")',
                    )
                )
            elif ring.robust.frequency_scatter > 0.5:
                out.append(
                    Problem(
                        f"{where}.robust.frequency_scatter",
                        "must be <= 0.5 (a relative scatter, 0.05 = 5 %) "
                        f"(got {show_value(ring.robust.frequency_scatter)})",
                    )
                )
        if isinstance(ring.material, list) and not ring.material:
            out.append(
                Problem(f"{where}.material", 'must name at least one elastomer (or be "auto")')
            )
        if ring.temperature <= -273.15:
            out.append(
                Problem(
                    f"{where}.temperature",
                    f"must be above -273.15 degC (got {show_value(ring.temperature)})",
                )
            )
    return out


def lowest_temperature(ring: RingSpec) -> float:
    """The lowest temperature a ring is evaluated at: its range's low end, or its design
    temperature. [degC]"""
    if ring.temperature_range is None:
        return float(ring.temperature)
    return float(min(ring.temperature, ring.temperature_range[0]))


def below_pole(ring: RingSpec, pole: float | None) -> bool:
    """Whether the ring is asked for at or below a material's WLF pole [degC]."""
    return pole is not None and lowest_temperature(ring) <= pole


def ring_material_problems(
    config: "Config", kinds: dict[str, str], poles: dict[str, float | None] | None = None
) -> list[Problem]:
    """Ring materials that the library lacks (with a "did you mean"), of the wrong kind, or
    asked for at or below their WLF pole.

    ``kinds`` maps every known material name to "elastomer" or "metal"; ``poles`` every
    material with a WLF shift to its pole ``T_ref - C2`` [degC] (None: no pole). A named
    elastomer below its pole is refused; ``"auto"`` leaves such elastomers out of its choice
    (refused only when none is left).
    """
    poles = poles or {}
    out: list[Problem] = []
    for i, a in enumerate(config.absorbers):
        if a.ring is None:
            continue
        elastomers = sorted(n for n, k in kinds.items() if k == "elastomer")
        material = a.ring.material
        where = f"absorbers[{i}].ring"
        low = lowest_temperature(a.ring)
        t_key = "temperature_range" if a.ring.temperature_range is not None else "temperature"
        usable = [n for n in elastomers if not below_pole(a.ring, poles.get(n))]
        if material == AUTO and elastomers and not usable:
            lowest = min(p for p in (poles.get(n) for n in elastomers) if p is not None)
            out.append(
                Problem(
                    f"{where}.{t_key}",
                    f"{low:g} degC is at or below the WLF pole (T_ref - C2) of every elastomer "
                    "of the library, where its temperature shift is undefined: give "
                    f"temperatures above {lowest:g} degC or add a material that covers them",
                )
            )
        if material == AUTO and not elastomers:
            out.append(
                Problem(
                    f"absorbers[{i}].ring.material",
                    '"auto" chooses among the elastomers of the library, and it has none; add '
                    'one ([materials.NAME] with kind = "elastomer", or --materials FILE)',
                )
            )
        checks = []
        if isinstance(material, list):
            checks += [(f"material[{k}]", v, "elastomer") for k, v in enumerate(material)]
        elif material != AUTO:
            checks.append(("material", material, "elastomer"))
        checks.append(("ring_material", a.ring.ring_material, "metal"))
        for key, value, want in checks:
            path = f"absorbers[{i}].ring.{key}"
            choices = sorted(n for n, k in kinds.items() if k == want)
            if value not in kinds:
                out.append(
                    Problem(
                        path,
                        f'unknown material "{value}"{did_you_mean(value, kinds)}; '
                        f"{want}s are {', '.join(choices)}",
                    )
                )
            elif want == "elastomer" and below_pole(a.ring, poles.get(value)):
                out.append(
                    Problem(
                        f"{where}.{t_key}",
                        f'{low:g} degC is at or below the WLF pole of material "{value}" '
                        f"(T_ref - C2 = {poles[value]:g} degC), where its temperature shift is "
                        f"undefined: give temperatures above {poles[value]:g} degC or another "
                        "material",
                    )
                )
            elif kinds[value] != want:
                out.append(
                    Problem(
                        path,
                        f'"{value}" is a {kinds[value]}, expected an {want}'
                        if want == "elastomer"
                        else f'"{value}" is an {kinds[value]}, expected a {want}',
                    )
                )
    return out


def has_rings(config: "Config") -> bool:
    """The config realises an absorber as a viscoelastic ring (``[absorbers.ring]``)."""
    return any(getattr(a, "ring", None) is not None for a in config.absorbers)
