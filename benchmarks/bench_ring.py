"""Benchmark: the ring receptance (vectorised Woodbury, frequency-dependent G*) against a plain
per-frequency assembled solve; the worst-case ring design over temperature against a brute-force
search (a dense grid over the ring geometry, each ring swept over a dense temperature grid); a
library-wide material selection; a Monte Carlo of a realised ring on a 31-mode shaft line against
that config's ``dvatool design`` (issue 29: <= 8 x) and against the ring's dense-grid band peak.

Run: python benchmarks/bench_ring.py [--quick] [--mc-only] [--no-cli] (--no-cli: the Monte
Carlo in process only, not the whole commands). BLAS threads are pinned to 1.
Timings on a shared machine are noisy (other jobs use the same cores): read the ratio, not the
absolute times. Targets (docs/ring.md): one worst-case ring < 3 s, a library-wide selection
< 20 s, the brute force's worst case to 0.05 dB and >= 10x slower.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from dvatool.config import load_config, parse_config
from dvatool.materials.models import material_library
from dvatool.ring.run import run_rings

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "ltn_inrets_bench_ring.toml"
METRO = Path(__file__).resolve().parents[1] / "configs" / "metro_wheelset_ring.toml"
MC_SAMPLES = 20_000


def baseline(model, omega, station, mounted, temperature):
    """Direct assembly in modal coordinates, one complex solve per frequency (no Woodbury)."""
    n_m, n_a = model.n_modes, len(mounted)
    r = model.station_index(station)
    mu, wk, zk = model.modal_inertias, model.omega, model.damping_ratios
    out = np.empty(omega.size, dtype=complex)
    for i, w in enumerate(omega):
        dyn = np.zeros((n_m + n_a, n_m + n_a), dtype=complex)
        dyn[:n_m, :n_m] = np.diag(mu * (wk**2 - w**2 + 2j * zk * wk * w))
        for a, m in enumerate(mounted):
            c = np.zeros(n_m + n_a)
            c[:n_m] = model.shapes[model.station_index(m.absorber.station), :]
            c[n_m + a] = -1.0
            dyn += complex(m.spring(np.array([w]), temperature)[0]) * np.outer(c, c)
            dyn[n_m + a, n_m + a] -= w**2 * m.inertia
        f = np.zeros(n_m + n_a, dtype=complex)
        f[:n_m] = model.shapes[r, :]
        out[i] = model.rolling_radius**2 * (f[:n_m].real @ np.linalg.solve(dyn, f)[:n_m])
    return out


def best_of(fun, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fun()
        times.append(time.perf_counter() - t0)
    return min(times), value


def main() -> None:
    ring_monte_carlo(3 if "--quick" in sys.argv else 5)
    if "--mc-only" in sys.argv:
        return
    from dvatool.ring.receptance import receptance_with_rings

    config = load_config(CONFIG)
    library = material_library(config)
    t_run, result = best_of(lambda: run_rings(config, library, str(CONFIG)), repeat=3)
    omega = 2 * np.pi * np.geomspace(100.0, 1000.0, 4000)
    args = (result.model, omega, result.station, result.mounted, result.temperature)
    t_fast, fast = best_of(lambda: receptance_with_rings(*args))
    t_slow, slow = best_of(lambda: baseline(*args), repeat=2)
    err = float(np.max(np.abs(fast - slow) / np.abs(slow)))
    print(f"receptance with rings, {omega.size} frequencies, {len(result.mounted)} absorbers")
    print(f"  dvatool (vectorised Woodbury): {1e3 * t_fast:8.2f} ms")
    print(f"  baseline (solve per frequency): {1e3 * t_slow:8.2f} ms")
    print(f"  speed-up {t_slow / t_fast:6.1f}x, max relative difference {err:.1e}")
    print(f"whole ring design (worst-case, with the design-temperature ring): {t_run:6.2f} s")
    worst_case_against_brute_force(config, library, result, t_run)
    selection(config)


def brute_force(result, design, library, points: int, temperatures: int):
    """Best worst case over a grid of ``points`` ring geometries (the feasible geometry factors
    of rings that hold J_a, each sized by size_ring), each swept over ``temperatures`` points."""
    from dvatool.ring.mounted import Ring
    from dvatool.ring.receptance import band_peaks
    from dvatool.ring.sizing import fitting_scale_range, size_ring, spec_constraints

    spec, a = design.spec, design.ideal
    metal, material = library[spec.ring_material], library[design.material]
    cons = spec_constraints(spec)
    g_lo, g_hi = fitting_scale_range(a.inertia, metal.density, cons)
    others = [m for m in result.mounted if m.absorber.name != a.name]
    temps = np.linspace(*spec.temperature_range, temperatures)
    p0 = band_peaks(result.model, result.station, a.mode, (), [spec.temperature])[1][0]
    best = -np.inf
    for g in np.geomspace(g_lo, g_hi, points):
        f_a = np.sqrt(g * material.storage_modulus(200.0, spec.temperature) / a.inertia)
        modulus = float(material.storage_modulus(f_a / (2 * np.pi), spec.temperature))
        sizing = size_ring(a.inertia, g * modulus, modulus, metal.density, cons)
        ring = Ring(sizing.geometry, material, metal)
        mounted = [*others, ring.mounted(a)]
        p1 = band_peaks(result.model, result.station, a.mode, mounted, temps)[1]
        best = max(best, float(np.min(20 * np.log10(p0 / p1))))
    return best


def dense_minimum(result, design, temperatures: int = 201) -> float:
    from dvatool.ring.receptance import band_peaks

    temps = np.linspace(*design.spec.temperature_range, temperatures)
    a = design.absorber
    p0 = band_peaks(result.model, result.station, a.mode, (), [design.spec.temperature])[1][0]
    p1 = band_peaks(result.model, result.station, a.mode, result.mounted, temps)[1]
    return float(np.min(20 * np.log10(p0 / p1)))


def worst_case_against_brute_force(config, library, result, t_run) -> None:
    points = 60 if "--quick" in sys.argv else 400
    d = result.designs[0]
    t_brute, brute = best_of(lambda: brute_force(result, d, library, points, 201), repeat=1)
    dense = dense_minimum(result, d)
    print(f"worst-case ring {d.material} over {d.spec.temperature_range} degC:")
    print(
        f"  dvatool: {d.worst_case.attenuation_db:.3f} dB at {d.worst_case.temperature:.2f} "
        f"degC (its minimum on a 201-point grid: {dense:.3f} dB), {t_run:.2f} s"
    )
    print(
        f"  brute force ({points} geometries x 201 temperatures): {brute:.3f} dB, {t_brute:.1f} s"
    )
    print(
        f"  difference {d.worst_case.attenuation_db - brute:+.3f} dB, "
        f"speed-up {t_brute / t_run:.0f}x"
    )


def selection(config) -> None:
    raw = config.model_dump(exclude_none=True)
    raw["absorbers"][0]["ring"]["material"] = "auto"
    auto = parse_config(raw)
    lib = material_library(auto)
    t, result = best_of(lambda: run_rings(auto, lib, "auto"), repeat=1)
    d = result.designs[0]
    print(
        f"library-wide selection ({len(d.candidates)} elastomers): {t:.2f} s, chosen "
        f"{d.material} ({d.worst_case.attenuation_db:.2f} dB worst case)"
    )


def shaft_line_31_raw() -> dict:
    """configs/metro_wheelset_ring.toml with 15 elements per shaft (31 nodes, 31 modes) and A1's
    ring of natural-rubber-50 (the elastomer its "auto" chooses), worst-case tuned, with the
    Monte Carlo's scatter as ``[sensitivity]`` (what ``dvatool sensitivity --monte-carlo``
    reads): ring temperature uniform -25..45 degC, ring stiffness +-10 %, host f_1 2 % normal."""
    raw = load_config(METRO).model_dump(exclude_none=True)
    for shaft in raw["wheelset"]["shafts"]:
        shaft["elements"] = 15
    raw["absorbers"][0]["ring"]["material"] = "natural-rubber-50"
    raw["sensitivity"] = {
        "samples": MC_SAMPLES,
        "seed": 1,
        "scatter": {
            "temperature": {"uniform": [-25.0, 45.0]},
            "stiffness": {"uniform": 0.1},
            "frequency": {"normal": 0.02},
        },
    }
    return raw


def shaft_line_31():
    """The config of :func:`shaft_line_31_raw`."""
    return parse_config(shaft_line_31_raw())


def timed(fun):
    """(CPU seconds, wall seconds, value) of ``fun()``; CPU is this process' (every thread)."""
    c0, w0 = time.process_time(), time.perf_counter()
    value = fun()
    return time.process_time() - c0, time.perf_counter() - w0, value


