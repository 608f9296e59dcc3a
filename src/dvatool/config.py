"""Input files: the TOML schema, its validation and its error messages.

This is the only module that reads TOML. Every problem is reported as one line naming the
file, the key path (``wheelset.shafts[2].diameter``; array indices count from 0), the bad value
and what was expected; all problems of a file are collected before anything is computed.
"""

from __future__ import annotations

import difflib
import json
import math
import tomllib
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError
from pydantic_core import PydanticCustomError

# --------------------------------------------------------------------------------------------
# Problems
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Problem:
    """One problem in an input file: where (key path) and what."""

    path: str
    message: str

    def render(self, file: str) -> str:
        where = f"{file}: {self.path}: " if self.path else f"{file}: "
        return f"{where}{self.message}"


@dataclass
class ConfigError(Exception):
    """Bad input: one or more problems in one file (exit code 2)."""

    file: str
    problems: list[Problem] = field(default_factory=list)

    def lines(self) -> list[str]:
        return [p.render(self.file) for p in self.problems]

    def __str__(self) -> str:
        return "\n".join(self.lines())


def show_value(value: Any) -> str:
    """A value as the user wrote it in TOML (true, "text", 1.5)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)  # quoted, newlines escaped: one line
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int) and abs(value) >= 10**15:
        return f"{value:.3g}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "an array"
    return str(value)


def key_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def did_you_mean(word: str, choices: typing.Iterable[str]) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


# --------------------------------------------------------------------------------------------
# Field types
# --------------------------------------------------------------------------------------------


def _number(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PydanticCustomError(
            "dva_number", "expected a number (got {value})", {"value": show_value(value)}
        )
    value = float(value)
    if not math.isfinite(value):
        raise PydanticCustomError(
            "dva_finite", "must be a finite number (got {value})", {"value": show_value(value)}
        )
    return value


def _positive(value: Any) -> float:
    value = _number(value)
    if value <= 0.0:
        raise PydanticCustomError(
            "dva_positive", "must be > 0 (got {value})", {"value": show_value(value)}
        )
    return value


def _non_negative(value: Any) -> float:
    value = _number(value)
    if value < 0.0:
        raise PydanticCustomError(
            "dva_non_negative", "must be >= 0 (got {value})", {"value": show_value(value)}
        )
    return value


def _damping_ratio(value: Any) -> float:
    value = _number(value)
    if not 0.0 <= value < 1.0:
        raise PydanticCustomError(
            "dva_damping",
            "must be a damping ratio in [0, 1) (got {value})",
            {"value": show_value(value)},
        )
    return value


def _whole(value: Any) -> int:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise PydanticCustomError(
            "dva_int", "expected a whole number (got {value})", {"value": show_value(value)}
        )
    return value


def _text(value: Any) -> str:
    if not isinstance(value, str):
        raise PydanticCustomError(
            "dva_str", "expected a string (got {value})", {"value": show_value(value)}
        )
    return value


def _positive_int(value: Any) -> int:
    value = _whole(value)
    if value < 1:
        raise PydanticCustomError("dva_positive", "must be >= 1 (got {value})", {"value": value})
    return value


MAX_ELEMENTS = 1000  # per shaft: the dense eigenproblem grows as (elements)^3


def _element_count(value: Any) -> int:
    value = _positive_int(value)
    if value > MAX_ELEMENTS:
        raise PydanticCustomError(
            "dva_elements",
            "must be <= {limit} (got {value}); 10 per shaft are converged to < 0.1 %",
            {"value": show_value(value), "limit": MAX_ELEMENTS},
        )
    return value


Number = Annotated[float, BeforeValidator(_number)]
ElementCount = Annotated[int, BeforeValidator(_element_count)]
Positive = Annotated[float, BeforeValidator(_positive)]
NonNegative = Annotated[float, BeforeValidator(_non_negative)]
DampingRatio = Annotated[float, BeforeValidator(_damping_ratio)]
Whole = Annotated[int, BeforeValidator(_whole)]
PositiveInt = Annotated[int, BeforeValidator(_positive_int)]
Text = Annotated[str, BeforeValidator(_text)]


class Section(BaseModel):
    """Base of every table in the file: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True)


# --------------------------------------------------------------------------------------------
# Schema (docs/input-format.md documents every key)
# --------------------------------------------------------------------------------------------


class ModeSpec(Section):
    frequency: NonNegative  # Hz, 0 for the rigid-body mode
    damping_ratio: DampingRatio | None = None  # -, required for torsional modes
    modal_inertia: Positive  # kg m^2
    shape: dict[str, Number]  # - , amplitude at each station


