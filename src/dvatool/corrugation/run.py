"""From a validated config to the growth model and its results (``dvatool corrugation``).

Wires :class:`~dvatool.config.Config` sections ``[operation] [contact] [creep] [vehicle]
[track] [wear]`` and the wheelset (through :func:`dvatool.design.run.run_design`) to the physics of
:mod:`~dvatool.corrugation.track`, :mod:`~dvatool.wheelrail.contact`,
:mod:`~dvatool.wheelrail.creep` and :mod:`~dvatool.corrugation.growth`. Model-dependent
input problems become :class:`~dvatool.config.ConfigError` problems.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.corrugation.growth import (
    ROLL_SLIP_MARGIN,
    OperatingPoint,
    growth_coefficient,
    months_between_grindings,
    roll_slip_flags,
)
from dvatool.corrugation.schema import REQUIRED_SECTIONS
from dvatool.corrugation.track import (
    Rail,
    Support,
    rail_longitudinal_receptance,
    rail_section,
    rail_vertical_receptance,
    wheel_vertical_receptance,
)
from dvatool.io.problems import ConfigError, Problem
from dvatool.model.wheelset import TWO_PI
from dvatool.wheelrail.contact import HertzContact, hertz_contact
from dvatool.wheelrail.creep import (
    CreepForce,
    CreepLaw,
    creep_coefficient,
    creep_law_from_spec,
    kalker_c11,
)

if TYPE_CHECKING:
    from dvatool.config import Config

DEFAULT_FREQUENCY = (10.0, 300.0, 2901)  # Hz: LO, HI, N (0.1 Hz steps)


def corrugation_problems(config: Config) -> list[Problem]:
    """Cross-key rules of the corrugation sections (all collected)."""
    out: list[Problem] = []
    for name in REQUIRED_SECTIONS:
        if getattr(config, name) is None:
            out.append(Problem(name, f"missing section [{name}] (needed by dvatool corrugation)"))
    contact = config.contact
    if contact is not None:
        if not 0.0 <= contact.poisson_ratio < 0.5:
            out.append(
                Problem(
                    "contact.poisson_ratio",
                    f"must be in [0, 0.5) (got {contact.poisson_ratio!r})",
                )
            )
        direct = [contact.stiffness, contact.half_width, contact.rolling_semi_axis]
        if any(v is not None for v in direct) and any(v is None for v in direct):
            missing = [
                k
                for k, v in zip(
                    ("stiffness", "half_width", "rolling_semi_axis"), direct, strict=True
                )
                if v is None
            ]
            out.append(
                Problem(
                    "contact",
                    "a contact given directly needs stiffness, half_width and rolling_semi_axis "
                    f"(missing {', '.join(missing)})",
                )
            )
        if all(v is None for v in direct) and contact.rail_crown_radius is None:
            out.append(Problem("contact.rail_crown_radius", "missing (Hertz needs it)"))
    out += vehicle_problems(config)
    track = config.track
    waves = track is not None and (track.model == "discrete" or track.beam == "timoshenko")
    if waves and track.pad_loss_factor == 0.0 and track.ballast_loss_factor == 0.0:
        out.append(
            Problem(
                "track.pad_loss_factor",
                f"the {track.model} {track.beam} track model needs some support damping "
                "(pad or ballast loss factor > 0) to tell decaying from growing waves (got 0)",
            )
        )
    if track is not None and track.rail is None:
        need = ["rail_mass", "bending_stiffness", "axial_stiffness"]
        if track.beam == "timoshenko":
            need += ["shear_stiffness", "rotary_inertia"]
        for key in need:
            if getattr(track, key) is None:
                out.append(Problem(f"track.{key}", "missing (no named rail given)"))
    return out


def vehicle_problems(config: Config) -> list[Problem]:
    """``[vehicle]``: the rigid wheelset needs ``unsprung_mass``; the flexible one a bending
    model of the shaft line and known ``primary_stations``."""
    from dvatool.model.schema import bending_problems

    vehicle = config.vehicle
    if vehicle is None:
        return []
    if vehicle.wheelset == "rigid":
        if vehicle.unsprung_mass is None:
            return [
                Problem(
                    "vehicle.unsprung_mass",
                    'missing (the rigid wheelset needs it; or wheelset = "flexible" with a '
                    "bending model, docs/bending.md)",
                )
            ]
        return []
    out = bending_problems(config.wheelset, needed_by='vehicle.wheelset = "flexible"')
    if config.wheelset.stations is None:
        return out
    names = [s.name for s in config.wheelset.stations]
    for i, name in enumerate(vehicle.primary_stations or []):
        if name not in names:
            out.append(
                Problem(
                    f"vehicle.primary_stations[{i}]",
                    f'unknown station "{name}"; stations are {", ".join(names)}',
                )
            )
    return out


def primary_stations_of(config: Config) -> list[str]:
    """Where the flexible wheelset's primary suspension acts: ``vehicle.primary_stations`` or
    the two end stations of the shaft line (the axle boxes)."""
    from dvatool.model.schema import axle_positions

    vehicle = config.vehicle
    assert vehicle is not None
    if vehicle.primary_stations:
        return list(vehicle.primary_stations)
    positions = axle_positions(config.wheelset) or {}
    ordered = sorted(positions, key=positions.get)
    return [ordered[0], ordered[-1]]


def flexible_wheelset_of(
    config: Config, file: str = "<config>", *, added: dict[str, tuple[float, float]] | None = None
) -> Any:
    """The config's shaft line in vertical bending on its primary suspension
    (:class:`dvatool.model.bending.SuspendedLine`), or None for the rigid wheelset."""
    from dvatool.model.bending import checked_shaft_line_of, suspended_line

    vehicle = config.vehicle
    assert vehicle is not None
    if vehicle.wheelset == "rigid":
        return None
    stations, shafts = checked_shaft_line_of(config.wheelset, file)
    springs = dict.fromkeys(
        primary_stations_of(config), (vehicle.primary_stiffness, vehicle.primary_damping)
    )
    return suspended_line(
        stations,
        shafts,
        suspension=springs,
        damping_ratio=vehicle.bending_damping_ratio,
        added=added,
    )


def rail_of(config: Config) -> Rail:
    t = config.track
    assert t is not None
    timoshenko = t.beam == "timoshenko"
    base = (
        rail_section(t.rail, timoshenko=timoshenko)
        if t.rail is not None
        else Rail(mass=1.0, bending_stiffness=1.0, axial_stiffness=1.0)
    )
    return Rail(
        mass=t.rail_mass or base.mass,
        bending_stiffness=t.bending_stiffness or base.bending_stiffness,
        axial_stiffness=t.axial_stiffness or base.axial_stiffness,
        shear_stiffness=(t.shear_stiffness or base.shear_stiffness) if timoshenko else None,
        rotary_inertia=(t.rotary_inertia if t.rotary_inertia is not None else base.rotary_inertia)
        if timoshenko
        else 0.0,
    )


def support_of(config: Config) -> Support:
    t = config.track
    assert t is not None
    return Support(
        pad_stiffness=t.pad_stiffness,
        pad_loss_factor=t.pad_loss_factor,
        sleeper_mass=t.sleeper_mass,
        ballast_stiffness=t.ballast_stiffness,
        ballast_loss_factor=t.ballast_loss_factor,
        spacing=t.sleeper_spacing,
        longitudinal_pad_stiffness=t.longitudinal_pad_stiffness,
        longitudinal_pad_loss_factor=t.longitudinal_pad_loss_factor,
    )


def contact_of(config: Config) -> HertzContact:
    """Hertz at the static wheel load (or the contact as given)."""
    from dvatool.corrugation.schema import ContactSpec

    c = config.contact or ContactSpec()
    op = config.operation
    assert op is not None
    load = op.wheel_load
    if c.stiffness is not None:
        delta = 1.5 * load / c.stiffness
        return HertzContact(
            normal_force=load,
            semi_axis_rolling=float(c.rolling_semi_axis),
            semi_axis_lateral=float(c.half_width),
            approach=delta,
            stiffness=c.stiffness,
            hertz_constant=delta / load ** (2.0 / 3.0),
            effective_modulus=c.youngs_modulus / (2.0 * (1.0 - c.poisson_ratio**2)),
        )
    return hertz_contact(
        load,
        wheel_radius=config.wheelset.rolling_radius,
        rail_crown_radius=float(c.rail_crown_radius),
        youngs_modulus=c.youngs_modulus,
        poisson_ratio=c.poisson_ratio,
        wheel_profile_radius=c.wheel_profile_radius,
    )


def creep_law_of(config: Config, file: str = "<config>") -> tuple[HertzContact, float, CreepLaw]:
    """Hertz contact at ``operation.wheel_load``, Kalker's C11 and the ``[creep]`` law of a
    config (needs ``[operation]``; ``[contact]`` and ``[creep]`` have defaults).

    Returns (contact, C11, law) with ``law.creep_coefficient = G a b C11`` at the wheel load.
    """
    from dvatool.corrugation.schema import ContactSpec, CreepSpec

    if config.operation is None:
        raise ConfigError(file, [Problem("operation", "missing section [operation]")])
    op = config.operation
    contact_spec = config.contact or ContactSpec()
    creep_spec = config.creep or CreepSpec()
    try:
        contact = contact_of(config)
    except ValueError as exc:
        raise ConfigError(file, [Problem("contact", str(exc))]) from None
    poisson = contact_spec.poisson_ratio
    if creep_spec.c11 is not None:
        c11 = creep_spec.c11
    else:
        try:
            c11 = float(kalker_c11(contact.ellipse_ratio, poisson))
        except ValueError as exc:
            raise ConfigError(
                file, [Problem("contact", f"{exc}; give creep.c11 explicitly")]
            ) from None
    shear = contact_spec.youngs_modulus / (2.0 * (1.0 + poisson))
    c0 = creep_coefficient(shear, contact.semi_axis_rolling, contact.semi_axis_lateral, c11)
    law = creep_law_from_spec(
        creep_spec, creep_coefficient=c0, reference_load=op.wheel_load, speed=op.speed
    )
    return contact, c11, law


@dataclass(frozen=True)
class CorrugationModel:
    """The assembled growth model of one config: wheelset, track, contact, creep, wear."""

    design: object  # dvatool.design.run.DesignResult
    rail: Rail
    support: Support
    track_model: str
    position: float  # fraction of the bay (discrete track)
    contact: HertzContact
    c11: float
    creep_law: CreepLaw
    creep_point: CreepForce
    operating_point: OperatingPoint
    unsprung_mass: float
    primary_stiffness: float
    primary_damping: float
    initial_amplitude: float
    grinding_amplitude: float
    axles_per_day: float
    warnings: list[str] = field(default_factory=list)
    contacts: tuple[str, ...] = ()  # the wheel-rail contacts (the response stations)
    wheel_station: str = ""  # the contact this model evaluates ("": the design's first station)
    flexible: Any = None  # dvatool.model.bending.SuspendedLine, or None: the rigid wheelset
    # absorber rings moving with the axle: {station: (mass [kg], diametral inertia [kg m^2])}
    ring_masses: dict[str, tuple[float, float]] = field(default_factory=dict)
    # the rings' mass added to each contact's unsprung mass (rigid wheelset) [kg]
    added_unsprung: dict[str, float] = field(default_factory=dict)

    def at(self, contact: str) -> CorrugationModel:
        """The same model at another contact (its own receptances)."""
        return replace(self, wheel_station=contact)

    @property
    def station(self) -> str:
        """The station of the contact evaluated."""
        return self.wheel_station or self.design.station  # type: ignore[attr-defined]

    def rail_vertical(self, omega: np.ndarray, *, position: float | None = None) -> np.ndarray:
        """R_zz^rail. [m/N]"""
        return rail_vertical_receptance(
            omega,
            self.rail,
            self.support,
            model=self.track_model,
            position=self.position if position is None else position,
        )

    def wheel_vertical(self, omega: np.ndarray) -> np.ndarray:
        """R_zz^wheel at this contact: the flexible wheelset's, or the unsprung mass's. [m/N]"""
        if self.flexible is not None:
            return self.flexible.receptance(omega, [self.station])[0]
        return wheel_vertical_receptance(
            omega,
            self.unsprung_mass + self.added_unsprung.get(self.station, 0.0),
            primary_stiffness=self.primary_stiffness,
            primary_damping=self.primary_damping,
        )

    def vertical(self, omega: np.ndarray) -> np.ndarray:
        """R_zz = R_zz^wheel + R_zz^rail. [m/N]"""
        return self.wheel_vertical(omega) + self.rail_vertical(omega)

    def rail_longitudinal(self, omega: np.ndarray) -> np.ndarray:
        """R_xx^rail. [m/N]"""
        return rail_longitudinal_receptance(omega, self.rail, self.support)

    def wheel_longitudinal(self, omega: np.ndarray, absorbers: list | None = None) -> np.ndarray:
        """R_xx^wheel = r^2 H_ww with the given absorbers (None: none). [m/N]"""
        from dvatool.design.absorber import rolling_receptance_with

        d = self.design
        return rolling_receptance_with(d.model, omega, self.station, list(absorbers or []))  # type: ignore[attr-defined]

    def growth(
        self,
        omega: np.ndarray,
        absorbers: list | None = None,
        *,
        vertical: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Complex G (Eq. 16) and the roll-slip flags at ``omega`` with ``absorbers``."""
        r_zz = self.vertical(omega) if vertical is None else vertical
        r_xx = self.wheel_longitudinal(omega, absorbers) + self.rail_longitudinal(omega)
        g = growth_coefficient(omega, r_zz, r_xx, self.operating_point)
        return g, roll_slip_flags(omega, r_xx, self.operating_point)

    def months(self, growth_rate: np.ndarray) -> np.ndarray:
        """Months between grindings at a peak growth rate Re G. [month]"""
        return months_between_grindings(
            growth_rate,
            initial_amplitude=self.initial_amplitude,
            grinding_amplitude=self.grinding_amplitude,
            axles_per_day=self.axles_per_day,
        )


