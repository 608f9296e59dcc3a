"""Why the absorber does (or does not) help on a rig: the contacts' damping of the first torsion.

Pure functions of a run's operating point (docs/simulate.md "Why the ratio is what it is").
For each contact i at the operating point: the creep slope ``beta_i = dF_x/dnu_x`` [N], its
ratio to the creep force ``beta_i / |F_x,i|`` [-] and the torsional damping the contact puts on
its wheel, ``c_i = r_i^2 beta_i / V`` [N m s/rad] (linearised creep, physics.md §4). Per run:

- the adhesion imbalance ``Delta = 1 - r_2 A_2 / (r_1 A_1)`` with the longitudinal adhesion
  ``A_i = sqrt((mu_i N_i)^2 - F_y,i^2)`` (``mu_i N_i`` without lateral creep force): with no
  driving torque ``r_1 F_1 = -r_2 F_2``, so the contact with the larger ``r A`` is held at
  most at ``1 - |Delta|`` of its adhesion and cannot saturate;
- the contact damping ratio of the first torsion mode
  ``zeta_c = sum_i r_i^2 beta_i phi_i^2 / (V 2 mu_1 omega_1)`` (phi_i: its shape at contact i,
  mu_1 its modal inertia, omega_1 its natural frequency);
- the lower bound ``c_min = r_k^2 |F_x,k| / V`` of the damping of contact k, the one with the
  larger ``r A`` (docs/simulate.md derives ``beta_k >= |F_x,k|`` for identical concave
  constant-friction contacts), and the peak ratio it caps: the linear model's ratio with the
  contacts' creep slopes replaced by ``beta_k = |F_x,k|`` and 0 at the other contact.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from dvatool.design.absorber import Absorber
from dvatool.model.wheelset import TorsionModel
from dvatool.simulate.model import Contact, OperatingPoint, linear_velocity_response
from dvatool.wheelrail.creep import CreepLaw


@dataclass(frozen=True)
class ContactDamping:
    """The contacts' share in the damping of the first torsion mode at an operating point.

    Arrays are per contact (the rig's contact order); SI units.
    """

    creep_slope: np.ndarray  # beta_i = dF_x/dnu_x [N]
    creep_slope_over_force: np.ndarray  # beta_i / |F_x,i| [-]
    friction_coefficient: np.ndarray  # mu_i at the operating creepage [-]
    longitudinal_adhesion: np.ndarray  # A_i [N]
    contact_damping: np.ndarray  # c_i = r_i^2 beta_i / V [N m s/rad]
    adhesion_imbalance: float  # Delta [-]
    contact_damping_ratio: float  # zeta_c [-]
    bound_contact: int  # k, the contact with the larger r A
    minimum_contact_damping: float  # c_min = r_k^2 |F_x,k| / V [N m s/rad]
    minimum_contact_damping_ratio: float  # c_min phi_k^2 / (2 mu_1 omega_1) [-]


def contact_damping(
    model: TorsionModel,
    contacts: Sequence[Contact],
    point: OperatingPoint,
    law: CreepLaw,
    *,
    speed: float,
) -> ContactDamping:
    """Creep slopes, adhesion imbalance, contact damping ratio and its bound (module doc).

    Parameters
    ----------
    model : the wheelset (first torsion mode: frequency, modal inertia, shape).
    contacts : the rig's contacts (rolling radius [m], static load [N]).
    point : the operating point (creepages, forces, slopes).
    law : the longitudinal creep law (its friction coefficient at the operating creepage).
    speed : roller surface speed V. [m/s]
    """
    r = np.array([c.rolling_radius for c in contacts])
    n = np.array([c.static_load for c in contacts])
    fx = np.asarray(point.force, dtype=float)
    fy = np.zeros_like(fx) if point.lateral_force is None else point.lateral_force
    nu_y = np.zeros_like(fx) if point.lateral_creepage is None else point.lateral_creepage
    beta = np.asarray(point.beta, dtype=float)
    mu = law.friction_coefficient(np.hypot(point.creepage, nu_y))
    adhesion = np.sqrt(np.maximum((mu * n) ** 2 - fy**2, 0.0))
    capacity = r * adhesion
    k = int(np.argmax(capacity))
    # Delta in contact order, 1 - r_2 A_2 / (r_1 A_1): > 0 when the first contact is bound
    imbalance = float(1.0 - capacity[1] / capacity[0]) if capacity[0] > 0.0 else 0.0
    pos = model.mode_position(1)
    phi = np.array([model.shapes[model.station_index(c.station), pos] for c in contacts])
    modal = 2.0 * float(model.modal_inertias[pos]) * float(model.omega[pos])
    c = r**2 * beta / speed
    c_min = float(r[k] ** 2 * abs(fx[k]) / speed)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(fx != 0.0, beta / np.abs(fx), np.inf)
    return ContactDamping(
        creep_slope=beta,
        creep_slope_over_force=ratio,
        friction_coefficient=np.asarray(mu, dtype=float),
        longitudinal_adhesion=adhesion,
        contact_damping=c,
        adhesion_imbalance=imbalance,
        contact_damping_ratio=float(np.sum(c * phi**2) / modal),
        bound_contact=k,
        minimum_contact_damping=c_min,
        minimum_contact_damping_ratio=float(c_min * phi[k] ** 2 / modal),
    )


def linear_peak(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    contacts: Sequence[Contact],
    point: OperatingPoint,
    omega: np.ndarray,
    measurement: int,
    *,
    speed: float,
    relaxation_length: float = 0.0,
) -> float:
    """Largest |rotational velocity| of the measured wheel per newton of shaker force over
    ``omega`` [rad/s] in the linear model (:func:`linear_velocity_response`). [rad/(s N)]"""
    v = linear_velocity_response(
        model,
        absorbers,
        contacts,
        point,
        omega,
        speed=speed,
        relaxation_length=relaxation_length,
    )
    return float(np.abs(v[:, measurement]).max())


def bound_point(point: OperatingPoint, damping: ContactDamping) -> OperatingPoint:
    """The operating point with the contacts' damping at its bound: ``beta_k = |F_x,k|`` at the
    bound contact k, 0 at the other (the load slopes alpha unchanged)."""
    beta = np.zeros_like(np.asarray(point.beta, dtype=float))
    k = damping.bound_contact
    beta[k] = abs(float(point.force[k]))
    return replace(point, beta=beta)


def first_torsion_eigen(rig, point: OperatingPoint) -> tuple[float, float]:
    """Natural frequency [Hz] and damping ratio [-] of the linearised rig's first torsion.

    The eigenvalues of the state matrix (:func:`dvatool.simulate.model.state_space`: modal and
    absorber damping, every contact and, on an extended rig, the lateral/yaw/roller/bending
    couplings), each weighted by its participation in the first torsion's modal coordinate
    q1 (Perez-Arriaga, Verghese & Schweppe, IEEE Trans. PAS 101, 1982: ``p_k = |l_k,j r_k,j|``
    with left and right eigenvectors ``L R = I``, summed over q1's displacement and velocity
    states; scale-free, and the p_k of all eigenvalues sum to at least 2). Candidates: each
    complex pair (its two conjugates' participation) and the pair of real eigenvalues with
    the largest participation (an overdamped torsion). The one with the larger participation
    is the torsion: a complex pair gives ``f = |lambda| / 2 pi``, ``zeta = -Re(lambda) /
    |lambda|``; a real pair ``lambda_1, lambda_2 < 0`` the overdamped oscillator's
    ``omega_n = sqrt(lambda_1 lambda_2)``, ``zeta = -(lambda_1 + lambda_2) / (2 omega_n)``
    (> 1), continuous with the complex pair's through critical damping. With the contacts'
    damping alone on a torsion-only rig zeta is about ``zeta_c`` plus the modal damping when
    both are small.
    """
    from dvatool.simulate.model import state_space

    space = state_space(rig, point)
    n = rig.n_dof
    lam, right = np.linalg.eig(space.a)
    left = np.linalg.inv(right)
    j = rig.dof_names.index("q1")
    part = np.abs(left[:, j] * right[j, :]) + np.abs(left[:, n + j] * right[n + j, :])
    scale = max(float(np.abs(lam).max()), 1.0)
    real = np.abs(lam.imag) <= 1e-9 * scale
    pair_part, pair = -1.0, None
    upper = np.flatnonzero(~real & (lam.imag > 0.0))
    if upper.size:
        k = int(upper[np.argmax(part[upper])])
        pair_part, pair = 2.0 * float(part[k]), k
    reals = np.flatnonzero(real & (lam.real < 0.0))
    if reals.size >= 2:
        best = reals[np.argsort(part[reals])[::-1][:2]]
        if float(part[best].sum()) > pair_part:
            l1, l2 = (float(lam[b].real) for b in best)
            omega_n = np.sqrt(l1 * l2)
            return omega_n / (2.0 * np.pi), float(-(l1 + l2) / (2.0 * omega_n))
    if pair is None:
        return 0.0, 0.0
    mag = float(abs(lam[pair]))
    return mag / (2.0 * np.pi), float(-lam[pair].real / mag) if mag > 0 else 0.0