class StationSpec(Section):
    name: Text
    inertia: NonNegative = 0.0  # kg m^2


class ShaftSpec(Section):
    between: tuple[Text, Text]
    length: Positive  # m
    diameter: Positive  # m
    bore: NonNegative = 0.0  # m
    shear_modulus: Positive  # Pa
    density: Positive  # kg/m^3
    elements: ElementCount = 10


class DampingSpec(Section):
    ratio: DampingRatio = 0.005  # every torsional mode
    ratios: list[DampingRatio] = []  # per torsional mode, from mode 1


class WheelsetSpec(Section):
    rolling_radius: Positive  # m
    response_station: Text | None = None
    modes: list[ModeSpec] | None = None
    stations: list[StationSpec] | None = None
    shafts: list[ShaftSpec] | None = None
    damping: DampingSpec | None = None


# Materials and viscoelastic rings (docs/materials.md, docs/ring.md) --------------------------


class FractionalZenerSpec(Section):
    relaxed_modulus: Positive  # Pa, G_0 (low-frequency limit)
    unrelaxed_modulus: Positive  # Pa, G_inf (high-frequency limit)
    relaxation_time: Positive  # s, tau at the reference temperature
    order: Positive  # -, fractional order alpha in (0, 1]


class PronySpec(Section):
    long_term_modulus: Positive  # Pa, G_inf of the series (t -> inf)
    moduli: list[Positive]  # Pa, g_i
    times: list[Positive]  # s, tau_i at the reference temperature


class ModulusTableSpec(Section):
    frequency_hz: list[Positive]  # Hz, increasing, at the reference temperature
    storage_modulus: list[Positive]  # Pa, G'
    loss_factor: list[NonNegative]  # -, eta


ShiftKind = Literal["wlf", "arrhenius"]


class ShiftSpec(Section):
    kind: ShiftKind
    reference_temperature: Number  # degC
    c1: Positive | None = None  # - (WLF)
    c2: Positive | None = None  # K (WLF)
    activation_energy: Positive | None = None  # J/mol (Arrhenius)


MaterialKind = Literal["elastomer", "metal"]


class MaterialSpec(Section):
    kind: MaterialKind
    density: Positive  # kg/m^3
    description: Text | None = None
    shear_modulus: Positive | None = None  # Pa, constant model (G')
    loss_factor: NonNegative | None = None  # -, constant model (eta)
    fractional_zener: FractionalZenerSpec | None = None
    prony: PronySpec | None = None
    table: ModulusTableSpec | None = None
    shift: ShiftSpec | None = None
    frequency_range_hz: tuple[Number, Number] | None = None  # Hz, where the data hold
    temperature_range: tuple[Number, Number] | None = None  # degC, where the data hold
    sources: dict[str, Text] = {}


class MaterialsFile(Section):
    materials: dict[str, MaterialSpec] = {}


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


AbsorberMethod = Literal["den-hartog", "given", "h-infinity", "h2", "loss-factor"]
OPTIMISING_METHODS = ("h-infinity", "h2", "loss-factor")
MAX_FREQUENCY_SCATTER = 0.5


def _boolean(value: Any) -> bool:
    if not isinstance(value, bool):
        raise PydanticCustomError(
            "dva_bool", "expected true or false (got {value})", {"value": show_value(value)}
        )
    return value


Boolean = Annotated[bool, BeforeValidator(_boolean)]


class RobustSpec(Section):
    """``robust = { frequency_scatter = 0.05 }``: design for the worst host frequency."""

    frequency_scatter: Positive  # -, relative: host torsional frequencies x (1 +/- this)


class DesignSpec(Section):
    """``[design]``: how several optimised absorbers are combined."""

    joint: Boolean = True  # one-by-one pass, then a joint polish of all optimised absorbers


class AbsorberSpec(Section):
    name: Text | None = None
    mode: PositiveInt  # 1 = first torsional mode
    station: Text
    method: AbsorberMethod = "den-hartog"
    inertia_ratio: Positive | None = None  # -
    inertia: Positive | None = None  # kg m^2 (method "given")
    stiffness: Positive | None = None  # N m/rad (method "given")
    damping: NonNegative | None = None  # N m s/rad (method "given")
    loss_factor: NonNegative | None = None  # - ("given": hysteretic part; "loss-factor": eta)
    damping_model: Literal["hysteretic", "voigt"] | None = None  # "loss-factor" only
    robust: RobustSpec | None = None  # optimising methods only
    ring: RingSpec | None = None  # viscoelastic ring realising the absorber (dvatool ring)


