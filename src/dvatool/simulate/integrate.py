"""Time integration of the roller-rig model of :mod:`dvatool.simulate.model`.

Exponential Runge-Kutta (ETD2RK, :mod:`dvatool.simulate.kernel`) of the deviations from the
steady state. The linear part, with the creep law linearised at the operating point (its damping
r^2 beta / V makes the system stiff when the contact sticks), is integrated exactly by a matrix
exponential; the creep law's departure from the linearisation and the shaker's load variation
are the second-order explicit part. The kernel reads the creep law from a table
(:func:`creep_table`). :meth:`Simulation.radau_reference` integrates the same model with the
exact creep law by scipy's Radau, the reference of the accuracy checks (docs/simulate.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from dvatool.simulate.model import (
    CreepFunction,
    Excitation,
    OperatingPoint,
    RigModel,
    StateSpace,
    combined_operating_point,
    frozen_creep_pair,
    frozen_lateral_creep,
    operating_point,
    state_space,
)
from dvatool.wheelrail.creep import CombinedCreepLaw

# --------------------------------------------------------------------------------------------
# The exponential integrator's matrices
# --------------------------------------------------------------------------------------------


def etd_matrices(a: np.ndarray, p: np.ndarray, h: float) -> tuple[np.ndarray, ...]:
    """``exp(A h)``, ``h phi_1(A h) P`` and ``h phi_2(A h) P`` from one matrix exponential.

    The exponential of the block matrix [[A h, P h, 0], [0, 0, I], [0, 0, 0]] holds them in its
    first block row (Van Loan 1978; valid for singular A, e.g. the rigid-body mode).
    """
    from scipy.linalg import expm

    nz, nu = p.shape
    big = np.zeros((nz + 2 * nu, nz + 2 * nu))
    big[:nz, :nz] = a * h
    big[:nz, nz : nz + nu] = p * h
    big[nz : nz + nu, nz + nu :] = np.eye(nu)
    e = expm(big)
    return e[:nz, :nz], e[:nz, nz : nz + nu], e[:nz, nz + nu :]


# --------------------------------------------------------------------------------------------
# Creep table for the kernel
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CreepTable:
    """F and dF/dnu of one contact on a grid: uniform in creepage, uniform in load."""

    nu0: float
    dnu: float
    load0: float
    dload: float
    force: np.ndarray  # (n_load, n_nu) [N]
    slope: np.ndarray  # (n_load, n_nu) [N]

    def evaluate(self, nu: np.ndarray, load: np.ndarray) -> np.ndarray:
        """Vectorised version of the kernel's interpolation (for checks). [N]"""
        from dvatool.simulate.kernel import _table_force

        fun = _table_force
        nu, load = np.broadcast_arrays(np.asarray(nu, float), np.asarray(load, float))
        return np.array(
            [
                fun(x, n, self.nu0, self.dnu, self.load0, self.dload, self.force, self.slope)
                for x, n in zip(nu.ravel(), load.ravel(), strict=True)
            ]
        ).reshape(nu.shape)


def creep_table(
    creep: CreepFunction,
    nu_range: tuple[float, float],
    load_range: tuple[float, float],
    *,
    nu_points: int = 40001,
    load_points: int = 9,
    out: tuple[np.ndarray, np.ndarray] | None = None,
) -> CreepTable:
    """Tabulate a creep law for the kernel (cubic Hermite in nu: error ~ dnu^4 F'''' / 384).

    Built in place, one load at a time: the law's temporaries are those of one row
    (``nu_points`` values), not of the whole table. ``out``: two (load_points, nu_points)
    arrays to fill (e.g. one contact's slice of the kernel's stacked tables).
    """
    nu = np.linspace(*nu_range, nu_points)
    lo, hi = load_range
    if hi <= lo:
        hi = lo * (1.0 + 1e-6) + 1e-9
    loads = np.linspace(lo, hi, load_points)
    if out is None:
        out = (np.empty((load_points, nu_points)), np.empty((load_points, nu_points)))
    force, slope = out
    for j in range(load_points):
        f, d, _ = creep(nu, np.full(nu_points, loads[j]))
        force[j] = f
        slope[j] = d
    return CreepTable(
        float(nu[0]),
        float(nu[1] - nu[0]),
        float(loads[0]),
        float(loads[1] - loads[0]),
        force,
        slope,
    )


