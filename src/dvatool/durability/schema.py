"""The ``[service]`` section: the loads a viscoelastic ring sees in service, and its rules.

``dvatool durability`` (docs/durability.md) checks every ring of a config's absorbers under
these loads: shear strain in the bonded layer, dissipated power and layer temperature, the
centrifugal load at ``max_speed`` and a fatigue life (physics.md §7). A load is a harmonic
torque at a station (``kind = "torque"``), a rail roughness spectrum through the corrugation
model's contact (``kind = "roughness"``) or the ``[rig]`` shaker through the linearised rig
model (``kind = "rig"``). docs/input-format.md documents every key.
"""

from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

from dvatool.io.fields import (
    Fraction,
    Number,
    Positive,
    Section,
    Text,
    as_number,
    as_positive,
    element,
)
from dvatool.io.problems import Problem, did_you_mean, show_value
from dvatool.units import (
    FORCE,
    FREQUENCY,
    LENGTH,
    LEVEL,
    MATERIAL,
    NOT_REVIEWED,
    RATIO,
    SPEED,
    TEMPERATURE,
    TIME,
    TORQUE,
    USER_LIMIT,
    Quantity,
)

if TYPE_CHECKING:
    from dvatool.config import Config

LoadKind = Literal["torque", "roughness", "rig"]
SPECTRA = ("iso3095",)  # named roughness spectra shipped (durability.loads.NAMED_SPECTRA)
CORRUGATION_SECTIONS = ("operation", "contact", "creep", "vehicle", "track", "wear")


def _positive_or_range(value: Any) -> float | tuple[float, float]:
    """A positive number, or an increasing pair [start, stop] of positive numbers."""
    if isinstance(value, list | tuple):
        if len(value) != 2:
            raise PydanticCustomError(
                "dva_range",
                "expected a number or a pair [start, stop] (got an array of {count})",
                {"count": len(value)},
            )
        start, stop = (element(i, as_positive, v) for i, v in enumerate(value))
        if not start < stop:
            raise PydanticCustomError(
                "dva_range",
                "[start, stop] must increase (got [{start}, {stop}])",
                {"start": show_value(start), "stop": show_value(stop)},
            )
        return (start, stop)
    return as_positive(value)


def _number_or_list(value: Any) -> float | list[float]:
    """A number, or a non-empty array of numbers."""
    if isinstance(value, list | tuple):
        if not value:
            raise PydanticCustomError("dva_list", "expected a number or a non-empty array", {})
        return [element(i, as_number, v) for i, v in enumerate(value)]
    return as_number(value)


PositiveOrRange = Annotated[float | tuple[float, float], BeforeValidator(_positive_or_range)]
NumberOrList = Annotated[float | list[float], BeforeValidator(_number_or_list)]


class RoughnessTableSpec(Section):
    wavelength_m: Annotated[list[Positive], Quantity(LENGTH, unchecked=NOT_REVIEWED)]  # m
    level_db: Annotated[list[Number], Quantity(LEVEL, unchecked=NOT_REVIEWED)]  # dB re 1 um


class ServiceLoadSpec(Section):
    name: Text | None = None
    kind: LoadKind
    station: Text | None = None  # torque: where it acts
    amplitude: Annotated[Positive | None, Quantity(TORQUE, unchecked=NOT_REVIEWED)] = None
    force: Annotated[Positive | None, Quantity(FORCE, unchecked=NOT_REVIEWED)] = None  # rig
    frequency_hz: Annotated[  # Hz, or [start, stop]
        PositiveOrRange | None, Quantity(FREQUENCY, unchecked=NOT_REVIEWED)
    ] = None
    speed: Annotated[  # m/s, roughness (or [lo, hi])
        PositiveOrRange | None, Quantity(SPEED, unchecked=NOT_REVIEWED)
    ] = None
    spectrum: Text | None = None  # roughness: a named spectrum ("iso3095")
    table: RoughnessTableSpec | None = None  # roughness: a user spectrum
    level_offset_db: Annotated[Number, Quantity(LEVEL, unchecked=USER_LIMIT)] = 0.0  # dB
    share: Annotated[Fraction, Quantity(RATIO, unchecked=USER_LIMIT)] = 1.0  # of service time


class ServiceSpec(Section):
    ambient_temperature: Annotated[  # degC (each is checked)
        NumberOrList, Quantity(TEMPERATURE, unchecked=NOT_REVIEWED)
    ] = 20.0
    max_speed: Annotated[Positive | None, Quantity(SPEED, unchecked=NOT_REVIEWED)] = None
    speed: Annotated[Positive | None, Quantity(SPEED, unchecked=NOT_REVIEWED)] = None
    axle_face: Literal["ambient", "adiabatic"] = "ambient"  # the layer's inner face
    convection_coefficient: Annotated[  # W/(m^2 K), instead of the correlation
        Positive | None, Quantity(MATERIAL, unit="W/(m² K)", unchecked=NOT_REVIEWED)
    ] = None
    required_life_hours: Annotated[  # h, the fatigue-life limit of the verdict
        Positive | None, Quantity(TIME, unit="h", unchecked=USER_LIMIT)
    ] = None
    loads: list[ServiceLoadSpec]


