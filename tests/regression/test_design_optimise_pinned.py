"""Pinned optimisation results on the reference configs (golden numbers from this code,
dvatool 0.1.0, 2026-12; a change here is a change of behaviour, not necessarily a bug)."""

from __future__ import annotations

from pathlib import Path

import pytest

from dvatool.config import load_config, parse_config
from dvatool.design.run import run_design
from dvatool.io.toml import read_toml

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def bench(methods, **absorber_keys):
    data = read_toml(CONFIGS / "ltn_inrets_bench.toml")
    data["absorbers"] = data["absorbers"][: len(methods)]
    for spec, method in zip(data["absorbers"], methods, strict=True):
        spec["method"] = method
        spec.update(absorber_keys)
    return data


def run(data):
    return run_design(parse_config(data, "bench"), "bench")


def test_joint_h_infinity_bench():
    # re-pinned: A2 at the gear and H-infinity on the resonance peaks (physics.md §2); on the
    # band maximum A2 had been pushed to 430 Hz to lower the band edge on mode 1's flank
    result = run(bench(["h-infinity", "h-infinity"]))
    assert [m.attenuation_db for m in result.modes] == pytest.approx([23.293, 17.774], abs=0.01)
    a1, a2 = result.absorbers
    assert a1.tuned_frequency_hz == pytest.approx(228.00, abs=0.05)
    assert a2.tuned_frequency_hz == pytest.approx(452.74, abs=0.1)


def test_one_by_one_h_infinity_bench():
    data = bench(["h-infinity", "h-infinity"])
    data["design"] = {"joint": False}
    result = run(data)
    # re-pinned as test_joint_h_infinity_bench
    assert [m.attenuation_db for m in result.modes] == pytest.approx([23.294, 17.773], abs=0.01)


def test_loss_factor_bench_a1():
    result = run(bench(["loss-factor"], loss_factor=0.6, damping_model="voigt"))
    a1 = result.absorbers[0]
    assert a1.optimisation.attenuation_db == pytest.approx(16.90, abs=0.01)
    assert a1.optimisation.comparison.attenuation_unconstrained_db == pytest.approx(23.30, abs=0.01)
    assert a1.optimisation.comparison.attenuation_lost_db == pytest.approx(6.40, abs=0.02)
    assert a1.tuned_frequency_hz == pytest.approx(219.14, abs=0.05)


def test_robust_h_infinity_bench_a1():
    result = run(bench(["h-infinity"], robust={"frequency_scatter": 0.05}))
    e = result.absorbers[0].optimisation.robust
    assert e.attenuation_nominal_db == pytest.approx(22.879, abs=0.01)
    assert e.attenuation_worst_db == pytest.approx(20.339, abs=0.01)
    assert e.attenuation_worst_equal_peak_db == pytest.approx(20.011, abs=0.01)


def test_h2_bench_a1():
    result = run(bench(["h2"]))
    a1 = result.absorbers[0]
    assert a1.tuned_frequency_hz == pytest.approx(231.738, abs=0.01)
    assert a1.damping_ratio == pytest.approx(0.09223, abs=1e-4)


def test_reference_configs_still_equal_peak():
    result = run_design(load_config(CONFIGS / "ltn_inrets_bench.toml"))
    # A2 at the gear: Table 1's optimum on mode 1 (seed: 23 dB), resonance peaks (physics.md §2)
    assert [m.attenuation_db for m in result.modes] == pytest.approx([22.88, 17.60], abs=0.01)
