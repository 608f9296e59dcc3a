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
    # parameter: (band-peak attenuation dB, attenuation at resonance dB) at FACTORS.
    # Re-pinned when A2 moved to the gear (Table 1's arrangement, docs/placement.md): A1 is no
    # longer detuned by A2's inertia at the wheel. The resonance-peak definition of the band
    # peak (physics.md §2) changes none of these mode-1 values (checked: the same to 1e-4 dB
    # with the band maximum).
    "inertia": ([4.9370, 15.7981, 18.4188, 14.2106], [11.8712, 21.2022, 22.0885, 19.1617]),
    "stiffness": ([10.4165, 17.0903, 17.5963, 10.6460], [12.0487, 19.2410, 24.7110, 21.2846]),
    "damping": ([19.7899, 22.2604, 22.7122, 21.0648], [28.6144, 25.5928, 22.7762, 21.2416]),
    "frequency": ([1.7709, 10.5796, 13.5888, 7.7026], [14.0539, 20.3534, 16.6582, 10.3135]),
    "host_damping": ([28.6259, 24.7079, 21.4008, 19.6205], [29.7926, 25.8769, 22.5725, 20.7939]),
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
    # re-pinned with A2 at the gear (see PINNED): every sample is above 15 dB now
    assert mc.yield_() == 1.0
    pct = mc.percentiles()
    assert pct["1"] == pytest.approx(18.1846, abs=2e-4)
    assert pct["5"] == pytest.approx(19.1786, abs=2e-4)
    assert pct["50"] == pytest.approx(21.6047, abs=2e-4)
