"""Mistuning: one-parameter sweeps, two-parameter maps and Monte Carlo robustness (seed §3.5).

The designs of a :class:`~dvatool.sensitivity.study.Study` are evaluated as arrays, in chunks
of bounded size, by :mod:`dvatool.model.fastpeak`. Two metrics:

- ``peak``: the band-peak attenuation of physics.md §2, 20 log10(max|R0| / max|R|) over the
  studied mode's band (the band and the peak without absorber follow a perturbed host);
- ``resonance``: the attenuation at the resonance frequency of the wheelset without absorber,
  20 log10(|R0(f_r)| / |R(f_r)|), what seed Figure 8 plots (measured at the first torsional
  resonance while the absorber's inertia changes).
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from dvatool.model.batch_receptance import receptance
from dvatool.model.design_batch import DesignBatch, column_extremes
from dvatool.model.fastpeak import BandPeak, band_peaks
from dvatool.model.wheelset import TWO_PI
from dvatool.sensitivity.study import (
    Distribution,
    Parameter,
    SensitivityError,
    Study,
    check_values,
    nominal_value,
)

CHUNK = 16_384  # designs per chunk: bounds memory; also the Monte Carlo sampling block


# --------------------------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------------------------


METRIC_FIELDS = (
    "peak_attenuation_db",
    "resonance_attenuation_db",
    "peak_frequency_hz",
    "resonance_frequency_hz",
)


@dataclass(frozen=True)
class Metrics:
    """Per-design results (arrays of one shape): the two attenuations [dB], the frequency of
    the band peak with absorbers and of the resonance without [Hz]."""

    peak_attenuation_db: np.ndarray
    resonance_attenuation_db: np.ndarray
    peak_frequency_hz: np.ndarray
    resonance_frequency_hz: np.ndarray
    exact_poles: int = 0  # designs whose poles came from the eigenvalue fallback

    def reshape(self, shape: tuple[int, ...]) -> Metrics:
        return Metrics(*(getattr(self, f).reshape(shape) for f in METRIC_FIELDS), self.exact_poles)


def _host_constant(batch: DesignBatch) -> bool:
    if not len(batch):
        return True
    w_lo, w_hi = column_extremes(batch.natural_omega)
    z_lo, z_hi = column_extremes(batch.damping_ratio)
    return bool(np.all(w_lo == w_hi) and np.all(z_lo == z_hi))


def evaluate(study: Study, batch: DesignBatch) -> Metrics:
    """Both attenuations for every design of one chunk."""
    n = len(batch)
    lo, hi = study.band(batch.natural_omega)
    host = batch.without_absorbers()
    constant = _host_constant(batch)
    if constant:
        one = band_peaks(study.system, host.rows(slice(0, 1)), lo[:1], hi[:1])
        without = BandPeak(np.repeat(one.magnitude, n), np.repeat(one.omega, n))
    else:
        without = band_peaks(study.system, host, lo, hi)
    with_abs = band_peaks(study.system, batch, lo, hi, seeds=study.seeds_for(batch))
    at = without.omega[:1].reshape(()) if constant else without.omega
    at_resonance = np.abs(receptance(study.system, at, batch))
    return Metrics(
        peak_attenuation_db=20.0 * np.log10(without.magnitude / with_abs.magnitude),
        resonance_attenuation_db=20.0 * np.log10(without.magnitude / at_resonance),
        peak_frequency_hz=with_abs.omega / TWO_PI,
        resonance_frequency_hz=without.omega / TWO_PI,
        exact_poles=with_abs.exact_poles,
    )


Progress = Callable[[int], None]  # called with the number of designs just finished


PROCESS_MIN_CHUNKS = 4  # runs of at least this many chunks use worker processes

_JOB: tuple[Study, Callable[[int, int], DesignBatch]] | None = None  # inherited by forked workers


def _run_job(bounds: tuple[int, int]) -> tuple[int, int, Metrics]:
    """One chunk in a forked worker process (the study and batch maker come from _JOB)."""
    assert _JOB is not None
    study, make_batch = _JOB
    start, stop = bounds
    return start, stop, evaluate(study, make_batch(start, stop))


def evaluate_chunks(
    study: Study,
    n: int,
    make_batch: Callable[[int, int], DesignBatch],
    *,
    chunk: int = CHUNK,
    workers: int = 1,
    progress: Progress | None = None,
) -> Metrics:
    """Evaluate n designs in chunks of ``chunk``: ``make_batch(start, stop)`` builds one.

    Memory is bounded by the chunk per worker (plus the n results). With ``workers > 1``,
    runs of at least :data:`PROCESS_MIN_CHUNKS` chunks go to forked worker processes (the
    many small numpy operations per chunk hold the GIL too often for threads to scale: two
    threads measured no faster than one, two processes ~1.8x); shorter runs, or platforms
    without ``fork``, use threads. Results do not depend on the number of workers.
    """
    out = {f: np.empty(n) for f in METRIC_FIELDS}
    bounds = [(s, min(s + chunk, n)) for s in range(0, n, chunk)]

    def store(start: int, stop: int, m: Metrics) -> int:
        for f in METRIC_FIELDS:
            out[f][start:stop] = getattr(m, f)
        if progress is not None:
            progress(stop - start)
        return m.exact_poles

    def run(b: tuple[int, int]) -> int:
        start, stop = b
        return store(start, stop, evaluate(study, make_batch(start, stop)))

    if workers <= 1 or len(bounds) == 1:
        exact = sum(run(b) for b in bounds)
    elif len(bounds) >= PROCESS_MIN_CHUNKS and _can_fork():
        exact = _in_processes(study, make_batch, bounds, workers, store)
    else:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            exact = sum(pool.map(run, bounds))
    return Metrics(*(out[f] for f in METRIC_FIELDS), exact)


def _can_fork() -> bool:
    import multiprocessing

    return "fork" in multiprocessing.get_all_start_methods()


def _in_processes(study, make_batch, bounds, workers: int, store) -> int:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    global _JOB
    _JOB = (study, make_batch)
    try:
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            return sum(store(*r) for r in pool.map(_run_job, bounds))
    finally:
        _JOB = None


def default_workers() -> int:
    """Threads for big runs: the machine's cores, at most 4."""
    return max(1, min(4, os.cpu_count() or 1))


