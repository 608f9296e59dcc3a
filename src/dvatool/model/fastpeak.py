"""Band peaks of the rolling-direction receptance for many designs at once (physics.md §2).

A dense frequency grid per design costs thousands of receptance evaluations. Here each peak is
found from the coupled system's poles instead: every local maximum of |R(omega)| on the real
axis lies near the real part of a pole, so a peak is located by starting a safeguarded Newton
iteration on ``log |R|^2`` there, with R, R' and R'' evaluated analytically (a handful of
evaluations per peak). Poles come from the eigenvalues of the state-space (companion) form of
host modes plus absorbers, or - much cheaper, for scattered designs around a nominal one - by
Newton's method on ``1 / R`` started from the nominal design's poles, with the eigenvalue path
as a fallback for every design where that tracking is not conclusive. All functions are
vectorised over designs (leading axis); angular frequency in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING

import numpy as np

from dvatool.model.wheelset import TorsionModel

if TYPE_CHECKING:
    from dvatool.ring.mounted import RingSpring


@dataclass(frozen=True)
class PeakSystem:
    """What does not change from design to design: the mode shapes at the response and
    absorber stations, the modal inertias and the rolling radius.

    Attributes
    ----------
    shapes : ndarray (n_modes, 1 + n_abs), phi_k at [response station, absorber stations]. [-]
    modal_inertias : ndarray (n_modes,). [kg m^2]
    rolling_radius : r. [m]
    """

    shapes: np.ndarray
    modal_inertias: np.ndarray
    rolling_radius: float
    springs: tuple[RingSpring | None, ...] = ()  # per absorber; () or None: constant springs

    @property
    def has_rings(self) -> bool:
        return any(s is not None for s in self.springs)

    @classmethod
    def from_model(
        cls, model: TorsionModel, station: int, absorber_stations: list[int]
    ) -> PeakSystem:
        idx = [station, *absorber_stations]
        return cls(
            shapes=np.asarray(model.shapes[idx, :].T, dtype=float),
            modal_inertias=np.asarray(model.modal_inertias, dtype=float),
            rolling_radius=float(model.rolling_radius),
        )

    def without_absorbers(self) -> PeakSystem:
        """The same host with no absorber attached."""
        return PeakSystem(self.shapes[:, :1], self.modal_inertias, self.rolling_radius)

    def with_springs(self, springs: tuple[RingSpring | None, ...]) -> PeakSystem:
        """The same host with frequency-dependent (ring) springs on some absorbers."""
        return replace(self, springs=tuple(springs))

    @property
    def n_absorbers(self) -> int:
        return self.shapes.shape[1] - 1

    @property
    def n_modes(self) -> int:
        return self.shapes.shape[0]


@dataclass(frozen=True)
class DesignBatch:
    """A batch of n designs: absorber parameters and host modal data, one row per design.

    Attributes
    ----------
    inertia, stiffness, damping, loss_factor : ndarray (n, n_abs).
        [kg m^2], [N m/rad], [N m s/rad], [-]
    natural_omega, damping_ratio : ndarray (n, n_modes), host modal data. [rad/s], [-]
    """

    inertia: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    loss_factor: np.ndarray
    natural_omega: np.ndarray
    damping_ratio: np.ndarray
    temperature: np.ndarray | None = None  # (n, 1) ring temperature [degC]; None: no ring

    def __len__(self) -> int:
        return int(self.natural_omega.shape[0])

    def rows(self, index: slice | np.ndarray) -> DesignBatch:
        return DesignBatch(
            **{
                f.name: None if getattr(self, f.name) is None else getattr(self, f.name)[index]
                for f in fields(self)
            }
        )

    def without_absorbers(self) -> DesignBatch:
        empty = np.zeros((len(self), 0))
        return DesignBatch(empty, empty, empty, empty, self.natural_omega, self.damping_ratio)


# --------------------------------------------------------------------------------------------
# Receptance and its frequency derivatives
# --------------------------------------------------------------------------------------------


def _column(values: np.ndarray) -> np.ndarray | float:
    """A design column as a contiguous array, or as a plain number when every design shares
    it (numpy broadcasts a number at no memory cost: the common case of a few parameters
    perturbed and the rest at their nominal values)."""
    col = np.ascontiguousarray(values, dtype=float)
    if col.size and np.all(col == col[0]):
        return float(col[0])
    return col


class _Kernel:
    """Per-chunk evaluation of R and its derivatives, one frequency per design.

    Works on per-mode and per-absorber columns (1-D arrays over designs, or numbers), with
    the host receptance computed only once per distinct station pair.
    """

    def __init__(self, system: PeakSystem, batch: DesignBatch) -> None:
        self.n = len(batch)
        self.r2 = system.rolling_radius**2
        mu = system.modal_inertias
        wk, zk = batch.natural_omega, batch.damping_ratio
        self.mu = [float(m) for m in mu]
        self.stiff = [_column(mu[k] * wk[:, k] ** 2) for k in range(system.n_modes)]
        self.visc = [_column(2.0 * mu[k] * zk[:, k] * wk[:, k]) for k in range(system.n_modes)]
        n_abs = system.n_absorbers
        self.n_abs = n_abs
        self.kappa = [
            _complex_column(batch.stiffness[:, a] * (1.0 + 1j * batch.loss_factor[:, a]))
            for a in range(n_abs)
        ]
        self.c = [_column(batch.damping[:, a]) for a in range(n_abs)]
        self.inv_j = [_column(1.0 / batch.inertia[:, a]) for a in range(n_abs)]
        springs = system.springs or (None,) * n_abs
        self.ring = [None] * n_abs  # (spring, T, k_a, c_a) for a ring absorber
        for a, spring in enumerate(springs):
            if spring is None:
                continue
            if batch.temperature is None:
                raise ValueError("a ring spring needs the batch's temperature")
            self.ring[a] = (
                spring,
                _column(batch.temperature[:, 0]),
                _column(batch.stiffness[:, a]),
                _column(batch.damping[:, a]),
            )
        # distinct stations among [response, absorbers] and the host pairs needed
        cols = [tuple(system.shapes[:, i]) for i in range(n_abs + 1)]
        unique: list[tuple[float, ...]] = []
        self.where = []
        for c in cols:
            if c not in unique:
                unique.append(c)
            self.where.append(unique.index(c))
        self.phi = np.array(unique).T  # (n_modes, U)
        self.pairs = sorted(
            {
                tuple(sorted((self.where[i], self.where[j])))
                for i in range(n_abs + 1)
                for j in (0, i)
            }
            | {
                tuple(sorted((self.where[1 + a], self.where[1 + b])))
                for a in range(n_abs)
                for b in range(n_abs)
            }
        )

    def take(self, index: np.ndarray) -> _Kernel:
        """The same kernel for a subset of the designs."""
        out = object.__new__(_Kernel)
        out.__dict__.update(self.__dict__)
        out.n = int(index.size)
        for name in ("stiff", "visc", "kappa", "c", "inv_j"):
            setattr(out, name, [v if np.ndim(v) == 0 else v[index] for v in getattr(self, name)])
        out.ring = [
            None if r is None else (r[0], *(v if np.ndim(v) == 0 else v[index] for v in r[1:]))
            for r in self.ring
        ]
        return out

    def host(self, w: np.ndarray, order: int) -> dict[tuple[int, int], list[np.ndarray]]:
        real = not np.iscomplexobj(w)
        w2 = w * w
        out: dict[tuple[int, int], list] = {p: [0.0] * (order + 1) for p in self.pairs}
        for k, mu in enumerate(self.mu):
            visc = self.visc[k]
            undamped = np.ndim(visc) == 0 and visc == 0.0
            if real and undamped:  # e.g. the rigid-body mode: q is real
                q = 1.0 / (self.stiff[k] - mu * w2)
                d1 = (-2.0 * mu) * w
            elif real:
                q = _recip_parts(self.stiff[k] - mu * w2, visc * w)
                d1 = _complex((-2.0 * mu) * w, visc) if order else None
            else:
                q = _recip((self.stiff[k] - mu * w2) + 1j * (visc * w))
                d1 = (-2.0 * mu) * w + 1j * visc
            qs = [q]
            if order >= 1:
                qq = q * q
                qs.append(-d1 * qq)
            if order >= 2:
                qs.append((2.0 * mu + 2.0 * (d1 * d1) * q) * qq)
            for p in self.pairs:
                weight = float(self.phi[k, p[0]] * self.phi[k, p[1]])
                if weight == 0.0:
                    continue
                acc = out[p]
                for i, qi in enumerate(qs):
                    acc[i] = acc[i] + (qi if weight == 1.0 else weight * qi)
        return out

    def evaluate(self, w: np.ndarray, order: int) -> list[np.ndarray]:
        h = self.host(w, order)

        def entry(x: int, y: int) -> list:
            return h[tuple(sorted((x, y)))]

        r0 = entry(self.where[0], self.where[0])
        if self.n_abs == 0:
            return [self.r2 * _full(v, self.n) for v in r0]
        # compliances 1/Z = 1/kappa - 1/(w^2 J) and derivatives
        comp = []
        complex_w = np.iscomplexobj(w)
        iw2 = 1.0 / (w * w)
        iw3 = iw2 / w if order >= 1 else None
        iw4 = iw2 * iw2 if order >= 2 else None
        for a in range(self.n_abs):
            c, inv_j = self.c[a], self.inv_j[a]
            if self.ring[a] is not None:
                comp.append(self._ring_terms(a, w, order, iw2, iw3, iw4))
                continue
            if complex_w:
                ik = _recip(self.kappa[a] + 1j * (c * w))
            else:
                kappa = self.kappa[a]
                ik = _recip_parts(np.real(kappa), np.imag(kappa) + c * w)
            terms = [ik - inv_j * iw2]
            if order >= 1:
                ik2 = ik * ik
                terms.append((-1j * c) * ik2 + (2.0 * inv_j) * iw3)
            if order >= 2:
                terms.append((-2.0 * c * c) * (ik2 * ik) - (6.0 * inv_j) * iw4)
            comp.append(terms)
        na = self.n_abs
        d = [self.where[1 + a] for a in range(na)]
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
        u = [[entry(d[a], self.where[0])[i] for a in range(na)] for i in range(order + 1)]
        inv = _inverse(s[0], self.n)

        def dot(x: list, y: list) -> np.ndarray:
            total = x[0] * y[0]
            for a in range(1, na):
                total = total + x[a] * y[a]
            return total

        def apply(m: list, v: list) -> list:
            return [dot(m[a], v) for a in range(na)]

        y = apply(inv, u[0])
        out = [self.r2 * (r0[0] - dot(u[0], y))]
        if order >= 1:
            s1y = apply(s[1], y)
            out.append(self.r2 * (r0[1] - (2.0 * dot(u[1], y) - dot(y, s1y))))
        if order >= 2:
            y1 = apply(inv, [u[1][a] - s1y[a] for a in range(na)])
            f2 = (
                2.0 * dot(u[2], y)
                + 2.0 * dot(u[1], y1)
                - 2.0 * dot(y1, s1y)
                - dot(y, apply(s[2], y))
            )
            out.append(self.r2 * (r0[2] - f2))
        return [_full(v, self.n) for v in out]

    def _ring_terms(self, a: int, w, order: int, iw2, iw3, iw4) -> list:
        """1/Z = 1/k*(omega, T) - 1/(omega^2 J) of a ring absorber and its derivatives, with
        k*' and k*'' by central differences (relative step 1e-4: truncation ~1e-8, roundoff
        ~1e-12 of k*; only Newton's steps use them, the peak value is |R| itself)."""
        if np.iscomplexobj(w):
            raise ValueError("a ring spring is evaluated on the real frequency axis only")
        spring, t, k, c = self.ring[a]
        inv_j = self.inv_j[a]
        kap = spring.spring(w, t, k, c)
        ik = _recip(kap)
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


