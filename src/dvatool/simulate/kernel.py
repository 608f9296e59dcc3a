"""The time-stepping kernel of :mod:`dvatool.simulate.integrate`: exponential (ETD2RK) steps.

One step of Cox & Matthews' second-order exponential Runge-Kutta scheme (ETD2RK, J. Comput.
Phys. 176, 2002, Eq. 22) for ``z' = L z + P u(z, t)``:

    a       = Phi z_n + P1 u(z_n, t_n)
    z_{n+1} = a + P2 (u(a, t_{n+1}) - u(z_n, t_n))

with ``Phi = exp(L h)``, ``P1 = h phi_1(L h) P``, ``P2 = h phi_2(L h) P`` computed once. The linear
part (modes, absorbers, creep linearised at the operating point) is integrated exactly; only the
creep law's departure from its linearisation, ``u``, is approximated (second order in h).

The creep law is read from a table (cubic Hermite in creepage, linear in normal load), so the
loop is a few array reads and multiply-adds per step. There are three implementations of this
one loop; the first one available is used (:data:`KERNEL`):

``"c"``
    :mod:`dvatool.simulate._ckernel`, the loop below written in C (``_ckernel.c``), built at
    install time when a C compiler is there (``setup.py``, optional): nothing to compile at run
    time and nothing to import but the module itself (no numba).
``"numba"``
    the functions of this module compiled by numba (a dependency) on first use and cached next
    to the module; numba is imported only on this path.
``"python"``
    the same functions uncompiled, plain Python over numpy arrays: the same scheme, 25-30x
    slower than numba and 50-70x slower than C (``dvatool simulate`` warns).

The three agree to round-off (tests/identities/test_simulate_kernels.py): the C loop sums the
matrix-vector products in index order, numba through BLAS.
"""

from __future__ import annotations

from typing import Any

import numpy as np

try:  # built at install time where a C compiler is there (setup.py)
    from dvatool.simulate import _ckernel
except ImportError:  # pragma: no cover - depends on the install
    _ckernel = None


def _numba_available() -> bool:
    import importlib.util

    return importlib.util.find_spec("numba") is not None


HAVE_NUMBA = _numba_available()  # installed (whether or not the loop uses it)
KERNEL = "c" if _ckernel is not None else ("numba" if HAVE_NUMBA else "python")


def _cell(s, n):
    """The table cell of grid coordinate ``s`` on ``n`` points, clamped to the table's ends
    (below: cell 0 at its start; above: the last cell at its end), and ``s`` - cell."""
    i = int(np.floor(s))
    if i < 0:
        i = 0
        s = 0.0
    elif i > n - 2:
        i = n - 2
        s = float(n - 1)
    return i, s - i


def _table_force(nu, load, nu0, dnu, load0, dload, force, slope):
    """Creep force from the table at one point: cubic Hermite in nu, linear in load. [N]"""
    i, t = _cell((nu - nu0) / dnu, force.shape[1])
    j, w = _cell((load - load0) / dload, force.shape[0])
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    f_lo = (
        h00 * force[j, i]
        + h10 * dnu * slope[j, i]
        + h01 * force[j, i + 1]
        + h11 * dnu * slope[j, i + 1]
    )
    f_hi = (
        h00 * force[j + 1, i]
        + h10 * dnu * slope[j + 1, i]
        + h01 * force[j + 1, i + 1]
        + h11 * dnu * slope[j + 1, i + 1]
    )
    return (1.0 - w) * f_lo + w * f_hi


def _residual(z, k, shaker, u, p):
    """Creep law minus its linearisation at each contact (the nonlinear input u)."""
    # p: a KernelParams named tuple (numba compiles attribute access on it)
    # with vertical bending the load also follows the state (load_map, its force's slope
    # load_slope linearised in L) and P's last column takes the shaker force itself
    n_c = p.radius.shape[0]
    for c in range(n_c):
        vel = np.dot(p.velocity_map[c], z)
        nu = p.creepage[c] + p.radius[c] * vel / p.speed
        load = p.load[c] + p.shaker_gain[c] * shaker[k]
        lin = p.force_ss[c] + p.beta[c] * p.radius[c] * vel / p.speed
        if p.has_load_map:
            d_load = np.dot(p.load_map[c], z)
            load = load + d_load
            lin = lin + p.load_slope[c] * d_load
        f = _table_force(nu, load, p.nu0, p.dnu, p.load0[c], p.dload[c], p.force[c], p.slope[c])
        u[c] = p.input_scale[c] * (f - lin)
    if u.shape[0] > n_c:
        u[n_c] = shaker[k]


