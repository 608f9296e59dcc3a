"""Track receptances and Hertz contact: limits and cross-checks between independent methods.

Sources: physics.md §4a (Winkler static value 1/(8 EI beta^3), beta^4 = s/(4 EI); the bar's
high-frequency dashpot 1/(2 j omega A sqrt(E rho))); Grassie et al., J. Mech. Eng. Sci. 24
(1982) (continuous closed form); Johnson, Contact Mechanics (1985) §3.4 and §4.2 (Hertz; sphere
a = (3 N R / (4 E*))^(1/3); Greenwood's estimate a/b ≈ (B/A)^(2/3), within ~2 % for B/A < 5).
"""

import dataclasses

import numpy as np
import pytest

from dvatool.corrugation.track import (
    Rail,
    Support,
    discrete_receptance,
    euler_bernoulli_continuous,
    finite_beam_receptance,
    rail_longitudinal_receptance,
    rail_section,
    state_space_continuous,
)
from dvatool.wheelrail.contact import hertz_contact

SUPPORT = Support(5e8, 0.25, 150.0, 6e7, 1.0, 0.6, 3e7, 0.25)
EB = rail_section("UIC60", timoshenko=False)
TIM = rail_section("UIC60", timoshenko=True)
OMEGA = 2 * np.pi * np.array([20.0, 80.0, 250.0, 700.0, 1500.0])


def test_continuous_tends_to_winkler_static():
    undamped = dataclasses.replace(SUPPORT, pad_loss_factor=0.0, ballast_loss_factor=0.0)
    kp, kb, d = undamped.pad_stiffness, undamped.ballast_stiffness, undamped.spacing
    s = kp * kb / (kp + kb) / d
    beta = (s / (4 * EB.bending_stiffness)) ** 0.25
    static = 1 / (8 * EB.bending_stiffness * beta**3)
    r = euler_bernoulli_continuous(np.array([1e-3]), EB, undamped)
    np.testing.assert_allclose(r, static, rtol=1e-9, err_msg="physics.md §4a Winkler limit")


def test_state_space_equals_closed_form_for_euler_bernoulli():
    np.testing.assert_allclose(
        state_space_continuous(OMEGA, EB, SUPPORT),
        euler_bernoulli_continuous(OMEGA, EB, SUPPORT),
        rtol=1e-9,
    )


def test_timoshenko_tends_to_euler_bernoulli_for_stiff_shear():
    stiff = Rail(EB.mass, EB.bending_stiffness, EB.axial_stiffness, 1e6 * TIM.shear_stiffness, 0.0)
    np.testing.assert_allclose(
        state_space_continuous(OMEGA, stiff, SUPPORT),
        euler_bernoulli_continuous(OMEGA, EB, SUPPORT),
        rtol=1e-5,
    )


def test_timoshenko_is_softer_near_pinned_pinned():
    # shear flexibility and rotary inertia lower the pinned-pinned frequency (~1 kHz, physics.md)
    f = np.linspace(800.0, 1600.0, 801)
    w = 2 * np.pi * f
    f_eb = f[np.argmax(np.abs(discrete_receptance(w, EB, SUPPORT, position=0.5)))]
    f_t = f[np.argmax(np.abs(discrete_receptance(w, TIM, SUPPORT, position=0.5)))]
    assert 1300.0 < f_eb < 1500.0  # EB: (pi/d)^2 sqrt(EI/m) / (2 pi) = 1420 Hz
    assert 900.0 < f_t < 1200.0


@pytest.mark.parametrize("rail", [EB, TIM], ids=["euler-bernoulli", "timoshenko"])
def test_discrete_tends_to_continuous_for_dense_supports(rail):
    n = 20  # 20 times denser, each support 20 times softer and lighter: same s(omega)
    dense = dataclasses.replace(
        SUPPORT,
        pad_stiffness=SUPPORT.pad_stiffness / n,
        sleeper_mass=SUPPORT.sleeper_mass / n,
        ballast_stiffness=SUPPORT.ballast_stiffness / n,
        spacing=SUPPORT.spacing / n,
    )
    w = OMEGA[:3]
    cont = state_space_continuous(w, rail, dense)
    for position in (0.0, 0.5):
        np.testing.assert_allclose(
            discrete_receptance(w, rail, dense, position=position), cont, rtol=2e-3
        )


