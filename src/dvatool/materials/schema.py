"""Material tables (``[materials.NAME]``): the schema, its cross-key rules and the shipped library.

A material is an elastomer or a metal with one shear-modulus model (constant, fractional Zener,
Prony series or a measured table) and, for a frequency-dependent model, an optional temperature
shift (WLF or Arrhenius); docs/materials.md documents every key. The same tables appear in an
input file's ``[materials]`` and in a materials file (:func:`load_materials_file`).
"""

from pathlib import Path
from typing import Annotated, Literal

from pydantic import ValidationError

from dvatool.io.fields import NonNegative, Number, Positive, Section, Text, range_problems
from dvatool.io.problems import ConfigError, Problem, problems_from_validation, show_value
from dvatool.io.toml import read_toml
from dvatool.units import G_CM3, KELVIN, MATERIAL, MATERIAL_MODEL, MPA, PERCENT, Quantity

# A material is the same at both scales (seed §5.1): every number of its table has the
# dimension MATERIAL (never scaled); ``unit`` names the unit it is written in.
PASCAL = Quantity(MATERIAL, unit="Pa", unchecked=MATERIAL_MODEL)
SECONDS = Quantity(MATERIAL, unit="s", unchecked=MATERIAL_MODEL)
NUMBER = Quantity(MATERIAL, unit="-", unchecked=MATERIAL_MODEL)
LOSS = Quantity(MATERIAL, unit="-", plausible=(0.0, 2.0), what="a loss factor", slips=(PERCENT,))


class FractionalZenerSpec(Section):
    relaxed_modulus: Annotated[Positive, PASCAL]  # G_0 (low-frequency limit)
    unrelaxed_modulus: Annotated[Positive, PASCAL]  # G_inf (high-frequency limit)
    relaxation_time: Annotated[Positive, SECONDS]  # tau at the reference temperature
    order: Annotated[Positive, NUMBER]  # fractional order alpha in (0, 1]


class PronySpec(Section):
    long_term_modulus: Annotated[Positive, PASCAL]  # G_inf of the series (t -> inf)
    moduli: Annotated[list[Positive], PASCAL]  # g_i
    times: Annotated[list[Positive], SECONDS]  # tau_i at the reference temperature


class ModulusTableSpec(Section):
    frequency_hz: Annotated[  # increasing, at the reference temperature
        list[Positive], Quantity(MATERIAL, unit="Hz", unchecked=MATERIAL_MODEL)
    ]
    storage_modulus: Annotated[list[Positive], PASCAL]  # G'
    loss_factor: Annotated[list[NonNegative], NUMBER]  # eta


ShiftKind = Literal["wlf", "arrhenius"]


class ShiftSpec(Section):
    kind: ShiftKind
    reference_temperature: Annotated[
        Number, Quantity(MATERIAL, unit="°C", unchecked=MATERIAL_MODEL)
    ]
    c1: Annotated[Positive | None, NUMBER] = None  # WLF
    c2: Annotated[  # WLF
        Positive | None, Quantity(MATERIAL, unit="K", unchecked=MATERIAL_MODEL)
    ] = None
    activation_energy: Annotated[  # Arrhenius
        Positive | None, Quantity(MATERIAL, unit="J/mol", unchecked=MATERIAL_MODEL)
    ] = None


MaterialKind = Literal["elastomer", "metal"]


_FATIGUE = Quantity(MATERIAL, unit="-", unchecked=MATERIAL_MODEL)
_KRAUS = Quantity(MATERIAL, unit="-", unchecked=MATERIAL_MODEL)


class FatigueSpec(Section):
    """Strain-life curve of the elastomer in shear,
    ``N = cycles (gamma / strain_amplitude)^-exponent`` (docs/durability.md; Mars & Fatemi,
    Int. J. Fatigue 24, 2002)."""

    strain_amplitude: Annotated[Positive, _FATIGUE]  # -, dynamic shear strain amplitude
    cycles: Annotated[Positive, _FATIGUE]  # -, cycles to failure at strain_amplitude
    exponent: Annotated[Positive, _FATIGUE]  # -, slope of log N against log gamma


class KrausSpec(Section):
    """Amplitude dependence of G' of a filled elastomer (Payne effect, Kraus model):
    ``G'(gamma) / G'(0) = r + (1 - r) / (1 + (gamma / critical_strain)^(2 exponent))``."""

    modulus_ratio: Annotated[Positive, _KRAUS]  # -, r = G'_inf / G'_0, in (0, 1]
    critical_strain: Annotated[Positive, _KRAUS]  # -, gamma_c
    exponent: Annotated[Positive, _KRAUS]  # -, m


