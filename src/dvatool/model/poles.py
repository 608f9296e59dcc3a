"""Poles of the host modes coupled to the absorbers, for many designs at once (physics.md §2).

From the eigenvalues of the state-space (companion) form (:func:`coupled_poles`), in closed form
for the host alone (:func:`host_poles`), by Newton's method on ``1 / R`` from predicted poles
(:func:`track_poles`), and for ring springs k*(omega, T) from the system frozen at each pole's
frequency (:func:`ring_poles`). A stable pole has Im(omega) > 0; angular frequency in rad/s.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from dvatool.model.batch_receptance import ReceptanceKernel
from dvatool.model.complexmath import reciprocal
from dvatool.model.design_batch import DesignBatch, PeakSystem


def coupled_poles(system: PeakSystem, batch: DesignBatch) -> np.ndarray:
    """Poles in omega of the host modes coupled to the absorbers, from eigenvalues.

    Degrees of freedom: modal coordinates and absorber rotations; ``M = diag(mu, J)``,
    ``K = diag(mu wk^2) + sum_a k_a (1 + j eta_a) b_a b_a^T``,
    ``C = diag(2 zeta_k wk mu) + sum_a c_a b_a b_a^T`` with ``b_a = [phi(d_a), -e_a]``
    (the system of :func:`dvatool.model.receptance.assembled_receptance`). The poles solve
    ``det(K + j omega C - omega^2 M) = 0``, i.e. they are the eigenvalues of the companion matrix
    ``[[0, I], [M^-1 K, j M^-1 C]]``; a stable pole has Im(omega) > 0.

    Returns
    -------
    ndarray (n, 2 (n_modes + n_abs)) complex. [rad/s]
    """
    n = len(batch)
    nm, na = system.n_modes, system.n_absorbers
    dof = nm + na
    mu = system.modal_inertias
    b = np.zeros((na, dof))
    b[:, :nm] = system.shapes[:, 1:].T
    b[np.arange(na), nm + np.arange(na)] = -1.0
    bb = np.einsum("ai,aj->aij", b, b)
    kk = np.zeros((n, dof, dof), dtype=complex)
    cc = np.zeros((n, dof, dof), dtype=complex)
    diag = np.arange(nm)
    kk[:, diag, diag] = mu * batch.natural_omega**2
    cc[:, diag, diag] = 2.0 * batch.damping_ratio * batch.natural_omega * mu
    kappa = batch.stiffness * (1.0 + 1j * batch.loss_factor)
    kk += np.einsum("na,aij->nij", kappa, bb)
    cc += np.einsum("na,aij->nij", batch.damping.astype(complex), bb)
    inv_m = 1.0 / np.concatenate([np.broadcast_to(mu, (n, nm)), batch.inertia], axis=1)
    comp = np.zeros((n, 2 * dof, 2 * dof), dtype=complex)
    comp[:, np.arange(dof), dof + np.arange(dof)] = 1.0
    comp[:, dof:, :dof] = inv_m[:, :, None] * kk
    comp[:, dof:, dof:] = 1j * inv_m[:, :, None] * cc
    return np.linalg.eigvals(comp)


def host_poles(batch: DesignBatch) -> np.ndarray:
    """Poles of the host alone, ``omega_k (sqrt(1 - zeta_k^2) + j zeta_k)``. [rad/s]"""
    wk, zk = batch.natural_omega, batch.damping_ratio
    return wk * (np.sqrt(np.clip(1.0 - zk * zk, 0.0, None)) + 1j * zk)


def positive_frequency_poles(poles: np.ndarray, scale: float) -> np.ndarray:
    """The poles with Re(omega) > 0 (rigid-body and overdamped poles dropped), per row,
    padded with NaN to a common width."""
    keep = poles.real > 1e-7 * scale
    width = max(int(keep.sum(axis=1).max()) if poles.size else 0, 1)
    out = np.full((poles.shape[0], width), np.nan + 0j)
    order = np.argsort(~keep, axis=1, kind="stable")
    ranked = np.take_along_axis(poles, order, axis=1)[:, :width]
    mask = np.take_along_axis(keep, order, axis=1)[:, :width]
    out[mask] = ranked[mask]
    return out


def poles_near_band(poles: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Designs whose pole lies within three half-bandwidths of the band [lo, hi]. [rad/s]"""
    with np.errstate(invalid="ignore"):
        reach = 3.0 * np.abs(poles.imag)
        near = np.isfinite(poles) & (poles.real > lo - reach) & (poles.real < hi + reach)
    return np.flatnonzero(near)


