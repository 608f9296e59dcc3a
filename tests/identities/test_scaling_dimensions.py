"""The scaling table against an independent statement of every input key's dimension, and a
ring config scaled end to end (issue 24, item 8).

``BY_MEANING`` states, key by key, the SI unit of each input value from what the value *is*
(an axle radius is a length, a stiffness N m/rad), written here by hand and not read from
:mod:`dvatool.units` or :mod:`dvatool.scaling.rules`. The power of the length factor e then
follows from physics.md §5 (seed §5.1): a length scales as e, a mass as e³ (same density), a
time as e (same speed). A key whose table entry disagrees (a ring's ``axle_radius`` scaled as
a ratio) or that has no statement here fails.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.io.toml import read_toml
from dvatool.scaling.rules import TABLE
from dvatool.scaling.scale import numeric_leaves, scale_config_document

ROOT = Path(__file__).resolve().parents[2]

SAME_MATERIAL = "same material"  # a material's data: the scaled wheelset uses the same material
NOT_SCALED = "a number of things"  # counts, indices, seeds

# Base powers of e (physics.md §5): m -> e, kg -> e³ (same density), s -> e (same speed).
# Derived units by their SI definitions; °C, dB and rad are not scaled (same conditions).
UNIT_POWER = {
    "m": 1,
    "kg": 3,
    "s": 1,
    "N": 3 + 1 - 2,  # kg m s⁻²
    "Pa": 2 - 2,  # N m⁻²
    "J": 2 + 1,  # N m
    "W": 3 - 1,  # J/s
    "Hz": -1,
    "day": 1,  # a time
    "rad": 0,
    "degC": 0,
    "dB": 0,
    "-": 0,
}


def power(unit: str) -> int:
    """The power of e of ``unit`` ("N m s/rad", "kg m^2", "1/day"): numerator tokens add,
    every token after "/" subtracts, ``^n`` raises."""
    numerator, _, denominator = unit.partition("/")
    total = 0
    for sign, part in ((1, numerator), (-1, denominator)):
        for token in part.split():
            base, _, exponent = token.partition("^")
            if base == "1":
                continue
            total += sign * UNIT_POWER[base] * int(exponent or 1)
    return total


BY_MEANING: dict[str, str] = {
    # [wheelset]
    "wheelset.rolling_radius": "m",
    "wheelset.modes[].frequency": "Hz",
    "wheelset.modes[].damping_ratio": "-",
    "wheelset.modes[].modal_inertia": "kg m^2",
    "wheelset.modes[].shape.*": "-",  # a mode shape is normalised
    "wheelset.stations[].inertia": "kg m^2",
    "wheelset.stations[].mass": "kg",
    "wheelset.stations[].diametral_inertia": "kg m^2",  # about a diameter (bending)
    "wheelset.shafts[].youngs_modulus": "Pa",
    "wheelset.shafts[].length": "m",
    "wheelset.shafts[].diameter": "m",
    "wheelset.shafts[].bore": "m",
    "wheelset.shafts[].shear_modulus": "Pa",
    "wheelset.shafts[].density": "kg/m^3",
    "wheelset.shafts[].elements": NOT_SCALED,
    "wheelset.damping.ratio": "-",
    "wheelset.damping.ratios[]": "-",
    # [[absorbers]]
    "absorbers[].mode": NOT_SCALED,
    "absorbers[].inertia_ratio": "-",
    "absorbers[].inertia": "kg m^2",
    "absorbers[].stiffness": "N m/rad",
    "absorbers[].damping": "N m s/rad",
    "absorbers[].loss_factor": "-",
    "absorbers[].robust.frequency_scatter": "-",
    # [absorbers.ring]: the ring's dimensions are lengths
    "absorbers[].ring.axle_radius": "m",
    "absorbers[].ring.max_outer_radius": "m",
    "absorbers[].ring.max_width": "m",
    "absorbers[].ring.layer_thickness[]": "m",
    "absorbers[].ring.temperature": "degC",
    "absorbers[].ring.temperature_range[]": "degC",
    "absorbers[].ring.temperature_points": NOT_SCALED,
    "absorbers[].ring.count": NOT_SCALED,
    "absorbers[].ring.robust.frequency_scatter": "-",
    # [operation], [contact], [creep], [vehicle]
    "operation.speed": "m/s",
    "operation.wheel_load": "N",
    "operation.creepage": "-",
    "contact.rail_crown_radius": "m",
    "contact.wheel_profile_radius": "m",
    "contact.youngs_modulus": "Pa",
    "contact.poisson_ratio": "-",
    "contact.stiffness": "N/m",
    "contact.half_width": "m",
    "contact.rolling_semi_axis": "m",
    "creep.friction": "-",
    "creep.c11": "-",
    "creep.falling_friction_ratio": "-",
    "creep.falling_friction_rate": "s/m",
    "creep.adhesion_reduction": "-",
    "creep.slip_reduction": "-",
    "vehicle.unsprung_mass": "kg",
    "vehicle.primary_stiffness": "N/m",
    "vehicle.primary_damping": "N s/m",
    "vehicle.bending_damping_ratio": "-",
    # [track], [wear]
    "track.rail_mass": "kg/m",
    "track.bending_stiffness": "N m^2",
    "track.axial_stiffness": "N",  # E A
    "track.shear_stiffness": "N",  # kappa G A
    "track.rotary_inertia": "kg m",  # rho I per length
    "track.pad_stiffness": "N/m",
    "track.pad_loss_factor": "-",
    "track.sleeper_mass": "kg",
    "track.sleeper_spacing": "m",
    "track.ballast_stiffness": "N/m",
    "track.ballast_loss_factor": "-",
    "track.longitudinal_pad_stiffness": "N/m",
    "track.longitudinal_pad_loss_factor": "-",
    "wear.coefficient": "kg/J",  # worn mass per frictional work
    "wear.rail_density": "kg/m^3",
    "wear.initial_amplitude": "m",
    "wear.grinding_amplitude": "m",
    "wear.axles_per_day": "1/day",
    # [rig]
    "rig.speed": "m/s",
    "rig.wheel_load": "N",
    "rig.wheel_loads[]": "N",
    "rig.conicity": "-",
    "rig.lateral_offset": "m",
    "rig.lateral_force": "N",
    "rig.lateral_stiffness": "N/m",
    "rig.rolling_radii[]": "m",
    "rig.creep_coefficient": "N",
    "rig.relaxation_length": "m",
    "rig.lateral_creep_coefficient": "N",
    "rig.lateral_force_height": "m",
    "rig.half_gauge": "m",
    "rig.excitation.amplitude": "N",
    "rig.excitation.start_frequency_hz": "Hz",
    "rig.excitation.stop_frequency_hz": "Hz",
    "rig.excitation.frequency_hz": "Hz",
    "rig.excitation.duration": "s",
    "rig.solver.time_step": "s",
    "rig.solver.output_rate_hz": "Hz",
    "rig.suspension.wheelset_mass": "kg",
    "rig.suspension.yaw_inertia": "kg m^2",
    "rig.suspension.axle_box_half_spacing": "m",
    "rig.suspension.longitudinal_stiffness": "N/m",
    "rig.suspension.longitudinal_damping": "N s/m",
    "rig.suspension.lateral_stiffness": "N/m",
    "rig.suspension.lateral_damping": "N s/m",
    "rig.suspension.vertical_stiffness": "N/m",
    "rig.suspension.vertical_damping": "N s/m",
    "rig.bending.modes[].frequency": "Hz",
    "rig.bending.modes[].damping_ratio": "-",
    "rig.bending.modes[].modal_mass": "kg",  # a generalised mass of dimensionless shapes
    "rig.bending.modes[].shape.*": "-",  # a mode shape is normalised
    "rig.bending.modes[].rotation.*": "1/m",  # the shape's slope: shape per length
    "rig.bending.modes[].axle_box_shape.*": "-",
    "rig.bending.wheelset_mass": "kg",
    "rig.bending.roll_inertia": "kg m^2",
    "rig.bending.shaker_arm": "m",
    "rig.bending.roller_radius": "m",
    "rig.bending.roller_crown_radius": "m",
    "rig.bending.wheel_profile_radius": "m",
    "rig.bending.youngs_modulus": "Pa",
    "rig.bending.poisson_ratio": "-",
    "rig.roller.inertia": "kg m^2",
    "rig.roller.radius": "m",
    "rig.roller.drive_stiffness": "N m/rad",
    "rig.roller.drive_damping": "N m s/rad",
    "rig.spin.roller_radius": "m",
    "rig.spin.roller_crown_radius": "m",
    "rig.spin.wheel_profile_radius": "m",
    "rig.spin.contact_angle": "rad",
    "rig.spin.shear_modulus": "Pa",
    "rig.spin.poisson_ratio": "-",
    # [criteria], [sensitivity]
    "criteria.min_attenuation_db": "dB",
    "criteria.min_attenuation_db.*": "dB",
    "criteria.min_worst_case_attenuation_db": "dB",
    "criteria.min_worst_case_attenuation_db.*": "dB",
    "criteria.min_yield": "-",
    "criteria.max_ring_outer_radius": "m",
    "criteria.max_absorber_mass": "kg",
    "criteria.max_absorber_mass.*": "kg",
    "criteria.min_realised_attenuation_db": "dB",
    "criteria.min_realised_attenuation_db.*": "dB",
    "criteria.max_shear_strain": "-",
    "criteria.max_shear_strain.*": "-",
    "criteria.max_layer_temperature": "degC",
    "criteria.max_layer_temperature.*": "degC",
    "criteria.min_fatigue_life_hours": "s",  # a time (in hours)
    "criteria.min_fatigue_life_hours.*": "s",
    # [service] (dvatool durability)
    "service.ambient_temperature": "degC",
    "service.ambient_temperature[]": "degC",
    "service.max_speed": "m/s",
    "service.speed": "m/s",
    "service.convection_coefficient": "W/m^2 degC",
    "service.required_life_hours": "s",
    "service.loads[].amplitude": "N m",  # a torque
    "service.loads[].force": "N",
    "service.loads[].frequency_hz": "Hz",
    "service.loads[].frequency_hz[]": "Hz",
    "service.loads[].speed": "m/s",
    "service.loads[].speed[]": "m/s",
    "service.loads[].table.wavelength_m[]": "m",
    "service.loads[].table.level_db[]": "dB",
    "service.loads[].level_offset_db": "dB",
    "service.loads[].share": "-",
    "sensitivity.threshold_db": "dB",
    "sensitivity.samples": NOT_SCALED,
    "sensitivity.seed": NOT_SCALED,
    **{
        f"sensitivity.scatter.{p}.{d}": "-"  # relative scatter of a factor
        for p in ("inertia", "stiffness", "damping", "frequency", "host_damping")
        for d in ("normal", "uniform", "uniform[]")
    },
    **{f"sensitivity.scatter.temperature.{d}": "degC" for d in ("normal", "uniform", "uniform[]")},
    # [materials.NAME]: data of the material itself, the same at any scale
    **{
        f"materials.*.{key}": SAME_MATERIAL
        for key in (
            "density",
            "shear_modulus",
            "loss_factor",
            "fractional_zener.relaxed_modulus",
            "fractional_zener.unrelaxed_modulus",
            "fractional_zener.relaxation_time",
            "fractional_zener.order",
            "prony.long_term_modulus",
            "prony.moduli[]",
            "prony.times[]",
            "table.frequency_hz[]",
            "table.storage_modulus[]",
            "table.loss_factor[]",
            "shift.reference_temperature",
            "shift.c1",
            "shift.c2",
            "shift.activation_energy",
            "frequency_range_hz[]",
            "temperature_range[]",
            "thermal_conductivity",
            "specific_heat",
            "max_service_temperature",
            "allowable_shear_strain",
            "yield_strength",
            "fatigue.strain_amplitude",
            "fatigue.cycles",
            "fatigue.exponent",
            "kraus.modulus_ratio",
            "kraus.critical_strain",
            "kraus.exponent",
        )
    },
}


def expected_power(key: str) -> int:
    unit = BY_MEANING[key]
    return 0 if unit in (SAME_MATERIAL, NOT_SCALED) else power(unit)


def test_the_unit_powers_are_those_of_physics_md():
    """physics.md §5's table, row by row."""
    assert power("kg m^2") == 5  # polar inertia
    assert power("N m/rad") == 3  # torsional stiffness
    assert power("N m s/rad") == 4  # torsional damping
    assert power("N") == 2  # force
    assert power("N/m") == 1  # linear stiffness
    assert power("N s/m") == 2  # linear damping
    assert power("Hz") == -1 and power("s") == 1
    assert power("m/N") == -1  # linear receptance (seed Eq. 19)
    assert power("m/s") == power("Pa") == power("kg/m^3") == 0  # speed, modulus, density


