"""Track and wheel receptances for the growth model (physics.md §4a "Track", "Wheel").

Rail: an infinite beam, Euler-Bernoulli or Timoshenko, on a two-layer support per rail seat
(pad k_p(1 + j eta_p), sleeper mass m_s per rail seat, ballast k_b(1 + j eta_b)) at spacing d.

- Continuously supported (support smeared over d): the Euler-Bernoulli point receptance in
  closed form, ``R = -(1 + j) / (4 EI k^3)``, ``k^4 = (m omega^2 - s) / EI``, root with
  Re k > 0, Im k <= 0 (Grassie, Gregory, Harrison & Johnson, J. Mech. Eng. Sci. 24 (1982)
  77-90; Thompson, *Railway Noise and Vibration*, 2009, §3.3). Timoshenko: the same infinite
  beam solved by its four state-space waves.
- Discretely supported (periodic supports): the exact infinite periodic beam by Floquet
  (Bloch) waves. The transfer matrix of one bay (beam field, one support, beam field) has two
  eigenvalues |lambda| < 1 (waves decaying to the right) and two |lambda| > 1 (decaying to the
  left); the response to a point force at position xi in a bay is their combination that
  satisfies the shear-force jump at the force (Mead, J. Sound Vib. 27 (1973) 235-260; Heckl,
  J. Sound Vib. 252 (2002) 849-882). The cost per frequency is that of a few 4x4 matrices:
  independent of the number of sleepers (none is truncated).

State vector ``y = [w, psi, M, Q]`` (deflection, rotation of the section, bending moment,
shear force) with, per unit length (harmonic, e^{j omega t}):

    w' = psi + Q / (kappa G A),  psi' = M / EI,  M' = -Q - rho I omega^2 psi,
    Q' = (s - m omega^2) w - p

Euler-Bernoulli is ``1/(kappa G A) = 0``, ``rho I = 0``. A point force P (positive along w)
makes Q jump by -P; a support of dynamic stiffness K by +K w.

Longitudinal rail: a bar on a continuous shear support k_x' = k_x (1 + j eta_x) / d,
``R = 1 / (2 j sqrt(EA (m omega^2 - k_x')))`` (principal root), tending at high frequency to the
dashpot ``1 / (2 j omega A sqrt(E rho))`` (physics.md §4a).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Rail sections (EN 13674-1 nominal values; shear coefficient as in Thompson 2009, Table 3.1:
# kappa = 0.4 vertical for a rail section is an assumption of that table). The density of the
# rotary inertia follows from mass / area (7850 kg/m^3 for UIC60).
RAILS: dict[str, dict[str, float]] = {
    "UIC60": {"mass": 60.21, "area": 7.670e-3, "second_moment": 3.038e-5},
    "UIC54": {"mass": 54.77, "area": 6.977e-3, "second_moment": 2.346e-5},
}
RAIL_YOUNGS_MODULUS = 2.1e11  # Pa
RAIL_SHEAR_MODULUS = 8.1e10  # Pa
RAIL_SHEAR_COEFFICIENT = 0.4  # - (Thompson 2009, Table 3.1)


@dataclass(frozen=True)
class Rail:
    """Beam properties of one rail. SI units per metre of rail."""

    mass: float  # m, mass per length [kg/m]
    bending_stiffness: float  # EI [N m^2]
    axial_stiffness: float  # EA [N]
    shear_stiffness: float | None = None  # kappa G A [N]; None: Euler-Bernoulli
    rotary_inertia: float = 0.0  # rho I [kg m]

    @property
    def timoshenko(self) -> bool:
        return self.shear_stiffness is not None


def rail_section(
    name: str, *, timoshenko: bool, youngs_modulus: float = RAIL_YOUNGS_MODULUS
) -> Rail:
    """A :class:`Rail` from the table :data:`RAILS`."""
    p = RAILS[name]
    density = p["mass"] / p["area"]
    return Rail(
        mass=p["mass"],
        bending_stiffness=youngs_modulus * p["second_moment"],
        axial_stiffness=youngs_modulus * p["area"],
        shear_stiffness=RAIL_SHEAR_COEFFICIENT * RAIL_SHEAR_MODULUS * p["area"]
        if timoshenko
        else None,
        rotary_inertia=density * p["second_moment"] if timoshenko else 0.0,
    )


@dataclass(frozen=True)
class Support:
    """One rail seat: pad, sleeper mass, ballast (per rail), at spacing d."""

    pad_stiffness: float  # k_p [N/m]
    pad_loss_factor: float  # eta_p [-]
    sleeper_mass: float  # m_s, per rail seat [kg]
    ballast_stiffness: float  # k_b [N/m]
    ballast_loss_factor: float  # eta_b [-]
    spacing: float  # d [m]
    longitudinal_pad_stiffness: float  # k_x [N/m]
    longitudinal_pad_loss_factor: float  # eta_x [-]


def support_stiffness(omega: np.ndarray, support: Support) -> np.ndarray:
    """Dynamic stiffness of one rail seat, pad in series with (sleeper mass on ballast).

    ``K = k_p (k_b - m_s omega^2) / (k_p + k_b - m_s omega^2)``, complex stiffnesses. [N/m]
    """
    w2 = np.asarray(omega, dtype=float) ** 2
    kp = support.pad_stiffness * (1.0 + 1j * support.pad_loss_factor)
    kb = support.ballast_stiffness * (1.0 + 1j * support.ballast_loss_factor)
    lower = kb - support.sleeper_mass * w2
    return kp * lower / (kp + lower)


def euler_bernoulli_continuous(omega: np.ndarray, rail: Rail, support: Support) -> np.ndarray:
    """Point receptance of a continuously supported Euler-Bernoulli rail (closed form). [m/N]

    ``R = -(1 + j) / (4 EI k^3)``, ``k^4 = (m omega^2 - s) / EI``, ``s = K / d``, the root with
    Re k > 0 and Im k <= 0 (Grassie et al. 1982). Static limit: ``1 / (8 EI beta^3)``,
    ``beta^4 = s / (4 EI)``.
    """
    w = np.asarray(omega, dtype=float)
    s = support_stiffness(w, support) / support.spacing
    k4 = (rail.mass * w**2 - s) / rail.bending_stiffness
    roots = k4[..., None] ** 0.25 * np.array([1.0, 1j, -1.0, -1j])
    ok = (roots.real > 0.0) & (roots.imag <= 0.0)
    k = np.take_along_axis(roots, np.argmax(ok, axis=-1)[..., None], axis=-1)[..., 0]
    return -(1.0 + 1j) / (4.0 * rail.bending_stiffness * k**3)


def _state_matrix(omega: np.ndarray, rail: Rail, foundation: np.ndarray) -> np.ndarray:
    """``A(omega)`` of ``y' = A y`` (module docstring), shape (n, 4, 4)."""
    w = np.asarray(omega, dtype=float)
    a = np.zeros(w.shape + (4, 4), dtype=complex)
    a[..., 0, 1] = 1.0
    if rail.shear_stiffness is not None:
        a[..., 0, 3] = 1.0 / rail.shear_stiffness
    a[..., 1, 2] = 1.0 / rail.bending_stiffness
    a[..., 2, 1] = -rail.rotary_inertia * w**2
    a[..., 2, 3] = -1.0
    a[..., 3, 0] = foundation - rail.mass * w**2
    return a