# --------------------------------------------------------------------------------------------
# Sweeps and maps
# --------------------------------------------------------------------------------------------


DEFAULT_RANGES = {True: (0.5, 1.5), False: (-20.0, 50.0)}  # relative factors / absolute (degC)
SWEEP_POINTS = 101  # default points of a sweep
MAP_POINTS = 41  # default points per parameter of a map

Interval = tuple[float | None, float | None]


def sweep_grid(
    study: Study,
    p: Parameter,
    value_range: tuple[float, float] | None = None,
    points: int = SWEEP_POINTS,
) -> np.ndarray:
    """``points`` equally spaced values of ``p`` over ``value_range`` (factors on the designed
    value for a relative parameter, values in ``p.unit`` otherwise; default
    :data:`DEFAULT_RANGES`), with the design point itself always a point: the nearest grid
    point moved onto it, or the design point inserted where none is that close."""
    lo, hi = value_range if value_range is not None else DEFAULT_RANGES[p.relative]
    grid = np.linspace(lo, hi, points)
    x0 = 1.0 if p.relative else nominal_value(study, p)
    if lo < x0 < hi:
        near = int(np.argmin(np.abs(grid - x0)))
        if abs(grid[near] - x0) < 1e-9 * max(1.0, abs(x0)):
            grid[near] = x0
        else:
            grid = np.sort(np.append(grid, x0))
    return grid


