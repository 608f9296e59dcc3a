"""Benchmark: the ring receptance (vectorised Woodbury, frequency-dependent G*) against a plain
per-frequency assembled solve, and the whole ``dvatool ring`` computation for the bench.

Run: python benchmarks/bench_ring.py. BLAS threads are pinned to 1. Timings on a shared machine
are noisy (other jobs use the same cores): read the ratio, not the absolute times.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time
from pathlib import Path

import numpy as np

from dvatool.config import load_config
from dvatool.materials.models import material_library
from dvatool.ring.run import run_rings

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "ltn_inrets_bench_ring.toml"


def baseline(model, omega, station, mounted, temperature):
    """Direct assembly in modal coordinates, one complex solve per frequency (no Woodbury)."""
    n_m, n_a = model.n_modes, len(mounted)
    r = model.station_index(station)
    mu, wk, zk = model.modal_inertias, model.omega, model.damping_ratios
    out = np.empty(omega.size, dtype=complex)
    for i, w in enumerate(omega):
        dyn = np.zeros((n_m + n_a, n_m + n_a), dtype=complex)
        dyn[:n_m, :n_m] = np.diag(mu * (wk**2 - w**2 + 2j * zk * wk * w))
        for a, m in enumerate(mounted):
            c = np.zeros(n_m + n_a)
            c[:n_m] = model.shapes[model.station_index(m.absorber.station), :]
            c[n_m + a] = -1.0
            dyn += complex(m.spring(np.array([w]), temperature)[0]) * np.outer(c, c)
            dyn[n_m + a, n_m + a] -= w**2 * m.inertia
        f = np.zeros(n_m + n_a, dtype=complex)
        f[:n_m] = model.shapes[r, :]
        out[i] = model.rolling_radius**2 * (f[:n_m].real @ np.linalg.solve(dyn, f)[:n_m])
    return out


def best_of(fun, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fun()
        times.append(time.perf_counter() - t0)
    return min(times), value


def main() -> None:
    from dvatool.ring.mounted import receptance_with_rings

    config = load_config(CONFIG)
    library = material_library(config)
    t_run, result = best_of(lambda: run_rings(config, library, str(CONFIG)), repeat=3)
    omega = 2 * np.pi * np.geomspace(100.0, 1000.0, 4000)
    args = (result.model, omega, result.station, result.mounted, result.temperature)
    t_fast, fast = best_of(lambda: receptance_with_rings(*args))
    t_slow, slow = best_of(lambda: baseline(*args), repeat=2)
    err = float(np.max(np.abs(fast - slow) / np.abs(slow)))
    print(f"receptance with rings, {omega.size} frequencies, {len(result.mounted)} absorbers")
    print(f"  dvatool (vectorised Woodbury): {1e3 * t_fast:8.2f} ms")
    print(f"  baseline (solve per frequency): {1e3 * t_slow:8.2f} ms")
    print(f"  speed-up {t_slow / t_fast:6.1f}x, max relative difference {err:.1e}")
    print(f"whole ring design + 15-point temperature sweep: {1e3 * t_run:8.1f} ms")


if __name__ == "__main__":
    main()