def unsprung_shares(
    config: Config, contacts: tuple[str, ...], rings: dict[str, tuple[float, float]]
) -> dict[str, float]:
    """Each contact's share of the rings' mass [kg] for the rigid wheelset: a rigid axle's
    static (lever-rule) split between the two outermost contacts by axial position, the whole
    mass at a single contact, an equal split without positions (modal data)."""
    from dvatool.model.schema import axle_positions

    total = {c: 0.0 for c in contacts}
    if not rings or not contacts:
        return total
    positions = axle_positions(config.wheelset) or {}
    placed = [c for c in contacts if c in positions]
    for station, (mass, _) in rings.items():
        if len(contacts) == 1:
            total[contacts[0]] += mass
        elif len(placed) >= 2 and station in positions:
            a, b = min(placed, key=positions.get), max(placed, key=positions.get)
            xa, xb = positions[a], positions[b]
            share_b = min(max((positions[station] - xa) / (xb - xa), 0.0), 1.0)
            total[a] += mass * (1.0 - share_b)
            total[b] += mass * share_b
        else:
            for c in contacts:
                total[c] += mass / len(contacts)
    return total


def build_corrugation(
    config: Config,
    file: str = "<config>",
    *,
    design: Any = None,
    ring_masses: dict[str, tuple[float, float]] | None = None,
) -> CorrugationModel:
    """Validate the corrugation sections and assemble the model. Raises ConfigError.

    ``design``: the config's ``DesignResult`` when ``dvatool design`` has run already (the
    report); None: designed here. ``ring_masses``: absorber rings moving with the axle,
    ``{station: (mass [kg], diametral inertia [kg m^2])}`` (:func:`ring_masses_of`): they
    enter the flexible wheelset's bending model, or each contact's unsprung mass."""
    from dvatool.design.run import run_design

    problems = corrugation_problems(config)
    if problems:
        raise ConfigError(file, problems)
    if design is None:
        design = run_design(config, file)
    op, track, wear, vehicle = config.operation, config.track, config.wear, config.vehicle
    assert op and track and wear and vehicle
    contact, c11, law = creep_law_of(config, file)
    point = law.evaluate(op.creepage, op.wheel_load)
    operating = OperatingPoint(
        speed=op.speed,
        creepage=op.creepage,
        creep_force=float(point.force),
        alpha=float(point.alpha),
        beta=float(point.beta),
        contact_stiffness=contact.stiffness,
        half_width=contact.semi_axis_lateral,
        wear_coefficient=wear.coefficient,
        rail_density=wear.rail_density,
    )
    warnings = list(design.warnings)
    if wear.initial_amplitude >= wear.grinding_amplitude:
        raise ConfigError(
            file,
            [
                Problem(
                    "wear.initial_amplitude",
                    f"must be < grinding_amplitude {wear.grinding_amplitude!r} "
                    f"(got {wear.initial_amplitude!r})",
                )
            ],
        )
    return CorrugationModel(
        design=design,
        rail=rail_of(config),
        support=support_of(config),
        track_model=track.model,
        position=0.0 if track.position == "sleeper" else 0.5,
        contact=contact,
        c11=c11,
        creep_law=law,
        creep_point=point,
        operating_point=operating,
        unsprung_mass=float("nan") if vehicle.unsprung_mass is None else vehicle.unsprung_mass,
        primary_stiffness=vehicle.primary_stiffness,
        primary_damping=vehicle.primary_damping,
        initial_amplitude=wear.initial_amplitude,
        grinding_amplitude=wear.grinding_amplitude,
        axles_per_day=wear.axles_per_day,
        warnings=warnings,
        contacts=tuple(design.response_stations),
        wheel_station=design.response_stations[0],
        flexible=flexible_wheelset_of(config, file, added=ring_masses),
        ring_masses=dict(ring_masses or {}),
        added_unsprung=unsprung_shares(
            config, tuple(design.response_stations), dict(ring_masses or {})
        ),
    )