def sweep_grids(
    study: Study,
    parameters: Sequence[Parameter],
    ranges: Sequence[tuple[float, float] | None] = (),
    points: int | None = None,
) -> list[np.ndarray]:
    """The grid of every parameter of a sweep (one) or a map (two), around the design point.

    Parameters
    ----------
    ranges : one (low, high) per parameter, one for all, or none; None: the parameter's
        :data:`DEFAULT_RANGES`.
    points : points per parameter (default :data:`SWEEP_POINTS` for a sweep,
        :data:`MAP_POINTS` for a map).
    """
    if ranges and len(ranges) not in (1, len(parameters)):
        raise SensitivityError(
            f"give one range, or one per parameter (got {len(ranges)} for {len(parameters)})"
        )
    if points is None:
        points = SWEEP_POINTS if len(parameters) == 1 else MAP_POINTS
    return [
        sweep_grid(study, p, ranges[i if len(ranges) > 1 else 0] if ranges else None, points)
        for i, p in enumerate(parameters)
    ]


@dataclass(frozen=True)
class Sweep:
    """Attenuation over one or two parameters (a map when two). ``values[i]`` are the
    factors (relative) or values (absolute) of parameter i; metrics have shape
    (len(values[0]),) or (len(values[0]), len(values[1])). ``above_threshold``: for a
    one-parameter sweep, the interval around the design point where each attenuation
    (``peak``, ``resonance``) stays >= the threshold (:func:`threshold_interval`); empty for a
    map."""

    study: Study
    parameters: tuple[Parameter, ...]
    values: tuple[np.ndarray, ...]
    metrics: Metrics
    design: Metrics  # the design point (every parameter at its nominal value)
    threshold_db: float
    seconds: float
    above_threshold: dict[str, Interval] = field(default_factory=dict)
    # several response stations (sensitivity.stations.worst_of): each station's design point;
    # ``metrics`` and ``design`` are then the worst station's, design by design
    by_station: dict[str, Metrics] = field(default_factory=dict)

    @property
    def share_above_threshold(self) -> dict[str, float]:
        """Share of the sweep's (or map's) designs with each attenuation >= the threshold. [-]"""
        m = self.metrics
        return {
            "peak": float(np.mean(m.peak_attenuation_db >= self.threshold_db)),
            "resonance": float(np.mean(m.resonance_attenuation_db >= self.threshold_db)),
        }


def sweep(
    study: Study,
    parameters: Sequence[Parameter],
    values: Sequence[np.ndarray],
    *,
    threshold_db: float = 15.0,
    workers: int = 1,
    progress: Progress | None = None,
) -> Sweep:
    """One-parameter sweep or two-parameter map, every other quantity as designed."""
    if not 1 <= len(parameters) <= 2 or len(parameters) != len(values):
        raise SensitivityError("give one parameter (a sweep) or two (a map)")
    if len(parameters) == 2 and parameters[0].name == parameters[1].name:
        raise SensitivityError(
            f"a map needs two different parameters (got {parameters[0].name} twice)"
        )
    values = tuple(np.asarray(v, dtype=float) for v in values)
    for p, v in zip(parameters, values, strict=True):
        check_values(study, p, v)
    grids = np.meshgrid(*values, indexing="ij")
    flat = [g.ravel() for g in grids]
    n = flat[0].size

    def make(start: int, stop: int) -> DesignBatch:
        batch = study.batch(stop - start)
        for p, v in zip(parameters, flat, strict=True):
            batch = p.apply(study, batch, v[start:stop])
        return batch

    t0 = time.perf_counter()
    metrics = evaluate_chunks(study, n, make, workers=workers, progress=progress)
    seconds = time.perf_counter() - t0
    metrics = metrics.reshape(grids[0].shape)
    threshold_db = float(threshold_db)
    above: dict[str, Interval] = {}
    if len(parameters) == 1:
        p = parameters[0]
        nominal = 1.0 if p.relative else nominal_value(study, p)
        above = {
            name: threshold_interval(values[0], getattr(metrics, key), threshold_db, nominal)
            for key, name in (
                ("peak_attenuation_db", "peak"),
                ("resonance_attenuation_db", "resonance"),
            )
        }
    return Sweep(
        study=study,
        parameters=tuple(parameters),
        values=values,
        metrics=metrics,
        design=evaluate(study, study.batch(1)),
        threshold_db=threshold_db,
        seconds=seconds,
        above_threshold=above,
    )


