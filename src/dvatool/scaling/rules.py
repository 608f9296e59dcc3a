"""Similitude laws between a full-scale wheelset and its scaled roller-rig model (seed §5.1).

Same materials, geometry scaled by the length factor e, same linear speed V, forces scaled by
e² (same contact stress). Then a length scales as e, a mass as e³ (same density) and a time as e
(same speed over a length e), so a quantity of SI dimension m^a kg^b s^c scales as
e^(a + 3b + c) (physics.md §5): polar inertia kg m² -> e⁵, torsional stiffness N m/rad -> e³,
torsional damping N m s/rad -> e⁴, frequency -> 1/e, linear receptance m/N -> 1/e (seed Eq. 19).

:data:`SCALING_TABLE` is the ONE table giving the dimension (hence the power of e) of every
numeric key of the input file (``toml``), of the JSON results (``json``: ``dvatool design``
and ``dvatool modes`` with ``--format json``) and of the receptance CSV columns (``csv``). A
numeric key missing from it is an error, never left unscaled; ``tests/unit/test_scale_table.py``
walks the pydantic schema of :class:`dvatool.config.Config` and fails for any numeric key that
has no line here. To add a key: one line, ``Rule(scope, "section.list[].key", DIMENSION)``.

Key patterns: ``a.b`` nested tables, ``a[]`` every element of an array (of tables or of
numbers), ``a.*`` every value of a table with free keys (``shape = { wheel_left = 1.0 }``).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

from dvatool.io.problems import Problem, key_path
from dvatool.io.render import Column, Table

Scope = Literal["toml", "json", "csv"]
SCOPE_TEXT = {
    "toml": "input file (TOML)",
    "json": "results (JSON)",
    "csv": "receptance (CSV)",
}

# --------------------------------------------------------------------------------------------
# Dimensions
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Dimension:
    """A physical dimension by its SI base powers m^length kg^mass s^time.

    ``count`` marks integers that number things (elements, mode numbers): never scaled.
    """

    name: str
    unit: str
    length: int = 0
    mass: int = 0
    time: int = 0
    count: bool = False

    @property
    def exponent(self) -> int:
        """Power of e: length e, mass e³ (same density), time e (same speed). [-]"""
        return self.length + 3 * self.mass + self.time

    def factor(self, e: float) -> float:
        """The multiplier e^n of this dimension for length factor ``e``. [-]"""
        return float(e) ** self.exponent


LENGTH = Dimension("length", "m", length=1)
AREA = Dimension("area", "m²", length=2)
SECOND_MOMENT = Dimension("second moment of area", "m⁴", length=4)
MASS = Dimension("mass", "kg", mass=1)
MASS_PER_LENGTH = Dimension("mass per length", "kg/m", mass=1, length=-1)
INERTIA = Dimension("polar inertia", "kg m²", mass=1, length=2)
FREQUENCY = Dimension("frequency", "Hz", time=-1)
ANGULAR_SPEED = Dimension("rotational speed", "rad/s", time=-1)
TIME = Dimension("time", "s", time=1)
SPEED = Dimension("speed", "m/s", length=1, time=-1)
INVERSE_SPEED = Dimension("inverse speed", "s/m", length=-1, time=1)
FORCE = Dimension("force", "N", mass=1, length=1, time=-2)
TORQUE = Dimension("torque", "N m", mass=1, length=2, time=-2)
LINEAR_STIFFNESS = Dimension("linear stiffness", "N/m", mass=1, time=-2)
LINEAR_DAMPING = Dimension("linear damping", "N s/m", mass=1, time=-1)
TORSIONAL_STIFFNESS = Dimension("torsional stiffness", "N m/rad", mass=1, length=2, time=-2)
TORSIONAL_DAMPING = Dimension("torsional damping", "N m s/rad", mass=1, length=2, time=-1)
LINEAR_RECEPTANCE = Dimension("linear receptance", "m/N", mass=-1, time=2)
ROTATIONAL_RECEPTANCE = Dimension("rotational receptance", "rad/(N m)", mass=-1, length=-2, time=2)
MODULUS = Dimension("modulus, stress", "Pa", mass=1, length=-1, time=-2)
DENSITY = Dimension("density", "kg/m³", mass=1, length=-3)
RATIO = Dimension("dimensionless", "-")
SHAPE = Dimension("mode shape", "-")
DAMPING_RATIO = Dimension("damping ratio", "-")
LOSS_FACTOR = Dimension("loss factor", "-")
INERTIA_RATIO = Dimension("inertia ratio", "-")
ANGLE = Dimension("angle", "deg")
LEVEL = Dimension("level", "dB")
RELATIVE = Dimension("relative change (factor)", "-")
COUNT = Dimension("count, not scaled", "-", count=True)
BENDING_STIFFNESS = Dimension("bending stiffness EI", "N m²", mass=1, length=3, time=-2)
ROTARY_INERTIA_PER_LENGTH = Dimension("rotary inertia per length", "kg m", mass=1, length=1)
RATE = Dimension("rate (per day)", "1/day", time=-1)
WEAR_COEFFICIENT = Dimension("wear coefficient", "kg/J", length=-2, time=2)
H2_NORM = Dimension("band integral of |R|^2", "(m/N)² rad/s", mass=-2, time=3)
TEMPERATURE = Dimension("temperature (same conditions)", "°C")
# A material is the same at both scales (seed §5.1): its constants, including the frequencies
# and times of its viscoelastic curve, do not follow the geometry.
MATERIAL = Dimension("material property (same material)", "SI")

# --------------------------------------------------------------------------------------------
# The table (one line per key; keep it sorted by section)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Rule:
    """One key of a file and its dimension."""

    scope: Scope
    key: str
    dimension: Dimension


SCALING_TABLE: tuple[Rule, ...] = (
    # --- input file: [wheelset] -------------------------------------------------------------
    Rule("toml", "wheelset.rolling_radius", LENGTH),
    Rule("toml", "wheelset.modes[].frequency", FREQUENCY),
    Rule("toml", "wheelset.modes[].damping_ratio", DAMPING_RATIO),
    Rule("toml", "wheelset.modes[].modal_inertia", INERTIA),
    Rule("toml", "wheelset.modes[].shape.*", SHAPE),
    Rule("toml", "wheelset.stations[].inertia", INERTIA),
    Rule("toml", "wheelset.shafts[].length", LENGTH),
    Rule("toml", "wheelset.shafts[].diameter", LENGTH),
    Rule("toml", "wheelset.shafts[].bore", LENGTH),
    Rule("toml", "wheelset.shafts[].shear_modulus", MODULUS),
    Rule("toml", "wheelset.shafts[].density", DENSITY),
    Rule("toml", "wheelset.shafts[].elements", COUNT),
    Rule("toml", "wheelset.damping.ratio", DAMPING_RATIO),
    Rule("toml", "wheelset.damping.ratios[]", DAMPING_RATIO),
    # --- input file: [[absorbers]] ------------------------------------------------------------
    Rule("toml", "absorbers[].mode", COUNT),
    Rule("toml", "absorbers[].inertia_ratio", INERTIA_RATIO),
    Rule("toml", "absorbers[].inertia", INERTIA),
    Rule("toml", "absorbers[].stiffness", TORSIONAL_STIFFNESS),
    Rule("toml", "absorbers[].damping", TORSIONAL_DAMPING),
    Rule("toml", "absorbers[].loss_factor", LOSS_FACTOR),
    Rule("toml", "absorbers[].robust.frequency_scatter", RATIO),
    # --- input file: [absorbers.ring] (rings, docs/ring.md) ----------------------------------
    Rule("toml", "absorbers[].ring.axle_radius", LENGTH),
    Rule("toml", "absorbers[].ring.max_outer_radius", LENGTH),
    Rule("toml", "absorbers[].ring.max_width", LENGTH),
    Rule("toml", "absorbers[].ring.layer_thickness[]", LENGTH),
    Rule("toml", "absorbers[].ring.temperature", TEMPERATURE),
    Rule("toml", "absorbers[].ring.temperature_range[]", TEMPERATURE),
    Rule("toml", "absorbers[].ring.temperature_points", COUNT),
    # --- input file: [materials.NAME] (material data: never scaled) ---------------------------
    Rule("toml", "materials.*.density", MATERIAL),
    Rule("toml", "materials.*.shear_modulus", MATERIAL),
    Rule("toml", "materials.*.loss_factor", MATERIAL),
    Rule("toml", "materials.*.fractional_zener.relaxed_modulus", MATERIAL),
    Rule("toml", "materials.*.fractional_zener.unrelaxed_modulus", MATERIAL),
    Rule("toml", "materials.*.fractional_zener.relaxation_time", MATERIAL),
    Rule("toml", "materials.*.fractional_zener.order", MATERIAL),
    Rule("toml", "materials.*.prony.long_term_modulus", MATERIAL),
    Rule("toml", "materials.*.prony.moduli[]", MATERIAL),
    Rule("toml", "materials.*.prony.times[]", MATERIAL),
    Rule("toml", "materials.*.table.frequency_hz[]", MATERIAL),
    Rule("toml", "materials.*.table.storage_modulus[]", MATERIAL),
    Rule("toml", "materials.*.table.loss_factor[]", MATERIAL),
    Rule("toml", "materials.*.shift.reference_temperature", MATERIAL),
    Rule("toml", "materials.*.shift.c1", MATERIAL),
    Rule("toml", "materials.*.shift.c2", MATERIAL),
    Rule("toml", "materials.*.shift.activation_energy", MATERIAL),
    Rule("toml", "materials.*.frequency_range_hz[]", MATERIAL),
    Rule("toml", "materials.*.temperature_range[]", MATERIAL),
    # --- input file: corrugation sections (docs/corrugation.md) ------------------------------
    Rule("toml", "operation.speed", SPEED),
    Rule("toml", "operation.wheel_load", FORCE),
    Rule("toml", "operation.creepage", RATIO),
    Rule("toml", "contact.rail_crown_radius", LENGTH),
    Rule("toml", "contact.wheel_profile_radius", LENGTH),
    Rule("toml", "contact.youngs_modulus", MODULUS),
    Rule("toml", "contact.poisson_ratio", RATIO),
    Rule("toml", "contact.stiffness", LINEAR_STIFFNESS),
    Rule("toml", "contact.half_width", LENGTH),
    Rule("toml", "contact.rolling_semi_axis", LENGTH),
    Rule("toml", "creep.friction", RATIO),
    Rule("toml", "creep.c11", RATIO),
    Rule("toml", "creep.falling_friction_ratio", RATIO),
    Rule("toml", "creep.falling_friction_rate", INVERSE_SPEED),
    Rule("toml", "creep.adhesion_reduction", RATIO),
    Rule("toml", "creep.slip_reduction", RATIO),
    Rule("toml", "vehicle.unsprung_mass", MASS),
    Rule("toml", "vehicle.primary_stiffness", LINEAR_STIFFNESS),
    Rule("toml", "vehicle.primary_damping", LINEAR_DAMPING),
    Rule("toml", "track.rail_mass", MASS_PER_LENGTH),
    Rule("toml", "track.bending_stiffness", BENDING_STIFFNESS),
    Rule("toml", "track.axial_stiffness", FORCE),
    Rule("toml", "track.shear_stiffness", FORCE),
    Rule("toml", "track.rotary_inertia", ROTARY_INERTIA_PER_LENGTH),
    Rule("toml", "track.pad_stiffness", LINEAR_STIFFNESS),
    Rule("toml", "track.pad_loss_factor", LOSS_FACTOR),
    Rule("toml", "track.sleeper_mass", MASS),
    Rule("toml", "track.sleeper_spacing", LENGTH),
    Rule("toml", "track.ballast_stiffness", LINEAR_STIFFNESS),
    Rule("toml", "track.ballast_loss_factor", LOSS_FACTOR),
    Rule("toml", "track.longitudinal_pad_stiffness", LINEAR_STIFFNESS),
    Rule("toml", "track.longitudinal_pad_loss_factor", LOSS_FACTOR),
    Rule("toml", "wear.coefficient", WEAR_COEFFICIENT),
    Rule("toml", "wear.rail_density", DENSITY),
    Rule("toml", "wear.initial_amplitude", LENGTH),
    Rule("toml", "wear.grinding_amplitude", LENGTH),
    Rule("toml", "wear.axles_per_day", RATE),
    # --- input file: [rig] (dvatool simulate) -------------------------------------------------
    Rule("toml", "rig.speed", SPEED),
    Rule("toml", "rig.wheel_load", FORCE),
    Rule("toml", "rig.wheel_loads[]", FORCE),
    Rule("toml", "rig.conicity", RATIO),
    Rule("toml", "rig.lateral_offset", LENGTH),
    Rule("toml", "rig.lateral_force", FORCE),
    Rule("toml", "rig.lateral_stiffness", LINEAR_STIFFNESS),
    Rule("toml", "rig.rolling_radii[]", LENGTH),
    Rule("toml", "rig.creep_coefficient", FORCE),
    Rule("toml", "rig.relaxation_length", LENGTH),
    Rule("toml", "rig.excitation.amplitude", FORCE),
    Rule("toml", "rig.excitation.start_frequency_hz", FREQUENCY),
    Rule("toml", "rig.excitation.stop_frequency_hz", FREQUENCY),
    Rule("toml", "rig.excitation.frequency_hz", FREQUENCY),
    Rule("toml", "rig.excitation.duration", TIME),
    Rule("toml", "rig.solver.time_step", TIME),
    Rule("toml", "rig.solver.output_rate_hz", FREQUENCY),
    # --- input file: [criteria] (dvatool batch, docs/ci.md) --------------------------------
    Rule("toml", "criteria.min_attenuation_db", LEVEL),
    Rule("toml", "criteria.min_attenuation_db.*", LEVEL),
    Rule("toml", "criteria.min_worst_case_attenuation_db", LEVEL),
    Rule("toml", "criteria.min_worst_case_attenuation_db.*", LEVEL),
    Rule("toml", "criteria.min_yield", RATIO),
    Rule("toml", "criteria.max_ring_outer_radius", LENGTH),
    # --- input file: [sensitivity] ------------------------------------------------------------
    Rule("toml", "sensitivity.threshold_db", LEVEL),
    Rule("toml", "sensitivity.samples", COUNT),
    Rule("toml", "sensitivity.seed", COUNT),
    Rule("toml", "sensitivity.scatter.inertia.normal", RELATIVE),
    Rule("toml", "sensitivity.scatter.inertia.uniform", RELATIVE),
    Rule("toml", "sensitivity.scatter.inertia.uniform[]", RELATIVE),
    Rule("toml", "sensitivity.scatter.stiffness.normal", RELATIVE),
    Rule("toml", "sensitivity.scatter.stiffness.uniform", RELATIVE),
    Rule("toml", "sensitivity.scatter.stiffness.uniform[]", RELATIVE),
    Rule("toml", "sensitivity.scatter.damping.normal", RELATIVE),
    Rule("toml", "sensitivity.scatter.damping.uniform", RELATIVE),
    Rule("toml", "sensitivity.scatter.damping.uniform[]", RELATIVE),
    Rule("toml", "sensitivity.scatter.frequency.normal", RELATIVE),
    Rule("toml", "sensitivity.scatter.frequency.uniform", RELATIVE),
    Rule("toml", "sensitivity.scatter.frequency.uniform[]", RELATIVE),
    Rule("toml", "sensitivity.scatter.host_damping.normal", RELATIVE),
    Rule("toml", "sensitivity.scatter.host_damping.uniform", RELATIVE),
    Rule("toml", "sensitivity.scatter.host_damping.uniform[]", RELATIVE),
    Rule("toml", "sensitivity.scatter.temperature.normal", TEMPERATURE),
    Rule("toml", "sensitivity.scatter.temperature.uniform", TEMPERATURE),
    Rule("toml", "sensitivity.scatter.temperature.uniform[]", TEMPERATURE),
    # --- results: dvatool design --format json ------------------------------------------------
    Rule("json", "rolling_radius", LENGTH),
    Rule("json", "modes[].index", COUNT),
    Rule("json", "modes[].frequency_hz", FREQUENCY),
    Rule("json", "modes[].damping_ratio", DAMPING_RATIO),
    Rule("json", "modes[].band_hz[]", FREQUENCY),
    Rule("json", "modes[].peak_without", LINEAR_RECEPTANCE),
    Rule("json", "modes[].peak_frequency_without_hz", FREQUENCY),
    Rule("json", "modes[].peak_with", LINEAR_RECEPTANCE),
    Rule("json", "modes[].peak_frequency_with_hz", FREQUENCY),
    Rule("json", "modes[].attenuation_db", LEVEL),
    Rule("json", "absorbers[].mode", COUNT),
    Rule("json", "absorbers[].mode_frequency_hz", FREQUENCY),
    Rule("json", "absorbers[].effective_inertia", INERTIA),
    Rule("json", "absorbers[].inertia_ratio", INERTIA_RATIO),
    Rule("json", "absorbers[].inertia", INERTIA),
    Rule("json", "absorbers[].tuned_frequency_hz", FREQUENCY),
    Rule("json", "absorbers[].stiffness", TORSIONAL_STIFFNESS),
    Rule("json", "absorbers[].damping", TORSIONAL_DAMPING),
    Rule("json", "absorbers[].damping_ratio", DAMPING_RATIO),
    Rule("json", "absorbers[].loss_factor", LOSS_FACTOR),
    # optimised absorbers (docs/optimisation.md)
    Rule("json", "absorbers[].objective_peak", LINEAR_RECEPTANCE),
    Rule("json", "absorbers[].objective_h2", H2_NORM),
    Rule("json", "absorbers[].objective_db", LEVEL),
    Rule("json", "absorbers[].objective_equal_peak_db", LEVEL),
    Rule("json", "absorbers[].evaluations", COUNT),
    Rule("json", "absorbers[].attenuation_db", LEVEL),
    Rule("json", "absorbers[].attenuation_equal_peak_db", LEVEL),
    Rule("json", "absorbers[].attenuation_gain_db", LEVEL),
    Rule("json", "absorbers[].frequency_scatter", RATIO),
    Rule("json", "absorbers[].attenuation_nominal_db", LEVEL),
    Rule("json", "absorbers[].attenuation_worst_db", LEVEL),
    Rule("json", "absorbers[].attenuation_worst_equal_peak_db", LEVEL),
    Rule("json", "absorbers[].loss_factor_given", LOSS_FACTOR),
    Rule("json", "absorbers[].loss_factor_needed", LOSS_FACTOR),
    Rule("json", "absorbers[].attenuation_unconstrained_db", LEVEL),
    Rule("json", "absorbers[].attenuation_lost_db", LEVEL),
    # --- results: dvatool modes --format json -------------------------------------------------
    Rule("json", "modes[].modal_inertia", INERTIA),
    Rule("json", "modes[].shape.*", SHAPE),
    Rule("json", "modes[].effective_inertia.*", INERTIA),
    # --- results: receptance.csv of dvatool design --out (column names) -----------------------
    Rule("csv", "frequency_hz", FREQUENCY),
    Rule("csv", "magnitude_without_m_per_n", LINEAR_RECEPTANCE),
    Rule("csv", "phase_without_deg", ANGLE),
    Rule("csv", "magnitude_with_m_per_n", LINEAR_RECEPTANCE),
    Rule("csv", "phase_with_deg", ANGLE),
)

# JSON keys holding provenance, copied (and replaced) rather than scaled.
PROVENANCE_KEY = "scaling"

# --------------------------------------------------------------------------------------------
# Key patterns
# --------------------------------------------------------------------------------------------

ITEM = "[]"  # one segment: any element of an array
ANY = "*"  # one segment: any key of a free-keyed table


def pattern_segments(pattern: str) -> tuple[str, ...]:
    """``"wheelset.modes[].shape.*"`` -> ``("wheelset", "modes", "[]", "shape", "*")``."""
    out: list[str] = []
    for part in pattern.split("."):
        name = part.partition("[")[0]
        if name:
            out.append(name)
        out.extend(ITEM for _ in range(part.count(ITEM)))
    return tuple(out)


def pattern_text(segments: Sequence[str]) -> str:
    """Inverse of :func:`pattern_segments`."""
    out = ""
    for s in segments:
        out += ITEM if s == ITEM else ("." if out else "") + s
    return out


def _matches(pattern: tuple[str, ...], location: tuple[Any, ...]) -> bool:
    if len(pattern) != len(location):
        return False
    for p, loc in zip(pattern, location, strict=True):
        if isinstance(loc, int):
            if p != ITEM:
                return False
        elif p not in (ANY, loc):
            return False
    return True


@dataclass(frozen=True)
class ScalingTable:
    """Rules of one scope, looked up by a concrete location (keys and array indices)."""

    rules: tuple[Rule, ...]

    def __post_init__(self) -> None:
        seen: dict[tuple[str, str], Rule] = {}
        for rule in self.rules:
            if (rule.scope, rule.key) in seen:
                raise ValueError(f"scaling table: {rule.scope} key {rule.key!r} twice")
            seen[rule.scope, rule.key] = rule

    def scope(self, scope: Scope) -> ScalingTable:
        return ScalingTable(tuple(r for r in self.rules if r.scope == scope))

    @cached_property
    def _segments(self) -> list[tuple[tuple[str, ...], Rule]]:
        # exact keys before "*" patterns, so that an exact key wins
        pairs = [(pattern_segments(r.key), r) for r in self.rules]
        return sorted(pairs, key=lambda pr: pr[0].count(ANY))

    def lookup(self, location: tuple[Any, ...]) -> Rule | None:
        """The rule of a location such as ``("wheelset", "modes", 1, "frequency")``."""
        for segments, rule in self._segments:
            if _matches(segments, location):
                return rule
        return None


TABLE = ScalingTable(SCALING_TABLE)

# --------------------------------------------------------------------------------------------
# Scaling documents
# --------------------------------------------------------------------------------------------


def is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def numeric_leaves(tree: Any, location: tuple[Any, ...] = ()) -> Iterator[tuple[tuple, Any]]:
    """Every numeric leaf of a nested dict/list document with its location."""
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from numeric_leaves(value, (*location, key))
    elif isinstance(tree, list | tuple):
        for i, value in enumerate(tree):
            yield from numeric_leaves(value, (*location, i))
    elif is_number(tree):
        yield location, tree


def check_factor(factor: float) -> float:
    """The length factor e, a finite number > 0. [-]"""
    if not is_number(factor) or not math.isfinite(factor) or factor <= 0.0:
        raise ValueError(f"the length factor must be a finite number > 0 (got {factor!r})")
    return float(factor)


def scale_value(value: int | float, dimension: Dimension, factor: float) -> int | float:
    """``value * e^n`` to 15 significant digits; counts and dimensionless values are returned
    unchanged (type kept)."""
    if dimension.exponent == 0:
        return value
    # 15 significant digits: readable files (0.225, not 0.22499999999999998), and still
    # 1e-15 relative, far inside the 1e-12 of a round trip
    return float(f"{float(value) * dimension.factor(factor):.15g}")


def scale_tree(
    tree: Any, factor: float, table: ScalingTable, location: tuple[Any, ...] = ()
) -> tuple[Any, list[Problem]]:
    """A copy of a nested dict/list document with every numeric leaf scaled by its rule.

    Returns the copy and one :class:`Problem` per numeric leaf that has no rule or whose scaled
    value under- or overflows (the copy must then not be used). Strings, booleans and None are
    copied unchanged.
    """
    problems: list[Problem] = []

    def walk(node: Any, loc: tuple[Any, ...]) -> Any:
        if isinstance(node, dict):
            return {k: walk(v, (*loc, k)) for k, v in node.items()}
        if isinstance(node, list | tuple):
            return [walk(v, (*loc, i)) for i, v in enumerate(node)]
        if not is_number(node):
            return node
        rule = table.lookup(loc)
        if rule is None:
            problems.append(
                Problem(key_path(loc), "no scaling exponent for this key (dvatool scale --explain)")
            )
            return node
        scaled = scale_value(node, rule.dimension, factor)
        if not math.isfinite(scaled) or (scaled == 0.0) != (node == 0):
            problems.append(
                Problem(
                    key_path(loc),
                    f"{node!r} x e^{rule.dimension.exponent} is out of floating-point range "
                    f"(got {scaled!r})",
                )
            )
        return scaled

    return walk(tree, location), problems


def _needs_scaling(tree: Any, table: ScalingTable, location: tuple[Any, ...]) -> bool:
    for loc, value in numeric_leaves(tree, location):
        rule = table.lookup(loc)
        if value != 0 and (rule is None or rule.dimension.exponent != 0):
            return True
    return False


def with_dimensional_defaults(
    raw: Any, full: Any, table: ScalingTable, location: tuple[Any, ...] = ()
) -> Any:
    """``raw`` plus every key of ``full`` it omits whose value would scale.

    ``raw`` is the document as written, ``full`` the same document with the schema's defaults
    filled in. A default that scales (a non-zero length, say) must be written out in the scaled
    file, otherwise the scaled file would silently get the full-scale default back.
    """
    if isinstance(raw, dict) and isinstance(full, dict):
        out = dict(raw)
        for key, value in full.items():
            loc = (*location, key)
            if key not in raw:
                if _needs_scaling(value, table, loc):
                    out[key] = value
            else:
                out[key] = with_dimensional_defaults(raw[key], value, table, loc)
        return out
    if isinstance(raw, list) and isinstance(full, list | tuple) and len(raw) == len(full):
        return [
            with_dimensional_defaults(r, f, table, (*location, i))
            for i, (r, f) in enumerate(zip(raw, full, strict=True))
        ]
    return raw


def mismatches(
    expected: Any, actual: Any, *, rtol: float = 1e-12, location: tuple[Any, ...] = ()
) -> list[str]:
    """Key paths where two documents' numeric leaves differ by more than ``rtol``."""
    a = dict(numeric_leaves(expected, location))
    b = dict(numeric_leaves(actual, location))
    out = []
    for loc in sorted(set(a) | set(b), key=str):
        if loc not in a or loc not in b:
            out.append(key_path(loc))
        elif not math.isclose(a[loc], b[loc], rel_tol=rtol, abs_tol=0.0):
            out.append(key_path(loc))
    return out