def ring_masses_of(ring_result: Any) -> dict[str, tuple[float, float]]:
    """The rings of a ``dvatool ring`` result as rigid bodies on the axle: per station, the
    two half-rings' mass [kg] and diametral inertia [kg m^2] (an annulus of bore r_o, outer
    radius R, width L: ``m (3 (R^2 + r_o^2) + L^2) / 12``; the elastomer's mass neglected)."""
    out: dict[str, tuple[float, float]] = {}
    for design in ring_result.designs:
        parts = [p.ring for p in design.parts] or [design.ring]
        station = design.absorber.station
        mass, jd = out.get(station, (0.0, 0.0))
        for ring in parts:
            g = ring.geometry
            m = ring.mass
            mass += m
            jd += m * (3.0 * (g.outer_radius**2 + g.ring_bore**2) + g.width**2) / 12.0
        out[station] = (mass, jd)
    return out


def absorbers_at_ratio(config: Config, model: CorrugationModel, ratio: float) -> list:
    """The config's absorbers redesigned (equal peak) at inertia ratio ``ratio`` (0: none)."""
    from dvatool.design.run import design_absorbers

    if ratio <= 0.0:
        return []
    specs = [
        a.model_copy(
            update={
                "method": "den-hartog",
                "inertia_ratio": ratio,
                "inertia": None,
                "stiffness": None,
                "damping": None,
            }
        )
        for a in config.absorbers
    ]
    absorbers, _ = design_absorbers(
        config.model_copy(update={"absorbers": specs}),
        model.design.model,  # type: ignore[attr-defined]
    )
    return absorbers


