"""The studied wheelset, the parameters a mistuning study changes and their scatter (seed §3.5).

Each parameter changes one quantity of a designed wheelset (the absorbers of the studied mode,
or the host's studied mode) while every other quantity keeps its designed value. Parameters are
entries of :data:`PARAMETERS`; a new one is one more :class:`Parameter` whose ``apply`` maps its
values to the design arrays (:class:`dvatool.model.design_batch.DesignBatch`). A
:class:`Distribution` is one parameter's scatter for a Monte Carlo run. The sweeps, maps and
Monte Carlo runs themselves are in :mod:`dvatool.sensitivity.run`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from dvatool.design.absorber import Absorber, absorber_arrays
from dvatool.model.design_batch import DesignBatch, PeakSystem, note_varying, varying_columns
from dvatool.model.fastpeak import PoleSeeds, pole_seeds
from dvatool.model.wheelset import TWO_PI, TorsionModel
from dvatool.ring.mounted import RingSpring, modulus_parts
from dvatool.sensitivity.ringseeds import RingSeeds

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
    ring_seeds: RingSeeds | None = field(default=None, repr=False)  # rings: seeds over T

    def seeds_for(self, batch: DesignBatch) -> PoleSeeds:
        """The pole seeds of a batch: the nominal design's, or for a ring study the nominal
        design's at the known temperatures nearest to each design
        (:class:`dvatool.sensitivity.ringseeds.RingSeeds`)."""
        if self.ring_seeds is None or batch.temperature is None:
            return self.seeds
        return self.ring_seeds.for_batch(batch.temperature)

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
        """n copies of the nominal design. The host's modal data (n, n_modes) are read-only
        views of the nominal row (no memory per design, whatever the number of modes), noted
        as constant (:func:`dvatool.model.design_batch.note_varying`); a host parameter
        builds the array it scatters (:func:`_scale_host`)."""
        nominal, rows = self.nominal, np.zeros(n, dtype=int)
        host = {
            name: np.broadcast_to(getattr(nominal, name)[0], (n, self.model.n_modes))
            for name in ("natural_omega", "damping_ratio")
        }
        for values in host.values():
            note_varying(values, ())
        return DesignBatch(
            inertia=nominal.inertia[rows],
            stiffness=nominal.stiffness[rows],
            damping=nominal.damping[rows],
            loss_factor=nominal.loss_factor[rows],
            temperature=None if nominal.temperature is None else nominal.temperature[rows],
            **host,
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
    stations, inertia, stiffness, damping, loss_factor = absorber_arrays(model, absorbers)
    system = PeakSystem.from_model(model, model.station_index(station), stations)
    rings = springs is not None and any(sp is not None for sp in springs)
    if rings:
        if temperature is None:
            raise SensitivityError("ring springs need the design temperature")
        system = system.with_springs(tuple(springs))
    nominal = DesignBatch(
        inertia=inertia[None, :],
        stiffness=stiffness[None, :],
        damping=damping[None, :],
        loss_factor=loss_factor[None, :],
        natural_omega=np.asarray(model.omega, dtype=float)[None, :],
        damping_ratio=np.asarray(model.damping_ratios, dtype=float)[None, :],
        temperature=np.array([[float(temperature)]]) if rings else None,
    )
    seeds = pole_seeds(
        system,
        nominal,
        columns=_varied_columns(model, mode, perturbed, len(absorbers)),
        upto=_seed_window(model, mode),
    )
    return Study(
        model=model,
        station=station,
        absorbers=absorbers,
        mode=mode,
        perturbed=perturbed,
        system=system,
        nominal=nominal,
        seeds=seeds,
        temperature=float(temperature) if rings else None,
        note=note,
        ring_seeds=RingSeeds(system, nominal, seeds) if rings else None,
    )


def _varied_columns(model: TorsionModel, mode: int, perturbed: tuple[int, ...], n_abs: int):
    """Indices into the design vector (J, k, c, eta per absorber, omega_k, zeta_k per mode) of
    the quantities a study's parameters change: J, k, c of the perturbed absorbers and the
    studied mode's omega_k and zeta_k (:data:`PARAMETERS`; temperature acts through the ring
    springs, which do not use the seeds)."""
    k = model.mode_position(mode)
    nm = model.n_modes
    cols = [b * n_abs + a for b in range(3) for a in perturbed]
    return np.array(sorted(cols + [4 * n_abs + k, 4 * n_abs + nm + k]))


def _seed_window(model: TorsionModel, mode: int) -> float:
    """Poles that can matter to the studied mode's band lie below this [rad/s]: the band ends
    below the next torsional mode (or 2 omega_k for the highest), the frequency parameter
    cannot move the mode past its neighbours (:func:`check_values`), and the peak finder
    only follows poles within 1.25 times the band's top (:func:`band_peaks`); 1.5 times the
    next mode's frequency bounds all of that."""
    m = model
    k = m.mode_position(mode)
    above = [
        m.omega[i] for i in range(m.n_modes) if m.mode_numbers[i] > 0 and m.omega[i] > m.omega[k]
    ]
    top = min(above) if above else 2.0 * m.omega[k]
    return 1.5 * float(top)


