"""The optimisers' searches in C are the numpy searches (design.optimise.ckernel, _cpeak.c).

Identities, on the shipped bench configs and on a generated family of wheelsets (2-4 torsion
modes from 30 to 600 Hz, some close, with and without a rigid body, damping 0.2-3 %, random
shapes; one or two absorbers on modes 1-2 at a station of large amplitude, lambda 1-6 %; one
or two response stations; nominal and robust targets; joint or one by one):

- the C objective and peaks are the numpy path's (the full-grid measure of
  :func:`dvatool.design.optimise.stack.measures`) to round-off, 1e-12 relative, for sampled
  designs from near equal peak to the search's bounds;
- C's Nelder-Mead takes the numpy Nelder-Mead's steps: the same evaluation count and the same
  vertex to 1e-12 from the same simplex;
- a whole optimisation (``optimise_absorbers``) gives the same designs (k_a, c_a to 1e-12
  relative), the same evaluation counts and the same figures (1e-9 dB) on either path, but
  where a comparison of two values within round-off goes the other way (2 of the 40 slow
  cases: strict expected failures, with the reason);
- a joint objective of a robust target (scaled hosts) beside a nominal one is the numpy one;
- three absorbers (Gaussian elimination in C, LAPACK on numpy) give the same objective and
  designs; on two generated three-absorber wheelsets the numpy objective of 8 or more designs
  at once had missed the highest peak (a coarse first pass, now off);
- the searches C does not cover take the numpy path (no context): H2, a material spring.
"""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config, parse_config
from dvatool.design.optimise import ckernel, stack
from dvatool.design.optimise.search import (
    FATOL_PER_XATOL2,
    Goal,
    _start,
    apply_batch,
    optimise_absorbers,
)
from dvatool.design.optimise.simplex import drive, nelder_mead
from dvatool.design.run import build_model, design_absorbers

pytestmark = pytest.mark.skipif(
    not ckernel.AVAILABLE, reason="the C extension _cpeak is not built (no C compiler at install)"
)

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
STATIONS = ["wheel_left", "gear", "wheel_right"]


@pytest.fixture
def numpy_path():
    """Run with the C path switched off, then on again."""
    ckernel.ENABLED = False
    yield
    ckernel.ENABLED = True


def generated(seed: int, absorbers: int = 2) -> tuple[dict, list[Goal], bool]:
    """One wheelset of the family (module docstring): config dict, goals, joint; up to
    ``absorbers`` absorbers."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 5))
    f = np.sort(rng.uniform(30.0, 600.0, n))
    if rng.random() < 0.3:  # close modes
        f[1:] = f[0] * np.cumprod(rng.uniform(1.1, 1.4, n - 1))
    modes = []
    if rng.random() < 0.5:
        shape = dict.fromkeys(STATIONS, 1.0)
        modes.append(
            {"frequency": 0.0, "modal_inertia": float(rng.uniform(50, 500)), "shape": shape}
        )
    for fk in f:
        sh = rng.uniform(-1.0, 1.0, 3)
        sh /= np.max(np.abs(sh))
        modes.append(
            {
                "frequency": float(fk),
                "damping_ratio": float(rng.uniform(0.002, 0.03)),
                "modal_inertia": float(rng.uniform(1.0, 100.0)),
                "shape": dict(zip(STATIONS, map(float, sh), strict=True)),
            }
        )
    first = 1 if modes[0]["frequency"] == 0.0 else 0
    specs = []
    for j in range(int(rng.integers(1, absorbers + 1))):
        mode = int(rng.integers(1, min(n, 2) + 1))
        shape = modes[first + mode - 1]["shape"]
        station = max(STATIONS, key=lambda s, sh=shape: abs(sh[s]) * rng.uniform(0.5, 1.0))
        specs.append(
            {
                "name": f"A{j + 1}",
                "mode": mode,
                "station": station,
                "inertia_ratio": float(rng.uniform(0.01, 0.06)),
                "method": "den-hartog",
            }
        )
    response = STATIONS[0] if rng.random() < 0.7 else [STATIONS[0], STATIONS[2]]
    data = {
        "name": f"generated {seed}",
        "wheelset": {"rolling_radius": 0.46, "response_station": response, "modes": modes},
        "absorbers": specs,
    }
    scatter = 0.05 if rng.random() < 0.2 else 0.0
    goals = [Goal("h-infinity", frequency_scatter=scatter) for _ in specs]
    return data, goals, bool(rng.random() < 0.8)


def _search(data: dict, goals: list[Goal]):
    config = parse_config(copy.deepcopy(data), data["name"])
    model = build_model(config)
    start, _ = design_absorbers(config, model)
    station = config.wheelset.response_station
    return model, start, station, _start(model, start, station, dict(enumerate(goals)), None)


def _bench(n_abs: int = 2, scatter: float = 0.0, station="wheel_left"):
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    start, _ = design_absorbers(config, model)
    start = start[:n_abs]
    goals = {i: Goal(frequency_scatter=scatter) for i in range(n_abs)}
    return _start(model, start, station, goals, None)


SEARCHES = {
    "bench, two absorbers": lambda: _bench(),
    "bench, one absorber": lambda: _bench(1),
    "bench, robust": lambda: _bench(2, 0.05),
    "bench, two response stations": lambda: _bench(2, 0.0, ["wheel_left", "wheel_right"]),
    **{f"generated {s}": (lambda s=s: _search(*generated(s)[:2])[3]) for s in (1, 7, 18, 22)},
}


@pytest.mark.parametrize("name", list(SEARCHES))
def test_objective_and_peaks_are_the_numpy_full_grid_measure(name):
    s = SEARCHES[name]()
    rng = np.random.default_rng(5)
    chosen = s.chosen
    for sel in [[i] for i in chosen] + ([chosen] if len(chosen) > 1 else []):
        free = [s.free[i] for i in sel]
        targets = list({s.targets[i].mode: s.targets[i] for i in sel}.values())
        _check_objective(s.problem, targets, free, rng)


def _check_objective(problem, targets, free, rng):
    """C's peaks and objective against the numpy full-grid measure, for sampled designs."""
    ctx = ckernel.context(problem, targets, free)
    assert ctx is not None
    n = sum(f.size for f in free)
    bound = np.log(4.0)  # the search's bounds (tuning x/÷4)
    zs = np.vstack([np.zeros(n), rng.uniform(-bound, bound, (40, n)) * rng.uniform(0, 1, (40, 1))])
    params = apply_batch(problem, free, zs)
    full = [
        stack.measures(problem.peak_stack([t]), tuple(p[None] for p in params)) for t in targets
    ]
    expected_peaks = [f[0][0][0] for f in full]  # each (n_p, n_h)
    for ours, theirs in zip(ckernel.peaks(ctx, zs), expected_peaks, strict=True):
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=0)
    expected = sum(
        np.max(np.log(value / t.reference), axis=-1)
        for value, t in zip(expected_peaks, targets, strict=True)
    )
    np.testing.assert_allclose(ckernel.objectives(ctx, zs), expected, rtol=0, atol=1e-12)
    numpy_objective = problem.objectives(targets, params)
    np.testing.assert_allclose(ckernel.objectives(ctx, zs), numpy_objective, rtol=0, atol=1e-12)