def _pair_tables(pair, nu_range, load_range, nu_points, load_points, arrays):
    """The F_x and F_y tables of one contact (:func:`creep_table`'s grid) from one evaluation
    of the combined law per load (:func:`dvatool.simulate.model.frozen_creep_pair`)."""
    nu = np.linspace(*nu_range, nu_points)
    lo, hi = load_range
    if hi <= lo:
        hi = lo * (1.0 + 1e-6) + 1e-9
    loads = np.linspace(lo, hi, load_points)
    fx, sx, fy, sy = arrays
    for j in range(load_points):
        fx[j], sx[j], fy[j], sy[j] = pair(nu, np.full(nu_points, loads[j]))
    grid = (float(nu[0]), float(nu[1] - nu[0]), float(loads[0]), float(loads[1] - loads[0]))
    return CreepTable(*grid, fx, sx), CreepTable(*grid, fy, sy)


class KernelParams(NamedTuple):
    velocity_map: np.ndarray
    creepage: np.ndarray
    radius: np.ndarray
    speed: float
    load: np.ndarray
    shaker_gain: np.ndarray
    nu0: float
    dnu: float
    load0: np.ndarray
    dload: np.ndarray
    force: np.ndarray  # (n_c, n_load, n_nu)
    slope: np.ndarray
    force_ss: np.ndarray
    beta: np.ndarray
    input_scale: np.ndarray
    load_map: np.ndarray  # (n_c, n_z): dN = load_map @ z (vertical bending; else zeros)
    load_slope: np.ndarray  # (n_c,) dF/dN linearised with it [-]
    has_load_map: bool


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TimeHistory:
    """A simulated record (SI units; angular velocities are deviations from Omega_ref).

    Attributes
    ----------
    time : (n_t,) [s]
    state : (n_t, n_z) deviations z = [x, x', w] from the steady state (None when the run was
        asked not to keep it: ``keep_state=False``).
    shaker_force : (n_t,) [N]
    wheel_velocity : (n_t, n_c) rotational velocity of each contact's station. [rad/s]
    creepage : (n_t, n_c) [-]
    creep_force : (n_t, n_c) [N]
    normal_force : (n_t, n_c) [N]
    """

    time: np.ndarray
    state: np.ndarray | None
    shaker_force: np.ndarray
    wheel_velocity: np.ndarray
    creepage: np.ndarray
    creep_force: np.ndarray
    normal_force: np.ndarray
    reference_speed: float
    time_step: float
    steps: int
    stations: tuple[str, ...]
    out_of_table: bool = False

    @property
    def sample_rate(self) -> float:
        return 1.0 / float(self.time[1] - self.time[0])


