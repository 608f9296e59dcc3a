"""The roller rig's multibody extension: lateral and yaw DOFs of the wheelset on its primary
suspension, the roller's inertia and drive compliance, and spin creepage (docs/simulate.md
"Lateral, yaw, roller and spin").

Coordinates appended to those of :func:`dvatool.simulate.model.assemble_rig` (after the
absorbers), each a deviation from the steady state: the wheelset's lateral displacement y [m]
and yaw angle psi [rad] (the axle boxes on springs and dampers to the inertial frame) and the
roller's rotation theta_R [rad] (on the drive's torsional spring to a motor at constant speed).

Kinematics (x along the roller surface's motion under the wheel reversed, y towards contact 0,
contact i at lateral position s_i b0 with s = (+1, -1); creepages in dvatool's sign, minus the
slip of the wheel over the roller divided by V, so that the force on the wheel is +F(nu)):

    nu_x,i = (r_i (Omega + theta_i') - V - R theta_R' + s_i b0 psi') / V,  r_i = r0 + s_i gamma y
    nu_y   = psi - y' / V
    phi_i  = s_i sin(delta) (1/r0 + 1/R) - psi' / V                      (spin, [1/m])

linearised in the coordinates (the products of deviations are dropped; the creep law stays
nonlinear in nu_x and N). Generalised forces of the creep forces at contact i: -r_i F_x,i on the
wheel's torsion (and -s_i gamma F_x,i per metre of y through the lever r_i), -s_i b0 F_x,i on the
yaw, +R F_x,i on the roller, F_y,i on the lateral displacement. Spin enters the combined law as
the equivalent lateral creepage ``lever(N) phi_i`` (:class:`dvatool.wheelrail.creep.SpinCoupling`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Suspension:
    """The wheelset on its primary suspension: two axle boxes at +-``half_spacing``.

    ``lateral`` / ``yaw`` switch the two DOFs on (either may be off). SI units.
    """

    mass: float  # wheelset mass m [kg]
    yaw_inertia: float  # I_z [kg m^2]
    half_spacing: float  # d_b, lateral half-distance of the axle boxes [m]
    longitudinal_stiffness: float  # per axle box [N/m]
    longitudinal_damping: float  # per axle box [N s/m]
    lateral_stiffness: float  # per axle box [N/m]
    lateral_damping: float  # per axle box [N s/m]
    lateral: bool = True
    yaw: bool = True
    vertical_stiffness: float = 0.0  # per axle box, on [rig.bending]'s vertical modes [N/m]
    vertical_damping: float = 0.0  # per axle box [N s/m]


@dataclass(frozen=True)
class Roller:
    """The roller's rotation on the drive's compliance (motor at constant speed). SI units."""

    inertia: float  # J_R [kg m^2]
    radius: float  # R [m]
    drive_stiffness: float  # k_d [N m/rad]
    drive_damping: float = 0.0  # c_d [N m s/rad]


@dataclass(frozen=True)
class Bending:
    """The wheelset's bending modes at the contacts (docs/simulate.md "Bending modes at the
    contacts"). SI units; arrays per contact in the rig's contact order.

    Vertical plane (coordinates ``vertical_names``: the rigid bounce and roll, then the
    bending modes; w_z upwards, y towards contact 0): each coordinate's upward deflection at
    the contacts ``w`` and the wheels' roll ``theta_x = dw_z/dy`` (the contact point, r below
    the axle, moves sideways by ``r theta_x``), its deflection at the axle boxes ``w_box``
    (the box on each contact's side, where [rig.suspension]'s vertical springs and dampers
    act; the shaker pushes the one on contact ``shaker``'s side). The contacts are linearised
    Hertz springs ``k_N = 3 N / (2 delta)`` (Johnson, *Contact Mechanics*, 1985, §4.2, from
    ``delta = C_H N^(2/3)``): ``dN_i = -k_N,i w_i``.

    Lateral plane (horizontal bending, coordinates ``lateral_names``): each mode's fore-aft
    deflection of the contacts ``u`` (in the sense that the wheelset's yaw psi gives
    ``u_i = s_i b0 psi``) and the wheels' rotation about the vertical axis ``theta_z`` (in
    psi's sense); ``u_box`` its fore-aft deflection at the axle box on each contact's side,
    where [rig.suspension]'s longitudinal springs and dampers act on it.
    """

    vertical_names: tuple[str, ...] = ()
    vertical_mass: np.ndarray = field(default_factory=lambda: np.zeros(0))  # [kg | kg m^2]
    vertical_damping: np.ndarray = field(default_factory=lambda: np.zeros(0))  # modal [N s/m]
    vertical_stiffness: np.ndarray = field(default_factory=lambda: np.zeros(0))  # modal [N/m]
    w: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))  # (n_c, n_v) [-]
    theta_x: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))  # (n_c, n_v) [1/m]
    w_box: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))  # (2, n_v) [-]
    shaker: int = 1  # the contact on whose side the shaker's axle box is
    normal_stiffness: np.ndarray = field(default_factory=lambda: np.zeros(2))  # k_N [N/m]
    lateral_names: tuple[str, ...] = ()
    lateral_mass: np.ndarray = field(default_factory=lambda: np.zeros(0))  # [kg]
    lateral_damping: np.ndarray = field(default_factory=lambda: np.zeros(0))  # [N s/m]
    lateral_stiffness: np.ndarray = field(default_factory=lambda: np.zeros(0))  # [N/m]
    u: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))  # (n_c, n_l) [-]
    theta_z: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))  # (n_c, n_l) [1/m]
    u_box: np.ndarray = field(default_factory=lambda: np.zeros((2, 0)))  # (2, n_l) [-]

    @property
    def vertical(self) -> bool:
        return len(self.vertical_names) > 0

    def names(self) -> tuple[str, ...]:
        return self.vertical_names + self.lateral_names

    def blocks(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mass, damping and stiffness of the bending coordinates (vertical, then lateral),
        the contacts' Hertz springs ``w^T diag(k_N) w`` on the vertical ones. [SI]"""
        m = np.concatenate([self.vertical_mass, self.lateral_mass])
        c = np.concatenate([self.vertical_damping, self.lateral_damping])
        k = np.diag(np.concatenate([self.vertical_stiffness, self.lateral_stiffness]))
        n_v = len(self.vertical_names)
        k[:n_v, :n_v] += self.w.T @ (self.normal_stiffness[:, None] * self.w)
        return np.diag(m), np.diag(c), k


def rigid_vertical_modes(
    mass: float, roll_inertia: float, half_gauge: float, shaker_arm: float, shaker: int
) -> dict:
    """The wheelset's rigid bounce (w = 1) and roll (w = y, theta_x = 1) at contacts
    ``y_i = s_i b0`` and at the shaker's axle box ``y = s_shaker arm``: names, modal masses
    [kg, kg m^2], ``w`` (n_c, 2), ``theta_x`` (n_c, 2) [1/m] and ``w_box`` (2, 2) at the
    axle boxes ``y = s_b arm`` (the shaker's on contact ``shaker``'s side)."""
    y = SIDES * half_gauge
    return {
        "names": ("bounce", "roll"),
        "mass": np.array([mass, roll_inertia]),
        "w": np.column_stack([np.ones(2), y]),
        "theta_x": np.column_stack([np.zeros(2), np.ones(2)]),
        "w_box": np.column_stack([np.ones(2), SIDES * shaker_arm]),
    }


@dataclass(frozen=True)
class Extension:
    """What the rig has beyond the torsion: the DOFs, the geometry and the steady spin.

    Attributes
    ----------
    suspension, roller : the new DOFs (None: off).
    half_gauge : b0, lateral half-distance of the contacts (yaw lever). [m]
    conicity : gamma (rolling radius per metre of lateral displacement). [-]
    spin : steady spin creepage of each contact, phi_i (None: no spin). [1/m]
    spin_coupling : the contacts' :class:`~dvatool.wheelrail.creep.SpinCoupling` (with spin).
    bending : the wheelset's bending modes at the contacts (None: rigid in bending).
    """

    suspension: Suspension | None = None
    roller: Roller | None = None
    half_gauge: float = 0.0
    conicity: float = 0.0
    spin: np.ndarray | None = None
    spin_coupling: object | None = None
    bending: Bending | None = None

    @property
    def has_dofs(self) -> bool:
        s = self.suspension
        b = self.bending is not None and len(self.bending.names()) > 0
        return b or self.roller is not None or (s is not None and (s.lateral or s.yaw))

    def dof_names(self) -> tuple[str, ...]:
        s = self.suspension
        out = []
        if s is not None and s.lateral:
            out.append("lateral")
        if s is not None and s.yaw:
            out.append("yaw")
        if self.roller is not None:
            out.append("roller")
        if self.bending is not None:
            out.extend(self.bending.names())
        return tuple(out)


SIDES = np.array([1.0, -1.0])  # s_i: contact 0 on the side of a positive lateral offset


def steady_spin(conicity: float, contact_angle: float | None, r0: float, roller_radius: float):
    """phi_i = s_i sin(delta) (1/r0 + 1/R): the spin of the wheel and the counter-rotating
    roller about the contact normal (tilted by the contact angle delta, default atan gamma).
    [1/m]"""
    delta = np.arctan(conicity) if contact_angle is None else contact_angle
    return SIDES * np.sin(delta) * (1.0 / r0 + 1.0 / roller_radius)


def extra_matrices(ext: Extension) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness of the new DOFs (order of :meth:`Extension.dof_names`):
    diagonal, except the bending coordinates' stiffness, coupled by the contacts' Hertz
    springs. [kg | kg m^2], [N s/m | N m s/rad], [N/m | N m/rad]"""
    m, c, k = [], [], []
    s = ext.suspension
    if s is not None and s.lateral:
        m.append(s.mass)
        c.append(2.0 * s.lateral_damping)
        k.append(2.0 * s.lateral_stiffness)
    if s is not None and s.yaw:
        m.append(s.yaw_inertia)
        c.append(2.0 * s.longitudinal_damping * s.half_spacing**2)
        k.append(2.0 * s.longitudinal_stiffness * s.half_spacing**2)
    if ext.roller is not None:
        m.append(ext.roller.inertia)
        c.append(ext.roller.drive_damping)
        k.append(ext.roller.drive_stiffness)
    out = [np.diag(np.array(a, dtype=float)) for a in (m, c, k)]
    if ext.bending is not None and ext.bending.names():
        from scipy.linalg import block_diag

        out = [block_diag(a, b) for a, b in zip(out, ext.bending.blocks(), strict=True)]
        bend = ext.bending
        if s is not None and bend.lateral_names:
            # the axle boxes' longitudinal springs on the fore-aft deflection (and the yaw):
            # energy k_x sum_b u_b^2 / 2 with u_b = s_b d_b psi + u_box,b . eta
            names = ext.dof_names()
            first = names.index(bend.lateral_names[0])
            g = np.zeros((2, len(names)))
            g[:, first : first + len(bend.lateral_names)] = bend.u_box
            if s.yaw:
                g[:, names.index("yaw")] = SIDES * s.half_spacing
            extra = g.T @ g
            if s.yaw:  # the yaw's own 2 k_x d_b^2 is already on the diagonal
                j = names.index("yaw")
                extra[j, j] = 0.0
            out[1] = out[1] + s.longitudinal_damping * extra
            out[2] = out[2] + s.longitudinal_stiffness * extra
        if s is not None and bend.vertical and (s.vertical_stiffness or s.vertical_damping):
            # the axle boxes' vertical springs and dampers on the vertical coordinates
            names = ext.dof_names()
            first = names.index(bend.vertical_names[0])
            g = np.zeros((2, len(names)))
            g[:, first : first + len(bend.vertical_names)] = bend.w_box
            out[1] = out[1] + s.vertical_damping * (g.T @ g)
            out[2] = out[2] + s.vertical_stiffness * (g.T @ g)
    return out[0], out[1], out[2]


@dataclass(frozen=True)
class CreepMaps:
    """Linearised kinematics and force map of the contacts (module docstring).

    ``nu_x = gx_d @ x + gx_v @ x'``, ``nu_y = gy_d @ x + gy_v @ x'`` (deviations, per contact);
    generalised force ``qx @ F_x + qy @ F_y`` (deviations) plus ``lever_stiffness @ x`` (the
    steady F_x on the lever r0 + s gamma y).
    """

    gx_d: np.ndarray  # (n_c, n)
    gx_v: np.ndarray
    gy_d: np.ndarray
    gy_v: np.ndarray
    qx: np.ndarray  # (n, n_c)
    qy: np.ndarray
    lever_stiffness: np.ndarray  # (n, n), added to K on the left-hand side
    load_map: np.ndarray | None = None  # (n_c, n): dN_i = load_map @ x (vertical bending)
    shaker_vector: np.ndarray | None = None  # (n,): generalised force per N of shaker


def creep_maps(rig, point) -> CreepMaps:
    """The maps of ``rig`` (a :class:`~dvatool.simulate.model.RigModel`) at ``point``."""
    ext: Extension = rig.extension if rig.extension is not None else Extension()
    n, nc = rig.n_dof, len(rig.contacts)
    r, v = rig.radii, rig.speed
    b = rig.contact_map
    gx_d = np.zeros((nc, n))
    gx_v = (r / v)[:, None] * b
    gy_d = np.zeros((nc, n))
    gy_v = np.zeros((nc, n))
    qx = b.T * (-r)[None, :]
    qy = np.zeros((n, nc))
    lever = np.zeros((n, n))
    names = rig.dof_names
    sides = SIDES[:nc]
    lever_spin = np.zeros(nc)
    if ext.spin is not None and ext.spin_coupling is not None:
        lever_spin = np.asarray(ext.spin_coupling.lever_at(rig.loads), dtype=float)
    if "lateral" in names:
        j = names.index("lateral")
        gx_d[:, j] = sides * ext.conicity * point.reference_speed / v
        gy_v[:, j] = -1.0 / v
        qy[j, :] = 1.0
        # torque -(r_i + s_i gamma y) F_x,i: the steady force on the changed lever
        lever[:, j] = -(b.T @ (-sides * ext.conicity * point.force))
    if "yaw" in names:
        j = names.index("yaw")
        gx_v[:, j] = sides * ext.half_gauge / v
        gy_d[:, j] = 1.0
        gy_v[:, j] = -lever_spin / v
        qx[j, :] = -sides * ext.half_gauge
    if "roller" in names:
        j = names.index("roller")
        gx_v[:, j] = -ext.roller.radius / v
        qx[j, :] = ext.roller.radius
    load_map = shaker = None
    bend = ext.bending
    if bend is not None and bend.names():
        n_v = len(bend.vertical_names)
        first = names.index(bend.names()[0])
        vert = slice(first, first + n_v)
        lat = slice(first + n_v, first + n_v + len(bend.lateral_names))
        # vertical plane: dN = -k_N w; the contact moves sideways by r theta_x (nu_y -= ...'/V)
        if n_v:
            load_map = np.zeros((nc, n))
            load_map[:, vert] = -bend.normal_stiffness[:, None] * bend.w
            shaker = np.zeros(n)
            shaker[vert] = -bend.w_box[bend.shaker]  # the shaker pushes its axle box down
            side = r[:, None] * bend.theta_x
            gy_v[:, vert] = -side / v
            qy[vert, :] = side.T
        # lateral plane: fore-aft deflection u (as the yaw's s_i b0 psi), wheel yaw theta_z
        # (as psi: lateral creepage, and spin -theta_z'/V)
        gx_v[:, lat] = bend.u / v
        qx[lat, :] = -bend.u.T
        gy_d[:, lat] = bend.theta_z
        gy_v[:, lat] = -lever_spin[:, None] * bend.theta_z / v
    return CreepMaps(gx_d, gx_v, gy_d, gy_v, qx, qy, lever, load_map, shaker)


def linear_matrices(rig, point, maps: CreepMaps | None = None):
    """Damping and stiffness of the deviations with the creep linearised at ``point``:
    ``M x'' + C_eff x' + K_eff x = f_N dN`` (Jacobian entries of ``point``, with
    dF_x/dnu_x = ``point.beta``). Returns (C_eff, K_eff, f_N) with f_N (n, n_c) the generalised
    force per newton of load change at each contact. [N s/m ...], [N/m ...], [m ...]"""
    maps = creep_maps(rig, point) if maps is None else maps
    nc = len(rig.contacts)
    jac = point.creep_jacobian
    jxx = np.asarray(point.beta, dtype=float)
    jxy = np.zeros(nc) if jac is None else jac[:, 0, 1]
    jyx = np.zeros(nc) if jac is None else jac[:, 1, 0]
    jyy = np.zeros(nc) if jac is None else jac[:, 1, 1]
    ax = np.asarray(point.alpha, dtype=float)
    ay = np.zeros(nc) if point.lateral_alpha is None else point.lateral_alpha
    fx_v = jxx[:, None] * maps.gx_v + jxy[:, None] * maps.gy_v
    fx_d = jxx[:, None] * maps.gx_d + jxy[:, None] * maps.gy_d
    fy_v = jyx[:, None] * maps.gx_v + jyy[:, None] * maps.gy_v
    fy_d = jyx[:, None] * maps.gx_d + jyy[:, None] * maps.gy_d
    c_eff = rig.damping - maps.qx @ fx_v - maps.qy @ fy_v
    k_eff = rig.stiffness - maps.qx @ fx_d - maps.qy @ fy_d + maps.lever_stiffness
    f_n = maps.qx * ax[None, :] + maps.qy * ay[None, :]
    if maps.load_map is not None:  # the creep forces' load slopes on the bending's dN
        k_eff = k_eff - f_n @ maps.load_map
    return c_eff, k_eff, f_n


def bending_modal_list(
    stations,
    shafts,
    contacts: tuple[str, str],
    axle_boxes: tuple[str, str],
    shaker: int,
    *,
    count: int = 2,
    damping_ratio: float = 0.0,
) -> dict:
    """``[rig.bending]``'s modal data from a shaft line
    (:func:`dvatool.model.bending.bending_modes`): the first ``count`` free-free bending modes
    of each plane with their shapes at the ``contacts`` (contact 0 on the side y > 0) and at
    the ``axle_boxes`` (one per contact's side; the shaker on contact ``shaker``'s), the
    wheelset's mass and its roll inertia about the longitudinal axis through the contacts'
    midpoint, and the shaker's lateral arm. The rotations are ``dw/dy`` with y from
    that midpoint towards contact 0 (bending.py's ``dw/ds`` times the sign of ds/dy).
    [kg, kg m^2, m; Hz, kg, -, 1/m]"""
    from dvatool.model.bending import assemble_bending_line, bending_modes

    modes = bending_modes(stations, shafts, count=count)
    pos = dict(zip(modes.stations, modes.positions_m, strict=True))
    centre = 0.5 * (pos[contacts[0]] + pos[contacts[1]])
    sigma = 1.0 if pos[contacts[0]] > centre else -1.0
    line = assemble_bending_line(stations, shafts)
    roll = np.zeros(line.mass.shape[0])
    roll[0::2] = sigma * (line.x - centre)
    roll[1::2] = sigma
    idx = {n: i for i, n in enumerate(modes.stations)}
    out = []
    for k in range(modes.n_modes):
        entry = {
            "plane": modes.planes[k],
            "frequency": float(modes.frequencies_hz[k]),
            "damping_ratio": float(damping_ratio),
            "modal_mass": float(modes.modal_masses[k]),
            "shape": {c: float(modes.shapes[idx[c], k]) for c in contacts},
            "rotation": {c: float(sigma * modes.rotations[idx[c], k]) for c in contacts},
            "axle_box_shape": {
                c: float(modes.shapes[idx[b], k]) for c, b in zip(contacts, axle_boxes, strict=True)
            },
        }
        out.append(entry)
    return {
        "wheelset_mass": float(line.total_mass),
        "roll_inertia": float(roll @ line.mass @ roll),
        "shaker_arm": float(abs(pos[axle_boxes[shaker]] - centre)),
        "modes": out,
    }