def _split_waves(
    values: np.ndarray, vectors: np.ndarray, decaying_right: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvectors of the two waves decaying to the right and the two decaying to the left."""
    order = np.argsort(~decaying_right, axis=-1, kind="stable")
    v = np.take_along_axis(vectors, order[..., None, :], axis=-1)
    return v[..., :2], v[..., 2:]


def _point_receptance(
    right: np.ndarray, left: np.ndarray, support_at_force: np.ndarray | None = None
) -> np.ndarray:
    """w / P at a point force from the right and left wave bases (n, 4, 2) each.

    Jump conditions ``y+ - y- = (-P + K w) e_4`` (K only when a support is at the force).
    """
    n = right.shape[:-2]
    lhs = np.concatenate([right, -left], axis=-1)
    if support_at_force is not None:
        lhs = lhs.copy()
        lhs[..., 3, :2] -= support_at_force[..., None] * right[..., 0, :]
    rhs = np.zeros(n + (4,), dtype=complex)
    rhs[..., 3] = -1.0
    c = np.linalg.solve(lhs, rhs[..., None])[..., 0]
    return np.einsum("...i,...i->...", right[..., 0, :], c[..., :2])


def state_space_continuous(omega: np.ndarray, rail: Rail, support: Support) -> np.ndarray:
    """Point receptance of a continuously supported rail (EB or Timoshenko) by its waves. [m/N]"""
    w = np.asarray(omega, dtype=float)
    s = support_stiffness(w, support) / support.spacing
    lam, vec = np.linalg.eig(_state_matrix(w, rail, s))
    right, left = _split_waves(lam, vec, lam.real < 0.0)
    return _point_receptance(right, left)


def _field_transfer(lam: np.ndarray, vec: np.ndarray, length: float) -> np.ndarray:
    """exp(A L) from the eigen-decomposition of A."""
    inv = np.linalg.inv(vec)
    return np.einsum("...ij,...j,...jk->...ik", vec, np.exp(lam * length), inv)


def discrete_receptance(
    omega: np.ndarray, rail: Rail, support: Support, *, position: float
) -> np.ndarray:
    """Point receptance of a rail on periodic discrete supports (exact, Floquet waves). [m/N]

    Parameters
    ----------
    omega : ndarray (n,). [rad/s]
    rail, support : the track.
    position : xi / d, where in the bay the force acts: 0 above a sleeper, 0.5 at mid-span.
    """
    w = np.asarray(omega, dtype=float)
    d = support.spacing
    xi = float(position) % 1.0
    k = support_stiffness(w, support)
    lam, vec = np.linalg.eig(_state_matrix(w, rail, np.zeros_like(w)))
    to_support = _field_transfer(lam, vec, (1.0 - xi) * d)
    jump = np.broadcast_to(np.eye(4, dtype=complex), w.shape + (4, 4)).copy()
    jump[..., 3, 0] = k
    cell = jump @ to_support
    if xi > 0.0:
        cell = _field_transfer(lam, vec, xi * d) @ cell
    mult, bloch = np.linalg.eig(cell)
    right, left = _split_waves(mult, bloch, np.abs(mult) < 1.0)
    if xi > 0.0:
        return _point_receptance(right, left)
    # force on a support: the cell maps x0+ to (x0 + d)+, so the left waves at x0- are the
    # cell's eigenvectors seen before the support's jump, S^-1 v = v - K v_w e_4
    left = left.copy()
    left[..., 3, :] -= k[..., None] * left[..., 0, :]
    return _point_receptance(right, left, k)


def rail_vertical_receptance(
    omega: np.ndarray,
    rail: Rail,
    support: Support,
    *,
    model: str = "continuous",
    position: float = 0.0,
) -> np.ndarray:
    """R_zz^rail for a track model ``"continuous"`` or ``"discrete"``. [m/N]

    Continuous Euler-Bernoulli uses the closed form, continuous Timoshenko the state-space
    waves, discrete the periodic (Floquet) solution at ``position`` (fraction of the bay).
    """
    if model == "continuous":
        if rail.timoshenko:
            return state_space_continuous(omega, rail, support)
        return euler_bernoulli_continuous(omega, rail, support)
    if model == "discrete":
        return discrete_receptance(omega, rail, support, position=position)
    raise ValueError(f"unknown track model {model!r}; expected 'continuous' or 'discrete'")


def rail_longitudinal_receptance(omega: np.ndarray, rail: Rail, support: Support) -> np.ndarray:
    """R_xx^rail of the rail as a bar on a continuous shear support (physics.md §4a). [m/N]

    ``R = 1 / (2 j sqrt(EA (m omega^2 - k_x')))`` with ``k_x' = k_x (1 + j eta_x) / d``;
    equals ``1 / (2 sqrt(EA (k_x' - m omega^2)))`` on the decaying branch.
    """
    w = np.asarray(omega, dtype=float)
    kx = support.longitudinal_pad_stiffness * (1.0 + 1j * support.longitudinal_pad_loss_factor)
    kx = kx / support.spacing
    root = np.sqrt(rail.axial_stiffness * (rail.mass * w**2 - kx + 0j))
    root = np.where(root.imag > 0.0, -root, root)  # decaying branch, also when undamped
    return 1.0 / (2j * root)


def wheel_vertical_receptance(
    omega: np.ndarray,
    unsprung_mass: float,
    *,
    primary_stiffness: float = 0.0,
    primary_damping: float = 0.0,
) -> np.ndarray:
    """R_zz^wheel of the unsprung mass on its primary suspension (to a fixed bogie). [m/N]

    ``1 / (k_1 + j omega c_1 - m_u omega^2)``; ``-1 / (m_u omega^2)`` without suspension
    (physics.md §4a). Positive along the contact force on the wheel (seed Eq. 5).
    """
    w = np.asarray(omega, dtype=float)
    return 1.0 / (primary_stiffness + 1j * w * primary_damping - unsprung_mass * w**2)


def finite_beam_receptance(
    omega: np.ndarray, rail: Rail, support: Support, *, sleepers: int = 201
) -> np.ndarray:
    """Slow reference: Euler-Bernoulli rail on ``sleepers`` discrete supports, force above the
    middle one, by superposing the free beam's Green's function and one reaction per sleeper
    (Thompson 2009 §3.4; an n x n solve per frequency). For tests and the benchmark. [m/N]

    ``G(x) = -(j e^{-jk|x|} + e^{-k|x|}) / (4 EI k^3)``, ``k^4 = m omega^2 / EI``; the reactions
    ``R_n = -K w(x_n)`` solve ``(I + K G(x_n - x_m)) R = -K G(x_n) P``.
    """
    w = np.asarray(omega, dtype=float)
    x = (np.arange(sleepers) - sleepers // 2) * support.spacing
    ei = rail.bending_stiffness
    stiffness = support_stiffness(w, support)
    out = np.empty(w.shape, dtype=complex)
    for i, (wi, kk) in enumerate(zip(w, stiffness, strict=True)):
        k = (rail.mass * wi**2 / ei) ** 0.25

        def green(r: np.ndarray, k: complex = k) -> np.ndarray:
            r = np.abs(r)
            return -(1j * np.exp(-1j * k * r) + np.exp(-k * r)) / (4.0 * ei * k**3)

        a = np.eye(sleepers) + kk * green(x[:, None] - x[None, :])
        reactions = np.linalg.solve(a, -kk * green(x))
        out[i] = green(np.zeros(())) + green(x) @ reactions
    return out


def pinned_pinned_frequency_hz(rail: Rail, spacing: float) -> float:
    """First pinned-pinned frequency of a rail on supports ``spacing`` [m] apart: the free
    rail's bending wave of half-wavelength d, k = pi / d (Euler-Bernoulli
    ``omega^2 = EI k^4 / m``; Timoshenko the lower root of ``(rho I m / kGA) omega^4 - (m +
    rho I k^2 + EI k^2 m / kGA) omega^2 + EI k^4 = 0``, Thompson 2009 §3.2). [Hz]"""
    k = np.pi / spacing
    ei, m = rail.bending_stiffness, rail.mass
    if rail.shear_stiffness is None:
        return float(np.sqrt(ei * k**4 / m) / (2.0 * np.pi))
    a = rail.rotary_inertia * m / rail.shear_stiffness
    b = m + rail.rotary_inertia * k**2 + ei * k**2 * m / rail.shear_stiffness
    c = ei * k**4
    w2 = (b - np.sqrt(b * b - 4 * a * c)) / (2 * a) if a > 0 else c / b
    return float(np.sqrt(w2) / (2.0 * np.pi))