def test_a_robust_target_beside_a_nominal_one():
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    start, _ = design_absorbers(config, model)
    goals = {0: Goal(frequency_scatter=0.05), 1: Goal()}
    s = _start(model, start, ["wheel_left", "wheel_right"], goals, None)
    targets = [s.targets[0], s.targets[1]]
    assert targets[0].scales.size == 5 and targets[1].scales.size == 1
    _check_objective(s.problem, targets, [s.free[0], s.free[1]], np.random.default_rng(3))


@pytest.mark.parametrize("name", ["bench, two absorbers", "bench, robust", "generated 7"])
def test_nelder_mead_takes_the_numpy_steps(name):
    s = SEARCHES[name]()
    free = [s.free[i] for i in s.chosen]
    targets = list({s.targets[i].mode: s.targets[i] for i in s.chosen}.values())
    ctx = ckernel.context(s.problem, targets, free)
    bounds = np.array([b for f in free for b in f.bounds()])
    steps = np.array([x for f in free for x in f.steps()])
    n = steps.size
    for scale in (1.0, 0.1):
        simplex = np.clip(np.vstack([np.zeros(n), np.diag(steps * scale)]), *bounds.T)
        options = {"xatol": 1e-5, "fatol": FATOL_PER_XATOL2 * 1e-10, "maxfev": 500 * n}
        ours = ckernel.nelder_mead(ctx, simplex, bounds[:, 0], bounds[:, 1], **options)

        def objective(zs, free=free, targets=targets):
            return s.problem.objectives(targets, apply_batch(s.problem, free, zs))

        search = nelder_mead(simplex, bounds[:, 0], bounds[:, 1], **options)
        theirs = drive(search, objective)
        assert ours.nfev == theirs.nfev and ours.success == theirs.success
        np.testing.assert_allclose(ours.x, theirs.x, rtol=0, atol=1e-12)
        assert ours.fun == pytest.approx(theirs.fun, abs=1e-12)


def _designs(model, start, station, goals, joint):
    return optimise_absorbers(model, start, station, goals, joint=joint)


def _compare(numpy_designs, c_designs):
    for a, b in zip(numpy_designs, c_designs, strict=True):
        assert b.stiffness == pytest.approx(a.stiffness, rel=1e-12)
        assert b.damping == pytest.approx(a.damping, rel=1e-12)
        if a.optimisation is None:
            continue
        oa, ob = a.optimisation, b.optimisation
        assert ob.evaluations == oa.evaluations
        assert ob.attenuation_db == pytest.approx(oa.attenuation_db, abs=1e-9)
        assert ob.objective_db == pytest.approx(oa.objective_db, abs=1e-9)
        if oa.robust is not None:
            assert ob.robust.attenuation_worst_db == pytest.approx(
                oa.robust.attenuation_worst_db, abs=1e-9
            )


