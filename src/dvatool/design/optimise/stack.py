"""The peak measure of many designs in one evaluation (physics.md §2), for the optimisers.

A :class:`Stack` holds M *members*: one :class:`~dvatool.design.optimise.problem.
OptimisationProblem` each (the absorbers at their stations, on one wheelset) with its peak
targets on the same hosts; the designs evaluated are P parameter sets per member, arrays
(M, P, n_abs). One evaluation of all M x P designs is the same sequence of numpy calls as one
design: the receptance on each target's grid from the cached Woodbury blocks, the grid's local
maxima, the successive parabolic refinement of log|R| in log omega, so the cost of a call is
nearly that of one design while the designs are few (the optimisers' simplex candidates, the
candidate stations of ``dvatool place``).

Host h of a target is (response station h // n_s, host scaled by scales[h % n_s]), station-major,
as in :class:`~dvatool.design.optimise.problem.Target`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

REFINE_STEPS = 3  # parabolic refinements of each grid maximum (step / 4 each)
_STENCIL = np.array([-1.0, 0.0, 1.0])
CANDIDATES = 3  # local maxima refined per band and host
COARSE = 3  # peak_values' first pass: every COARSE-th grid point
WINDOWS = 5  # coarse local maxima per band and host whose surroundings get the full grid
# designs per call from which peak_values takes two passes: never. The coarse pass missed the
# highest peak of some three-absorber wheelsets (generated, tests/identities/
# test_optimise_ckernel.py: objectives 0.3-0.8 off, 3-7 dB), and a three-absorber joint search
# asks for 8 designs at its start; the searches run in C on the full grid anyway
TWO_LEVEL_FROM = math.inf


@dataclass
class TargetRows:
    """One peak target of every member: grid (M, n_f) log omega, band mask (M, n_h, n_f), log
    band edges (M, n_h), grid step (M,), measure without absorbers (M, n_h)."""

    x: np.ndarray
    inband: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    step: np.ndarray
    reference: np.ndarray
    inner: np.ndarray | None = None  # cached by _grid_candidates
    edges: dict[tuple, tuple[np.ndarray, ...]] = field(default_factory=dict)  # likewise


@dataclass
class Stack:
    """M members' peak targets (module docstring); ``springs`` (M = 1 only): the fixed
    springs and the material laws of :class:`OptimisationProblem`."""

    targets: list[TargetRows]
    blocks: tuple[np.ndarray, ...]  # (M, n_r, n_s, n_f total, ., .) Woodbury host blocks
    omega: np.ndarray  # (M, 1, n_f total) the joined grids [rad/s]
    weights: np.ndarray  # (M, n_r, n_modes, 1 + n_abs + n_abs^2) modal pair weights
    inertia: np.ndarray  # (M, n_abs) [kg m^2]
    host_omega: np.ndarray  # (n_s, n_modes) natural frequencies of the scaled hosts [rad/s]
    damping: np.ndarray  # (n_modes,) [-]
    r2: float  # rolling radius squared [m^2]
    n_r: int
    fixed: Sequence[Callable | None] = ()
    laws: dict[int, Any] | None = None
    grid_terms: tuple[np.ndarray, np.ndarray] | None = None  # compliance terms on the grid
    host_terms: tuple[np.ndarray, np.ndarray] | None = None  # modal denominator terms
    coarse: Stack | None = None  # the same members on every COARSE-th grid point
    parts: dict[str, Any] | None = None  # cached contiguous views for the plain fast paths

    @property
    def plain(self) -> bool:
        """No frequency-dependent spring: every absorber is ``k_a (1 + j eta) + j omega c_a``."""
        return not any(s is not None for s in self.fixed) and not self.laws

    coarse_index: list[np.ndarray] | None = None  # per target: its grid indices in ``coarse``


def stack_of(members: Sequence[tuple[Any, Sequence[Any]]]) -> Stack:
    """The :class:`Stack` of (problem, peak targets) members on one wheelset, the targets of
    every member alike (same count, grid sizes and host scalings)."""
    first, ts0 = members[0]
    model = first.model
    rows = []
    for k in range(len(ts0)):
        ts = [m[1][k] for m in members]
        rows.append(
            TargetRows(
                x=np.stack([t.x for t in ts]),
                inband=np.stack([t.inband for t in ts]),
                lo=np.stack([np.log(t.lo) for t in ts]),
                hi=np.stack([np.log(t.hi) for t in ts]),
                step=np.array([t.step for t in ts]),
                reference=np.stack([t.reference for t in ts]),
            )
        )
    blocks = tuple(np.stack([p.group_blocks(ts)[b] for p, ts in members]) for b in range(4))
    x = np.concatenate([r.x for r in rows], axis=-1)
    one = len(members) == 1
    return Stack(
        targets=rows,
        blocks=blocks,
        omega=np.exp(x)[:, None, :],
        weights=np.stack([p.pair_weights() for p, _ in members]),
        inertia=np.stack([p.inertia for p, _ in members]),
        host_omega=model.omega[None, :] * ts0[0].scales[:, None],
        damping=model.damping_ratios,
        r2=model.rolling_radius**2,
        n_r=len(first.responses),
        fixed=first.fixed if one else (),
        laws=first.laws if one else None,
    )


def compliance(
    st: Stack,
    omega: np.ndarray,
    params: tuple[np.ndarray, ...],
    terms: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """The absorbers' ``1 / Z = 1 / kappa - 1 / (omega^2 J_a)``, ``kappa = k_a (1 + j eta) +
    j omega c_a`` (physics.md §2; :func:`dvatool.model.receptance.absorber_compliance`) at
    ``omega`` (M, 1 or P, ...) [rad/s] for parameters (M, P, n_abs): (M, P, ..., n_abs)
    complex [rad/(N m)]; a fixed spring, or a material law at a finite scale, gives kappa.
    ``terms``: ``j omega`` and ``1 / (omega^2 J_a)`` at ``omega`` when known."""
    k, c, eta = params[:3]
    lead = k.shape[:2]
    shape = lead + (1,) * (omega.ndim - 2) + k.shape[-1:]
    jw, inverse_mass = terms if terms is not None else _terms(st, omega)
    kappa = k.reshape(shape) * (1.0 + 1j * eta.reshape(shape)) + jw * c.reshape(shape)
    scale = params[3] if len(params) > 3 else None
    laws = st.laws or {}
    if any(s is not None for s in st.fixed) or (laws and scale is not None):
        kappa = np.broadcast_to(kappa, lead + omega.shape[2:] + k.shape[-1:]).copy()
        for p in range(lead[1]):
            wp = omega[0, p if omega.shape[1] > 1 else 0]
            for j, spring in enumerate(st.fixed):
                if spring is not None:
                    kappa[0, p, ..., j] = spring(wp.reshape(-1)).reshape(wp.shape)
            for j, law in laws.items():
                if scale is not None and np.isfinite(scale[0, p, j]):
                    spring = law.bound(scale[0, p, j])
                    kappa[0, p, ..., j] = spring(wp.reshape(-1)).reshape(wp.shape)
    return 1.0 / kappa - inverse_mass


def _terms(st: Stack, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``j omega`` (..., 1) and ``1 / (omega^2 J_a)`` (..., n_abs) at ``omega`` (M, ., ...)."""
    w = omega[..., None]
    ja = st.inertia.reshape((st.inertia.shape[0], 1) + (1,) * (omega.ndim - 2) + (-1,))
    return 1j * w, 1.0 / (w**2 * ja)


