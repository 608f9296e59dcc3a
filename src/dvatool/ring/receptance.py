"""Receptance and band peaks with mounted rings, at one or many temperatures (physics.md §2).

The rolling receptance with each ring's spring ``g G*(f, T)`` (:func:`receptance_with_rings`)
and the resonance peak of a mode's band at every temperature in one vectorised call
(:func:`band_peaks`): the one definition of a ring's attenuation, shared by ``dvatool ring``,
the worst-case search and the sensitivity studies' checks.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dvatool.design.absorber import rolling_receptance_with
from dvatool.model.peaks import band_edges, grid_points, smallest_damping_ratio
from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TorsionModel
from dvatool.ring.mounted import Mounted, complex_modulus, tuned_frequencies_hz


def receptance_with_rings(
    model: TorsionModel,
    omega: np.ndarray,
    station: str,
    mounted: Sequence[Mounted],
    temperature: float,
) -> np.ndarray:
    """Rolling-direction receptance at ``station`` with frequency-dependent absorber springs.

    Like :func:`dvatool.model.receptance.rolling_receptance`, with each absorber's compliance
    ``1 / k*(omega) - 1 / (omega^2 J_a)`` (physics.md §2) and k* from the elastomer's G*(f, T)
    for a ring. [m/N]
    """
    return rolling_receptance_with(
        model,
        np.asarray(omega, dtype=float),
        station,
        [m.absorber for m in mounted],
        springs=[m.ring_spring(temperature) for m in mounted],
    )


ZOOM_REFINE_POINTS = 15  # points per bracket and call of the peak refinement (zoom_max)


def zoom_max(
    magnitude: Callable[[np.ndarray], np.ndarray],
    lo: np.ndarray,
    hi: np.ndarray,
    *,
    xtol: float = 1e-11,
    points: int = ZOOM_REFINE_POINTS,
) -> tuple[np.ndarray, np.ndarray]:
    """Maximise a unimodal function on many brackets [lo_i, hi_i] at once by zooming grids.

    Each call of ``magnitude`` evaluates ``points`` evenly spaced interior points of every
    bracket (``omega`` (n_brackets * points,), bracket-major; the abscissa is log omega, so
    ``xtol`` is a relative frequency tolerance [-]); each bracket is narrowed to the
    neighbours of its best point, by (points + 1) / 2 per call, until every bracket is
    narrower than ``xtol``. The maximum golden-section search finds (the same tolerance) in
    about a quarter of the calls: a refinement costs per call, not per point.

    Returns the abscissae and values of the best points evaluated (arrays like ``lo``).
    """
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    n = a.size
    best_x, best_v = 0.5 * (a + b), np.full(n, -np.inf)
    frac = np.arange(1, points + 1) / (points + 1)
    rows = np.arange(n)
    while True:
        xs = a[:, None] + (b - a)[:, None] * frac
        v = np.asarray(magnitude(np.exp(xs.ravel())), dtype=float).reshape(n, points)
        k = np.argmax(v, axis=1)
        top = v[rows, k]
        better = top > best_v
        best_x = np.where(better, xs[rows, k], best_x)
        best_v = np.where(better, top, best_v)
        a = np.where(k > 0, xs[rows, np.maximum(k - 1, 0)], a)
        b = np.where(k < points - 1, xs[rows, np.minimum(k + 1, points - 1)], b)
        if not n or float(np.max(b - a)) < xtol:
            return best_x, best_v


def _receptance_at(
    model: TorsionModel,
    omega: np.ndarray,
    station: str,
    mounted: Sequence[Mounted],
    temperature: np.ndarray,
    scales: Sequence[np.ndarray | float] | None = None,
) -> np.ndarray:
    """|R| at the points ``omega`` [rad/s] (n,), each at its ``temperature`` [degC] (n,), each
    ring's geometry factor its own or, with ``scales`` (one per absorber), per point [m^3].
    [m/N]"""
    factors = [m.geometry_factor for m in mounted] if scales is None else scales

    def spring(m: Mounted, g: np.ndarray | float) -> Spring | None:
        if m.material is None:
            return None
        material = m.material
        return lambda w: g * complex_modulus(material, w, temperature)

    r = rolling_receptance_with(
        model,
        omega,
        station,
        [m.absorber for m in mounted],
        springs=[spring(m, g) for m, g in zip(mounted, factors, strict=True)],
    )
    return np.abs(r)


def band_peaks(
    model: TorsionModel,
    station: str,
    mode: int,
    mounted: Sequence[Mounted],
    temperatures: Sequence[float] | np.ndarray,
    *,
    refine_within_db: float = 2.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Resonance peak of |R| in the mode's band (physics.md §2) with ``mounted``, at every
    temperature.

    :func:`dvatool.model.peaks.band_peaks`' resonance peak for all temperatures at once: one log
    grid (spaced by the smallest damping ratio present at any of the temperatures) evaluated for
    every temperature in one call; every interior local maximum within ``refine_within_db`` of
    its row's largest interior one refined by one vectorised search (:func:`zoom_max`); the largest
    kept, a band edge only for a row with no interior maximum.

    Parameters
    ----------
    model : the wheelset.
    station : response station.
    mode : torsional mode number.
    mounted : the absorbers installed.
    temperatures : (n_T,). [degC]

    Returns
    -------
    omega_peak (n_T,) [rad/s], peak |R| (n_T,) [m/N].
    """
    w, p = band_peaks_many(
        model, station, mode, [mounted], temperatures, refine_within_db=refine_within_db
    )
    return w[0], p[0]


