"""The rolling-direction receptance and its frequency derivatives for many designs at once.

One frequency per design (real, or complex at a pole), R, R' and R'' in closed form from the
Woodbury form of physics.md §2: the cost per design is a few modal sums, whatever the number of
designs (leading axis). Angular frequency in rad/s.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from dvatool.model.complexmath import complex_of_parts, reciprocal, reciprocal_of_parts
from dvatool.model.design_batch import DesignBatch, PeakSystem, column_extremes


def _column(values: np.ndarray) -> np.ndarray | float:
    """A design column as a contiguous array, or as a plain number when every design shares
    it (numpy broadcasts a number at no memory cost: the common case of a few parameters
    perturbed and the rest at their nominal values)."""
    col = np.ascontiguousarray(values, dtype=float)
    if col.size and np.all(col == col[0]):
        return float(col[0])
    return col


class ReceptanceKernel:
    """Per-chunk evaluation of R and its derivatives, one frequency per design.

    Works on per-mode and per-absorber columns (1-D arrays over designs, or numbers), with
    the host receptance computed only once per distinct station pair.
    """

    def __init__(self, system: PeakSystem, batch: DesignBatch) -> None:
        self.n = len(batch)
        self.r2 = system.rolling_radius**2
        mu = system.modal_inertias
        wk, zk = batch.natural_omega, batch.damping_ratio
        self.mu = np.asarray(mu, dtype=float).tolist()
        nm = system.n_modes
        if self.n:
            (w_lo, w_hi), (z_lo, z_hi) = column_extremes(wk), column_extremes(zk)
            constant = (w_hi == w_lo) & (z_hi == z_lo)
        else:
            constant = np.ones(nm, dtype=bool)
        first_w = wk[0] if self.n else np.zeros(nm)
        first_z = zk[0] if self.n else np.zeros(nm)
        self.stiff = (mu * first_w**2).tolist()
        self.visc = (2.0 * mu * first_z * first_w).tolist()
        self.varying = [int(k) for k in np.flatnonzero(~constant)]  # per-design host modes
        for k in self.varying:
            self.stiff[k] = mu[k] * wk[:, k] ** 2
            self.visc[k] = 2.0 * mu[k] * zk[:, k] * wk[:, k]
        n_abs = system.n_absorbers
        self.n_abs = n_abs
        self.kappa = [
            _complex_column(batch.stiffness[:, a] * (1.0 + 1j * batch.loss_factor[:, a]))
            for a in range(n_abs)
        ]
        self.c = [_column(batch.damping[:, a]) for a in range(n_abs)]
        self.inv_j = [_column(1.0 / batch.inertia[:, a]) for a in range(n_abs)]
        self.ring = _ring_columns(system, batch)
        self.where, self.phi, self.pairs = _station_pairs(system.shapes)
        # per mode, the station pairs it reaches and phi_k(x) phi_k(y) (None: exactly 1)
        products = [(p, (self.phi[:, p[0]] * self.phi[:, p[1]]).tolist()) for p in self.pairs]
        self.weights = [
            [(p, None if w[k] == 1.0 else w[k]) for p, w in products if w[k] != 0.0]
            for k in range(nm)
        ]
        self.series = _FarModes.of(self.phi, self.pairs, mu, first_w, first_z, constant)

    def take(self, index: np.ndarray) -> ReceptanceKernel:
        """The same kernel for a subset of the designs."""
        out = object.__new__(ReceptanceKernel)
        out.__dict__.update(self.__dict__)
        out.n = int(index.size)
        for name in ("stiff", "visc"):  # per mode: only the modes that vary are arrays
            values = list(getattr(self, name))
            for k in self.varying:
                values[k] = values[k][index]
            setattr(out, name, values)
        for name in ("kappa", "c", "inv_j"):
            setattr(out, name, [v if np.ndim(v) == 0 else v[index] for v in getattr(self, name)])
        out.ring = [
            None if r is None else (r[0], *(v if np.ndim(v) == 0 else v[index] for v in r[1:]))
            for r in self.ring
        ]
        return out

    def host(self, w: np.ndarray, order: int) -> dict[tuple[int, int], list[np.ndarray]]:
        """The host's receptance between every needed station pair, and its derivatives:
        the modal sum of ``phi_k(x) phi_k(y) q_k`` with ``q_k = 1 / (k_k + j omega c_k -
        omega^2 mu_k)``; the modes far from the evaluated frequencies that every design
        shares summed as one power series (:class:`_FarModes`, within 1e-13 of their static
        residual)."""
        real = not np.iscomplexobj(w)
        w2 = w * w
        out: dict[tuple[int, int], list] = {p: [0.0] * (order + 1) for p in self.pairs}
        modes: range | np.ndarray = range(len(self.mu))
        if self.series is not None:
            summed = self.series.add(out, w, order)
            if summed is not None:
                modes = summed
        for k in modes:
            mu = self.mu[k]
            visc = self.visc[k]
            undamped = isinstance(visc, float) and visc == 0.0
            if real and undamped:  # e.g. the rigid-body mode: q is real
                q = 1.0 / (self.stiff[k] - mu * w2)
                d1 = (-2.0 * mu) * w
            elif real:
                q = reciprocal_of_parts(self.stiff[k] - mu * w2, visc * w)
                d1 = complex_of_parts((-2.0 * mu) * w, visc) if order else None
            else:
                q = reciprocal((self.stiff[k] - mu * w2) + 1j * (visc * w))
                d1 = (-2.0 * mu) * w + 1j * visc
            qs = [q]
            if order >= 1:
                qq = q * q
                qs.append(-d1 * qq)
            if order >= 2:
                qs.append((2.0 * mu + 2.0 * (d1 * d1) * q) * qq)
            for p, weight in self.weights[k]:
                acc = out[p]
                for i, qi in enumerate(qs):
                    acc[i] = acc[i] + (qi if weight is None else weight * qi)
        return out

    def compliances(self, w: np.ndarray, order: int) -> list[list[np.ndarray]]:
        """Every absorber's compliance ``1/Z_a = 1/kappa_a - 1/(omega^2 J_a)`` and its
        derivatives, with ``kappa_a = k_a (1 + j eta_a) + j omega c_a`` (or the ring's k*)."""
        comp = []
        complex_w = np.iscomplexobj(w)
        iw2 = 1.0 / (w * w)
        iw3 = iw2 / w if order >= 1 else None
        iw4 = iw2 * iw2 if order >= 2 else None
        for a in range(self.n_abs):
            c, inv_j = self.c[a], self.inv_j[a]
            if self.ring[a] is not None:
                comp.append(_ring_compliance(self.ring[a], inv_j, w, order, iw2, iw3, iw4))
                continue
            if complex_w:
                ik = reciprocal(self.kappa[a] + 1j * (c * w))
            else:
                kappa = self.kappa[a]
                ik = reciprocal_of_parts(np.real(kappa), np.imag(kappa) + c * w)
            terms = [ik - inv_j * iw2]
            if order >= 1:
                ik2 = ik * ik
                terms.append((-1j * c) * ik2 + (2.0 * inv_j) * iw3)
            if order >= 2:
                terms.append((-2.0 * c * c) * (ik2 * ik) - (6.0 * inv_j) * iw4)
            comp.append(terms)
        return comp

    def evaluate(self, w: np.ndarray, order: int) -> list[np.ndarray]:
        """[R, R', R''][: order + 1] at ``w``, one frequency per design. [rad/s]"""
        h = self.host(w, order)
        if self.n_abs == 0:
            return [self.r2 * _full(v, self.n) for v in h[(self.where[0], self.where[0])]]
        out = _woodbury(h, self.compliances(w, order), self.where, self.r2, order, self.n)
        return [_full(v, self.n) for v in out]


SERIES_TOL = 1e-13  # truncation of the far-mode series, relative to their static residual
SERIES_RATIO = 0.35  # a mode enters the series when |omega - c| <= SERIES_RATIO d_k
SERIES_MIN_MODES = 6  # fewer are cheaper one by one (measured: 5-7 cost the same as the series)
SERIES_MAX_DEGREE = 40
SERIES_MAX_ZETA = 0.5  # more heavily damped modes are summed one by one


class _FarModes:
    """The host modes that every design shares, as one power series per station pair around
    the centre of the frequencies each call evaluates (exact, to 1e-13, for the terms of the
    modal sum of physics.md §1 that it replaces).

    A mode's ``q(omega) = 1 / (mu (omega_k^2 + 2 j zeta omega_k omega - omega^2))`` has the
    poles ``p+- = omega_k (j zeta +- sqrt(1 - zeta^2))`` (zeta < 1), so with
    ``Delta = p+ - p-`` and any centre c (partial fractions, geometric series)

        q(omega) = sum_n a_n (omega - c)^n,
        a_n = ((p+ - c)^-(n+1) - (p- - c)^-(n+1)) / (mu Delta),

    ``|a_n| <= 2 / (mu |Delta| d^(n+1))`` with ``d = min |p+- - c|``. A call's frequencies
    lie within r of c (c: the middle of their real parts); a mode enters the series when
    ``r <= SERIES_RATIO d``, ``omega_k <= 2 d`` and zeta <= SERIES_MAX_ZETA, so with
    ``rho = r / d`` the sum truncated after degree N is off by at most
    ``2.31 sum_(n>N) rho^n`` times the mode's static compliance ``1 / (mu omega_k^2)``, its
    first and second derivatives by ``4.62 sum n rho^(n-1)`` and ``9.24 sum n (n - 1)
    rho^(n-2)`` times ``1 / (mu omega_k^3)``, ``1 / (mu omega_k^4)`` (``omega_k^2 / (|Delta|
    d) <= 2 / sqrt(1 - zeta^2) <= 2.31``). N is the smallest degree whose bounds are below
    ``SERIES_TOL`` for the call's largest rho: the modes in the series are exact to 1e-13 of
    their static residual, far below the peak finder's tolerance (1e-4 in log|R|^2). Modes far
    above the band (a fine model's many high modes) all enter around the band's centre; so do
    those far below it. The coefficients cost O(modes x N) numbers per call; an evaluation
    costs N multiply-adds per station pair instead of a few array operations per mode.
    """

    def __init__(self, index, poles, inertia, weights, n_modes) -> None:
        self.n_modes = n_modes
        self.index = index  # the candidate modes (constant, damped below SERIES_MAX_ZETA)
        self.poles = poles  # (m, 2) p+, p-
        self.omega_k = np.abs(poles[:, 0])  # |p+-| = omega_k
        self.scale = 1.0 / (inertia * (poles[:, 0] - poles[:, 1]))  # 1 / (mu Delta)
        self.weights = weights  # {pair: (m,) phi_k(x) phi_k(y)}

    @classmethod
    def of(cls, phi, pairs, mu, wk, zk, constant) -> _FarModes | None:
        far = np.flatnonzero(constant & (wk > 0.0) & (zk <= SERIES_MAX_ZETA))
        if far.size < SERIES_MIN_MODES:
            return None
        w, z = wk[far], zk[far]
        root = np.sqrt(1.0 - z * z)
        poles = w[:, None] * (1j * z[:, None] + np.array([1.0, -1.0]) * root[:, None])
        weights = {p: phi[far, p[0]] * phi[far, p[1]] for p in pairs}
        return cls(far, poles, mu[far], weights, len(wk))

    def add(self, out: dict, w: np.ndarray, order: int) -> np.ndarray | None:
        """Add the series of the modes that enter it for the frequencies ``w`` to ``out``;
        returns the indices of the modes left to sum one by one (None: series not used)."""
        if np.size(w) == 0:
            return None
        re = np.real(w)
        c = 0.5 * (float(np.min(re)) + float(np.max(re)))
        r = float(np.max(np.abs(w - c)))
        d = np.min(np.abs(self.poles - c), axis=1)
        enter = (r <= SERIES_RATIO * d) & (self.omega_k <= 2.0 * d)
        count = int(np.count_nonzero(enter))
        if count < SERIES_MIN_MODES:
            return None
        # rho rounded up to a multiple of 1/256: the degree is cached
        rho = math.ceil(256.0 * r / float(np.min(d[enter]))) / 256.0
        degree = _series_degree(rho)
        if degree is None:
            return None
        s = r if r > 0.0 else 1.0  # coefficients of t = (omega - c) / s: terms below rho^n
        e = 1.0 / (self.poles[enter] - c)  # (count, 2)
        powers = np.cumprod(np.broadcast_to((e * s)[:, :, None], (count, 2, degree + 1)), axis=2)
        # a_n s^n = ((e+ s)^(n+1) - (e- s)^(n+1)) / (s mu Delta)
        coef = (powers[:, 0] - powers[:, 1]) / s
        coef *= self.scale[enter][:, None]
        # every pair's polynomial and its derivatives as one product with the powers of t
        n = np.arange(degree + 1)
        blocks = []
        for p in out:
            cp = self.weights[p][enter] @ coef
            blocks.append(cp)
            if order >= 1:
                blocks.append(np.concatenate([cp[1:] * n[1:], [0.0]]) / s)
            if order >= 2:
                blocks.append(np.concatenate([cp[2:] * (n[2:] * n[1:-1]), [0.0, 0.0]]) / s**2)
        values = _horner_rows(np.stack(blocks), np.ravel((w - c) / s))
        shape = np.shape(w)
        for j, acc in enumerate(out.values()):
            for i in range(order + 1):
                acc[i] = acc[i] + values[j * (order + 1) + i].reshape(shape)
        left = np.ones(self.n_modes, dtype=bool)
        left[self.index[enter]] = False
        return np.flatnonzero(left)


@functools.lru_cache(maxsize=512)
def _series_degree(rho: float) -> int | None:
    """Smallest degree N >= 2 whose truncation bounds (R, R', R'') are below SERIES_TOL."""
    if rho >= 1.0:
        return None
    if rho == 0.0:
        return 2
    n = np.arange(SERIES_MAX_DEGREE + 200, dtype=float)
    for degree in range(2, SERIES_MAX_DEGREE + 1):
        tail = n[degree + 1 :]
        bound = max(
            2.31 * float(np.sum(rho**tail)),
            4.62 * float(np.sum(tail * rho ** (tail - 1))),
            9.24 * float(np.sum(tail * (tail - 1) * rho ** (tail - 2))),
        )
        if bound <= SERIES_TOL:
            return degree
    return None


def _horner_rows(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Every row of ``c`` (B, N + 1) complex as a polynomial ``sum_n c[b, n] t^n`` at ``t``
    (m,): (B, m) complex, by one Horner chain over all rows (two real chains for real t)."""
    if np.iscomplexobj(t):
        acc = np.repeat(c[:, -1:], t.size, axis=1)
        for i in range(c.shape[1] - 2, -1, -1):
            acc *= t
            acc += c[:, i : i + 1]
        return acc
    re = np.repeat(c.real[:, -1:], t.size, axis=1)
    im = np.repeat(c.imag[:, -1:], t.size, axis=1)
    for i in range(c.shape[1] - 2, -1, -1):
        re *= t
        re += c.real[:, i : i + 1]
        im *= t
        im += c.imag[:, i : i + 1]
    return complex_of_parts(re, im)


def _ring_columns(system: PeakSystem, batch: DesignBatch) -> list[tuple | None]:
    """Per absorber: (spring, T, k_a, c_a) for a ring absorber, None for a constant spring."""
    n_abs = system.n_absorbers
    springs = system.springs or (None,) * n_abs
    ring: list[tuple | None] = [None] * n_abs
    for a, spring in enumerate(springs):
        if spring is None:
            continue
        if batch.temperature is None:
            raise ValueError("a ring spring needs the batch's temperature")
        ring[a] = (
            spring,
            _column(batch.temperature[:, 0]),
            _column(batch.stiffness[:, a]),
            _column(batch.damping[:, a]),
        )
    return ring


def _station_pairs(
    shapes: np.ndarray,
) -> tuple[list[int], np.ndarray, list[tuple[int, int]]]:
    """The distinct stations among [response, absorbers] of ``shapes`` (n_modes, 1 + n_abs):
    where each column is among them, their shapes (n_modes, U) and the host pairs needed."""
    n_abs = shapes.shape[1] - 1
    cols = [tuple(shapes[:, i]) for i in range(n_abs + 1)]
    unique: list[tuple[float, ...]] = []
    where = []
    for c in cols:
        if c not in unique:
            unique.append(c)
        where.append(unique.index(c))
    phi = np.array(unique).T
    pairs = sorted(
        {tuple(sorted((where[i], where[j]))) for i in range(n_abs + 1) for j in (0, i)}
        | {tuple(sorted((where[1 + a], where[1 + b]))) for a in range(n_abs) for b in range(n_abs)}
    )
    return where, phi, pairs


def _woodbury(
    h: dict[tuple[int, int], list[np.ndarray]],
    comp: list[list[np.ndarray]],
    where: list[int],
    r2: float,
    order: int,
    n: int,
) -> list[np.ndarray]:
    """R and its derivatives from the host pairs ``h`` and the compliances ``comp``:
    ``R = r^2 (h_rr - u^T S^-1 u)``, ``S = diag(1/Z_a) + H_DD``, ``u = H_Dr`` (the formulas of
    :func:`receptance_derivatives`)."""

    def entry(x: int, y: int) -> list:
        return h[tuple(sorted((x, y)))]

    r0 = entry(where[0], where[0])
    na = len(comp)
    d = [where[1 + a] for a in range(na)]
    s = [
        [
            [
                entry(d[a], d[b])[i] + comp[a][i] if a == b else entry(d[a], d[b])[i]
                for b in range(na)
            ]
            for a in range(na)
        ]
        for i in range(order + 1)
    ]
    u = [[entry(d[a], where[0])[i] for a in range(na)] for i in range(order + 1)]
    inv = _inverse(s[0], n)

    def dot(x: list, y: list) -> np.ndarray:
        total = x[0] * y[0]
        for a in range(1, na):
            total = total + x[a] * y[a]
        return total

    def apply(m: list, v: list) -> list:
        return [dot(m[a], v) for a in range(na)]

    y = apply(inv, u[0])
    out = [r2 * (r0[0] - dot(u[0], y))]
    if order >= 1:
        s1y = apply(s[1], y)
        out.append(r2 * (r0[1] - (2.0 * dot(u[1], y) - dot(y, s1y))))
    if order >= 2:
        y1 = apply(inv, [u[1][a] - s1y[a] for a in range(na)])
        f2 = 2.0 * dot(u[2], y) + 2.0 * dot(u[1], y1) - 2.0 * dot(y1, s1y) - dot(y, apply(s[2], y))
        out.append(r2 * (r0[2] - f2))
    return out


def _ring_compliance(ring: tuple, inv_j, w: np.ndarray, order: int, iw2, iw3, iw4) -> list:
    """1/Z = 1/k*(omega, T) - 1/(omega^2 J) of a ring absorber and its derivatives, with
    k*' and k*'' by central differences (relative step 1e-4: truncation ~1e-8, roundoff
    ~1e-12 of k*; only Newton's steps use them, the peak value is |R| itself)."""
    if np.iscomplexobj(w):
        raise ValueError("a ring spring is evaluated on the real frequency axis only")
    spring, t, k, c = ring
    kap = spring.spring(w, t, k, c)
    ik = reciprocal(kap)
    terms = [ik - inv_j * iw2]
    if order >= 1:
        h = 1e-4
        dw = h * w
        kp = spring.spring(w + dw, t, k, c)
        km = spring.spring(w - dw, t, k, c)
        k1 = (kp - km) / (2.0 * dw)
        ik2 = ik * ik
        terms.append(-(k1 * ik2) + (2.0 * inv_j) * iw3)
        if order >= 2:
            k2 = (kp - 2.0 * kap + km) / (dw * dw)
            terms.append((2.0 * (k1 * k1) * ik - k2) * ik2 - (6.0 * inv_j) * iw4)
    return terms


def _complex_column(values: np.ndarray) -> np.ndarray | complex:
    col = np.ascontiguousarray(values, dtype=complex)
    if col.size and np.all(col == col[0]):
        return complex(col[0])
    return col


def _full(value, n: int) -> np.ndarray:
    return (
        np.broadcast_to(np.asarray(value, dtype=complex), (n,)).copy()
        if np.ndim(value) == 0
        else value
    )


def _inverse(m: list, n: int) -> list:
    """Inverse of a small matrix given as nested lists of per-design arrays."""
    size = len(m)
    if size == 1:
        return [[reciprocal(m[0][0])]]
    if size == 2:
        if m[0][1] is m[1][0]:  # symmetric (always, here): one off-diagonal term
            det = reciprocal(m[0][0] * m[1][1] - m[0][1] * m[0][1])
            off = -(m[0][1] * det)
            return [[m[1][1] * det, off], [off, m[0][0] * det]]
        det = reciprocal(m[0][0] * m[1][1] - m[0][1] * m[1][0])
        return [[m[1][1] * det, -(m[0][1] * det)], [-(m[1][0] * det), m[0][0] * det]]
    stack = np.empty((n, size, size), dtype=complex)
    for a in range(size):
        for b in range(size):
            stack[:, a, b] = m[a][b]
    inv = np.linalg.inv(stack)
    return [[inv[:, a, b] for b in range(size)] for a in range(size)]


def receptance_derivatives(
    system: PeakSystem, omega: np.ndarray, batch: DesignBatch, *, order: int = 2
) -> list[np.ndarray]:
    """R, dR/domega (and d2R/domega2) of the direct rolling-direction receptance.

    ``R = r^2 (h_rr - u^T S^-1 u)`` with ``S = diag(1/Z_a) + H_DD`` and ``u = H_Dr`` (the
    Woodbury form of physics.md §2, H symmetric), differentiated analytically:
    ``f = u^T y``, ``S y = u``; ``f' = 2 u'^T y - y^T S' y``;
    ``f'' = 2 u''^T y + 2 u'^T y' - 2 y'^T S' y - y^T S'' y`` with ``S y' = u' - S' y``.
    Every term is rational in omega, so the same code works at complex omega (poles).

    Parameters
    ----------
    system : static data.
    omega : ndarray (n,), one frequency per design, real or complex. [rad/s]
    batch : n designs (an absorber-free batch gives the host alone).
    order : 0, 1 or 2, highest derivative returned.

    Returns
    -------
    list of ndarray (n,) complex: [R, R', R''][: order + 1]. [m/N], [m s/N], [m s^2/N]
    """
    if batch.inertia.shape[1] == 0:
        system = system.without_absorbers()
    return ReceptanceKernel(system, batch).evaluate(np.asarray(omega), order)


def receptance(system: PeakSystem, omega: np.ndarray, batch: DesignBatch) -> np.ndarray:
    """Rolling-direction receptance R at one frequency per design. [m/N]"""
    return receptance_derivatives(system, omega, batch, order=0)[0]
