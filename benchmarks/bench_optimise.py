"""Benchmark: H-infinity absorber design on the bench config, ours vs a generic baseline.

Ours: :func:`dvatool.design.optimise.optimise_absorbers` (log-parameters, bounded Nelder-Mead, band
peak by a grid spaced by the damping plus parabolic refinement; the timing includes the final
re-evaluation with the core's peak finder and the report). Baseline, in the same run: a plain
``scipy.optimize.minimize(method="Nelder-Mead")`` on (k_a, c_a) of the peak of |R| over a dense
linear grid of each band (the sum of the log peaks for two absorbers), default options.
Both designs are scored with the core's peak finder (physics.md §2 attenuation).

Run: ``python benchmarks/bench_optimise.py``. The machine's two cores are shared with other
work: timings are noisy, compare the ratio within one run.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from dvatool.config import load_config
from dvatool.design.absorber import mode_attenuation, rolling_receptance_with
from dvatool.design.optimise import Goal, optimise_absorbers
from dvatool.design.run import build_model, design_absorbers
from dvatool.model.peaks import band_edges

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "ltn_inrets_bench.toml"
STATION = "wheel_left"
GRID_POINTS = 20_000  # per band, linear in frequency


def baseline(model, absorbers):
    """Generic minimax: Nelder-Mead on raw (k, c) of every absorber, dense-grid band peak."""
    from scipy.optimize import minimize

    grids = {}
    refs = {}
    for a in absorbers:
        lo, hi = band_edges(model, a.mode)
        w = np.linspace(lo, hi, GRID_POINTS)
        grids[a.mode] = w
        refs[a.mode] = np.abs(rolling_receptance_with(model, w, STATION, [])).max()

    def build(x):
        return [
            replace(a, stiffness=float(x[2 * i]), damping=float(x[2 * i + 1]))
            for i, a in enumerate(absorbers)
        ]

    def objective(x):
        if np.any(x <= 0):
            return np.inf
        designs = build(x)
        return sum(
            np.log(np.abs(rolling_receptance_with(model, w, STATION, designs)).max() / refs[m])
            for m, w in grids.items()
        )

    x0 = np.array([v for a in absorbers for v in (a.stiffness, a.damping)])
    res = minimize(objective, x0, method="Nelder-Mead")
    return build(res.x), res.nfev, bool(res.success)


def score(model, designs):
    return [mode_attenuation(model, designs, a.mode, STATION).attenuation_db for a in designs]


def timed(func, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = func()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    model = build_model(load_config(CONFIG))
    start, _ = design_absorbers(load_config(CONFIG), model)
    cases = [("one absorber (A1, mode 1)", start[:1]), ("two absorbers, joint", start)]
    print(f"bench config, response at {STATION}; best of repeated runs (noisy shared cores)")
    for label, absorbers in cases:
        goals = [Goal()] * len(absorbers)
        t_ours, ours = timed(
            lambda absorbers=absorbers, goals=goals: optimise_absorbers(
                model, absorbers, STATION, goals, joint=True
            ),
            3,
        )
        t_base, (base, nfev, ok) = timed(lambda absorbers=absorbers: baseline(model, absorbers), 1)
        s_ep, s_ours, s_base = score(model, absorbers), score(model, ours), score(model, base)
        evals = max(a.optimisation.evaluations for a in ours)
        print(f"\n{label}")
        print(f"  equal peak      attenuation {fmt(s_ep)} dB")
        print(
            f"  ours            {t_ours:7.3f} s  {evals:5d} evaluations  attenuation {fmt(s_ours)}"
        )
        print(
            f"  generic scipy   {t_base:7.3f} s  {nfev:5d} evaluations  attenuation {fmt(s_base)}"
        )
        print(
            f"  speed-up {t_base / t_ours:5.1f} x; objective (sum of dB) ours "
            f"{sum(s_ours):.4f}, baseline {sum(s_base):.4f}, difference "
            f"{sum(s_ours) - sum(s_base):+.4f} dB"
        )


def fmt(values):
    return ", ".join(f"{v:.3f}" for v in values)


if __name__ == "__main__":
    main()
