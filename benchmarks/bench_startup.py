"""Benchmark: each command's wall time against the import floor of its dependencies.

Every command runs in a fresh process, ``--runs`` times (default 9), interleaved with the
floors so that a change in the machine's load hits both alike; the median wall time and the
median CPU time (user + system of the child process) are reported with their ratios to the
floor (on a loaded machine the CPU ratio is the steadier one). dvatool's modules are
byte-compiled first, as an installed package is: with ``PYTHONDONTWRITEBYTECODE`` set (as on
some CI machines) an editable install would otherwise compile ~70 modules on every run while
the libraries of the floor come compiled.

- floor of the commands that compute: ``python -c "import numpy, pydantic, typer, rich"``;
- the floor of *using* them: ``USAGE_FLOOR``, a one-command typer app with ``dvatool
  design``'s parameters (typer 0.29 builds a pydantic ``TypeAdapter`` for every parameter of
  the command it runs) that validates a small pydantic model, computes with numpy and prints
  JSON through rich - what any command of this stack costs before its own code; the
  computing commands are given against both;
- floor of ``--help`` / ``--version``: ``python -c "import typer, rich"`` (they must import
  neither pydantic nor numpy nor the config models; checked here too);
- ``dvatool modes`` of the shaft-line metro wheelset (no scipy: checked);
- ``dvatool design configs/ltn_inrets_bench.toml --format json`` (issue 29: within 1.5x of
  the import floor);
- ``dvatool sensitivity configs/ltn_inrets_bench.toml -p inertia --format json``;
- the simulate kernel's warm start-up (import + first call on a tiny problem), wall time and
  peak memory over a bare ``python -c pass``: the C kernel (built at install) against
  ``import numpy``, and the numba kernel (its fallback, cached) against numba's own floor
  (``import numba`` + first call of a trivial cached function); and the numba kernel's first
  run (compilation into an empty cache).

    python benchmarks/bench_startup.py [--runs 9]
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
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
DVATOOL = [str(Path(PY).parent / "dvatool")]  # the installed command
RSS = (
    "import resource, sys; "
    "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)"
)

KERNEL = """
import sys
import numpy as np
from dvatool.simulate.integrate import KernelParams
from dvatool.simulate.kernel import run_steps
nz, nc = 8, 2
v = np.zeros(nc)
p = KernelParams(np.zeros((nc, nz)), v, v + 1, 5.0, v + 1, v, 0.0, 0.01, v, v + 1,
                 np.zeros((nc, 3, 5)), np.zeros((nc, 3, 5)), v, v, v + 1,
                 np.zeros((nc, nz)), v, False)
run_steps(np.zeros(nz), np.zeros(11), 1, np.zeros((11, nz)), np.eye(nz), np.zeros((nz, nc)),
          np.zeros((nz, nc)), p, kernel=sys.argv[1])
"""
NUMBA_FLOOR = """
import numba, numpy as np
@numba.njit(cache=True)
def f(x):
    return x.sum()
f(np.zeros(3))
"""


USAGE_FLOOR = """
import enum, json, os, sys
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "1")  # as dvatool's main() does
from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import pydantic
import rich.console
import typer


class Fmt(str, enum.Enum):
    table = "table"
    json = "json"


class Plot(str, enum.Enum):
    png = "png"
    svg = "svg"


