"""Creep laws: analytic derivatives against central differences, linear and saturated limits.

Sources: module docstring of dvatool.wheelrail.creep (Kalker 1967; Shen, Hedrick & Elkins
1983; Polach, Wear 258, 2005; exponential saturation); physics.md §4a ("alpha = (2/3) F/N since
ab ∝ N^(2/3); beta = C"; "above saturation beta is small and with falling friction negative").
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dvatool.wheelrail.creep import CREEP_LAWS, CreepLaw

C0, N0, MU = 6.0e6, 5.0e4, 0.35


def make(law, falling=False, **kw):
    extra = {"falling_friction_ratio": 0.4, "falling_friction_rate": 0.6} if falling else {}
    return CreepLaw(
        law, creep_coefficient=C0, reference_load=N0, friction=MU, speed=10.0, **extra, **kw
    )


def central(f, x, h):
    return (f(x + h) - f(x - h)) / (2.0 * h)


# creepages away from the SHE kink at x = 3 (its g'' jumps there; g' is continuous)
NU = np.array([-0.02, -3e-3, -1e-4, 2e-4, 1e-3, 4e-3, 0.012, 0.05])
NLOAD = np.array([2.0e4, 5.0e4, 9.0e4])


@pytest.mark.parametrize("law", CREEP_LAWS)
@pytest.mark.parametrize("falling", [False, True])
def test_derivatives_match_central_differences(law, falling):
    cl = make(law, falling, **({"slip_reduction": 0.4} if law == "polach" else {}))
    nu, n = np.meshgrid(NU, NLOAD, indexing="ij")
    point = cl.evaluate(nu, n)
    h_nu = 1e-7
    h_n = 1e-3 * n
    beta_fd = central(lambda v: cl.force(v, n), nu, h_nu)
    alpha_fd = central(lambda m: cl.force(nu, m), n, h_n)
    np.testing.assert_allclose(point.beta, beta_fd, rtol=2e-5, atol=1e-6 * C0)
    np.testing.assert_allclose(point.alpha, alpha_fd, rtol=2e-5, atol=1e-7)


@given(
    nu=st.floats(-0.2, 0.2).filter(lambda v: abs(v) > 1e-6),
    load=st.floats(1e3, 2e5),
    law=st.sampled_from(["polach", "exponential", "kalker-linear"]),
)
@settings(max_examples=60, deadline=None)
def test_derivatives_property(nu, load, law):
    cl = make(law, falling=True)
    p = cl.evaluate(nu, load)
    h = 1e-6 * max(abs(nu), 1e-4)
    beta_fd = central(lambda v: cl.force(v, load), nu, h)
    alpha_fd = central(lambda m: cl.force(nu, m), load, 1e-4 * load)
    scale_b = float(cl.creep_stiffness(load))
    assert abs(float(p.beta) - float(beta_fd)) <= 1e-4 * scale_b
    assert abs(float(p.alpha) - float(alpha_fd)) <= 1e-4 * MU


@pytest.mark.parametrize("law", CREEP_LAWS)
def test_linear_limit(law):
    cl = make(law)
    nu = 1e-9  # x = C nu / (mu N) = 3.4e-7: SHE's -x^2/3 term is below 1e-6
    p = cl.evaluate(nu, N0)
    assert float(p.force) == pytest.approx(C0 * nu, rel=1e-5)
    assert float(p.beta) == pytest.approx(C0, rel=1e-5)
    assert float(p.alpha) == pytest.approx(2.0 / 3.0 * float(p.force) / N0, rel=1e-5)


@pytest.mark.parametrize("law", ["shen-hedrick-elkins", "polach", "exponential"])
def test_saturated_limit(law):
    cl = make(law)
    p = cl.evaluate(np.array([0.5, -0.5]), N0)  # x = C nu / (mu N) ~ 170
    np.testing.assert_allclose(np.abs(p.force), MU * N0, rtol=1e-2)
    assert np.all(p.force * np.array([1, -1]) > 0)
    assert np.all(np.abs(p.beta) < 1e-2 * C0)
    np.testing.assert_allclose(p.alpha, MU * np.sign([0.5, -0.5]), rtol=1e-2)


def test_she_saturates_exactly_at_x_equal_3():
    cl = make("shen-hedrick-elkins")
    nu = 3.0 * MU * N0 / C0
    p = cl.evaluate(np.array([0.999 * nu, 1.5 * nu]), N0)
    assert float(p.force[1]) == pytest.approx(MU * N0, rel=1e-12)
    assert float(p.beta[1]) == 0.0
    assert float(p.force[0]) < MU * N0


@pytest.mark.parametrize("law", ["shen-hedrick-elkins", "polach", "exponential"])
def test_falling_friction_gives_negative_slope(law):
    cl = make(law, falling=True)
    p = cl.evaluate(0.05, N0)  # saturated: the slope is that of mu(V nu)
    assert float(p.beta) < 0.0
    assert float(cl.friction_coefficient(0.0)) == MU
    assert float(cl.friction_coefficient(10.0)) == pytest.approx(0.4 * MU, rel=1e-9)


def test_polach_reduction_factors_lower_initial_slope():
    cl = make("polach", adhesion_reduction=1.0, slip_reduction=0.4)
    assert float(cl.evaluate(1e-8, N0).beta) == pytest.approx(0.7 * C0, rel=1e-6)


def test_no_contact_no_force():
    cl = make("polach", falling=True)
    p = cl.evaluate(np.array([0.01, 0.01]), np.array([0.0, -10.0]))
    assert np.all(p.force == 0.0) and np.all(p.alpha == 0.0) and np.all(p.beta == 0.0)


def test_broadcasting_shape():
    cl = make("exponential")
    p = cl.evaluate(np.linspace(0, 0.01, 7)[:, None], np.array([1e4, 2e4, 3e4]))
    assert p.force.shape == p.alpha.shape == p.beta.shape == (7, 3)


def test_unknown_law():
    with pytest.raises(ValueError, match="unknown creep law"):
        CreepLaw("coulomb", creep_coefficient=1.0, reference_load=1.0, friction=0.3)
