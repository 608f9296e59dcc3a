"""Benchmark of `dvatool simulate`: the 20 s rig sweep without and with the absorber.

Prints, for each implementation of the ETD2RK loop installed (the C kernel built at install,
numba), the wall time, steps per second and real-time factor of the two 20 s sweeps; then, on a
0.2 s window, the same loop as plain Python and scipy's solve_ivp (Radau, rtol 1e-7, analytic
Jacobian) for comparison. Timings are noisy: the machine's two cores are shared with other jobs.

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
    installed = simulate_kernel.KERNEL
    kernels = [k for k in ("c", "numba") if k != "c" or simulate_kernel._ckernel is not None]
    if not simulate_kernel.HAVE_NUMBA:
        kernels = [k for k in kernels if k != "numba"]
    print(f"installed kernel (dvatool simulate uses it): {installed}")
    sweep_wall = {}
    for kernel in kernels:
        simulate_kernel.KERNEL = kernel
        simulation(setup, with_absorbers=True).run(Dwell(1.0, 200.0, 0.01))  # compile / load
        t0 = time.perf_counter()
        cases = run_cases(setup, "both")
        wall = time.perf_counter() - t0
        sweep_wall[kernel] = wall
        steps = sum(c.history.steps for c in cases)
        simulated = sum(float(c.history.time[-1]) for c in cases)
        print(f"20 s sweep without + with absorber, {kernel} kernel: {wall:.2f} s, {steps} steps")
        print(f"  steps per second: {steps / wall:,.0f}")
        print(f"  real-time factor (simulated / wall): {simulated / wall:.1f}")
        print(f"  peak ratio without/with: {cases[0].peak / cases[1].peak:.6f}")
    simulate_kernel.KERNEL = installed
    if len(sweep_wall) == 2:
        print(f"  C kernel / numba kernel: x{sweep_wall['numba'] / sweep_wall['c']:.2f} faster")

    ex = Dwell(40.0, 234.49, 0.2)
    sim = simulation(setup, with_absorbers=True)
    print("0.2 s window at 234.49 Hz, absorber on (each includes ~70 ms of set-up: matrix")
    print("exponential, creep table):")
    timed = {}
    for kernel in [*kernels, "python"]:
        t0 = time.perf_counter()
        hist = sim.run(ex, kernel=kernel)
        timed[kernel] = time.perf_counter() - t0
        print(f"  ETD2RK, {kernel:6s} loop: {timed[kernel] * 1e3:7.1f} ms")
    print(
        f"  plain Python would take ~{timed['python'] / hist.steps * steps:.0f} s for the two "
        "20 s sweeps"
    )
    t0 = time.perf_counter()
    ref_y = sim.radau_reference(ex, hist.time)
    t_radau = time.perf_counter() - t0
    n = sim.rig.n_dof
    vel = ref_y[n : 2 * n].T @ sim.rig.contact_map.T
    err = float(np.max(np.abs(hist.wheel_velocity - vel)) / np.max(np.abs(vel)))
    best = min(timed[k] for k in kernels) if kernels else timed["python"]
    print(
        f"  solve_ivp Radau: {t_radau * 1e3:.0f} ms (x{t_radau / best:.0f} the fastest loop), "
        f"ETD2RK vs Radau: {100 * err:.3f} % of peak"
    )


if __name__ == "__main__":
    here = Path(__file__).parents[1]
    main(sys.argv[1] if len(sys.argv) > 1 else str(here / "configs" / "ltn_inrets_rig.toml"))