class Mode(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")
    frequency_hz: pydantic.PositiveFloat
    damping_ratio: float = 0.01


class Config(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")
    name: str = ""
    modes: list[Mode]


app = typer.Typer()


@app.callback()
def root() -> None:
    pass


@app.command()
def design(
    file: Annotated[Path, typer.Argument()],
    format: Annotated[Fmt, typer.Option("--format", "-f")] = Fmt.table,
    out: Annotated[Optional[Path], typer.Option("--out", "-o")] = None,
    plot_format: Annotated[Plot, typer.Option("--plot-format")] = Plot.png,
    strict: Annotated[bool, typer.Option("--strict")] = False,
) -> None:
    config = Config.model_validate({"name": str(file), "modes": [{"frequency_hz": 60.0}]})
    f = np.array([m.frequency_hz for m in config.modes])
    rich.console.Console().print_json(json.dumps({"f_hz": f.tolist()}))


app()
"""


def once(cmd: list[str]) -> tuple[float, float, float]:
    """Wall time [s], CPU time (user + system) [s] and reported peak RSS [MB] of one run."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {out.returncode}\n{out.stderr}")
    lines = out.stderr.strip().splitlines()
    rss = float(lines[-1]) / 1024 if lines and lines[-1].isdigit() else float("nan")
    return wall, cpu, rss


def imported(args: list[str], modules: tuple[str, ...]) -> list[str]:
    code = (
        "import sys; from dvatool.cli import app; sys.argv = ['dvatool', *sys.argv[1:]]\n"
        "try:\n    app()\nexcept SystemExit:\n    pass\n"
        f"print(','.join(m for m in {modules!r} if m in sys.modules), file=sys.stderr)"
    )
    out = subprocess.run([PY, "-c", code, *args], capture_output=True, text=True, check=False)
    last = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else ""
    return [m for m in last.split(",") if m]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=9)
    runs = parser.parse_args().runs
    bench = str(ROOT / "configs/ltn_inrets_bench.toml")
    metro = str(ROOT / "configs/metro_wheelset.toml")
    cases = {
        "floor: import numpy, pydantic, typer, rich": [
            PY,
            "-c",
            "import numpy, pydantic, typer, rich",
        ],
        "floor: import typer, rich": [PY, "-c", "import typer, rich"],
        "floor: using them (USAGE_FLOOR)": [PY, "-c", USAGE_FLOOR, "design", "x", "-f", "json"],
        "dvatool --help": [*DVATOOL, "--help"],
        "dvatool --version": [*DVATOOL, "--version"],
        "dvatool modes metro (shaft line)": [*DVATOOL, "modes", metro, "-f", "json"],
        "dvatool design bench --format json": [*DVATOOL, "design", bench, "-f", "json"],
        "dvatool sensitivity bench -p inertia": [
            *DVATOOL,
            "sensitivity",
            bench,
            "-p",
            "inertia",
            "-f",
            "json",
        ],
    }
    subprocess.run([PY, "-m", "compileall", "-q", str(ROOT / "src" / "dvatool")], check=False)
    with tempfile.TemporaryDirectory() as cache:
        env_cache = dict(os.environ, NUMBA_CACHE_DIR=cache)
        # asked in a child: the peak RSS a child reports starts from its parent's at fork, so
        # this process must stay as small as a bare interpreter (no numpy, no dvatool)
        has_c = (
            subprocess.run(
                [PY, "-c", "import dvatool.simulate._ckernel"], capture_output=True
            ).returncode
            == 0
        )
        kernels = {
            k: [PY, "-c", KERNEL + "\n" + RSS, k] for k in ("c", "numba") if has_c or k != "c"
        }
        numpy_floor = [PY, "-c", "import numpy\n" + RSS]
        script = Path(cache) / "numba_floor.py"  # numba caches only functions from files
        script.write_text(NUMBA_FLOOR + "\n" + RSS + "\n")
        floor = [PY, str(script)]
        subprocess.run(floor, env=env_cache, capture_output=True, check=True)  # compiles
        bare = [PY, "-c", RSS]
        t0 = time.perf_counter()
        subprocess.run(kernels["numba"], env=env_cache, capture_output=True, check=True)
        cold = time.perf_counter() - t0  # the numba kernel's compilation
        times: dict[str, list[float]] = {k: [] for k in cases}
        cpus: dict[str, list[float]] = {k: [] for k in cases}
        sim: dict[str, list[tuple[float, float]]] = {
            **{k: [] for k in kernels},
            "numba floor": [],
            "numpy": [],
            "bare": [],
        }
        os.environ["NUMBA_CACHE_DIR"] = cache
        for _ in range(runs):
            for name, cmd in cases.items():
                wall, cpu, _ = once(cmd)
                times[name].append(wall)
                cpus[name].append(cpu)
            for k, cmd in kernels.items():
                sim[k].append(once(cmd)[::2])
            sim["numba floor"].append(once(floor)[::2])
            sim["numpy"].append(once(numpy_floor)[::2])
            sim["bare"].append(once(bare)[::2])
    load = os.getloadavg()[0]
    print(f"load average {load:.2f} on {os.cpu_count()} cores; median of {runs} runs, interleaved")
    for label, samples in (("wall", times), ("CPU", cpus)):
        med = {k: statistics.median(v) for k, v in samples.items()}
        heavy = med["floor: import numpy, pydantic, typer, rich"]
        light = med["floor: import typer, rich"]
        usage = med["floor: using them (USAGE_FLOOR)"]
        print(f"{label} time:")
        for name, t in med.items():
            ref = (
                light
                if name in ("dvatool --help", "dvatool --version", "floor: import typer, rich")
                else heavy
            )
            ratio = "" if name.startswith("floor") else f"  ({t / ref:4.2f} x its floor"
            if ref is heavy and not name.startswith("floor"):
                ratio += f", {t / usage:4.2f} x the usage floor"
            ratio += ")" if ratio else ""
            print(f"  {name:<44}: {t:6.3f} s{ratio}")
    print(
        "  --help imports:",
        imported(["--help"], ("numpy", "pydantic", "dvatool.config"))
        or "none of numpy, pydantic, dvatool.config",
    )
    print("  modes imports scipy:", bool(imported(["modes", metro, "-f", "json"], ("scipy",))))
    b_t = statistics.median(t for t, _ in sim["bare"])
    b_m = statistics.median(m for _, m in sim["bare"])

    def over_bare(name: str) -> str:
        t = statistics.median(t for t, _ in sim[name]) - b_t
        m = statistics.median(m for _, m in sim[name]) - b_m
        return f"{t:6.3f} s, {m:6.1f} MB"

    print("simulate kernel, warm start-up over a bare python process:")
    if "c" in sim:
        print(f"  C kernel (dvatool.simulate._ckernel) : {over_bare('c')}")
        print(f"  import numpy                         : {over_bare('numpy')}")
    else:
        print("  C kernel                             : not built in this install")
    print(f"  numba kernel (cached)                : {over_bare('numba')}")
    print(f"  numba's floor (trivial cached fn)    : {over_bare('numba floor')}")
    print(f"  numba kernel's first run (compile)   : {cold:6.2f} s")


if __name__ == "__main__":
    main()
