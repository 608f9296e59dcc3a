"""Receptances of the wheelset with and without absorbers (physics.md §1-2).

All functions are vectorised: frequency on the last axis, designs (batches of absorber
parameters, or of host modal data) broadcast over leading axes. Angular frequency in rad/s.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dvatool.model.wheelset import TorsionModel

Spring = Callable[[np.ndarray], np.ndarray]
"""A frequency-dependent complex spring: ``omega [rad/s] (n_freq,) -> k*(omega) [N m/rad]``
(e.g. a viscoelastic layer, ``g G*(f, T)``)."""


def modal_frf(
    omega: np.ndarray,
    natural_omega: np.ndarray,
    damping_ratio: np.ndarray,
    modal_inertia: np.ndarray,
) -> np.ndarray:
    """Modal receptances ``1 / (mu_k (omega_k^2 - omega^2 + 2 j zeta_k omega_k omega))``.

    A rigid-body mode (omega_k = 0) gives ``-1 / (mu_0 omega^2)`` (physics.md §1).

    Parameters
    ----------
    omega : ndarray (n_freq,), angular frequency. [rad/s]
    natural_omega, damping_ratio, modal_inertia : ndarray (..., n_modes). [rad/s], [-], [kg m^2]

    Returns
    -------
    ndarray (..., n_freq, n_modes), complex. [rad/(N m)]
    """
    w = np.asarray(omega, dtype=float)[:, None]
    wk = np.asarray(natural_omega, dtype=float)[..., None, :]
    zk = np.asarray(damping_ratio, dtype=float)[..., None, :]
    mu = np.asarray(modal_inertia, dtype=float)[..., None, :]
    return 1.0 / (mu * (wk**2 - w**2 + 2j * zk * wk * w))


def host_receptance(
    model: TorsionModel,
    omega: np.ndarray,
    rows: Sequence[int],
    cols: Sequence[int],
    *,
    natural_omega: np.ndarray | None = None,
    damping_ratio: np.ndarray | None = None,
) -> np.ndarray:
    """Rotational receptance matrix ``H_ij = sum_k phi_k(i) phi_k(j) q_k`` between stations.

    Parameters
    ----------
    model : the wheelset.
    omega : ndarray (n_freq,). [rad/s]
    rows, cols : station indices of the response and excitation points.
    natural_omega, damping_ratio : optional (..., n_modes) overrides of the host's modal data,
        for batches of perturbed hosts. [rad/s], [-]

    Returns
    -------
    ndarray (..., n_freq, len(rows), len(cols)), complex. [rad/(N m)]
    """
    wk = model.omega if natural_omega is None else natural_omega
    zk = model.damping_ratios if damping_ratio is None else damping_ratio
    q = modal_frf(omega, wk, zk, model.modal_inertias)
    phi_r = model.shapes[list(rows), :]
    phi_c = model.shapes[list(cols), :]
    return np.einsum("ik,...fk,jk->...fij", phi_r, q, phi_c)


def absorber_compliance(
    omega: np.ndarray,
    inertia: np.ndarray,
    stiffness: np.ndarray,
    damping: np.ndarray,
    loss_factor: np.ndarray | float = 0.0,
    *,
    springs: Sequence[Spring | None] | None = None,
) -> np.ndarray:
    """Inverse of the absorber's dynamic stiffness seen from the axle, ``1 / Z(omega)``.

    With the complex spring ``kappa = k_a (1 + j eta) + j omega c_a`` (Kelvin-Voigt for eta = 0,
    hysteretic for c_a = 0), ``Z = -omega^2 J_a kappa / (kappa - omega^2 J_a)`` (physics.md §2),
    whose inverse is ``1 / kappa - 1 / (omega^2 J_a)``: the spring in series with the inertia.

    Parameters
    ----------
    omega : ndarray (n_freq,). [rad/s]
    inertia, stiffness, damping, loss_factor : ndarray (..., n_abs).
        [kg m^2], [N m/rad], [N m s/rad], [-]
    springs : optional, one :data:`Spring` or None per absorber; where given, ``kappa`` is
        ``spring(omega)`` instead (a frequency-dependent material, physics.md §3) and that
        absorber's stiffness, damping and loss factor are not used.

    Returns
    -------
    ndarray (..., n_freq, n_abs), complex. [rad/(N m)]
    """
    w = np.asarray(omega, dtype=float)[:, None]
    ja = np.asarray(inertia, dtype=float)[..., None, :]
    ka = np.asarray(stiffness, dtype=float)[..., None, :]
    ca = np.asarray(damping, dtype=float)[..., None, :]
    eta = np.asarray(loss_factor, dtype=float)
    eta = eta[..., None, :] if eta.ndim else eta
    kappa = ka * (1.0 + 1j * eta) + 1j * w * ca
    for j, spring in enumerate(springs or ()):
        if spring is not None:
            kappa[..., j] = spring(w[:, 0])
    return 1.0 / kappa - 1.0 / (w**2 * ja)


def woodbury_coupling(
    h_rc: np.ndarray,
    h_rd: np.ndarray,
    h_dd: np.ndarray,
    h_dc: np.ndarray,
    compliance: np.ndarray,
) -> np.ndarray:
    """Receptance with absorbers attached, by the Woodbury identity (physics.md §2).

    ``H'_rc = H_rc - H_rD (Z_D^-1 + H_DD)^-1 H_Dc``, exact for the given host H. Absorbers at
    the same station are allowed (the columns of D repeat).

    Parameters
    ----------
    h_rc : (..., n_freq, n_r, n_c) host receptance between response and excitation points.
    h_rd : (..., n_freq, n_r, n_abs) host receptance from the absorber stations.
    h_dd : (..., n_freq, n_abs, n_abs) host receptance among the absorber stations.
    h_dc : (..., n_freq, n_abs, n_c) host receptance to the absorber stations.
    compliance : (..., n_freq, n_abs) the absorbers' ``1 / Z``.

    Returns
    -------
    (..., n_freq, n_r, n_c) complex. [rad/(N m)]
    """
    n_abs = compliance.shape[-1]
    if n_abs == 1:
        a = compliance[..., 0] + h_dd[..., 0, 0]
        return h_rc - h_rd[..., :, :1] * h_dc[..., :1, :] / a[..., None, None]
    system = h_dd + compliance[..., :, None] * np.eye(n_abs)
    h_dc_b = np.broadcast_to(h_dc, system.shape[:-1] + h_dc.shape[-1:])
    return h_rc - h_rd @ np.linalg.solve(system, h_dc_b)


def coupled_receptance(
    model: TorsionModel,
    omega: np.ndarray,
    rows: Sequence[int],
    cols: Sequence[int],
    absorber_stations: Sequence[int],
    inertia: np.ndarray,
    stiffness: np.ndarray,
    damping: np.ndarray,
    loss_factor: np.ndarray | float = 0.0,
    *,
    natural_omega: np.ndarray | None = None,
    damping_ratio: np.ndarray | None = None,
    springs: Sequence[Spring | None] | None = None,
) -> np.ndarray:
    """Rotational receptance between stations with absorbers attached. [rad/(N m)]

    Parameters
    ----------
    model : the wheelset.
    omega : ndarray (n_freq,). [rad/s]
    rows, cols : station indices of response and excitation.
    absorber_stations : station index of each absorber (n_abs,).
    inertia, stiffness, damping, loss_factor : ndarray (..., n_abs) absorber parameters.
        [kg m^2], [N m/rad], [N m s/rad], [-]
    natural_omega, damping_ratio : optional host overrides (..., n_modes).
    springs : optional frequency-dependent springs, as in :func:`absorber_compliance`.

    Returns
    -------
    ndarray (..., n_freq, len(rows), len(cols)), complex.
    """
    d = list(absorber_stations)
    rows, cols = list(rows), list(cols)
    everything = rows + cols + d
    h_all = host_receptance(
        model,
        omega,
        everything,
        everything,
        natural_omega=natural_omega,
        damping_ratio=damping_ratio,
    )
    nr, nc = len(rows), len(cols)
    ir = slice(0, nr)
    ic = slice(nr, nr + nc)
    idd = slice(nr + nc, nr + nc + len(d))
    h_rc = h_all[..., ir, ic]
    if not d:
        return h_rc
    comp = absorber_compliance(omega, inertia, stiffness, damping, loss_factor, springs=springs)
    return woodbury_coupling(
        h_rc, h_all[..., ir, idd], h_all[..., idd, idd], h_all[..., idd, ic], comp
    )


def rolling_receptance(
    model: TorsionModel,
    omega: np.ndarray,
    station: int,
    absorber_stations: Sequence[int] = (),
    inertia: np.ndarray | None = None,
    stiffness: np.ndarray | None = None,
    damping: np.ndarray | None = None,
    loss_factor: np.ndarray | float = 0.0,
    *,
    natural_omega: np.ndarray | None = None,
    damping_ratio: np.ndarray | None = None,
    springs: Sequence[Spring | None] | None = None,
) -> np.ndarray:
    """Direct rolling-direction receptance at a wheel, ``R_xx = r^2 H_ww`` (physics.md §1). [m/N]

    Parameters
    ----------
    model : the wheelset (its rolling radius r [m]).
    omega : ndarray (n_freq,). [rad/s]
    station : index of the wheel station.
    absorber_stations, inertia, stiffness, damping, loss_factor, springs : as in
        :func:`coupled_receptance`; no absorbers when ``absorber_stations`` is empty.

    Returns
    -------
    ndarray (..., n_freq), complex. [m/N]
    """
    d = list(absorber_stations)
    if _single_design(inertia, stiffness, damping, loss_factor, natural_omega, damping_ratio):
        return _rolling_single(
            model,
            omega,
            station,
            d,
            inertia,
            stiffness,
            damping,
            loss_factor,
            natural_omega,
            damping_ratio,
            springs,
        )
    empty = np.zeros(0)
    h = coupled_receptance(
        model,
        omega,
        [station],
        [station],
        d,
        empty if inertia is None else inertia,
        empty if stiffness is None else stiffness,
        empty if damping is None else damping,
        loss_factor,
        natural_omega=natural_omega,
        damping_ratio=damping_ratio,
        springs=springs,
    )
    return model.rolling_radius**2 * h[..., 0, 0]


def _single_design(*arrays) -> bool:
    """True when no argument has a batch axis (one design: the fast path applies)."""
    return all(a is None or np.ndim(a) <= 1 for a in arrays)


def _rolling_single(
    model,
    omega,
    station,
    d,
    inertia,
    stiffness,
    damping,
    loss_factor,
    natural_omega,
    damping_ratio,
    springs,
) -> np.ndarray:
    """:func:`rolling_receptance` for one design (:func:`rolling_receptance_function`). [m/N]"""
    return rolling_receptance_function(
        model,
        station,
        d,
        inertia,
        stiffness,
        damping,
        loss_factor,
        natural_omega=natural_omega,
        damping_ratio=damping_ratio,
        springs=springs,
    )(omega)


def rolling_receptance_function(
    model: TorsionModel,
    station: int,
    absorber_stations: Sequence[int] = (),
    inertia: np.ndarray | None = None,
    stiffness: np.ndarray | None = None,
    damping: np.ndarray | None = None,
    loss_factor: np.ndarray | float = 0.0,
    *,
    natural_omega: np.ndarray | None = None,
    damping_ratio: np.ndarray | None = None,
    springs: Sequence[Spring | None] | None = None,
) -> Callable[[np.ndarray], np.ndarray]:
    """:func:`rolling_receptance` of one design as a function ``omega [rad/s] -> R [m/N]``,
    what does not depend on the frequency prepared once (a peak finder calls it many times).

    The modal sum for every needed station pair at once as two real matrix products,
    ``Re q @ W`` and ``Im q @ W`` with ``W[k, (x, y)] = phi_k(x) phi_k(y)`` and
    ``q_k = conj(D_k) / |D_k|^2``, ``D_k = mu_k (omega_k^2 - omega^2) + 2 j zeta_k omega_k
    mu_k omega``; then the Woodbury form ``R = r^2 (h_rr - u^T S^-1 u)``, ``S = diag(1/Z_a) +
    H_DD``, ``u = H_Dr`` (physics.md §2) in closed form for one or two absorbers (a solve per
    frequency for more). Same result as the batched path to round-off.
    """
    d = list(absorber_stations)
    wk = np.asarray(model.omega if natural_omega is None else natural_omega, dtype=float)
    zk = np.asarray(model.damping_ratios if damping_ratio is None else damping_ratio, dtype=float)
    mu = np.asarray(model.modal_inertias, dtype=float)
    n_abs = len(d)
    stations = [station, *d]
    unique = list(dict.fromkeys(stations))
    where = [unique.index(x) for x in stations]
    phi = model.shapes[unique, :]  # (U, n_modes)
    pairs = [(i, j) for i in range(len(unique)) for j in range(i, len(unique))]
    weights = np.stack([phi[i] * phi[j] for i, j in pairs], axis=1)  # (n_modes, P)
    stiff = mu * wk**2
    loss = 2.0 * mu * zk * wk
    r2 = model.rolling_radius**2

    def column(a: int, b: int) -> int:
        i, j = sorted((where[a], where[b]))
        return pairs.index((i, j))

    cols = {(a, b): column(a, b) for a in range(n_abs + 1) for b in range(n_abs + 1)}

    def receptance(omega: np.ndarray) -> np.ndarray:
        w = np.asarray(omega, dtype=float)
        re = stiff - np.multiply.outer(w * w, mu)  # (n_freq, n_modes)
        im = np.multiply.outer(w, loss)
        scale = 1.0 / (re * re + im * im)
        h_re = (re * scale) @ weights
        h_im = (im * scale) @ weights
        h = h_re - 1j * h_im  # (n_freq, P)

        def entry(a: int, b: int) -> np.ndarray:
            return h[:, cols[(a, b)]]

        if n_abs == 0:
            return r2 * entry(0, 0)
        comp = absorber_compliance(w, inertia, stiffness, damping, loss_factor, springs=springs)
        if n_abs == 1:
            u = entry(1, 0)
            return r2 * (entry(0, 0) - u * u / (comp[:, 0] + entry(1, 1)))
        if n_abs == 2:
            u1, u2 = entry(1, 0), entry(2, 0)
            s11, s22, s12 = comp[:, 0] + entry(1, 1), comp[:, 1] + entry(2, 2), entry(1, 2)
            det = s11 * s22 - s12 * s12
            return r2 * (entry(0, 0) - (u1 * u1 * s22 - 2.0 * u1 * u2 * s12 + u2 * u2 * s11) / det)
        s_mat = np.empty((w.size, n_abs, n_abs), dtype=complex)
        u = np.empty((w.size, n_abs, 1), dtype=complex)
        for a in range(n_abs):
            u[:, a, 0] = entry(1 + a, 0)
            for b in range(n_abs):
                s_mat[:, a, b] = entry(1 + a, 1 + b) + (comp[:, a] if a == b else 0.0)
        y = np.linalg.solve(s_mat, u)
        return r2 * (entry(0, 0) - np.sum(u[:, :, 0] * y[:, :, 0], axis=1))

    return receptance


def assembled_receptance(
    model: TorsionModel,
    omega: np.ndarray,
    station: int,
    absorber_stations: Sequence[int],
    inertia: np.ndarray,
    stiffness: np.ndarray,
    damping: np.ndarray,
) -> np.ndarray:
    """Reference: the same rotational receptance by direct assembly and one solve per frequency.

    The host in modal coordinates (diagonal mu_k, mu_k omega_k^2, 2 zeta_k omega_k mu_k) plus one
    extra degree of freedom per absorber coupled through ``theta_d = sum_k phi_k(d) q_k``;
    ``(K - omega^2 M + j omega C) x = f`` solved at each frequency. Slow; for tests and
    benchmarks (physics.md §2: "both must agree to round-off"). [rad/(N m)]
    """
    n_m = model.n_modes
    n_a = len(absorber_stations)
    n = n_m + n_a
    mass = np.zeros((n, n))
    stiff = np.zeros((n, n))
    damp = np.zeros((n, n))
    mu, wk, zk = model.modal_inertias, model.omega, model.damping_ratios
    mass[:n_m, :n_m] = np.diag(mu)
    stiff[:n_m, :n_m] = np.diag(mu * wk**2)
    damp[:n_m, :n_m] = np.diag(2 * zk * wk * mu)
    for a, d in enumerate(absorber_stations):
        coupling = np.zeros(n)
        coupling[:n_m] = model.shapes[d, :]
        coupling[n_m + a] = -1.0
        stiff += stiffness[a] * np.outer(coupling, coupling)
        damp += damping[a] * np.outer(coupling, coupling)
        mass[n_m + a, n_m + a] = inertia[a]
    force = np.zeros(n, dtype=complex)
    force[:n_m] = model.shapes[station, :]
    out = np.empty(len(omega), dtype=complex)
    for i, w in enumerate(omega):
        x = np.linalg.solve(stiff - w**2 * mass + 1j * w * damp, force)
        out[i] = force[:n_m].real @ x[:n_m]
    return out
