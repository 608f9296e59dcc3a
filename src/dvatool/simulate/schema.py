"""The ``[rig]`` section: a roller-rig simulation of the wheelset, and its cross-key rules.

Two wheels on rollers at a speed and load, a shaker force at one contact (a sweep, a dwell or a
recorded series) and the solver's step and output rate (docs/input-format.md "Roller-rig
simulation").
"""

from typing import TYPE_CHECKING, Annotated, Literal

from dvatool.io.fields import Boolean, Fraction, NonNegative, Number, Positive, Section, Text
from dvatool.io.problems import Problem, did_you_mean, show_value
from dvatool.units import (
    CM,
    FORCE,
    FREQUENCY,
    INERTIA,
    KMH,
    KN,
    LENGTH,
    LINEAR_DAMPING,
    LINEAR_STIFFNESS,
    MASS,
    MM,
    MODULUS,
    NOT_REVIEWED,
    RATIO,
    SHAPE,
    SPEED,
    TIME,
    TORSIONAL_DAMPING,
    TORSIONAL_STIFFNESS,
    Dimension,
    Quantity,
)

if TYPE_CHECKING:
    from dvatool.config import Config


RigExcitationKind = Literal["sweep", "dwell", "series"]


_EXCITATION_FREQUENCY = Quantity(FREQUENCY, unchecked=NOT_REVIEWED)
_SOLVER = "rig_problems checks it against the excitation frequency"
_LENGTH = Quantity(LENGTH, unchecked=NOT_REVIEWED)
_FORCE = Quantity(FORCE, unchecked=NOT_REVIEWED)
_WHEEL_LOAD = Quantity(FORCE, plausible=(500.0, 250e3), what="a wheel load", slips=(KN,))


class RigExcitationSpec(Section):
    kind: RigExcitationKind = "sweep"
    amplitude: Annotated[  # shaker force amplitude (sweep, dwell)
        NonNegative,
        Quantity(FORCE, unchecked="rig_problems checks it against the static wheel load"),
    ] = 40.0
    start_frequency_hz: Annotated[Positive, _EXCITATION_FREQUENCY] = 170.0  # sweep
    stop_frequency_hz: Annotated[Positive, _EXCITATION_FREQUENCY] = 250.0  # sweep
    spacing: Literal["linear", "log"] = "linear"  # sweep law
    frequency_hz: Annotated[Positive | None, _EXCITATION_FREQUENCY] = None  # dwell
    duration: Annotated[  # sweep: 20, dwell: 1; series: the file's length
        Positive | None, Quantity(TIME, unchecked=NOT_REVIEWED)
    ] = None
    file: Text | None = None  # CSV time_s,force_n (series), relative to the config file


class RigSolverSpec(Section):
    time_step: Annotated[  # exponential-integrator step
        Positive, Quantity(TIME, unchecked=_SOLVER)
    ] = 5.0e-5
    output_rate_hz: Annotated[  # rate of the stored time histories
        Positive, Quantity(FREQUENCY, unchecked=_SOLVER)
    ] = 5000.0


def _assumed(dimension) -> Quantity:
    """The quantity of a multibody input: an assumption of the rig's data (docs/simulate.md),
    no plausible range of its own yet."""
    return Quantity(dimension, unchecked=NOT_REVIEWED)


