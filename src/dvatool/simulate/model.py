"""The roller-rig model: a wheelset's modes, its absorbers and the wheel-roller contacts.

Time-domain roll-slip simulation of a wheelset on a roller rig (seed §5.2-5.4,
docs/simulate.md). This module holds the model and its linearisation; the time integration is
in :mod:`dvatool.simulate.integrate`.

Model
-----
Degrees of freedom: the wheelset's modal coordinates q_k (rigid-body rotation and torsion modes of
the core :class:`~dvatool.model.wheelset.TorsionModel`) and the absolute rotation of each absorber,
all measured from a reference frame turning at the steady rolling speed Omega_ref. Two (or more)
wheel-roller contacts at stations s_i with rolling radii r_i; the roller is rigid with surface
speed V. The rotation of station s is ``theta_s = sum_k phi_k(s) q_k``.

    M x'' + C x' + K x = sum_i b_i T_i,       T_i = -r_i F_i        (the creep force acts on the
                                                                     wheel as -F_x, physics.md §4)
    nu_i = (r_i (Omega_ref + theta_i') - V) / V                      (longitudinal creepage)
    F_i  = F(nu_i, N_i),  N_i = N_i0 + s_i dN(t)                     (creep law, shaker on side s)
    (L / V) F_i' + F_i = F(nu_i, N_i)                                (optional relaxation)

M = diag(mu_k, J_a), C = modal damping 2 zeta_k omega_k mu_k plus the absorbers' dashpots, K =
modal stiffness mu_k omega_k^2 plus the absorbers' springs. The steady state (constant shaker
force 0) fixes Omega_ref (zero net creep torque on the rigid-body mode) and the static twist.
Linearised at that operating point (creep slope beta = dF/dnu, load slope alpha = dF/dN), the
model gives the first-order form :func:`state_space` that the integrator splits into its exact
linear part, and the frequency-domain prediction :func:`linear_velocity_response`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from dvatool.design.absorber import Absorber
from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TWO_PI, TorsionModel
from dvatool.simulate.multibody import Extension, extra_matrices, linear_matrices
from dvatool.wheelrail.creep import CombinedCreepLaw

# A creep law: (creepage [-], normal force [N]) -> (F [N], dF/dnu [N], dF/dN [-]), vectorised.
CreepFunction = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


def creep_function(law) -> CreepFunction:
    """Adapt a :class:`dvatool.wheelrail.creep.CreepLaw` to the ``(F, dF/dnu, dF/dN)`` form."""

    def evaluate(nu: np.ndarray, load: np.ndarray):
        point = law.evaluate(nu, load)
        return point.force, point.d_force_d_creepage, point.d_force_d_load

    return evaluate


def no_creep(nu: np.ndarray, load: np.ndarray):
    """A frictionless contact (F = 0): for free-vibration and energy checks."""
    zero = np.zeros(np.broadcast_shapes(np.shape(nu), np.shape(load)))
    return zero, zero, zero


# --------------------------------------------------------------------------------------------
# Excitation (shaker force on one axle box)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SineSweep:
    """Shaker force ``dN = A sin(phase(t))``, frequency from ``start_hz`` to ``stop_hz``.

    Linear sweep: ``f(t) = f0 + (f1 - f0) t / T``; logarithmic: ``f(t) = f0 (f1/f0)^(t/T)``;
    the phase is the integral of 2 pi f. Attributes in N, Hz, s.
    """

    amplitude: float
    start_hz: float
    stop_hz: float
    duration: float
    spacing: str = "linear"

    def frequency_hz(self, t: np.ndarray) -> np.ndarray:
        """Instantaneous frequency. [Hz]"""
        t = np.asarray(t, dtype=float)
        f0, f1, big_t = self.start_hz, self.stop_hz, self.duration
        if self.spacing == "log" and f1 != f0:
            return f0 * (f1 / f0) ** (t / big_t)
        return f0 + (f1 - f0) * t / big_t

    def force(self, t: np.ndarray) -> np.ndarray:
        """Shaker force. [N]"""
        t = np.asarray(t, dtype=float)
        f0, f1, big_t = self.start_hz, self.stop_hz, self.duration
        if self.spacing == "log" and f1 != f0:
            k = np.log(f1 / f0) / big_t
            phase = TWO_PI * f0 * np.expm1(k * t) / k
        else:
            phase = TWO_PI * (f0 * t + 0.5 * (f1 - f0) * t**2 / big_t)
        return self.amplitude * np.sin(phase)

    def time_at_frequency(self, frequency_hz: float) -> float | None:
        """When the sweep passes ``frequency_hz`` (None if it never does). [s]"""
        f0, f1, big_t = self.start_hz, self.stop_hz, self.duration
        if not min(f0, f1) <= frequency_hz <= max(f0, f1) or f0 == f1:
            return None
        if self.spacing == "log":
            return float(big_t * np.log(frequency_hz / f0) / np.log(f1 / f0))
        return float(big_t * (frequency_hz - f0) / (f1 - f0))


@dataclass(frozen=True)
class Dwell:
    """Shaker force ``dN = A sin(2 pi f t)`` for ``duration`` seconds (N, Hz, s)."""

    amplitude: float
    frequency: float
    duration: float

    def frequency_hz(self, t: np.ndarray) -> np.ndarray:
        return np.full(np.shape(t), self.frequency)

    def force(self, t: np.ndarray) -> np.ndarray:
        return self.amplitude * np.sin(TWO_PI * self.frequency * np.asarray(t, dtype=float))

    def time_at_frequency(self, frequency_hz: float) -> float | None:
        return 0.5 * self.duration if abs(frequency_hz - self.frequency) < 1e-9 else None


@dataclass(frozen=True)
class LoadSeries:
    """Shaker force given as a time series (linear interpolation; 0 outside). [s], [N]"""

    times: np.ndarray
    forces: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    @property
    def amplitude(self) -> float:
        return float(np.max(np.abs(self.forces)))

    def frequency_hz(self, t: np.ndarray) -> None:
        return None

    def force(self, t: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(t, dtype=float), self.times, self.forces, left=0.0, right=0.0)

    def time_at_frequency(self, frequency_hz: float) -> float | None:
        return None


Excitation = SineSweep | Dwell | LoadSeries


# --------------------------------------------------------------------------------------------
# The rig model
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Contact:
    """One wheel-roller contact (SI: m, N)."""

    station: str
    rolling_radius: float
    static_load: float
    shaker: bool = False  # the shaker's force adds to this contact's normal load


def rolling_radii(
    nominal_radius: float, conicity: float, lateral_offset: float
) -> tuple[float, float]:
    """Rolling radii of the two wheels ``r0 + gamma y`` and ``r0 - gamma y``. [m]

    The lateral offset y moves the contact outwards on the first wheel (larger radius on a
    coned tread) and inwards on the second: the difference 2 gamma y imposes the mean torsion.
    """
    return nominal_radius + conicity * lateral_offset, nominal_radius - conicity * lateral_offset


@dataclass(frozen=True)
class RigModel:
    """Second-order rig model ``M x'' + C x' + K x = B^T T`` (module docstring).

    Attributes
    ----------
    mass, damping, stiffness : (n, n) matrices of the modal coordinates and absorber rotations.
        [kg m^2], [N m s/rad], [N m/rad]
    contact_map : (n_c, n), rotation of each contact's station per unit coordinate. [-]
    contacts : the contacts.
    speed : roller surface speed V. [m/s]
    relaxation_length : L of the first-order creep lag, 0 for none. [m]
    dof_names : names of the coordinates (``q0``, ``q1``, ..., absorber names).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    contact_map: np.ndarray
    contacts: tuple[Contact, ...]
    speed: float
    relaxation_length: float = 0.0
    dof_names: tuple[str, ...] = ()
    model: TorsionModel | None = field(default=None, repr=False, compare=False)
    extension: Extension | None = None  # lateral/yaw/roller DOFs, spin (multibody.py)

    @property
    def extended(self) -> bool:
        """True if the rig has new DOFs or spin (the linearisation of multibody.py)."""
        e = self.extension
        return e is not None and (e.has_dofs or e.spin is not None)

    @property
    def n_dof(self) -> int:
        return self.mass.shape[0]

    @property
    def radii(self) -> np.ndarray:
        return np.array([c.rolling_radius for c in self.contacts])

    @property
    def loads(self) -> np.ndarray:
        return np.array([c.static_load for c in self.contacts])

    @property
    def vertical_bending(self) -> bool:
        """True if the wheelset's vertical modes stand on the contacts' Hertz springs: the
        shaker then loads the contacts through them, not directly (multibody.py)."""
        e = self.extension
        return e is not None and e.bending is not None and e.bending.vertical

    @property
    def shaker_gain(self) -> np.ndarray:
        """Direct load change of each contact per newton of shaker force (0 with vertical
        bending: the load then follows the state, ``load_map``). [-]"""
        if self.vertical_bending:
            return np.zeros(len(self.contacts))
        return np.array([1.0 if c.shaker else 0.0 for c in self.contacts])