def test_every_input_key_of_the_table_has_the_power_of_its_meaning():
    rules = TABLE.scope("toml").rules
    assert {r.key for r in rules} == set(BY_MEANING), "a key without a stated meaning"
    wrong = {
        r.key: (r.dimension.exponent, expected_power(r.key))
        for r in rules
        if r.dimension.exponent != expected_power(r.key)
    }
    assert not wrong, f"key: (table, by meaning) {wrong}"


def pattern_of(location: tuple) -> str:
    """``("wheelset", "modes", 1, "shape", "gear")`` -> the key of BY_MEANING it falls under."""
    text = ""
    for part in location:
        text += "[]" if isinstance(part, int) else ("." if text else "") + str(part)
    if text in BY_MEANING:
        return text
    parts = text.split(".")
    for i in range(len(parts)):  # a free-keyed table: one segment is "*"
        wild = ".".join([*parts[:i], re.sub(r"^[^\[]+", "*", parts[i]), *parts[i + 1 :]])
        if wild in BY_MEANING:
            return wild
    raise KeyError(text)


CONFIGS = sorted((ROOT / "configs").glob("*.toml"))


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
@pytest.mark.parametrize("factor", [0.25, 3.0])
def test_every_value_of_a_shipped_config_scales_by_its_meaning(path, factor):
    document = read_toml(path)
    before = dict(numeric_leaves(document))
    after = dict(numeric_leaves(scale_config_document(document, factor)))
    assert before.keys() <= after.keys()  # a named rail is written out as its values
    for location, value in before.items():
        expected = value * factor ** expected_power(pattern_of(location))
        assert after[location] == pytest.approx(expected, rel=1e-12), location


