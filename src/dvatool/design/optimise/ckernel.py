"""The optimisers' searches in C: the peak objective and Nelder-Mead of one search per call.

:mod:`dvatool.design.optimise._cpeak` (``_cpeak.c``, built at install time where a C compiler
is there; setup.py, optional) evaluates the objective of
:meth:`~dvatool.design.optimise.problem.OptimisationProblem.objectives` (the full-grid peak
measure of :func:`dvatool.design.optimise.stack.measures`, physics.md §2) and runs the bounded
Nelder-Mead of :func:`dvatool.design.optimise.simplex.nelder_mead` on it, step for step, in
one call: a search costs its evaluations' arithmetic, not a numpy call per step (issue 29:
``design`` optimised, ``place``). It covers the searches of absorbers without
frequency-dependent springs on peak targets (H-infinity, robust or not, any response
stations, a robust absorber beside a nominal one) with one to :data:`MAX_ABSORBERS` absorbers
installed; the others (H2, material springs), and every search where the module is not built,
take the numpy path. The two agree to round-off (complex division is numpy's, Smith's
algorithm; the one- and two-absorber Woodbury forms written out as in
:mod:`~dvatool.design.optimise.stack`, Gaussian elimination with partial pivoting beyond,
where numpy calls LAPACK), and the searches are the same, step for step: designs equal to
the bit, or within 1e-13 relative, on the shipped configs and a generated family of one to
three absorbers (tests/identities/test_optimise_ckernel.py).

:data:`ENABLED` False switches the C path off (the benchmarks' and tests' baseline).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.design.optimise.simplex import MAXFEV, SUCCESS, SimplexResult

try:  # built at install time where a C compiler is there (setup.py)
    from dvatool.design.optimise import _cpeak
except ImportError:  # pragma: no cover - depends on the install
    _cpeak = None

if TYPE_CHECKING:
    from dvatool.design.optimise.problem import OptimisationProblem, Target
    from dvatool.design.optimise.search import FreeParameters
    from dvatool.design.optimise.stack import Stack

AVAILABLE = _cpeak is not None
ENABLED = True  # False: every search takes the numpy path
MAX_ABSORBERS = 8  # the C Woodbury solve's limit
MAX_TARGETS = 64
MAX_FREE = 64


def _flat(a: np.ndarray) -> np.ndarray:
    """A C-contiguous float64 copy-or-view; complex as (re, im) pairs."""
    if np.iscomplexobj(a):
        return np.ascontiguousarray(a, dtype=complex).view(np.float64)
    return np.ascontiguousarray(a, dtype=np.float64)


def _target_context(st: Stack) -> tuple[np.ndarray, ...]:
    """The design-independent arrays of a one-target, one-member stack (cached on it):
    x, omega, 1 / (omega^2 J_a) (n_abs, n_f), the Woodbury blocks rr (n_h, n_f), u, v
    (n_abs, n_h, n_f), dd (n_abs, n_abs, n_h, n_f), the band mask (n_h, n_f), log band edges
    (n_h,) twice, the grid step, omega_k^2 and 2 zeta_k omega_k of the scaled hosts (n_s,
    n_modes), the number of scaled hosts."""
    parts = st.parts if st.parts is not None else {}
    st.parts = parts
    found = parts.get("c_context")
    if found is not None:
        return found
    rc, rd, dd, dc = st.blocks  # (1, n_r, n_s, n_f, ., .)
    n_r, n_s, n = rc.shape[1], rc.shape[2], rc.shape[3]
    n_a = st.inertia.shape[-1]
    n_h = n_r * n_s
    (t,) = st.targets
    omega = st.omega[0, 0]
    d = np.broadcast_to(dd[0], (n_r, n_s, n, n_a, n_a)).reshape(n_h, n, n_a, n_a)
    wk = st.host_omega
    found = (
        t.x[0],
        omega,
        1.0 / (omega[None, :] ** 2 * st.inertia[0][:, None]),
        rc[0, ..., 0, 0].reshape(n_h, n),
        np.moveaxis(rd[0, ..., 0, :].reshape(n_h, n, n_a), -1, 0),
        np.moveaxis(dc[0, ..., :, 0].reshape(n_h, n, n_a), -1, 0),
        np.moveaxis(d, (-2, -1), (0, 1)),
        t.inband[0].astype(float),
        t.lo[0],
        t.hi[0],
        t.step[0],
        wk**2,
        (2.0 * st.damping)[None, :] * wk,
        n_s,
    )
    parts["c_context"] = found
    return found


def context(
    problem: OptimisationProblem,
    targets: Sequence[Target],
    free: Sequence[FreeParameters],
) -> tuple[np.ndarray, ...] | None:
    """The ``_cpeak`` context of a search (its problem's current parameters, the free ones
    as ``apply_batch`` sets them), or None where the search takes the numpy path: the module
    not built or switched off, a frequency-dependent spring, an H2 target, more than
    :data:`MAX_ABSORBERS` absorbers. Each target keeps its own hosts (a robust target's scaled
    hosts beside a nominal one's)."""
    if not (AVAILABLE and ENABLED) or not targets:
        return None
    if problem.laws or any(s is not None for s in problem.fixed):
        return None
    if any(f.spring is not None for f in free) or any(t.criterion != "peak" for t in targets):
        return None
    n_a = len(problem.stations)
    n_free = sum(f.size for f in free)
    if not 1 <= n_a <= MAX_ABSORBERS or len(targets) > MAX_TARGETS or not 1 <= n_free <= MAX_FREE:
        return None
    if any(t.x.size < 3 for t in targets):
        return None
    parts = [_target_context(problem.peak_stack([t])) for t in targets]
    st = problem.peak_stack([targets[0]])
    weights = st.weights[0]  # (n_r, n_modes, Q), the same for every target

    def joined(i: int, axis: int = 0) -> np.ndarray:
        return _flat(np.concatenate([p[i] for p in parts], axis=axis))

    def by_cell(i: int) -> np.ndarray:
        """(..., n_h, n_f) blocks of every target, their cells joined on the last axis."""
        lead = np.shape(parts[0][i])[:-2]
        return _flat(np.concatenate([np.reshape(p[i], lead + (-1,)) for p in parts], axis=-1))

    k, c, eta = (np.asarray(p, dtype=float) for p in problem.params[:3])
    rows = []
    for f in free:
        rows.append((f.index, 0.0, f.k0))
        rows.append((f.index, 1.0, f.c0))
    sizes = [t.x.size for t in targets]
    reference = np.concatenate([np.broadcast_to(t.reference, t.lo.shape) for t in targets])
    return (
        np.array(
            [n_a, st.host_omega.shape[1], len(problem.responses), len(targets), n_free, st.r2]
        ),
        np.concatenate([[0], np.cumsum(sizes)]).astype(float),
        np.array([p[13] for p in parts], dtype=float),
        joined(0),
        joined(1),
        joined(2, axis=1),
        by_cell(3),
        by_cell(4),
        by_cell(5),
        by_cell(6),
        by_cell(7),
        joined(8),
        joined(9),
        _flat(np.array([p[10] for p in parts], dtype=float)),
        _flat(reference),
        joined(11),
        joined(12),
        _flat(weights.real),
        _flat(st.inertia[0]),
        _flat(k),
        _flat(c),
        _flat(eta),
        _flat(np.array(rows, dtype=float)),
    )


def objectives(ctx: tuple[np.ndarray, ...], zs: np.ndarray) -> np.ndarray:
    """The objective of each free-parameter vector ``zs`` (n_p, n_free): (n_p,)."""
    zs = _flat(np.atleast_2d(zs))
    out = np.empty(zs.shape[0])
    _cpeak.objectives(ctx, zs, out)
    return out


def peaks(ctx: tuple[np.ndarray, ...], zs: np.ndarray) -> list[np.ndarray]:
    """The resonance peaks [m/N] of each design ``zs`` (n_p, n_free): one array (n_p, n_h)
    per target."""
    zs = _flat(np.atleast_2d(zs))
    n_h = (ctx[2] * ctx[0][2]).astype(int)
    out = np.empty((zs.shape[0], int(n_h.sum())))
    _cpeak.peaks(ctx, zs, out)
    return np.split(out, np.cumsum(n_h)[:-1], axis=1)


def nelder_mead(
    ctx: tuple[np.ndarray, ...],
    simplex: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    *,
    xatol: float,
    fatol: float,
    maxfev: int,
) -> Any:
    """:func:`dvatool.design.optimise.simplex.nelder_mead` from ``simplex`` (n + 1, n) on
    the context's objective, in C: a
    :class:`~dvatool.design.optimise.simplex.SimplexResult`."""
    sim = _flat(np.array(simplex, dtype=float))
    x = np.empty(sim.shape[1])
    fun, nfev, ok = _cpeak.nelder_mead(
        ctx, sim, _flat(lower), _flat(upper), float(xatol), float(fatol), int(maxfev), x
    )
    return SimplexResult(x, float(fun), bool(ok), SUCCESS if ok else MAXFEV, int(nfev))