class RigSuspensionSpec(Section):
    """``[rig.suspension]``: the wheelset's lateral and yaw DOFs on its primary suspension,
    two axle boxes linked to the inertial frame (seed §5.3; docs/simulate.md)."""

    wheelset_mass: Annotated[Positive, _assumed(MASS)]  # kg, m (lateral DOF)
    yaw_inertia: Annotated[Positive, _assumed(INERTIA)]  # kg m^2, I_z (yaw DOF)
    axle_box_half_spacing: Annotated[Positive, _assumed(LENGTH)]  # m, d_b of the axle boxes
    longitudinal_stiffness: Annotated[  # N/m per axle box (yaw stiffness 2 k_x d_b^2)
        Positive, _assumed(LINEAR_STIFFNESS)
    ]
    longitudinal_damping: Annotated[NonNegative, _assumed(LINEAR_DAMPING)] = 0.0  # per box
    lateral_stiffness: Annotated[Positive, _assumed(LINEAR_STIFFNESS)]  # N/m per axle box
    lateral_damping: Annotated[NonNegative, _assumed(LINEAR_DAMPING)] = 0.0  # per axle box
    lateral: Boolean = True  # the lateral DOF on
    yaw: Boolean = True  # the yaw DOF on
    # N/m and N s/m per axle box: the primary suspension's vertical springs and dampers, on
    # [rig.bending]'s vertical coordinates (unused without vertical bending modes)
    vertical_stiffness: Annotated[NonNegative, _assumed(LINEAR_STIFFNESS)] = 0.0
    vertical_damping: Annotated[NonNegative, _assumed(LINEAR_DAMPING)] = 0.0


class RigRollerSpec(Section):
    """``[rig.roller]``: the roller's rotation on its drive's compliance (motor at constant
    speed); without it the roller turns at exactly V / R."""

    inertia: Annotated[Positive, _assumed(INERTIA)]  # kg m^2, J_R
    radius: Annotated[Positive, _assumed(LENGTH)]  # m, R
    drive_stiffness: Annotated[  # N m/rad, k_d (belt and motor, at the roller)
        Positive, _assumed(TORSIONAL_STIFFNESS)
    ]
    drive_damping: Annotated[NonNegative, _assumed(TORSIONAL_DAMPING)] = 0.0  # N m s/rad


class RigSpinSpec(Section):
    """``[rig.spin]``: spin creepage from the contact angle, with Kalker's C22, C23 and the
    Hertz semi-axes of the wheel-roller contact (needs ``[creep] combined = true``)."""

    roller_radius: Annotated[Positive, _assumed(LENGTH)]  # m, R (longitudinal curvature, spin)
    roller_crown_radius: Annotated[Positive, _assumed(LENGTH)]  # m, the roller's profile
    wheel_profile_radius: Annotated[  # m, transverse tread radius (None: conical)
        Positive | None, _assumed(LENGTH)
    ] = None
    contact_angle: Annotated[  # rad, delta (default atan(conicity))
        NonNegative | None, Quantity(RATIO, unchecked="rig_problems: must be < 1 rad")
    ] = None
    shear_modulus: Annotated[Positive, _assumed(MODULUS)] = 8.1e10  # Pa, G of steel
    poisson_ratio: Annotated[  # -, within Kalker's table (0 ... 0.5)
        Fraction, Quantity(RATIO, unchecked="rig_problems: Kalker's table, 0 ... 0.5")
    ] = 0.25


# a bending mode's deflection per unit modal coordinate is dimensionless (its modal mass then
# scales as a mass), its rotation per unit coordinate is per metre
_MODE_SHAPE = Quantity(SHAPE, unchecked="a mode-shape amplitude: its normalisation is free")
_MODE_ROTATION = Quantity(
    Dimension("mode-shape rotation", "1/m", length=-1),
    unchecked="a mode-shape slope: its normalisation is free",
)


