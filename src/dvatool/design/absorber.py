"""Torsional dynamic vibration absorbers: equal-peak design and evaluation on the model.

Equal-peak (Den Hartog) tuning is seed Eqs. 1-2; the attenuation is physics.md §2's definition
(resonance peaks of the rolling-direction receptance at each response station, all absorbers
on; the band maxima beside them).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Literal

import numpy as np

from dvatool.model.peaks import BandPeaks, band_edges, band_peaks, smallest_damping_ratio
from dvatool.model.receptance import Spring, rolling_receptance, rolling_receptance_function
from dvatool.model.wheelset import TWO_PI, TorsionModel


def equal_peak_tuning(inertia_ratio: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """Den Hartog's equal-peak frequency ratio and damping ratio (seed Eqs. 1-2).

    ``beta = omega_a / omega_k = 1 / (1 + lambda)`` and
    ``zeta_opt = sqrt(3 lambda / (8 (1 + lambda)))``.

    Parameters
    ----------
    inertia_ratio : lambda = J_a / m. [-]

    Returns
    -------
    beta [-], zeta_opt [-] (arrays of the input's shape).
    """
    lam = np.asarray(inertia_ratio, dtype=float)
    return 1.0 / (1.0 + lam), np.sqrt(3.0 * lam / (8.0 * (1.0 + lam)))


def equal_peak_design(
    effective_inertia: np.ndarray | float,
    mode_frequency_hz: np.ndarray | float,
    inertia_ratio: np.ndarray | float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Absorber inertia, stiffness and damping by the equal-peak rule (seed Eqs. 1-2).

    ``J_a = lambda m``, ``omega_a = beta omega_k``, ``k_a = J_a omega_a^2``,
    ``c_a = 2 zeta_opt omega_a J_a`` (physics.md §2). Vectorised over all arguments.

    Parameters
    ----------
    effective_inertia : m, the mode's inertia seen from the station. [kg m^2]
    mode_frequency_hz : f_k, the targeted mode's natural frequency. [Hz]
    inertia_ratio : lambda. [-]

    Returns
    -------
    inertia J_a [kg m^2], stiffness k_a [N m/rad], damping c_a [N m s/rad].
    """
    beta, zeta = equal_peak_tuning(inertia_ratio)
    inertia = np.asarray(inertia_ratio, dtype=float) * np.asarray(effective_inertia, dtype=float)
    omega_a = beta * TWO_PI * np.asarray(mode_frequency_hz, dtype=float)
    return inertia, inertia * omega_a**2, 2.0 * zeta * omega_a * inertia


@dataclass(frozen=True)
class Robustness:
    """A robust design against host frequency scatter: its attenuation on the nominal host and
    on the worst host when every torsional frequency is scaled by s in [1 - delta, 1 + delta]
    (seed §3.5), the equal-peak start's worst case beside it. [-], [dB]"""

    frequency_scatter: float  # delta [-]
    attenuation_nominal_db: float | None  # None: an undamped host (no finite peak without)
    attenuation_worst_db: float | None
    attenuation_worst_equal_peak_db: float | None


@dataclass(frozen=True)
class MaterialComparison:
    """A material-constrained absorber against the unconstrained H-infinity optimum of the same
    inertia (physics.md §3: the equal-peak optimum needs eta = 2 zeta_opt).

    Attributes
    ----------
    loss_factor_given : eta = Im k* / Re k* of the absorber at its tuning. [-]
    loss_factor_needed : 2 zeta of the unconstrained optimum. [-]
    attenuation_unconstrained_db : that optimum's attenuation of the absorber's mode. [dB]
    attenuation_lost_db : it minus the given absorber's. [dB]
    """

    loss_factor_given: float
    loss_factor_needed: float
    attenuation_unconstrained_db: float | None  # None: an undamped host
    attenuation_lost_db: float | None


@dataclass(frozen=True)
class Optimisation:
    """How an optimised absorber was found and what it gains over its equal-peak start
    (:func:`dvatool.design.optimise.optimise_absorbers`).

    Attributes
    ----------
    criterion : "peak" (h-infinity, loss-factor) or "h2".
    objective : the minimised measure, worst over the host scatter and the response stations:
        the resonance peak of |R| (physics.md §2) [m/N] for a peak, ``int |R|^2 d omega``
        [(m/N)^2 rad/s] for H2.
    objective_db, objective_equal_peak_db : the criterion in dB re the wheelset without
        absorbers (re 1 m/N for an undamped targeted mode), optimised and at the equal-peak
        start. [dB]
    converged : the search reached a minimum inside its bounds.
    evaluations : objective evaluations spent (one-by-one pass and joint polish).
    joint : the absorbers were polished together.
    convergence_message : why the search did not converge ("" when it did).
    attenuation_db, attenuation_equal_peak_db : physics.md §2's attenuation of the absorber's
        mode (worst response station), all absorbers installed, optimised and at the start;
        None for an undamped host. [dB]
    robust : the worst case under host frequency scatter (robust goals only).
    damping_model : the material spring's model ("loss-factor" goals only).
    comparison : against the unconstrained optimum ("loss-factor" goals, when compared).
    """

    criterion: Literal["peak", "h2"]
    objective: float
    objective_db: float
    objective_equal_peak_db: float
    converged: bool
    evaluations: int
    joint: bool
    attenuation_db: float | None
    attenuation_equal_peak_db: float | None
    convergence_message: str = ""
    robust: Robustness | None = None
    damping_model: str | None = None
    comparison: MaterialComparison | None = None

    @property
    def attenuation_gain_db(self) -> float | None:
        """Attenuation gained over the equal-peak start (None for an undamped host). [dB]"""
        if self.attenuation_db is None or self.attenuation_equal_peak_db is None:
            return None
        return self.attenuation_db - self.attenuation_equal_peak_db

    def record(self) -> dict[str, Any]:
        """The flat record of the absorber's JSON and tables (SI, dB)."""
        out: dict[str, Any] = {
            # peak criteria: |R| in m/N; h2: int |R|^2 d omega in (m/N)^2 rad/s
            f"objective_{self.criterion}": self.objective,
            "objective_db": self.objective_db,
            "objective_equal_peak_db": self.objective_equal_peak_db,
            "converged": self.converged,
            "evaluations": self.evaluations,
            "joint": self.joint,
        }
        if not self.converged:
            out["convergence_message"] = self.convergence_message
        out["attenuation_db"] = self.attenuation_db
        out["attenuation_equal_peak_db"] = self.attenuation_equal_peak_db
        out["attenuation_gain_db"] = self.attenuation_gain_db
        if self.robust is not None:
            out.update(asdict(self.robust))
        if self.damping_model is not None:
            out["damping_model"] = self.damping_model
        if self.comparison is not None:
            out.update(asdict(self.comparison))
        return out


@dataclass(frozen=True)
class Absorber:
    """One absorber on the axle: inertia on a Kelvin-Voigt (or hysteretic) spring.

    Attributes (SI): inertia [kg m^2], stiffness [N m/rad], damping [N m s/rad],
    loss_factor [-] (hysteretic part, 0 for pure Kelvin-Voigt); ``optimisation``: how an
    optimised absorber was found (None for equal-peak and given designs).
    """

    name: str
    mode: int
    station: str
    method: str
    inertia: float
    stiffness: float
    damping: float
    loss_factor: float = 0.0
    effective_inertia: float = float("nan")
    optimisation: Optimisation | None = field(default=None, compare=False)

    @property
    def tuned_frequency_hz(self) -> float:
        """Absorber frequency with the axle held fixed, sqrt(k_a / J_a) / 2 pi. [Hz]"""
        return float(np.sqrt(self.stiffness / self.inertia) / TWO_PI)

    @property
    def inertia_ratio(self) -> float:
        """lambda = J_a / m. [-]"""
        return float(self.inertia / self.effective_inertia)

    @property
    def damping_ratio(self) -> float:
        """zeta = c_a / (2 omega_a J_a), seed §3.2 (viscous part only). [-]"""
        return float(self.damping / (2.0 * TWO_PI * self.tuned_frequency_hz * self.inertia))

    @property
    def equivalent_damping_ratio(self) -> float:
        """Viscous plus hysteretic damping as a ratio at the tuning, zeta + eta / 2. [-]"""
        return self.damping_ratio + 0.5 * self.loss_factor

    def with_parameters(self, **changes: float) -> Absorber:
        return replace(self, **changes)


def absorber_arrays(
    model: TorsionModel, absorbers: Sequence[Absorber]
) -> tuple[list[int], np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Station indices and parameter arrays (J, k, c, eta) of a set of absorbers."""
    stations = [model.station_index(a.station) for a in absorbers]
    return (
        stations,
        np.array([a.inertia for a in absorbers], dtype=float),
        np.array([a.stiffness for a in absorbers], dtype=float),
        np.array([a.damping for a in absorbers], dtype=float),
        np.array([a.loss_factor for a in absorbers], dtype=float),
    )


def rolling_receptance_with(
    model: TorsionModel,
    omega: np.ndarray,
    station: str,
    absorbers: Sequence[Absorber],
    *,
    springs: Sequence[Spring | None] | None = None,
) -> np.ndarray:
    """Rolling-direction receptance at ``station`` with ``absorbers`` installed. [m/N]

    ``springs`` (one per absorber, or None) replaces an absorber's ``k_a (1 + j eta) + j omega
    c_a`` by a frequency-dependent spring (:func:`dvatool.model.receptance.absorber_compliance`).
    """
    d, ja, ka, ca, eta = absorber_arrays(model, absorbers)
    return rolling_receptance(
        model, omega, model.station_index(station), d, ja, ka, ca, eta, springs=springs
    )


UNDAMPED_HOST = "the host is undamped: its peak is unbounded"


@dataclass(frozen=True)
class ModeAttenuation:
    """Peaks of |R| without and with absorbers for one torsional mode at one response station
    (SI, Hz; physics.md §2).

    ``peak_without``/``peak_with`` are the resonance peaks: the highest local maximum of |R|
    inside the mode's band (a band edge only when there is none, ``*_at_edge``); the
    ``band_max_*`` fields are the band maxima, edges included. An undamped targeted mode has no
    finite peak without absorbers: ``peak_without`` is inf at its natural frequency and the
    attenuations are None, with the reason in ``note``.
    """

    mode: int
    frequency_hz: float
    damping_ratio: float
    band_hz: tuple[float, float]
    peak_without: float
    peak_frequency_without_hz: float
    peak_with: float
    peak_frequency_with_hz: float
    station: str = ""
    band_max_without: float = float("nan")
    band_max_frequency_without_hz: float = float("nan")
    band_max_with: float = float("nan")
    band_max_frequency_with_hz: float = float("nan")
    peak_without_at_edge: bool = False
    peak_with_at_edge: bool = False

    @property
    def note(self) -> str:
        """Why the attenuation is not given ("" when it is)."""
        return UNDAMPED_HOST if not np.isfinite(self.peak_without) else ""

    @property
    def attenuation_db(self) -> float | None:
        """20 log10(resonance peak without / with), seed Table 1's meaning; None for an
        undamped host. [dB]"""
        if self.note:
            return None
        return _ratio_db(self.peak_without, self.peak_with)

    @property
    def band_max_attenuation_db(self) -> float | None:
        """20 log10(band maximum without / with), edges included; None for an undamped host.
        [dB]"""
        if self.note:
            return None
        return _ratio_db(self.band_max_without, self.band_max_with)


def _ratio_db(without: float, with_absorbers: float) -> float:
    """20 log10(without / with) [dB]; nan or inf (not an exception) for zero peaks, which
    :func:`dvatool.design.run.run_design` then reports."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return float(20.0 * np.log10(np.float64(without) / np.float64(with_absorbers)))


def mode_attenuation(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    mode_number: int,
    station: str,
    *,
    springs: Sequence[Spring | None] | None = None,
) -> ModeAttenuation:
    """Attenuation of one mode at one response station by all ``absorbers`` together
    (physics.md §2): resonance peaks and band maxima, without and with absorbers.

    ``springs`` as in :func:`rolling_receptance_with`; an absorber with a spring should carry
    its stiffness and damping at its tuning (they set the peak finder's grid). An undamped
    targeted mode is not searched without absorbers (its peak is unbounded).
    """
    lo, hi = band_edges(model, mode_number)
    k = model.mode_position(mode_number)
    zmin = smallest_damping_ratio(model, [a.equivalent_damping_ratio for a in absorbers])
    host = (_model_key(model), station, lo, hi, zmin)
    with_abs = _memo_peaks(
        None
        if springs is not None and any(s is not None for s in springs)
        else (host, _parameters(absorbers)),
        _magnitude(model, station, absorbers, springs),
        lo,
        hi,
        zmin,
    )
    if model.damping_ratios[k] > 0.0:
        without = _memo_peaks(
            (host, ()),
            _magnitude(model, station, (), None),
            lo,
            hi,
            zmin,
        )
    else:
        wk = float(model.omega[k])
        without = BandPeaks(wk, float("inf"), wk, float("inf"), False)
    return ModeAttenuation(
        mode=mode_number,
        frequency_hz=float(model.frequencies_hz[k]),
        damping_ratio=float(model.damping_ratios[k]),
        band_hz=(lo / TWO_PI, hi / TWO_PI),
        peak_without=without.resonance_value,
        peak_frequency_without_hz=without.resonance_omega / TWO_PI,
        peak_with=with_abs.resonance_value,
        peak_frequency_with_hz=with_abs.resonance_omega / TWO_PI,
        station=station,
        band_max_without=without.band_value,
        band_max_frequency_without_hz=without.band_omega / TWO_PI,
        band_max_with=with_abs.band_value,
        band_max_frequency_with_hz=with_abs.band_omega / TWO_PI,
        peak_without_at_edge=without.resonance_at_edge,
        peak_with_at_edge=with_abs.resonance_at_edge,
    )


def _magnitude(
    model: TorsionModel,
    station: str,
    absorbers: Sequence[Absorber],
    springs: Sequence[Spring | None] | None,
) -> Any:
    """``omega [rad/s] -> |R| [m/N]`` of :func:`rolling_receptance_with`, prepared once for
    the peak finder's many calls on its first (the same arithmetic)."""
    prepared: list[Any] = []

    def magnitude(w: np.ndarray) -> np.ndarray:
        if not prepared:
            d, ja, ka, ca, eta = absorber_arrays(model, absorbers)
            prepared.append(
                rolling_receptance_function(
                    model, model.station_index(station), d, ja, ka, ca, eta, springs=springs
                )
            )
        return np.abs(prepared[0](w))

    return magnitude


_PEAKS: dict[tuple, BandPeaks] = {}
PEAKS_KEPT = 4096  # band peaks remembered by :func:`mode_attenuation` (then forgotten)


def _model_key(model: TorsionModel) -> tuple:
    """What the receptance of :func:`rolling_receptance` reads from a model, as a key."""
    return (
        model.frequencies_hz.tobytes(),
        model.damping_ratios.tobytes(),
        model.modal_inertias.tobytes(),
        model.shapes.tobytes(),
        model.shapes.shape,
        model.stations,
        float(model.rolling_radius),
    )


def _parameters(absorbers: Sequence[Absorber]) -> tuple:
    return tuple(
        (a.station, float(a.inertia), float(a.stiffness), float(a.damping), float(a.loss_factor))
        for a in absorbers
    )


def _memo_peaks(
    key: tuple | None,
    magnitude: Any,
    lo: float,
    hi: float,
    zmin: float,
) -> BandPeaks:
    """:func:`~dvatool.model.peaks.band_peaks` of ``magnitude`` on [lo, hi], remembered by
    ``key`` (the model's receptance data, the station, the band, the grid's damping and the
    absorbers' parameters; None: not remembered, e.g. frequency-dependent springs): a design
    is evaluated more than once (an optimisation's record and the design's attenuation, every
    candidate of ``dvatool place`` against the same wheelset without absorbers), and the
    answer is a function of the key alone."""
    if key is None:
        return band_peaks(magnitude, lo, hi, min_damping=zmin)
    found = _PEAKS.get(key)
    if found is None:
        found = band_peaks(magnitude, lo, hi, min_damping=zmin)
        if len(_PEAKS) >= PEAKS_KEPT:
            _PEAKS.clear()
        _PEAKS[key] = found
    return found


def worst_station(per_station: Sequence[ModeAttenuation]) -> ModeAttenuation:
    """The station's figures with the smallest attenuation (the first of equal ones; an
    attenuation that is not given, None, counts as the worst)."""

    def key(m: ModeAttenuation) -> float:
        a = m.attenuation_db
        return -np.inf if a is None or np.isnan(a) else a

    return min(per_station, key=key)


def stations_of(station: str | Sequence[str]) -> list[str]:
    """A response station or a list of them, as a list."""
    return [station] if isinstance(station, str) else list(station)


def worst_attenuation(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    mode_number: int,
    stations: str | Sequence[str],
    *,
    springs: Sequence[Spring | None] | None = None,
) -> ModeAttenuation:
    """:func:`mode_attenuation` at each response station, the worst of them."""
    return worst_station(
        [
            mode_attenuation(model, absorbers, mode_number, s, springs=springs)
            for s in stations_of(stations)
        ]
    )
