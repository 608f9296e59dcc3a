"""Band peaks of the rolling-direction receptance for many designs at once (physics.md §2).

A dense frequency grid per design costs thousands of receptance evaluations. Here each peak is
found from the coupled system's poles instead: every local maximum of |R(omega)| on the real
axis lies near the real part of a pole, so a peak is located by starting a safeguarded Newton
iteration on ``log |R|^2`` there (:func:`refine_maxima`), with R, R' and R'' evaluated
analytically (:mod:`dvatool.model.batch_receptance`; a handful of evaluations per peak). Poles
come from the eigenvalues of the state-space (companion) form of host modes plus absorbers, or -
much cheaper, for scattered designs around a nominal one - by Newton's method on ``1 / R``
started from the nominal design's poles (:func:`pole_seeds`), with the eigenvalue path as a
fallback for every design where that tracking is not conclusive (:mod:`dvatool.model.poles`).
All functions are vectorised over designs (leading axis); angular frequency in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from dvatool.model.batch_receptance import ReceptanceKernel
from dvatool.model.complexmath import reciprocal
from dvatool.model.design_batch import (
    VECTOR_FIELDS,
    DesignBatch,
    PeakSystem,
    batch_from_vector,
    column_extremes,
    design_vector,
    varying_columns,
)
from dvatool.model.poles import (
    coupled_poles,
    exact_poles,
    host_poles,
    own_tuning_batch,
    pole_jacobian,
    poles_near_band,
    positive_frequency_poles,
    reduced_coupled_poles,
    replace_rows,
    track_poles,
)


@dataclass(frozen=True)
class BandPeak:
    """Band maxima of |R| for n designs: value [m/N] and frequency [rad/s]; ``exact_poles``
    counts the designs whose poles came from the eigenvalue fallback."""

    magnitude: np.ndarray
    omega: np.ndarray
    exact_poles: int = 0


@dataclass(frozen=True)
class PoleSeeds:
    """A nominal design's positive-frequency poles and their first derivatives with respect
    to every design quantity: the predictor ``p ~ p0 + (x - x0) @ jacobian``. ``offsets``:
    where the nominal's local maximum of |R| near each pole lies, ``(f_peak - Re p) / |Im p|``
    (a better start for the peak search of a nearby design than Re p itself). ``peaks`` and
    ``peak_jacobian`` predict that maximum linearly, for the design quantities listed in
    ``peak_columns`` only (the ones a study varies)."""

    poles: np.ndarray  # (m,) [rad/s]
    vector: np.ndarray  # (q,) x0
    jacobian: np.ndarray  # (q, m)
    offsets: np.ndarray | None = None  # (m,) [-]
    peaks: np.ndarray | None = None  # (m,) nominal local maximum near each pole [rad/s]
    peak_jacobian: np.ndarray | None = None  # (len(peak_columns), m); NaN: not predicted
    peak_columns: np.ndarray | None = None  # indices into x of peak_jacobian's rows

    def _changes(self, batch: DesignBatch) -> tuple[np.ndarray, np.ndarray]:
        """The design quantities that differ from the nominal (indices into x) and their
        changes (n, len(used)), without building the whole (n, q) design vector; of host
        modal data whose varying columns are known (:func:`note_varying`), only those
        columns and row 0 are read."""
        used: list[int] = []
        blocks: list[np.ndarray] = []
        start = 0
        for name in VECTOR_FIELDS:
            values = getattr(batch, name)
            width = values.shape[1]
            x0 = self.vector[start : start + width]
            cols = varying_columns(values) if len(values) else None
            if cols is None:
                moved = np.flatnonzero(np.any(values != x0, axis=0))
            else:  # the other columns are row 0's in every row
                differs = values[0] != x0
                if cols.size:
                    differs[cols] = np.any(values[:, cols] != x0[cols], axis=0)
                moved = np.flatnonzero(differs)
            if moved.size:
                used.extend(start + moved)
                blocks.append(values[:, moved] - x0[moved])
            start += width
        dx = np.concatenate(blocks, axis=1) if blocks else np.zeros((len(batch), 0))
        return np.asarray(used, dtype=int), dx

    def predict_peaks(self, batch: DesignBatch) -> np.ndarray | None:
        """Linear prediction of each pole's local maximum of |R| for every design (n, m)
        (NaN where the nominal maximum is not this pole's own); None without peak data or
        when the batch varies a quantity without a peak derivative."""
        if self.peaks is None or self.peak_jacobian is None:
            return None
        used, dx = self._changes(batch)
        if used.size == 0:
            return np.broadcast_to(self.peaks, (len(batch), self.peaks.size)).copy()
        columns = np.arange(self.vector.size) if self.peak_columns is None else self.peak_columns
        rows = np.searchsorted(columns, used)
        if np.any(rows >= columns.size) or np.any(
            columns[np.minimum(rows, columns.size - 1)] != used
        ):
            return None
        return self.peaks + dx @ self.peak_jacobian[rows]

    def predict(self, batch: DesignBatch) -> np.ndarray:
        used, dx = self._changes(batch)
        if used.size == 0:
            return np.broadcast_to(self.poles, (len(batch), self.poles.size)).copy()
        return self.poles + dx @ self.jacobian[used]


def pole_seeds(
    system: PeakSystem,
    nominal: DesignBatch,
    *,
    columns: np.ndarray | None = None,
    upto: float | None = None,
) -> PoleSeeds:
    """Poles of a one-row ``nominal`` batch and their derivatives.

    The poles: every positive-frequency pole (the full eigenproblem, :func:`coupled_poles`),
    or with ``upto`` [rad/s] those with Re p <= upto only, from an eigenproblem of the modes
    below 3 upto polished to the exact poles of the full model
    (:func:`~dvatool.model.poles.reduced_coupled_poles`). Their derivatives with respect to
    every design quantity in closed form (:func:`~dvatool.model.poles.pole_jacobian`).
    The peak predictor (each pole's nominal local maximum and its derivatives, by finite
    differences of :func:`refine_maxima`) for the design quantities ``columns`` (indices into
    :func:`~dvatool.model.design_batch.design_vector`; default all), the ones a study varies.
    Cost: one reduced eigenproblem plus O(len(columns) n_modes) receptance evaluations per
    pole, linear in the model size.
    """
    scale = float(np.max(nominal.natural_omega))
    if upto is None:
        p0 = positive_frequency_poles(coupled_poles(system, nominal), scale)[0]
        p0 = p0[np.isfinite(p0)]
    else:
        p0 = reduced_coupled_poles(system, nominal, upto)[0]
        p0 = p0[np.isfinite(p0)]
    x0 = design_vector(nominal)[0]
    q = x0.size
    jac = pole_jacobian(system, nominal, p0)
    columns = np.arange(q) if columns is None else np.unique(np.asarray(columns, dtype=int))
    width = np.abs(p0.imag)
    offsets = np.zeros(p0.size)
    peaks = np.full(p0.size, np.nan)
    peak_jac = np.full((columns.size, p0.size), np.nan)
    # the peak predictor's finite-difference step: large enough against the (1e-13-converged)
    # peak location's noise, small enough for a linear model
    hp = 1e-4 * np.where(x0[columns] != 0.0, np.abs(x0[columns]), 1.0)
    shifted = np.repeat(x0[None, :], columns.size + 1, axis=0)
    shifted[1 + np.arange(columns.size), columns] += hp
    both = batch_from_vector(shifted, system.n_absorbers, system.n_modes)
    if nominal.temperature is not None:
        both = replace(both, temperature=np.repeat(nominal.temperature, columns.size + 1, axis=0))
    count = columns.size + 1
    for j in range(p0.size):
        lo = max(p0[j].real - 4.0 * width[j], 1e-3 * p0[j].real)
        hi = p0[j].real + 4.0 * width[j]
        start = np.broadcast_to(p0[None, j : j + 1], (count, 1))
        found = refine_maxima(
            system, both, np.full(count, lo), np.full(count, hi), start, iterations=40, tol=1e-13
        )
        offset = (found.omega[0] - p0[j].real) / width[j]
        # only a maximum within half a bandwidth belongs to this pole for sure (further away
        # it may be a neighbour's, and would send nearby designs to the wrong peak)
        if abs(offset) <= 0.5:
            offsets[j] = offset
            interior = np.all((found.omega > lo) & (found.omega < hi))
            if interior:
                peaks[j] = found.omega[0]
                peak_jac[:, j] = (found.omega[1:] - found.omega[0]) / hp
    if not np.all(np.isfinite(peaks)):
        keep = np.isfinite(peaks)
        peak_jac[:, ~keep] = 0.0
    return PoleSeeds(p0, x0, jac, offsets, peaks, peak_jac, columns)


def refine_maxima(
    system: PeakSystem,
    batch: DesignBatch,
    lo: np.ndarray,
    hi: np.ndarray,
    poles: np.ndarray,
    *,
    starts: np.ndarray | None = None,
    iterations: int = 12,
    tol: float = 3e-3,
    resonance: bool = False,
    kernel: ReceptanceKernel | None = None,
) -> BandPeak:
    """Largest |R| on [lo, hi] per design, from local searches started at Re(poles); with
    ``resonance``, the resonance peak instead (physics.md §2): the largest maximum a search
    reached strictly inside the band, a band edge only where no search did.

    Each search is Newton's method on ``phi = log |R|^2`` along the real axis,
    ``phi' = 2 Re(R'/R)``, ``phi'' = 2 Re(R''/R - (R'/R)^2``), with steps bounded by the pole's
    half-bandwidth |Im p| and kept inside the band, and an uphill step of that size where phi is
    not concave. The band edges are candidates too (a maximum can sit on an edge). The answer
    is the largest |R| actually evaluated, so it never exceeds the true band maximum.

    Parameters
    ----------
    lo, hi : ndarray (n,), band edges. [rad/s]
    poles : ndarray (n, m), poles whose real parts start the searches (NaN: unused). [rad/s]
    starts : ndarray (n, m), optional better starting frequencies than Re(poles). [rad/s]
    kernel : optional, ``ReceptanceKernel(system, batch)`` built already (it is built once
        and shared by every pole's search).
    """
    n = len(batch)
    lo = np.broadcast_to(np.asarray(lo, dtype=float), (n,))
    hi = np.broadcast_to(np.asarray(hi, dtype=float), (n,))
    full = ReceptanceKernel(system, batch) if kernel is None else kernel
    best = np.abs(full.evaluate(_shared(lo), 0)[0])
    best_w = lo.copy()
    edge = np.abs(full.evaluate(_shared(hi), 0)[0])
    better = edge > best
    best = np.where(better, edge, best)
    best_w = np.where(better, hi, best_w)
    inner, inner_w = np.zeros(n), np.full(n, np.nan)  # largest interior maximum found
    for j in range(poles.shape[1]):
        p = poles[:, j]
        idx = poles_near_band(p, lo, hi)
        if idx.size == 0:
            continue
        every = idx.size == n
        kernel = full if every else full.take(idx)
        start = (
            p.real if starts is None else np.where(np.isfinite(starts[:, j]), starts[:, j], p.real)
        )
        w = np.clip(start[idx], lo[idx], hi[idx])
        wmax = np.maximum(np.abs(p.imag[idx]), 1e-6 * np.abs(p.real[idx]))
        a, b = lo[idx].copy(), hi[idx].copy()
        top, top_w = best[idx], best_w[idx]
        active = np.arange(idx.size)
        sub = kernel
        finish: list[np.ndarray] = []
        own, own_w = np.zeros(idx.size), np.full(idx.size, np.nan)  # this search's best
        for _ in range(iterations):
            wa, aa, ba, wm = w[active], a[active], b[active], wmax[active]
            r, r1, r2 = sub.evaluate(wa, 2)
            mag = np.abs(r)
            improved = mag > top[active]
            top[active[improved]] = mag[improved]
            top_w[active[improved]] = wa[improved]
            mine = mag > own[active]
            own[active[mine]] = mag[mine]
            own_w[active[mine]] = wa[mine]
            inv_r = reciprocal(r)
            g = r1 * inv_r
            d1 = 2.0 * g.real
            d2 = 2.0 * (r2 * inv_r - g * g).real
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = -d1 / d2
            # keep a bracket of the maximum: uphill to the right of a, downhill left of b
            aa = np.where(d1 > 0.0, np.maximum(aa, wa), aa)
            ba = np.where(d1 < 0.0, np.minimum(ba, wa), ba)
            # where phi is not concave, go uphill by a half-bandwidth - or, if the best point
            # found so far (another pole's peak) lies that way and nearer, straight to it
            uphill = np.sign(d1) * wm
            toward = top_w[active] - wa
            aim = (np.sign(toward) == np.sign(d1)) & (np.abs(toward) < wm)
            step = np.where(d2 < 0.0, newton, np.where(aim, toward, uphill))
            step = np.clip(step, -wm, wm)
            w_new = wa + step
            outside = ~((w_new > aa) & (w_new < ba))
            w_new = np.where(outside, 0.5 * (aa + ba), w_new)
            # predicted gain of log|R|^2 still to come, or a closed bracket; a last Newton
            # step predicted to gain less than tol (1e-4 is 4e-4 dB) lands within ~tol^2 of
            # the maximum: it is taken, and only |R| is evaluated there (after the loop)
            gain = np.where(d2 < 0.0, np.abs(0.5 * d1 * step), np.inf)
            gain[(ba - aa) <= 1e-12 * wa] = 0.0
            going = gain > tol
            last = ~going & (d2 < 0.0) & ~outside
            w[active] = np.where(going | last, w_new, wa)
            a[active], b[active] = aa, ba
            finish.append(active[last])
            if not going.any():
                break
            if not going.all():
                active = active[going]
                sub = kernel.take(active)
        done = np.concatenate(finish)
        if done.size:
            mag = np.abs(kernel.take(done).evaluate(w[done], 0)[0])
            improved = mag > top[done]
            top[done[improved]] = mag[improved]
            top_w[done[improved]] = w[done[improved]]
            mine = mag > own[done]
            own[done[mine]] = mag[mine]
            own_w[done[mine]] = w[done[mine]]
        best[idx] = top
        best_w[idx] = top_w
        # a search whose best point is not on an edge found an interior maximum
        with np.errstate(invalid="ignore"):
            inside = (own_w > lo[idx] * (1 + 1e-7)) & (own_w < hi[idx] * (1 - 1e-7))
        better = inside & (own > inner[idx])
        inner[idx[better]] = own[better]
        inner_w[idx[better]] = own_w[better]
    if resonance:
        found = inner > 0.0
        return BandPeak(np.where(found, inner, best), np.where(found, inner_w, best_w))
    return BandPeak(best, best_w)


def _shared(w: np.ndarray) -> np.ndarray:
    """One frequency per design, as a single number when every design shares it (the host
    part of R is then computed once)."""
    return w[:1].reshape(()) if w.size and np.all(w == w[0]) else w


def band_peaks(
    system: PeakSystem,
    batch: DesignBatch,
    lo: np.ndarray,
    hi: np.ndarray,
    *,
    seeds: PoleSeeds | None = None,
) -> BandPeak:
    """Resonance peak of |R| (physics.md §2: the highest maximum inside the band, a band edge
    only when there is none) for every design of a batch (one chunk of bounded size).

    Poles from :func:`~dvatool.model.poles.track_poles` when ``seeds`` (a nominal design's
    poles, :func:`pole_seeds`) are given, only those predicted near the band, with
    :func:`~dvatool.model.poles.coupled_poles` for every design where tracking is not
    conclusive (a pole lost, two merged, or one that ended far from its prediction); from
    :func:`~dvatool.model.poles.coupled_poles` for all designs otherwise. Host-only batches (no
    absorbers) use the host poles in closed form.

    Parameters
    ----------
    lo, hi : ndarray (n,) or float, band edges. [rad/s]

    Returns
    -------
    :class:`BandPeak` with the fallback count in ``exact_poles``.
    """
    n = len(batch)
    scale = float(np.max(column_extremes(batch.natural_omega)[1])) if n else 1.0
    fallback = 0
    if batch.inertia.shape[1] > 0 and system.has_rings:
        # the poles of the rings frozen at their own tuning start the peak searches, which
        # evaluate the true k*(omega, T) on the real axis (freezing them again at each pole's
        # frequency moved the peaks by < 3e-7 dB for 35 % more time)
        poles, fallback = _ring_frozen_poles(system, batch, lo, hi, seeds)
        peak = refine_maxima(system, batch, lo, hi, poles, resonance=True)
        return BandPeak(peak.magnitude, peak.omega, fallback)
    kernel = None
    if batch.inertia.shape[1] == 0:
        system = system.without_absorbers()
        poles = host_poles(_modes_near(batch, lo, hi))
    elif seeds is None:
        poles = positive_frequency_poles(coupled_poles(system, batch), scale)
        fallback = n
    else:
        predicted = seeds.predict(batch)
        # poles predicted far from the band cannot make its peak: not tracked
        reach = 3.0 * np.abs(predicted.imag)
        near = (predicted.real > 0.8 * np.min(lo) - reach) & (
            predicted.real < 1.25 * np.max(hi) + reach
        )
        keep = near.any(axis=0)
        predicted = predicted[:, keep]
        offsets = seeds.offsets[keep] if seeds.offsets is not None else np.zeros(keep.sum())
        kernel = ReceptanceKernel(system, batch)
        poles, ok = track_poles(system, batch, predicted, kernel=kernel)
        with np.errstate(invalid="ignore"):
            ok &= np.all(np.abs(poles - predicted) <= 0.1 * np.abs(predicted), axis=1)
        bad = np.flatnonzero(~ok)
        fallback = int(bad.size)
        if bad.size:
            exact = exact_poles(system, batch.rows(bad), 2.0 * float(np.max(hi)))
            poles = replace_rows(poles, bad, exact)
    starts = None
    if seeds is not None and batch.inertia.shape[1] > 0:
        starts = np.full(poles.shape, np.nan)
        m = offsets.size
        tracked = poles[:, :m]
        starts[:, :m] = tracked.real + offsets * np.abs(tracked.imag)
        # the nominal design's own maximum near each pole, moved linearly with the design:
        # closer than the offset start (often within the final Newton step), used where it
        # stays within half a bandwidth of the tracked pole's offset start
        predicted_peaks = seeds.predict_peaks(batch)
        if predicted_peaks is not None:
            pp = predicted_peaks[:, keep]
            with np.errstate(invalid="ignore"):
                close = np.abs(pp - starts[:, :m]) <= 0.5 * np.abs(tracked.imag)
            starts[:, :m] = np.where(close, pp, starts[:, :m])
        if fallback:
            starts[bad] = np.nan
    peak = refine_maxima(system, batch, lo, hi, poles, starts=starts, resonance=True, kernel=kernel)
    return BandPeak(peak.magnitude, peak.omega, fallback)


def _ring_frozen_poles(
    system: PeakSystem,
    batch: DesignBatch,
    lo: np.ndarray,
    hi: np.ndarray,
    seeds: PoleSeeds | None,
) -> tuple[np.ndarray, int]:
    """The poles near the band of the designs with every ring spring frozen at its own tuning
    (:func:`~dvatool.model.poles.own_tuning_batch`, constant springs), and how many designs
    needed the eigenvalue fallback.

    With ``seeds`` (the nominal design's poles: its ring springs are its constant k_a, c_a,
    which is the nominal frozen at its own tuning) the poles are predicted linearly from the
    frozen design quantities and tracked by Newton on the full receptance, converged as
    tightly as the reduced eigenproblem's polish; every design where that is not conclusive
    gets :func:`~dvatool.model.poles.reduced_coupled_poles` instead, as do all without seeds.
    """
    plain = replace(system, springs=())
    frozen = own_tuning_batch(system, batch)
    upto = 2.0 * float(np.max(hi))
    if seeds is None:
        return reduced_coupled_poles(plain, frozen, upto), len(batch)
    predicted = seeds.predict(frozen)
    reach = 3.0 * np.abs(predicted.imag)
    near = (predicted.real > 0.8 * np.min(lo) - reach) & (
        predicted.real < 1.25 * np.max(hi) + reach
    )
    predicted = predicted[:, near.any(axis=0)]
    kernel = ReceptanceKernel(plain, frozen)
    poles, ok = track_poles(plain, frozen, predicted, kernel=kernel)
    with np.errstate(invalid="ignore"):
        ok &= np.all(np.abs(poles - predicted) <= 0.1 * np.abs(predicted), axis=1)
    bad = np.flatnonzero(~ok)
    if bad.size:
        poles = replace_rows(poles, bad, reduced_coupled_poles(plain, frozen.rows(bad), upto))
    return poles, int(bad.size)


def _modes_near(batch: DesignBatch, lo: np.ndarray, hi: np.ndarray) -> DesignBatch:
    """The batch restricted to the host modes whose pole can come within three
    half-bandwidths of the band for some design (the test of
    :func:`~dvatool.model.poles.poles_near_band`, bounded per mode from the extremes of
    omega_k and zeta_k over the designs: Re p + 3 Im p <= omega_k (1 + 3 zeta_k) and
    Re p - 3 Im p >= omega_k (sqrt(1 - zeta_k^2) - 3 zeta_k)); the other modes' poles would be
    skipped anyway. Only the poles are taken from it; |R| is evaluated on every mode."""
    wk, zk = batch.natural_omega, batch.damping_ratio
    if wk.shape[1] <= 8 or len(batch) == 0:
        return batch
    (w_min, w_max), z_max = column_extremes(wk), column_extremes(zk)[1]
    low = w_min * (np.sqrt(np.clip(1.0 - z_max**2, 0.0, None)) - 3.0 * z_max)
    keep = (w_max * (1.0 + 3.0 * z_max) > np.min(lo)) & (low < np.max(hi))
    return replace(batch, natural_omega=wk[:, keep], damping_ratio=zk[:, keep])