# --- corrugation (docs/input-format.md "Corrugation"; physics.md §4, §4a) --------------------

CreepLawName = Literal["kalker-linear", "shen-hedrick-elkins", "polach", "exponential"]


class CreepSpec(Section):
    law: CreepLawName = "polach"
    friction: Positive = 0.35  # mu_0, friction coefficient at zero slip velocity [-]
    falling_friction_ratio: Positive = 1.0  # A = mu_inf / mu_0 (1: constant friction) [-]
    falling_friction_rate: NonNegative = 0.0  # B [s/m]
    adhesion_reduction: Positive = 1.0  # Polach k_A [-]
    slip_reduction: Positive = 1.0  # Polach k_S [-]
    c11: Positive | None = None  # Kalker's C11 [-]; default: his table at the Hertz a/b


class OperationSpec(Section):
    speed: Positive  # V [m/s]
    wheel_load: Positive  # N, static vertical load on the wheel [N]
    creepage: Number  # mean longitudinal creepage nu_x [-]


class ContactSpec(Section):
    rail_crown_radius: Positive | None = 0.3  # m
    wheel_profile_radius: Positive | None = None  # m; none: straight (conical) tread
    youngs_modulus: Positive = 2.1e11  # Pa
    poisson_ratio: Number = 0.3  # -, 0 ... 0.5 (checked with the corrugation model)
    stiffness: Positive | None = None  # k_c [N/m], given directly (with half_width, ...)
    half_width: Positive | None = None  # b [m], given directly
    rolling_semi_axis: Positive | None = None  # a [m], given directly


class VehicleSpec(Section):
    unsprung_mass: Positive  # kg per wheel
    primary_stiffness: NonNegative = 0.0  # N/m per wheel (0: none)
    primary_damping: NonNegative = 0.0  # N s/m per wheel


TrackModel = Literal["continuous", "discrete"]
RailName = Literal["UIC60", "UIC54"]
BeamTheory = Literal["euler-bernoulli", "timoshenko"]
TrackPosition = Literal["sleeper", "midspan"]


class TrackSpec(Section):
    model: TrackModel = "continuous"
    beam: BeamTheory = "euler-bernoulli"
    position: TrackPosition = "sleeper"  # discrete model: where the wheel is
    rail: RailName | None = "UIC60"
    rail_mass: Positive | None = None  # kg/m (overrides the rail's)
    bending_stiffness: Positive | None = None  # EI [N m^2]
    axial_stiffness: Positive | None = None  # EA [N]
    shear_stiffness: Positive | None = None  # kappa G A [N] (Timoshenko)
    rotary_inertia: NonNegative | None = None  # rho I [kg m] (Timoshenko)
    pad_stiffness: Positive  # N/m per pad
    pad_loss_factor: NonNegative = 0.25  # -
    sleeper_mass: Positive  # kg per rail seat
    sleeper_spacing: Positive = 0.6  # m
    ballast_stiffness: Positive  # N/m per rail seat
    ballast_loss_factor: NonNegative = 1.0  # -
    longitudinal_pad_stiffness: Positive  # N/m per pad
    longitudinal_pad_loss_factor: NonNegative = 0.25  # -


class WearSpec(Section):
    coefficient: Positive  # k_0 [kg/J]
    rail_density: Positive = 7850.0  # kg/m^3
    initial_amplitude: Positive  # m, after grinding
    grinding_amplitude: Positive = 4.0e-4  # m (0.8 mm peak to peak)
    axles_per_day: Positive  # axles per day over the rail


# --- roller-rig simulation (docs/input-format.md "Roller-rig simulation") -------------------

RigExcitationKind = Literal["sweep", "dwell", "series"]


class RigExcitationSpec(Section):
    kind: RigExcitationKind = "sweep"
    amplitude: NonNegative = 40.0  # N, shaker force amplitude (sweep, dwell)
    start_frequency_hz: Positive = 170.0  # Hz (sweep)
    stop_frequency_hz: Positive = 250.0  # Hz (sweep)
    spacing: Literal["linear", "log"] = "linear"  # sweep law
    frequency_hz: Positive | None = None  # Hz (dwell)
    duration: Positive | None = None  # s (sweep: 20, dwell: 1; series: the file's length)
    file: Text | None = None  # CSV time_s,force_n (series), relative to the config file


class RigSolverSpec(Section):
    time_step: Positive = 5.0e-5  # s, exponential-integrator step
    output_rate_hz: Positive = 5000.0  # Hz, rate of the stored time histories