def ring_monte_carlo(repeat: int = 5) -> None:
    """20,000 scattered wheelsets (ring temperature uniform -25..45 degC, ring stiffness +-10 %,
    host f_1 2 % normal) of the realised ring, against ``dvatool design`` of the same config:
    in process (:func:`dvatool.design.run.run_design` and the Monte Carlo's sampling loop,
    :func:`dvatool.sensitivity.run.monte_carlo` on one worker, interleaved ``repeat`` times),
    and end to end (the whole commands ``dvatool design FILE -f json`` and ``dvatool
    sensitivity FILE --monte-carlo 20000 -f json``, ring sizing included, in fresh processes,
    alternating); then, on 40 of the designs, against the dense-grid band peak of
    :func:`dvatool.ring.receptance.band_peaks` (the ``dvatool ring`` definition)."""
    from dvatool.design.absorber import _PEAKS as absorber_memo
    from dvatool.design.run import run_design
    from dvatool.ring.receptance import band_peaks
    from dvatool.sensitivity import run as sr
    from dvatool.sensitivity import study as se
    from dvatool.sensitivity.ringseeds import RingSeeds

    config = shaft_line_31()
    library = material_library(config)
    design = run_design(config)
    rings = run_rings(config, library, "metro31")
    study, _ = se.ring_study(config, library, rings=rings)
    dists = se.scatter_distributions(config.sensitivity.scatter)
    sr.monte_carlo(study, dists, 2000, seed=3, workers=1)  # warm-up
    t_study = timed(lambda: se.ring_study(config, library, rings=rings))[:2]
    rows_d, rows_mc = [], []
    for _ in range(repeat):
        # a cold design, as the command pays it: run_design remembers its band peaks by value
        # (dvatool.design.absorber._PEAKS), and a repeat in one process would time that memo
        absorber_memo.clear()
        rows_d.append(timed(lambda: run_design(config))[:2])
        # each run from the study as ring_study builds it (its poles over temperature found
        # by the run itself, as in a user's command)
        fresh = replace(study, ring_seeds=RingSeeds(study.system, study.nominal, study.seeds))
        c, w, mc = timed(lambda st=fresh: sr.monte_carlo(st, dists, MC_SAMPLES, seed=1, workers=1))
        rows_mc.append((c, w))
    d, m = np.array(rows_d), np.array(rows_mc)
    print(
        f"Monte Carlo of the realised ring A1 ({rings.designs[0].material}) on a "
        f"{design.model.n_modes}-mode shaft line, load average {os.getloadavg()[0]:.2f} on "
        f"{os.cpu_count()} cores; in process, {repeat} interleaved runs, median (min)"
    )
    print(
        f"  dvatool design (run_design):  CPU {np.median(d[:, 0]):6.3f} ({d[:, 0].min():.3f}) s,"
        f" wall {np.median(d[:, 1]):6.3f} ({d[:, 1].min():.3f}) s"
    )
    print(
        f"  {mc.samples:,d}-sample Monte Carlo (1 worker): CPU {np.median(m[:, 0]):6.3f} "
        f"({m[:, 0].min():.3f}) s, wall {np.median(m[:, 1]):6.3f} ({m[:, 1].min():.3f}) s = "
        f"{mc.samples / m[:, 0].min():,.0f} designs per CPU second (eigenvalue fallback for "
        f"{mc.metrics.exact_poles} designs)"
    )
    print(
        f"  (setting up the study, ring_study: CPU {t_study[0]:.3f} s, wall {t_study[1]:.3f} s; "
        "the ring sizing it starts from is in the end-to-end figures)"
    )
    print(
        f"  ratio Monte Carlo / design (issue 29 target <= 8 x): CPU "
        f"{np.median(m[:, 0] / d[:, 0]):.1f} x (of the minima {m[:, 0].min() / d[:, 0].min():.1f}"
        f" x), wall {np.median(m[:, 1] / d[:, 1]):.1f} x ({m[:, 1].min() / d[:, 1].min():.1f} x)"
    )
    if "--no-cli" not in sys.argv:
        end_to_end(max(2, repeat - 2))
    # reference: designs at scattered temperatures through the ring's own dense-grid band peak
    # (the dvatool ring definition), one at a time
    n = 40
    temps = np.random.default_rng(5).uniform(-25.0, 45.0, n)
    batch = se.parameter("temperature").apply(study, study.batch(n), temps)
    fast = sr.evaluate(study, batch).peak_attenuation_db
    mode = rings.designs[0].ideal.mode
    t0 = time.perf_counter()
    slow = np.empty(n)
    for i, t in enumerate(temps):
        p0 = band_peaks(rings.model, rings.station, mode, (), [t])[1][0]
        p1 = band_peaks(rings.model, rings.station, mode, rings.mounted, [t])[1][0]
        slow[i] = 20.0 * np.log10(p0 / p1)
    t_loop = time.perf_counter() - t0
    print(
        f"  dense-grid band peak (ring.receptance.band_peaks), {n} temperatures one by one: "
        f"{n / t_loop:,.1f} designs/s; max |difference| {np.max(np.abs(fast - slow)):.1e} dB"
    )