def track_poles(
    system: PeakSystem,
    batch: DesignBatch,
    start: np.ndarray,
    *,
    iterations: int = 8,
    tol: float = 0.3,
) -> tuple[np.ndarray, np.ndarray]:
    """Poles of each design by Newton's method on ``1 / R``, from predicted poles.

    Near a pole R ~ A / (omega - p), so ``1 / R`` is nearly linear and Newton's step
    ``omega <- omega + R / R'`` converges fast from a good prediction
    (:meth:`dvatool.model.fastpeak.PoleSeeds.predict`). Tracking is conclusive when every pole
    converged and no two converged to the same pole (otherwise a pole may be missed, and the
    caller falls back to :func:`coupled_poles`).

    Parameters
    ----------
    start : ndarray (n, m), starting poles. [rad/s]
    tol : stop when Newton's step is below ``tol`` times the pole's half-bandwidth |Im p|:
        converging quadratically, the pole is then within ~tol^2 |Im p|, and it only has to
        start the peak search inside its peak.

    Returns
    -------
    poles (n, m) complex [rad/s]; ok (n,) bool, True where the tracking is conclusive.
    """
    p = np.array(start, dtype=complex)
    n, m = p.shape
    kernel = ReceptanceKernel(system, batch)
    converged = np.zeros((n, m), dtype=bool)
    with np.errstate(all="ignore"):
        for j in range(m):
            w = p[:, j]
            active = np.arange(n)
            sub = kernel
            for _ in range(iterations):
                wa = w[active]
                r, r1 = sub.evaluate(wa, 1)
                step = r * reciprocal(r1)
                step[~np.isfinite(step)] = 0.0
                w[active] = wa + step
                going = np.abs(step) > tol * np.abs(wa.imag) + 1e-12 * np.abs(wa)
                if not going.any():
                    active = active[:0]
                    break
                if not going.all():
                    active = active[going]
                    sub = kernel.take(active)
            p[:, j] = w
            converged[:, j] = np.isfinite(w)
            converged[active, j] = False
    ok = converged.all(axis=1)
    for i in range(m):
        for j in range(i + 1, m):
            gap = np.abs(p[:, i] - p[:, j])
            width = np.minimum(np.abs(p[:, i].imag), np.abs(p[:, j].imag))
            ok &= gap > 0.1 * width + 1e-9 * np.abs(p[:, i])
    return p, ok


def frozen_batch(system: PeakSystem, batch: DesignBatch, omega: np.ndarray) -> DesignBatch:
    """The batch with every ring spring frozen at ``omega`` [rad/s], (n,) or (n, n_abs):
    constant k_a = Re k*(omega), c_a = Im k*(omega) / omega, exact at that frequency."""
    stiffness, damping = batch.stiffness.copy(), batch.damping.copy()
    loss = batch.loss_factor.copy()
    w = np.broadcast_to(np.asarray(omega, dtype=float).reshape(len(batch), -1), stiffness.shape)
    t = batch.temperature[:, 0]
    for a, spring in enumerate(system.springs):
        if spring is None:
            continue
        kap = spring.spring(w[:, a], t, batch.stiffness[:, a], batch.damping[:, a])
        stiffness[:, a] = kap.real
        damping[:, a] = kap.imag / w[:, a]
        loss[:, a] = 0.0
    return DesignBatch(
        batch.inertia, stiffness, damping, loss, batch.natural_omega, batch.damping_ratio
    )


def ring_poles(
    system: PeakSystem, batch: DesignBatch, lo: np.ndarray, hi: np.ndarray
) -> np.ndarray:
    """Starting poles for designs with ring springs k*(omega, T).

    Each ring spring is first frozen at the ring's own tuning (the fixed point of
    ``omega = sqrt(k'(omega, T) / J_a)``, a few iterations), the eigenvalues of that constant
    system give every pole; then, for each pole near the band, the springs are frozen again at
    that pole's frequency Re(p) and the pole of that frozen system replaces it (Newton on 1/R
    from p, :func:`track_poles`; p is kept where that is not conclusive). Only starting points:
    :func:`dvatool.model.fastpeak.refine_maxima` then climbs |R|^2 with the true k*(omega, T).

    Returns
    -------
    ndarray (n, m) complex, NaN-padded. [rad/s]
    """
    n = len(batch)
    scale = float(np.max(batch.natural_omega))
    lo = np.broadcast_to(np.asarray(lo, dtype=float), (n,))
    hi = np.broadcast_to(np.asarray(hi, dtype=float), (n,))
    t = batch.temperature[:, 0]
    w = np.empty(batch.stiffness.shape)
    for a, spring in enumerate(system.springs):
        wa = np.full(n, spring.omega_a if spring is not None else 1.0)
        if spring is not None:
            for _ in range(6):
                storage, _ = spring.parts(wa, t)
                wa = np.sqrt(np.maximum(batch.stiffness[:, a] * storage, 0.0) / batch.inertia[:, a])
                wa = np.where(wa > 0.0, wa, spring.omega_a)
        w[:, a] = wa
    poles = positive_frequency_poles(coupled_poles(system, frozen_batch(system, batch, w)), scale)
    plain = replace(system, springs=())
    for j in range(poles.shape[1]):
        p = poles[:, j]
        idx = poles_near_band(p, lo, hi)
        if idx.size == 0:
            continue
        # the pole of the system frozen at Re(p): Newton on 1/R from p (constant springs, so
        # complex frequencies are fine); kept where that is not conclusive
        frozen = frozen_batch(system, batch.rows(idx), p[idx].real)
        moved, ok = track_poles(plain, frozen, p[idx, None])
        with np.errstate(invalid="ignore"):
            ok &= np.abs(moved[:, 0] - p[idx]) <= 0.25 * np.abs(p[idx])
        poles[idx, j] = np.where(ok, moved[:, 0], p[idx])
    return poles
