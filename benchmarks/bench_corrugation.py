"""Benchmark: a 5,000-frequency growth spectrum with and without absorbers, discrete track.

Times dvatool's vectorised path (Floquet periodic-support receptance, Woodbury wheelset
receptance, closed-form Eq. 16) against a plain baseline in the same run: the discretely
supported rail as a FINITE beam of n sleepers solved frequency by frequency (free-beam
Green's function plus one reaction per sleeper, an n x n solve per frequency: the "quadratic
in sleepers" approach), on a subset of frequencies, extrapolated to 5,000. Timings are noisy:
the machine's two cores are shared with other engineers.

    python benchmarks/bench_corrugation.py
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time

import numpy as np

from dvatool.config import load_config
from dvatool.corrugation.run import build_corrugation
from dvatool.corrugation.track import finite_beam_receptance

CONFIG = "configs/metro_curve.toml"
N_FREQ = 5000


def best_of(fun, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fun()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    model = build_corrugation(load_config(CONFIG), CONFIG)
    absorbers = list(model.design.absorbers)
    f = np.linspace(10.0, 300.0, N_FREQ)
    w = 2 * np.pi * f

    def ours():
        r_zz = model.vertical(w)
        model.growth(w, [], vertical=r_zz)
        model.growth(w, absorbers, vertical=r_zz)

    t_ours = best_of(ours)
    t_track = best_of(lambda: model.rail_vertical(w))
    subset = w[:: N_FREQ // 100]
    t_base = best_of(
        lambda: finite_beam_receptance(subset, model.rail, model.support, sleepers=201), 1
    )
    t_base_full = t_base * N_FREQ / subset.size
    print(f"growth spectrum, {N_FREQ} frequencies, with and without absorbers, discrete track")
    print(f"  dvatool (Floquet track + Woodbury + Eq. 16): {t_ours * 1e3:8.1f} ms")
    print(f"    of which the discrete track receptance:   {t_track * 1e3:8.1f} ms")
    print(
        f"  baseline finite beam, 201 sleepers, n x n solve per frequency (track only, "
        f"extrapolated from {subset.size}): {t_base_full * 1e3:8.1f} ms"
    )
    print(f"  ratio baseline / dvatool: {t_base_full / t_ours:.0f}x")
    print("  (shared 2-core machine: timings are noisy)")


if __name__ == "__main__":
    main()