class RigSpec(Section):
    speed: Positive  # m/s, roller surface speed V
    wheel_load: Positive  # N, static normal load on each wheel
    wheel_loads: tuple[Positive, Positive] | None = None  # N, per contact (overrides)
    contact_stations: tuple[Text, Text] | None = None  # default: the first two "wheel*"
    shaker_station: Text | None = None  # default: the second contact
    measurement_station: Text | None = None  # default: the contact without the shaker
    conicity: NonNegative = 0.0  # -, equivalent conicity gamma
    lateral_offset: Number | None = None  # m, y
    lateral_force: Number | None = None  # N, with lateral_stiffness: y = F / k
    lateral_stiffness: Positive | None = None  # N/m
    rolling_radii: tuple[Positive, Positive] | None = None  # m, given directly
    creep_coefficient: Positive  # N, Kalker C = G a b C11 at wheel_load
    relaxation_length: NonNegative = 0.0  # m, 0: quasi-static creep
    excitation: RigExcitationSpec = RigExcitationSpec()
    solver: RigSolverSpec = RigSolverSpec()


def _fraction(value: Any) -> float:
    value = _number(value)
    if not 0.0 <= value <= 1.0:
        raise PydanticCustomError(
            "dva_fraction",
            "must be a fraction in [0, 1] (got {value})",
            {"value": show_value(value)},
        )
    return value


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
        return _number(value)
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
            table[mode] = _number(item)
        except PydanticCustomError as exc:
            problems.append(f"mode {mode}: {exc.message()}")
    if problems:
        raise PydanticCustomError(
            "dva_mode_table",
            "; ".join(problems),
            {},
        )
    return dict(sorted(table.items()))


Fraction = Annotated[float, BeforeValidator(_fraction)]
ModeLimit = Annotated[float | dict[int, float], BeforeValidator(_number_or_mode_table)]


class CriteriaSpec(Section):
    """Acceptance criteria (``[criteria]``); see :mod:`dvatool.criteria` for their evaluation."""

    min_attenuation_db: ModeLimit | None = None  # dB, every targeted mode or per mode
    min_worst_case_attenuation_db: ModeLimit | None = None  # dB, over temperature / scatter
    min_yield: Fraction | None = None  # -, Monte Carlo fraction meeting the requirement
    max_ring_outer_radius: Positive | None = None  # m, outer radius R of every ring


def _scatter_width(value: Any) -> float | tuple[float, float]:
    """A number (relative width) or a pair [low, high] of numbers."""
    if isinstance(value, list | tuple):
        if len(value) != 2:
            raise PydanticCustomError(
                "dva_pair",
                "expected a number or a pair [low, high] (got an array of {count})",
                {"count": len(value)},
            )
        low, high = (_number(v) for v in value)
        if high < low:
            raise PydanticCustomError(
                "dva_pair",
                "low must be <= high (got [{low}, {high}])",
                {"low": show_value(low), "high": show_value(high)},
            )
        return (low, high)
    return _non_negative(value)


ScatterWidth = Annotated[float | tuple[float, float], BeforeValidator(_scatter_width)]


class ScatterSpec(Section):
    """One parameter's distribution in a Monte Carlo run (docs/sensitivity.md)."""

    normal: NonNegative | None = None  # relative standard deviation of the factor
    uniform: ScatterWidth | None = None  # relative half-width, or [low, high]


class ScatterSection(Section):
    """``[sensitivity.scatter]``: the parameters of dvatool.sensitivity.study.PARAMETERS."""

    inertia: ScatterSpec | None = None
    stiffness: ScatterSpec | None = None
    damping: ScatterSpec | None = None
    frequency: ScatterSpec | None = None
    host_damping: ScatterSpec | None = None
    temperature: ScatterSpec | None = None  # degC, absolute (needs a ring material)


class SensitivitySpec(Section):
    threshold_db: Number = 15.0  # dB
    samples: PositiveInt = 10_000  # Monte Carlo samples of dvatool batch (CLI: --monte-carlo)
    seed: Whole = 0  # Monte Carlo seed of dvatool batch (CLI: --seed)
    scatter: ScatterSection = ScatterSection()


class Config(Section):
    name: Text | None = None
    wheelset: WheelsetSpec
    absorbers: list[AbsorberSpec] = []
    materials: dict[str, MaterialSpec] = {}
    operation: OperationSpec | None = None
    contact: ContactSpec | None = None
    creep: CreepSpec | None = None
    vehicle: VehicleSpec | None = None
    track: TrackSpec | None = None
    wear: WearSpec | None = None
    rig: RigSpec | None = None
    design: DesignSpec = DesignSpec()
    criteria: CriteriaSpec | None = None
    sensitivity: SensitivitySpec | None = None


