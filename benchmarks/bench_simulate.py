"""Benchmark of `dvatool simulate`: the 20 s rig sweep without and with the absorber.

Prints, for each implementation of the ETD2RK loop installed (the C kernel built at install,
numba), the wall time, steps per second and real-time factor of the two 20 s sweeps (by wall
and by CPU time: on a machine shared with other jobs the wall time measures the load, the CPU
time the code); then, on a 0.2 s window, the same loop as plain Python and scipy's solve_ivp
(Radau, rtol 1e-7, analytic Jacobian) for comparison; last, the peak resident memory of the
whole command ``dvatool simulate CONFIG --format json`` against the floor of the libraries it
imports, for the config as given and for its torsion-only variant (without [rig.suspension],
[rig.roller], [rig.spin], [rig.bending]).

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


def main(path: str, *, sweeps: bool = True) -> None:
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
    steps = 2 * int(round(setup.excitation.duration / setup.time_step))  # both sweeps
    for kernel in kernels if sweeps else []:
        simulate_kernel.KERNEL = kernel
        simulation(setup, with_absorbers=True).run(Dwell(1.0, 200.0, 0.01))  # compile / load
        t0, c0 = time.perf_counter(), time.process_time()
        cases = run_cases(setup, "both")
        wall = time.perf_counter() - t0
        cpu = time.process_time() - c0
        sweep_wall[kernel] = wall
        steps = sum(c.history.steps for c in cases)
        simulated = sum(float(c.history.time[-1]) for c in cases)
        print(f"20 s sweep without + with absorber, {kernel} kernel: {wall:.2f} s, {steps} steps")
        print(f"  steps per second: {steps / wall:,.0f}")
        print(f"  real-time factor (simulated / wall): {simulated / wall:.1f}")
        print(f"  real-time factor (simulated / CPU time): {simulated / cpu:.1f}")
        print(f"  peak ratio without/with: {cases[0].peak / cases[1].peak:.6f}")
    simulate_kernel.KERNEL = installed
    if len(sweep_wall) == 2:
        print(f"  C kernel / numba kernel: x{sweep_wall['numba'] / sweep_wall['c']:.2f} faster")

    if setup.extension is not None:
        return  # the Radau window on the torsion-only rig (radau_window): on the extended
        # rig the reference evaluates the creep law in Python per channel (minutes; tested)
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


def radau_window(path: str) -> None:
    """The 0.2 s window's Radau comparison, on the torsion-only rig (its vectorised
    right-hand side: seconds, not the extended rig's minutes)."""
    main_torsion_only = _torsion_only(path)
    main(main_torsion_only, sweeps=False)


def _torsion_only(path: str) -> str:
    """The config without [rig.suspension], [rig.roller], [rig.spin], [rig.bending], in a
    temporary file."""
    import tempfile

    import tomli_w

    from dvatool.config import load_config

    raw = load_config(path).model_dump(exclude_none=True)
    for key in ("suspension", "roller", "spin", "bending"):
        raw["rig"].pop(key, None)
    fd, name = tempfile.mkstemp(suffix=".toml")
    with os.fdopen(fd, "wb") as f:
        tomli_w.dump(raw, f)
    return name


def _peak_rss_mb(argv: list[str]) -> float:
    """Peak resident set size of a child process [MB] (its own, measured by wait4)."""
    import subprocess

    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{argv} failed")
    return usage.ru_maxrss / 1024.0


def memory(path: str) -> None:
    floor = _peak_rss_mb(
        [
            sys.executable,
            "-c",
            "import numpy, scipy.linalg, scipy.special, typer, rich, pydantic; import dvatool.cli",
        ]
    )
    print("peak RSS of `dvatool simulate CONFIG --format json` (the issue's limit: 120 MB):")
    print("  floor (numpy, scipy.linalg/special, typer, rich, pydantic, dvatool.cli):")
    print(f"    {floor:.0f} MB")
    for label, config in (("as given", path), ("torsion-only variant", _torsion_only(path))):
        rss = _peak_rss_mb([sys.executable, "-m", "dvatool", "simulate", config, "-f", "json"])
        print(f"  {label}: {rss:.0f} MB (x{rss / floor:.2f} the floor)")


if __name__ == "__main__":
    here = Path(__file__).parents[1]
    config = sys.argv[1] if len(sys.argv) > 1 else str(here / "configs" / "ltn_inrets_rig.toml")
    memory(config)  # first: a child's peak RSS counts this process's size when it forks
    main(config)
    radau_window(config)
