"""Combined longitudinal + lateral creep (dvatool.wheelrail.creep.CombinedCreepLaw).

Identities: the analytic 2 x 2 Jacobian and load slopes against central differences; with no
lateral creepage the combined law is the longitudinal law; Polach's and Shen-Hedrick-Elkins'
combinations agree in direction for an isotropic contact (C_x = C_y) and share the limits
(Kalker's slope at small creepage, mu N at saturation) for any direction.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dvatool.wheelrail.creep import CREEP_LAWS, CombinedCreepLaw, CreepLaw

N0 = 3125.0


def _law(name: str, *, falling: bool = True) -> CombinedCreepLaw:
    longitudinal = CreepLaw(
        name,
        creep_coefficient=4.6e5,
        reference_load=N0,
        friction=0.3,
        speed=5.0,
        falling_friction_ratio=0.4 if falling else 1.0,
        falling_friction_rate=0.6 if falling else 0.0,
        adhesion_reduction=0.7 if name == "polach" else 1.0,
        slip_reduction=0.9 if name == "polach" else 1.0,
    )
    return CombinedCreepLaw(longitudinal, lateral_coefficient=4.1e5)


@pytest.mark.parametrize("name", CREEP_LAWS)
def test_jacobian_and_load_slope_match_central_differences(name):
    law = _law(name)
    rng = np.random.default_rng(3)
    nx = rng.uniform(-0.02, 0.02, 200)
    ny = rng.uniform(-0.01, 0.01, 200)
    n = rng.uniform(2000.0, 4000.0, 200)
    p = law.evaluate(nx, ny, n)
    scale = np.abs(p.jacobian).max()
    h = 1e-7
    for j, (dx, dy) in enumerate([(h, 0.0), (0.0, h)]):
        a, b = law.evaluate(nx + dx, ny + dy, n), law.evaluate(nx - dx, ny - dy, n)
        for i, key in enumerate(("force_x", "force_y")):
            num = (getattr(a, key) - getattr(b, key)) / (2 * h)
            np.testing.assert_allclose(p.jacobian[:, i, j], num, atol=1e-7 * scale)
    a, b = law.evaluate(nx, ny, n + 1e-3), law.evaluate(nx, ny, n - 1e-3)
    for i, key in enumerate(("force_x", "force_y")):
        num = (getattr(a, key) - getattr(b, key)) / 2e-3
        np.testing.assert_allclose(p.d_force_d_load[:, i], num, atol=1e-7)


@pytest.mark.parametrize("name", CREEP_LAWS)
@given(
    nu=st.one_of(st.just(0.0), st.floats(1e-9, 0.05), st.floats(-0.05, -1e-9)),
    load=st.floats(500.0, 6000.0),
)
@settings(max_examples=60, deadline=None)
def test_no_lateral_creepage_gives_the_longitudinal_law(name, nu, load):
    law = _law(name)
    p = law.evaluate(nu, 0.0, load)
    o = law.longitudinal.evaluate(nu, load)
    assert float(p.force_x) == pytest.approx(float(o.force), rel=1e-12, abs=1e-9)
    assert float(p.jacobian[0, 0]) == pytest.approx(float(o.beta), rel=1e-12, abs=1e-6)
    assert float(p.d_force_d_load[0]) == pytest.approx(float(o.alpha), rel=1e-12, abs=1e-15)
    assert float(p.force_y) == 0.0


def test_kalker_linear_combined_is_kalker_linear_theory():
    law = _law("kalker-linear", falling=False)
    p = law.evaluate(1e-3, -2e-3, N0)
    assert float(p.force_x) == pytest.approx(4.6e5 * 1e-3, rel=1e-12)
    assert float(p.force_y) == pytest.approx(4.1e5 * -2e-3, rel=1e-12)


def test_polach_and_shen_hedrick_elkins_combinations_cross_check():
    """Same contact, constant friction: the two combination rules of [2] and [3]."""
    angles = np.linspace(0.0, 2.0 * np.pi, 37)
    # isotropic contact: both point along the creepage, magnitudes those of their own g(x)
    iso = [
        CombinedCreepLaw(
            CreepLaw(name, creep_coefficient=4.6e5, reference_load=N0, friction=0.3),
            lateral_coefficient=4.6e5,
        )
        for name in ("polach", "shen-hedrick-elkins")
    ]
    for size in (1e-4, 2e-3, 0.05):
        nx, ny = size * np.cos(angles), size * np.sin(angles)
        pol, she = (law.evaluate(nx, ny, N0) for law in iso)
        for p in (pol, she):
            np.testing.assert_allclose(
                np.arctan2(p.force_y, p.force_x) % (2 * np.pi),
                np.arctan2(ny, nx) % (2 * np.pi),
                atol=1e-12,
            )
        mag_p, mag_s = np.hypot(pol.force_x, pol.force_y), np.hypot(she.force_x, she.force_y)
        if size == 1e-4:  # Kalker's linear limit: |F| = C nu for both (x = 0.05: ~1 %)
            np.testing.assert_allclose(mag_p, 4.6e5 * size, rtol=0.02)
            np.testing.assert_allclose(mag_s, 4.6e5 * size, rtol=0.02)
        if size == 0.05:  # saturated (x = 24.5): |F| -> mu N
            np.testing.assert_allclose(mag_s, 0.3 * N0, rtol=1e-12)
            np.testing.assert_allclose(mag_p, 0.3 * N0, rtol=0.04)
    # anisotropic: the linear limits differ off the axes (Polach blends C by direction)
    aniso = [
        CombinedCreepLaw(
            CreepLaw(name, creep_coefficient=4.6e5, reference_load=N0, friction=0.3),
            lateral_coefficient=4.1e5,
        )
        for name in ("polach", "shen-hedrick-elkins")
    ]
    pol, she = (law.evaluate(1e-7, 1e-7, N0) for law in aniso)
    assert float(she.force_x) == pytest.approx(4.6e5 * 1e-7, rel=1e-4)
    assert float(she.force_y) == pytest.approx(4.1e5 * 1e-7, rel=1e-4)
    q = np.hypot(4.6e5, 4.1e5) * 1e-7
    assert float(pol.force_x) == pytest.approx(q / np.sqrt(2.0), rel=1e-4)
    assert float(pol.force_x) == pytest.approx(float(pol.force_y), rel=1e-12)


def test_combined_force_never_exceeds_adhesion():
    # (Polach's g overshoots 1 slightly near the knee, in one dimension as in two: not tested)
    for name in ("shen-hedrick-elkins", "exponential"):
        law = _law(name, falling=False)
        nx, ny = np.meshgrid(np.linspace(-0.1, 0.1, 41), np.linspace(-0.1, 0.1, 41))
        p = law.evaluate(nx, ny, N0)
        assert np.all(np.hypot(p.force_x, p.force_y) <= 0.3 * N0 * (1 + 1e-12))