class MaterialSpec(Section):
    kind: MaterialKind
    density: Annotated[
        Positive,
        Quantity(
            MATERIAL,
            unit="kg/m³",
            plausible=(500.0, 20000.0),
            what="a density",
            slips=(G_CM3,),
        ),
    ]
    description: Text | None = None
    shear_modulus: Annotated[Positive | None, PASCAL] = None  # constant model (G')
    loss_factor: Annotated[NonNegative | None, LOSS] = None  # constant model (eta)
    fractional_zener: FractionalZenerSpec | None = None
    prony: PronySpec | None = None
    table: ModulusTableSpec | None = None
    shift: ShiftSpec | None = None
    frequency_range_hz: Annotated[  # where the data hold
        tuple[Number, Number] | None,
        Quantity(MATERIAL, unit="Hz", unchecked="where the data hold: material_problems checks it"),
    ] = None
    temperature_range: Annotated[  # where the data hold
        tuple[Number, Number] | None,
        Quantity(
            MATERIAL,
            unit="°C",
            plausible=(-60.0, 150.0),
            what="a temperature",
            slips=(KELVIN,),
        ),
    ] = None
    # service properties (dvatool durability, docs/durability.md)
    thermal_conductivity: Annotated[
        Positive | None,
        Quantity(MATERIAL, unit="W/(m K)", plausible=(0.01, 500.0), what="a thermal conductivity"),
    ] = None
    specific_heat: Annotated[
        Positive | None,
        Quantity(MATERIAL, unit="J/(kg K)", plausible=(100.0, 5000.0), what="a specific heat"),
    ] = None
    max_service_temperature: Annotated[
        Number | None,
        Quantity(
            MATERIAL,
            unit="°C",
            plausible=(-60.0, 400.0),
            what="a service temperature",
            slips=(KELVIN,),
        ),
    ] = None
    allowable_shear_strain: Annotated[  # dynamic shear strain amplitude
        Positive | None,
        Quantity(MATERIAL, unit="-", plausible=(0.005, 3.0), what="an allowable shear strain"),
    ] = None
    yield_strength: Annotated[  # a ring metal
        Positive | None,
        Quantity(MATERIAL, unit="Pa", plausible=(1e6, 3e9), what="a yield strength", slips=(MPA,)),
    ] = None
    fatigue: FatigueSpec | None = None
    kraus: KrausSpec | None = None
    sources: dict[str, Text] = {}


class MaterialsFile(Section):
    materials: dict[str, MaterialSpec] = {}


# --------------------------------------------------------------------------------------------
# Cross-key rules
# --------------------------------------------------------------------------------------------

MODULUS_MODELS = ("shear_modulus", "fractional_zener", "prony", "table")