def command(args: list[str]) -> tuple[float, float]:
    """(CPU [s] of the child, every thread, user + system; wall [s]) of ``dvatool ARGS`` in a
    fresh process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-m", "dvatool", *args], capture_output=True, text=True, check=False
    )
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode not in (0, 1):
        raise RuntimeError(f"dvatool {' '.join(args)} failed:\n{out.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def end_to_end(repeat: int) -> None:
    """The whole commands on the 31-mode config written to a file, alternating."""
    import tomli_w

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "metro31_ring.toml"
        path.write_text(tomli_w.dumps(shaft_line_31_raw()))
        design = ["design", str(path), "-f", "json"]
        mc = ["sensitivity", str(path), "--monte-carlo", str(MC_SAMPLES), "--seed", "1"]
        command(design)  # warm-up (bytecode, file cache)
        rows = np.array([(*command(design), *command([*mc, "-f", "json"])) for _ in range(repeat)])
    cd, wd, cm, wm = rows.T
    print(f"  end to end, whole commands, {repeat} alternating runs, median (min):")
    print(
        f"    dvatool design FILE -f json: CPU {np.median(cd):.2f} ({cd.min():.2f}) s, wall "
        f"{np.median(wd):.2f} ({wd.min():.2f}) s"
    )
    print(
        f"    dvatool sensitivity FILE --monte-carlo {MC_SAMPLES} -f json (ring sizing "
        f"included, default workers): CPU {np.median(cm):.2f} ({cm.min():.2f}) s, wall "
        f"{np.median(wm):.2f} ({wm.min():.2f}) s"
    )
    print(
        f"    ratio: CPU {np.median(cm / cd):.1f} x ({cm.min() / cd.min():.1f} x), wall "
        f"{np.median(wm / wd):.1f} x ({wm.min() / wd.min():.1f} x)"
    )


if __name__ == "__main__":
    main()