# --------------------------------------------------------------------------------------------
# Pydantic errors -> Problems
# --------------------------------------------------------------------------------------------


def _unwrap(annotation: Any) -> Any:
    """The model class behind Optional[...] / list[...] / dict[str, ...] / Annotated[...]."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            annotation = args[0]
        else:
            return annotation


def _model_at(root: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    current: Any = root
    for part in loc:
        current = _unwrap(current)
        if isinstance(part, int):
            if typing.get_origin(current) in (list, tuple):
                current = typing.get_args(current)[0]
            continue
        if isinstance(current, type) and issubclass(current, BaseModel):
            if part not in current.model_fields:
                return None
            current = current.model_fields[part].annotation
        elif typing.get_origin(current) is dict:
            current = typing.get_args(current)[1]
        else:
            return None
    current = _unwrap(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def problems_from_validation(
    error: ValidationError, root: type[BaseModel] = Config
) -> list[Problem]:
    """Translate a pydantic ``ValidationError`` into one :class:`Problem` per error."""
    out: list[Problem] = []
    for err in error.errors(include_url=False):
        loc = tuple(err["loc"])
        kind = err["type"]
        value = err.get("input")
        if kind == "extra_forbidden":
            parent = _model_at(root, loc[:-1])
            hint = did_you_mean(str(loc[-1]), parent.model_fields) if parent else ""
            message = f"unknown key{hint}"
        elif kind == "missing":
            message = "missing required key"
        elif kind == "literal_error":
            expected = err.get("ctx", {}).get("expected", "")
            message = f"expected one of {expected} (got {show_value(value)})"
        elif kind in ("model_type", "model_attributes_type", "dict_type"):
            message = f"expected a table (got {show_value(value)})"
        elif kind in ("list_type", "tuple_type"):
            message = f"expected an array (got {show_value(value)})"
        elif kind in ("too_short", "too_long"):
            message = f"{err['msg'].lower()} (got {show_value(value)})"
        elif kind.startswith("dva_"):
            message = err["msg"]
        else:
            message = f"{err['msg']} (got {show_value(value)})"
        out.append(Problem(key_path(loc), message))
    return out


# --------------------------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------------------------


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; syntax, encoding and file-system errors become a ConfigError."""
    path = Path(path)
    name = str(path)
    if path.is_dir():
        raise ConfigError(name, [Problem("", "is a folder, not a TOML file")])
    if path.exists() and not path.is_file():  # a FIFO or a device would block or never end
        raise ConfigError(name, [Problem("", "is not a regular file")])
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(name, [Problem("", "no such file")]) from None
    except OSError as exc:
        raise ConfigError(name, [Problem("", f"cannot be read ({exc.strerror})")]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            name, [Problem("", f"is not UTF-8 text (bad byte at offset {exc.start})")]
        ) from None
    if not text.strip():
        raise ConfigError(name, [Problem("", "is empty")])
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        line = getattr(exc, "lineno", None)
        col = getattr(exc, "colno", None)
        if line is None and "(at line " in message:
            message, _, where = message.rpartition(" (at line ")
            line_s, _, col_s = where.rstrip(")").partition(", column ")
            line, col = int(line_s), int(col_s)
        elif line is not None:
            message = getattr(exc, "msg", message)
        where = f"line {line}, column {col}" if line is not None else "?"
        raise ConfigError(name, [Problem(where, f"invalid TOML: {message}")]) from None


def parse_config(data: dict[str, Any], file: str = "<config>") -> Config:
    """Validate a parsed document: schema first, then the cross-key rules."""
    try:
        config = Config.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(file, problems_from_validation(exc)) from None
    problems = semantic_problems(config)
    if problems:
        raise ConfigError(file, problems)
    return config


def load_config(path: str | Path) -> Config:
    """Read and validate a dvatool input file. Raises :class:`ConfigError` on bad input."""
    return parse_config(read_toml(path), str(path))


def toml_text(data: dict[str, Any], header: typing.Sequence[str] = ()) -> str:
    """A document as TOML text (tomli-w), after the ``# `` comment lines of ``header``."""
    import tomli_w

    comments = "".join(f"# {line}".rstrip() + "\n" for line in header)
    return comments + ("\n" if comments else "") + tomli_w.dumps(data)


# --------------------------------------------------------------------------------------------
# Cross-key rules
# --------------------------------------------------------------------------------------------