def assemble_rig(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    contacts: Sequence[Contact],
    *,
    speed: float,
    relaxation_length: float = 0.0,
    modal_damping: bool = True,
    extension: Extension | None = None,
) -> RigModel:
    """Mass, damping and stiffness of the wheelset's modes with the absorbers as extra DOFs.

    An absorber (J_a, k_a, c_a) at station d adds the energy ``k_a (theta_a - phi_d . q)^2 / 2``
    and the matching dissipation (physics.md §2's Kelvin-Voigt absorber, assembled as in
    :func:`dvatool.model.receptance.assembled_receptance`). A hysteretic loss factor eta cannot be
    integrated in time; it is replaced by the viscous damping ``eta k_a / omega_a`` it has at
    the absorber's tuning frequency (physics.md §3).

    Parameters
    ----------
    model : the wheelset (modes, shapes at the stations).
    absorbers : absorbers to attach (may be empty).
    contacts : wheel-roller contacts at stations of ``model``.
    speed : roller surface speed V. [m/s]
    relaxation_length : creep relaxation length (0: quasi-static creep). [m]
    modal_damping : False drops the wheelset's modal damping (energy checks).
    extension : lateral/yaw DOFs, roller, spin (:mod:`dvatool.simulate.multibody`); its DOFs
        follow the absorbers' (None: the torsion only).
    """
    n_m = model.n_modes
    n = n_m + len(absorbers)
    mass = np.zeros((n, n))
    damp = np.zeros((n, n))
    stiff = np.zeros((n, n))
    idx = np.arange(n_m)
    mass[idx, idx] = model.modal_inertias
    stiff[idx, idx] = model.modal_inertias * model.omega**2
    if modal_damping:
        damp[idx, idx] = 2.0 * model.damping_ratios * model.omega * model.modal_inertias
    for j, a in enumerate(absorbers):
        col = np.zeros(n)
        col[:n_m] = -model.shapes[model.station_index(a.station), :]
        col[n_m + j] = 1.0  # relative rotation theta_a - theta_d = col . x
        mass[n_m + j, n_m + j] = a.inertia
        c_a = a.damping
        if a.loss_factor:
            c_a += a.loss_factor * a.stiffness / np.sqrt(a.stiffness / a.inertia)
        stiff += a.stiffness * np.outer(col, col)
        damp += c_a * np.outer(col, col)
    cmap = np.zeros((len(contacts), n))
    for i, c in enumerate(contacts):
        cmap[i, :n_m] = model.shapes[model.station_index(c.station), :]
    names = tuple(f"q{int(k)}" for k in model.mode_numbers) + tuple(a.name for a in absorbers)
    if extension is not None and extension.has_dofs:
        m_e, c_e, k_e = extra_matrices(extension)
        n_e = m_e.shape[0]

        def grow(a: np.ndarray, block: np.ndarray) -> np.ndarray:
            out = np.zeros((n + n_e, n + n_e))
            out[:n, :n] = a
            out[n:, n:] = block
            return out

        mass, damp, stiff = grow(mass, m_e), grow(damp, c_e), grow(stiff, k_e)
        cmap = np.hstack([cmap, np.zeros((len(contacts), n_e))])
        names = names + extension.dof_names()
    return RigModel(
        mass=mass,
        damping=damp,
        stiffness=stiff,
        contact_map=cmap,
        contacts=tuple(contacts),
        speed=float(speed),
        relaxation_length=float(relaxation_length),
        dof_names=names,
        model=model,
        extension=extension,
    )


