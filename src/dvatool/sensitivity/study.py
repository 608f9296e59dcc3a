"""Mistuning: one-parameter sweeps, two-parameter maps and Monte Carlo robustness (seed §3.5).

Each parameter changes one quantity of a designed wheelset (the absorbers of the studied mode,
or the host's studied mode) while every other quantity keeps its designed value; the designs
are evaluated as arrays, in chunks of bounded size, by :mod:`dvatool.model.fastpeak`. Two metrics:

- ``peak``: the band-peak attenuation of physics.md §2, 20 log10(max|R0| / max|R|) over the
  studied mode's band (the band and the peak without absorber follow a perturbed host);
- ``resonance``: the attenuation at the resonance frequency of the wheelset without absorber,
  20 log10(|R0(f_r)| / |R(f_r)|), what seed Figure 8 plots (measured at the first torsional
  resonance while the absorber's inertia changes).

Parameters are entries of :data:`PARAMETERS`; a new one (the ring temperature, once a ring
material exists) is one more :class:`Parameter` whose ``apply`` maps its values to the design
arrays.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from dvatool.design.absorber import Absorber
from dvatool.model.fastpeak import (
    BandPeak,
    DesignBatch,
    PeakSystem,
    PoleSeeds,
    band_peaks,
    pole_seeds,
    receptance,
)
from dvatool.model.wheelset import TWO_PI, TorsionModel
from dvatool.ring.mounted import RingSpring

CHUNK = 16_384  # designs per chunk: bounds memory; also the Monte Carlo sampling block
TRUNCATE_SIGMA = 4.0  # normal scatter is truncated at +-4 sigma


class SensitivityError(ValueError):
    """A sensitivity request that cannot be evaluated (bad parameter, range, mode...)."""


# --------------------------------------------------------------------------------------------
# The studied wheelset
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Study:
    """A designed wheelset and the mode whose absorbers (or host mode) are perturbed.

    Attributes
    ----------
    model : the wheelset.
    station : response station name.
    absorbers : every absorber installed (all stay on during the study).
    mode : studied torsional mode number.
    perturbed : indices into ``absorbers`` of the absorbers that the absorber parameters
        change (by default those tuned to ``mode``).
    """

    model: TorsionModel
    station: str
    absorbers: tuple[Absorber, ...]
    mode: int
    perturbed: tuple[int, ...]
    system: PeakSystem = field(repr=False)
    nominal: DesignBatch = field(repr=False)
    seeds: PoleSeeds = field(repr=False)
    temperature: float | None = None  # ring design temperature [degC]; None: no ring
    note: str = ""  # what is studied (the realised ring), for the output

    @property
    def mode_position(self) -> int:
        return self.model.mode_position(self.mode)

    def neighbours(self) -> tuple[int | None, int | None]:
        """Positions of the torsional modes just below and above the studied one."""
        m = self.model
        k = self.mode_position
        torsional = [i for i in np.argsort(m.omega) if m.mode_numbers[i] > 0]
        at = torsional.index(k)
        below = int(torsional[at - 1]) if at > 0 else None
        above = int(torsional[at + 1]) if at + 1 < len(torsional) else None
        return below, above

    def band(self, natural_omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """physics.md §2 band edges per design, following a perturbed host. [rad/s]"""
        k = self.mode_position
        below, above = self.neighbours()
        wk = natural_omega[:, k]
        lo = np.sqrt(wk * natural_omega[:, below]) if below is not None else 0.5 * wk
        hi = np.sqrt(wk * natural_omega[:, above]) if above is not None else 2.0 * wk
        return lo, hi

    def batch(self, n: int) -> DesignBatch:
        """n copies of the nominal design."""
        return DesignBatch(
            **{
                name: None
                if getattr(self.nominal, name) is None
                else np.repeat(getattr(self.nominal, name), n, axis=0)
                for name in DesignBatch.__dataclass_fields__
            }
        )


def make_study(
    model: TorsionModel,
    station: str,
    absorbers: Sequence[Absorber],
    mode: int | None = None,
    absorber: str | None = None,
    *,
    springs: Sequence[RingSpring | None] | None = None,
    temperature: float | None = None,
    note: str = "",
) -> Study:
    """Set up a study of ``mode`` (default: the first absorber's) perturbing ``absorber``
    (default: every absorber tuned to that mode).

    ``springs`` (one per absorber, None for a constant spring) and ``temperature`` (the
    rings' design temperature, the nominal point) make ring absorbers frequency- and
    temperature-dependent (:func:`ring_study` builds them from a config)."""
    absorbers = tuple(absorbers)
    if not absorbers:
        raise SensitivityError("the config has no [[absorbers]]: nothing to perturb")
    if absorber is not None:
        names = [a.name for a in absorbers]
        if absorber not in names:
            raise SensitivityError(f'no absorber "{absorber}" (absorbers: {", ".join(names)})')
        perturbed = (names.index(absorber),)
        mode = absorbers[perturbed[0]].mode if mode is None else mode
    else:
        mode = absorbers[0].mode if mode is None else mode
        perturbed = tuple(i for i, a in enumerate(absorbers) if a.mode == mode)
    if mode not in model.torsional_mode_numbers:
        raise SensitivityError(
            f"the model has no torsional mode {mode} "
            f"(modes: {', '.join(str(m) for m in model.torsional_mode_numbers)})"
        )
    if not perturbed:
        raise SensitivityError(
            f"no absorber is tuned to mode {mode} "
            f"(absorbers' modes: {', '.join(str(a.mode) for a in absorbers)})"
        )
    stations = [model.station_index(a.station) for a in absorbers]
    system = PeakSystem.from_model(model, model.station_index(station), stations)
    rings = springs is not None and any(sp is not None for sp in springs)
    if rings:
        if temperature is None:
            raise SensitivityError("ring springs need the design temperature")
        system = system.with_springs(tuple(springs))
    nominal = DesignBatch(
        inertia=np.array([[a.inertia for a in absorbers]], dtype=float),
        stiffness=np.array([[a.stiffness for a in absorbers]], dtype=float),
        damping=np.array([[a.damping for a in absorbers]], dtype=float),
        loss_factor=np.array([[a.loss_factor for a in absorbers]], dtype=float),
        natural_omega=np.asarray(model.omega, dtype=float)[None, :],
        damping_ratio=np.asarray(model.damping_ratios, dtype=float)[None, :],
        temperature=np.array([[float(temperature)]]) if rings else None,
    )
    return Study(
        model=model,
        station=station,
        absorbers=absorbers,
        mode=mode,
        perturbed=perturbed,
        system=system,
        nominal=nominal,
        seeds=pole_seeds(system, nominal),
        temperature=float(temperature) if rings else None,
        note=note,
    )


def ring_study(
    config: Any,
    library: Any,
    mode: int | None = None,
    absorber: str | None = None,
    file: str = "<config>",
) -> tuple[Study, Any]:
    """A study of the REALISED rings of a config with ``[absorbers.ring]`` sections.

    The rings are sized by :func:`dvatool.ring.run.run_rings`; each ring absorber has the
    ring's inertia and the spring ``g G*(f, T)`` of its elastomer, the others their designed
    constant springs; the nominal point is the rings' design temperature.

    Returns
    -------
    (study, ring result)
    """
    from dvatool.ring.run import run_rings

    rings = run_rings(config, library, file)
    absorbers = [m.absorber for m in rings.mounted]
    springs: list[RingSpring | None] = [None] * len(absorbers)
    for d in rings.designs:
        absorbers[d.index] = d.absorber
        g = d.ring.material.complex_modulus(d.tuned_frequency_hz, rings.temperature)
        springs[d.index] = RingSpring(
            d.ring.material,
            TWO_PI * d.tuned_frequency_hz,
            float(np.real(g)),
            float(np.imag(g)),
        )
    names = ", ".join(rings.mounted[d.index].absorber.name for d in rings.designs)
    note = (
        f"realised ring(s) {names} (sized by dvatool ring, not the equal-peak design): spring "
        f"g G*(f, T) of the elastomer, nominal point at the design temperature "
        f"{rings.temperature:g} degC"
    )
    study = make_study(
        rings.model,
        rings.station,
        absorbers,
        mode,
        absorber,
        springs=springs,
        temperature=rings.temperature,
        note=note,
    )
    return study, rings


# --------------------------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Parameter:
    """A quantity the study can change.

    ``relative`` parameters take factors on the designed value (1 = as designed); absolute
    ones take values in ``unit``. ``apply(study, batch, values)`` returns the batch with the
    change made (values: (n,) for every perturbed absorber alike, or (n, n_perturbed)).
    """

    name: str
    label: str
    relative: bool
    unit: str
    apply: Callable[[Study, DesignBatch, np.ndarray], DesignBatch]
    nominal: float = 1.0  # value at the design point (factor 1 for relative parameters)
    available: Callable[[Study], str | None] = lambda study: None  # reason it is not


def _scale_absorbers(attribute: str) -> Callable[[Study, DesignBatch, np.ndarray], DesignBatch]:
    def apply(study: Study, batch: DesignBatch, values: np.ndarray) -> DesignBatch:
        columns = getattr(batch, attribute).copy()
        idx = list(study.perturbed)
        v = np.asarray(values, dtype=float)
        columns[:, idx] *= v[:, None] if v.ndim == 1 else v
        return replace(batch, **{attribute: columns})

    return apply


def _scale_host(attribute: str) -> Callable[[Study, DesignBatch, np.ndarray], DesignBatch]:
    def apply(study: Study, batch: DesignBatch, values: np.ndarray) -> DesignBatch:
        columns = getattr(batch, attribute).copy()
        v = np.asarray(values, dtype=float)
        columns[:, study.mode_position] *= v if v.ndim == 1 else v[:, 0]
        return replace(batch, **{attribute: columns})

    return apply


def _set_temperature(study: Study, batch: DesignBatch, values: np.ndarray) -> DesignBatch:
    if study.temperature is None:
        raise SensitivityError("temperature needs a ring material")
    v = np.asarray(values, dtype=float)
    column = (v if v.ndim == 1 else v[:, 0]).reshape(-1, 1).copy()
    return replace(batch, temperature=np.broadcast_to(column, (len(batch), 1)).copy())


PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        Parameter("inertia", "absorber inertia J_a", True, "kg m²", _scale_absorbers("inertia")),
        Parameter(
            "stiffness", "absorber stiffness k_a", True, "N m/rad", _scale_absorbers("stiffness")
        ),
        Parameter(
            "damping", "absorber damping c_a", True, "N m s/rad", _scale_absorbers("damping")
        ),
        Parameter(
            "frequency", "host natural frequency f_k", True, "Hz", _scale_host("natural_omega")
        ),
        Parameter(
            "host_damping", "host damping ratio ζ_k", True, "-", _scale_host("damping_ratio")
        ),
        Parameter(
            "temperature",
            "ring temperature",
            False,
            "°C",
            _set_temperature,
            nominal=20.0,
            available=lambda study: (
                None
                if study.temperature is not None
                else "temperature needs a ring material: give an absorber an [absorbers.ring] "
                "section (the ring's spring g G*(f, T) then follows the temperature)"
            ),
        ),
    )
}

PARAMETER_ALIASES = {"host-damping": "host_damping"}


def parameter(name: str) -> Parameter:
    """Look up a parameter by name (``host-damping`` is accepted for ``host_damping``)."""
    key = PARAMETER_ALIASES.get(name, name)
    if key not in PARAMETERS:
        raise SensitivityError(f'unknown parameter "{name}" (parameters: {", ".join(PARAMETERS)})')
    return PARAMETERS[key]


def nominal_value(study: Study, p: Parameter) -> float:
    """The parameter's designed value in its own unit (for tables and plot labels)."""
    first = study.absorbers[study.perturbed[0]]
    k = study.mode_position
    values = {
        "inertia": first.inertia,
        "stiffness": first.stiffness,
        "damping": first.damping,
        "frequency": float(study.model.frequencies_hz[k]),
        "host_damping": float(study.model.damping_ratios[k]),
    }
    if p.name == "temperature" and study.temperature is not None:
        return float(study.temperature)
    return float(values.get(p.name, p.nominal))


def check_values(study: Study, p: Parameter, values: np.ndarray) -> None:
    """Reject values the model cannot take (a mode pushed past its neighbour, factors <= 0)."""
    reason = p.available(study)
    if reason:
        raise SensitivityError(reason)
    values = np.asarray(values, dtype=float)
    if p.name == "temperature" and np.any(values <= -273.15):
        raise SensitivityError(f"temperature: must be above -273.15 degC (got {values.min():g})")
    if p.relative and np.any(values <= 0.0):
        raise SensitivityError(f"{p.name}: factors must be > 0 (got {values.min():g})")
    if p.name == "frequency":
        m = study.model
        k = study.mode_position
        below, above = study.neighbours()
        wk = m.omega[k]
        if below is not None and values.min() * wk <= m.omega[below]:
            raise SensitivityError(
                f"frequency: factor {values.min():g} moves mode {study.mode} "
                f"({m.frequencies_hz[k]:g} Hz) below mode {m.mode_numbers[below]} "
                f"({m.frequencies_hz[below]:g} Hz)"
            )
        if above is not None and values.max() * wk >= m.omega[above]:
            raise SensitivityError(
                f"frequency: factor {values.max():g} moves mode {study.mode} "
                f"({m.frequencies_hz[k]:g} Hz) above mode {m.mode_numbers[above]} "
                f"({m.frequencies_hz[above]:g} Hz)"
            )
    if (
        p.name == "host_damping"
        and values.max() * study.model.damping_ratios[study.mode_position] >= 1.0
    ):
        raise SensitivityError("host_damping: the damping ratio must stay < 1")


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
    return bool(
        np.all(batch.natural_omega == batch.natural_omega[:1])
        and np.all(batch.damping_ratio == batch.damping_ratio[:1])
    )


def evaluate(study: Study, batch: DesignBatch) -> Metrics:
    """Both attenuations for every design of one chunk."""
    n = len(batch)
    lo, hi = study.band(batch.natural_omega)
    host = batch.without_absorbers()
    if _host_constant(batch):
        one = band_peaks(study.system, host.rows(slice(0, 1)), lo[:1], hi[:1])
        without = BandPeak(np.repeat(one.magnitude, n), np.repeat(one.omega, n))
    else:
        without = band_peaks(study.system, host, lo, hi)
    with_abs = band_peaks(study.system, batch, lo, hi, seeds=study.seeds)
    at = without.omega[:1].reshape(()) if _host_constant(batch) else without.omega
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


@dataclass(frozen=True)
class Sweep:
    """Attenuation over one or two parameters (a map when two). ``values[i]`` are the
    factors (relative) or values (absolute) of parameter i; metrics have shape
    (len(values[0]),) or (len(values[0]), len(values[1]))."""

    study: Study
    parameters: tuple[Parameter, ...]
    values: tuple[np.ndarray, ...]
    metrics: Metrics
    design: Metrics  # the design point (every parameter at its nominal value)
    threshold_db: float
    seconds: float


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
    return Sweep(
        study=study,
        parameters=tuple(parameters),
        values=values,
        metrics=metrics.reshape(grids[0].shape),
        design=evaluate(study, study.batch(1)),
        threshold_db=float(threshold_db),
        seconds=seconds,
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
class Distribution:
    """One parameter's scatter: ``normal`` (relative standard deviation, truncated at
    +-4 sigma) or ``uniform`` over [low, high] (factors, or values for absolute parameters)."""

    parameter: Parameter
    kind: str  # "normal" | "uniform"
    low: float  # uniform: bounds; normal: mean - 4 sigma
    high: float
    sigma: float = 0.0

    def sample(self, rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
        if self.kind == "normal":
            z = np.clip(rng.standard_normal(shape), -TRUNCATE_SIGMA, TRUNCATE_SIGMA)
            return self.parameter.nominal + self.sigma * z
        return rng.uniform(self.low, self.high, shape)

    def describe(self) -> dict:
        if self.kind == "normal":
            return {"normal": self.sigma}
        return {"uniform": [self.low, self.high]}


def distribution(p: Parameter, *, normal: float | None = None, uniform=None) -> Distribution:
    """A :class:`Distribution` from a ``[sensitivity.scatter]`` entry."""
    if normal is not None:
        sigma = float(normal) * (p.nominal if p.relative else 1.0)
        return Distribution(
            p,
            "normal",
            p.nominal - TRUNCATE_SIGMA * sigma,
            p.nominal + TRUNCATE_SIGMA * sigma,
            sigma,
        )
    if isinstance(uniform, tuple | list):
        return Distribution(p, "uniform", float(uniform[0]), float(uniform[1]))
    w = float(uniform)
    return Distribution(p, "uniform", p.nominal * (1.0 - w), p.nominal * (1.0 + w))


def scatter_distributions(scatter: Any) -> list[Distribution]:
    """The distributions of a ``[sensitivity.scatter]`` section (``None``: none)."""
    if scatter is None:
        return []
    out = []
    for key in type(scatter).model_fields:
        entry = getattr(scatter, key)
        if entry is not None:
            out.append(distribution(PARAMETERS[key], normal=entry.normal, uniform=entry.uniform))
    return out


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