def _woodbury(rr, u, v, dd, comp) -> np.ndarray:
    """``h_rr - u^T (diag(comp) + H_DD)^-1 v`` (physics.md §2), the 2 x 2 inverse written out;
    ``u`` (..., n_abs) = H_rD, ``v`` (..., n_abs) = H_Dr, ``dd`` (..., n_abs, n_abs)."""
    n_a = comp.shape[-1]
    if n_a == 1:
        return rr - u[..., 0] * v[..., 0] / (comp[..., 0] + dd[..., 0, 0])
    if n_a == 2:
        a = dd[..., 0, 0] + comp[..., 0]
        d = dd[..., 1, 1] + comp[..., 1]
        b, c = dd[..., 0, 1], dd[..., 1, 0]
        u0, u1, v0, v1 = u[..., 0], u[..., 1], v[..., 0], v[..., 1]
        det = a * d - b * c
        return rr - (u0 * (d * v0 - b * v1) + u1 * (a * v1 - c * v0)) / det
    system = dd + comp[..., :, None] * np.eye(n_a)
    system, v = np.broadcast_arrays(system, v[..., None])
    return rr - np.sum(u * np.linalg.solve(system, v)[..., 0], axis=-1)


def _grid_parts(st: Stack) -> dict[str, Any]:
    """The host blocks' entries on the joined grids as contiguous (M, 1, n_r, n_s, n_f)
    arrays, ``j omega`` (M, 1, n_f) and each absorber's ``1 / (omega^2 J_a)`` (M, 1, n_f): the
    operands of :func:`grid_magnitudes`' arithmetic, laid out for it (cached)."""
    if st.parts is None or "rr" not in st.parts:
        rc, rd, dd, dc = (b[:, None] for b in st.blocks)
        n_a = st.inertia.shape[-1]
        if st.grid_terms is None:
            st.grid_terms = _terms(st, st.omega)
        jw, inverse_mass = st.grid_terms  # (M, 1, n_f, 1), (M, 1, n_f, n_abs)
        st.parts = {
            **(st.parts or {}),
            "rr": np.ascontiguousarray(rc[..., 0, 0]),
            "u": [np.ascontiguousarray(rd[..., 0, j]) for j in range(n_a)],
            "v": [np.ascontiguousarray(dc[..., j, 0]) for j in range(n_a)],
            "dd": [[np.ascontiguousarray(dd[..., i, j]) for j in range(n_a)] for i in range(n_a)],
            "jw": np.ascontiguousarray(jw[..., 0]),
            "inverse_mass": [np.ascontiguousarray(inverse_mass[..., j]) for j in range(n_a)],
        }
    return st.parts