class RigBendingModeSpec(Section):
    """One ``[[rig.bending.modes]]`` entry: a free-free bending mode of the wheelset, its shape
    at the contacts in the rig's frame (docs/simulate.md "Bending modes at the contacts")."""

    plane: Literal["vertical", "lateral"]  # vertical: deflects z; lateral: deflects x (fore-aft)
    frequency: Annotated[Positive, _assumed(FREQUENCY)]  # Hz, free-free natural frequency
    damping_ratio: Annotated[  # -, modal damping
        Fraction, Quantity(RATIO, unchecked=NOT_REVIEWED)
    ] = 0.0
    modal_mass: Annotated[Positive, _assumed(MASS)]  # kg, for the shapes below
    # per contact station: vertical plane, the upward deflection w_z; lateral plane, the
    # fore-aft deflection u (in the sense the wheelset's yaw moves contact 0) [-]
    shape: Annotated[dict[str, Number], _MODE_SHAPE]
    # per contact station: vertical plane, the wheel's roll dw_z/dy about the longitudinal
    # axis (y towards contact 0); lateral plane, its rotation about the vertical axis in the
    # sense of the wheelset's yaw [1/m]
    rotation: Annotated[dict[str, Number], _MODE_ROTATION] = {}
    # per contact station: the deflection (as ``shape``) at the axle box on that side: the
    # shaker's point (vertical) or where [rig.suspension]'s longitudinal springs act
    # (lateral); default: ``shape`` (the box above its contact) [-]
    axle_box_shape: Annotated[dict[str, Number], _MODE_SHAPE] = {}


class RigBendingSpec(Section):
    """``[rig.bending]``: the wheelset's bending modes at the contacts (vertical: on the
    linearised Hertz normal stiffness of each contact, the shaker at its axle box; lateral:
    fore-aft deflection and wheel yaw), with the wheelset's rigid bounce and roll on the
    contacts when a vertical mode is given (docs/simulate.md)."""

    modes: list[RigBendingModeSpec]
    wheelset_mass: Annotated[Positive | None, _assumed(MASS)] = None  # kg, bounce (vertical)
    roll_inertia: Annotated[Positive | None, _assumed(INERTIA)] = None  # kg m^2, roll
    shaker_arm: Annotated[  # m, lateral distance of the shaker's axle box from the centre
        Positive | None, _assumed(LENGTH)
    ] = None  # default: half_gauge (the shaker above its contact)
    roller_radius: Annotated[Positive | None, _assumed(LENGTH)] = None  # m, Hertz (or spin's)
    roller_crown_radius: Annotated[Positive | None, _assumed(LENGTH)] = None  # m (or spin's)
    wheel_profile_radius: Annotated[Positive | None, _assumed(LENGTH)] = None  # m (or spin's)
    youngs_modulus: Annotated[Positive, _assumed(MODULUS)] = 2.1e11  # Pa, steel (Hertz)
    poisson_ratio: Annotated[  # -, steel (Hertz)
        Fraction, Quantity(RATIO, unchecked="rig_problems: must be < 0.5")
    ] = 0.3


class RigSpec(Section):
    speed: Annotated[  # roller surface speed V
        Positive, Quantity(SPEED, plausible=(0.1, 100.0), what="a rig speed", slips=(KMH,))
    ]
    wheel_load: Annotated[Positive, _WHEEL_LOAD]  # static normal load on each wheel
    wheel_loads: Annotated[  # per contact (overrides)
        tuple[Positive, Positive] | None, _WHEEL_LOAD
    ] = None
    contact_stations: tuple[Text, Text] | None = None  # default: the first two "wheel*"
    shaker_station: Text | None = None  # default: the second contact
    measurement_station: Text | None = None  # default: the contact without the shaker
    conicity: Annotated[  # equivalent conicity gamma
        NonNegative, Quantity(RATIO, unchecked=NOT_REVIEWED)
    ] = 0.0
    lateral_offset: Annotated[Number | None, _LENGTH] = None  # y
    lateral_force: Annotated[Number | None, _FORCE] = None  # with lateral_stiffness: y = F / k
    lateral_stiffness: Annotated[
        Positive | None, Quantity(LINEAR_STIFFNESS, unchecked=NOT_REVIEWED)
    ] = None
    rolling_radii: Annotated[  # given directly
        tuple[Positive, Positive] | None,
        Quantity(LENGTH, plausible=(0.04, 0.7), what="a rolling radius", slips=(MM, CM)),
    ] = None
    creep_coefficient: Annotated[Positive, _FORCE]  # Kalker C = G a b C11 at wheel_load
    lateral_creep_coefficient: Annotated[  # G a b C22 (default C x 3.67/4.12)
        Positive | None, _FORCE
    ] = None
    lateral_force_height: Annotated[  # h of the lateral force above contact
        NonNegative | None, _LENGTH
    ] = None
    half_gauge: Annotated[  # b0: half the lateral distance between contacts
        Positive | None, _LENGTH
    ] = None
    relaxation_length: Annotated[NonNegative, _LENGTH] = 0.0  # 0: quasi-static creep
    excitation: RigExcitationSpec = RigExcitationSpec()
    solver: RigSolverSpec = RigSolverSpec()
    suspension: RigSuspensionSpec | None = None  # lateral and yaw DOFs
    roller: RigRollerSpec | None = None  # roller inertia and drive compliance
    spin: RigSpinSpec | None = None  # spin creepage
    bending: RigBendingSpec | None = None  # the wheelset's bending modes at the contacts