@dataclass(frozen=True)
class OperatingPoint:
    """Steady rolling without shaker force: reference speed, creepages, forces, slopes.

    With combined creep (:func:`combined_operating_point`) also the common lateral creepage
    that carries the lateral force, the lateral creep forces and each contact's 2 x 2 creep
    Jacobian; ``beta`` and ``alpha`` are then dF_x/dnu_x and dF_x/dN at that lateral creepage.
    """

    reference_speed: float  # Omega_ref [rad/s]
    creepage: np.ndarray  # nu_i [-]
    force: np.ndarray  # F_i [N]
    beta: np.ndarray  # dF/dnu [N]
    alpha: np.ndarray  # dF/dN [-]
    static_displacement: np.ndarray  # x_ss [rad]
    lateral_creepage: np.ndarray | None = None  # nu_y,i [-] (combined creep only)
    lateral_force: np.ndarray | None = None  # F_y,i [N]
    creep_jacobian: np.ndarray | None = None  # (n_c, 2, 2) dF_(x,y)/dnu_(x,y) [N]
    lateral_alpha: np.ndarray | None = None  # dF_y/dN [-] (combined creep)
    spin: np.ndarray | None = None  # phi_i [1/m] (with spin)


def _reference_speed(rig: RigModel, creep: CreepFunction) -> float:
    """Omega_ref: zero net creep torque on the free (rigid-body) motion. [rad/s]"""
    from scipy.linalg import null_space
    from scipy.optimize import brentq

    v = rig.speed
    r = rig.radii
    n0 = rig.loads
    free = null_space(rig.stiffness)  # rigid-body motions (with the absorbers following)
    weights = rig.contact_map @ free  # (n_c, n_free)

    def net_torque(omega: float) -> float:
        f = creep(r * omega / v - 1.0, n0)[0]
        return float(np.sum(weights[:, 0] * r * f)) if weights.size else 0.0

    nominal = v / float(np.mean(r))
    if not weights.size:
        return nominal
    lo, hi = v / r.max(), v / r.min()
    lo, hi = lo * (1.0 - 1e-9), hi * (1.0 + 1e-9)
    g_lo, g_hi = net_torque(lo), net_torque(hi)
    if g_lo == 0.0 or abs(hi - lo) < 1e-12 * hi:
        return lo if g_lo == 0.0 else nominal
    if g_lo * g_hi > 0.0:
        return nominal  # no creep torque anywhere (e.g. creep off)
    return float(brentq(net_torque, lo, hi, xtol=1e-14 * hi, rtol=1e-15))


