"""Band limits and a real peak finder for receptance magnitudes (physics.md §2)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from dvatool.model.wheelset import TorsionModel


def band_edges(model: TorsionModel, mode_number: int) -> tuple[float, float]:
    """Attenuation band of a torsional mode. [rad/s]

    From the geometric mean of omega_k and the previous torsional mode (0.5 omega_k for the
    first) to the geometric mean of omega_k and the next one (2 omega_k for the last), as
    physics.md §2 defines it. The rigid-body mode is not a torsional mode.
    """
    torsional = np.sort(model.omega[model.mode_numbers > 0])
    wk = model.omega[model.mode_position(mode_number)]
    below = torsional[torsional < wk]
    above = torsional[torsional > wk]
    lo = np.sqrt(wk * below[-1]) if below.size else 0.5 * wk
    hi = np.sqrt(wk * above[0]) if above.size else 2.0 * wk
    return float(lo), float(hi)


def smallest_damping_ratio(
    model: TorsionModel, absorber_ratios: Iterable[float] = (), *, default: float = 1e-6
) -> float:
    """Smallest positive damping ratio among the torsional modes and the absorbers. [-]

    It spaces the log grid of a band-peak search (:func:`grid_points`): the narrowest peak
    present has a half-power bandwidth of about 2 zeta. The rigid-body mode has no peak and
    does not count.

    Parameters
    ----------
    model : the wheelset (its modal damping ratios).
    absorber_ratios : each absorber's damping as an equivalent ratio at its tuning (e.g.
        ``zeta + eta / 2``); a caller that will lower an absorber's damping passes the lowest
        value it will try. [-]
    default : returned when nothing is damped (no finite peak exists then; the value only
        bounds the grid). [-]
    """
    values = [
        float(z) for z, n in zip(model.damping_ratios, model.mode_numbers, strict=True) if n > 0
    ]
    values += [float(v) for v in absorber_ratios]
    positive = [v for v in values if v > 0]
    return min(positive) if positive else default


def grid_points(lo: float, hi: float, min_damping: float) -> int:
    """Points of a log grid over [lo, hi] fine enough to bracket a peak of damping ratio
    ``min_damping`` (at least four points per half-power bandwidth)."""
    zeta = max(float(min_damping), 1e-6)
    n = int(np.ceil(np.log(hi / lo) / (zeta / 2.0))) + 1
    n = int(np.clip(n, 400, 400_000))
    # even: the log-midpoint of a symmetric band (an undamped mode's exact resonance) is skipped
    return n + n % 2


def refine_max(
    fun: Callable[[float], float], lo: float, hi: float, x: float, y: float, *, xatol: float
) -> tuple[float, float]:
    """A grid maximum ``(x, y)`` refined on its bracket [lo, hi] (the neighbouring grid points)
    by bounded Brent on the scalar ``fun``: the refined ``(x, fun(x))`` when it is higher, else
    ``(x, y)`` as given. ``xatol`` in the units of x."""
    from scipy.optimize import minimize_scalar

    res = minimize_scalar(
        lambda t: -fun(t), bounds=(lo, hi), method="bounded", options={"xatol": xatol}
    )
    if np.isfinite(res.fun) and -res.fun > y:
        return float(res.x), float(-res.fun)
    return x, y


def golden_section_max(
    magnitude: Callable[[np.ndarray], np.ndarray],
    lo: np.ndarray,
    hi: np.ndarray,
    *,
    xtol: float = 1e-11,
) -> tuple[np.ndarray, np.ndarray]:
    """Maximise a unimodal function on many brackets [lo_i, hi_i] at once (golden section).

    All brackets advance together, one vectorised call of ``magnitude`` per iteration; the
    abscissa is log(omega), so ``xtol`` is a relative frequency tolerance. [-]

    Returns the abscissae and values of the maxima (arrays like ``lo``).
    """
    invphi = (np.sqrt(5.0) - 1.0) / 2.0
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    c = b - invphi * (b - a)
    d = a + invphi * (b - a)
    fc, fd = magnitude(np.exp(c)), magnitude(np.exp(d))
    n_iter = int(np.ceil(np.log(xtol / max(float(np.max(b - a)), xtol)) / np.log(invphi)))
    for _ in range(max(n_iter, 1)):
        left = fc > fd  # the maximum is in [a, d]
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        new_c = b - invphi * (b - a)
        new_d = a + invphi * (b - a)
        # reuse the kept interior point, evaluate the other
        c_next = np.where(left, new_c, d)
        d_next = np.where(left, c, new_d)
        f_new = magnitude(np.exp(np.where(left, new_c, new_d)))
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
        c, d = c_next, d_next
    x = np.where(fc > fd, c, d)
    return x, np.maximum(fc, fd)


@dataclass(frozen=True)
class BandPeaks:
    """The two peak measures of |R| on one band (physics.md §2).

    Attributes
    ----------
    band_omega, band_value : the band maximum, edges included. [rad/s], units of |R|
    resonance_omega, resonance_value : the resonance peak, the highest local maximum strictly
        inside the band; a band edge only when |R| has no interior maximum there. [rad/s]
    resonance_at_edge : the resonance peak is a band edge (no interior maximum).
    """

    band_omega: float
    band_value: float
    resonance_omega: float
    resonance_value: float
    resonance_at_edge: bool


def band_peaks(
    magnitude: Callable[[np.ndarray], np.ndarray],
    lo: float,
    hi: float,
    *,
    min_damping: float = 0.005,
    refine_within_db: float = 2.0,
) -> BandPeaks:
    """Band maximum and resonance peak of ``magnitude`` on [lo, hi] (physics.md §2).

    A logarithmic grid, spaced by the smallest damping ratio present, brackets every local
    maximum; each interior grid maximum within ``refine_within_db`` of the largest one is refined
    by golden-section search on log(omega) to a relative frequency tolerance of 1e-11, far inside
    0.01 dB. The resonance peak is the largest refined interior maximum (a band edge only when
    there is none); the band maximum is the larger of it and the edges.

    Parameters
    ----------
    magnitude : vectorised ``omega [rad/s] -> |R| (>= 0)``.
    lo, hi : band. [rad/s]
    min_damping : smallest damping ratio of the modes and absorbers in the band. [-]
    refine_within_db : interior maxima refined, relative to the largest on the grid. [dB]
    """
    x = np.linspace(np.log(lo), np.log(hi), grid_points(lo, hi, min_damping))
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.asarray(magnitude(np.exp(x)), dtype=float)
    if not np.all(np.isfinite(v)):
        raise FloatingPointError("receptance is not finite inside the band")
    edge = 0 if v[0] >= v[-1] else v.size - 1
    edge_x, edge_v = float(x[edge]), float(v[edge])
    interior = np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1
    if interior.size == 0:
        return BandPeaks(np.exp(edge_x), edge_v, np.exp(edge_x), edge_v, True)
    keep = interior[v[interior] >= v[interior].max() * 10 ** (-refine_within_db / 20)]
    xs, vs = golden_section_max(magnitude, x[keep - 1], x[keep + 1])
    # golden section returns the better of its last two points: never below the grid value
    vs = np.maximum(vs, v[keep])
    xs = np.where(vs > v[keep], xs, x[keep])
    i = int(np.argmax(vs))
    res_x, res_v = float(xs[i]), float(vs[i])
    band_x, band_v = (res_x, res_v) if res_v >= edge_v else (edge_x, edge_v)
    return BandPeaks(float(np.exp(band_x)), band_v, float(np.exp(res_x)), res_v, False)


def find_peak(
    magnitude: Callable[[np.ndarray], np.ndarray],
    lo: float,
    hi: float,
    *,
    min_damping: float = 0.005,
    refine_within_db: float = 2.0,
) -> tuple[float, float]:
    """Largest value of ``magnitude`` on [lo, hi], edges included (:func:`band_peaks`).

    Returns
    -------
    omega_peak [rad/s], peak magnitude (units of ``magnitude``).
    """
    p = band_peaks(magnitude, lo, hi, min_damping=min_damping, refine_within_db=refine_within_db)
    return p.band_omega, p.band_value


def find_resonance_peak(
    magnitude: Callable[[np.ndarray], np.ndarray],
    lo: float,
    hi: float,
    *,
    min_damping: float = 0.005,
) -> tuple[float, float]:
    """The resonance peak of ``magnitude`` on [lo, hi] (:func:`band_peaks`): the highest
    interior local maximum, a band edge only when there is none. [rad/s], units of |R|"""
    p = band_peaks(magnitude, lo, hi, min_damping=min_damping)
    return p.resonance_omega, p.resonance_value
