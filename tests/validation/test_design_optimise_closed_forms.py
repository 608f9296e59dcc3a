"""Optimised absorbers against published closed forms and the seed's Table 1."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.design.absorber import (
    Absorber,
    equal_peak_design,
    mode_attenuation,
    rolling_receptance_with,
)
from dvatool.design.optimise import Goal, loss_factor_design, optimise_absorber
from dvatool.design.run import build_model, design_absorbers
from dvatool.model.peaks import find_peak
from dvatool.model.wheelset import TWO_PI, modal_model

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
F1 = 100.0  # Hz, host of the closed-form tests


def undamped_host(zeta: float = 0.0):
    """One torsional mode, unit modal inertia and shape, r = 1: |R| k_1 is the amplitude
    magnification factor x_1 k_1 / F of the textbooks (force on the primary mass)."""
    return modal_model(["w"], [F1], [zeta], [1.0], np.array([[1.0]]), rolling_radius=1.0)


def equal_peak_absorber(lam: float) -> Absorber:
    j, k, c = equal_peak_design(1.0, F1, lam)
    return Absorber("A", 1, "w", "den-hartog", float(j), float(k), float(c), effective_inertia=1.0)


def magnification(g, tuning, zeta, lam):
    """x_1 k_1 / F of an undamped primary with a Voigt absorber (Den Hartog's system);
    g = omega / omega_1, tuning = omega_a / omega_1."""
    num = tuning**2 - g**2 + 2j * zeta * tuning * g
    den = (1 - g**2) * (tuning**2 - g**2) - lam * tuning**2 * g**2
    den = den + 2j * zeta * tuning * g * (1 - g**2 - lam * g**2)
    return np.abs(num / den)


def brute_force_peak(tuning, zeta, lam):
    """Maximum over frequency by a 10^6-point grid plus golden refinement (independent of
    dvatool's peak finders)."""
    from scipy.optimize import minimize_scalar

    g = np.linspace(0.5, 2.0, 1_000_001)
    h = magnification(g, tuning, zeta, lam)
    i = int(np.argmax(h))
    res = minimize_scalar(
        lambda x: -magnification(x, tuning, zeta, lam),
        bounds=(g[i - 1], g[i + 1]),
        method="bounded",
        options={"xatol": 1e-13},
    )
    return max(-res.fun, h[i])


def nishihara_asami(lam):
    """Exact H-infinity optimum of a Voigt DVA on an undamped primary (force excitation,
    displacement response): Nishihara & Asami, J. Vib. Acoust. 124 (2002) 576-582,
    DOI 10.1115/1.1500335, the closed forms for the tuning and damping ratios."""
    tuning = (2 / (1 + lam)) * np.sqrt(
        2
        * (16 + 23 * lam + 9 * lam**2 + 2 * (2 + lam) * np.sqrt(4 + 3 * lam))
        / (3 * (64 + 80 * lam + 27 * lam**2))
    )
    zeta = 0.25 * np.sqrt((8 + 9 * lam - 4 * np.sqrt(4 + 3 * lam)) / (1 + lam))
    return tuning, zeta


@pytest.mark.parametrize("lam", [0.036, 0.25])
def test_h_infinity_matches_nishihara_asami_2002(lam):
    """Nishihara & Asami (2002), exact H-infinity optimum, undamped primary.

    The closed form was checked independently (brute-force minimax of max_g |x_1 k / F| over
    tuning and damping by Nelder-Mead, while writing this test): it agrees to 1e-8. Tolerances:
    tuning 1e-6, damping ratio 2e-5 (the optimiser's xatol 1e-6 on log-parameters; the minimax
    is flat along the damping direction), peak 1e-8 relative. At lambda = 0.25 the exact optimum
    differs from Den Hartog's by 2e-4 in tuning, 1 % in damping, 0.09 % in peak: the test
    resolves the difference.
    """
    absorber = optimise_absorber(undamped_host(), equal_peak_absorber(lam), "w", Goal())
    tuning, zeta = nishihara_asami(lam)
    k1 = (TWO_PI * F1) ** 2
    assert absorber.optimisation.converged
    assert absorber.tuned_frequency_hz / F1 == pytest.approx(tuning, rel=1e-6)
    assert absorber.damping_ratio == pytest.approx(zeta, rel=2e-5)
    exact_peak = brute_force_peak(tuning, zeta, lam)
    assert absorber.optimisation.objective * k1 == pytest.approx(exact_peak, rel=1e-8)
    den_hartog_peak = brute_force_peak(1 / (1 + lam), np.sqrt(3 * lam / (8 * (1 + lam))), lam)
    assert exact_peak < den_hartog_peak
    # the fixed points bound every design from below: the exact optimum sits just above
    assert exact_peak > np.sqrt(1 + 2 / lam)


@pytest.mark.parametrize("lam", [0.036, 0.25])
def test_h2_matches_warburton_white_noise(lam):
    """H2 optimum for white-noise force on an undamped primary, minimising the primary's
    mean-square displacement, int_0^inf |x_1 / F|^2 d omega (Crandall & Mark 1963; Warburton,
    Earthquake Eng. Struct. Dyn. 10 (1982) 381-401, Table I): tuning sqrt(1 + lam/2) / (1 + lam),
    zeta = sqrt(lam (1 + 3 lam / 4) / (4 (1 + lam)(1 + lam / 2))). Checked independently with
    scipy quad + Nelder-Mead (1e-8). That is our receptance (torque on the host, rotation of
    the host) and our H2 criterion once the band covers 0.1 Hz - 100 kHz (the low-frequency
    static part it leaves out is independent of the absorber). Tolerance 1e-5 (Gauss-Legendre
    quadrature, optimiser tolerance)."""
    goal = Goal("h2", band_hz=(0.1, 1e5))
    absorber = optimise_absorber(undamped_host(), equal_peak_absorber(lam), "w", goal)
    tuning = np.sqrt(1 + lam / 2) / (1 + lam)
    zeta = np.sqrt(lam * (1 + 3 * lam / 4) / (4 * (1 + lam) * (1 + lam / 2)))
    assert absorber.optimisation.converged
    assert absorber.tuned_frequency_hz / F1 == pytest.approx(tuning, rel=1e-5)
    assert absorber.damping_ratio == pytest.approx(zeta, rel=1e-5)


def test_h2_in_the_attenuation_band_departs_from_white_noise():
    """With physics.md §2's band (0.5 - 2 f_1) the H2 optimum is not the white-noise one: the
    band cuts the absorber-dependent skirts (lambda = 0.25: tuning +1.6e-4, damping +8e-4).
    Guards against a band that is silently ignored."""
    lam = 0.25
    absorber = optimise_absorber(undamped_host(), equal_peak_absorber(lam), "w", Goal("h2"))
    tuning = np.sqrt(1 + lam / 2) / (1 + lam)
    assert abs(absorber.tuned_frequency_hz / F1 / tuning - 1) > 5e-5


def test_damped_host_optimum_beats_equal_peak_with_equal_peaks():
    """Damped host (zeta_1 = 2 %, lambda = 0.05; no closed form, physics.md §2): the
    H-infinity design's band peak is below the equal-peak design's, and its two resonance
    peaks, each located by the core's peak finder, are equal to within 1e-5 (relative; the
    optimiser's tolerance on log k, log c is 1e-6, and the minimax optimum is where the two
    peaks cross)."""
    model = undamped_host(zeta=0.02)
    start = equal_peak_absorber(0.05)
    absorber = optimise_absorber(model, start, "w", Goal())
    assert absorber.optimisation.objective_db < absorber.optimisation.objective_equal_peak_db - 0.01

    def mag(w):
        return np.abs(rolling_receptance_with(model, w, "w", [absorber]))

    omega = TWO_PI * F1 * np.geomspace(0.5, 2.0, 20001)
    m = mag(omega)
    interior = np.flatnonzero((m[1:-1] > m[:-2]) & (m[1:-1] >= m[2:])) + 1
    assert interior.size == 2
    peaks = [find_peak(mag, omega[i - 1], omega[i + 1])[1] for i in interior]
    assert peaks[0] == pytest.approx(peaks[1], rel=1e-5)


def test_loss_factor_on_bench_behaves_like_table_1_realised_row():
    """Seed Table 1: the optimum absorber gave 23 dB on mode 1, the realised one (a material
    with eta ~ 0.6, physics.md §2) 18 dB: 5 dB lost because stiffness and damping cannot be
    chosen independently (§3.4). On the bench config, A1 alone, a Voigt material of eta = 0.6
    with the best tuning loses several dB against the unconstrained optimum (6.4 dB, pinned in
    tests/regression), more than the realised row's measured loss since our model's modal
    damping (0.5 %) is an assumption; tolerance: the loss within 3-8 dB (Table 1: 5 dB), the
    needed loss factor 2 zeta_opt ~ 0.22 (physics.md §3: 0.228 for equal peak), and the
    ordering realised row (as built, 16.0 dB here) < best tuning for that material < optimum."""
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    a1 = design_absorbers(config, model)[0][0]
    design = loss_factor_design(model, a1, "wheel_left", 0.6, damping_model="voigt")
    done = design.optimisation
    vs_free = done.comparison
    assert done.converged
    assert vs_free.loss_factor_given == pytest.approx(0.6)
    assert vs_free.loss_factor_needed == pytest.approx(0.223, abs=0.005)
    assert done.attenuation_db < vs_free.attenuation_unconstrained_db
    assert 3.0 < vs_free.attenuation_lost_db < 8.0
    realised = config_realised_attenuation()
    assert realised < done.attenuation_db < done.attenuation_equal_peak_db


def config_realised_attenuation() -> float:
    config = load_config(CONFIGS / "ltn_inrets_bench_realised.toml")
    model = build_model(config)
    absorbers = design_absorbers(config, model)[0]
    return mode_attenuation(model, absorbers, 1, "wheel_left").attenuation_db


UNDAMPED_CONFIG = """
name = "undamped single mode"
[wheelset]
rolling_radius = 1.0
[[wheelset.modes]]
frequency = 100.0
damping_ratio = 0.0
modal_inertia = 1.0
shape = { w = 1.0 }
[[absorbers]]
name = "A"
mode = 1
station = "w"
inertia_ratio = 0.036
method = "h-infinity"
[criteria]
min_attenuation_db = 10.0
"""


def test_undamped_host_designs_and_h_infinity_is_nishihara_asami(tmp_path):
    """The textbook case through ``dvatool design``: a targeted mode with zero damping designs
    (Den Hartog; Nishihara & Asami 2002), the attenuation is null with the reason, the peak
    with the absorber is reported, and H-infinity on the resonance peaks (physics.md §2) is
    the closed-form optimum: peak x k_1 equal to the brute-force peak of the closed-form
    design to 1e-6 (the issue's tolerance), tuning to 1e-6. The criterion on it is "not
    evaluated", with the reason, and does not fail the run."""
    import json
    import tomllib

    from typer.testing import CliRunner

    from dvatool.cli import app
    from dvatool.config import parse_config
    from dvatool.design.run import run_design

    lam = 0.036
    result = run_design(parse_config(tomllib.loads(UNDAMPED_CONFIG), "undamped"))
    mode = result.modes[0]
    assert (
        mode.attenuation_db is None and mode.note == "the host is undamped: its peak is unbounded"
    )
    tuning, _ = nishihara_asami(lam)
    k1 = (TWO_PI * F1) ** 2
    assert result.absorbers[0].tuned_frequency_hz / F1 == pytest.approx(tuning, rel=1e-6)
    exact = brute_force_peak(tuning, nishihara_asami(lam)[1], lam)
    assert mode.peak_with * k1 == pytest.approx(exact, rel=1e-6)

    path = tmp_path / "undamped.toml"
    path.write_text(UNDAMPED_CONFIG)
    run = CliRunner().invoke(app, ["design", str(path), "-f", "json"])
    assert run.exit_code == 0, run.output
    payload = json.loads(run.stdout)
    assert payload["modes"][0]["attenuation_db"] is None
    assert payload["modes"][0]["attenuation_note"] == mode.note
    assert payload["modes"][0]["peak_with"] == pytest.approx(mode.peak_with, rel=1e-12)
    assert "min_attenuation_db[mode 1]: not evaluated: the host is undamped" in run.stderr
    table = CliRunner().invoke(app, ["design", str(path)])
    assert "attenuation not given: the host is undamped" in table.stdout