def operating_point(rig: RigModel, creep: CreepFunction) -> OperatingPoint:
    """Steady state: Omega_ref from zero net creep torque on the free (rigid-body) motions, then
    the static twist ``K x = B^T T`` (least squares along the free motions).
    """
    r = rig.radii
    omega_ref = _reference_speed(rig, creep)
    nu = r * omega_ref / rig.speed - 1.0
    f, beta, alpha = (np.asarray(a, dtype=float) for a in creep(nu, rig.loads))
    torque = rig.contact_map.T @ (-r * f)
    x_ss = np.linalg.lstsq(rig.stiffness, torque, rcond=None)[0]
    return OperatingPoint(float(omega_ref), nu, f, beta, alpha, x_ss)


def frozen_lateral_creep(
    law: CombinedCreepLaw,
    lateral_creepage: object,
    spin: np.ndarray | None = None,
    coupling: object | None = None,
    *,
    lateral: bool = False,
) -> CreepFunction:
    """The longitudinal creep function ``(F_x, dF_x/dnu_x, dF_x/dN)`` of a combined law at a
    fixed lateral creepage (scalar, or one per contact on the last axis). [-]

    With ``spin`` phi [1/m] and its ``coupling`` (:class:`~dvatool.wheelrail.creep.SpinCoupling`)
    the lateral creepage is ``nu_y + lever(N) phi`` and dF/dN includes the lever's load
    dependence. ``lateral=True``: the lateral force ``(F_y, dF_y/dnu_x, dF_y/dN)`` instead.
    """
    nu_y = np.asarray(lateral_creepage, dtype=float)
    row = 1 if lateral else 0

    if spin is None or coupling is None:

        def evaluate(nu: np.ndarray, load: np.ndarray):
            p = law.evaluate(nu, nu_y, load)
            force = p.force_y if lateral else p.force_x
            return force, p.jacobian[..., row, 0], p.d_force_d_load[..., row]

        return evaluate
    phi = np.asarray(spin, dtype=float)

    def evaluate_spin(nu: np.ndarray, load: np.ndarray):
        lever = coupling.lever_at(load)
        p = law.evaluate(nu, nu_y + lever * phi, load)
        force = p.force_y if lateral else p.force_x
        with np.errstate(divide="ignore", invalid="ignore"):
            d_lever = np.where(np.asarray(load) > 0.0, lever / (3.0 * np.asarray(load)), 0.0)
        d_load = p.d_force_d_load[..., row] + p.jacobian[..., row, 1] * d_lever * phi
        return force, p.jacobian[..., row, 0], d_load

    return evaluate_spin


def frozen_creep_pair(
    law: CombinedCreepLaw,
    lateral_creepage: float,
    spin: float | None = None,
    coupling: object | None = None,
) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, ...]]:
    """``(F_x, dF_x/dnu_x, F_y, dF_y/dnu_x)`` of one contact from one evaluation of the combined
    law, at a fixed lateral creepage (with spin: ``nu_y + lever(N) phi``), for the kernel's
    tables of a rig with the lateral DOF (as :func:`frozen_lateral_creep`). [N]"""

    def evaluate(nu: np.ndarray, load: np.ndarray):
        nu_y = lateral_creepage
        if spin is not None and coupling is not None:
            nu_y = lateral_creepage + coupling.lever_at(load) * spin
        p = law.evaluate(nu, nu_y, load)
        return p.force_x, p.jacobian[..., 0, 0], p.force_y, p.jacobian[..., 1, 0]

    return evaluate


def _free_weights(rig: RigModel) -> np.ndarray:
    """Rotation of each contact's station in the first rigid-body motion (the null space of
    the stiffness, absorbers following; numpy's SVD, as scipy.linalg.null_space), the weights
    of the net creep torque. [-]"""
    _, sv, vt = np.linalg.svd(rig.stiffness)
    tol = np.finfo(float).eps * max(rig.stiffness.shape) * (sv[0] if sv.size else 0.0)
    free = vt[sv <= tol].T
    weights = rig.contact_map @ free
    return weights[:, 0] if weights.size else np.zeros(len(rig.contacts))