def config_stations(config: Config) -> list[str]:
    """Station names in file order (shaft line) or in order of first appearance (modes)."""
    ws = config.wheelset
    if ws.stations is not None:
        return [s.name for s in ws.stations]
    names: list[str] = []
    for mode in ws.modes or []:
        names += [s for s in mode.shape if s not in names]
    return names


def default_response_station(stations: list[str]) -> str:
    """The first station whose name starts with "wheel", else the first station."""
    for name in stations:
        if name.lower().startswith("wheel"):
            return name
    return stations[0]


def _shaft_line_problems(ws: WheelsetSpec) -> list[Problem]:
    out: list[Problem] = []
    stations = ws.stations or []
    names = [s.name for s in stations]
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        if name in seen:
            out.append(
                Problem(
                    f"wheelset.stations[{i}].name",
                    f'duplicate station name "{name}" (already stations[{seen[name]}])',
                )
            )
        else:
            seen[name] = i
    if not ws.shafts:
        if len(stations) > 1:
            out.append(
                Problem("wheelset.shafts", "missing: a shaft line needs [[wheelset.shafts]]")
            )
        elif len(stations) == 1:
            out.append(Problem("wheelset.stations", "a shaft line needs at least two stations"))
        return out
    for i, shaft in enumerate(ws.shafts):
        for j, end in enumerate(shaft.between):
            if end not in seen:
                out.append(
                    Problem(
                        f"wheelset.shafts[{i}].between[{j}]",
                        f'unknown station "{end}"{did_you_mean(end, names)}; '
                        f"stations are {', '.join(names)}",
                    )
                )
        if shaft.between[0] == shaft.between[1]:
            out.append(
                Problem(
                    f"wheelset.shafts[{i}].between",
                    f'a shaft must join two different stations (got "{shaft.between[0]}" twice)',
                )
            )
        if shaft.bore >= shaft.diameter:
            out.append(
                Problem(
                    f"wheelset.shafts[{i}].bore",
                    f"must be < diameter {show_value(shaft.diameter)} "
                    f"(got {show_value(shaft.bore)})",
                )
            )
    if out:
        return out
    # connectivity (union-find over the stations)
    parent = {n: n for n in names}

    def root(n: str) -> str:
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for shaft in ws.shafts:
        parent[root(shaft.between[0])] = root(shaft.between[1])
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(root(n), []).append(n)
    if len(groups) > 1:
        parts = " | ".join("{" + ", ".join(g) + "}" for g in groups.values())
        out.append(
            Problem(
                "wheelset.shafts",
                f"the shaft line is disconnected: no shaft joins {parts}",
            )
        )
    if ws.damping is not None and len(ws.damping.ratios) > len(names) + sum(
        s.elements - 1 for s in ws.shafts
    ):
        out.append(Problem("wheelset.damping.ratios", "more ratios than the model has modes"))
    return out


def _modal_problems(ws: WheelsetSpec) -> list[Problem]:
    out: list[Problem] = []
    modes = ws.modes or []
    if not modes:
        return [Problem("wheelset.modes", "must list at least one mode")]
    names: list[str] = []
    for mode in modes:
        names += [s for s in mode.shape if s not in names]
    rigid = [i for i, m in enumerate(modes) if m.frequency == 0.0]
    for i in rigid[1:]:
        out.append(
            Problem(
                f"wheelset.modes[{i}].frequency",
                f"a second rigid-body mode (frequency 0; the first is modes[{rigid[0]}])",
            )
        )
    for i, mode in enumerate(modes):
        if not mode.shape:
            out.append(Problem(f"wheelset.modes[{i}].shape", "must give at least one station"))
            continue
        missing = [s for s in names if s not in mode.shape]
        if missing:
            out.append(
                Problem(
                    f"wheelset.modes[{i}].shape",
                    f"missing station(s) {', '.join(missing)} (every mode must give every "
                    "station; write 0.0 at a node)",
                )
            )
        if all(v == 0.0 for v in mode.shape.values()):
            out.append(Problem(f"wheelset.modes[{i}].shape", "all amplitudes are 0"))
        if mode.frequency > 0.0 and mode.damping_ratio is None:
            out.append(Problem(f"wheelset.modes[{i}].damping_ratio", "missing required key"))
        if mode.frequency == 0.0 and len(set(mode.shape.values())) > 1:
            out.append(
                Problem(
                    f"wheelset.modes[{i}].shape",
                    "a rigid-body mode (frequency 0) turns every station alike: amplitudes "
                    f"must be equal (got {', '.join(show_value(v) for v in mode.shape.values())})",
                )
            )
    freqs = sorted(m.frequency for m in modes if m.frequency > 0)
    for a, b in zip(freqs[:-1], freqs[1:], strict=True):
        if b == a:
            out.append(
                Problem("wheelset.modes", f"two modes with the same frequency {show_value(a)} Hz")
            )
    if ws.damping is not None:
        out.append(
            Problem(
                "wheelset.damping",
                "only for a shaft line; with [[wheelset.modes]] give damping_ratio per mode",
            )
        )
    return out


