"""Benchmark `dvatool batch`: 200 configs with --jobs 1 and --jobs 2, against plain baselines.

Configs: the three reference configs with varied inertia ratios, modal damping and (modal
description) first-torsion frequency, generated into a temporary folder. Timed, in one run:

- ``dvatool batch DIR --out OUT --jobs 1`` and ``--jobs 2`` (wall time, speed-up);
- baseline A: a plain Python loop in one process (load_config + run_design + the same files),
  i.e. the computation without the batch machinery -> per-config overhead of batch;
- baseline B: one ``dvatool design FILE --out DIR`` process per config (what a CI script would
  do without batch), on a subset, -> per-config cost of a process start and imports.

Timings are wall clock on a shared 2-core machine (other jobs run at the same time): noisy.
Run: ``python benchmarks/bench_batch.py [--configs 200] [--subprocess-sample 20]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import tomli_w

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = sorted((ROOT / "configs").glob("*.toml"))
DVATOOL = shutil.which("dvatool") or str(Path(sys.executable).with_name("dvatool"))


def generate(folder: Path, count: int) -> list[Path]:
    """``count`` variants of the reference configs (deterministic)."""
    bases = [tomllib.loads(p.read_text()) for p in CONFIGS]
    paths = []
    for i in range(count):
        doc = tomllib.loads(tomli_w.dumps(bases[i % len(bases)]))  # deep copy
        scale = 0.8 + 0.4 * ((i * 37) % 101) / 100  # 0.8 .. 1.2
        for a in doc.get("absorbers", []):
            if "inertia_ratio" in a:
                a["inertia_ratio"] = round(a["inertia_ratio"] * scale, 6)
        ws = doc["wheelset"]
        for m in ws.get("modes", []):
            if m["frequency"] > 0:
                m["damping_ratio"] = round(m["damping_ratio"] * (2 - scale), 6)
        if ws.get("modes"):
            ws["modes"][1]["frequency"] = round(
                ws["modes"][1]["frequency"] * (0.95 + scale / 20), 4
            )
        if "damping" in ws:
            ws["damping"]["ratio"] = round(ws["damping"]["ratio"] * scale, 6)
        doc["criteria"] = {"min_attenuation_db": 15.0}
        path = folder / f"variant_{i:03d}.toml"
        path.write_text(tomli_w.dumps(doc))
        paths.append(path)
    return paths


def wall(cmd: list[str]) -> tuple[float, float, int]:
    """Wall time, CPU time (user + system of the child and what it waited for) and exit code."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    elapsed = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return elapsed, cpu, rc


def machine_parallelism() -> float:
    """Speed-up this machine offers right now: 2 busy processes at once vs one after another."""
    busy = [sys.executable, "-c", "sum(range(3 * 10**7))"]
    t0 = time.perf_counter()
    for _ in range(2):
        subprocess.run(busy, check=True)
    serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    procs = [subprocess.Popen(busy) for _ in range(2)]
    for p in procs:
        p.wait()
    return serial / (time.perf_counter() - t0)


def plain_loop(paths: list[Path], out: Path) -> tuple[float, float]:
    """Baseline A: the same computation and files, in this process, no batch machinery."""
    from dvatool.config import load_config
    from dvatool.design.report import DesignReport
    from dvatool.design.run import run_design
    from dvatool.io.files import atomic_write_text
    from dvatool.io.render import tables_to_csv, to_json

    run_design(load_config(paths[0]))  # imports and first-call costs outside the timing
    t0, c0 = time.perf_counter(), time.process_time()
    for p in paths:
        report = DesignReport(run_design(load_config(p), str(p)))
        d = out / p.stem
        atomic_write_text(d / "design.json", to_json(report.payload()))
        for table in report.tables():
            atomic_write_text(d / f"{table.name}.csv", tables_to_csv([table]))
        atomic_write_text(d / "receptance.csv", tables_to_csv([report.receptance_table()]))
    return time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", type=int, default=200)
    parser.add_argument("--subprocess-sample", type=int, default=20)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="dvatool-bench-") as tmp:
        tmp_path = Path(tmp)
        (tmp_path / "in").mkdir()
        paths = generate(tmp_path / "in", args.configs)
        n = len(paths)
        startup, _, _ = wall([DVATOOL, "--help"])
        batch = [DVATOOL, "batch", str(tmp_path / "in")]
        t1, c1, rc1 = wall([*batch, "-o", str(tmp_path / "o1"), "-j", "1"])
        t2, _, rc2 = wall([*batch, "-o", str(tmp_path / "o2"), "-j", "2"])
        available = machine_parallelism()
        one, c_one, _ = wall(
            [DVATOOL, "batch", str(paths[0]), "-o", str(tmp_path / "o0"), "-j", "1"]
        )
        plain, c_plain = plain_loop(paths, tmp_path / "plain")
        sample = paths[: args.subprocess_sample]
        tb, cb = 0.0, 0.0
        for p in sample:
            out = str(tmp_path / "sub" / p.stem)
            t, c, _ = wall([DVATOOL, "design", str(p), "--out", out, "-f", "json"])
            tb, cb = tb + t / len(sample), cb + c / len(sample)
        same = all(
            (tmp_path / "o1" / f).read_bytes() == (tmp_path / "o2" / f).read_bytes()
            for f in ("summary.json", "summary.csv")
        )
    ms = 1e3 / n
    print(f"configs: {n} (reference configs with varied parameters), cores: {os.cpu_count()}")
    print(f"exit codes: --jobs 1 -> {rc1}, --jobs 2 -> {rc2}; summaries byte-identical: {same}")
    print(f"dvatool --help (interpreter + CLI import):  wall {startup:6.2f} s")
    print(f"batch of 1 config (fixed cost):             wall {one:6.2f} s  cpu {c_one:6.2f} s")
    print(
        f"batch --jobs 1: wall {t1:6.2f} s = {t1 * ms:6.1f} ms/config  cpu {c1 * ms:6.1f} ms/config"
    )
    print(f"batch --jobs 2: wall {t2:6.2f} s = {t2 * ms:6.1f} ms/config  speed-up {t1 / t2:4.2f}x")
    print(
        f"  (plain baseline: two busy Python processes at once run {available:4.2f}x faster than "
        "one after another on this machine right now: the speed-up that is available)"
    )
    print(
        f"baseline A, plain loop in one process (same computation and files): "
        f"wall {plain * ms:6.1f} ms/config  cpu {c_plain * ms:6.1f} ms/config"
    )
    overhead = (c1 - c_one) / (n - 1) - c_plain / n
    print(
        f"  -> batch overhead per config (cpu, --jobs 1, beyond the fixed cost): "
        f"{1e3 * overhead:5.1f} ms"
    )
    print(
        f"baseline B, one `dvatool design --out` process per config ({len(sample)} sampled, "
        f"with its plot): wall {1e3 * tb:6.1f} ms/config, cpu {1e3 * cb:6.1f} ms/config "
        f"-> batch --jobs 1 is {tb / (t1 / n):4.1f}x faster (wall), --jobs 2 {tb / (t2 / n):4.1f}x"
    )
    print("(wall clock on a shared 2-core machine: other processes compete for the cores; the cpu")
    print(" times are the steadier measure of overhead)")


if __name__ == "__main__":
    main()