def _newton_operating_point(
    rig: RigModel,
    law: CombinedCreepLaw,
    lateral_force: float,
    lateral_offsets: np.ndarray,
    *,
    max_iterations: int = 60,
) -> tuple[float, float] | None:
    """(Omega_ref, nu_y) by Newton's method on the torque and lateral balances, with the
    analytic creep Jacobian and a backtracking line search; None if it does not converge
    (the caller then falls back to nested Brent solves)."""
    r, v, loads = rig.radii, rig.speed, rig.loads
    w = _free_weights(rig)
    if not np.any(w):
        return None
    c_y = law.lateral_coefficient * np.sum(
        (np.maximum(loads, 0.0) / law.longitudinal.reference_load) ** (2.0 / 3.0)
    )
    x = np.array([v / float(np.mean(r)), lateral_force / c_y - float(np.mean(lateral_offsets))])
    scale = np.array([float(np.sum(np.abs(w) * r * law.longitudinal.friction * loads)), 0.0])
    scale[1] = max(abs(lateral_force), float(law.longitudinal.friction * np.sum(loads)))

    def residual(x: np.ndarray):
        p = law.evaluate(r * x[0] / v - 1.0, x[1] + lateral_offsets, loads)
        res = np.array([float(np.sum(w * r * p.force_x)), float(np.sum(p.force_y)) - lateral_force])
        jac = np.array(
            [
                [
                    float(np.sum(w * r * p.jacobian[:, 0, 0] * r / v)),
                    float(np.sum(w * r * p.jacobian[:, 0, 1])),
                ],
                [float(np.sum(p.jacobian[:, 1, 0] * r / v)), float(np.sum(p.jacobian[:, 1, 1]))],
            ]
        )
        return res, jac

    with np.errstate(all="ignore"):
        return _newton_iterations(residual, x, scale, v / r.max(), v / r.min(), max_iterations)


def _newton_iterations(residual, x, scale, omega_lo, omega_hi, max_iterations):
    """The iterations of :func:`_newton_operating_point`; None when a step leaves the physical
    range (Omega between V / r_max and V / r_min, |nu_y| < 0.5) or does not converge."""
    res, jac = residual(x)
    norm = float(np.max(np.abs(res) / scale))
    for _ in range(max_iterations):
        try:
            step = np.linalg.solve(jac, -res)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(step)):
            return None
        t = 1.0
        while True:
            trial = x + t * step
            inside = omega_lo * (1 - 1e-6) <= trial[0] <= omega_hi * (1 + 1e-6)
            if not (inside and abs(trial[1]) < 0.5 and np.all(np.isfinite(trial))):
                if t < 1e-6:
                    return None
                t *= 0.5
                continue
            res_t, jac_t = residual(trial)
            norm_t = float(np.max(np.abs(res_t) / scale))
            if norm_t < norm or t < 1e-6:
                break
            t *= 0.5
        done = abs(t * step[0]) <= 4e-16 * abs(x[0]) and abs(t * step[1]) <= 1e-17 + 4e-16 * abs(
            x[1]
        )
        x, res, jac, norm = trial, res_t, jac_t, norm_t
        if done or norm < 1e-14:
            return float(x[0]), float(x[1])
    return None