def _recip(z: np.ndarray) -> np.ndarray:
    """1 / z for a complex array, as conj(z) / |z|^2 (numpy's complex division is several
    times slower; the magnitudes here are far from over- or underflow)."""
    if np.ndim(z) == 0:
        return 1.0 / z
    return _recip_parts(z.real, z.imag)


def _recip_parts(re: np.ndarray, im: np.ndarray) -> np.ndarray:
    """1 / (re + j im) from the real and imaginary parts."""
    scale = 1.0 / (re * re + im * im)
    return _complex(re * scale, -(im * scale))


def _complex(re: np.ndarray | float, im: np.ndarray | float) -> np.ndarray:
    """re + j im without the temporaries of ``re + 1j * im``."""
    shape = np.broadcast_shapes(np.shape(re), np.shape(im))
    out = np.empty(shape, dtype=complex)
    out.real = re
    out.imag = im
    return out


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
        return [[_recip(m[0][0])]]
    if size == 2:
        if m[0][1] is m[1][0]:  # symmetric (always, here): one off-diagonal term
            det = _recip(m[0][0] * m[1][1] - m[0][1] * m[0][1])
            off = -(m[0][1] * det)
            return [[m[1][1] * det, off], [off, m[0][0] * det]]
        det = _recip(m[0][0] * m[1][1] - m[0][1] * m[1][0])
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
    return _Kernel(system, batch).evaluate(np.asarray(omega), order)