@dataclass(frozen=True)
class GrowthSpectrum:
    """Re G over a frequency grid for one absorber configuration."""

    growth: np.ndarray  # Re G per wheel passage, NaN where flagged [-]
    flags: np.ndarray  # roll-slip (linear model invalid)
    peak_frequency_hz: float  # of the largest valid Re G, refined between grid points [Hz]
    peak_growth: float  # [-]
    months: float  # between grindings (inf if nothing grows) [month]


def spectrum(
    model: CorrugationModel,
    f: np.ndarray,
    g: np.ndarray,
    flags: np.ndarray,
    absorbers: list,
) -> GrowthSpectrum:
    """Mask the flagged points, locate the peak (grid, then bounded Brent refinement between
    the neighbouring grid points) and the grinding interval."""
    from dvatool.model.peaks import refine_max

    growth = np.where(flags, np.nan, g.real)
    if not np.any(np.isfinite(growth)):
        return GrowthSpectrum(growth, flags, float("nan"), float("nan"), float("nan"))
    k = int(np.nanargmax(growth))
    peak_f, peak = float(f[k]), float(growth[k])
    if 0 < k < f.size - 1 and not (flags[k - 1] or flags[k + 1]):

        def growth_at(x: float) -> float:
            return float(model.growth(np.array([TWO_PI * x]), absorbers)[0].real[0])

        peak_f, peak = refine_max(growth_at, f[k - 1], f[k + 1], peak_f, peak, xatol=1e-6)
    return GrowthSpectrum(growth, flags, peak_f, peak, float(model.months(peak)))


