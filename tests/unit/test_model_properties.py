"""Property-based tests (hypothesis) of the input schema and the numerics."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dvatool.config import parse_config
from dvatool.design.absorber import Absorber, equal_peak_design, rolling_receptance_with
from dvatool.design.run import build_model
from dvatool.io.problems import ConfigError
from dvatool.model.peaks import find_peak
from dvatool.model.receptance import assembled_receptance
from dvatool.model.wheelset import TWO_PI
from tests.conftest import single_mode

positive = st.floats(1e-3, 1e3, allow_nan=False, allow_infinity=False)


def shaft_doc(j1, j2, length, diameter):
    return {
        "wheelset": {
            "rolling_radius": 0.4,
            "stations": [{"name": "a", "inertia": j1}, {"name": "b", "inertia": j2}],
            "shafts": [
                {
                    "between": ["a", "b"],
                    "length": length,
                    "diameter": diameter,
                    "shear_modulus": 8.1e10,
                    "density": 7850.0,
                    "elements": 4,
                }
            ],
        },
        "absorbers": [{"mode": 1, "station": "a", "inertia_ratio": 0.03}],
    }


@settings(max_examples=40, deadline=None)
@given(j1=positive, j2=positive, length=st.floats(0.1, 3.0), diameter=st.floats(0.02, 0.3))
def test_valid_shaft_lines_build_finite_models(j1, j2, length, diameter):
    model = build_model(parse_config(shaft_doc(j1, j2, length, diameter)))
    assert model.frequencies_hz[0] == 0.0
    assert np.all(np.diff(model.frequencies_hz) > 0)
    assert np.all(np.isfinite(model.modal_inertias)) and np.all(model.modal_inertias > 0)


bad_values = st.one_of(
    st.booleans(),
    st.text(max_size=3),
    st.just(float("nan")),
    st.just(float("inf")),
    st.floats(-1e6, 0.0),
    st.lists(st.integers(), max_size=2),
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=st.sampled_from(["length", "diameter", "shear_modulus", "density"]), value=bad_values)
def test_bad_numbers_give_config_errors_with_key_path(key, value):
    doc = shaft_doc(10.0, 10.0, 1.0, 0.1)
    doc["wheelset"]["shafts"][0][key] = value
    try:
        parse_config(doc, "x.toml")
    except ConfigError as exc:
        assert any(p.path == f"wheelset.shafts[0].{key}" for p in exc.problems), exc.problems
    else:
        raise AssertionError(f"{key} = {value!r} accepted")


@settings(max_examples=25, deadline=None)
@given(
    lam=st.floats(0.005, 0.2),
    k_scale=st.floats(0.7, 1.3),
    c_scale=st.floats(0.05, 5.0),
    zeta=st.floats(0.0, 0.05),
)
def test_woodbury_matches_direct_solve_on_random_designs(lam, k_scale, c_scale, zeta):
    host = single_mode(200.0, zeta, 0.05)
    j, k, c = equal_peak_design(0.05, 200.0, lam)
    a = Absorber(
        "a", 1, "w", "t", float(j), float(k) * k_scale, float(c) * c_scale, effective_inertia=0.05
    )
    w = TWO_PI * np.geomspace(50, 800, 64) * (1 + 1e-7)  # off the exact undamped resonance
    fast = rolling_receptance_with(host, w, "w", [a])
    ref = assembled_receptance(
        host, w, 0, [0], np.array([a.inertia]), np.array([a.stiffness]), np.array([a.damping])
    )
    np.testing.assert_allclose(fast, ref, rtol=1e-8)


@settings(max_examples=25, deadline=None)
@given(
    lam=st.floats(0.005, 0.1),
    k_scale=st.floats(0.8, 1.25),
    c_scale=st.floats(0.01, 3.0),
    zeta=st.floats(1e-4, 0.02),
)
def test_peak_finder_agrees_with_dense_grid(lam, k_scale, c_scale, zeta):
    """The grid + Brent peak equals a 400,000-point dense-grid maximum to 0.01 dB (and is never
    below it: it is a maximum over a superset of points, refined)."""
    host = single_mode(200.0, zeta, 0.05)
    j, k, c = equal_peak_design(0.05, 200.0, lam)
    a = Absorber(
        "a", 1, "w", "t", float(j), float(k) * k_scale, float(c) * c_scale, effective_inertia=0.05
    )
    lo, hi = TWO_PI * 100.0, TWO_PI * 400.0

    def mag(w):
        return np.abs(rolling_receptance_with(host, w, "w", [a]))

    zmin = min(zeta, a.damping_ratio)
    _, peak = find_peak(mag, lo, hi, min_damping=zmin)
    dense = mag(np.geomspace(lo, hi, 400_001)).max()
    assert 20 * math.log10(peak / dense) > -0.01
    assert 20 * math.log10(peak / dense) < 0.01