def combined_operating_point(
    rig: RigModel,
    law: CombinedCreepLaw,
    lateral_force: float,
    *,
    spin: np.ndarray | None = None,
    coupling: object | None = None,
) -> OperatingPoint:
    """Steady state with combined creep: Omega_ref and the lateral creepage nu_y.

    The two unknowns solve the torque balance (zero net creep torque on the rigid-body mode,
    as :func:`operating_point`) and the lateral equilibrium ``sum_i F_y,i = lateral_force``:
    the lateral force is carried by lateral creep at both contacts (a steady yaw angle of the
    wheelset, ``nu_y = psi``, common to both). With ``spin`` phi_i [1/m] and its ``coupling``
    (:class:`~dvatool.wheelrail.creep.SpinCoupling`) contact i's lateral creepage is
    ``nu_y + lever(N_i) phi_i``. Newton's method on both equations with the analytic creep
    Jacobian (about ten creep evaluations); nested Brent solves (Omega_ref for each trial nu_y,
    then nu_y) where Newton does not converge.

    Raises
    ------
    ValueError : the lateral force exceeds what the contacts can carry (lateral sliding).
    """
    r, v, loads = rig.radii, rig.speed, rig.loads
    offsets = np.zeros(len(rig.contacts))
    if spin is not None and coupling is not None:
        offsets = np.asarray(coupling.lever_at(loads), dtype=float) * np.asarray(spin, float)

    def lateral_sum(nu_y: float) -> float:
        omega = _reference_speed(rig, frozen_lateral_creep(law, nu_y + offsets))
        p = law.evaluate(r * omega / v - 1.0, nu_y + offsets, loads)
        return float(np.sum(p.force_y))

    solved = _newton_operating_point(rig, law, lateral_force, offsets)
    if solved is not None:
        omega, nu_y = solved
    else:
        from scipy.optimize import brentq

        nu_y = 0.0
        if lateral_force != 0.0 or np.any(offsets):
            sign = float(np.sign(lateral_force)) or 1.0
            lo, hi = -sign * 1e-4, sign * 1e-4
            while sign * (lateral_sum(hi) - lateral_force) < 0.0:
                hi *= 2.0
                if abs(hi) > 1.0:
                    raise ValueError(
                        f"the lateral force {lateral_force:.6g} N exceeds the lateral adhesion "
                        "of the contacts (the wheelset would slide sideways)"
                    )
            while sign * (lateral_sum(lo) - lateral_force) > 0.0:
                lo *= 2.0
                if abs(lo) > 1.0:
                    raise ValueError("no steady lateral creepage carries the lateral force")
            nu_y = float(
                brentq(lambda s: lateral_sum(s) - lateral_force, lo, hi, xtol=1e-15, rtol=1e-13)
            )
        omega = _reference_speed(rig, frozen_lateral_creep(law, nu_y + offsets))
    nu_x = r * omega / v - 1.0
    f_x, beta, alpha = (
        np.asarray(a, dtype=float)
        for a in frozen_lateral_creep(law, nu_y, spin, coupling)(nu_x, loads)
    )
    f_y, _, alpha_y = (
        np.asarray(a, dtype=float)
        for a in frozen_lateral_creep(law, nu_y, spin, coupling, lateral=True)(nu_x, loads)
    )
    torque = rig.contact_map.T @ (-r * f_x)
    x_ss = np.linalg.lstsq(rig.stiffness, torque, rcond=None)[0]
    p = law.evaluate(nu_x, nu_y + offsets, loads)
    return OperatingPoint(
        reference_speed=float(omega),
        creepage=nu_x,
        force=f_x,
        beta=beta,
        alpha=alpha,
        static_displacement=x_ss,
        lateral_creepage=nu_y + offsets,
        lateral_force=f_y,
        creep_jacobian=np.asarray(p.jacobian, dtype=float),
        lateral_alpha=alpha_y,
        spin=None if spin is None else np.asarray(spin, dtype=float),
    )


# --------------------------------------------------------------------------------------------
# Linearisation: the first-order form of the deviations
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StateSpace:
    """``z' = A z + P u``: z = [x, x', w] (w: creep-force deviations, with relaxation only)."""

    a: np.ndarray
    p: np.ndarray
    input_scale: np.ndarray  # u_i = input_scale_i (F(nu, N) - linearisation)
    velocity_map: np.ndarray  # (n_c, n_z), theta_i' = velocity_map @ z
    # the kernel's input channels (extended rigs: F_x of each contact, then F_y with the
    # lateral DOF): contact index and force (0: F_x, 1: F_y) of each, and its creepage map,
    # ``nu_x = creepage + radius * (creepage_map @ z) / speed`` (None: velocity_map, F_x only)
    channels: tuple[tuple[int, int], ...] | None = None
    creepage_map: np.ndarray | None = None  # (n_channels, n_z)
    lateral_creepage_map: np.ndarray | None = None  # (n_c, n_z), nu_y deviations
    # vertical bending: each channel's load deviation ``dN = load_map @ z`` and the load slope
    # of its force at the operating point (linearised in A), and a last input column of P
    # that takes the shaker force itself (u = dN(t))
    load_map: np.ndarray | None = None  # (n_channels, n_z) [N/m ...]
    load_slope: np.ndarray | None = None  # (n_channels,) [-]
    shaker_column: bool = False

    @property
    def kernel_map(self) -> np.ndarray:
        return self.velocity_map if self.creepage_map is None else self.creepage_map