# --------------------------------------------------------------------------------------------
# Whole files: input configs, JSON results, receptance CSV
# --------------------------------------------------------------------------------------------


def scale_config_document(
    raw: dict[str, Any], factor: float, *, file: str = "<config>"
) -> dict[str, Any]:
    """A validated input document scaled by the length factor ``factor`` (seed §5.1).

    ``raw`` is the parsed TOML as written; the result keeps its keys (plus any schema default
    that scales, written out) with every numeric value multiplied by e^n. The input is validated
    first and the result too, and the result is checked key by key against the scaled
    validated model. Raises :class:`~dvatool.config.ConfigError` on bad input.
    """
    from dvatool.config import parse_config
    from dvatool.io.problems import ConfigError

    e = check_factor(factor)
    config = parse_config(raw, file)
    if config.track is not None:
        raw = expand_named_rail(raw)
        config = parse_config(raw, file)
    table = TABLE.scope("toml")
    full = config.model_dump(mode="python", exclude_none=True)
    scaled, problems = scale_tree(with_dimensional_defaults(raw, full, table), e, table)
    if problems:
        raise ConfigError(file, problems)
    scaled_config = parse_config(scaled, f"{file} scaled by e = {e:g}")
    expected, _ = scale_tree(full, e, table)
    actual = scaled_config.model_dump(mode="python", exclude_none=True)
    bad = mismatches(expected, actual, rtol=1e-12)
    if bad:  # a bug in this module, not in the input; still no traceback
        raise ConfigError(
            file, [Problem(p, "scaled value differs from the scaled model") for p in bad]
        )
    return scaled