def _plain_grid(st: Stack, params: tuple[np.ndarray, ...]) -> np.ndarray:
    """:func:`grid_magnitudes` for one or two absorbers without frequency-dependent springs:
    element by element the same operations on contiguous operands."""
    g = _grid_parts(st)
    k, c, eta = params[:3]
    jw = g["jw"][:, :, None, None, :]  # (M, 1, 1, 1, n_f)
    comp = []
    for j in range(k.shape[-1]):
        kk = (k[..., j] * (1.0 + 1j * eta[..., j]))[:, :, None, None, None]
        kappa = kk + jw * c[..., j][:, :, None, None, None]
        comp.append(1.0 / kappa - g["inverse_mass"][j][:, :, None, None, :])
    u, v, dd = g["u"], g["v"], g["dd"]
    if len(comp) == 1:
        r = g["rr"] - u[0] * v[0] / (comp[0] + dd[0][0])
    else:
        a = dd[0][0] + comp[0]
        d = dd[1][1] + comp[1]
        b, cc = dd[0][1], dd[1][0]
        det = a * d - b * cc
        r = g["rr"] - (u[0] * (d * v[0] - b * v[1]) + u[1] * (a * v[1] - cc * v[0])) / det
    r = st.r2 * r
    return np.abs(r.reshape(r.shape[:2] + (-1,) + r.shape[-1:]))


def grid_magnitudes(st: Stack, params: tuple[np.ndarray, ...] | None) -> np.ndarray:
    """|R| (M, P, n_h, n_f) on the joined grids [m/N]; None: without absorbers (P = 1)."""
    if params is not None and st.plain and 0 < st.inertia.shape[-1] <= 2:
        return _plain_grid(st, params)
    rc, rd, dd, dc = (b[:, None] for b in st.blocks)  # (M, 1, n_r, n_s, n_f, ., .)
    if params is None or st.inertia.shape[-1] == 0:
        r = rc[..., 0, 0]
    else:
        if st.grid_terms is None:
            st.grid_terms = _terms(st, st.omega)
        comp = compliance(st, st.omega, params, st.grid_terms)[:, :, None, None]
        r = _woodbury(rc[..., 0, 0], rd[..., 0, :], dc[..., :, 0], dd, comp)
    r = st.r2 * r
    return np.abs(r.reshape(r.shape[:2] + (-1,) + r.shape[-1:]))