def ring_study(
    config: Any,
    library: Any,
    mode: int | None = None,
    absorber: str | None = None,
    file: str = "<config>",
    rings: Any = None,
    station: str | None = None,
) -> tuple[Study, Any]:
    """A study of the REALISED rings of a config with ``[absorbers.ring]`` sections, at the
    response ``station`` (default: the first response station).

    The rings are sized by :func:`dvatool.ring.run.run_rings` (or given: ``rings``, the
    ``RingResult`` of this config and library that ``dvatool ring`` computed already); each
    ring absorber has the ring's inertia and the spring ``g G*(f, T)`` of its elastomer, the
    others their designed constant springs; the nominal point is the rings' design temperature.

    Returns
    -------
    (study, ring result)
    """
    from dvatool.design.schema import absorber_name
    from dvatool.ring.run import run_rings

    several = [
        absorber_name(a, i)
        for i, a in enumerate(config.absorbers)
        if a.ring is not None and a.ring.count > 1
    ]
    if several:
        # the study gives each absorber one spring; N rings of one absorber are N springs
        raise SensitivityError(
            f"absorber(s) {', '.join(several)} have count > 1 rings: the sensitivity study of "
            "multi-ring absorbers is not available (study each ring count = 1, or use "
            "dvatool ring's temperature sweep)"
        )
    if rings is None:
        rings = run_rings(config, library, file)
    absorbers = [m.absorber for m in rings.mounted]
    springs: list[RingSpring | None] = [None] * len(absorbers)
    for d in rings.designs:
        absorbers[d.index] = d.absorber
        w_a = TWO_PI * d.tuned_frequency_hz
        # G*(f_a, T_0) as the spring evaluates it: k*(omega_a, T_0) is the nominal k_a, c_a
        storage, loss = modulus_parts(d.ring.material, w_a, rings.temperature)
        springs[d.index] = RingSpring(d.ring.material, w_a, float(storage), float(loss))
    names = ", ".join(rings.mounted[d.index].absorber.name for d in rings.designs)
    note = (
        f"realised ring(s) {names} (sized by dvatool ring, not the equal-peak design): spring "
        f"g G*(f, T) of the elastomer, nominal point at the design temperature "
        f"{rings.temperature:g} degC"
    )
    study = make_study(
        rings.model,
        station or rings.station,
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
        before = getattr(batch, attribute)
        columns = np.array(before)  # writable (a study's batch holds read-only views)
        v = np.asarray(values, dtype=float)
        columns[:, study.mode_position] *= v if v.ndim == 1 else v[:, 0]
        varying = varying_columns(before)
        if varying is not None:  # only the studied mode's column changed
            note_varying(columns, [*varying, study.mode_position])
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
# Scatter: the distributions of a Monte Carlo run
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
