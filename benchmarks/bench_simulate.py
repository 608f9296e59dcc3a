"""Benchmark of `dvatool simulate`: the 20 s rig sweep without and with the absorber.

Prints the wall time, steps per second and real-time factor of the ETD2RK integrator (numba
kernel if installed), and, on a 0.2 s window, the same kernel run as plain Python and scipy's
solve_ivp (Radau, rtol 1e-7, analytic Jacobian) for comparison. Timings are noisy: the machine's
two cores are shared with other jobs.

    python benchmarks/bench_simulate.py [configs/ltn_inrets_rig.toml]
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys
import time
from pathlib import Path

import numpy as np


def main(path: str) -> None:

    from dvatool.config import load_config
    from dvatool.simulate import kernel as simulate_kernel
    from dvatool.simulate.model import Dwell
    from dvatool.simulate.run import rig_setup, run_cases, simulation

    setup = rig_setup(load_config(path), path)
    warm = simulation(setup, with_absorbers=True)
    warm.run(Dwell(1.0, 200.0, 0.01))  # compile (or load the numba cache) outside the timing
    t0 = time.perf_counter()
    cases = run_cases(setup, "both")
    wall = time.perf_counter() - t0
    steps = sum(c.history.steps for c in cases)
    simulated = sum(float(c.history.time[-1]) for c in cases)
    kernel = "numba" if simulate_kernel.HAVE_NUMBA else "plain Python (numba not installed)"
    print(f"kernel: {kernel}")
    print(f"20 s sweep without + with absorber: {wall:.2f} s wall, {steps} steps")
    print(f"  steps per second: {steps / wall:,.0f}")
    print(f"  real-time factor (simulated / wall): {simulated / wall:.1f}")
    print(f"  peak ratio without/with: {cases[0].peak / cases[1].peak:.3f}")

    ex = Dwell(40.0, 234.49, 0.2)
    sim = simulation(setup, with_absorbers=True)
    t0 = time.perf_counter()
    hist = sim.run(ex)
    t_etd = time.perf_counter() - t0
    plain = getattr(simulate_kernel._run, "py_func", None)
    t_plain = float("nan")
    if plain is not None:
        original = simulate_kernel._run
        simulate_kernel._run = plain
        simulate_kernel._residual = simulate_kernel._residual.py_func
        simulate_kernel._table_force = simulate_kernel._table_force.py_func
        try:
            t0 = time.perf_counter()
            sim.run(ex)
            t_plain = time.perf_counter() - t0
        finally:
            simulate_kernel._run = original
    t0 = time.perf_counter()
    ref_y = sim.radau_reference(ex, hist.time)
    t_radau = time.perf_counter() - t0
    n = sim.rig.n_dof
    vel = ref_y[n : 2 * n].T @ sim.rig.contact_map.T
    err = float(np.max(np.abs(hist.wheel_velocity - vel)) / np.max(np.abs(vel)))
    print("0.2 s window at 234.49 Hz, absorber on:")
    print(f"  ETD2RK ({kernel}): {t_etd * 1e3:.1f} ms")
    print(
        f"  same kernel as plain Python: {t_plain * 1e3:.0f} ms (ratio {t_plain / t_etd:.1f}x; "
        f"both include ~70 ms set-up: matrix exponential, creep table); plain Python would "
        f"take ~{t_plain / hist.steps * steps:.0f} s for the two 20 s sweeps"
    )
    print(
        f"  solve_ivp Radau: {t_radau * 1e3:.0f} ms (ratio {t_radau / t_etd:.0f}x), "
        f"ETD2RK vs Radau: {100 * err:.3f} % of peak"
    )


if __name__ == "__main__":
    here = Path(__file__).parents[1]
    main(sys.argv[1] if len(sys.argv) > 1 else str(here / "configs" / "ltn_inrets_rig.toml"))