def _one_material_problems(spec: MaterialSpec, where: str) -> list[Problem]:
    """The rules of one material table at key path ``where``."""
    out: list[Problem] = []
    given = [m for m in MODULUS_MODELS if getattr(spec, m) is not None]
    if not given:
        return [
            Problem(
                where,
                "no shear modulus: give shear_modulus (with loss_factor for an elastomer), or "
                "one [fractional_zener], [prony] or [table] sub-table",
            )
        ]
    if len(given) > 1:
        out.append(Problem(where, f"give one modulus model, not several (got {', '.join(given)})"))
    if spec.loss_factor is not None and spec.shear_modulus is None:
        out.append(Problem(f"{where}.loss_factor", "only with shear_modulus (constant model)"))
    if spec.kind == "elastomer" and spec.shear_modulus is not None and spec.loss_factor is None:
        out.append(Problem(f"{where}.loss_factor", "missing required key for a constant elastomer"))
    if spec.kind == "metal" and given != ["shear_modulus"]:
        out.append(Problem(where, "a metal takes a constant shear_modulus only"))
    if spec.kraus is not None and spec.kraus.modulus_ratio > 1.0:
        out.append(
            Problem(
                f"{where}.kraus.modulus_ratio",
                f"must be in (0, 1]: G'_inf / G'_0 (got {show_value(spec.kraus.modulus_ratio)})",
            )
        )
    fz = spec.fractional_zener
    if fz is not None:
        if fz.unrelaxed_modulus <= fz.relaxed_modulus:
            out.append(
                Problem(
                    f"{where}.fractional_zener.unrelaxed_modulus",
                    f"must be > relaxed_modulus {show_value(fz.relaxed_modulus)} "
                    f"(got {show_value(fz.unrelaxed_modulus)})",
                )
            )
        if fz.order > 1.0:
            out.append(
                Problem(
                    f"{where}.fractional_zener.order",
                    f"must be in (0, 1] (got {show_value(fz.order)})",
                )
            )
    pr = spec.prony
    if pr is not None:
        if not pr.moduli:
            out.append(Problem(f"{where}.prony.moduli", "is empty: give at least one term"))
        if len(pr.moduli) != len(pr.times):
            out.append(
                Problem(
                    f"{where}.prony.times",
                    f"must have as many entries as moduli ({len(pr.moduli)}; got {len(pr.times)})",
                )
            )
    tb = spec.table
    if tb is not None:
        n = len(tb.frequency_hz)
        if n < 2:
            out.append(
                Problem(
                    f"{where}.table.frequency_hz",
                    f"the table needs at least 2 rows (got {n})",
                )
            )
        for key in ("storage_modulus", "loss_factor"):
            if len(getattr(tb, key)) != n:
                out.append(
                    Problem(
                        f"{where}.table.{key}",
                        f"must have as many entries as frequency_hz ({n}; "
                        f"got {len(getattr(tb, key))})",
                    )
                )
        if any(b <= a for a, b in zip(tb.frequency_hz[:-1], tb.frequency_hz[1:], strict=True)):
            out.append(Problem(f"{where}.table.frequency_hz", "must be strictly increasing"))
    sh = spec.shift
    if sh is not None:
        if spec.fractional_zener is None and spec.prony is None and spec.table is None:
            out.append(
                Problem(
                    f"{where}.shift",
                    "a constant modulus does not depend on frequency, so a temperature shift "
                    "has no effect: drop [shift] or use a frequency-dependent model",
                )
            )
        if sh.kind == "wlf":
            for key in ("c1", "c2"):
                if getattr(sh, key) is None:
                    out.append(Problem(f"{where}.shift.{key}", 'missing required key for "wlf"'))
            if sh.activation_energy is not None:
                out.append(Problem(f"{where}.shift.activation_energy", 'not used by "wlf"'))
            lo = spec.temperature_range[0] if spec.temperature_range else None
            if sh.c2 is not None and lo is not None and lo <= sh.reference_temperature - sh.c2:
                out.append(
                    Problem(
                        f"{where}.temperature_range",
                        "the WLF shift diverges at reference_temperature - c2 = "
                        f"{sh.reference_temperature - sh.c2:g} degC: the range must lie above "
                        f"(got {show_value(lo)})",
                    )
                )
        else:
            if sh.activation_energy is None:
                out.append(
                    Problem(
                        f"{where}.shift.activation_energy", 'missing required key for "arrhenius"'
                    )
                )
            for key in ("c1", "c2"):
                if getattr(sh, key) is not None:
                    out.append(Problem(f"{where}.shift.{key}", 'not used by "arrhenius"'))
    out += range_problems(f"{where}.frequency_range_hz", spec.frequency_range_hz, "the range")
    if spec.frequency_range_hz is not None and spec.frequency_range_hz[0] <= 0.0:
        out.append(
            Problem(
                f"{where}.frequency_range_hz",
                f"must be > 0 (got {show_value(spec.frequency_range_hz[0])})",
            )
        )
    out += range_problems(f"{where}.temperature_range", spec.temperature_range, "the range")
    if spec.temperature_range is not None and spec.temperature_range[0] <= -273.15:
        out.append(
            Problem(
                f"{where}.temperature_range",
                f"must be above -273.15 degC (got {show_value(spec.temperature_range[0])})",
            )
        )
    return out


def material_problems(materials: dict[str, MaterialSpec], prefix: str) -> list[Problem]:
    """Cross-key rules of ``[materials.NAME]`` tables (one modulus model, consistent shift)."""
    out: list[Problem] = []
    for name, spec in materials.items():
        out += _one_material_problems(spec, f"{prefix}.{name}")
    return out


def load_materials_file(path: str | Path) -> dict[str, MaterialSpec]:
    """Read a materials file (``[materials.NAME]`` tables). Raises :class:`ConfigError`."""
    name = str(path)
    data = read_toml(path)
    try:
        parsed = MaterialsFile.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(name, problems_from_validation(exc, MaterialsFile)) from None
    if not parsed.materials:
        raise ConfigError(name, [Problem("materials", "no [materials.NAME] table in the file")])
    problems = material_problems(parsed.materials, "materials")
    if problems:
        raise ConfigError(name, problems)
    return dict(parsed.materials)


def shipped_materials_path() -> Path:
    """The materials library shipped with dvatool (``dvatool/materials/data/materials.toml``)."""
    return Path(__file__).parent / "data" / "materials.toml"
