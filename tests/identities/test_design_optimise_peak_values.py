"""The optimiser's fast peak measure is its full-grid peak measure (design.optimise.stack).

Identity: :func:`stack.peak_values` (a coarse grid first, the full grid only around the largest
coarse maxima) and :func:`stack.objectives` give, bit for bit, the resonance peaks of
:func:`stack.measures` (every grid point) for sampled designs on one or several problems: one
and two absorbers, one and two response stations, a robust target's scaled hosts, designs from
close to equal peak to the search's bounds (tuning x/÷4, damping x/÷50). The band-peak memo of
:func:`dvatool.design.absorber.mode_attenuation` returns what it computed for the same design.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.design import absorber as absorber_module
from dvatool.design.absorber import mode_attenuation
from dvatool.design.optimise import stack
from dvatool.design.optimise.search import Goal, _start, apply_batch
from dvatool.design.run import build_model, design_absorbers

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _searches(name, scatter, station, n_abs):
    config = load_config(CONFIGS / f"{name}.toml")
    model = build_model(config)
    absorbers, _ = design_absorbers(config, model)
    goals = {i: Goal(frequency_scatter=scatter) for i in range(n_abs)}
    variants = [
        list(absorbers),
        [replace(absorbers[0], station="wheel_right"), *absorbers[1:]],
        [absorbers[0], *(replace(a, inertia=2.0 * a.inertia) for a in absorbers[1:])],
    ]
    return [_start(model, a, station, goals, None) for a in variants]


CASES = [
    ("ltn_inrets_bench", 0.0, "wheel_left", 2),
    ("ltn_inrets_bench", 0.0, "wheel_left", 1),
    ("ltn_inrets_bench", 0.05, "wheel_left", 2),
    ("ltn_inrets_bench", 0.0, ["wheel_left", "wheel_right"], 2),
]


@pytest.mark.parametrize(("name", "scatter", "station", "n_abs"), CASES)
def test_peak_values_are_the_full_grid_measure(name, scatter, station, n_abs):
    searches = _searches(name, scatter, station, n_abs)
    rng = np.random.default_rng(11)
    old = stack.TWO_LEVEL_FROM
    try:
        stack.TWO_LEVEL_FROM = 1  # the coarse pass for every batch, however small
        for members in (searches[:1], searches):
            st = stack.stack_of([(s.problem, list(s.targets.values())) for s in members])
            for spread in (0.02, 0.3, 1.5):
                for p in (1, 6):
                    n = sum(s.free[i].size for i in range(n_abs) for s in members[:1])
                    zs = rng.uniform(-1.0, 1.0, (p, n)) * spread
                    batch = [
                        apply_batch(s.problem, [s.free[i] for i in range(n_abs)], zs)
                        for s in members
                    ]
                    params = tuple(np.stack(q) for q in zip(*batch, strict=True))
                    full = [value for value, _ in stack.measures(st, params)]
                    fast = stack.peak_values(st, params)
                    for a, b in zip(full, fast, strict=True):
                        assert np.array_equal(a, b)
                    expected = sum(
                        np.max(np.log(v / t.reference[:, None]), axis=-1)
                        for v, t in zip(full, st.targets, strict=True)
                    )
                    assert np.array_equal(stack.objectives(st, params), expected)
    finally:
        stack.TWO_LEVEL_FROM = old


def test_band_peak_memo_returns_what_it_computed():
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    absorbers, _ = design_absorbers(config, model)
    absorber_module._PEAKS.clear()
    first = mode_attenuation(model, absorbers, 1, "wheel_left")
    assert absorber_module._PEAKS  # remembered
    again = mode_attenuation(model, absorbers, 1, "wheel_left")
    absorber_module._PEAKS.clear()
    fresh = mode_attenuation(model, absorbers, 1, "wheel_left")
    assert first == again == fresh
    detuned = [replace(absorbers[0], stiffness=1.1 * absorbers[0].stiffness), absorbers[1]]
    assert mode_attenuation(model, detuned, 1, "wheel_left") != first  # keyed by the design
