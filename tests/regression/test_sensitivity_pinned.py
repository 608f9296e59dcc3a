"""Pinned sensitivity results of the bench config (golden values from dvatool 0.1.0 with the
issue-5 sensitivity; a change here must be explained in the commit)."""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.design.run import run_design
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se

FACTORS = np.array([0.5, 0.8, 1.2, 1.5])
PINNED = {
    # parameter: (band-peak attenuation dB, attenuation at resonance dB) at FACTORS
    "inertia": ([5.9410, 13.2555, 21.9508, 16.8687], [25.0435, 27.4677, 22.3275, 19.6877]),
    "stiffness": ([12.2617, 19.9862, 14.7523, 9.4605], [22.0874, 22.2629, 29.0881, 28.0840]),
    "damping": ([19.0549, 20.5731, 20.3174, 19.4126], [28.0788, 26.9267, 26.1969, 25.9118]),
    "frequency": ([2.4756, 9.1403, 17.2028, 14.7462], [24.1639, 27.0479, 22.9368, 27.5045]),
    "host_damping": ([26.1915, 22.4074, 19.2685, 17.6071], [32.3481, 28.3632, 24.9712, 23.1302]),
}


@pytest.fixture(scope="module")
def study(bench_config):
    result = run_design(bench_config)
    return se.make_study(result.model, result.station, result.absorbers)


@pytest.mark.parametrize("name", sorted(PINNED))
def test_pinned_sweeps(study, name):
    sw = sr.sweep(study, [se.parameter(name)], [FACTORS])
    peak, resonance = PINNED[name]
    np.testing.assert_allclose(sw.metrics.peak_attenuation_db, peak, atol=2e-4)
    np.testing.assert_allclose(sw.metrics.resonance_attenuation_db, resonance, atol=2e-4)


def test_pinned_monte_carlo(study, bench_config):
    scatter = bench_config.sensitivity.scatter
    dists = [
        se.distribution(se.PARAMETERS[k], normal=v.normal, uniform=v.uniform)
        for k in type(scatter).model_fields
        if (v := getattr(scatter, k)) is not None
    ]
    mc = sr.monte_carlo(study, dists, 20000, seed=0)
    assert mc.yield_() == pytest.approx(0.99755, abs=2e-4)  # a few samples at 15 dB
    pct = mc.percentiles()
    assert pct["5"] == pytest.approx(16.9635, abs=2e-4)
    assert pct["50"] == pytest.approx(20.5621, abs=2e-4)
