"""The scaling table: the dimension, hence the power of e, of every numeric key (seed §5.1).

Same materials, geometry scaled by the length factor e, same linear speed V, forces scaled by
e² (same contact stress). Then a length scales as e, a mass as e³ (same density) and a time as e
(same speed over a length e), so a quantity of SI dimension m^a kg^b s^c scales as
e^(a + 3b + c) (physics.md §5): polar inertia kg m² -> e⁵, torsional stiffness N m/rad -> e³,
torsional damping N m s/rad -> e⁴, frequency -> 1/e, linear receptance m/N -> 1/e (seed Eq. 19).
The dimensions are those of :mod:`dvatool.units`; :mod:`dvatool.scaling.scale` applies the table
to documents and :mod:`dvatool.scaling.report` prints it (``dvatool scale --explain``).

:data:`SCALING_TABLE` is the ONE table giving the dimension (hence the power of e) of every
numeric key of the input file (``toml``), of the JSON results (``json``: ``dvatool design``
and ``dvatool modes`` with ``--format json``) and of the CSV columns (``csv``: receptance tables,
roughness files). A numeric key missing from it is an error, never left unscaled. Its input half
is derived from the schema: each numeric field of :class:`dvatool.config.Config` declares its
:class:`~dvatool.units.Quantity` on the field (docs/architecture.md "Field metadata"), and
``tests/unit/test_field_metadata.py`` fails for a field that declares none. The result halves
are :data:`RESULT_RULES` here: to add a result key, one line, ``Rule(scope, "list[].key",
DIMENSION)``.

Key patterns: ``a.b`` nested tables, ``a[]`` every element of an array (of tables or of
numbers), ``a.*`` every value of a table with free keys (``shape = { wheel_left = 1.0 }``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property
from typing import Any, Literal

from dvatool.io.fields import (
    ANY,
    ITEM,
    KeyIndex,
    field_quantities,
    pattern_segments,
    pattern_text,
)
from dvatool.units import (
    ANGLE,
    ANGULAR_SPEED,
    COUNT,
    DAMPING_RATIO,
    FORCE,
    FREQUENCY,
    H2_NORM,
    INERTIA,
    INERTIA_RATIO,
    INVERSE_INERTIA,
    LENGTH,
    LEVEL,
    LINEAR_RECEPTANCE,
    LOSS_FACTOR,
    MASS,
    RATIO,
    ROTATIONAL_RECEPTANCE,
    ROUGHNESS_LEVEL,
    SHAPE,
    SPEED,
    TIME,
    TORSIONAL_DAMPING,
    TORSIONAL_STIFFNESS,
    Dimension,
)

Scope = Literal["toml", "json", "csv"]
SCOPE_TEXT = {
    "toml": "input file (TOML)",
    "json": "results (JSON)",
    "csv": "receptance or roughness (CSV)",
}

# --------------------------------------------------------------------------------------------
# The table: the input half from the schema's field metadata, the results' one line per key
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Rule:
    """One key of a file and its dimension."""

    scope: Scope
    key: str
    dimension: Dimension


ROTATION_PER_DEFLECTION = Dimension("rotation per deflection", "1/m", length=-1)  # bending

RESULT_RULES: tuple[Rule, ...] = (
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
    Rule("json", "modes[].band_max_without", LINEAR_RECEPTANCE),
    Rule("json", "modes[].band_max_frequency_without_hz", FREQUENCY),
    Rule("json", "modes[].band_max_with", LINEAR_RECEPTANCE),
    Rule("json", "modes[].band_max_frequency_with_hz", FREQUENCY),
    Rule("json", "modes[].band_max_attenuation_db", LEVEL),
    Rule("json", "station_positions_m.*", LENGTH),  # dvatool modes --bending
    Rule("json", "wheelset_mass", MASS),
    Rule("json", "bending_modes[].index", COUNT),
    Rule("json", "bending_modes[].frequency_hz", FREQUENCY),
    Rule("json", "bending_modes[].symmetry_index", RATIO),
    Rule("json", "bending_modes[].modal_mass", MASS),
    Rule("json", "bending_modes[].shape.*", SHAPE),
    Rule("json", "bending_modes[].rotation.*", ROTATION_PER_DEFLECTION),
    Rule("json", "stations[].modes[].index", COUNT),
    Rule("json", "stations[].modes[].frequency_hz", FREQUENCY),
    Rule("json", "stations[].modes[].damping_ratio", DAMPING_RATIO),
    Rule("json", "stations[].modes[].band_hz[]", FREQUENCY),
    Rule("json", "stations[].modes[].peak_without", LINEAR_RECEPTANCE),
    Rule("json", "stations[].modes[].peak_frequency_without_hz", FREQUENCY),
    Rule("json", "stations[].modes[].peak_with", LINEAR_RECEPTANCE),
    Rule("json", "stations[].modes[].peak_frequency_with_hz", FREQUENCY),
    Rule("json", "stations[].modes[].attenuation_db", LEVEL),
    Rule("json", "stations[].modes[].band_max_without", LINEAR_RECEPTANCE),
    Rule("json", "stations[].modes[].band_max_frequency_without_hz", FREQUENCY),
    Rule("json", "stations[].modes[].band_max_with", LINEAR_RECEPTANCE),
    Rule("json", "stations[].modes[].band_max_frequency_with_hz", FREQUENCY),
    Rule("json", "stations[].modes[].band_max_attenuation_db", LEVEL),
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
    # --- results: dvatool place --format json (docs/placement.md) -----------------------------
    Rule("json", "absorbers[].candidates[].effective_inertia", INERTIA),
    Rule("json", "absorbers[].candidates[].inertia", INERTIA),
    Rule("json", "absorbers[].candidates[].inertia_ratio", INERTIA_RATIO),
    Rule("json", "absorbers[].candidates[].tuned_frequency_hz", FREQUENCY),
    Rule("json", "absorbers[].candidates[].stiffness", TORSIONAL_STIFFNESS),
    Rule("json", "absorbers[].candidates[].damping", TORSIONAL_DAMPING),
    Rule("json", "absorbers[].candidates[].attenuation_db.*", LEVEL),
    Rule("json", "absorbers[].candidates[].worst_attenuation_db", LEVEL),
    Rule("json", "absorbers[].candidates[].change_db.*", LEVEL),
    Rule("json", "absorbers[].candidates[].by_station.*.*", LEVEL),
    Rule("json", "absorbers[].candidates[].evaluations", COUNT),
    Rule("json", "best_combination.attenuation_db.*", LEVEL),
    Rule("json", "best_combination.worst_attenuation_db", LEVEL),
    Rule("json", "best_combination.combinations", COUNT),
    Rule("json", "best_combination.evaluated", COUNT),
    # --- results: dvatool modes --format json -------------------------------------------------
    Rule("json", "modes[].modal_inertia", INERTIA),
    Rule("json", "modes[].shape.*", SHAPE),
    Rule("json", "modes[].effective_inertia.*", INERTIA),
    # --- results: dvatool simulate --format json (docs/simulate.md) --------------------------
    Rule("json", "peak_without", RATIO),  # |FFT| of rad/s over Hz: rad
    Rule("json", "peak_with", RATIO),
    Rule("json", "peak_ratio", RATIO),
    Rule("json", "linear_peak_ratio", RATIO),
    Rule("json", "peak_ratio_cap", RATIO),
    Rule("json", "contact_damping_ratio", DAMPING_RATIO),
    Rule("json", "bound_creep_slope_over_force", RATIO),
    Rule("json", "first_torsion_damping_ratio", DAMPING_RATIO),
    Rule("json", "first_torsion_coupled_frequency_hz", FREQUENCY),
    Rule("json", "limit_cycle_area_without", FORCE),  # creepage x force
    Rule("json", "limit_cycle_area_with", FORCE),
    Rule("json", "limit_cycle_area_ratio", RATIO),
    Rule("json", "creepage_peak_frequency_hz", FREQUENCY),
    Rule("json", "first_torsion_frequency_hz", FREQUENCY),
    Rule("json", "speed", SPEED),
    Rule("json", "rolling_radii[]", LENGTH),
    Rule("json", "lateral_offset", LENGTH),
    Rule("json", "lateral_force", FORCE),
    Rule("json", "load_transfer", FORCE),
    Rule("json", "wall_time_s", COUNT),  # the computer's time, not the rig's: never scaled
    Rule("json", "cases[].reference_speed", ANGULAR_SPEED),
    Rule("json", "cases[].creepage_shaker", RATIO),
    Rule("json", "cases[].creepage_other", RATIO),
    Rule("json", "cases[].adhesion_imbalance", RATIO),
    Rule("json", "cases[].contact_damping_ratio", DAMPING_RATIO),
    Rule("json", "cases[].minimum_contact_damping", TORSIONAL_DAMPING),
    Rule("json", "cases[].minimum_contact_damping_ratio", DAMPING_RATIO),
    Rule("json", "cases[].peak", RATIO),
    Rule("json", "cases[].peak_frequency_hz", FREQUENCY),
    Rule("json", "cases[].limit_cycle_area", FORCE),
    Rule("json", "cases[].creepage_peak_frequency_hz", FREQUENCY),
    Rule("json", "cases[].steps", COUNT),
    Rule("json", "cases[].time_step", TIME),
    Rule("json", "cases[].contacts[].normal_force", FORCE),
    Rule("json", "cases[].contacts[].rolling_radius", LENGTH),
    Rule("json", "cases[].contacts[].creepage", RATIO),
    Rule("json", "cases[].contacts[].lateral_creepage", RATIO),
    Rule("json", "cases[].contacts[].creep_force", FORCE),
    Rule("json", "cases[].contacts[].lateral_creep_force", FORCE),
    Rule("json", "cases[].contacts[].friction_coefficient", RATIO),
    Rule("json", "cases[].contacts[].creep_slope", FORCE),
    Rule("json", "cases[].contacts[].creep_slope_over_force", RATIO),
    Rule("json", "cases[].contacts[].contact_damping", TORSIONAL_DAMPING),
    Rule("json", "cases[].contacts[].load_slope", RATIO),
    Rule("json", "cases[].contacts[].creep_jacobian[][]", FORCE),
    # --- results: dvatool design with [[measurements]] (docs/measurements.md) ------------------
    Rule("json", "measured_attenuation_db.*", LEVEL),
    Rule("json", "measured[].index", COUNT),
    Rule("json", "measured[].band_hz[]", FREQUENCY),
    Rule("json", "measured[].peak_without", LINEAR_RECEPTANCE),
    Rule("json", "measured[].peak_frequency_without_hz", FREQUENCY),
    Rule("json", "measured[].peak_with", LINEAR_RECEPTANCE),
    Rule("json", "measured[].peak_frequency_with_hz", FREQUENCY),
    Rule("json", "measured[].measured_attenuation_db", LEVEL),
    Rule("json", "measured[].attenuation_db", LEVEL),
    # --- results: dvatool identify --format json ----------------------------------------------
    Rule("json", "stable_poles[].frequency_hz", FREQUENCY),
    Rule("json", "stable_poles[].damping_ratio", DAMPING_RATIO),
    Rule("json", "stable_poles[].orders", COUNT),
    Rule("json", "fit_quality.residual_db_rms", LEVEL),
    Rule("json", "fit_quality.noise_db_rms", LEVEL),
    Rule("json", "fit_quality.ratio", RATIO),
    Rule("json", "measurements[].fit_quality.residual_db_rms", LEVEL),
    Rule("json", "measurements[].fit_quality.noise_db_rms", LEVEL),
    Rule("json", "measurements[].fit_quality.ratio", RATIO),
    Rule("json", "modes[].frequency_hz_uncertainty", FREQUENCY),
    Rule("json", "modes[].damping_ratio_uncertainty", DAMPING_RATIO),
    Rule("json", "modes[].effective_inertia", INERTIA),
    Rule("json", "modes[].effective_inertia_uncertainty", INERTIA),
    Rule("json", "residuals.lower_residual", INVERSE_INERTIA),
    Rule("json", "residuals.lower_residual_uncertainty", INVERSE_INERTIA),
    Rule("json", "residuals.upper_residual", ROTATIONAL_RECEPTANCE),
    Rule("json", "residuals.upper_residual_uncertainty", ROTATIONAL_RECEPTANCE),
    Rule("json", "residuals.upper_residual_frequency_hz", FREQUENCY),
    Rule("json", "absorbers[].inertia_uncertainty", INERTIA),
    Rule("json", "absorbers[].stiffness_uncertainty", TORSIONAL_STIFFNESS),
    Rule("json", "absorbers[].damping_uncertainty", TORSIONAL_DAMPING),
    Rule("json", "absorbers[].tuned_frequency_hz_uncertainty", FREQUENCY),
    Rule("json", "absorbers[].damping_ratio_uncertainty", DAMPING_RATIO),
    Rule("json", "measurements[].points", COUNT),
    Rule("json", "measurements[].band_hz[]", FREQUENCY),
    Rule("json", "measurements[].residual_db_rms", LEVEL),
    # --- results: receptance.csv of dvatool design --out (column names) -----------------------
    Rule("csv", "frequency_hz", FREQUENCY),
    Rule("csv", "magnitude_without_m_per_n", LINEAR_RECEPTANCE),
    Rule("csv", "phase_without_deg", ANGLE),
    Rule("csv", "magnitude_with_m_per_n", LINEAR_RECEPTANCE),
    Rule("csv", "phase_with_deg", ANGLE),
    # --- inputs: the roughness files of dvatool diagnose --roughness (column names) ----------
    Rule("csv", "distance_m", LENGTH),
    Rule("csv", "roughness_m", LENGTH),
    Rule("csv", "wavelength_m", LENGTH),
    Rule("csv", "level_db", ROUGHNESS_LEVEL),
)

# JSON keys holding provenance, copied (and replaced) rather than scaled.
PROVENANCE_KEY = "scaling"

# SCALING_TABLE and TABLE are module attributes too, built when first asked for (__getattr__)
__all__ = [
    "ANY",
    "ITEM",
    "PROVENANCE_KEY",
    "RESULT_RULES",
    "SCOPE_TEXT",
    "Rule",
    "ScalingTable",
    "input_rules",
    "pattern_segments",
    "pattern_text",
]


def input_rules() -> tuple[Rule, ...]:
    """The ``toml`` rules: every numeric key of the input file with the dimension its field
    declares (:func:`dvatool.io.fields.field_quantities`), in schema order."""
    import dvatool.registry  # noqa: F401  (registered analyses bring [criteria] keys)
    from dvatool.config import Config
    from dvatool.criteria import CRITERIA, CriteriaSpec

    rules = [Rule("toml", k, q.dimension) for k, q in field_quantities(Config).declared()]
    for key, c in CRITERIA.items():  # a registered analysis' [criteria] key
        if key not in CriteriaSpec.model_fields and c.quantity is not None:
            rules += [
                Rule("toml", f"criteria.{key}", c.quantity.dimension),
                Rule("toml", f"criteria.{key}.*", c.quantity.dimension),
            ]
    return tuple(rules)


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
    def _index(self) -> KeyIndex[Rule]:
        return KeyIndex((r.key, r) for r in self.rules)  # an exact key wins over "*"

    def lookup(self, location: tuple[Any, ...]) -> Rule | None:
        """The rule of a location such as ``("wheelset", "modes", 1, "frequency")``."""
        return self._index.lookup(location)


@cache
def _tables() -> tuple[tuple[Rule, ...], ScalingTable]:
    rules = (*input_rules(), *RESULT_RULES)
    return rules, ScalingTable(rules)


def __getattr__(name: str) -> Any:
    # SCALING_TABLE and TABLE are built when first asked for: the input half needs the whole
    # schema (dvatool.config), which importing this module alone does not load.
    if name == "SCALING_TABLE":
        return _tables()[0]
    if name == "TABLE":
        return _tables()[1]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
