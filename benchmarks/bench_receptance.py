"""Benchmark: receptance with two absorbers at 2,000 frequencies on 50- and 200-DOF shaft lines.

In the same run, BLAS pinned to one thread:

- dvatool: ``rolling_receptance_with`` (modal sum as two real matrix products + Woodbury in
  closed form for the two absorbers, :mod:`dvatool.model.receptance`);
- a per-frequency ``numpy.linalg.solve`` of the assembled physical system (FE nodes + 2
  absorber DOFs);
- OpenTorsion's ``Assembly.ss_response`` (when ``opentorsion`` is installed: ``pip install
  opentorsion``): the same shaft line built from OpenTorsion shaft elements (each element's
  stiffness and consistent mass from dvatool's FE matrices) and station discs, the absorbers as
  extra discs joined to their station by a spring-dashpot shaft element, the host's modal
  damping matrix added to the element damping.

Prints each time (best of N), both ratios and the largest relative difference of each baseline
from dvatool.

    python benchmarks/bench_receptance.py
"""

from __future__ import annotations

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"  # pin BLAS threads before numpy loads

import time  # noqa: E402

import numpy as np  # noqa: E402

from dvatool.design.absorber import Absorber, equal_peak_design, rolling_receptance_with  # noqa: E402
from dvatool.model.wheelset import TWO_PI, Shaft, shaft_line_model  # noqa: E402

try:
    import opentorsion as ot
except ImportError:  # pragma: no cover - optional baseline
    ot = None


