"""Benchmark: Monte Carlo of the bench config, fast peak finder vs a per-design dense grid.

Run: ``python benchmarks/bench_sensitivity.py [--samples 1000000] [--workers 2]``.

Prints, in the same run:
- designs per second of ``dvatool.sensitivity.run.monte_carlo`` on the bench config with the first
  absorber (A1, mode 1) scattered: inertia +-2 %, stiffness +-10 %, damping +-20 % (uniform),
  the host and A2 as designed ("one absorber perturbed");
- the same with the config's own [sensitivity.scatter] (host frequency scattered too: the
  peak without absorber is then found per design as well);
- a straightforward baseline: a Python loop over designs, each evaluating the core receptance
  (``dvatool.model.receptance.rolling_receptance``) on a dense 20,000-point grid over the band and
  taking its maximum; the ratio of the two per-design times and the largest difference in dB
  between the two on the same designs;
- the peak resident memory of the main process and of the largest worker process (bounded:
  designs are evaluated in chunks of 16,384; runs of >= 4 chunks go to forked worker
  processes, see ``dvatool.sensitivity.run.evaluate_chunks``).

Timings are noisy when other jobs share the cores: the ratio, measured in the same run, is the
number to compare; the load average is printed.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse
import resource
import time
from pathlib import Path

import numpy as np

from dvatool.config import load_config
from dvatool.design.absorber import absorber_arrays
from dvatool.design.run import run_design
from dvatool.model.receptance import rolling_receptance
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se

BENCH = Path(__file__).resolve().parents[1] / "configs" / "ltn_inrets_bench.toml"


def loop_baseline(study, result, batch, points: int) -> tuple[np.ndarray, float]:
    """Band-peak attenuation design by design on a dense log grid (the plain approach)."""
    model = result.model
    station = model.station_index(result.station)
    d, _, _, _, _ = absorber_arrays(model, result.absorbers)
    lo, hi = study.band(study.nominal.natural_omega)
    grid = np.geomspace(lo[0], hi[0], points)
    t0 = time.perf_counter()
    peak0 = np.abs(rolling_receptance(model, grid, station)).max()
    out = np.empty(len(batch))
    for i in range(len(batch)):
        r = rolling_receptance(
            model,
            grid,
            station,
            d,
            batch.inertia[i],
            batch.stiffness[i],
            batch.damping[i],
            batch.loss_factor[i],
        )
        out[i] = 20.0 * np.log10(peak0 / np.abs(r).max())
    return out, time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--loop-designs", type=int, default=200)
    parser.add_argument("--grid", type=int, default=20_000)
    args = parser.parse_args()

    config = load_config(BENCH)
    result = run_design(config)
    study = se.make_study(result.model, result.station, result.absorbers, mode=1)
    one_absorber = [
        se.distribution(se.parameter("inertia"), uniform=0.02),
        se.distribution(se.parameter("stiffness"), uniform=0.1),
        se.distribution(se.parameter("damping"), uniform=0.2),
    ]
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"bench config, mode 1, absorber A1 scattered; chunks of {sr.CHUNK} designs")

    sr.monte_carlo(study, one_absorber, 20_000, seed=1, workers=args.workers)  # warm-up
    mc = sr.monte_carlo(study, one_absorber, args.samples, seed=1, workers=args.workers)
    fast_rate = mc.samples / mc.seconds
    print(
        f"fast  : {mc.samples:>9,d} designs in {mc.seconds:6.2f} s = {fast_rate:12,.0f} designs/s "
        f"({args.workers} worker processes; eigenvalue fallback for {mc.metrics.exact_poles} "
        "designs)"
    )
    print(f"        yield >= 15 dB {mc.yield_():.4f}, percentiles {mc.percentiles()}")

    scatter = config.sensitivity.scatter
    cfg_dists = [
        se.distribution(se.PARAMETERS[k], normal=v.normal, uniform=v.uniform)
        for k in type(scatter).model_fields
        if (v := getattr(scatter, k)) is not None
    ]
    n_cfg = max(args.samples // 4, 1)
    mc2 = sr.monte_carlo(study, cfg_dists, n_cfg, seed=1, workers=args.workers)
    print(
        f"fast  : {mc2.samples:>9,d} designs in {mc2.seconds:6.2f} s = "
        f"{mc2.samples / mc2.seconds:12,.0f} designs/s with the config's scatter (host frequency "
        "too)"
    )

    rng = np.random.default_rng(2)
    n = args.loop_designs
    batch = study.batch(n)
    for dist in one_absorber:
        batch = dist.parameter.apply(study, batch, dist.sample(rng, (n,)))
    fast = sr.evaluate(study, batch).peak_attenuation_db
    slow, loop_seconds = loop_baseline(study, result, batch, args.grid)
    loop_rate = n / loop_seconds
    print(
        f"loop  : {n:>9,d} designs in {loop_seconds:6.2f} s = {loop_rate:12,.0f} designs/s "
        f"(dense {args.grid}-point grid per design, 1 thread)"
    )
    print(f"ratio : {fast_rate / loop_rate:,.0f} x faster than the loop")
    print(f"max |difference| fast vs dense grid: {np.max(np.abs(fast - slow)):.2e} dB")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(
        f"peak RSS {rss:.0f} MB (results: {4 * 8 * args.samples / 2**20:.0f} MB of it); "
        f"largest worker process {child:.0f} MB"
    )


if __name__ == "__main__":
    main()