def load_name(spec: ServiceLoadSpec, index: int) -> str:
    """A load's name: its ``name``, or ``L<index+1>``."""
    return spec.name or f"L{index + 1}"


def ambient_temperatures(spec: ServiceSpec) -> list[float]:
    """The ambient temperatures to check, in the order given. [degC]"""
    t = spec.ambient_temperature
    return [float(x) for x in (t if isinstance(t, list) else [t])]


def _load_problems(config: "Config", spec: ServiceLoadSpec, where: str, stations: list[str]):
    out: list[Problem] = []
    foreign = {
        "torque": ("speed", "spectrum", "table", "force"),
        "roughness": ("station", "amplitude", "frequency_hz", "force"),
        "rig": ("station", "amplitude", "speed", "spectrum", "table"),
    }[spec.kind]
    for key in foreign:
        if getattr(spec, key) is not None:
            out.append(Problem(f"{where}.{key}", f'not a key of a load of kind "{spec.kind}"'))
    if spec.kind == "torque":
        if spec.station is None:
            out.append(Problem(f"{where}.station", "missing required key for a torque load"))
        elif spec.station not in stations:
            out.append(
                Problem(
                    f"{where}.station",
                    f'unknown station "{spec.station}"{did_you_mean(spec.station, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
        for key in ("amplitude", "frequency_hz"):
            if getattr(spec, key) is None:
                out.append(Problem(f"{where}.{key}", "missing required key for a torque load"))
    elif spec.kind == "roughness":
        missing = [s for s in CORRUGATION_SECTIONS if getattr(config, s) is None]
        if missing:
            out.append(
                Problem(
                    where,
                    "a roughness load needs the corrugation model's sections; missing "
                    + ", ".join(f"[{s}]" for s in missing),
                )
            )
        if (spec.spectrum is None) == (spec.table is None):
            out.append(Problem(where, "give one of spectrum (a named spectrum) or [table]"))
        if spec.spectrum is not None and spec.spectrum not in SPECTRA:
            out.append(
                Problem(
                    f"{where}.spectrum",
                    f'unknown spectrum "{spec.spectrum}"{did_you_mean(spec.spectrum, SPECTRA)}; '
                    f"shipped: {', '.join(SPECTRA)}",
                )
            )
        t = spec.table
        if t is not None:
            if len(t.wavelength_m) != len(t.level_db) or not t.wavelength_m:
                out.append(
                    Problem(
                        f"{where}.table",
                        f"wavelength_m and level_db must have the same, non-zero length (got "
                        f"{len(t.wavelength_m)} and {len(t.level_db)})",
                    )
                )
            w = t.wavelength_m
            if any(b <= a for a, b in zip(w, w[1:], strict=False)):
                out.append(
                    Problem(
                        f"{where}.table.wavelength_m",
                        f"must increase strictly (got {show_value(w)})",
                    )
                )
    elif config.rig is None:
        out.append(Problem(where, 'a load of kind "rig" needs a [rig] section'))
    elif config.rig.excitation.kind == "series" and spec.frequency_hz is None:
        out.append(
            Problem(
                f"{where}.frequency_hz",
                "missing: the rig's excitation is a recorded series; give the frequency or "
                "[start, stop] to check",
            )
        )
    return out


def service_problems(config: "Config", stations: list[str]) -> list[Problem]:
    """Cross-key rules of ``[service]``: stations, ranges, spectra, shares, the sections a
    load kind needs, and at least one ring to check."""
    spec: ServiceSpec | None = getattr(config, "service", None)
    if spec is None:
        return []
    out: list[Problem] = []
    if not spec.loads:
        out.append(Problem("service.loads", "is empty: give at least one [[service.loads]]"))
    for i, load in enumerate(spec.loads):
        out += _load_problems(config, load, f"service.loads[{i}]", stations)
    total = sum(load.share for load in spec.loads)
    if total > 1.0 + 1e-9:
        out.append(
            Problem(
                "service.loads",
                f"the shares are fractions of the service time: they add up to "
                f"{show_value(total)}, more than 1",
            )
        )
    speeds = (spec.speed, spec.max_speed, spec.convection_coefficient, config.operation)
    if any(x.kind == "torque" for x in spec.loads) and all(v is None for v in speeds):
        out.append(
            Problem(
                "service.speed",
                "missing: a torque load needs the running speed (the ring's convection), or "
                "give service.convection_coefficient",
            )
        )
    names = [load_name(x, i) for i, x in enumerate(spec.loads)]
    for n in sorted({n for n in names if names.count(n) > 1}):
        out.append(Problem("service.loads", f'two loads are named "{n}"'))
    if not any(getattr(a, "ring", None) is not None for a in config.absorbers):
        out.append(
            Problem("service", "no absorber has an [absorbers.ring] section: no ring to check")
        )
    return out
