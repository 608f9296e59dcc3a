"""Gyroscopic whirl of the spinning shaft line (dvatool.model.gyroscopic) against closed forms.

- A rigid disc (mass m, diametral and polar inertia J_d, J_p) at the tip of a massless
  Timoshenko cantilever: the frequency equation
  ``(k11 - m w^2)(k22 - J_d w^2 + J_p Omega w) - k12^2 = 0`` (Genta, Dynamics of Rotating
  Systems, 2005, §4.5: the overhung rotor), with the tip stiffness of the Timoshenko beam
  ``EI / (L^3 (1 + Phi)) [[12, -6L], [-6L, (4 + Phi) L^2]]``, solved here as a quartic; the FE
  with its near-massless shaft agrees to 1e-6.
- At spin 0 the whirl is the free-free bending modes (1e-10).
- First-order perturbation: ``d omega / d Omega = phi^T G phi / (2 phi^T M phi)`` at Omega = 0
  for the shipped metro wheelset (finite difference, 1e-4).
- The shafts' distributed polar inertia (consistent element matrices) against the same shaft
  lumped into discs on massless elements (1 %, 80 lumps).
"""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.model.bending import (
    BendingShaft,
    BendingStation,
    assemble_bending_line,
    bending_modes,
    checked_shaft_line_of,
    shear_coefficient,
)
from dvatool.model.gyroscopic import polar_inertias, whirl_frequencies, whirl_modes

E, G_SHEAR, RHO = 2.1e11, 8.1e10, 7850.0


def test_overhung_disc_on_a_massless_cantilever_matches_the_closed_form():
    length, d = 0.6, 0.05
    m, jd, jp = 50.0, 0.8, 1.6
    spin = 300.0  # rad/s
    stations = [BendingStation("root"), BendingStation("disc", m, jd)]
    shaft = BendingShaft("root", "disc", length, d, E, G_SHEAR, 1e-9, elements=4)
    line = assemble_bending_line(stations, [shaft], polar={"disc": jp})
    keep = np.arange(2, line.mass.shape[0])  # clamp the root node (x = 0): w, theta
    k, mm, g = (a[np.ix_(keep, keep)] for a in (line.stiffness, line.mass, line.polar))
    fwd, bwd, _ = whirl_frequencies(k, mm, g, spin, rigid=0)
    # the closed form, written independently of dvatool
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    nu = E / (2 * G_SHEAR) - 1
    kappa = 6 * (1 + nu) / (7 + 6 * nu)
    phi = 12 * E * inertia / (kappa * G_SHEAR * area * length**2)
    c = E * inertia / (length**3 * (1 + phi))
    k11, k12, k22 = 12 * c, -6 * c * length, (4 + phi) * c * length**2
    # (k11 - m w^2)(k22 - jd w^2 + jp spin w) - k12^2 = 0, a quartic in w
    poly = np.polymul([-m, 0.0, k11], [-jd, jp * spin, k22])
    poly[-1] -= k12**2
    roots = np.sort(np.real(np.roots(poly)))
    exact_fwd = np.sort(roots[roots > 0])
    exact_bwd = np.sort(-roots[roots < 0])
    assert fwd[:2] == pytest.approx(exact_fwd, rel=1e-6)
    assert bwd[:2] == pytest.approx(exact_bwd, rel=1e-6)
    assert exact_fwd[1] > exact_bwd[1]  # the disc's forward whirl stiffens


@pytest.fixture(scope="module")
def metro():
    c = load_config("configs/metro_curve.toml")
    st, sh = checked_shaft_line_of(c.wheelset, "metro")
    return c, st, sh


def test_at_rest_the_whirl_is_the_bending_modes(metro):
    c, st, sh = metro
    rest = bending_modes(st, sh, count=4)
    w = whirl_modes(st, sh, polar=polar_inertias(c.wheelset), speeds=[0.0], rolling_radius=0.46)
    assert w.forward_hz[0] == pytest.approx(rest.frequencies_hz[:4], rel=1e-10)
    assert w.backward_hz[0] == pytest.approx(rest.frequencies_hz[:4], rel=1e-10)


def test_the_split_starts_at_the_first_order_perturbation(metro):
    c, st, sh = metro
    line = assemble_bending_line(st, sh, polar=polar_inertias(c.wheelset))
    from scipy.linalg import eigh

    lam, v = eigh(line.stiffness, line.mass)
    slope = np.array([v[:, k] @ line.polar @ v[:, k] / 2.0 for k in range(2, 6)])
    h = 1e-3  # rad/s
    fwd, bwd, _ = whirl_frequencies(line.stiffness, line.mass, line.polar, h)
    assert (fwd[:4] - np.sqrt(lam[2:6])) / h == pytest.approx(slope, rel=1e-4)
    assert (np.sqrt(lam[2:6]) - bwd[:4]) / h == pytest.approx(slope, rel=1e-4)


def test_distributed_polar_inertia_matches_the_shaft_lumped_into_discs():
    length, d, lumps = 1.2, 0.25, 80
    spin = 2000.0
    shaft = BendingShaft("a", "b", length, d, E, G_SHEAR, RHO, elements=lumps)
    consistent = assemble_bending_line(
        [BendingStation("a"), BendingStation("b")], [shaft], polar={}
    )
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    dx = length / lumps
    names = [f"n{i}" for i in range(lumps + 1)]
    share = [0.5 if i in (0, lumps) else 1.0 for i in range(lumps + 1)]
    stations = [
        BendingStation(n, RHO * area * dx * s, RHO * inertia * dx * s)
        for n, s in zip(names, share, strict=True)
    ]
    shafts = [
        BendingShaft(names[i], names[i + 1], dx, d, E, G_SHEAR, 1e-9, elements=1)
        for i in range(lumps)
    ]
    polar = {n: 2 * RHO * inertia * dx * s for n, s in zip(names, share, strict=True)}
    lumped = assemble_bending_line(stations, shafts, polar=polar)
    f1, b1, r1 = whirl_frequencies(consistent.stiffness, consistent.mass, consistent.polar, spin)
    f2, b2, r2 = whirl_frequencies(lumped.stiffness, lumped.mass, lumped.polar, spin)
    assert r2[:3] == pytest.approx(r1[:3], rel=0.01)
    assert (f2 - b2)[:3] == pytest.approx((f1 - b1)[:3], rel=0.01)
    assert np.all(f1[:3] > r1[:3]) and np.all(b1[:3] < r1[:3])
    assert shear_coefficient(0.3) == pytest.approx(6 * 1.3 / (7 + 1.8))