def _absorber_problems(config: Config, stations: list[str]) -> list[Problem]:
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
        name = a.name or f"A{i + 1}"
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
        out += _optimisation_problems(a, where)
    return out


def _optimisation_problems(a: AbsorberSpec, where: str) -> list[Problem]:
    """Keys of the optimising methods (docs/input-format.md, "Absorber optimisation")."""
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


def semantic_problems(config: Config) -> list[Problem]:
    """Rules that involve more than one key (all of them, collected)."""
    ws = config.wheelset
    out: list[Problem] = []
    if ws.modes is not None and ws.stations is not None:
        return [
            Problem(
                "wheelset",
                "give either [[wheelset.modes]] or [[wheelset.stations]], never both",
            )
        ]
    if ws.modes is None and ws.stations is None:
        return [
            Problem(
                "wheelset",
                "missing a description: give [[wheelset.modes]] (modal data) or "
                "[[wheelset.stations]] with [[wheelset.shafts]] (a shaft line)",
            )
        ]
    if ws.modes is not None:
        out += _modal_problems(ws)
        if ws.shafts is not None:
            out.append(Problem("wheelset.shafts", "only with [[wheelset.stations]] (a shaft line)"))
    else:
        out += _shaft_line_problems(ws)
    stations = config_stations(config)
    if ws.response_station is not None and ws.response_station not in stations:
        out.append(
            Problem(
                "wheelset.response_station",
                f'unknown station "{ws.response_station}"'
                f"{did_you_mean(ws.response_station, stations)}; "
                f"stations are {', '.join(stations)}",
            )
        )
    out += _absorber_problems(config, stations)
    out += _rig_problems(config, stations)
    out += material_problems(config.materials, "materials")
    out += _ring_problems(config)
    out += _criteria_problems(config)
    out += _sensitivity_problems(config)
    return out


# --------------------------------------------------------------------------------------------
# Materials and rings (docs/materials.md, docs/ring.md)
# --------------------------------------------------------------------------------------------

MODULUS_MODELS = ("shear_modulus", "fractional_zener", "prony", "table")


def _range_problem(path: str, pair: tuple[float, float] | None, what: str) -> list[Problem]:
    if pair is not None and not pair[0] < pair[1]:
        return [
            Problem(
                path,
                f"{what} must be [low, high] with low < high "
                f"(got [{show_value(pair[0])}, {show_value(pair[1])}])",
            )
        ]
    return []


def _one_material_problems(spec: MaterialSpec, where: str) -> list[Problem]:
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
    out += _range_problem(f"{where}.frequency_range_hz", spec.frequency_range_hz, "the range")
    if spec.frequency_range_hz is not None and spec.frequency_range_hz[0] <= 0.0:
        out.append(
            Problem(
                f"{where}.frequency_range_hz",
                f"must be > 0 (got {show_value(spec.frequency_range_hz[0])})",
            )
        )
    out += _range_problem(f"{where}.temperature_range", spec.temperature_range, "the range")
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


def _ring_problems(config: Config) -> list[Problem]:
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
        out += _range_problem(f"{where}.temperature_range", ring.temperature_range, "the range")
        if ring.temperature <= -273.15:
            out.append(
                Problem(
                    f"{where}.temperature",
                    f"must be above -273.15 degC (got {show_value(ring.temperature)})",
                )
            )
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
    return Path(__file__).parent / "materials" / "data" / "materials.toml"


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