@dataclass(frozen=True)
class ContactGrowth:
    """The growth at one wheel-rail contact (its own vertical and longitudinal receptances)."""

    contact: str  # station name
    without: GrowthSpectrum
    with_absorbers: GrowthSpectrum


@dataclass(frozen=True)
class CorrugationResult:
    """Everything ``dvatool corrugation`` reports.

    ``without`` and ``with_absorbers`` are the governing contact's (the one needing grinding
    first, case by case); ``model`` is set at the contact governing without absorbers;
    ``contacts`` holds every contact's spectra.
    """

    name: str
    model: CorrugationModel
    frequency_hz: np.ndarray
    without: GrowthSpectrum
    with_absorbers: GrowthSpectrum
    inertia_ratios: np.ndarray
    sweep_peak_growth: np.ndarray
    sweep_peak_frequency_hz: np.ndarray
    sweep_months: np.ndarray
    sweep_flagged: np.ndarray
    warnings: list[str] = field(default_factory=list)
    contacts: list[ContactGrowth] = field(default_factory=list)
    governing: dict[str, str] = field(default_factory=dict)  # {"without"/"with": contact}
    envelope: Any = None  # dvatool.corrugation.envelope.SpeedEnvelope (--speeds), or None

    @property
    def omega(self) -> np.ndarray:
        return TWO_PI * self.frequency_hz

    @property
    def wavelength_m(self) -> np.ndarray:
        return self.model.operating_point.speed / self.frequency_hz


