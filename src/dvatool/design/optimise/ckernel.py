"""The optimisers' searches in C: the peak objective and Nelder-Mead of one search per call.

:mod:`dvatool.design.optimise._cpeak` (``_cpeak.c``, built at install time where a C compiler
is there; setup.py, optional) evaluates the objective of
:meth:`~dvatool.design.optimise.problem.OptimisationProblem.objectives` (the full-grid peak
measure of :func:`dvatool.design.optimise.stack.measures`, physics.md §2) and runs the bounded
Nelder-Mead of :func:`dvatool.design.optimise.simplex.nelder_mead` on it, step for step, in
one call: a search costs its evaluations' arithmetic, not a numpy call per step (issue 29:
``design`` optimised, ``place``). It covers the searches of absorbers without
frequency-dependent springs on peak targets on the same hosts (H-infinity, robust or not, any
response stations) with one or two absorbers installed; the others, and every search where
the module is not built, take the numpy path. The two agree to round-off (complex division is
numpy's, Smith's algorithm; the Woodbury forms written out as in
:mod:`~dvatool.design.optimise.stack`), and the searches are the same, step for step, designs
equal to the bit on the shipped configs and a generated family
(tests/identities/test_optimise_ckernel.py). Three or more absorbers stay on numpy: their
Woodbury form is a LAPACK solve whose round-off C does not reproduce, and a joint search of
three absorbers can follow round-off to another ridge (0.003-0.9 dB apart on 3 of 14
generated three-absorber wheelsets when C solved them).

:data:`ENABLED` False switches the C path off (the benchmarks' and tests' baseline).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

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
MAX_ABSORBERS = 2  # more: the numpy path (module docstring)
MAX_TARGETS = 64
MAX_FREE = 64


def _flat(a: np.ndarray) -> np.ndarray:
    """A C-contiguous float64 copy-or-view; complex as (re, im) pairs."""
    a = np.ascontiguousarray(a)
    if np.iscomplexobj(a):
        return np.ascontiguousarray(a.astype(complex)).view(np.float64)
    return np.ascontiguousarray(a, dtype=np.float64)


def _grid_context(st: Stack) -> tuple[np.ndarray, ...]:
    """The design-independent arrays of a one-member stack (cached on it), in ``_cpeak.c``'s
    order: dims (without the free count), offsets, x, omega, 1 / (omega^2 J_a), the Woodbury
    blocks rr (n_h, N), u, v (n_abs, n_h, N), dd (n_abs, n_abs, n_h, N), the band masks
    (n_h, N), log band edges (n_t, n_h), grid steps (n_t,), None for the references (n_t,
    n_h; :func:`context` gives the targets'), omega_k^2
    and 2 zeta_k omega_k of the scaled hosts (n_s, n_modes), the modal pair weights (n_r,
    n_modes, Q), the inertias (n_abs,)."""
    parts = st.parts if st.parts is not None else {}
    st.parts = parts
    found = parts.get("c_context")
    if found is not None:
        return found
    rc, rd, dd, dc = st.blocks  # (1, n_r, n_s, N, ., .)
    n_r, n_s, n = rc.shape[1], rc.shape[2], rc.shape[3]
    n_a = st.inertia.shape[-1]
    n_h = n_r * n_s
    omega = st.omega[0, 0]
    rr = rc[0, ..., 0, 0].reshape(n_h, n)
    u = np.moveaxis(rd[0, ..., 0, :].reshape(n_h, n, n_a), -1, 0)
    v = np.moveaxis(dc[0, ..., :, 0].reshape(n_h, n, n_a), -1, 0)
    d = np.moveaxis(
        np.broadcast_to(dd[0], (n_r, n_s, n, n_a, n_a)).reshape(n_h, n, n_a, n_a), (-2, -1), (0, 1)
    )
    sizes = [t.x.shape[-1] for t in st.targets]
    wk = st.host_omega
    found = (
        np.array([n_a, wk.shape[1], n_r, n_s, len(st.targets)], dtype=float),
        np.concatenate([[0], np.cumsum(sizes)]).astype(float),
        _flat(np.concatenate([t.x[0] for t in st.targets])),
        _flat(omega),
        _flat(1.0 / (omega[None, :] ** 2 * st.inertia[0][:, None])),
        _flat(rr),
        _flat(u),
        _flat(v),
        _flat(d),
        _flat(np.concatenate([t.inband[0] for t in st.targets], axis=-1).astype(float)),
        _flat(np.stack([t.lo[0] for t in st.targets])),
        _flat(np.stack([t.hi[0] for t in st.targets])),
        _flat(np.array([t.step[0] for t in st.targets])),
        None,  # the references: the targets' own (context), the stack's may predate them
        _flat(wk**2),
        _flat((2.0 * st.damping)[None, :] * wk),
        _flat(st.weights[0].real),
        _flat(st.inertia[0]),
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
    not built or switched off, a frequency-dependent spring, an H2 target, targets on
    different hosts, more than :data:`MAX_ABSORBERS` absorbers."""
    if not (AVAILABLE and ENABLED) or not targets:
        return None
    if problem.laws or any(s is not None for s in problem.fixed):
        return None
    if any(f.spring is not None for f in free) or any(t.criterion != "peak" for t in targets):
        return None
    if len({t.scales.tobytes() for t in targets}) != 1:
        return None
    n_a = len(problem.stations)
    n_free = sum(f.size for f in free)
    if not 1 <= n_a <= MAX_ABSORBERS or len(targets) > MAX_TARGETS or not 1 <= n_free <= MAX_FREE:
        return None
    if any(t.x.size < 3 for t in targets):
        return None
    st = problem.peak_stack(list(targets))
    grid = _grid_context(st)
    k, c, eta = (np.asarray(p, dtype=float) for p in problem.params[:3])
    rows = []
    for f in free:
        rows.append((f.index, 0.0, f.k0))
        rows.append((f.index, 1.0, f.c0))
    dims = np.concatenate([grid[0], [n_free, st.r2]])
    reference = _flat(np.stack([np.broadcast_to(t.reference, t.lo.shape) for t in targets]))
    return (
        dims,
        *grid[1:13],
        reference,
        *grid[14:],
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


def peaks(ctx: tuple[np.ndarray, ...], zs: np.ndarray) -> np.ndarray:
    """The resonance peaks (n_p, n_t, n_h) [m/N] of each design ``zs`` (n_p, n_free)."""
    zs = _flat(np.atleast_2d(zs))
    n_t, n_h = int(ctx[0][4]), int(ctx[0][2] * ctx[0][3])
    out = np.empty((zs.shape[0], n_t, n_h))
    _cpeak.peaks(ctx, zs, out)
    return out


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
    from dvatool.design.optimise.simplex import MAXFEV, SUCCESS, SimplexResult

    sim = _flat(np.array(simplex, dtype=float))
    x = np.empty(sim.shape[1])
    fun, nfev, ok = _cpeak.nelder_mead(
        ctx, sim, _flat(lower), _flat(upper), float(xatol), float(fatol), int(maxfev), x
    )
    return SimplexResult(x, float(fun), bool(ok), SUCCESS if ok else MAXFEV, int(nfev))