def state_space(rig: RigModel, point: OperatingPoint) -> StateSpace:
    """Linear part (creep linearised at ``point``) and input matrix of the deviations."""
    if rig.extended:
        return _extended_state_space(rig, point)
    n = rig.n_dof
    nc = len(rig.contacts)
    r = rig.radii
    v = rig.speed
    minv = np.diag(1.0 / np.diag(rig.mass))
    b = rig.contact_map
    relax = rig.relaxation_length > 0.0
    nz = 2 * n + (nc if relax else 0)
    a = np.zeros((nz, nz))
    p = np.zeros((nz, nc))
    a[:n, n : 2 * n] = np.eye(n)
    a[n : 2 * n, :n] = -minv @ rig.stiffness
    velocity_map = np.zeros((nc, nz))
    velocity_map[:, n : 2 * n] = b
    if not relax:
        creep_damping = b.T @ np.diag(r**2 * point.beta / v) @ b
        a[n : 2 * n, n : 2 * n] = -minv @ (rig.damping + creep_damping)
        p[n : 2 * n, :] = minv @ b.T  # u = torque deviation beyond the linearisation
        scale = -r
    else:
        rate = v / rig.relaxation_length
        a[n : 2 * n, n : 2 * n] = -minv @ rig.damping
        a[n : 2 * n, 2 * n :] = -minv @ b.T @ np.diag(r)
        a[2 * n :, n : 2 * n] = rate * np.diag(point.beta * r / v) @ b
        a[2 * n :, 2 * n :] = -rate * np.eye(nc)
        p[2 * n :, :] = np.eye(nc)
        scale = np.full(nc, rate)
    return StateSpace(a, p, np.asarray(scale, dtype=float), velocity_map)


def _extended_state_space(rig: RigModel, point: OperatingPoint) -> StateSpace:
    """:func:`state_space` of a rig with lateral/yaw/roller DOFs or spin
    (:mod:`dvatool.simulate.multibody`): the creep forces linearised in all creepages at
    ``point``; the kernel's inputs are F_x(nu_x, N) of each contact and, with the lateral DOF,
    F_y(nu_x, N), both at the steady lateral creepage, minus their linearisation."""
    from dvatool.simulate.multibody import creep_maps

    if rig.relaxation_length > 0.0:
        raise ValueError("the lateral/yaw/roller/spin rig model needs relaxation_length = 0")
    n, nc = rig.n_dof, len(rig.contacts)
    r, v = rig.radii, rig.speed
    maps = creep_maps(rig, point)
    c_eff, k_eff, _ = linear_matrices(rig, point, maps)
    minv = np.diag(1.0 / np.diag(rig.mass))
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -minv @ k_eff
    a[n:, n:] = -minv @ c_eff
    channels = [(c, 0) for c in range(nc)]
    if "lateral" in rig.dof_names or (np.any(maps.qy) and point.creep_jacobian is not None):
        channels += [(c, 1) for c in range(nc)]
    shaker = maps.shaker_vector is not None
    p = np.zeros((2 * n, len(channels) + (1 if shaker else 0)))
    cmap = np.zeros((len(channels), 2 * n))
    for k, (c, force) in enumerate(channels):
        q = maps.qx if force == 0 else maps.qy
        p[n:, k] = minv @ q[:, c]
        cmap[k, :n] = maps.gx_d[c] * v / r[c]
        cmap[k, n:] = maps.gx_v[c] * v / r[c]
    load_map = load_slope = None
    if shaker:
        p[n:, -1] = minv @ maps.shaker_vector
        load_map = np.zeros((len(channels), 2 * n))
        ay = np.zeros(nc) if point.lateral_alpha is None else point.lateral_alpha
        load_slope = np.empty(len(channels))
        for k, (c, force) in enumerate(channels):
            load_map[k, :n] = maps.load_map[c]
            load_slope[k] = point.alpha[c] if force == 0 else ay[c]
    velocity_map = np.zeros((nc, 2 * n))
    velocity_map[:, n:] = rig.contact_map
    lateral = np.hstack([maps.gy_d, maps.gy_v])
    return StateSpace(
        a,
        p,
        np.ones(len(channels)),
        velocity_map,
        channels=tuple(channels),
        creepage_map=cmap,
        lateral_creepage_map=lateral,
        load_map=load_map,
        load_slope=load_slope,
        shaker_column=shaker,
    )


def linear_rig_response(rig: RigModel, point: OperatingPoint, omega: np.ndarray) -> np.ndarray:
    """Rotational velocity of each contact station per newton of shaker force, from the rig's
    own matrices with the creep linearised in all creepages (:mod:`dvatool.simulate.multibody`;
    the frequency-domain form of :func:`state_space`). [rad/(s N)]

        (-omega^2 M + j omega C_eff + K_eff) x = f_N s,     theta_i' = j omega B x

    With vertical bending the shaker's force enters as the generalised force of its axle box
    (``shaker_vector``) and the loads follow the state (``dN = load_map @ x``, in K_eff).

    Returns
    -------
    ndarray (n_freq, n_c), complex.
    """
    from dvatool.simulate.multibody import creep_maps

    maps = creep_maps(rig, point)
    c_eff, k_eff, f_n = linear_matrices(rig, point, maps)
    omega = np.asarray(omega, dtype=float)
    force = f_n @ rig.shaker_gain
    if maps.shaker_vector is not None:  # vertical bending: the shaker pushes its axle box
        force = force + maps.shaker_vector
    x = _solve_by_block(rig.mass, c_eff, k_eff, force, omega)
    return (1j * omega)[:, None] * (x @ rig.contact_map.T)