def best_of(func, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return min(times)


def line(elements: tuple[int, int, int]):
    stations = ["wheel_left", "disc_left", "disc_right", "wheel_right"]
    shafts = [
        Shaft("wheel_left", "disc_left", 0.4, 0.14, 8.1e10, 7850.0, elements=elements[0]),
        Shaft("disc_left", "disc_right", 0.7, 0.14, 8.1e10, 7850.0, elements=elements[1]),
        Shaft("disc_right", "wheel_right", 0.4, 0.14, 8.1e10, 7850.0, elements=elements[2]),
    ]
    model = shaft_line_model(stations, [29.0, 5.6, 5.6, 29.0], shafts, rolling_radius=0.46)
    absorbers = []
    for name, mode, station, lam in (("A1", 1, "wheel_left", 0.036), ("A2", 2, "disc_left", 0.027)):
        m = model.effective_inertia(mode, station)
        j, k, c = equal_peak_design(m, model.frequencies_hz[mode], lam)
        absorbers.append(
            Absorber(
                name, mode, station, "den-hartog", float(j), float(k), float(c), effective_inertia=m
            )
        )
    return model, absorbers


def host_damping(model) -> np.ndarray:
    """The modal damping of the host as a physical matrix, M Phi diag(2 zeta w / mu) Phi^T M."""
    fe = model.fe_matrices
    phi, mu = fe["shapes"], model.modal_inertias
    c = fe["mass"] @ phi @ np.diag(2 * model.damping_ratios * model.omega / mu) @ phi.T
    return c @ fe["mass"]


def assembled(model, absorbers):
    fe = model.fe_matrices
    n_dof = fe["stiffness"].shape[0]
    n = n_dof + len(absorbers)
    k, m, c = (np.zeros((n, n)) for _ in range(3))
    k[:n_dof, :n_dof], m[:n_dof, :n_dof], c[:n_dof, :n_dof] = (
        fe["stiffness"],
        fe["mass"],
        host_damping(model),
    )
    for i, a in enumerate(absorbers):
        e = np.zeros(n)
        e[model.station_index(a.station)], e[n_dof + i] = 1.0, -1.0
        k += a.stiffness * np.outer(e, e)
        c += a.damping * np.outer(e, e)
        m[n_dof + i, n_dof + i] = a.inertia
    return k, m, c


def opentorsion_assembly(model, absorbers):
    """OpenTorsion elements for dvatool's FE line (+ absorbers as discs on spring-dashpots)."""
    fe = model.fe_matrices
    kk, mm = fe["stiffness"], fe["mass"]
    n_dof = kk.shape[0]
    shafts, lumped = [], np.diag(mm).copy()
    for i in range(n_dof):
        for j in range(i + 1, n_dof):
            if kk[i, j] != 0.0:
                shafts.append(ot.Shaft(i, j, k=-kk[i, j], I=mm[i, j]))
                lumped[i] -= 2 * mm[i, j]
                lumped[j] -= 2 * mm[i, j]
    disks = [ot.Disk(i, float(lumped[i])) for i in range(n_dof) if lumped[i] > 1e-12 * mm.max()]
    for i, a in enumerate(absorbers):
        node = n_dof + i
        shafts.append(
            ot.Shaft(model.station_index(a.station), node, k=a.stiffness, I=0.0, c=a.damping)
        )
        disks.append(ot.Disk(node, a.inertia))
    assembly = ot.Assembly(shafts, disk_elements=disks)
    c = assembly.C.copy()
    c[:n_dof, :n_dof] += host_damping(model)
    return assembly, c


def run(elements, omega, repeat_slow: int) -> None:
    model, absorbers = line(elements)
    n_dof = model.fe_matrices["stiffness"].shape[0]
    r2 = model.rolling_radius**2
    k, m, c = assembled(model, absorbers)
    force = np.zeros(k.shape[0])
    force[model.station_index("wheel_left")] = 1.0

    def ours() -> np.ndarray:
        return rolling_receptance_with(model, omega, "wheel_left", absorbers)

    def per_frequency() -> np.ndarray:
        return r2 * np.array([np.linalg.solve(k - w**2 * m + 1j * w * c, force)[0] for w in omega])

    fast = ours()
    t_ours = best_of(ours, 30)
    t_solve = best_of(per_frequency, repeat_slow)
    err_solve = float(np.max(np.abs(per_frequency() - fast) / np.abs(fast)))
    print(f"shaft line: {n_dof} FE DOFs + {len(absorbers)} absorbers, {omega.size} frequencies")
    print(f"  dvatool rolling_receptance_with  : {t_ours * 1e3:9.2f} ms")
    print(
        f"  numpy.linalg.solve per frequency : {t_solve * 1e3:9.2f} ms  "
        f"({t_solve / t_ours:7.1f} x dvatool)  max rel. diff {err_solve:.1e}"
    )
    if ot is None:
        print("  OpenTorsion                      : not installed (pip install opentorsion)")
        return
    assembly, c_ot = opentorsion_assembly(model, absorbers)
    assert np.allclose(assembly.M, m, rtol=1e-12, atol=1e-12 * m.max())
    assert np.allclose(assembly.K, k, rtol=1e-12, atol=1e-12 * k.max())
    excitation = np.zeros((k.shape[0], omega.size), dtype=complex)
    excitation[model.station_index("wheel_left"), :] = 1.0

    def opentorsion() -> np.ndarray:
        q, _ = assembly.ss_response(excitation, omega, C=c_ot)
        return r2 * q[model.station_index("wheel_left")]

    t_ot = best_of(opentorsion, repeat_slow)
    err_ot = float(np.max(np.abs(opentorsion() - fast) / np.abs(fast)))
    print(
        f"  OpenTorsion ss_response          : {t_ot * 1e3:9.2f} ms  "
        f"({t_ot / t_ours:7.1f} x dvatool)  max rel. diff {err_ot:.1e}"
    )


def main() -> None:
    omega = TWO_PI * np.geomspace(10.0, 2000.0, 2000)
    print(f"load average {os.getloadavg()[0]:.2f}; BLAS threads pinned to 1; best of N")
    run((17, 16, 16), omega, 5)  # 4 stations + 46 interior nodes = 50 DOFs
    run((67, 66, 66), omega, 3)  # 200 DOFs


if __name__ == "__main__":
    main()