def own_host(st: Stack, pts: np.ndarray, params: tuple[np.ndarray, ...] | None) -> np.ndarray:
    """|R| of each host at its own points: ``pts`` (M, P, n_h, ...) log omega -> (M, P, n_h,
    ...) [m/N]. The modal sum (physics.md §1) for the host's own station pairs only, one
    matrix product with ``W[k, (x, y)] = phi_k(x) phi_k(y) / mu_k``, then the Woodbury form."""
    m, p, n_h = pts.shape[:3]
    n_s = st.host_omega.shape[0]
    w = np.exp(pts.reshape(m, p, st.n_r, n_s, -1))  # (M, P, n_r, n_s, n_pt)
    if st.host_terms is None:  # omega_k^2 and 2 j zeta_k omega_k, (n_s, 1, n_modes)
        wk = st.host_omega[:, None, :]
        st.host_terms = (wk**2, 2j * st.damping * wk)
    wk2, jd = st.host_terms
    wq = w[..., None]
    q = 1.0 / (wk2 - wq**2 + jd * wq)
    if st.parts is None or "weights" not in st.parts:
        st.parts = st.parts or {}
        # complex already: the product promotes them anyway
        st.parts["weights"] = st.weights[:, None, :, None].astype(complex)
    h = q @ st.parts["weights"]  # (M, P, n_r, n_s, n_pt, Q)
    n_a = st.inertia.shape[-1]
    if params is None or not n_a:
        r = h[..., 0]
    elif st.plain and n_a <= 2:
        k, c, eta = params[:3]
        ja = st.inertia.reshape((st.inertia.shape[0], 1, 1, 1, 1, -1))
        shape = k.shape[:2] + (1, 1, 1) + k.shape[-1:]
        kappa = k.reshape(shape) * (1.0 + 1j * eta.reshape(shape)) + (1j * wq) * c.reshape(shape)
        comp = 1.0 / kappa - 1.0 / (wq**2 * ja)
        u = h[..., 1 : 1 + n_a]
        dd = h[..., 1 + n_a :].reshape(h.shape[:-1] + (n_a, n_a))
        r = _woodbury(h[..., 0], u, u, dd, comp)
    else:
        comp = compliance(st, w, params)
        u = h[..., 1 : 1 + n_a]
        dd = h[..., 1 + n_a :].reshape(h.shape[:-1] + (n_a, n_a))
        r = _woodbury(h[..., 0], u, u, dd, comp)
    return np.abs(st.r2 * r).reshape(pts.shape)


