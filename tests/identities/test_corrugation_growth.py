"""Growth model identities: Eq. 12 solved numerically equals Eq. 16; the R_xx = 0 sign rule;
roll-slip flagging; the scaled-bench identity G^s(omega/e) = G(omega) (seed Eq. 21).

Sources: seed Eqs. 12, 14-16 with the row order and signs of physics.md §4; physics.md §5
(scaling exponents; the `scale` feature's scaling.py is not on this branch, so the test scales
the input file itself with the §5 table).
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from dvatool.config import parse_config
from dvatool.corrugation.growth import (
    OperatingPoint,
    creep_loop_unstable,
    growth_coefficient,
    growth_coefficient_numeric,
    months_between_grindings,
    roll_slip_denominator,
    roll_slip_flags,
)
from dvatool.corrugation.run import build_corrugation
from dvatool.io.toml import read_toml

CONFIG = "configs/metro_curve.toml"


@pytest.fixture(scope="module")
def model():
    return build_corrugation(parse_config(read_toml(CONFIG), CONFIG), CONFIG)


def op_with(model, **kw):
    base = model.operating_point.__dict__ | kw
    return OperatingPoint(**base)


@pytest.mark.parametrize("beta_scale", [1.0, 40.0, -0.5])
def test_eq12_numeric_equals_eq16(model, beta_scale):
    f = np.linspace(10.0, 400.0, 781)
    w = 2 * np.pi * f
    r_zz = model.vertical(w)
    r_xx = model.wheel_longitudinal(w, model.design.absorbers) + model.rail_longitudinal(w)
    op = op_with(model, beta=beta_scale * model.operating_point.beta)
    closed = growth_coefficient(w, r_zz, r_xx, op)
    numeric = growth_coefficient_numeric(w, r_zz, r_xx, op)
    np.testing.assert_allclose(numeric, closed, rtol=1e-9, atol=1e-12 * np.max(np.abs(closed)))


def test_sign_rule_without_longitudinal_receptance(model):
    # R_xx = 0: Re G = -(k0/(2 rho b V)) alpha V nu Re{1/(R_zz + 1/k_c)}, alpha nu > 0
    f = np.geomspace(5.0, 3000.0, 600)
    w = 2 * np.pi * f
    vertical = model.vertical(w) + 1 / model.contact.stiffness
    g = growth_coefficient(w, model.vertical(w), np.zeros_like(w), model.operating_point)
    assert model.operating_point.alpha * model.operating_point.creepage > 0
    assert np.all(np.sign(g.real) == -np.sign(vertical.real))
    assert np.any(g.real > 0) and np.any(g.real < 0)  # both signs occur on this band


def test_roll_slip_flagged_with_strongly_falling_friction(model):
    f = np.linspace(40.0, 80.0, 4001)
    w = 2 * np.pi * f
    r_xx = model.wheel_longitudinal(w) + model.rail_longitudinal(w)
    assert not np.any(roll_slip_flags(w, r_xx, model.operating_point))  # beta > 0: damps
    assert not creep_loop_unstable(w, r_xx, model.operating_point)
    # beta strongly negative: the creep's negative damping beats the mode's, no steady state
    op = op_with(model, beta=-5e4)
    assert creep_loop_unstable(w, r_xx, op)
    assert np.all(roll_slip_flags(w, r_xx, op))


def test_near_instability_flags_only_where_d_is_small(model):
    f = np.linspace(40.0, 80.0, 4001)
    w = 2 * np.pi * f
    r_xx = model.wheel_longitudinal(w) + model.rail_longitudinal(w)
    loop = 1j * w * r_xx / model.operating_point.speed  # L per unit beta
    assert np.all(loop.real >= 0.0)  # passive mobility
    op = op_with(model, beta=-0.95 / np.max(loop.real))  # Re D >= 0.05: stable
    d = 1 + op.beta * loop
    flags = roll_slip_flags(w, r_xx, op)
    assert not creep_loop_unstable(w, r_xx, op)
    np.testing.assert_array_equal(flags, np.abs(d) < 0.1)
    assert 0 < np.count_nonzero(flags) < f.size
    assert np.all(np.abs(f[flags] - 58.62) < 0.5)


def test_months_formula():
    g = np.array([1e-6, 0.0, -1e-6])
    m = months_between_grindings(
        g, initial_amplitude=1e-5, grinding_amplitude=4e-4, axles_per_day=1e4
    )
    assert m[0] == pytest.approx(np.log(40) / 1e-6 / (1e4 * 365.25 / 12), rel=1e-12)
    assert np.isinf(m[1]) and np.isinf(m[2])


# physics.md §5 exponents of e for every numeric key of metro_curve.toml
SCALE_POWERS = {
    ("wheelset", "rolling_radius"): 1,
    ("wheelset", "stations", "inertia"): 5,
    ("wheelset", "shafts", "length"): 1,
    ("wheelset", "shafts", "diameter"): 1,
    ("operation", "wheel_load"): 2,
    ("contact", "rail_crown_radius"): 1,
    ("vehicle", "unsprung_mass"): 3,
    ("vehicle", "primary_stiffness"): 1,
    ("vehicle", "primary_damping"): 2,
    ("track", "rail_mass"): 2,  # kg/m
    ("track", "bending_stiffness"): 4,  # N m^2
    ("track", "axial_stiffness"): 2,  # N
    ("track", "shear_stiffness"): 2,  # N
    ("track", "rotary_inertia"): 4,  # kg m
    ("track", "pad_stiffness"): 1,
    ("track", "sleeper_mass"): 3,
    ("track", "sleeper_spacing"): 1,
    ("track", "ballast_stiffness"): 1,
    ("track", "longitudinal_pad_stiffness"): 1,
    ("wear", "initial_amplitude"): 1,
    ("wear", "grinding_amplitude"): 1,
}


def scaled_document(e: float, model) -> dict:
    doc = read_toml(CONFIG)
    rail = model.rail  # give the rail explicitly so that it can be scaled
    doc["track"].pop("rail")
    doc["track"].update(
        rail_mass=rail.mass,
        bending_stiffness=rail.bending_stiffness,
        axial_stiffness=rail.axial_stiffness,
        shear_stiffness=rail.shear_stiffness,
        rotary_inertia=rail.rotary_inertia,
    )
    for path, power in SCALE_POWERS.items():
        if len(path) == 3:
            for item in doc[path[0]][path[1]]:
                item[path[2]] *= e**power
        elif path[1] in doc[path[0]]:
            doc[path[0]][path[1]] *= e**power
    return doc


def test_scaled_bench_growth_equals_full_scale(model):
    e = 0.25
    small = build_corrugation(parse_config(scaled_document(e, model), "scaled"), "scaled")
    full = build_corrugation(parse_config(scaled_document(1.0, model), "full"), "full")
    f = np.linspace(20.0, 300.0, 281)
    w = 2 * np.pi * f
    for absorbers_full, absorbers_small in (
        (None, None),
        (full.design.absorbers, small.design.absorbers),
    ):
        g_full, _ = full.growth(w, absorbers_full)
        g_small, _ = small.growth(w / e, absorbers_small)
        np.testing.assert_allclose(g_small, g_full, rtol=1e-8, err_msg="seed Eq. 21")
    # and the full-scale document with the explicit rail is the reference config itself
    np.testing.assert_allclose(full.growth(w)[0], model.growth(w)[0], rtol=1e-12)


def complex_of(log_magnitude, phase):
    return 10.0**log_magnitude * np.exp(1j * phase)


@given(
    rzz=st.tuples(st.floats(-11.0, -6.0), st.floats(-np.pi, np.pi)),
    rxx=st.tuples(st.floats(-10.0, -4.0), st.floats(-np.pi, np.pi)),
    beta=st.floats(-1e5, 1e7),
    alpha=st.floats(0.01, 0.5),
    nu=st.floats(1e-4, 0.05),
    sign=st.sampled_from([-1.0, 1.0]),
    freq=st.floats(1.0, 2000.0),
)
@settings(max_examples=80, deadline=None)
def test_eq12_equals_eq16_property(rzz, rxx, beta, alpha, nu, sign, freq):
    # physical ranges: |R_zz| 1e-11..1e-6 m/N, |R_xx| 1e-10..1e-4 m/N (rail alone >= 1e-10)
    op = OperatingPoint(
        speed=10.0,
        creepage=sign * nu,
        creep_force=sign * 1e4,
        alpha=sign * alpha,
        beta=beta,
        contact_stiffness=1.1e9,
        half_width=4e-3,
        wear_coefficient=1e-10,
        rail_density=7850.0,
    )
    w = np.array([2 * np.pi * freq])
    r_zz, r_xx = np.array([complex_of(*rzz)]), np.array([complex_of(*rxx)])
    d = roll_slip_denominator(w, r_xx, op)
    vertical = r_zz + 1 / op.contact_stiffness
    assume(abs(d[0]) > 1e-6 and abs(vertical[0]) > 1e-3 / op.contact_stiffness)
    closed = growth_coefficient(w, r_zz, r_xx, op)
    numeric = growth_coefficient_numeric(w, r_zz, r_xx, op)
    # size of the two terms of Eq. 16's numerator: the tolerance's reference
    scale = op.wear_factor * alpha * (10.0 * nu + w[0] * 1e4 * abs(r_xx[0]))
    scale /= abs(vertical[0]) * abs(d[0])
    assert abs(numeric[0] - closed[0]) <= 1e-8 * scale