@dataclass(frozen=True)
class Simulation:
    """A rig model ready to integrate: operating point, ETD matrices, creep table."""

    rig: RigModel
    creep: CreepFunction
    point: OperatingPoint
    space: StateSpace
    time_step: float
    contact_creeps: tuple[CreepFunction, ...] | None = None  # per contact, for the tables
    lateral_creeps: tuple[CreepFunction, ...] | None = None  # F_y per contact (lateral DOF)
    pair_creeps: tuple[Callable, ...] | None = None  # (F_x, F_x', F_y, F_y') per contact
    # creepage points of the creep tables: 40 001 (interpolation error ~1e-11 N on the rig);
    # 10 001 on a rig with lateral/yaw/roller/spin (up to twice the channels; error ~3e-9 N)
    table_points: int = 40001
    # creep tables shared by the simulations of one setup (same law): run_cases passes one
    # dict to both runs, whose operating points, hence tables, are the same
    table_cache: dict | None = field(default=None, compare=False, repr=False)

    def run(
        self,
        excitation: Excitation,
        *,
        duration: float | None = None,
        output_stride: int = 1,
        initial_state: np.ndarray | None = None,
        progress: Callable[[float], None] | None = None,
        chunk_steps: int = 20000,
        kernel: str | None = None,
        keep_state: bool = True,
    ) -> TimeHistory:
        """Integrate from the steady state (or ``initial_state``) over ``duration`` seconds.

        ``kernel``: the loop's implementation, ``"c"``, ``"numba"`` or ``"python"``
        (:func:`dvatool.simulate.kernel.run_steps`; None: the fastest one installed).
        ``keep_state``: False keeps only the contact quantities (``state`` None: the
        ``dvatool simulate`` command, to hold less memory).
        """
        from dvatool.simulate.kernel import run_steps

        h = self.time_step
        big_t = excitation.duration if duration is None else duration
        n_steps = max(int(round(big_t / h)), 1)
        n_steps = int(np.ceil(n_steps / output_stride)) * output_stride

        def shaker_at(first: int, stop: int, step: int = 1) -> np.ndarray:
            """The shaker force at steps first, first + step, ... < stop (computed by chunk:
            the same values as over the whole record, without holding it). [N]"""
            t = np.arange(first, stop, step) * h
            return np.ascontiguousarray(excitation.force(t), dtype=float)

        lo_hi = [np.inf, -np.inf]
        for a in range(0, n_steps + 1, chunk_steps):
            f = shaker_at(a, min(a + chunk_steps, n_steps + 1))
            lo_hi = [min(lo_hi[0], float(f.min())), max(lo_hi[1], float(f.max()))]
        rig, point, space = self.rig, self.point, self.space
        nz = space.a.shape[0]
        extremes = np.array(lo_hi)  # the load range of the tables
        loads = rig.loads[None, :] + rig.shaker_gain[None, :] * extremes[:, None]
        if space.load_map is not None:  # vertical bending: the loads follow the state
            loads = np.vstack([loads, self._bending_load_range(excitation, extremes)])
        table, force_tab, slope_tab = self._table(point, loads, nu_points=self.table_points)
        phi, p1, p2 = etd_matrices(space.a, space.p, h)
        if space.channels is None:
            ch = np.arange(len(rig.contacts))
            force_ss, beta = point.force, point.beta
        else:  # F_x of each contact, then F_y (lateral DOF): steady values and d/dnu_x
            ch = np.array([c for c, _ in space.channels])
            lateral = np.array([f == 1 for _, f in space.channels])
            force_ss, beta = point.force[ch], point.beta[ch]
            if lateral.any():  # (combined creep: the lateral force and its slope exist)
                force_ss = np.where(lateral, point.lateral_force[ch], force_ss)
                beta = np.where(lateral, point.creep_jacobian[ch, 1, 0], beta)
        params = KernelParams(
            velocity_map=np.ascontiguousarray(space.kernel_map),
            creepage=np.ascontiguousarray(point.creepage[ch]),
            radius=np.ascontiguousarray(rig.radii[ch]),
            speed=rig.speed,
            load=np.ascontiguousarray(rig.loads[ch]),
            shaker_gain=np.ascontiguousarray(rig.shaker_gain[ch]),
            nu0=table[0].nu0,
            dnu=table[0].dnu,
            load0=np.array([t.load0 for t in table]),
            dload=np.array([t.dload for t in table]),
            force=force_tab,
            slope=slope_tab,
            force_ss=np.ascontiguousarray(force_ss),
            beta=np.ascontiguousarray(beta),
            input_scale=space.input_scale,
            load_map=np.ascontiguousarray(
                np.zeros((ch.size, nz)) if space.load_map is None else space.load_map
            ),
            load_slope=np.ascontiguousarray(
                np.zeros(ch.size) if space.load_slope is None else space.load_slope
            ),
            has_load_map=space.load_map is not None,
        )
        z = np.zeros(nz) if initial_state is None else np.array(initial_state, dtype=float)
        n_out = n_steps // output_stride + 1
        # keep_state=False: store only the contact projections of the state (what the history
        # needs), not the state (24 values per sample on the bending rig)
        project, hist_space = None, space
        if not keep_state and rig.relaxation_length == 0.0:
            project, hist_space = _projection(space, len(rig.contacts))
        out = np.empty((n_out, nz if project is None else project.shape[0]))
        chunk = max(chunk_steps // output_stride, 1) * output_stride
        row = 0
        k = 0
        phi, p1, p2 = (np.ascontiguousarray(m) for m in (phi, p1, p2))
        while k < n_steps:
            m = min(chunk, n_steps - k)
            buf = np.empty((m // output_stride + 1, nz))
            z = run_steps(
                z, shaker_at(k, k + m + 1), output_stride, buf, phi, p1, p2, params, kernel=kernel
            )
            if project is not None:
                buf = buf @ project.T
            if row == 0:
                out[0] = buf[0]
            out[row + 1 : row + 1 + m // output_stride] = buf[1:]
            row += m // output_stride
            k += m
            if progress is not None:
                progress(k / n_steps)
        del params, force_tab, slope_tab  # the tables are not needed for the history
        steps = np.arange(0, n_steps + 1, output_stride)
        hist = self._history(
            steps * h, out, shaker_at(0, n_steps + 1, output_stride), n_steps, hist_space
        )
        if space.load_map is not None:  # the loads stayed inside the tables' range?
            n_c = len(rig.contacts)
            lo_n = np.array([t.load0 for t in table[:n_c]])
            hi_n = lo_n + np.array([t.dload * (t.force.shape[0] - 1) for t in table[:n_c]])
            inside = np.all((hist.normal_force >= lo_n) & (hist.normal_force <= hi_n))
            hist = replace(hist, out_of_table=hist.out_of_table or not bool(inside))
        del table
        if not keep_state:
            hist = replace(hist, state=None)
        return hist

    def _bending_load_range(self, excitation: Excitation, extremes: np.ndarray) -> np.ndarray:
        """The normal loads the tables cover with vertical bending: each contact's static load
        +- 3 times the linear model's largest |dN_i / dN| over the excitation's band (0 to
        twice its top frequency for a series; at least 1) times the largest |shaker force|.
        [N], shape (2, n_c)"""
        from dvatool.simulate.model import SineSweep, linear_load_response

        rig = self.rig
        if isinstance(excitation, SineSweep):
            f_lo = min(excitation.start_hz, excitation.stop_hz)
            f_hi = max(excitation.start_hz, excitation.stop_hz)
        elif hasattr(excitation, "frequency"):
            f_lo = f_hi = float(excitation.frequency)
        else:
            f_lo, f_hi = 0.0, 0.05 / self.time_step  # 20 steps per period
        # from 1 Hz at least: at 0 the free rotation makes the dynamic stiffness singular
        omega = 2.0 * np.pi * np.linspace(max(0.5 * f_lo, 1.0), 1.5 * f_hi, 400)
        gain = np.abs(linear_load_response(rig, self.point, omega)).max(axis=0)
        span = 3.0 * np.maximum(gain, 1.0) * float(np.max(np.abs(extremes)))
        return np.vstack([rig.loads - span, rig.loads + span])

    @staticmethod
    def creepage_range(point: OperatingPoint) -> tuple[float, float]:
        """The creepages the creep table covers: the steady ones, widened by 4 times the
        largest of them (at least 0.05) on both sides. [-]"""
        nu = point.creepage
        span = max(0.05, 4.0 * float(np.max(np.abs(nu))))
        return float(nu.min()) - span, float(nu.max()) + span

    def _table(
        self, point: OperatingPoint, loads: np.ndarray, nu_points: int = 40001, load_points: int = 9
    ) -> tuple[list[CreepTable], np.ndarray, np.ndarray]:
        """Each contact's creep table, written in place into the kernel's stacked
        (n_c, load_points, nu_points) force and slope arrays (returned with the tables)."""
        lo, hi = self.creepage_range(point)
        chans = self.space.channels or tuple((c, 0) for c in range(len(self.rig.contacts)))
        key = None
        if self.table_cache is not None:
            key = (
                chans,
                lo,
                hi,
                loads.tobytes(),
                point.creepage.tobytes(),
                b"" if point.lateral_creepage is None else point.lateral_creepage.tobytes(),
                nu_points,
                load_points,
            )
            if key in self.table_cache:
                return self.table_cache[key]
        n_ch = len(chans)
        force = np.empty((n_ch, load_points, nu_points))
        slope = np.empty((n_ch, load_points, nu_points))
        out: list[CreepTable | None] = [None] * n_ch
        paired = {i for i, which in chans if which == 1} if self.pair_creeps else set()
        for k, (i, which) in enumerate(chans):
            n_lo, n_hi = float(loads[:, i].min()), float(loads[:, i].max())
            pad = 0.02 * max(n_hi - n_lo, 1e-3 * abs(n_hi))
            if i in paired:  # F_x and F_y of contact i from one evaluation of the law
                if which == 0:
                    ky = chans.index((i, 1))
                    out[k], out[ky] = _pair_tables(
                        self.pair_creeps[i],
                        (lo, hi),
                        (n_lo - pad, n_hi + pad),
                        nu_points,
                        load_points,
                        (force[k], slope[k], force[ky], slope[ky]),
                    )
                continue
            if which == 1:
                creep = self.lateral_creeps[i]
            else:
                creep = self.contact_creeps[i] if self.contact_creeps else self.creep
            out[k] = creep_table(
                creep,
                (lo, hi),
                (n_lo - pad, n_hi + pad),
                nu_points=nu_points,
                load_points=load_points,
                out=(force[k], slope[k]),
            )
        result = (out, force, slope)
        if key is not None:
            self.table_cache[key] = result
        return result

    def _history(
        self,
        t: np.ndarray,
        z: np.ndarray,
        shaker: np.ndarray,
        steps: int,
        space: StateSpace | None = None,
    ) -> TimeHistory:
        """The record from the stored states ``z`` (or their projections, with the ``space``
        of :func:`_projection`)."""
        rig, point = self.rig, self.point
        space = self.space if space is None else space
        vel = z @ space.velocity_map.T
        n_c = len(rig.contacts)
        if space.creepage_map is None:
            nu = point.creepage[None, :] + rig.radii[None, :] * vel / rig.speed
        else:
            eq = z @ space.creepage_map[:n_c].T
            nu = point.creepage[None, :] + rig.radii[None, :] * eq / rig.speed
        loads = rig.loads[None, :] + rig.shaker_gain[None, :] * shaker[:, None]
        if space.load_map is not None:  # vertical bending: dN = load_map @ z
            loads = loads + z @ space.load_map[:n_c].T
        if rig.relaxation_length > 0.0:
            force = point.force[None, :] + z[:, 2 * rig.n_dof :]
        else:
            force = np.empty_like(nu)
            for a in range(0, nu.shape[0], 8192):  # in blocks: the law's temporaries stay small
                b = slice(a, a + 8192)
                force[b] = self.creep(nu[b], loads[b])[0]
            if space.lateral_creepage_map is not None and point.creep_jacobian is not None:
                # F_x's linearised dependence on the lateral creepage's deviation
                force += (z @ space.lateral_creepage_map.T) * point.creep_jacobian[:, 0, 1]
        lo, hi = self.creepage_range(point)
        outside = bool(np.any(nu < lo) or np.any(nu > hi))
        return TimeHistory(
            time=t,
            state=z,
            shaker_force=shaker,
            wheel_velocity=vel,
            creepage=nu,
            creep_force=force,
            normal_force=loads,
            reference_speed=point.reference_speed,
            time_step=self.time_step,
            steps=steps,
            stations=tuple(c.station for c in rig.contacts),
            out_of_table=outside,
        )

    def rhs(self, excitation: Excitation) -> Callable[[float, np.ndarray], np.ndarray]:
        """Right-hand side of the same model with the exact creep law (for solve_ivp checks).
        On an extended rig (lateral/yaw/roller/spin/bending) it is the state space's
        ``A z + P u(z, t)`` with u from the exact creep functions instead of the tables."""
        rig, point = self.rig, self.point
        if rig.extended:
            return self._extended_rhs(excitation)
        n = rig.n_dof
        r, v = rig.radii, rig.speed
        minv = 1.0 / np.diag(rig.mass)
        b = rig.contact_map
        relax = rig.relaxation_length > 0.0

        def fun(t: float, z: np.ndarray) -> np.ndarray:
            x, xd = z[:n], z[n : 2 * n]
            vel = b @ xd
            nu = point.creepage + r * vel / v
            load = rig.loads + rig.shaker_gain * float(excitation.force(t))
            f_ss = np.asarray(self.creep(nu, load)[0], dtype=float)
            f = point.force + z[2 * n :] if relax else f_ss
            torque = b.T @ (-r * (f - point.force))
            acc = minv * (-rig.stiffness @ x - rig.damping @ xd + torque)
            out = [xd, acc]
            if relax:
                out.append(v / rig.relaxation_length * (f_ss - f))
            return np.concatenate(out)

        return fun

    def jacobian(self, excitation: Excitation) -> Callable[[float, np.ndarray], np.ndarray]:
        """Jacobian of :meth:`rhs` (the linear part with the local creep slope beta(nu))."""
        rig, point, space = self.rig, self.point, self.space
        r, v = rig.radii, rig.speed
        if rig.extended:
            return self._extended_rhs(excitation, jacobian=True)

        def jac(t: float, z: np.ndarray) -> np.ndarray:
            vel = space.velocity_map @ z
            nu = point.creepage + r * vel / v
            load = rig.loads + rig.shaker_gain * float(excitation.force(t))
            slope = np.asarray(self.creep(nu, load)[1], dtype=float) - point.beta
            du = space.input_scale * slope * r / v
            return space.a + space.p @ (du[:, None] * space.velocity_map)

        return jac

    def _channels(self):
        """Per kernel channel of an extended rig: contact, its exact creep function (F, dF/dnu,
        dF/dN), steady force and slopes (as :meth:`run` gives the kernel)."""
        point, space = self.point, self.space
        out = []
        for k, (i, which) in enumerate(space.channels):
            if which == 1:
                creep = self.lateral_creeps[i]
                f_ss, beta = point.lateral_force[i], point.creep_jacobian[i, 1, 0]
            else:
                creep = self.contact_creeps[i] if self.contact_creeps else self.creep
                f_ss, beta = point.force[i], point.beta[i]
            alpha = 0.0 if space.load_slope is None else float(space.load_slope[k])
            out.append((i, creep, float(f_ss), float(beta), alpha))
        return out

    def _extended_rhs(self, excitation: Excitation, *, jacobian: bool = False):
        """:meth:`rhs` (or its Jacobian) of an extended rig: ``A z + P u(z, t)`` with each
        channel's ``u = F(nu, N) - F_ss - beta (nu - nu_ss) - alpha (N - N_ss)`` from the exact
        creep function, and the shaker's own input column with vertical bending."""
        rig, point, space = self.rig, self.point, self.space
        r, v = rig.radii, rig.speed
        chans = self._channels()
        cmap = space.creepage_map
        n_ch = len(chans)
        lmap = space.load_map

        def evaluate(t: float, z: np.ndarray):
            shaker = float(excitation.force(t))
            u = np.zeros(space.p.shape[1])
            du = np.zeros((space.p.shape[1], z.size))
            for k, (i, creep, f_ss, beta, alpha) in enumerate(chans):
                dnu = r[i] * float(cmap[k] @ z) / v
                d_load = rig.shaker_gain[i] * shaker
                if lmap is not None:
                    d_load += float(lmap[k] @ z)
                f, slope, load_slope = (
                    float(np.asarray(a))
                    for a in creep(point.creepage[i] + dnu, rig.loads[i] + d_load)
                )
                lin_load = alpha * (d_load - rig.shaker_gain[i] * shaker)
                u[k] = f - f_ss - beta * dnu - lin_load
                du[k] = (slope - beta) * r[i] / v * cmap[k]
                if lmap is not None:
                    du[k] += (load_slope - alpha) * lmap[k]
            if space.shaker_column:
                u[n_ch] = shaker
            return u, du

        if jacobian:
            return lambda t, z: space.a + space.p @ evaluate(t, z)[1]
        return lambda t, z: space.a @ z + space.p @ evaluate(t, z)[0]

    def radau_reference(self, excitation: Excitation, t_eval: np.ndarray) -> np.ndarray:
        """Reference solution by ``scipy.integrate.solve_ivp`` (Radau, rtol 1e-7, atol 1e-12,
        analytic Jacobian) from rest: the state at ``t_eval`` [s], shape (n_state, n_t)."""
        from scipy.integrate import solve_ivp

        ref = solve_ivp(
            self.rhs(excitation),
            (0.0, float(t_eval[-1])),
            np.zeros(self.space.a.shape[0]),
            method="Radau",
            rtol=1e-7,
            atol=1e-12,
            t_eval=t_eval,
            jac=self.jacobian(excitation),
        )
        if not ref.success:
            raise FloatingPointError(f"Radau reference failed: {ref.message}")
        return ref.y


def _projection(space: StateSpace, n_c: int) -> tuple[np.ndarray, StateSpace]:
    """The rows of the maps a history needs (velocity, creepage, lateral creepage and load of
    each contact) stacked into one projection P, and a state space whose maps read the
    projected state ``P z`` (selector rows of 1 and 0: the same values)."""
    maps = [space.velocity_map]
    for m in (space.creepage_map, space.lateral_creepage_map, space.load_map):
        if m is not None:
            maps.append(m[:n_c])
    project = np.vstack(maps)
    eye = np.eye(project.shape[0])
    blocks = iter(range(0, project.shape[0], n_c))
    pick = {}
    pick["velocity_map"] = eye[next(blocks) :][:n_c]
    for name in ("creepage_map", "lateral_creepage_map", "load_map"):
        if getattr(space, name) is not None:
            pick[name] = eye[next(blocks) :][:n_c]
    return project, replace(space, **pick)


def prepare(
    rig: RigModel,
    creep: CreepFunction,
    *,
    time_step: float = 5.0e-5,
    combined: CombinedCreepLaw | None = None,
    lateral_force: float = 0.0,
) -> Simulation:
    """Operating point, linearised state space and the integrator's step for ``rig``.

    With ``combined`` (a :class:`~dvatool.wheelrail.creep.CombinedCreepLaw`) the operating point
    also solves the lateral equilibrium ``sum F_y = lateral_force`` [N]
    (:func:`~dvatool.simulate.model.combined_operating_point`) and the simulation runs with the
    longitudinal creep law at that lateral creepage (``creep`` is then not used). Without the
    rig's lateral/yaw DOFs the lateral creepage stays at its steady value; with them
    (``rig.extension``, :mod:`dvatool.simulate.multibody`) its deviations enter linearised, and
    with spin each contact's lateral creepage is ``nu_y + lever(N) phi_i``.
    """
    if combined is None:
        point = operating_point(rig, creep)
        return Simulation(rig, creep, point, state_space(rig, point), float(time_step))
    ext = rig.extension
    spin = None if ext is None else ext.spin
    coupling = None if ext is None else ext.spin_coupling
    point = combined_operating_point(rig, combined, lateral_force, spin=spin, coupling=coupling)
    if spin is None or coupling is None:
        nu_y = point.lateral_creepage
        per_contact = tuple(frozen_lateral_creep(combined, float(n)) for n in nu_y)
        lateral = tuple(frozen_lateral_creep(combined, float(n), lateral=True) for n in nu_y)
        pairs = tuple(frozen_creep_pair(combined, float(n)) for n in nu_y)
        whole = frozen_lateral_creep(combined, nu_y)
    else:
        nu_y = point.lateral_creepage - coupling.lever_at(rig.loads) * spin  # the common part
        per_contact = tuple(
            frozen_lateral_creep(combined, float(nu_y[i]), float(spin[i]), coupling)
            for i in range(len(rig.contacts))
        )
        lateral = tuple(
            frozen_lateral_creep(combined, float(nu_y[i]), float(spin[i]), coupling, lateral=True)
            for i in range(len(rig.contacts))
        )
        pairs = tuple(
            frozen_creep_pair(combined, float(nu_y[i]), float(spin[i]), coupling)
            for i in range(len(rig.contacts))
        )
        whole = frozen_lateral_creep(combined, nu_y, spin, coupling)
    return Simulation(
        rig,
        whole,
        point,
        state_space(rig, point),
        float(time_step),
        contact_creeps=per_contact,
        lateral_creeps=lateral,
        pair_creeps=pairs,
        table_points=10001 if rig.extended else 40001,
    )
