"""Limits and consistency of the absorber optimisers (dvatool.design.optimise)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dvatool.config import load_config
from dvatool.design.absorber import mode_attenuation
from dvatool.design.optimise import (
    Goal,
    loss_factor_design,
    optimise_absorber,
    optimise_absorbers,
    scaled_model,
)
from dvatool.design.optimise.problem import OptimisationProblem
from dvatool.design.run import build_model, design_absorbers

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.fixture(scope="module")
def bench():
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    return model, design_absorbers(config, model)[0]


def test_no_goal_changes_nothing(bench):
    model, absorbers = bench
    assert optimise_absorbers(model, absorbers, "wheel_left", [None, None]) == absorbers


def test_scaled_model_by_one_is_the_model(bench):
    model, _ = bench
    same = scaled_model(model, 1.0)
    np.testing.assert_array_equal(same.frequencies_hz, model.frequencies_hz)


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    tuning=st.floats(0.8, 1.2),
    damping=st.floats(0.3, 3.0),
    scale=st.sampled_from([0.95, 1.0, 1.05]),
)
def test_fast_band_peak_equals_core_peak_finder(bench, tuning, damping, scale):
    """The optimiser's dedicated peak evaluation (grid + parabolic refinement) gives the
    core's band maximum (grid + Brent, physics.md §2) to 1e-9, for detuned designs and
    scaled hosts."""
    model, absorbers = bench
    a1 = absorbers[0].with_parameters(
        stiffness=absorbers[0].stiffness * tuning**2, damping=absorbers[0].damping * damping
    )
    designs = [a1, absorbers[1]]
    problem = OptimisationProblem(model, designs, "wheel_left")
    target = problem.target(1, "peak", np.array([scale]), 0.005)
    fast = problem.measure(target, (problem.stiffness, problem.damping, problem.loss))[0]
    core = mode_attenuation(scaled_model(model, scale), designs, 1, "wheel_left").peak_with
    assert fast == pytest.approx(core, rel=1e-9)


def test_h_infinity_never_loses_against_equal_peak(bench):
    """Started from equal peak, the minimax can only go down (objective and attenuation)."""
    model, absorbers = bench
    a = optimise_absorber(model, absorbers[0], "wheel_left", Goal(), others=[absorbers[1]])
    assert a.optimisation.objective_db <= a.optimisation.objective_equal_peak_db
    assert a.optimisation.attenuation_gain_db >= 0.0


def test_material_with_the_needed_loss_factor_loses_nothing(bench):
    """A Voigt material whose eta is the loss factor the unconstrained optimum needs
    (2 zeta_opt, physics.md §3) reaches the unconstrained attenuation (to 0.05 dB)."""
    model, absorbers = bench
    first = loss_factor_design(model, absorbers[0], "wheel_left", 0.6, damping_model="voigt")
    needed = first.optimisation.comparison.loss_factor_needed
    again = loss_factor_design(model, absorbers[0], "wheel_left", needed, damping_model="voigt")
    assert again.optimisation.comparison.attenuation_lost_db == pytest.approx(0.0, abs=0.05)
    assert again.optimisation.attenuation_db == pytest.approx(
        first.optimisation.comparison.attenuation_unconstrained_db, abs=0.05
    )


def test_hysteretic_material_is_a_loss_factor_on_the_spring(bench):
    """A hysteretic design carries eta on the spring and no viscous damping; its equivalent
    damping ratio is eta / 2 at any tuning."""
    model, absorbers = bench
    a = loss_factor_design(model, absorbers[0], "wheel_left", 0.3)
    assert a.damping == 0.0 and a.loss_factor == pytest.approx(0.3)
    assert a.equivalent_damping_ratio == pytest.approx(0.15)
    assert a.optimisation.damping_model == "hysteretic"


def test_robust_design_trades_nominal_for_worst_case(bench):
    """Robust (+-5 % host frequency): the worst case is no worse than the equal-peak
    design's worst case, and the nominal attenuation no better than the nominal optimum's."""
    model, absorbers = bench
    robust = optimise_absorber(model, absorbers[0], "wheel_left", Goal(frequency_scatter=0.05))
    nominal = optimise_absorber(model, absorbers[0], "wheel_left", Goal())
    e = robust.optimisation.robust
    assert e.attenuation_worst_db >= e.attenuation_worst_equal_peak_db
    assert e.attenuation_worst_db <= e.attenuation_nominal_db
    assert e.attenuation_nominal_db <= nominal.optimisation.attenuation_db + 1e-6


def test_joint_design_wins_back_the_detuning_by_the_second_absorber(bench):
    """On the bench, A2 (mode 2) at the same wheel detunes A1: mode 1 drops from 22.87 dB
    (A1 alone) to 20.66 dB (both, equal peak). Optimised on the full model, mode 1 gets at
    least the A1-alone figure back, and neither mode is worse than with equal peak."""
    model, absorbers = bench
    alone = mode_attenuation(model, absorbers[:1], 1, "wheel_left").attenuation_db
    designs = optimise_absorbers(model, absorbers, "wheel_left", [Goal(), Goal()])
    a1, a2 = designs
    assert a1.optimisation.attenuation_db >= alone
    assert a1.optimisation.attenuation_gain_db > 0 and a2.optimisation.attenuation_gain_db >= 0
    assert a1.optimisation.joint and a1.optimisation.converged and a2.optimisation.converged
