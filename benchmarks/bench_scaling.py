"""Benchmark: how design and sensitivity cost grow with the model and with the samples.

Synthetic modal configs (``tests/modal_configs.py``: the bench wheelset with extra torsion
modes above 1 kHz) of 3, 10, 50 and 200 modes; every point is one ``dvatool`` command run
in a fresh process (BLAS pinned to one thread), its wall time and peak resident memory
(worker processes included) measured there:

- ``design FILE --format json`` per model size;
- ``sensitivity FILE --monte-carlo 100000`` per model size;
- ``sensitivity FILE --monte-carlo N`` for N = 1e4, 1e5, 1e6 on the 10-mode model;
- a two-parameter map (41 x 41) of the shaft-line metro wheelset against the same wheelset
  given as its three lowest modes.

Prints the times, the ratios to the smallest case and the growth exponent fitted by least
squares on log-log axes (1 = linear). On a machine shared with other jobs the ratios, measured
in the same run, are the numbers to compare (the load average is printed).

    python benchmarks/bench_scaling.py [--quick]
"""

from __future__ import annotations

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import re  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.modal_configs import write_modal_config  # noqa: E402

CHILD = """
import resource, sys, time
t0 = time.perf_counter()
from dvatool.cli import app
sys.argv = ["dvatool", *sys.argv[1:]]
code = 0
try:
    app()
except SystemExit as exc:
    code = exc.code or 0
wall = time.perf_counter() - t0
me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
rss = max(me.ru_maxrss, kids.ru_maxrss) / 1024
cpu = me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime  # worker processes included
print(f"@@ {wall:.4f} {rss:.1f} {code} {cpu:.4f}", file=sys.stderr)
"""


CPU: dict[tuple[str, ...], float] = {}  # best CPU time [s] of each command measured


def measure(args: list[str], repeat: int = 1) -> tuple[float, float, float | None]:
    """Best wall time [s], the peak RSS [MB] of one process (main or a worker) and the
    evaluation time the command reports ("N designs in T s"), best of ``repeat``; the best
    CPU time (user + system, worker processes included) goes to :data:`CPU`."""
    best, peak, inner = np.inf, 0.0, None
    for _ in range(repeat):
        out = subprocess.run(
            [sys.executable, "-c", CHILD, *args], capture_output=True, text=True, check=False
        )
        line = [x for x in out.stderr.splitlines() if x.startswith("@@ ")]
        if not line or line[-1].split()[3] not in ("0", "1"):
            raise RuntimeError(f"dvatool {' '.join(args)} failed:\n{out.stderr}")
        wall, rss = (float(v) for v in line[-1].split()[1:3])
        best, peak = min(best, wall), max(peak, rss)
        cpu = float(line[-1].split()[4])
        CPU[tuple(args)] = min(CPU.get(tuple(args), np.inf), cpu)
        found = re.search(r"designs in ([0-9.]+) s", out.stderr)
        if found:
            t = float(found.group(1))
            inner = t if inner is None else min(inner, t)
    return best, peak, inner


def exponent(x, y) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def table(title: str, xs, rows) -> None:
    print(title)
    t0 = rows[0][0]
    for x, (t, m, inner) in zip(xs, rows, strict=True):
        extra = f"  (evaluation {inner:.3f} s)" if inner is not None else ""
        print(f"  {x:>9}: {t:8.3f} s  ({t / t0:5.2f} x)  peak {m:7.1f} MB{extra}")
    print(f"  growth exponent of the wall time: {exponent(xs, [r[0] for r in rows]):.2f}")
    if all(r[2] for r in rows):
        print(f"  growth exponent of the evaluation: {exponent(xs, [r[2] for r in rows]):.2f}")


def modal_metro(path: Path) -> Path:
    """The metro shaft line given as its three lowest modes (modal config)."""
    from dvatool.config import load_config
    from dvatool.design.run import build_model

    model = build_model(load_config(ROOT / "configs/metro_wheelset.toml"))
    text = (ROOT / "configs/metro_wheelset.toml").read_text()
    absorbers = text[text.index("[[absorbers]]") :]
    lines = ['name = "metro wheelset as modes"', "", "[wheelset]"]
    lines += [
        f"rolling_radius = {float(model.rolling_radius)!r}",
        'response_station = "wheel_left"',
    ]
    for k in range(3):
        amp = [1.0] * len(model.stations) if k == 0 else [float(a) for a in model.shapes[:, k]]
        shape = ", ".join(f"{s} = {a!r}" for s, a in zip(model.stations, amp, strict=True))
        lines += [
            "",
            "[[wheelset.modes]]",
            f"frequency = {float(model.frequencies_hz[k])!r}",
            f"damping_ratio = {float(model.damping_ratios[k])!r}",
            f"modal_inertia = {float(model.modal_inertias[k])!r}",
            f"shape = {{ {shape} }}",
        ]
    path.write_text("\n".join(lines) + "\n\n" + absorbers)
    return path


def mc_args(path: Path) -> list[str]:
    return ["sensitivity", str(path), "--monte-carlo", "100000", "--seed", "1", "-f", "json"]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="fewer repeats, no 1e6 run")
    opts = parser.parse_args()
    repeat = 1 if opts.quick else 3
    # byte-compiled as an installed package is (PYTHONDONTWRITEBYTECODE would compile every run)
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(ROOT / "src" / "dvatool")])
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; BLAS threads 1")
    sizes = [3, 10, 50, 200]
    with tempfile.TemporaryDirectory() as tmp:
        files = {n: write_modal_config(Path(tmp) / f"m{n}.toml", n) for n in sizes}
        design = [measure(["design", str(files[n]), "-f", "json"], repeat) for n in sizes]
        table("design --format json, by number of modes", sizes, design)
        mc = [measure(mc_args(files[n]), repeat) for n in sizes]
        table("sensitivity --monte-carlo 100000, by number of modes", sizes, mc)
        i10, i200 = sizes.index(10), sizes.index(200)
        mc_cpu = [CPU[tuple(mc_args(files[n]))] for n in sizes]
        print("  CPU time (worker processes included): " + ", ".join(f"{t:.2f} s" for t in mc_cpu))
        print(
            f"  200 modes / 10 modes: {mc[i200][0] / mc[i10][0]:.2f} x wall, "
            f"{mc_cpu[i200] / mc_cpu[i10]:.2f} x CPU (target <= 1.2)"
        )
        samples = [10_000, 100_000] + ([] if opts.quick else [1_000_000])
        runs = [
            measure(
                [
                    "sensitivity",
                    str(files[10]),
                    "--monte-carlo",
                    str(n),
                    "--seed",
                    "1",
                    "-f",
                    "json",
                ],
                repeat,
            )
            for n in samples
        ]
        table("sensitivity --monte-carlo N on 10 modes, by N", samples, runs)
        modal = modal_metro(Path(tmp) / "metro_modes.toml")
        grid = ["-p", "inertia", "-p", "stiffness", "-f", "json"]
        line = measure(["sensitivity", str(ROOT / "configs/metro_wheelset.toml"), *grid], repeat)
        as_modes = measure(["sensitivity", str(modal), *grid], repeat)
        print("41 x 41 map (inertia x stiffness) of the metro wheelset")
        print(f"  shaft line (21 FE modes): {line[0]:.3f} s, peak {line[1]:.1f} MB")
        print(f"  as 3 modes              : {as_modes[0]:.3f} s, peak {as_modes[1]:.1f} MB")
        print(f"  ratio                   : {line[0] / as_modes[0]:.2f} x (target <= 1.5)")


if __name__ == "__main__":
    main()
