"""Torsional dynamic vibration absorbers: equal-peak design and evaluation on the model.

Equal-peak (Den Hartog) tuning is seed Eqs. 1-2; the attenuation is physics.md §2's definition
(band maxima of the rolling-direction receptance at the response station, all absorbers on).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from dvatool.model.peaks import band_edges, find_peak, smallest_damping_ratio
from dvatool.model.receptance import Spring, rolling_receptance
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
class Absorber:
    """One absorber on the axle: inertia on a Kelvin-Voigt (or hysteretic) spring.

    Attributes (SI): inertia [kg m^2], stiffness [N m/rad], damping [N m s/rad],
    loss_factor [-] (hysteretic part, 0 for pure Kelvin-Voigt).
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
    extra: dict = field(default_factory=dict, compare=False)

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


@dataclass(frozen=True)
class ModeAttenuation:
    """Band peaks of |R| without and with absorbers for one torsional mode (SI, Hz)."""

    mode: int
    frequency_hz: float
    damping_ratio: float
    band_hz: tuple[float, float]
    peak_without: float
    peak_frequency_without_hz: float
    peak_with: float
    peak_frequency_with_hz: float

    @property
    def attenuation_db(self) -> float:
        """20 log10(peak without / peak with). [dB]"""
        return float(20.0 * np.log10(self.peak_without / self.peak_with))


def mode_attenuation(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    mode_number: int,
    station: str,
    *,
    springs: Sequence[Spring | None] | None = None,
) -> ModeAttenuation:
    """Attenuation of one mode by all ``absorbers`` together (physics.md §2).

    ``springs`` as in :func:`rolling_receptance_with`; an absorber with a spring should carry
    its stiffness and damping at its tuning (they set the peak finder's grid).
    """
    lo, hi = band_edges(model, mode_number)
    zmin = smallest_damping_ratio(model, [a.equivalent_damping_ratio for a in absorbers])
    w0, p0 = find_peak(
        lambda w: np.abs(rolling_receptance_with(model, w, station, ())), lo, hi, min_damping=zmin
    )
    w1, p1 = find_peak(
        lambda w: np.abs(rolling_receptance_with(model, w, station, absorbers, springs=springs)),
        lo,
        hi,
        min_damping=zmin,
    )
    k = model.mode_position(mode_number)
    return ModeAttenuation(
        mode=mode_number,
        frequency_hz=float(model.frequencies_hz[k]),
        damping_ratio=float(model.damping_ratios[k]),
        band_hz=(lo / TWO_PI, hi / TWO_PI),
        peak_without=p0,
        peak_frequency_without_hz=w0 / TWO_PI,
        peak_with=p1,
        peak_frequency_with_hz=w1 / TWO_PI,
    )