def measures(
    st: Stack, params: tuple[np.ndarray, ...] | None
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Resonance peak and band maximum (edges included) of |R| (M, P, n_h) of each target.

    A grid maximum that is a local maximum inside the band is refined by successive
    parabolic interpolation of log|R| in log omega (:func:`refine`); the resonance peak is the
    largest of them, the band maximum where there is none (physics.md §2)."""
    mag_all = grid_magnitudes(st, params)
    at = 0
    band_max, cands = [], []
    for t in st.targets:
        n_f = t.x.shape[-1]
        m = np.where(t.inband[:, None], mag_all[..., at : at + n_f], 0.0)
        at += n_f
        band_max.append(m.max(axis=-1))
        cands.append(_grid_candidates(t, m))
    xc, value, lo, hi, h = (np.concatenate(c, axis=-1) for c in zip(*cands, strict=True))
    valid = value > 0.0
    best = np.where(valid, value, 0.0)
    if np.any(valid):
        best = refine(st, params, xc, valid, best, lo, hi, h)
    out = []
    for k, peak_max in enumerate(band_max):
        part = slice(k * CANDIDATES, (k + 1) * CANDIDATES)
        has_peak = valid[..., part].any(axis=-1)
        interior = np.where(has_peak, best[..., part].max(axis=-1), peak_max)
        out.append((interior, np.maximum(peak_max, interior)))
    return out


def objectives(st: Stack, params: tuple[np.ndarray, ...]) -> np.ndarray:
    """Over the targets, the sum of the worst host's ``log(measure / reference)`` (M, P); inf
    where not finite."""
    total = np.zeros(params[0].shape[:2])
    for t, value in zip(st.targets, peak_values(st, params), strict=True):
        total = total + np.max(np.log(value / t.reference[:, None]), axis=-1)
    return np.where(np.isfinite(total), total, np.inf)


def _coarse(st: Stack) -> Stack:
    """The stack on every ``COARSE``-th point of each target's grid (and its last point),
    cached: the first pass of :func:`peak_values`."""
    if st.coarse is None:
        at, keep, index = 0, [], []
        for t in st.targets:
            n_f = t.x.shape[-1]
            idx = np.unique(np.append(np.arange(0, n_f, COARSE), n_f - 1))
            index.append(idx)
            keep.append(at + idx)
            at += n_f
        joined = np.concatenate(keep)
        rows = [
            TargetRows(t.x[:, i], t.inband[..., i], t.lo, t.hi, t.step, t.reference)
            for t, i in zip(st.targets, index, strict=True)
        ]
        st.coarse = Stack(
            targets=rows,
            blocks=tuple(b[..., joined, :, :] for b in st.blocks),
            omega=st.omega[..., joined],
            weights=st.weights,
            inertia=st.inertia,
            host_omega=st.host_omega,
            damping=st.damping,
            r2=st.r2,
            n_r=st.n_r,
            fixed=st.fixed,
            laws=st.laws,
        )
        st.coarse_index = index
    return st.coarse


def _magnitudes_at(st: Stack, params: tuple[np.ndarray, ...], where: np.ndarray) -> np.ndarray:
    """|R| (M, P, n_h, K) [m/N] at joined-grid indices ``where`` (M, P, n_h, K), from the
    cached host blocks: element by element the arithmetic of :func:`grid_magnitudes`."""
    m, p, n_h, k = where.shape
    if st.plain and 0 < st.inertia.shape[-1] <= 2:
        g = _grid_parts(st)
        n_f = st.omega.shape[-1]
        rows = (np.arange(m)[:, None, None, None] * n_h + np.arange(n_h)[:, None]) * n_f
        flat = (rows + where).reshape(-1)  # into (M, n_h, n_f)
        shape = where.shape

        def at(a: np.ndarray) -> np.ndarray:
            return a.reshape(-1).take(flat).reshape(shape)

        omega_at = ((np.arange(m)[:, None, None, None] * n_f) + where).reshape(-1)
        jw = g["jw"].reshape(-1).take(omega_at).reshape(shape)
        kk, c, eta = params[:3]
        comp = []
        for j in range(kk.shape[-1]):
            kd = (kk[..., j] * (1.0 + 1j * eta[..., j]))[:, :, None, None]
            kappa = kd + jw * c[..., j][:, :, None, None]
            inverse_mass = g["inverse_mass"][j].reshape(-1).take(omega_at).reshape(shape)
            comp.append(1.0 / kappa - inverse_mass)
        u = [at(x) for x in g["u"]]
        v = [at(x) for x in g["v"]]
        rr = at(g["rr"])
        if len(comp) == 1:
            r = rr - u[0] * v[0] / (comp[0] + at(g["dd"][0][0]))
        else:
            a = at(g["dd"][0][0]) + comp[0]
            d = at(g["dd"][1][1]) + comp[1]
            b, cc = at(g["dd"][0][1]), at(g["dd"][1][0])
            det = a * d - b * cc
            r = rr - (u[0] * (d * v[0] - b * v[1]) + u[1] * (a * v[1] - cc * v[0])) / det
        return np.abs(st.r2 * r)
    lead = (np.arange(m)[:, None, None, None], np.arange(n_h)[None, None, :, None], where)
    flat_blocks = [b.reshape((m, n_h) + b.shape[3:]) for b in st.blocks]  # (M, n_h, n_f, ...)
    rc, rd, dd, dc = (b[lead] for b in flat_blocks)  # (M, P, n_h, K, ., .)
    if st.grid_terms is None:
        st.grid_terms = _terms(st, st.omega)
    jw_all, inverse_all = st.grid_terms  # (M, 1, n_f, 1), (M, 1, n_f, n_abs)
    w_lead = (np.arange(m)[:, None, None, None], 0, where)
    terms = (jw_all[w_lead], inverse_all[w_lead])  # (M, P, n_h, K, .)
    omega = st.omega[w_lead]
    comp_all = compliance(st, omega, tuple(q[:, :, None, None] for q in params), terms)
    r = _woodbury(rc[..., 0, 0], rd[..., 0, :], dc[..., :, 0], dd, comp_all)
    return np.abs(st.r2 * r)


def peak_values(st: Stack, params: tuple[np.ndarray, ...]) -> list[np.ndarray]:
    """The resonance peak of :func:`measures` (M, P, n_h) of each target, from a coarse grid
    first: |R| on every ``COARSE``-th grid point, then on the full grid only around the
    ``WINDOWS`` largest coarse local maxima of each band (the grid points between their
    coarse neighbours), whose grid local maxima are refined as in :func:`measures`. The same
    value as :func:`measures` (the same grid maxima, refined by the same arithmetic) unless
    a grid maximum that would be the highest refined peak is not between the coarse
    neighbours of a coarse local maximum (a shoulder on a flank steeper than the peak over a
    coarse step); at most a third of the receptance evaluations. Designs with
    frequency-dependent springs take :func:`measures`."""
    designs = params[0].shape[0] * params[0].shape[1]
    springs = any(s is not None for s in st.fixed) or (st.laws and len(params) > 3)
    if springs or designs < TWO_LEVEL_FROM:
        return [value for value, _ in measures(st, params)]
    coarse = _coarse(st)
    mag = grid_magnitudes(coarse, params)
    index = st.coarse_index
    assert index is not None
    at, fine_at = 0, 0
    where, offsets = [], []
    reach = np.arange(-COARSE, COARSE + 1)
    for t, ct, idx in zip(st.targets, coarse.targets, index, strict=True):
        n_c, n_f = idx.size, t.x.shape[-1]
        band = ct.inband[:, None]  # (M, 1, n_h, n_c)
        m = np.where(band, mag[..., at : at + n_c], -1.0)
        at += n_c
        pad = np.full(m.shape[:-1] + (1,), -np.inf)
        left = np.concatenate([pad, m[..., :-1]], axis=-1)
        right = np.concatenate([m[..., 1:], pad], axis=-1)
        top = np.where(band & (m >= left) & (m >= right), m, -1.0)
        count = min(WINDOWS, n_c)
        pick = np.argpartition(-top, count - 1, axis=-1)[..., :count]  # (M, P, n_h, W)
        centre = idx[pick]
        fine = np.clip(centre[..., None] + reach, 0, n_f - 1)  # (M, P, n_h, W, 2 COARSE + 1)
        where.append(fine)
        offsets.append(fine_at)
        fine_at += n_f
    joined = np.concatenate([w + o for w, o in zip(where, offsets, strict=True)], axis=-2)
    shape = joined.shape
    values = _magnitudes_at(st, params, joined.reshape(shape[:3] + (-1,))).reshape(shape)
    cands = []
    w_at = 0
    for t, fine in zip(st.targets, where, strict=True):
        n_w = fine.shape[-2]
        v = values[..., w_at : w_at + n_w, :]
        w_at += n_w
        m_idx = np.arange(fine.shape[0])[:, None, None, None, None]
        h_idx = np.arange(fine.shape[2])[None, None, :, None, None]
        band = t.inband[m_idx, h_idx, fine]  # (M, P, n_h, W, S)
        v = np.where(band, v, 0.0)
        inner = band[..., 1:-1] & band[..., :-2] & band[..., 2:]
        is_max = inner & (v[..., 1:-1] > v[..., :-2]) & (v[..., 1:-1] >= v[..., 2:])
        found = np.where(is_max, v[..., 1:-1], -1.0).reshape(v.shape[:3] + (-1,))
        xs = t.x[m_idx, fine[..., 1:-1]].reshape(found.shape)
        order = np.argpartition(-found, CANDIDATES - 1, axis=-1)[..., :CANDIDATES]
        value = np.take_along_axis(found, order, axis=-1)
        shp = value.shape
        cands.append(
            (
                np.take_along_axis(xs, order, axis=-1),
                value,
                np.broadcast_to(t.lo[:, None, :, None], shp),
                np.broadcast_to(t.hi[:, None, :, None], shp),
                np.broadcast_to(t.step[:, None, None, None], shp),
            )
        )
    xc, value, lo, hi, h = (np.concatenate(c, axis=-1) for c in zip(*cands, strict=True))
    valid = value > 0.0
    best = np.where(valid, value, 0.0)
    if np.any(valid):
        best = refine(st, params, xc, valid, best, lo, hi, h)
    out = []
    for k in range(len(st.targets)):
        part = slice(k * CANDIDATES, (k + 1) * CANDIDATES)
        has_peak = valid[..., part].any(axis=-1)
        out.append(np.where(has_peak, best[..., part].max(axis=-1), np.nan))
    if any(np.isnan(o).any() for o in out):  # no interior maximum: the band maximum counts
        full = measures(st, params)
        out = [np.where(np.isnan(o), f, o) for o, (f, _) in zip(out, full, strict=True)]
    return out


def _grid_candidates(t: TargetRows, m: np.ndarray) -> tuple[np.ndarray, ...]:
    """The ``CANDIDATES`` largest interior local maxima of |R| on the grid (``m`` (M, P, n_h,
    n_f), zero out of band): (log omega, value (-1: none), log lo, log hi, step), each (M, P,
    n_h, CANDIDATES)."""
    if t.inner is None:  # grid points inside the band with both neighbours (M, 1, n_h, n_f - 2)
        band = t.inband[:, None]
        t.inner = band[..., 1:-1] & band[..., :-2] & band[..., 2:]
    centre = m[..., 1:-1]
    is_max = t.inner & (centre > m[..., :-2]) & (centre >= m[..., 2:])
    values = np.where(is_max, centre, -1.0)
    # the CANDIDATES largest, in any order (each is refined on its own, the largest counts)
    order = np.argpartition(-values, CANDIDATES - 1, axis=-1)[..., :CANDIDATES]
    shape = order.shape
    rows = np.arange(values.size // values.shape[-1])[:, None]
    value = values.reshape(-1, values.shape[-1])[rows, order.reshape(rows.size, -1)].reshape(shape)
    x = t.x[np.arange(shape[0])[:, None, None, None], order + 1]
    edges = t.edges.get(shape)
    if edges is None:
        edges = t.edges[shape] = (
            np.broadcast_to(t.lo[:, None, :, None], shape),
            np.broadcast_to(t.hi[:, None, :, None], shape),
            np.broadcast_to(t.step[:, None, None, None], shape),
        )
    return (x, value, *edges)


def refine(
    st: Stack,
    params: tuple[np.ndarray, ...] | None,
    xc: np.ndarray,
    valid: np.ndarray,
    best: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    h: np.ndarray,
) -> np.ndarray:
    """Successive parabolic interpolation of log|R| in log omega from the grid maxima ``xc``
    (M, P, n_h, n_c) (stencil +-h, h / 4 per step, kept inside each band); the largest |R|
    seen at each candidate."""
    stencil = _STENCIL
    lo3, hi3 = lo[..., None], hi[..., None]
    # np.minimum(np.maximum(x, lo), hi) is np.clip(x, lo, hi), without its Python wrapper
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(REFINE_STEPS):
            pts = np.minimum(np.maximum(xc[..., None] + h[..., None] * stencil, lo3), hi3)
            y = own_host(st, pts, params)
            ly = np.log(np.maximum(y, 1e-300))
            best = np.maximum(best, np.where(valid, y.max(axis=-1), 0.0))
            l0, l1, l2 = ly[..., 0], ly[..., 1], ly[..., 2]
            curv = l0 - 2.0 * l1 + l2
            shift = 0.5 * h * (l0 - l2) / curv
            down = -h
            uphill = np.where(l2 > l0, h, down)
            shift = np.where(curv < 0.0, np.minimum(np.maximum(shift, down), h), uphill)
            xc = np.minimum(np.maximum(xc + shift, lo), hi)
            h = 0.25 * h
    y = own_host(st, xc[..., None], params)[..., 0]
    return np.maximum(best, np.where(valid, y, 0.0))