FAMILY = [0, 1, 2, 6, 7, 8, 11, 16, 19, 22, 24, 26]


@pytest.mark.parametrize("seed", FAMILY)
def test_generated_wheelsets_give_the_same_designs_on_both_paths(seed):
    data, goals, joint = generated(seed)
    model, start, station, _ = _search(data, goals)
    c_designs = _designs(model, start, station, goals, joint)
    ckernel.ENABLED = False
    try:
        numpy_designs = _designs(model, start, station, goals, joint)
    finally:
        ckernel.ENABLED = True
    _compare(numpy_designs, c_designs)


# Where the two paths part: a comparison of two values within round-off goes the other way.
PART = {
    45: "both searches stop at a bound (not converged), 4 evaluations apart, the same design "
    "to 1.4e-15",
    59: "a robust joint search of two absorbers on one mode ends on a ridge that follows "
    "round-off on either path: a 1e-14 change of the start moves the robust objective between "
    "-17.3 and -24.0 dB (numpy path: -23.98, C: -17.27; the nominal attenuation 26.27-26.34 "
    "dB). The optimiser's, not C's: left open (session note)",
}


@pytest.mark.slow
@pytest.mark.parametrize(
    "seed",
    [
        pytest.param(s, marks=pytest.mark.xfail(strict=True, reason=PART[s])) if s in PART else s
        for s in range(30, 70)
    ],
)
def test_more_generated_wheelsets_give_the_same_designs_on_both_paths(seed):
    test_generated_wheelsets_give_the_same_designs_on_both_paths(seed)


@pytest.mark.parametrize(
    "file", ["ltn_inrets_bench_optimised.toml", "ltn_inrets_bench_elastomer.toml"]
)
def test_shipped_optimised_configs_same_on_both_paths(file):
    from dvatool.design.run import run_design

    config = load_config(CONFIGS / file)
    c_result = run_design(config)
    ckernel.ENABLED = False
    try:
        numpy_result = run_design(config)
    finally:
        ckernel.ENABLED = True
    _compare(numpy_result.absorbers, c_result.absorbers)


def test_searches_c_does_not_cover_take_the_numpy_path():
    s = _bench()
    targets = list(s.targets.values())
    free = list(s.free.values())
    assert ckernel.context(s.problem, targets, free) is not None
    h2 = replace(targets[0], criterion="h2")
    assert ckernel.context(s.problem, [h2], free[:1]) is None
    problem = s.problem
    problem.fixed = [None, lambda w: w]  # a frequency-dependent spring installed
    try:
        assert ckernel.context(problem, targets, free) is None
    finally:
        problem.fixed = [None, None]


def _three_absorbers():
    """The bench with a third absorber, on mode 1 at the other wheel (A1, A2 at the gear, A3)."""
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    start, _ = design_absorbers(config, model)
    third = replace(start[0], name="A3", station="wheel_right", inertia=0.5 * start[0].inertia)
    return model, [*start, third]


def test_three_absorbers_objective_is_the_full_grid_measure():
    model, absorbers = _three_absorbers()
    s = _start(model, absorbers, "wheel_left", {0: Goal(), 1: Goal(), 2: Goal()}, None)
    free = [s.free[i] for i in s.chosen]
    targets = list({s.targets[i].mode: s.targets[i] for i in s.chosen}.values())
    _check_objective(s.problem, targets, free, np.random.default_rng(9))


@pytest.mark.parametrize("seed", [4, 9])
def test_three_absorber_wheelsets_the_numpy_objective_of_many_designs_is_the_full_grid(seed):
    """Regression: on these generated three-absorber wheelsets the numpy objective of a batch
    of 8 or more designs (peak_values' coarse pass, now off) missed the highest peak, 0.3-0.8
    off in the objective; a joint search of three absorbers asks for 8 at its start."""
    data, goals, _ = generated(seed, absorbers=3)
    s = _search(data, goals)[3]
    free = [s.free[i] for i in s.chosen]
    targets = list({s.targets[i].mode: s.targets[i] for i in s.chosen}.values())
    _check_objective(s.problem, targets, free, np.random.default_rng(0))


def test_three_absorbers_same_designs_on_both_paths():
    model, absorbers = _three_absorbers()
    goals = [Goal(), Goal(), Goal()]
    c_designs = _designs(model, absorbers, "wheel_left", goals, True)
    ckernel.ENABLED = False
    try:
        numpy_designs = _designs(model, absorbers, "wheel_left", goals, True)
    finally:
        ckernel.ENABLED = True
    _compare(numpy_designs, c_designs)


def test_switched_off_means_numpy(numpy_path):
    s = _bench()
    assert ckernel.context(s.problem, list(s.targets.values()), list(s.free.values())) is None