def expand_named_rail(raw: dict[str, Any]) -> dict[str, Any]:
    """Replace ``track.rail = "UIC60"`` (or the default rail) by its explicit section properties.

    A named rail stands for full-scale dimensional values (mass per length, EI, EA, kappa G A,
    rho I) that no key carries, so it cannot be scaled by name: the scaled file gets the
    properties written out (keeping any the user gave) and no name.
    """
    from dvatool.corrugation.track import rail_section

    track = dict(raw.get("track") or {})
    name = track.pop("rail", "UIC60")
    if name is None:
        return raw
    base = rail_section(name, timoshenko=True)
    named = {
        "rail_mass": base.mass,
        "bending_stiffness": base.bending_stiffness,
        "axial_stiffness": base.axial_stiffness,
        "shear_stiffness": base.shear_stiffness,
        "rotary_inertia": base.rotary_inertia,
    }
    for key, value in named.items():
        track.setdefault(key, value)
    return {**raw, "track": track}


def scale_result_document(
    data: Any, factor: float, *, file: str = "<results>", source: str = ""
) -> dict[str, Any]:
    """A JSON result (``dvatool design`` / ``dvatool modes``) scaled by ``factor``.

    Every numeric value must have a rule of scope ``json``; the ``scaling`` entry records the
    source and the factor (it replaces that of an already scaled file).
    """
    from dvatool.io.problems import ConfigError

    e = check_factor(factor)
    if not isinstance(data, dict):
        raise ConfigError(file, [Problem("", "expected a JSON object (a dvatool result)")])
    body = {k: v for k, v in data.items() if k != PROVENANCE_KEY}
    scaled, problems = scale_tree(body, e, TABLE.scope("json"))
    if problems:
        raise ConfigError(file, problems)
    scaled[PROVENANCE_KEY] = {"source": source or file, "length_factor": e}
    return scaled


