"""Validation of the core against the seed's published values (Collette et al. 2009, Table 1)
and physics.md §2's back-computation of it."""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.design.absorber import Absorber, equal_peak_design, equal_peak_tuning, mode_attenuation
from dvatool.design.run import run_design
from tests.conftest import single_mode


def test_table1_optimum_row_from_bench_config(bench_config):
    """Seed Table 1, 'Optimum (Den Hartog)': k_a = 4.1405 kN m/rad, c_a = 0.6647 N m s/rad for
    lambda = 0.036, to the table's printed precision (half a unit of its last digit: stricter
    than the 4 significant digits the issue asks)."""
    result = run_design(bench_config)
    a1 = next(a for a in result.absorbers if a.mode == 1)
    assert a1.stiffness == pytest.approx(4140.5, abs=0.05), a1.stiffness
    assert a1.damping == pytest.approx(0.6647, abs=5e-5), a1.damping


def test_back_computed_table_of_physics_md(bench_config):
    """physics.md §2 table: zeta_opt 0.114153, f_a 226.342 Hz, J_a 2.04722e-3 kg m^2,
    m 5.68672e-2 kg m^2 (6 significant digits, the table's precision)."""
    a1 = run_design(bench_config).absorbers[0]
    assert a1.damping_ratio == pytest.approx(0.114153, rel=5e-6)
    assert a1.tuned_frequency_hz == pytest.approx(226.342, rel=5e-6)
    assert a1.inertia == pytest.approx(2.04722e-3, rel=5e-6)
    assert a1.effective_inertia == pytest.approx(5.68672e-2, rel=5e-6)


def test_equal_peak_formulas_seed_eqs_1_2():
    """Seed Eqs. 1-2 for lambda = 0.036: beta = 1/1.036, zeta_opt = sqrt(3*0.036/(8*1.036))."""
    beta, zeta = equal_peak_tuning(0.036)
    assert beta == pytest.approx(1 / 1.036, rel=1e-15)
    assert zeta == pytest.approx(np.sqrt(0.108 / 8.288), rel=1e-15)
    # the paper's eta_opt = 2 zeta_opt = 0.228 (physics.md §3)
    assert 2 * zeta == pytest.approx(0.228, abs=5e-4)


def test_single_mode_estimate_of_table1_attenuation():
    """physics.md §2: with zeta_1 = 0.5 % the single-mode estimate of the optimum's attenuation
    is 22.9 dB (Table 1: 23 dB). Tolerance 0.05 dB (the value is quoted to 0.1 dB)."""
    m = 5.68672e-2
    host = single_mode(234.49, 0.005, m, radius=0.115)
    a = Absorber(
        "A1", 1, "w", "den-hartog", *equal_peak_design(m, 234.49, 0.036), effective_inertia=m
    )
    att = mode_attenuation(host, [a], 1, "w")
    assert att.attenuation_db == pytest.approx(22.9, abs=0.05)
    # the JSON example: peak_without 1.07e-5 m/N, peak_with 7.7e-7 m/N
    assert att.peak_without == pytest.approx(1.07e-5, rel=5e-3)
    assert att.peak_with == pytest.approx(7.7e-7, rel=1e-2)


def test_realised_row_gives_fewer_db_than_optimum(bench_config, realised_config):
    """Seed Table 1: the realised absorber (k_a 3.4124 kN m/rad, c_a 1.748 N m s/rad) gave 18 dB
    against 23 dB for the optimum on mode 1. Our model gives fewer dB for it too; the size of
    the loss is model-dependent (the paper's 18 dB is measured), so only the ordering and a
    loss of a few dB are checked here (the exact figure is pinned in tests/regression)."""
    opt = run_design(bench_config)
    real = run_design(realised_config)
    a1_only = mode_attenuation(opt.model, opt.absorbers[:1], 1, opt.station).attenuation_db
    loss = a1_only - real.modes[0].attenuation_db
    assert 3.0 < loss < 10.0, loss