def _store(out, row, z):
    """``out[row, :] = z`` as a loop (numba compiles a slice assignment ~1.7 s slower)."""
    for i in range(z.shape[0]):
        out[row, i] = z[i]


def _run(z, shaker, stride, out, phi, p1, p2, p):
    """Advance ``z`` over ``len(shaker) - 1`` steps, storing every ``stride``-th state in ``out``.

    ``shaker[k]`` is the shaker force at step k [N]; ``out`` has one row per stored step
    (row 0 = the initial state). Returns the final state.
    """
    n_steps = shaker.shape[0] - 1
    n_u = p1.shape[1]
    u0 = np.zeros(n_u)
    u1 = np.zeros(n_u)
    row = 0
    _store(out, 0, z)
    for k in range(n_steps):
        _residual(z, k, shaker, u0, p)
        a = phi @ z + p1 @ u0
        _residual(a, k + 1, shaker, u1, p)
        z = a + p2 @ (u1 - u0)
        if (k + 1) % stride == 0:
            row += 1
            _store(out, row, z)
    return z


_COMPILED: dict[str, Any] = {}


def compiled_run(kernel: str = "numba") -> Any:
    """The loop :func:`_run` compiled by numba (``kernel="numba"``: numba imported and the
    loop compiled on the first call, or loaded from its on-disk cache) or plain (``"python"``).

    The compiled loop and its callees live in a namespace of their own, so that this module's
    functions stay plain Python (the ``"python"`` kernel, and the checks that call them)."""
    if kernel == "python":
        return _run
    if "run" not in _COMPILED:
        import types

        import numba

        jit = numba.njit(cache=True)
        space = dict(globals())
        for fun in (_cell, _table_force, _residual, _store, _run):
            space[fun.__name__] = jit(types.FunctionType(fun.__code__, space, fun.__name__))
        _COMPILED["run"] = space["_run"]
    return _COMPILED["run"]


def run_steps(z, shaker, stride, out, phi, p1, p2, params, *, kernel: str | None = None):
    """Advance ``z`` over ``len(shaker) - 1`` ETD2RK steps (see :func:`_run`), every
    ``stride``-th state into ``out`` (row 0 = ``z``); returns the final state.

    ``kernel``: ``"c"``, ``"numba"`` or ``"python"`` (None: :data:`KERNEL`, the fastest one
    there is).
    """
    kernel = KERNEL if kernel is None else kernel
    if kernel != "c":
        return compiled_run(kernel)(z, shaker, stride, out, phi, p1, p2, params)
    if _ckernel is None:
        raise RuntimeError("the C kernel (dvatool.simulate._ckernel) is not built")
    if out.dtype != np.float64 or not out.flags.c_contiguous or not out.flags.writeable:
        raise ValueError("out: a writable C-contiguous float64 array is needed")

    def f8(a: Any) -> np.ndarray:
        return np.ascontiguousarray(a, dtype=np.float64)

    p = params
    z = f8(z)
    z_out = np.empty_like(z)
    _ckernel.run(
        z,
        f8(shaker),
        int(stride),
        out,
        f8(phi),
        f8(p1),
        f8(p2),
        z_out,
        f8(p.velocity_map),
        f8(p.creepage),
        f8(p.radius),
        float(p.speed),
        f8(p.load),
        f8(p.shaker_gain),
        f8(p.load0),
        float(p.nu0),
        f8(p.dload),
        float(p.dnu),
        f8(p.force),
        f8(p.slope),
        f8(p.force_ss),
        f8(p.beta),
        f8(p.input_scale),
        f8(p.load_map),
        f8(p.load_slope),
        int(p.has_load_map),
    )
    return z_out