def test_discrete_position_is_periodic_and_continuous_at_the_support():
    a = discrete_receptance(OMEGA, TIM, SUPPORT, position=0.0)
    b = discrete_receptance(OMEGA, TIM, SUPPORT, position=1e-9)
    c = discrete_receptance(OMEGA, TIM, SUPPORT, position=0.3)
    d = discrete_receptance(OMEGA, TIM, SUPPORT, position=0.7)  # mirror image of 0.3
    np.testing.assert_allclose(a, b, rtol=1e-6)
    np.testing.assert_allclose(c, d, rtol=1e-8)


def test_longitudinal_tends_to_bar_dashpot():
    w = 2 * np.pi * np.array([2e4, 5e4])
    area = EB.mass / 7850.0
    e = EB.axial_stiffness / area
    dashpot = 1 / (2j * w * area * np.sqrt(e * 7850.0))
    np.testing.assert_allclose(rail_longitudinal_receptance(w, EB, SUPPORT), dashpot, rtol=1e-3)


def test_longitudinal_static_is_positive_spring():
    r = rail_longitudinal_receptance(
        np.array([1e-6]), EB, dataclasses.replace(SUPPORT, longitudinal_pad_loss_factor=0.0)
    )
    k = SUPPORT.longitudinal_pad_stiffness / SUPPORT.spacing
    np.testing.assert_allclose(r, 1 / (2 * np.sqrt(EB.axial_stiffness * k)), rtol=1e-9)


def test_hertz_sphere_on_flat():
    c = hertz_contact(
        1e3, wheel_radius=0.1, rail_crown_radius=0.1, youngs_modulus=2.1e11, poisson_ratio=0.3
    )
    e_star = 2.1e11 / (2 * (1 - 0.09))
    a = (3 * 1e3 * 0.1 / (4 * e_star)) ** (1 / 3)
    assert c.semi_axis_rolling == pytest.approx(a, rel=1e-12)
    assert c.approach == pytest.approx(a**2 / 0.1, rel=1e-12)


@pytest.mark.parametrize("crown", [0.08, 0.3, 1.0])
def test_hertz_ellipse_and_stiffness(crown):
    kw = dict(wheel_radius=0.46, rail_crown_radius=crown, youngs_modulus=2.1e11, poisson_ratio=0.3)
    c = hertz_contact(5e4, **kw)
    ratio_ab = c.semi_axis_rolling / c.semi_axis_lateral
    curv = (1 / crown) / (1 / 0.46)  # B/A
    assert ratio_ab == pytest.approx(curv ** (2 / 3) if curv >= 1 else curv ** (2 / 3), rel=0.02)
    assert c.stiffness == pytest.approx(1.5 * 5e4 / c.approach, rel=1e-12)
    # delta = C_H N^(2/3): the same Hertz constant at another load
    c2 = hertz_contact(2e4, **kw)
    assert c2.hertz_constant == pytest.approx(c.hertz_constant, rel=1e-9)
    assert c2.stiffness == pytest.approx(1.5 * 2e4 ** (1 / 3) / c.hertz_constant, rel=1e-9)


def test_floquet_equals_finite_beam_superposition():
    # independent method: Green's function + 61 sleeper reactions (Thompson 2009 §3.4); the
    # damped waves die out well within 18 m at these frequencies (not near pinned-pinned)
    w = 2 * np.pi * np.array([30.0, 100.0, 400.0])
    np.testing.assert_allclose(
        finite_beam_receptance(w, EB, SUPPORT, sleepers=61),
        discrete_receptance(w, EB, SUPPORT, position=0.0),
        rtol=1e-7,
    )