def _rig_problems(config: Config, stations: list[str]) -> list[Problem]:
    """Cross-key rules of ``[rig]``."""
    rig = config.rig
    if rig is None:
        return []
    out: list[Problem] = []
    wheels = [s for s in stations if s.lower().startswith("wheel")]
    contacts = list(rig.contact_stations) if rig.contact_stations else wheels[:2]
    if rig.contact_stations is None and len(contacts) < 2:
        out.append(
            Problem(
                "rig.contact_stations",
                "missing: the wheelset has fewer than two stations named wheel*; give the two "
                "contact stations",
            )
        )
    for i, name in enumerate(rig.contact_stations or ()):
        if name not in stations:
            out.append(
                Problem(
                    f"rig.contact_stations[{i}]",
                    f'unknown station "{name}"{did_you_mean(name, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
    if len(set(contacts)) < len(contacts):
        out.append(Problem("rig.contact_stations", "the two contacts must be different stations"))
    for key in ("shaker_station", "measurement_station"):
        name = getattr(rig, key)
        if name is not None and name not in contacts:
            out.append(
                Problem(
                    f"rig.{key}",
                    f'"{name}" is not a contact station{did_you_mean(name, contacts)}; '
                    f"contacts are {', '.join(contacts)}",
                )
            )
    given = [
        k
        for k, on in (
            ("lateral_offset", rig.lateral_offset is not None),
            ("lateral_force", rig.lateral_force is not None),
            ("rolling_radii", rig.rolling_radii is not None),
        )
        if on
    ]
    if len(given) > 1:
        out.append(
            Problem(
                f"rig.{given[1]}",
                f"give only one of lateral_offset, lateral_force (with lateral_stiffness) or "
                f"rolling_radii (also got {given[0]})",
            )
        )
    if rig.lateral_force is not None and rig.lateral_stiffness is None:
        out.append(Problem("rig.lateral_stiffness", "missing: lateral_force needs it (y = F / k)"))
    if rig.lateral_stiffness is not None and rig.lateral_force is None:
        out.append(Problem("rig.lateral_stiffness", "only used with lateral_force"))
    y = rig.lateral_offset
    if y is None and rig.lateral_force is not None and rig.lateral_stiffness:
        y = rig.lateral_force / rig.lateral_stiffness
    if y is not None and rig.conicity * abs(y) >= config.wheelset.rolling_radius:
        out.append(
            Problem("rig.conicity", "conicity x lateral offset must be < the rolling radius")
        )
    ex = rig.excitation
    if ex.kind == "dwell" and ex.frequency_hz is None:
        out.append(Problem("rig.excitation.frequency_hz", 'missing: kind "dwell" needs it'))
    if ex.kind == "series" and ex.file is None:
        out.append(Problem("rig.excitation.file", 'missing: kind "series" needs a CSV file'))
    if ex.kind != "series" and ex.file is not None:
        out.append(Problem("rig.excitation.file", 'only used with kind = "series"'))
    loads = rig.wheel_loads or (rig.wheel_load, rig.wheel_load)
    if ex.kind != "series" and ex.amplitude >= min(loads):
        out.append(
            Problem(
                "rig.excitation.amplitude",
                f"must be < the static wheel load {show_value(min(loads))} N (the wheel would "
                f"lift) (got {show_value(ex.amplitude)})",
            )
        )
    solver = rig.solver
    top = max(ex.start_frequency_hz, ex.stop_frequency_hz, ex.frequency_hz or 0.0)
    if ex.kind != "series" and solver.time_step * top > 0.05:
        out.append(
            Problem(
                "rig.solver.time_step",
                f"too long for {show_value(top)} Hz excitation: needs <= {0.05 / top:.3g} s "
                f"(20 steps per period) (got {show_value(solver.time_step)})",
            )
        )
    if solver.output_rate_hz * solver.time_step > 1.0 + 1e-9:
        out.append(
            Problem(
                "rig.solver.output_rate_hz",
                f"must be <= 1 / time_step = {1.0 / solver.time_step:.6g} Hz "
                f"(got {show_value(solver.output_rate_hz)})",
            )
        )
    return out


def _criteria_problems(config: Config) -> list[Problem]:
    """Per-mode limits must name a mode that an absorber targets."""
    if config.criteria is None:
        return []
    targeted = sorted({a.mode for a in config.absorbers})
    have = (
        f"absorbers target mode(s) {', '.join(str(m) for m in targeted)}"
        if targeted
        else "the file has no [[absorbers]]"
    )
    out: list[Problem] = []
    for key in ("min_attenuation_db", "min_worst_case_attenuation_db"):
        limit = getattr(config.criteria, key)
        if not isinstance(limit, dict):
            continue
        for mode in limit:
            if mode not in targeted:
                out.append(
                    Problem(f"criteria.{key}.{mode}", f"no absorber targets mode {mode} ({have})")
                )
    return out


NORMAL_LIMIT = 0.25  # relative normal scatter; factors are truncated at +-4 sigma (> 0)


def _sensitivity_problems(config: Config) -> list[Problem]:
    """Scatter distributions: exactly one kind each, factors that stay positive."""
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
