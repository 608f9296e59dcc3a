"""Benchmark: receptance with two absorbers at 2,000 frequencies on a 50-DOF shaft line.

dvatool's modal sum + Woodbury coupling (vectorised over frequency) against a plain
per-frequency ``numpy.linalg.solve`` of the assembled physical system (50 FE nodes + 2 absorber
DOFs), in the same run; prints both times, the ratio and the largest relative difference.
Also the wall time of ``dvatool --help`` and of ``dvatool design ... --format json``.

    python benchmarks/bench_receptance.py
"""

from __future__ import annotations

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"  # pin BLAS threads before numpy loads

import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from dvatool.design.absorber import Absorber, equal_peak_design, rolling_receptance_with  # noqa: E402
from dvatool.model.wheelset import TWO_PI, Shaft, shaft_line_model  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def best_of(func, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    # 4 stations, 3 shafts: 4 + 3 x (16 - 1) = 49 nodes... use 17, 16, 16 elements -> 50 nodes
    stations = ["wheel_left", "disc_left", "disc_right", "wheel_right"]
    inertia = [29.0, 5.6, 5.6, 29.0]
    shafts = [
        Shaft("wheel_left", "disc_left", 0.4, 0.14, 8.1e10, 7850.0, elements=17),
        Shaft("disc_left", "disc_right", 0.7, 0.14, 8.1e10, 7850.0, elements=16),
        Shaft("disc_right", "wheel_right", 0.4, 0.14, 8.1e10, 7850.0, elements=16),
    ]
    model = shaft_line_model(stations, inertia, shafts, rolling_radius=0.46)
    n_dof = model.fe_matrices["stiffness"].shape[0]
    absorbers = []
    for name, mode, station, lam in (("A1", 1, "wheel_left", 0.036), ("A2", 2, "disc_left", 0.027)):
        m = model.effective_inertia(mode, station)
        j, k, c = equal_peak_design(m, model.frequencies_hz[mode], lam)
        absorbers.append(
            Absorber(
                name, mode, station, "den-hartog", float(j), float(k), float(c), effective_inertia=m
            )
        )
    omega = TWO_PI * np.geomspace(10.0, 2000.0, 2000)

    # plain baseline: assemble K, M, C (+2 absorber DOFs) and solve at every frequency
    fe = model.fe_matrices
    phi, mu = fe["shapes"], model.modal_inertias
    c_host = fe["mass"] @ phi @ np.diag(2 * model.damping_ratios * model.omega / mu) @ phi.T
    c_host = c_host @ fe["mass"]
    n = n_dof + len(absorbers)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    C = np.zeros((n, n))
    K[:n_dof, :n_dof], M[:n_dof, :n_dof], C[:n_dof, :n_dof] = fe["stiffness"], fe["mass"], c_host
    for i, a in enumerate(absorbers):
        e = np.zeros(n)
        e[model.station_index(a.station)], e[n_dof + i] = 1.0, -1.0
        K += a.stiffness * np.outer(e, e)
        C += a.damping * np.outer(e, e)
        M[n_dof + i, n_dof + i] = a.inertia
    force = np.zeros(n)
    force[0] = 1.0

    def baseline() -> np.ndarray:
        return (
            np.array([np.linalg.solve(K - w**2 * M + 1j * w * C, force)[0] for w in omega])
            * model.rolling_radius**2
        )

    def ours() -> np.ndarray:
        return rolling_receptance_with(model, omega, "wheel_left", absorbers)

    ref, fast = baseline(), ours()
    err = float(np.max(np.abs(fast - ref) / np.abs(ref)))
    t_base, t_ours = best_of(baseline, 3), best_of(ours, 10)
    print(f"shaft line: {n_dof} FE DOFs + {len(absorbers)} absorbers, {omega.size} frequencies")
    print(f"  numpy.linalg.solve per frequency : {t_base * 1e3:9.2f} ms")
    print(f"  dvatool modal sum + Woodbury     : {t_ours * 1e3:9.2f} ms")
    print(f"  speed-up                         : {t_base / t_ours:9.1f} x")
    print(f"  max relative difference          : {err:9.2e}")

    exe = shutil.which("dvatool") or str(Path(sys.executable).parent / "dvatool")
    for args in (
        ["--help"],
        ["design", str(ROOT / "configs/ltn_inrets_bench.toml"), "--format", "json"],
    ):
        t = best_of(lambda a=args: subprocess.run([exe, *a], capture_output=True, check=True), 3)
        label = "dvatool --help" if len(args) == 1 else "dvatool design bench --format json"
        print(f"  wall time {label:<34}: {t:.3f} s")
    t_import = best_of(
        lambda: subprocess.run(
            [sys.executable, "-c", "import numpy"], capture_output=True, check=True
        ),
        3,
    )
    print(f"  (python -c 'import numpy' alone: {t_import:.3f} s)")


if __name__ == "__main__":
    main()