GRID_REACH = 1.3  # the default grid reaches 1.3 x the highest mode it must show
GRID_STEP_HZ = 0.1


def default_frequency_hz(model: CorrugationModel) -> np.ndarray:
    """The default frequency grid [Hz]: 10-300 Hz in 0.1 Hz steps (seed Figure 10), its top
    raised to 1.3 x the highest of the wheelset's first two torsion modes and the modes the
    absorbers target, so that a mode that governs the growth with absorbers is not left off
    the grid (a quarter-scale rig's second torsion at 463 Hz: physics.md §5, frequencies 1/e).
    Every full-scale config shipped keeps 10-300 Hz."""
    lo, hi, _ = DEFAULT_FREQUENCY
    tm = model.design.model  # type: ignore[attr-defined]
    numbers = tm.torsional_mode_numbers
    targeted = [a.mode for a in model.design.absorbers]  # type: ignore[attr-defined]
    must = [
        float(tm.frequencies_hz[tm.mode_position(n)])
        for n in sorted(set(numbers[:2]) | (set(targeted) & set(numbers)))
    ]
    if must:
        hi = max(hi, GRID_REACH * max(must))
    hi = float(np.ceil(hi / 10.0) * 10.0)  # a round top, 0.1 Hz steps
    n = int(round((hi - lo) / GRID_STEP_HZ)) + 1
    return np.linspace(lo, hi, n)


