"""Benchmark: ``dvatool place`` and ``dvatool design`` on the optimised bench, in one run.

Ours: ``dvatool place configs/ltn_inrets_bench_optimised.toml -f json`` (6 distinct H-infinity
designs: the candidate stations and every combination; each Nelder-Mead search runs in C,
:mod:`dvatool.design.optimise.ckernel`, where the extension is built). Baselines, in the same
run: ``dvatool design`` of the same config (one design; the target is place <= 1.5 x design),
``dvatool design configs/ltn_inrets_bench.toml`` (equal peak; target: the optimised design
<= 2 x equal peak), the same design and study on the numpy path (``ckernel.ENABLED`` False:
the searches in lock-step, each round's candidates evaluated together; in process), and the
study with its designs run one after the other (``sequential``:
``placement.study._design_together`` switched off).

Two measures, both printed:

- **end to end** (what the issue's targets are about: commands): each command in a fresh
  process (``python -m dvatool ...``, BLAS pinned to one thread), start-up, config parsing and
  output included; the commands interleaved (A B C A B C ...) so that a change of machine load
  hits them alike; the median and the best over ``--repeat`` runs of the wall time and of the
  child's CPU time (user + sys, ``getrusage``), the CPU time being the less sensitive to the
  other jobs on the shared cores;
- **in process**: ``run_design`` / ``run_placement`` of the loaded configs in this process (no
  start-up, no config parsing, no output), ``time.process_time`` and wall, the band-peak memo
  of :func:`dvatool.design.absorber.mode_attenuation` emptied before every run so that each
  run starts as a fresh process would.

Run: ``python benchmarks/bench_place.py [--repeat 5]``.
"""

from __future__ import annotations

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OPTIMISED = ROOT / "configs" / "ltn_inrets_bench_optimised.toml"
EQUAL_PEAK = ROOT / "configs" / "ltn_inrets_bench.toml"

SEQUENTIAL = """
import sys
import dvatool.placement.study as study
study._design_together = lambda *args, **kwargs: None
from dvatool.cli import app
sys.argv = ["dvatool", *sys.argv[1:]]
app()
"""

Timing = tuple[list[float], list[float]]  # wall times, CPU times [s]


def once(args: list[str], code: str | None = None) -> tuple[float, float]:
    """Wall and CPU time (user + sys of the child) [s] of ``dvatool ARGS`` in a fresh process."""
    cmd = [sys.executable, "-c", code, *args] if code else [sys.executable, "-m", "dvatool", *args]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode not in (0, 1):
        raise RuntimeError(f"dvatool {' '.join(args)} failed:\n{out.stderr}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def interleaved(runs: dict[str, Callable[[], tuple[float, float]]], repeat: int) -> dict:
    """Each of ``runs`` ``repeat`` times, in turn (A B C A B C ...): label -> (walls, cpus)."""
    out: dict[str, Timing] = {label: ([], []) for label in runs}
    for _ in range(repeat):
        for label, run in runs.items():
            wall, cpu = run()
            out[label][0].append(wall)
            out[label][1].append(cpu)
    return out


def in_process(func: Callable[[], object]) -> Callable[[], tuple[float, float]]:
    from dvatool.design import absorber

    def run() -> tuple[float, float]:
        memo = getattr(absorber, "_PEAKS", None)
        if memo is not None:
            memo.clear()  # as in a fresh process
        c0, t0 = time.process_time(), time.perf_counter()
        func()
        return time.perf_counter() - t0, time.process_time() - c0

    return run


def report(title: str, rows: dict[str, Timing], names: tuple[str, str, str]) -> None:
    print(f"\n{title} (median / best of {len(next(iter(rows.values()))[0])})")
    for label, (walls, cpus) in rows.items():
        print(
            f"  {label:<38} wall {statistics.median(walls):7.3f} / {min(walls):7.3f} s   "
            f"CPU {statistics.median(cpus):7.3f} / {min(cpus):7.3f} s"
        )
    ep, d, p = (rows[n] for n in names)

    def ratio(a: Timing, b: Timing, k: int) -> str:
        return f"{statistics.median(a[k]) / statistics.median(b[k]):5.2f} x"

    print(f"  place / design:       {ratio(p, d, 0)} wall, {ratio(p, d, 1)} CPU (target <= 1.5)")
    print(f"  design / equal peak:  {ratio(d, ep, 0)} wall, {ratio(d, ep, 1)} CPU (target <= 2)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--skip-sequential", action="store_true")
    args = parser.parse_args()
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores")
    json = ["-f", "json"]
    names = ("design, equal peak (bench)", "design, optimised bench", "place, optimised bench")
    e2e = interleaved(
        {
            names[0]: lambda: once(["design", str(EQUAL_PEAK), *json]),
            names[1]: lambda: once(["design", str(OPTIMISED), *json]),
            names[2]: lambda: once(["place", str(OPTIMISED), *json]),
        },
        args.repeat,
    )
    report("end to end: whole processes, start-up included", e2e, names)

    from dvatool.config import load_config
    from dvatool.design.run import run_design
    from dvatool.placement.study import run_placement

    optimised, equal_peak = load_config(OPTIMISED), load_config(EQUAL_PEAK)
    inner = interleaved(
        {
            names[0]: in_process(lambda: run_design(equal_peak)),
            names[1]: in_process(lambda: run_design(optimised)),
            names[2]: in_process(lambda: run_placement(optimised)),
        },
        args.repeat,
    )
    report("in process: the study and the designs alone", inner, names)

    from dvatool.design.optimise import ckernel

    if ckernel.AVAILABLE:

        def numpy_path(func: Callable[[], object]) -> Callable[[], object]:
            def run() -> object:
                ckernel.ENABLED = False
                try:
                    return func()
                finally:
                    ckernel.ENABLED = True

            return run

        labels = ("design, C searches", "design, numpy searches", "place, C searches")
        labels = (*labels, "place, numpy searches")
        paths = interleaved(
            {
                labels[0]: in_process(lambda: run_design(optimised)),
                labels[1]: in_process(numpy_path(lambda: run_design(optimised))),
                labels[2]: in_process(lambda: run_placement(optimised)),
                labels[3]: in_process(numpy_path(lambda: run_placement(optimised))),
            },
            args.repeat,
        )
        print(f"\nin process, the searches in C against numpy (median / best of {args.repeat})")
        for label, (walls, cpus) in paths.items():
            print(
                f"  {label:<38} wall {statistics.median(walls):7.3f} / {min(walls):7.3f} s   "
                f"CPU {statistics.median(cpus):7.3f} / {min(cpus):7.3f} s"
            )
        for a, b in ((labels[1], labels[0]), (labels[3], labels[2])):
            ratio = statistics.median(paths[a][1]) / statistics.median(paths[b][1])
            print(f"  {a} / C: {ratio:5.2f} x CPU")
    else:
        print("\nthe C searches are not built (no C compiler at install): numpy path only")
    if not args.skip_sequential:
        wall, cpu = once(["place", str(OPTIMISED), *json], SEQUENTIAL)
        p = e2e[names[2]]
        print(
            f"\nplace, designs one after the other (end to end, once): wall {wall:.2f} s, CPU "
            f"{cpu:.2f} s; / lock-step: {wall / statistics.median(p[0]):.2f} x wall, "
            f"{cpu / statistics.median(p[1]):.2f} x CPU"
        )
    load = os.getloadavg()
    print(f"load average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


if __name__ == "__main__":
    main()