def threshold_interval(
    values: np.ndarray, attenuation: np.ndarray, threshold_db: float, nominal: float
) -> tuple[float | None, float | None]:
    """The interval of a sweep around the design point where attenuation >= threshold,
    by linear interpolation between sweep points; None where it reaches the sweep's end
    (or the design point itself is below the threshold: (None, None))."""
    v = np.asarray(values, dtype=float)
    a = np.asarray(attenuation, dtype=float) - threshold_db
    i0 = int(np.argmin(np.abs(v - nominal)))
    if a[i0] < 0:
        return None, None
    lo = hi = None
    for i in range(i0, 0, -1):
        if a[i - 1] < 0 <= a[i]:
            lo = float(v[i - 1] + (v[i] - v[i - 1]) * (0 - a[i - 1]) / (a[i] - a[i - 1]))
            break
    for i in range(i0, v.size - 1):
        if a[i] >= 0 > a[i + 1]:
            hi = float(v[i] + (v[i + 1] - v[i]) * a[i] / (a[i] - a[i + 1]))
            break
    return lo, hi


# --------------------------------------------------------------------------------------------
# Monte Carlo
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MonteCarlo:
    """Distribution of both attenuations over ``samples`` scattered designs."""

    study: Study
    distributions: tuple[Distribution, ...]
    metrics: Metrics
    design: Metrics
    threshold_db: float
    seed: int
    seconds: float
    by_station: dict[str, Metrics] = field(default_factory=dict)  # as Sweep.by_station

    @property
    def samples(self) -> int:
        return int(self.metrics.peak_attenuation_db.size)

    def yield_(self, metric: str = "peak_attenuation_db") -> float:
        """P(attenuation >= threshold). [-]"""
        return float(np.mean(getattr(self.metrics, metric) >= self.threshold_db))

    def percentiles(
        self, metric: str = "peak_attenuation_db", q: Sequence[float] = (1, 5, 50, 95, 99)
    ) -> dict[str, float]:
        values = np.percentile(getattr(self.metrics, metric), q)
        return {f"{p:g}": float(v) for p, v in zip(q, values, strict=True)}


def monte_carlo(
    study: Study,
    distributions: Sequence[Distribution],
    samples: int,
    *,
    seed: int = 0,
    threshold_db: float = 15.0,
    workers: int = 1,
    progress: Progress | None = None,
) -> MonteCarlo:
    """Monte Carlo over independent scattered parameters (each perturbed absorber drawn
    independently). Reproducible: block i of :data:`CHUNK` samples is drawn from
    ``SeedSequence(seed).spawn(...)[i]``, whatever the number of threads."""
    if samples < 1:
        raise SensitivityError(f"--monte-carlo must be >= 1 (got {samples})")
    if not distributions:
        raise SensitivityError(
            "no scatter given: add a [sensitivity.scatter] table, e.g. "
            "frequency = { normal = 0.02 }, stiffness = { uniform = 0.1 }"
        )
    for d in distributions:
        check_values(study, d.parameter, np.array([d.low, d.high]))
    n_blocks = math.ceil(samples / CHUNK)
    seqs = np.random.SeedSequence(seed).spawn(n_blocks)
    n_pert = len(study.perturbed)

    def make(start: int, stop: int) -> DesignBatch:
        block = start // CHUNK
        rng = np.random.default_rng(seqs[block])
        size = min(CHUNK, samples - block * CHUNK)
        batch = study.batch(size)
        for d in distributions:
            per_absorber = d.parameter.name in ("inertia", "stiffness", "damping")
            shape = (size, n_pert) if per_absorber else (size,)
            batch = d.parameter.apply(study, batch, d.sample(rng, shape))
        return batch

    t0 = time.perf_counter()
    metrics = evaluate_chunks(study, samples, make, chunk=CHUNK, workers=workers, progress=progress)
    seconds = time.perf_counter() - t0
    return MonteCarlo(
        study=study,
        distributions=tuple(distributions),
        metrics=metrics,
        design=evaluate(study, study.batch(1)),
        threshold_db=float(threshold_db),
        seed=int(seed),
        seconds=seconds,
    )