def scale_csv_text(text: str, factor: float, *, file: str = "<csv>", source: str = "") -> str:
    """A CSV table with a header row (``receptance.csv``) scaled column by column.

    Lines starting with ``#`` are dropped and replaced by one provenance comment line. Columns
    of text are copied; a numeric column without a rule is an error.
    """
    import csv
    import io

    from dvatool.io.problems import ConfigError

    e = check_factor(factor)
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise ConfigError(file, [Problem("", "no header row")])
    header, body = rows[0], rows[1:]
    table = TABLE.scope("csv")
    rules = [table.lookup((name,)) for name in header]
    if all(rule is None for rule in rules):
        known = ", ".join(r.key for r in table.rules)
        raise ConfigError(
            file,
            [Problem("", f"not a receptance table (columns {known}); scale the JSON results")],
        )
    problems = [
        Problem(f"column {name!r}", "no scaling exponent for this column (dvatool scale --explain)")
        for i, (name, rule) in enumerate(zip(header, rules, strict=True))
        if rule is None and any(_is_float(row[i]) for row in body if i < len(row))
    ]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    for number, row in enumerate(body, start=1):
        if len(row) != len(header):
            problems.append(
                Problem(f"data row {number}", f"{len(row)} cells for {len(header)} columns")
            )
            continue
        cells = []
        for name, rule, cell in zip(header, rules, row, strict=True):
            if rule is None or cell.strip() == "":
                cells.append(cell)
                continue
            try:
                value = float(cell)
            except ValueError:
                where = f"data row {number}, column {name!r}"
                problems.append(Problem(where, f"not a number ({cell!r})"))
                continue
            cells.append(repr(float(scale_value(value, rule.dimension, e))))
        writer.writerow(cells)
    if problems:
        raise ConfigError(file, problems)
    return f"# {provenance_text(source or file, e)}\n" + out.getvalue()


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def provenance_text(source: str, factor: float) -> str:
    return f"scaled by dvatool scale from {source}, length factor e = {factor:g}"


