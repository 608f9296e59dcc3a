"""Benchmark `dvatool report` and `dvatool batch --report` against the commands they replace.

Timed, in one run, each as a fresh process (imports included), best of ``--repeat``:

- ``dvatool report configs/ltn_inrets_bench.toml --out DIR`` (target: < 3 s), against the
  commands whose results it shows, run one after the other with their figures (``design
  --out``, ``modes``, ``sensitivity --parameter inertia --out``, ``sensitivity --monte-carlo
  10000 --out``): what a reviewer's folder of PNG files costs today;
- ``dvatool batch configs --out DIR --jobs 1`` with and without ``--report`` (target: the
  report adds < 30 %), and ``--plots`` (the batch that draws the figures as PNG files).

Wall clock and CPU time (user + system of the child): the machine is shared, so wall times are
noisy and the CPU times are the steadier measure.

The report's cost over ``batch`` is then split, in a separate in-process run of ``batch
--report -j 1``, into the figures (each report figure's plot function plus matplotlib's SVG
writer, timed around :func:`dvatool.report.sections.figure`) and everything else (the analyses
a report has and ``batch`` does not run - placement, the Figure 8 sweep, corrugation - and the
HTML). ``batch`` without ``--plots`` draws no figure at all, so the figures are a cost of their
own: matplotlib's floor for them, since the report draws each figure with the command's own
plot function. Run: ``python benchmarks/bench_report.py``.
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


def best(make: callable, repeat: int) -> tuple[float, float]:
    runs = []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            runs.append(timed(make(Path(tmp))))
    return min(r[0] for r in runs), min(r[1] for r in runs)


FIGURE_TIMER = """
import sys, time
import dvatool.report.sections as sections
spent = [0.0, 0]
draw = sections.figure
def timed(*args, **kwargs):
    t0 = time.process_time()
    try:
        return draw(*args, **kwargs)
    finally:
        spent[0] += time.process_time() - t0
        spent[1] += 1
sections.figure = timed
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
    args = parser.parse_args()
    d = DVATOOL
    cases = {
        "report (bench)": lambda t: [[d, "report", str(BENCH), "--out", str(t)]],
        "the commands (bench, with figures)": lambda t: [
            [d, "design", str(BENCH), "--out", str(t)],
            [d, "modes", str(BENCH)],
            [d, "sensitivity", str(BENCH), "-p", "inertia", "--out", str(t)],
            [d, "sensitivity", str(BENCH), "--monte-carlo", "10000", "--out", str(t)],
        ],
        "batch configs": lambda t: [[d, "batch", "configs", "--out", str(t), "-j", "1"]],
        "batch configs --plots": lambda t: [
            [d, "batch", "configs", "--out", str(t), "-j", "1", "--plots"]
        ],
        "batch configs --report": lambda t: [
            [d, "batch", "configs", "--out", str(t), "-j", "1", "--report"]
        ],
    }
    os.chdir(ROOT)
    results = {}
    for name, make in cases.items():
        results[name] = best(make, args.repeat)
        wall, cpu = results[name]
        print(f"{name:40s} wall {wall:6.2f} s   cpu {cpu:6.2f} s", flush=True)
    base_w, base_c = results["batch configs"]
    rep_w, rep_c = results["batch configs --report"]
    plot_w, plot_c = results["batch configs --plots"]
    fig_cpu, n_figures = min((figure_time() for _ in range(args.repeat)), key=lambda r: r[0])
    rest_c = rep_c - base_c - fig_cpu
    print(
        f"\nbatch --report adds cpu {rep_c - base_c:.2f} s to batch: {n_figures} figures "
        f"{fig_cpu:.2f} s ({fig_cpu / n_figures * 1e3:.0f} ms each), the rest {rest_c:.2f} s "
        f"(+{100 * rest_c / base_c:.0f} % of batch)"
        f"\nbatch --report / batch:        wall x{rep_w / base_w:.2f}, cpu x{rep_c / base_c:.2f}"
        f"\nbatch --report / batch --plots: wall x{rep_w / plot_w:.2f}, cpu x{rep_c / plot_c:.2f}"
        f"\nreport / the commands (bench): wall x"
        f"{results['report (bench)'][0] / results['the commands (bench, with figures)'][0]:.2f}"
    )


if __name__ == "__main__":
    main()