def band_peaks_many(
    model: TorsionModel,
    station: str,
    mode: int,
    variants: Sequence[Sequence[Mounted]],
    temperatures: Sequence[float] | np.ndarray,
    *,
    refine_within_db: float = 2.0,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`band_peaks` of several sets of absorbers at every temperature, vectorised over
    both: the sets differ only in their rings' geometry factors g (the same absorbers, inertias
    and materials: the candidates of a worst-case search). Sets whose smallest damping ratio
    gives the same grid are evaluated together (one grid and one refinement for
    all their rows), so each set's peaks are exactly those of :func:`band_peaks` alone.

    Returns
    -------
    omega_peak (n_sets, n_T) [rad/s], peak |R| (n_sets, n_T) [m/N].
    """
    temps = np.atleast_1d(np.asarray(temperatures, dtype=float))
    lo, hi = band_edges(model, mode)
    # the smallest damping present at any of the temperatures (each ring's tuning found for
    # all of them at once)
    unique = np.unique(temps)
    sizes = [
        grid_points(lo, hi, smallest_damping_ratio(model, ratios))
        for ratios in _damping_ratios(variants, unique)
    ]
    omega = np.empty((len(variants), temps.size))
    peak = np.empty((len(variants), temps.size))
    for size in dict.fromkeys(sizes):
        idx = [i for i, n in enumerate(sizes) if n == size]
        x = np.linspace(np.log(lo), np.log(hi), size)
        w, p = _peaks_on_grid(
            model, station, [variants[i] for i in idx], temps, x, refine_within_db
        )
        omega[idx], peak[idx] = w, p
    return omega, peak


def _damping_ratios(variants: Sequence[Sequence[Mounted]], temps: np.ndarray) -> list[list[float]]:
    """Every set's absorbers' equivalent damping ratios at every temperature [degC] [-]
    (:meth:`~dvatool.ring.mounted.Mounted.equivalent_damping_ratios`); the rings at one
    position of every set (the same elastomer and inertia, only g differs) tuned for all the
    sets at once (:func:`~dvatool.ring.mounted.tuned_frequencies_hz`, elementwise the same
    values)."""
    if len({len(ms) for ms in variants}) > 1:
        return [
            [float(z) for m in ms for z in m.equivalent_damping_ratios(temps)] for ms in variants
        ]
    out: list[list[float]] = [[] for _ in variants]
    for k in range(len(variants[0])):
        column = [ms[k] for ms in variants]
        first = column[0]
        material = first.material
        if (
            len(column) > 1
            and material is not None
            and all(m.material is material and m.inertia == first.inertia for m in column)
        ):
            g = np.array([m.geometry_factor for m in column])[:, None]
            f = tuned_frequencies_hz(g, first.inertia, material, temps[None, :])
            z = 0.5 * np.asarray(material.loss_factor(f, temps[None, :]), dtype=float)
        else:
            z = np.array([m.equivalent_damping_ratios(temps) for m in column])
        for v in range(len(variants)):
            out[v].extend(float(x) for x in z[v])
    return out


def _peaks_on_grid(
    model: TorsionModel,
    station: str,
    variants: Sequence[Sequence[Mounted]],
    temps: np.ndarray,
    x: np.ndarray,
    refine_within_db: float,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`band_peaks_many` of sets sharing the log grid ``x``: rows (set, temperature),
    set-major. [rad/s], [m/N], each (n_sets, n_T)"""
    base = variants[0]
    n_v, n_t, n_x = len(variants), temps.size, x.size
    n_rows = n_v * n_t
    row_temps = np.tile(temps, n_v)
    # per row, each absorber's geometry factor (the set's)
    row_g = [
        np.repeat(np.array([ms[k].geometry_factor for ms in variants]), n_t)
        for k in range(len(base))
    ]
    with np.errstate(divide="ignore", invalid="ignore"):
        v = _receptance_at(
            model,
            np.tile(np.exp(x), n_rows),
            station,
            base,
            np.repeat(row_temps, n_x),
            [np.repeat(g, n_x) for g in row_g],
        ).reshape(n_rows, n_x)
    if not np.all(np.isfinite(v)):
        raise FloatingPointError("receptance is not finite inside the band")
    # rows without an interior maximum: the higher band edge
    edge = np.where(v[:, 0] >= v[:, -1], 0, n_x - 1)
    best_x, best_v = x[edge], v[np.arange(n_rows), edge]
    inner = (v[:, 1:-1] > v[:, :-2]) & (v[:, 1:-1] >= v[:, 2:])
    inner_v = np.where(inner, v[:, 1:-1], -np.inf)
    top = inner_v.max(axis=1)
    inner &= inner_v >= top[:, None] * 10 ** (-refine_within_db / 20)
    rows, cols = np.nonzero(inner)
    cols = cols + 1
    if rows.size:
        # every bracket's points side by side: (bracket, point), bracket-major
        t_rows = np.repeat(row_temps[rows], ZOOM_REFINE_POINTS)
        g_rows = [np.repeat(g[rows], ZOOM_REFINE_POINTS) for g in row_g]
        xs, vs = zoom_max(
            lambda w: _receptance_at(model, w, station, base, t_rows, g_rows),
            x[cols - 1],
            x[cols + 1],
        )
        # the zoom returns the best point it evaluated: never below the grid value
        grid_v = v[rows, cols]
        xs = np.where(vs > grid_v, xs, x[cols])
        vs = np.maximum(vs, grid_v)
        order = np.lexsort((vs, rows))  # per row, its largest refined maximum last
        last = np.r_[rows[order][1:] != rows[order][:-1], True]
        r_best, x_best, v_best = rows[order][last], xs[order][last], vs[order][last]
        best_x[r_best] = x_best
        best_v[r_best] = v_best
    return np.exp(best_x).reshape(n_v, n_t), best_v.reshape(n_v, n_t)


def band_peak(
    model: TorsionModel,
    station: str,
    mode: int,
    mounted: Sequence[Mounted],
    temperature: float,
) -> tuple[float, float]:
    """Resonance peak of |R| in the mode's band (physics.md §2: the highest local maximum inside
    the band, an edge only when there is none) with ``mounted``. [rad/s], [m/N]

    :func:`band_peaks` at one temperature (one definition of the ring's peak).
    """
    w, p = band_peaks(model, station, mode, mounted, [temperature])
    return float(w[0]), float(p[0])


def attenuation_db(
    model: TorsionModel,
    station: str,
    mode: int,
    mounted: Sequence[Mounted],
    temperature: float,
) -> float:
    """20 log10(band peak without / with ``mounted``) (physics.md §2). [dB]"""
    _, p0 = band_peak(model, station, mode, (), temperature)
    _, p1 = band_peak(model, station, mode, mounted, temperature)
    return float(20.0 * np.log10(p0 / p1))