def rig_problems(config: "Config", stations: list[str]) -> list[Problem]:
    """Cross-key rules of ``[rig]``: contact stations, lateral position, excitation, solver."""
    rig = config.rig
    if rig is None:
        return []
    out: list[Problem] = []
    wheels = [s for s in stations if s.lower().startswith("wheel")]
    contacts = list(rig.contact_stations) if rig.contact_stations else wheels[:2]
    if rig.contact_stations is None and len(contacts) < 2:
        out.append(
            Problem(
                "rig.contact_stations",
                "missing: the wheelset has fewer than two stations named wheel*; give the two "
                "contact stations",
            )
        )
    for i, name in enumerate(rig.contact_stations or ()):
        if name not in stations:
            out.append(
                Problem(
                    f"rig.contact_stations[{i}]",
                    f'unknown station "{name}"{did_you_mean(name, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
    if len(set(contacts)) < len(contacts):
        out.append(Problem("rig.contact_stations", "the two contacts must be different stations"))
    for key in ("shaker_station", "measurement_station"):
        name = getattr(rig, key)
        if name is not None and name not in contacts:
            out.append(
                Problem(
                    f"rig.{key}",
                    f'"{name}" is not a contact station{did_you_mean(name, contacts)}; '
                    f"contacts are {', '.join(contacts)}",
                )
            )
    given = [
        k
        for k, on in (
            ("lateral_offset", rig.lateral_offset is not None),
            ("lateral_force", rig.lateral_force is not None),
            ("rolling_radii", rig.rolling_radii is not None),
        )
        if on
    ]
    if len(given) > 1:
        out.append(
            Problem(
                f"rig.{given[1]}",
                f"give only one of lateral_offset, lateral_force (with lateral_stiffness) or "
                f"rolling_radii (also got {given[0]})",
            )
        )
    if rig.lateral_force is not None and rig.lateral_stiffness is None:
        out.append(Problem("rig.lateral_stiffness", "missing: lateral_force needs it (y = F / k)"))
    if rig.lateral_stiffness is not None and rig.lateral_force is None:
        out.append(Problem("rig.lateral_stiffness", "only used with lateral_force"))
    y = rig.lateral_offset
    if y is None and rig.lateral_force is not None and rig.lateral_stiffness:
        y = rig.lateral_force / rig.lateral_stiffness
    if y is not None and rig.conicity * abs(y) >= config.wheelset.rolling_radius:
        out.append(
            Problem("rig.conicity", "conicity x lateral offset must be < the rolling radius")
        )
    out.extend(_load_transfer_problems(config))
    out.extend(_multibody_problems(config))
    out.extend(_bending_problems(config, contacts))
    ex = rig.excitation
    if ex.kind == "dwell" and ex.frequency_hz is None:
        out.append(Problem("rig.excitation.frequency_hz", 'missing: kind "dwell" needs it'))
    if ex.kind == "series" and ex.file is None:
        out.append(Problem("rig.excitation.file", 'missing: kind "series" needs a CSV file'))
    if ex.kind != "series" and ex.file is not None:
        out.append(Problem("rig.excitation.file", 'only used with kind = "series"'))
    transfer = load_transfer(rig)
    loads = rig.wheel_loads or (rig.wheel_load, rig.wheel_load)
    loads = (loads[0] + transfer, loads[1] - transfer)
    if ex.kind != "series" and 0.0 < min(loads) <= ex.amplitude:
        out.append(
            Problem(
                "rig.excitation.amplitude",
                f"must be < the static wheel load {show_value(min(loads))} N (the wheel would "
                f"lift) (got {show_value(ex.amplitude)})",
            )
        )
    solver = rig.solver
    top = max(ex.start_frequency_hz, ex.stop_frequency_hz, ex.frequency_hz or 0.0)
    if ex.kind != "series" and solver.time_step * top > 0.05:
        out.append(
            Problem(
                "rig.solver.time_step",
                f"too long for {show_value(top)} Hz excitation: needs <= {0.05 / top:.3g} s "
                f"(20 steps per period) (got {show_value(solver.time_step)})",
            )
        )
    if solver.output_rate_hz * solver.time_step > 1.0 + 1e-9:
        out.append(
            Problem(
                "rig.solver.output_rate_hz",
                f"must be <= 1 / time_step = {1.0 / solver.time_step:.6g} Hz "
                f"(got {show_value(solver.output_rate_hz)})",
            )
        )
    return out


def load_transfer(rig: RigSpec) -> float:
    """Roll-moment load transfer ``dN = F_y h / (2 b0)`` (0 without both h and b0). [N]

    The lateral force F_y at height h above the contacts tips the wheelset towards the side it
    points to: the first contact (``contact_stations[0]``, on the side of a positive lateral
    force and offset, the larger rolling radius) gains dN, the second loses it
    (docs/simulate.md "Load transfer").
    """
    if rig.lateral_force is None or rig.lateral_force_height is None or rig.half_gauge is None:
        return 0.0
    return rig.lateral_force * rig.lateral_force_height / (2.0 * rig.half_gauge)


def _load_transfer_problems(config: "Config") -> list[Problem]:
    rig = config.rig
    assert rig is not None
    out: list[Problem] = []
    given = (rig.lateral_force_height is not None, rig.half_gauge is not None)
    if given[0] != given[1]:
        missing = "half_gauge" if given[0] else "lateral_force_height"
        out.append(
            Problem(
                f"rig.{missing}",
                "missing: the load transfer needs both lateral_force_height and half_gauge",
            )
        )
    if all(given) and rig.lateral_force is None:
        out.append(
            Problem(
                "rig.lateral_force_height",
                "only used with lateral_force (the load transfer is F_y h / (2 b0))",
            )
        )
    if rig.lateral_creep_coefficient is not None and not (config.creep and config.creep.combined):
        out.append(
            Problem("rig.lateral_creep_coefficient", "only used with [creep] combined = true")
        )
    dn = load_transfer(rig)
    loads = rig.wheel_loads or (rig.wheel_load, rig.wheel_load)
    if dn and abs(dn) >= (loads[1] if dn > 0 else loads[0]):
        out.append(
            Problem(
                "rig.lateral_force_height",
                f"the load transfer F_y h / (2 b0) = {show_value(abs(dn))} N lifts a wheel "
                f"(static loads {show_value(loads[0])}, {show_value(loads[1])} N)",
            )
        )
    return out


def _multibody_problems(config: "Config") -> list[Problem]:
    """Rules of ``[rig.suspension]``, ``[rig.roller]`` and ``[rig.spin]``."""
    rig = config.rig
    assert rig is not None
    out: list[Problem] = []
    combined = bool(config.creep and config.creep.combined)
    sus = rig.suspension
    if sus is not None:
        if sus.yaw and rig.half_gauge is None:
            out.append(
                Problem("rig.half_gauge", "missing: the yaw DOF needs it (the contacts' lever)")
            )
        if sus.lateral and not combined:
            out.append(
                Problem(
                    "rig.suspension.lateral",
                    "the lateral DOF needs [creep] combined = true (lateral creep forces); "
                    "set lateral = false or turn combined creep on",
                )
            )
    if rig.spin is not None:
        if not combined:
            out.append(Problem("rig.spin", "needs [creep] combined = true"))
        if rig.spin.poisson_ratio > 0.5:
            out.append(
                Problem(
                    "rig.spin.poisson_ratio",
                    f"must be <= 0.5 (Kalker's table) (got {show_value(rig.spin.poisson_ratio)})",
                )
            )
        if rig.spin.contact_angle is not None and rig.spin.contact_angle >= 1.0:
            out.append(
                Problem(
                    "rig.spin.contact_angle",
                    f"must be < 1 rad (got {show_value(rig.spin.contact_angle)}; in radians?)",
                )
            )
    extended = any(x is not None for x in (sus, rig.roller, rig.spin, rig.bending))
    if extended and rig.relaxation_length > 0.0:
        out.append(
            Problem(
                "rig.relaxation_length",
                "must be 0 with [rig.suspension], [rig.roller], [rig.spin] or [rig.bending] "
                f"(quasi-static creep) (got {show_value(rig.relaxation_length)})",
            )
        )
    return out


def _bending_problems(config: "Config", contacts: list[str]) -> list[Problem]:
    """Rules of ``[rig.bending]``: shapes at the contact stations, the vertical modes' rigid
    bounce and roll, the Hertz contact's geometry."""
    rig = config.rig
    assert rig is not None
    bend = rig.bending
    if bend is None:
        return []
    out: list[Problem] = []
    vertical = [m for m in bend.modes if m.plane == "vertical"]
    if not bend.modes:
        out.append(Problem("rig.bending.modes", "missing: give at least one mode"))
    for i, m in enumerate(bend.modes):
        for key in ("shape", "rotation", "axle_box_shape"):
            for name in getattr(m, key):
                if name not in contacts:
                    out.append(
                        Problem(
                            f"rig.bending.modes[{i}].{key}.{name}",
                            f"not a contact station{did_you_mean(name, contacts)}; contacts "
                            f"are {', '.join(contacts)}",
                        )
                    )
        if not m.shape and not m.rotation:
            out.append(
                Problem(
                    f"rig.bending.modes[{i}].shape", "missing: the mode's shape at the contacts"
                )
            )
    if vertical:
        for key in ("wheelset_mass", "roll_inertia"):
            if getattr(bend, key) is None:
                out.append(
                    Problem(
                        f"rig.bending.{key}",
                        "missing: vertical modes need the wheelset's rigid bounce and roll on "
                        "the contacts",
                    )
                )
        if rig.half_gauge is None:
            out.append(Problem("rig.half_gauge", "missing: vertical bending modes need it"))
        spin = rig.spin
        for key in ("roller_radius", "roller_crown_radius"):
            if getattr(bend, key) is None and (spin is None or getattr(spin, key) is None):
                out.append(
                    Problem(
                        f"rig.bending.{key}",
                        "missing: the Hertz normal stiffness of the contacts needs it (or "
                        "[rig.spin]'s)",
                    )
                )
        if bend.poisson_ratio >= 0.5:
            out.append(
                Problem(
                    "rig.bending.poisson_ratio",
                    f"must be < 0.5 (got {show_value(bend.poisson_ratio)})",
                )
            )
    if any(m.plane == "lateral" for m in bend.modes) or vertical:
        if not (config.creep and config.creep.combined):
            out.append(
                Problem(
                    "rig.bending",
                    "needs [creep] combined = true (the modes move the contacts sideways and "
                    "yaw the wheels: lateral creep forces)",
                )
            )
    return out
