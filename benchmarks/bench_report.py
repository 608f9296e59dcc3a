"""Benchmark `dvatool report` and `dvatool batch --report` against the commands they replace.

Timed, in one run, each as a fresh process (imports included), the cases interleaved
(``--repeat`` rounds, each case once per round; the minimum and the median reported):

- ``dvatool batch configs --report --out DIR`` against ``dvatool batch configs --plots --out
  DIR`` (issue 29's target: at most 2x), with ``--jobs 1`` and ``--jobs 2``: the report draws
  every figure of every section as SVG, ``--plots`` the commands' figures as PNG;
- ``dvatool batch configs --out DIR --jobs 1`` (no figure at all);
- ``dvatool report configs/ltn_inrets_bench.toml --out DIR`` against ``dvatool design ... --out
  DIR`` (the design's figure) and against the commands whose results it shows, run one after
  the other with their figures (``design --out``, ``modes``, ``sensitivity --parameter inertia
  --out``, ``sensitivity --monte-carlo 10000 --out``).

Wall clock and CPU time (user + system of the child): the machine is shared, so wall times are
noisy and the CPU times are the steadier measure; the load average is printed before and
after. BLAS threads are pinned to 1. With ``--jobs 2`` the configs run in pool workers that the
forkserver starts, whose CPU time the child's accounting does not hold: those runs are compared
by wall time only.

The report's figures are then timed apart, in a separate in-process run of ``batch --report
-j 1``: each report figure's plot function plus matplotlib's SVG writer, timed around
:func:`dvatool.io.blocks.figure`. Run: ``python benchmarks/bench_report.py [--repeat 3]
[--target-only]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import argparse
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "configs" / "ltn_inrets_bench.toml"
DVATOOL = shutil.which("dvatool") or str(Path(sys.executable).with_name("dvatool"))


def timed(cmds: list[list[str]]) -> tuple[float, float]:
    """Wall and CPU time of running ``cmds`` one after the other (each must exit 0 or 1)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    for cmd in cmds:
        rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
        if rc not in (0, 1):
            raise SystemExit(f"{' '.join(cmd)}: exit {rc}")
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def interleaved(cases: dict, repeat: int) -> dict[str, list[tuple[float, float]]]:
    """Every case once per round, ``repeat`` rounds: (wall, cpu) of each run, by case."""
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in cases}
    for _ in range(repeat):
        for name, make in cases.items():
            with tempfile.TemporaryDirectory() as tmp:
                runs[name].append(timed(make(Path(tmp))))
            wall, cpu = runs[name][-1]
            print(f"  run: {name:36s} wall {wall:7.2f} s  cpu {cpu:7.2f} s", flush=True)
    return runs


def load() -> str:
    return "load average " + " ".join(f"{x:.1f}" for x in os.getloadavg())


FIGURE_TIMER = """
import sys, time
import dvatool.io.blocks as blocks
spent = [0.0, 0]
draw = blocks.figure
def timed(*args, **kwargs):
    t0 = time.process_time()
    try:
        return draw(*args, **kwargs)
    finally:
        spent[0] += time.process_time() - t0
        spent[1] += 1
blocks.figure = timed
from dvatool.cli import main
sys.argv = ["dvatool", "batch", "configs", "--out", sys.argv[1], "-j", "1", "--report"]
try:
    main()
except SystemExit:
    pass
print(f"{spent[0]:.6f} {spent[1]}", file=sys.__stdout__)
"""


def figure_time() -> tuple[float, int]:
    """CPU time [s] that ``batch configs --report -j 1`` spends drawing its report figures,
    and how many it draws."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            [sys.executable, "-c", FIGURE_TIMER, tmp],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()
    return float(out[-2]), int(out[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--target-only", action="store_true", help="only batch --report against batch --plots"
    )
    args = parser.parse_args()
    d = DVATOOL

    def batch(*extra: str) -> callable:
        # no --timeout: on a loaded machine a config may take longer than the default 600 s
        return lambda t: [[d, "batch", "configs", "--out", str(t), "--timeout", "0", *extra]]

    cases = {
        "batch configs --plots -j 1": batch("-j", "1", "--plots"),
        "batch configs --report -j 1": batch("-j", "1", "--report"),
        "batch configs --plots -j 2": batch("-j", "2", "--plots"),
        "batch configs --report -j 2": batch("-j", "2", "--report"),
    }
    if not args.target_only:
        cases |= {
            "batch configs -j 1": batch("-j", "1"),
            "report (bench)": lambda t: [[d, "report", str(BENCH), "--out", str(t)]],
            "design --out (bench)": lambda t: [[d, "design", str(BENCH), "--out", str(t)]],
            "the commands (bench, with figures)": lambda t: [
                [d, "design", str(BENCH), "--out", str(t)],
                [d, "modes", str(BENCH)],
                [d, "sensitivity", str(BENCH), "-p", "inertia", "--out", str(t)],
                [d, "sensitivity", str(BENCH), "--monte-carlo", "10000", "--out", str(t)],
            ],
        }
    os.chdir(ROOT)
    print(f"{os.cpu_count()} cores, {load()}; {args.repeat} interleaved rounds", flush=True)
    runs = interleaved(cases, args.repeat)
    print(f"after the runs: {load()}")
    results = {}
    for name, r in runs.items():
        wall = [w for w, _ in r]
        cpu = [c for _, c in r]
        results[name] = (min(wall), min(cpu))
        print(
            f"{name:36s} wall min {min(wall):7.2f} s median {statistics.median(wall):7.2f} s"
            f"   cpu min {min(cpu):7.2f} s median {statistics.median(cpu):7.2f} s"
        )

    def ratio(a: str, b: str) -> str:
        (aw, ac), (bw, bc) = results[a], results[b]
        return f"wall x{aw / bw:.2f}, cpu x{ac / bc:.2f}"

    print()
    print(
        "batch --report / batch --plots, -j 1: "
        f"{ratio('batch configs --report -j 1', 'batch configs --plots -j 1')}   (target: <= 2)"
    )
    (rw, _), (pw, _) = results["batch configs --report -j 2"], results["batch configs --plots -j 2"]
    print(
        f"batch --report / batch --plots, -j 2: wall x{rw / pw:.2f} (the workers' CPU time is "
        "not the child's)   (target: <= 2)"
    )
    if args.target_only:
        return
    print(
        "batch --report / batch, -j 1:         "
        f"{ratio('batch configs --report -j 1', 'batch configs -j 1')}"
    )
    print(
        f"report / design --out (bench):        {ratio('report (bench)', 'design --out (bench)')}"
    )
    print(
        "report / the commands (bench):       "
        f"{ratio('report (bench)', 'the commands (bench, with figures)')}"
    )
    fig_cpu, n_figures = min((figure_time() for _ in range(args.repeat)), key=lambda r: r[0])
    print(
        f"batch --report -j 1 draws {n_figures} report figures: cpu {fig_cpu:.2f} s "
        f"({fig_cpu / n_figures * 1e3:.0f} ms each, plot function and SVG writer)"
    )


if __name__ == "__main__":
    main()