def run_corrugation(
    config: Config,
    file: str | None = None,
    *,
    frequency_hz: np.ndarray | None = None,
    inertia_ratios: np.ndarray | None = None,
    design: Any = None,
    speeds: np.ndarray | None = None,
    ring_masses: dict[str, tuple[float, float]] | None = None,
) -> CorrugationResult:
    """Growth spectra without/with the config's absorbers at each contact, the inertia-ratio
    sweep and, with ``speeds`` [m/s], the speed envelope; ``design`` as
    :func:`build_corrugation`; errors named ``file`` (default the file the config was read
    from)."""
    file = file or config.source
    base = build_corrugation(config, file, design=design, ring_masses=ring_masses)
    if frequency_hz is None:
        frequency_hz = default_frequency_hz(base)
    f = np.asarray(frequency_hz, dtype=float)
    omega = TWO_PI * f
    installed = list(base.design.absorbers)  # type: ignore[attr-defined]
    models = {c: base.at(c) for c in base.contacts}
    verticals = {c: m.vertical(omega) for c, m in models.items()}
    # without absorbers there are no rings on the axle either: the bare wheel's R_zz
    bare = models
    bare_verticals = verticals
    if base.ring_masses:
        plain = build_corrugation(config, file, design=base.design)
        bare = {c: plain.at(c) for c in plain.contacts}
        bare_verticals = {c: m.vertical(omega) for c, m in bare.items()}
    per_contact: list[ContactGrowth] = []
    for c, m in models.items():
        m0 = bare[c]
        g0, fl0 = m0.growth(omega, [], vertical=bare_verticals[c])
        g1, fl1 = m.growth(omega, installed, vertical=verticals[c])
        per_contact.append(
            ContactGrowth(c, spectrum(m0, f, g0, fl0, []), spectrum(m, f, g1, fl1, installed))
        )
    worst_without = governing_contact(per_contact, "without")
    worst_with = governing_contact(per_contact, "with_absorbers")
    without, with_abs = worst_without.without, worst_with.with_absorbers
    model = models[worst_without.contact]
    ratios = np.asarray([] if inertia_ratios is None else inertia_ratios, dtype=float)
    peaks, peak_f, months, flagged = [], [], [], []
    for lam in ratios:
        absorbers = absorbers_at_ratio(config, model, float(lam))
        spectra = []
        for c, m in models.items():
            g, fl = m.growth(omega, absorbers, vertical=verticals[c])
            spectra.append(spectrum(m, f, g, fl, absorbers))
        s = worst_spectrum(spectra)
        peaks.append(s.peak_growth)
        peak_f.append(s.peak_frequency_hz)
        months.append(s.months)
        flagged.append(bool(np.any([np.any(x.flags) for x in spectra])))
    warnings = list(model.warnings)
    for label, s in (("without absorbers", without), ("with absorbers", with_abs)):
        if np.all(s.flags):
            warnings.append(
                f"{label}: the creep loop 1 + (beta/V) j w R_xx is unstable (self-excited "
                "roll-slip): no linear steady state, growth and grinding interval undefined"
            )
        elif np.any(s.flags):
            warnings.append(
                f"{label}: |1 + (beta/V) j w R_xx| < {ROLL_SLIP_MARGIN:g} at "
                f"{_bands(f, s.flags)}: near self-excited roll-slip, the linear wear model does "
                "not hold there (growth left undefined)"
            )
    if model.operating_point.beta < 0.0:
        warnings.append(
            f"beta = dF_x/dnu_x = {model.operating_point.beta:.4g} N < 0 (falling friction): the "
            "creep force feeds the torsion instead of damping it"
        )
    if ratios.size and not config.absorbers:
        warnings.append(
            "no [[absorbers]] in the file: the inertia-ratio sweep has nothing to redesign"
        )
    if np.isinf(without.months):
        warnings.append("without absorbers no wavelength grows (max Re G <= 0 on the grid)")
    for label, s in (("without absorbers", without), ("with absorbers", with_abs)):
        if np.isfinite(s.peak_frequency_hz) and s.peak_frequency_hz >= f[-1]:
            warnings.append(
                f"{label}: the largest growth is at the grid's top, {f[-1]:.4g} Hz: a larger "
                "one may lie above it; widen --frequency"
            )
    return CorrugationResult(
        name=config.name or "",
        model=model,
        frequency_hz=f,
        without=without,
        with_absorbers=with_abs,
        inertia_ratios=ratios,
        sweep_peak_growth=np.asarray(peaks),
        sweep_peak_frequency_hz=np.asarray(peak_f),
        sweep_months=np.asarray(months),
        sweep_flagged=np.asarray(flagged, dtype=bool),
        warnings=warnings,
        contacts=per_contact,
        governing={"without": worst_without.contact, "with": worst_with.contact},
        envelope=None if speeds is None else _envelope(config, base, speeds, f, file),
    )