RING_CONSTANT = """
[materials.constant-elastomer]
kind = "elastomer"
density = 1200.0
shear_modulus = 1.2e6
loss_factor = 0.3
"""


def ring_json(path: Path) -> dict:
    result = CliRunner().invoke(app, ["ring", str(path), "-f", "json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


@pytest.mark.parametrize("factor", [4.0, 0.5])
def test_a_ring_config_scaled_end_to_end(tmp_path, factor):
    """The bench ring of configs/ltn_inrets_bench_ring.toml in a frequency-independent
    elastomer G (1 + j 0.3) (a real elastomer's G*(f, T) is not scaled: at f / e the same
    material is another spring), scaled by ``dvatool scale``; ``dvatool ring`` on both: the
    ring's dimensions x e, its mass x e³, inertia x e⁵, stiffness x e³, damping x e⁴, the
    frequencies x 1/e, every attenuation in dB the same."""
    text = (ROOT / "configs" / "ltn_inrets_bench_ring.toml").read_text(encoding="utf-8")
    text = re.sub(r'material = "butyl-60".*', 'material = "constant-elastomer"', text)
    text = re.sub(r"temperature_range = .*", "", text) + RING_CONSTANT
    small = tmp_path / "ring.toml"
    small.write_text(text, encoding="utf-8")
    large = tmp_path / "ring_scaled.toml"
    scaled = CliRunner().invoke(
        app, ["scale", str(small), "--factor", str(factor), "--out", str(large)]
    )
    assert scaled.exit_code == 0, scaled.output
    a, b = ring_json(small), ring_json(large)
    ring_a, ring_b = a["absorbers"][0]["ring"], b["absorbers"][0]["ring"]
    powers = {
        "axle_radius": 1,
        "layer_thickness": 1,
        "outer_radius": 1,
        "width": 1,
        "mass": 3,
        "inertia": 5,
        "stiffness": 3,
        "damping": 4,
        "tuned_frequency_hz": -1,
        "storage_modulus": 0,
        "loss_factor": 0,
        "attenuation_db": 0,
        "worst_case_attenuation_db": 0,
        "equal_peak_attenuation_db": 0,
        "attenuation_unconstrained_db": 0,
    }
    for key, n in powers.items():
        assert ring_b[key] == pytest.approx(ring_a[key] * factor**n, rel=1e-6), key
    assert ring_b["feasible"] and ring_a["feasible"]
    assert ring_b["limits"] == ring_a["limits"]
    for mode_a, mode_b in zip(a["modes"], b["modes"], strict=True):
        assert mode_b["frequency_hz"] == pytest.approx(mode_a["frequency_hz"] / factor, rel=1e-9)
        assert mode_b["peak_frequency_with_hz"] == pytest.approx(
            mode_a["peak_frequency_with_hz"] / factor, rel=1e-6
        )
        assert mode_b["attenuation_db"] == pytest.approx(mode_a["attenuation_db"], abs=1e-6)
