"""Sensitivity identities: the design point, zero scatter, reproducibility (docs/sensitivity.md)."""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.design.run import run_design
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se


@pytest.fixture(scope="module")
def bench(bench_config):
    return run_design(bench_config)


@pytest.fixture(scope="module")
def study(bench):
    return se.make_study(bench.model, bench.station, bench.absorbers)


@pytest.mark.parametrize("name", ["inertia", "stiffness", "damping", "frequency", "host_damping"])
def test_sweep_through_design_point_is_the_design(bench, study, name):
    """Factor 1 of every parameter is the designed wheelset: same band-peak attenuation as
    ``dvatool design`` (core peak finder, grid + Brent) to 1e-6 dB."""
    sw = sr.sweep(study, [se.parameter(name)], [np.array([0.9, 1.0, 1.1])])
    expected = bench.modes[0].attenuation_db
    assert sw.metrics.peak_attenuation_db[1] == pytest.approx(expected, abs=1e-6)
    assert sw.design.peak_attenuation_db[0] == pytest.approx(expected, abs=1e-6)
    assert sw.metrics.resonance_frequency_hz[1] == pytest.approx(
        bench.modes[0].peak_frequency_without_hz, rel=1e-9
    )


def test_map_through_design_point_is_the_design(bench, study):
    sw = sr.sweep(
        study,
        [se.parameter("inertia"), se.parameter("stiffness")],
        [np.array([0.8, 1.0]), np.array([1.0, 1.2, 1.4])],
    )
    assert sw.metrics.peak_attenuation_db.shape == (2, 3)
    assert sw.metrics.peak_attenuation_db[1, 0] == pytest.approx(
        bench.modes[0].attenuation_db, abs=1e-6
    )


def test_second_mode_study(bench):
    study2 = se.make_study(bench.model, bench.station, bench.absorbers, mode=2)
    assert study2.perturbed == (1,)
    sw = sr.sweep(study2, [se.parameter("stiffness")], [np.array([1.0])])
    assert sw.metrics.peak_attenuation_db[0] == pytest.approx(
        bench.modes[1].attenuation_db, abs=1e-6
    )


def test_resonance_metric_is_attenuation_at_the_peak_without_absorber(bench, study):
    """At the design point, |R0(f_r)| / |R(f_r)| evaluated with the core receptance."""
    sw = sr.sweep(study, [se.parameter("inertia")], [np.array([1.0])])
    f_r = sw.metrics.resonance_frequency_hz[0]
    r0 = abs(bench.receptance(np.array([f_r]), with_absorbers=False)[0])
    r1 = abs(bench.receptance(np.array([f_r]), with_absorbers=True)[0])
    assert sw.metrics.resonance_attenuation_db[0] == pytest.approx(20 * np.log10(r0 / r1), abs=1e-9)


def test_zero_scatter_yield_is_zero_or_one(study, bench):
    """Degenerate distributions put every sample on the design point."""
    dists = [
        se.distribution(se.parameter("stiffness"), uniform=(1.0, 1.0)),
        se.distribution(se.parameter("frequency"), normal=0.0),
    ]
    design = bench.modes[0].attenuation_db
    below = sr.monte_carlo(study, dists, 50, threshold_db=design - 0.1)
    above = sr.monte_carlo(study, dists, 50, threshold_db=design + 0.1)
    assert below.yield_() == 1.0
    assert above.yield_() == 0.0
    assert np.ptp(below.metrics.peak_attenuation_db) == pytest.approx(0.0, abs=1e-9)


def test_monte_carlo_is_reproducible_with_a_seed(study):
    dists = [
        se.distribution(se.parameter("stiffness"), uniform=0.1),
        se.distribution(se.parameter("frequency"), normal=0.02),
    ]
    a = sr.monte_carlo(study, dists, 3000, seed=7)
    b = sr.monte_carlo(study, dists, 3000, seed=7, workers=2)
    c = sr.monte_carlo(study, dists, 3000, seed=8)
    np.testing.assert_array_equal(a.metrics.peak_attenuation_db, b.metrics.peak_attenuation_db)
    assert a.percentiles() == b.percentiles()
    assert not np.array_equal(a.metrics.peak_attenuation_db, c.metrics.peak_attenuation_db)


def test_monte_carlo_samples_respect_their_distribution(study):
    """uniform = 0.1 keeps every factor in [0.9, 1.1]; normal is truncated at 4 sigma."""
    rng = np.random.default_rng(0)
    u = se.distribution(se.parameter("stiffness"), uniform=0.1).sample(rng, (20000,))
    n = se.distribution(se.parameter("frequency"), normal=0.02).sample(rng, (20000,))
    assert u.min() >= 0.9 and u.max() <= 1.1
    assert abs(n.std() - 0.02) < 1e-3 and np.abs(n - 1).max() <= 0.08 + 1e-12


def test_threshold_interval_interpolates():
    v = np.array([0.5, 1.0, 1.5])
    a = np.array([10.0, 20.0, 10.0])
    assert sr.threshold_interval(v, a, 15.0, 1.0) == (0.75, 1.25)
    assert sr.threshold_interval(v, a, 5.0, 1.0) == (None, None)  # never crosses
    assert sr.threshold_interval(v, a, 25.0, 1.0) == (None, None)


def test_fast_path_equals_eigenvalue_path_on_scattered_bench(study):
    """Tracked poles (the fast path) against every design's own eigenvalues, on Monte Carlo
    designs of the bench (the absorber scattered +-20 %, host frequency 3 %): same band peaks
    to 0.01 dB (in practice to round-off)."""
    from dvatool.model import fastpeak as fp

    rng = np.random.default_rng(11)
    n = 400
    batch = study.batch(n)
    for name, width in (("inertia", 0.2), ("stiffness", 0.2), ("damping", 0.5)):
        batch = se.parameter(name).apply(study, batch, rng.uniform(1 - width, 1 + width, n))
    batch = se.parameter("frequency").apply(study, batch, 1 + 0.03 * rng.standard_normal(n))
    lo, hi = study.band(batch.natural_omega)
    fast = fp.band_peaks(study.system, batch, lo, hi, seeds=study.seeds)
    exact = fp.band_peaks(study.system, batch, lo, hi)
    assert fast.exact_poles < n // 4  # the fast path did most of the work
    np.testing.assert_allclose(20 * np.log10(fast.magnitude / exact.magnitude), 0.0, atol=0.01)
