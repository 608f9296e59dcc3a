"""Analytic identities of the torsion models and the receptance engine (physics.md §1-2)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from dvatool.config import parse_config
from dvatool.design.absorber import Absorber, equal_peak_design, rolling_receptance_with
from dvatool.design.run import build_model
from dvatool.model.receptance import assembled_receptance, rolling_receptance
from dvatool.model.wheelset import (
    TWO_PI,
    Shaft,
    polar_moment,
    shaft_line_model,
    two_inertia_frequency_hz,
)
from tests.conftest import single_mode

G, RHO = 8.1e10, 7850.0


def two_inertia_docs(j1=20.0, j2=30.0, k=2.0e6):
    """The same two-inertia wheelset as a shaft line (near-massless shaft) and as modal data."""
    d = 0.1
    ip = float(polar_moment(d))
    length = G * ip / k
    rho = 1e-6  # schema needs > 0; the shaft's own inertia is then ~1e-12 of the discs'
    shaft_line = {
        "wheelset": {
            "rolling_radius": 0.4,
            "stations": [{"name": "w1", "inertia": j1}, {"name": "w2", "inertia": j2}],
            "shafts": [
                {
                    "between": ["w1", "w2"],
                    "length": length,
                    "diameter": d,
                    "shear_modulus": G,
                    "density": rho,
                    "elements": 1,
                }
            ],
            "damping": {"ratio": 0.01},
        }
    }
    f = two_inertia_frequency_hz(j1, j2, k)
    # mode 1 shape (1, -j1/j2): mu = j1 + j2 (j1/j2)^2
    modal = {
        "wheelset": {
            "rolling_radius": 0.4,
            "modes": [
                {"frequency": 0.0, "modal_inertia": j1 + j2, "shape": {"w1": 1.0, "w2": 1.0}},
                {
                    "frequency": f,
                    "damping_ratio": 0.01,
                    "modal_inertia": j1 + j1**2 / j2,
                    "shape": {"w1": 1.0, "w2": -j1 / j2},
                },
            ],
        }
    }
    return parse_config(shaft_line), parse_config(modal), f


def test_two_inertia_frequency():
    """sqrt(k (J1 + J2) / (J1 J2)) for two discs on a massless shaft."""
    shaft_line, _, f = two_inertia_docs()
    model = build_model(shaft_line)
    assert model.frequencies_hz[1] == pytest.approx(f, rel=1e-9)
    assert model.frequencies_hz[0] == 0.0
    assert model.modal_inertias[0] == pytest.approx(50.0, rel=1e-9)


def test_modal_and_shaft_line_descriptions_agree():
    """The same wheelset described both ways gives the same modes and receptances."""
    shaft_line, modal, _ = two_inertia_docs()
    a, b = build_model(shaft_line), build_model(modal)
    np.testing.assert_allclose(a.frequencies_hz, b.frequencies_hz, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(a.shapes, b.shapes, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.modal_inertias, b.modal_inertias, rtol=1e-9)
    w = TWO_PI * np.geomspace(5, 500, 300)
    for s in (0, 1):
        np.testing.assert_allclose(
            rolling_receptance(a, w, s), rolling_receptance(b, w, s), rtol=1e-8
        )


def _exact_free_free_with_end_discs(length, diameter, disc, n_roots=2):
    """Roots of the continuous shaft with end discs (free-free): theta = A cos kx + B sin kx,
    disc equations -J w^2 theta(0) = G Ip theta'(0) and -J w^2 theta(L) = -G Ip theta'(L)."""
    ip = float(polar_moment(diameter))
    c = np.sqrt(G / RHO)

    def det(w):
        kappa = w / c
        gk = G * ip * kappa
        jw = disc * w**2
        # rows: [A, B] coefficients of the two boundary conditions
        m = np.array(
            [
                [jw, gk],
                [
                    -jw * np.cos(kappa * length) - gk * np.sin(kappa * length),
                    -jw * np.sin(kappa * length) + gk * np.cos(kappa * length),
                ],
            ]
        )
        return np.linalg.det(m)

    grid = np.linspace(1.0, 2 * np.pi * 5000, 200_000)
    vals = np.array([det(w) for w in grid[::50]])
    roots = []
    g = grid[::50]
    for i in np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:])):
        roots.append(brentq(det, g[i], g[i + 1], xtol=1e-12))
        if len(roots) == n_roots:
            break
    return np.array(roots) / TWO_PI


def test_mesh_convergence_uniform_shaft_with_end_discs():
    """Consistent-mass FE converges from above, at second order, to the continuous solution.

    With 10 elements the first torsion (discs in opposition) is within 0.1 % (physics.md §1);
    the second mode of this line is a distributed-shaft mode (discs near nodes, ~2 kHz), which
    10 elements give to 0.5 % only: physics.md's "0.1 % for the first two modes" holds for modes
    dominated by lumped inertias, as in test_mesh_convergence_metro_wheelset."""
    length, diameter, disc = 1.5, 0.16, 30.0
    exact = _exact_free_free_with_end_discs(length, diameter, disc)
    errors = []
    for n in (2, 5, 10, 20, 40):
        model = shaft_line_model(
            ["a", "b"],
            [disc, disc],
            [Shaft("a", "b", length, diameter, G, RHO, elements=n)],
            rolling_radius=0.4,
        )
        fe = model.frequencies_hz[1:3]
        assert np.all(fe >= exact * (1 - 1e-12)), (n, fe, exact)  # upper bound
        errors.append(np.abs(fe / exact - 1))
    errors = np.array(errors)
    assert np.all(np.diff(errors, axis=0) < 0)  # monotone convergence
    assert errors[2, 0] < 1e-3 and errors[2, 1] < 5e-3, errors[2]  # 10 elements
    # consistent-mass linear elements converge at second order
    assert errors[3, 1] / errors[4, 1] == pytest.approx(4.0, rel=0.05)


def test_mesh_convergence_metro_wheelset(metro_config):
    """physics.md §1: 10 elements per segment converge the first two torsion modes of the
    wheelset to < 0.1 % (reference: 80 elements per segment)."""
    fine_doc = metro_config.model_dump()
    for shaft in fine_doc["wheelset"]["shafts"]:
        shaft["elements"] = 80
    fine = build_model(parse_config(fine_doc))
    coarse = build_model(metro_config)
    rel = coarse.frequencies_hz[1:3] / fine.frequencies_hz[1:3] - 1
    assert np.all((rel >= 0) & (rel < 1e-3)), rel


def _random_absorbers(model, rng, n):
    stations = rng.integers(0, len(model.stations), size=n)
    out = []
    for i, s in enumerate(stations):
        mode = 1 + i % max(len(model.torsional_mode_numbers), 1)
        m = model.effective_inertia(mode, model.stations[s])
        if not np.isfinite(m):
            m = 1.0
        lam = rng.uniform(0.01, 0.1)
        j, k, c = equal_peak_design(m, model.frequencies_hz[model.mode_position(mode)], lam)
        out.append(
            Absorber(
                f"A{i}",
                mode,
                model.stations[s],
                "test",
                float(j),
                float(k) * rng.uniform(0.8, 1.2),
                float(c) * rng.uniform(0.5, 2),
                effective_inertia=m,
            )
        )
    return out


@pytest.mark.parametrize("n_abs", [1, 2, 3])
def test_woodbury_equals_direct_assembly(bench_config, n_abs):
    """physics.md §2: the Woodbury coupling equals assembling the absorbers as extra degrees of
    freedom and solving at each frequency, to round-off."""
    model = build_model(bench_config)
    rng = np.random.default_rng(n_abs)
    absorbers = _random_absorbers(model, rng, n_abs)
    w = TWO_PI * np.geomspace(50, 2000, 400)
    for station in model.stations:
        fast = rolling_receptance_with(model, w, station, absorbers) / model.rolling_radius**2
        idx = [model.station_index(a.station) for a in absorbers]
        ref = assembled_receptance(
            model,
            w,
            model.station_index(station),
            idx,
            np.array([a.inertia for a in absorbers]),
            np.array([a.stiffness for a in absorbers]),
            np.array([a.damping for a in absorbers]),
        )
        np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_woodbury_equals_physical_fe_assembly(metro_config):
    """Shaft line: the modal sum with absorbers equals solving the physical FE system
    (K - w^2 M + j w C) x = f with the absorber as an extra node, C the modal damping matrix."""
    model = build_model(metro_config)
    fe = model.fe_matrices
    k_mat, m_mat, phi = fe["stiffness"], fe["mass"], fe["shapes"]
    mu = model.modal_inertias
    # C = M Phi diag(2 zeta w / mu) Phi^T M reproduces modal damping exactly
    c_mat = m_mat @ phi @ np.diag(2 * model.damping_ratios * model.omega / mu) @ phi.T @ m_mat
    a = _random_absorbers(model, np.random.default_rng(7), 1)[0]
    d = model.station_index(a.station)
    n = k_mat.shape[0] + 1
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    C = np.zeros((n, n))
    K[:-1, :-1], M[:-1, :-1], C[:-1, :-1] = k_mat, m_mat, c_mat
    e = np.zeros(n)
    e[d], e[-1] = 1.0, -1.0
    K += a.stiffness * np.outer(e, e)
    C += a.damping * np.outer(e, e)
    M[-1, -1] = a.inertia
    w = TWO_PI * np.geomspace(20, 400, 60)
    ref = (
        np.array([np.linalg.solve(K - x**2 * M + 1j * x * C, np.eye(n)[0])[0] for x in w])
        * model.rolling_radius**2
    )
    fast = rolling_receptance_with(model, w, "wheel_left", [a])
    np.testing.assert_allclose(fast, ref, rtol=1e-8)


@pytest.mark.parametrize("lam", [0.01, 0.036, 0.1])
def test_equal_peak_gives_equal_peaks_on_undamped_single_mode(lam):
    """Den Hartog: on an undamped single mode the equal-peak design gives two peaks of (almost)
    equal height, both at the fixed-point magnification sqrt(1 + 2/lambda) (physics.md §2).
    Brock's zeta_opt makes the peaks equal only to first order: 0.1 % for lambda <= 0.1."""
    host = single_mode(100.0, 0.0, 1.0)
    a = Absorber(
        "a", 1, "w", "den-hartog", *equal_peak_design(1.0, 100.0, lam), effective_inertia=1.0
    )
    w = TWO_PI * np.linspace(50.0, 150.0, 200_000)
    h = np.abs(rolling_receptance_with(host, w, "w", [a])) * (TWO_PI * 100.0) ** 2
    i = np.flatnonzero((h[1:-1] > h[:-2]) & (h[1:-1] > h[2:])) + 1
    assert i.size == 2
    assert h[i[0]] == pytest.approx(h[i[1]], rel=1e-3)
    assert h[i].max() == pytest.approx(np.sqrt(1 + 2 / lam), rel=2e-3)


def test_effective_inertia_independent_of_normalisation(bench_config):
    """m = mu / phi(d)^2 does not depend on how the shape is scaled (seed §3.2)."""
    model = build_model(bench_config)
    scaled = type(model)(
        **{
            **model.__dict__,
            "shapes": model.shapes * 3.7,
            "modal_inertias": model.modal_inertias * 3.7**2,
        }
    )
    for s in model.stations[::2]:
        assert scaled.effective_inertia(1, s) == pytest.approx(model.effective_inertia(1, s))


def test_rigid_body_mode_limit():
    """Below the first torsion the free wheelset moves as a rigid body: H -> -1/(J_total w^2)."""
    shaft_line, _, _ = two_inertia_docs()
    model = build_model(shaft_line)
    w = np.array([TWO_PI * 0.01])
    h = rolling_receptance(model, w, 0) / model.rolling_radius**2
    assert h[0].real == pytest.approx(-1.0 / (50.0 * w[0] ** 2), rel=1e-6)