# --------------------------------------------------------------------------------------------
# The table as a result (dvatool scale --explain)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ScalingReport:
    """The scaling table: key, dimension, unit, power of e and, for a given e, the factor."""

    table: ScalingTable = TABLE
    factor: float | None = None

    def records(self) -> list[dict[str, Any]]:
        return [
            {
                "file": r.scope,
                "key": r.key,
                "dimension": r.dimension.name,
                "unit": r.dimension.unit,
                "exponent": r.dimension.exponent,
                "factor": None if self.factor is None else r.dimension.factor(self.factor),
            }
            for r in self.table.rules
        ]

    def payload(self) -> dict[str, Any]:
        return {"length_factor": self.factor, "keys": self.records()}

    def tables(self) -> list[Table]:
        columns = [
            Column("key", "key", "s"),
            Column("dimension", "dimension", "s"),
            Column("unit", "unit", "s"),
            Column("exponent", "power of e", "d"),
        ]
        if self.factor is not None:
            columns.append(Column("factor", f"factor (e = {self.factor:g})", ".6g"))
        records = self.records()
        notes = [
            "value_scaled = value x e^n (physics.md §5, seed §5.1): lengths e, masses e³, "
            "times e; same materials, same speed V, forces e².",
            "count: whole numbers (mode numbers, elements), never scaled.",
        ]
        out = []
        for scope, title in SCOPE_TEXT.items():
            rows = [r for r in records if r["file"] == scope]
            if rows:
                out.append(
                    Table(
                        f"Scaling exponents: {title}",
                        columns,
                        rows,
                        name=f"scaling_{scope}",
                        notes=notes if scope == "csv" else (),
                    )
                )
        return out