def _solve_by_block(mass, damping, stiffness, force, omega, block: int = 256) -> np.ndarray:
    """x(omega) of ``(-omega^2 M + j omega C + K) x = f``, ``block`` frequencies at a time (the
    stacked matrices of a 4001-point sweep of the bending rig would hold ~20 MB). [SI]"""
    out = np.empty((omega.size, mass.shape[0]), dtype=complex)
    for a in range(0, omega.size, block):
        w = omega[a : a + block]
        dyn = (
            -(w**2)[:, None, None] * mass[None]
            + (1j * w)[:, None, None] * damping[None]
            + stiffness[None]
        )
        rhs = np.broadcast_to(force, (w.size, mass.shape[0]))
        out[a : a + block] = np.linalg.solve(dyn, rhs[..., None])[..., 0]
    return out


def linear_load_response(rig: RigModel, point: OperatingPoint, omega: np.ndarray) -> np.ndarray:
    """Normal-load change of each contact per newton of shaker force in the linear model
    (:func:`linear_rig_response`'s system): the direct shaker gain, or with vertical bending
    ``load_map @ x``. [-], (n_freq, n_c) complex."""
    from dvatool.simulate.multibody import creep_maps

    maps = creep_maps(rig, point)
    omega = np.asarray(omega, dtype=float)
    if maps.load_map is None:
        return np.broadcast_to(rig.shaker_gain.astype(complex), (omega.size, len(rig.contacts)))
    c_eff, k_eff, _ = linear_matrices(rig, point, maps)
    x = _solve_by_block(rig.mass, c_eff, k_eff, maps.shaker_vector, omega)
    return x @ maps.load_map.T


def mechanical_energy(rig: RigModel, state: np.ndarray) -> np.ndarray:
    """Kinetic plus strain energy of the deviations ``x, x'`` (rows of ``state``). [J]"""
    n = rig.n_dof
    x, xd = state[..., :n], state[..., n : 2 * n]
    kin = 0.5 * np.einsum("...i,ij,...j->...", xd, rig.mass, xd)
    pot = 0.5 * np.einsum("...i,ij,...j->...", x, rig.stiffness, x)
    return kin + pot


# --------------------------------------------------------------------------------------------
# The linear frequency-domain prediction (for checks and small excitations)
# --------------------------------------------------------------------------------------------


def linear_velocity_response(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    contacts: Sequence[Contact],
    point: OperatingPoint,
    omega: np.ndarray,
    *,
    speed: float,
    relaxation_length: float = 0.0,
    springs: Sequence[Spring | None] | None = None,
) -> np.ndarray:
    """Rotational velocity of each contact station per newton of shaker force. [rad/(s N)]

    Linearised creep at the operating point, ``dF = (alpha dN + beta dnu) / (1 + j omega L/V)``,
    ``dnu = r j omega dtheta / V``, closed around the core's rotational receptance H between the
    contact stations with the absorbers coupled
    (:func:`dvatool.model.receptance.coupled_receptance`):

        (I + (j omega / V) H R B R / (1 + j omega L / V)) dtheta = -H R alpha s / (1 + ...)

    ``springs`` (one per absorber, or None) replaces an absorber's ``k_a (1 + j eta) + j omega
    c_a`` by a frequency-dependent spring (a ring's ``g G*(f, T)``, as in
    :func:`dvatool.model.receptance.absorber_compliance`).

    Returns
    -------
    ndarray (n_freq, n_c), complex.
    """
    from dvatool.model.receptance import coupled_receptance

    st = [model.station_index(c.station) for c in contacts]
    d = [model.station_index(a.station) for a in absorbers]
    ja = np.array([a.inertia for a in absorbers])
    ka = np.array([a.stiffness for a in absorbers])
    ca = np.array([a.damping for a in absorbers])
    eta = np.array([a.loss_factor for a in absorbers])
    omega = np.asarray(omega, dtype=float)
    h = coupled_receptance(model, omega, st, st, d, ja, ka, ca, eta, springs=springs)
    r = np.array([c.rolling_radius for c in contacts])
    s = np.array([1.0 if c.shaker else 0.0 for c in contacts])
    lag = 1.0 + 1j * omega * relaxation_length / speed
    jw = 1j * omega
    eye = np.eye(len(contacts))
    loop = eye + (jw / (speed * lag))[:, None, None] * (h * (r * point.beta * r)[None, None, :])
    rhs = -(h @ (r * point.alpha * s)) / lag[:, None]
    theta = np.linalg.solve(loop, rhs[..., None])[..., 0]
    return jw[:, None] * theta