def receptance(system: PeakSystem, omega: np.ndarray, batch: DesignBatch) -> np.ndarray:
    """Rolling-direction receptance R at one frequency per design. [m/N]"""
    return receptance_derivatives(system, omega, batch, order=0)[0]


# --------------------------------------------------------------------------------------------
# Poles
# --------------------------------------------------------------------------------------------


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


_VECTOR_FIELDS = (
    "inertia",
    "stiffness",
    "damping",
    "loss_factor",
    "natural_omega",
    "damping_ratio",
)


def design_vector(batch: DesignBatch) -> np.ndarray:
    """Every design quantity side by side (n, 4 n_abs + 2 n_modes): J, k, c, eta, omega_k,
    zeta_k (SI; the order of :class:`DesignBatch`)."""
    return np.concatenate([getattr(batch, name) for name in _VECTOR_FIELDS], axis=1)


def _from_vector(x: np.ndarray, n_abs: int, n_modes: int) -> DesignBatch:
    parts = np.split(x, np.cumsum([n_abs] * 4 + [n_modes]), axis=1)
    return DesignBatch(*parts[:6])


@dataclass(frozen=True)
class PoleSeeds:
    """A nominal design's positive-frequency poles and their first derivatives with respect
    to every design quantity: the predictor ``p ~ p0 + (x - x0) @ jacobian``. ``offsets``:
    where the nominal's local maximum of |R| near each pole lies, ``(f_peak - Re p) / |Im p|``
    (a better start for the peak search of a nearby design than Re p itself)."""

    poles: np.ndarray  # (m,) [rad/s]
    vector: np.ndarray  # (q,) x0
    jacobian: np.ndarray  # (q, m)
    offsets: np.ndarray | None = None  # (m,) [-]
    peaks: np.ndarray | None = None  # (m,) nominal local maximum near each pole [rad/s]
    peak_jacobian: np.ndarray | None = None  # (q, m) its derivatives; NaN: not predicted

    def predict_peaks(self, batch: DesignBatch) -> np.ndarray | None:
        """Linear prediction of each pole's local maximum of |R| for every design (n, m)
        (NaN where the nominal maximum is not this pole's own); None without peak data."""
        if self.peaks is None or self.peak_jacobian is None:
            return None
        dx = design_vector(batch) - self.vector
        used = np.flatnonzero(np.any(dx != 0.0, axis=0))
        if used.size == 0:
            return np.broadcast_to(self.peaks, (len(batch), self.peaks.size)).copy()
        return self.peaks + dx[:, used] @ self.peak_jacobian[used]

    def predict(self, batch: DesignBatch) -> np.ndarray:
        dx = design_vector(batch) - self.vector
        used = np.flatnonzero(np.any(dx != 0.0, axis=0))
        if used.size == 0:
            return np.broadcast_to(self.poles, (len(batch), self.poles.size)).copy()
        return self.poles + dx[:, used] @ self.jacobian[used]