def _envelope(config: Config, model: CorrugationModel, speeds, f, file: str) -> Any:
    from dvatool.corrugation.envelope import speed_envelope

    return speed_envelope(config, model, np.asarray(speeds, dtype=float), f, file)


def _worst_key(s: GrowthSpectrum) -> tuple[float, float]:
    """Sort key, worst first: fewest months, then largest growth (NaN: undefined, last)."""
    months = s.months if np.isfinite(s.months) or np.isinf(s.months) else np.inf
    growth = s.peak_growth if np.isfinite(s.peak_growth) else -np.inf
    return (float(months), -float(growth))


def worst_spectrum(spectra: list[GrowthSpectrum]) -> GrowthSpectrum:
    """The spectrum needing grinding first (the first of equals)."""
    return min(spectra, key=_worst_key)


def governing_contact(contacts: list[ContactGrowth], case: str) -> ContactGrowth:
    """The contact whose ``case`` ("without" or "with_absorbers") needs grinding first."""
    return min(contacts, key=lambda c: _worst_key(getattr(c, case)))


def _bands(f: np.ndarray, flags: np.ndarray) -> str:
    idx = np.flatnonzero(flags)
    if idx.size == 0:
        return ""
    groups = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
    return ", ".join(f"{f[g[0]]:.1f}-{f[g[-1]]:.1f} Hz" for g in groups)


def p2_estimate_hz(model: CorrugationModel) -> float:
    """The P2 resonance's order of magnitude, ``sqrt(k / m) / (2 pi)``: the unsprung mass m at
    the contact (for a flexible wheelset, the shaft line's translational mass per contact) on
    the track's static stiffness in series with the contact's, ``k = 1 / (R_zz^rail(0) +
    1 / k_c)`` (Knothe & Grassie, Vehicle System Dynamics 22 (1993): the unsprung mass on the
    track's stiffness). It scales as 1/e with the rig (physics.md §5), so the search does. [Hz]"""
    k = 1.0 / (
        abs(model.rail_vertical(np.array([TWO_PI * 1e-3]))[0]) + 1.0 / model.contact.stiffness
    )
    if model.flexible is not None:
        mass = model.flexible.line.mass
        w = np.arange(0, mass.shape[0], 2)  # the translational (w) DOFs
        m = float(mass[np.ix_(w, w)].sum()) / max(len(model.contacts), 1)
    else:
        m = model.unsprung_mass + model.added_unsprung.get(model.station, 0.0)
    return float(np.sqrt(k / m) / TWO_PI)
