"""The ``ring`` table of an absorber (``absorbers[i].ring``): a viscoelastic ring realising it.

An elastomer layer of thickness h between two metal half-rings on the axle; the schema gives the
space it may take and the temperatures it must work at (docs/ring.md). Its rules check the
geometry and temperatures here and, once the material library is known, the materials.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from dvatool.io.fields import Number, Positive, PositiveInt, Section, Text, range_problems
from dvatool.io.problems import Problem, did_you_mean, show_value

if TYPE_CHECKING:
    from dvatool.config import Config


RingTuning = Literal["material-optimum", "equal-peak"]


class RingSpec(Section):
    material: Text  # elastomer of the layer
    ring_material: Text = "steel"  # metal of the two half-rings
    axle_radius: Positive  # m, r_i
    max_outer_radius: Positive  # m, clearance for R
    max_width: Positive  # m, free axle length for L
    layer_thickness: tuple[Positive, Positive]  # m, allowed [h_min, h_max]
    temperature: Number = 20.0  # degC, design temperature
    temperature_range: tuple[Number, Number] | None = None  # degC, service range
    temperature_points: PositiveInt = 15  # points of the temperature sweep
    tuning: RingTuning = "material-optimum"


def ring_problems(config: Config) -> list[Problem]:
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
            out.append(
                Problem(
                    f"{where}.max_outer_radius",
                    "must exceed axle_radius + the thinnest layer "
                    f"({ring.axle_radius + h_lo:g} m; got {show_value(ring.max_outer_radius)})",
                )
            )
        out += range_problems(f"{where}.temperature_range", ring.temperature_range, "the range")
        if ring.temperature <= -273.15:
            out.append(
                Problem(
                    f"{where}.temperature",
                    f"must be above -273.15 degC (got {show_value(ring.temperature)})",
                )
            )
    return out


def ring_material_problems(config: Config, kinds: dict[str, str]) -> list[Problem]:
    """Ring materials that the library lacks (with a "did you mean") or of the wrong kind.

    ``kinds`` maps every known material name to "elastomer" or "metal".
    """
    out: list[Problem] = []
    for i, a in enumerate(config.absorbers):
        if a.ring is None:
            continue
        for key, want in (("material", "elastomer"), ("ring_material", "metal")):
            value = getattr(a.ring, key)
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