def pole_seeds(system: PeakSystem, nominal: DesignBatch, *, step: float = 1e-6) -> PoleSeeds:
    """Poles of a one-row ``nominal`` batch and their derivatives by finite differences of
    :func:`coupled_poles` (one eigenvalue problem per design quantity)."""
    scale = float(np.max(nominal.natural_omega))
    p0 = positive_frequency_poles(coupled_poles(system, nominal), scale)[0]
    p0 = p0[np.isfinite(p0)]
    x0 = design_vector(nominal)[0]
    q = x0.size
    na, nm = system.n_absorbers, system.n_modes
    h = step * np.where(x0 != 0.0, np.abs(x0), 1.0)
    shifted = x0 + np.diag(h)
    all_poles = coupled_poles(system, _from_vector(shifted, na, nm))
    jac = np.zeros((q, p0.size), dtype=complex)
    for j in range(q):
        cand = all_poles[j]
        nearest = np.argmin(np.abs(cand[None, :] - p0[:, None]), axis=1)
        with np.errstate(all="ignore"):
            jac[j] = (cand[nearest] - p0) / h[j]
    # a derivative that did not come out finite only weakens the predictor (tracking and the
    # eigenvalue fallback still decide)
    jac[~np.isfinite(jac)] = 0.0
    width = np.abs(p0.imag)
    offsets = np.zeros(p0.size)
    peaks = np.full(p0.size, np.nan)
    peak_jac = np.full((q, p0.size), np.nan)
    # the peak predictor's finite-difference step: large enough against the (1e-13-converged)
    # peak location's noise, small enough for a linear model
    hp = 1e-4 * np.where(x0 != 0.0, np.abs(x0), 1.0)
    both = _from_vector(np.vstack([x0[None, :], x0 + np.diag(hp)]), na, nm)
    if nominal.temperature is not None:
        both = replace(both, temperature=np.repeat(nominal.temperature, q + 1, axis=0))
    for j in range(p0.size):
        lo = max(p0[j].real - 4.0 * width[j], 1e-3 * p0[j].real)
        hi = p0[j].real + 4.0 * width[j]
        start = np.broadcast_to(p0[None, j : j + 1], (q + 1, 1))
        found = refine_maxima(
            system, both, np.full(q + 1, lo), np.full(q + 1, hi), start, iterations=40, tol=1e-13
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
    return PoleSeeds(p0, x0, jac, offsets, peaks, peak_jac)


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
    (:meth:`PoleSeeds.predict`). Tracking is conclusive when every pole converged and no two
    converged to the same pole (otherwise a pole may be missed, and the caller falls back to
    :func:`coupled_poles`).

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
    kernel = _Kernel(system, batch)
    converged = np.zeros((n, m), dtype=bool)
    with np.errstate(all="ignore"):
        for j in range(m):
            w = p[:, j]
            active = np.arange(n)
            sub = kernel
            for _ in range(iterations):
                wa = w[active]
                r, r1 = sub.evaluate(wa, 1)
                step = r * _recip(r1)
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


# --------------------------------------------------------------------------------------------
# Peaks
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BandPeak:
    """Band maxima of |R| for n designs: value [m/N] and frequency [rad/s]; ``exact_poles``
    counts the designs whose poles came from the eigenvalue fallback."""

    magnitude: np.ndarray
    omega: np.ndarray
    exact_poles: int = 0


def _poles_near_band(poles: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Designs whose pole lies within three half-bandwidths of the band [lo, hi]. [rad/s]"""
    with np.errstate(invalid="ignore"):
        reach = 3.0 * np.abs(poles.imag)
        near = np.isfinite(poles) & (poles.real > lo - reach) & (poles.real < hi + reach)
    return np.flatnonzero(near)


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
) -> BandPeak:
    """Largest |R| on [lo, hi] per design, from local searches started at Re(poles).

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
    """
    n = len(batch)
    lo = np.broadcast_to(np.asarray(lo, dtype=float), (n,))
    hi = np.broadcast_to(np.asarray(hi, dtype=float), (n,))
    best = np.abs(receptance(system, _shared(lo), batch))
    best_w = lo.copy()
    edge = np.abs(receptance(system, _shared(hi), batch))
    better = edge > best
    best = np.where(better, edge, best)
    best_w = np.where(better, hi, best_w)
    for j in range(poles.shape[1]):
        p = poles[:, j]
        idx = _poles_near_band(p, lo, hi)
        if idx.size == 0:
            continue
        every = idx.size == n
        kernel = _Kernel(system, batch if every else batch.rows(idx))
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
        for _ in range(iterations):
            wa, aa, ba, wm = w[active], a[active], b[active], wmax[active]
            r, r1, r2 = sub.evaluate(wa, 2)
            mag = np.abs(r)
            improved = mag > top[active]
            top[active[improved]] = mag[improved]
            top_w[active[improved]] = wa[improved]
            inv_r = _recip(r)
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
        best[idx] = top
        best_w[idx] = top_w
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
    """Band maximum of |R| for every design of a batch (one chunk of bounded size).

    Poles from :func:`track_poles` when ``seeds`` (a nominal design's poles,
    :func:`pole_seeds`) are given, only those predicted near the band, with
    :func:`coupled_poles` for every design where tracking is not conclusive (a pole lost,
    two merged, or one that ended far from its prediction); from :func:`coupled_poles` for all
    designs otherwise. Host-only batches (no absorbers) use the host poles in closed form.

    Parameters
    ----------
    lo, hi : ndarray (n,) or float, band edges. [rad/s]

    Returns
    -------
    :class:`BandPeak` with the fallback count in ``exact_poles``.
    """
    n = len(batch)
    scale = float(np.max(batch.natural_omega)) if batch.natural_omega.size else 1.0
    fallback = 0
    if batch.inertia.shape[1] > 0 and system.has_rings:
        poles = ring_poles(system, batch, lo, hi)
        peak = refine_maxima(system, batch, lo, hi, poles)
        return BandPeak(peak.magnitude, peak.omega, n)
    if batch.inertia.shape[1] == 0:
        system = system.without_absorbers()
        poles = host_poles(batch)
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
        poles, ok = track_poles(system, batch, predicted)
        with np.errstate(invalid="ignore"):
            ok &= np.all(np.abs(poles - predicted) <= 0.1 * np.abs(predicted), axis=1)
        bad = np.flatnonzero(~ok)
        fallback = int(bad.size)
        if bad.size:
            exact = positive_frequency_poles(coupled_poles(system, batch.rows(bad)), scale)
            width = max(poles.shape[1], exact.shape[1])
            merged = np.full((n, width), np.nan + 0j)
            merged[:, : poles.shape[1]] = poles
            merged[bad] = np.nan
            merged[bad, : exact.shape[1]] = exact
            poles = merged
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
    peak = refine_maxima(system, batch, lo, hi, poles, starts=starts)
    return BandPeak(peak.magnitude, peak.omega, fallback)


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
    :func:`refine_maxima` then climbs |R|^2 with the true k*(omega, T).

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
        idx = _poles_near_band(p, lo, hi)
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


def dense_grid_peak(
    system: PeakSystem, batch: DesignBatch, lo: float, hi: float, points: int = 20_000
) -> np.ndarray:
    """Reference: max |R| over a dense log grid, design by design (slow; tests, benchmarks)."""
    grid = np.geomspace(lo, hi, points)
    out = np.empty(len(batch))
    for i in range(len(batch)):
        one = batch.rows(np.full(points, i))
        out[i] = np.abs(receptance(system, grid, one)).max()
    return out
