"""The time-stepping kernel of :mod:`dvatool.simulate.integrate`: exponential (ETD2RK) steps.

One step of Cox & Matthews' second-order exponential Runge-Kutta scheme (ETD2RK, J. Comput.
Phys. 176, 2002, Eq. 22) for ``z' = L z + P u(z, t)``:

    a       = Phi z_n + P1 u(z_n, t_n)
    z_{n+1} = a + P2 (u(a, t_{n+1}) - u(z_n, t_n))

with ``Phi = exp(L h)``, ``P1 = h phi_1(L h) P``, ``P2 = h phi_2(L h) P`` computed once. The linear
part (modes, absorbers, creep linearised at the operating point) is integrated exactly; only the
creep law's departure from its linearisation, ``u``, is approximated (second order in h).

The creep law is read from a table (cubic Hermite in creepage, linear in normal load) so that
numba can compile the kernel. numba is a dependency of dvatool (pyproject.toml); where it cannot
be imported (a platform without a numba build, say) the same functions run uncompiled, as plain
Python over numpy arrays: the same scheme, much slower (``dvatool simulate`` warns).
"""

from __future__ import annotations

import numpy as np

try:  # numba is a dependency; the uncompiled fallback is for where it cannot be imported
    import numba

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - depends on the environment
    numba = None
    HAVE_NUMBA = False


def _table_force(nu, load, nu0, dnu, load0, dload, force, slope):
    """Creep force from the table at one point: cubic Hermite in nu, linear in load. [N]"""
    n_nu = force.shape[1]
    n_load = force.shape[0]
    s = (nu - nu0) / dnu
    i = int(np.floor(s))
    if i < 0:
        i = 0
        s = 0.0
    elif i > n_nu - 2:
        i = n_nu - 2
        s = float(n_nu - 1)
    t = s - i
    p = (load - load0) / dload
    j = int(np.floor(p))
    if j < 0:
        j = 0
        p = 0.0
    elif j > n_load - 2:
        j = n_load - 2
        p = float(n_load - 1)
    w = p - j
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
    n_c = u.shape[0]
    for c in range(n_c):
        vel = np.dot(p.velocity_map[c], z)
        nu = p.creepage[c] + p.radius[c] * vel / p.speed
        load = p.load[c] + p.shaker_gain[c] * shaker[k]
        f = _table_force(nu, load, p.nu0, p.dnu, p.load0[c], p.dload[c], p.force[c], p.slope[c])
        lin = p.force_ss[c] + p.beta[c] * p.radius[c] * vel / p.speed
        u[c] = p.input_scale[c] * (f - lin)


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
    n_c = p.radius.shape[0]
    u0 = np.zeros(n_c)
    u1 = np.zeros(n_c)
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


if HAVE_NUMBA:  # pragma: no branch
    _table_force = numba.njit(cache=True)(_table_force)
    _residual = numba.njit(cache=True)(_residual)
    _store = numba.njit(cache=True)(_store)
    _run = numba.njit(cache=True)(_run)


def run_steps(z, shaker, stride, out, phi, p1, p2, params):
    """Compiled (numba) or plain ETD2RK loop; see :func:`_run`."""
    return _run(z, shaker, stride, out, phi, p1, p2, params)
