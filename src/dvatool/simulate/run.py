"""``dvatool simulate``: from a config to the rig runs without/with absorbers and their analysis.

The rig model is in :mod:`dvatool.simulate.model`, its time integration in
:mod:`dvatool.simulate.integrate`; this module wires the ``[rig]`` and ``[creep]`` sections to
them and analyses the records (seed Figure 15 quantities). The report (``payload()`` /
``tables()``) is in :mod:`dvatool.simulate.report`.
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.corrugation.schema import CreepSpec
from dvatool.design.absorber import Absorber
from dvatool.io.problems import ConfigError, Problem
from dvatool.model.wheelset import TorsionModel
from dvatool.simulate.integrate import Simulation, TimeHistory, prepare
from dvatool.simulate.model import (
    Contact,
    Dwell,
    Excitation,
    LoadSeries,
    SineSweep,
    assemble_rig,
    creep_function,
    rolling_radii,
)
from dvatool.simulate.multibody import Extension
from dvatool.wheelrail.creep import CombinedCreepLaw, CreepLaw

if TYPE_CHECKING:
    from dvatool.config import Config

# --------------------------------------------------------------------------------------------
# Config -> model
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RigSetup:
    """Everything a run needs, built from a validated config."""

    model: TorsionModel
    absorbers: list[Absorber]
    contacts: list[Contact]
    measurement: int  # index of the contact whose wheel velocity is "measured"
    shaker: int  # index of the contact with the shaker
    excitation: Excitation
    speed: float
    relaxation_length: float
    time_step: float
    output_stride: int
    creep: Any  # CreepFunction
    lateral_offset: float
    warnings: list[str] = field(default_factory=list)
    combined: CombinedCreepLaw | None = None  # [creep] combined = true
    lateral_force: float = 0.0  # F_y carried by lateral creep (combined creep) [N]
    load_transfer: float = 0.0  # dN = F_y h / (2 b0), + on the first contact [N]
    file: str = "<config>"  # for error messages
    law: CreepLaw | None = None  # the longitudinal law (diagnostics: friction coefficient)
    extension: Extension | None = None  # lateral/yaw DOFs, roller, spin (multibody.py)


def read_load_series(path: Path, file: str) -> LoadSeries:
    """A CSV of ``time_s,force_n`` rows (a header line is allowed). Bad rows: ConfigError."""
    where = "rig.excitation.file"
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(file, [Problem(where, f"cannot read {path} ({exc.strerror})")]) from None
    times, forces = [], []
    for n, row in enumerate(csv.reader(text.splitlines()), start=1):
        if not row or not "".join(row).strip():
            continue
        try:
            t, f = float(row[0]), float(row[1])
        except (ValueError, IndexError):
            if n == 1:
                continue  # header
            raise ConfigError(
                file, [Problem(where, f"{path}: line {n}: expected two numbers (got {row})")]
            ) from None
        times.append(t)
        forces.append(f)
    t_arr, f_arr = np.array(times), np.array(forces)
    problems = []
    if t_arr.size < 2:
        problems.append(Problem(where, f"{path}: needs at least two rows"))
    elif not (np.all(np.isfinite(t_arr)) and np.all(np.isfinite(f_arr))):
        problems.append(Problem(where, f"{path}: values must be finite"))
    elif np.any(np.diff(t_arr) <= 0.0) or t_arr[0] < 0.0:
        problems.append(Problem(where, f"{path}: times must start at >= 0 and increase"))
    if problems:
        raise ConfigError(file, problems)
    return LoadSeries(t_arr, f_arr)


def rig_setup(config: Config, file: str | None = None) -> RigSetup:
    """Model, absorbers, contacts, excitation and creep law of a config with a ``[rig]``
    (errors named ``file``, default the file the config was read from)."""
    file = file or config.source
    from dvatool.design.run import build_model, design_absorbers
    from dvatool.simulate.schema import load_transfer
    from dvatool.wheelrail.creep import KALKER_CIRCULAR_C22_OVER_C11, creep_law_from_spec

    rig = config.rig
    if rig is None:
        raise ConfigError(file, [Problem("rig", "missing: dvatool simulate needs a [rig] table")])
    model = build_model(config)
    absorbers, warnings = design_absorbers(config, model, file)
    stations = [s for s in model.stations if s.lower().startswith("wheel")]
    names = list(rig.contact_stations) if rig.contact_stations else stations[:2]
    shaker = names.index(rig.shaker_station) if rig.shaker_station else 1
    if rig.measurement_station:
        measurement = names.index(rig.measurement_station)
    else:
        measurement = 1 - shaker
    r0 = config.wheelset.rolling_radius
    y = 0.0
    if rig.lateral_offset is not None:
        y = rig.lateral_offset
    elif rig.lateral_force is not None and rig.lateral_stiffness:
        y = rig.lateral_force / rig.lateral_stiffness
    radii = rig.rolling_radii or rolling_radii(r0, rig.conicity, y)
    transfer = load_transfer(rig)
    static = rig.wheel_loads or (rig.wheel_load, rig.wheel_load)
    loads = (static[0] + transfer, static[1] - transfer)
    contacts = [
        Contact(name, float(radii[i]), float(loads[i]), shaker=(i == shaker))
        for i, name in enumerate(names)
    ]
    ex = rig.excitation
    if ex.kind == "sweep":
        excitation: Excitation = SineSweep(
            ex.amplitude,
            ex.start_frequency_hz,
            ex.stop_frequency_hz,
            ex.duration or 20.0,
            ex.spacing,
        )
    elif ex.kind == "dwell":
        excitation = Dwell(ex.amplitude, float(ex.frequency_hz), ex.duration or 1.0)
    else:
        path = Path(ex.file)
        if not path.is_absolute():
            path = Path(file).parent / path
        excitation = read_load_series(path, file)
        if np.max(np.abs(excitation.forces)) >= min(loads):
            raise ConfigError(
                file,
                [Problem("rig.excitation.file", f"{path}: |force| reaches the wheel load (lift)")],
            )
    spec = config.creep or CreepSpec()
    law = creep_law_from_spec(
        spec,
        creep_coefficient=rig.creep_coefficient,
        reference_load=rig.wheel_load,
        speed=rig.speed,
    )
    combined = None
    if spec.combined:
        lateral = rig.lateral_creep_coefficient or (
            rig.creep_coefficient * KALKER_CIRCULAR_C22_OVER_C11
        )
        combined = CombinedCreepLaw(law, lateral_coefficient=lateral)
    stride = max(int(round(1.0 / (rig.solver.output_rate_hz * rig.solver.time_step))), 1)
    extension = rig_extension(rig, r0, contacts=contacts, shaker=shaker)
    return RigSetup(
        model=model,
        absorbers=absorbers,
        contacts=contacts,
        measurement=measurement,
        shaker=shaker,
        excitation=excitation,
        speed=rig.speed,
        relaxation_length=rig.relaxation_length,
        time_step=rig.solver.time_step,
        output_stride=stride,
        creep=creep_function(law),
        lateral_offset=float(y),
        warnings=warnings,
        combined=combined,
        lateral_force=float(rig.lateral_force or 0.0),
        load_transfer=float(transfer),
        file=file,
        law=law,
        extension=extension,
    )


def rig_bending(rig: Any, nominal_radius: float, contacts: list[Contact], shaker: int):
    """The :class:`~dvatool.simulate.multibody.Bending` of ``[rig.bending]``: its modes'
    shapes at the contacts (contact order), the rigid bounce and roll with vertical modes,
    and each contact's linearised Hertz stiffness ``k_N = 3 N / (2 delta)`` at its static
    load (:func:`dvatool.wheelrail.contact.hertz_contact`, Johnson 1985 §4.2)."""
    from dvatool.simulate.multibody import Bending, rigid_vertical_modes
    from dvatool.wheelrail.contact import hertz_contact

    b = rig.bending
    names = [c.station for c in contacts]
    out: dict[str, Any] = {}
    for plane in ("vertical", "lateral"):
        modes = [m for m in b.modes if m.plane == plane]
        omega = np.array([2.0 * np.pi * m.frequency for m in modes])
        mass = np.array([m.modal_mass for m in modes])
        shape = np.array([[m.shape.get(n, 0.0) for m in modes] for n in names]).reshape(2, -1)
        rot = np.array([[m.rotation.get(n, 0.0) for m in modes] for n in names]).reshape(2, -1)
        box = np.array(
            [[m.axle_box_shape.get(n, m.shape.get(n, 0.0)) for m in modes] for n in names]
        ).reshape(2, -1)
        zeta = np.array([m.damping_ratio for m in modes])
        labels = tuple(f"bend_{plane[0]}{i + 1}" for i in range(len(modes)))
        if plane == "vertical" and modes:
            arm = b.shaker_arm if b.shaker_arm is not None else float(rig.half_gauge)
            rigid = rigid_vertical_modes(
                b.wheelset_mass, b.roll_inertia, float(rig.half_gauge), arm, shaker
            )

            def pick(key: str, spin=rig.spin):
                own = getattr(b, key)
                return own if own is not None or spin is None else getattr(spin, key)

            k_n = np.array(
                [
                    hertz_contact(
                        c.static_load,
                        wheel_radius=c.rolling_radius,
                        rail_crown_radius=pick("roller_crown_radius"),
                        youngs_modulus=b.youngs_modulus,
                        poisson_ratio=b.poisson_ratio,
                        wheel_profile_radius=pick("wheel_profile_radius"),
                        rail_longitudinal_radius=pick("roller_radius"),
                        root_finder="bisection",
                    ).stiffness
                    for c in contacts
                ]
            )
            out.update(
                vertical_names=rigid["names"] + labels,
                vertical_mass=np.concatenate([rigid["mass"], mass]),
                vertical_damping=np.concatenate([np.zeros(2), 2.0 * zeta * omega * mass]),
                vertical_stiffness=np.concatenate([np.zeros(2), mass * omega**2]),
                w=np.hstack([rigid["w"], shape]),
                theta_x=np.hstack([rigid["theta_x"], rot]),
                w_box=np.hstack([rigid["w_box"], box]),
                shaker=shaker,
                normal_stiffness=k_n,
            )
        elif plane == "lateral" and modes:
            out.update(
                lateral_names=labels,
                lateral_mass=mass,
                lateral_damping=2.0 * zeta * omega * mass,
                lateral_stiffness=mass * omega**2,
                u=shape,
                theta_z=rot,
                u_box=box,
            )
    return Bending(**out)


def rig_extension(
    rig: Any,
    nominal_radius: float,
    *,
    contacts: list[Contact] | None = None,
    shaker: int = 1,
) -> Extension | None:
    """The :class:`~dvatool.simulate.multibody.Extension` of ``[rig.suspension]``,
    ``[rig.roller]``, ``[rig.spin]`` and ``[rig.bending]`` (None without any of them;
    ``contacts`` and ``shaker`` are needed with ``[rig.bending]``)."""
    from dvatool.simulate.multibody import Roller, Suspension, steady_spin
    from dvatool.wheelrail.contact import hertz_contact
    from dvatool.wheelrail.creep import spin_coupling

    bending = getattr(rig, "bending", None)
    if rig.suspension is None and rig.roller is None and rig.spin is None and bending is None:
        return None
    sus = None
    if rig.suspension is not None:
        s = rig.suspension
        sus = Suspension(
            mass=s.wheelset_mass,
            yaw_inertia=s.yaw_inertia,
            half_spacing=s.axle_box_half_spacing,
            longitudinal_stiffness=s.longitudinal_stiffness,
            longitudinal_damping=s.longitudinal_damping,
            lateral_stiffness=s.lateral_stiffness,
            lateral_damping=s.lateral_damping,
            lateral=s.lateral,
            yaw=s.yaw,
            vertical_stiffness=s.vertical_stiffness,
            vertical_damping=s.vertical_damping,
        )
    roller = None
    if rig.roller is not None:
        ro = rig.roller
        roller = Roller(ro.inertia, ro.radius, ro.drive_stiffness, ro.drive_damping)
    spin = coupling = None
    if rig.spin is not None:
        sp = rig.spin
        spin = steady_spin(rig.conicity, sp.contact_angle, nominal_radius, sp.roller_radius)
        hertz = hertz_contact(
            rig.wheel_load,
            wheel_radius=nominal_radius,
            rail_crown_radius=sp.roller_crown_radius,
            youngs_modulus=2.0 * sp.shear_modulus * (1.0 + sp.poisson_ratio),
            poisson_ratio=sp.poisson_ratio,
            wheel_profile_radius=sp.wheel_profile_radius,
            rail_longitudinal_radius=sp.roller_radius,
            root_finder="bisection",
        )
        coupling = spin_coupling(
            hertz.semi_axis_rolling, hertz.semi_axis_lateral, rig.wheel_load, sp.poisson_ratio
        )
    return Extension(
        suspension=sus,
        roller=roller,
        half_gauge=float(rig.half_gauge or 0.0),
        conicity=float(rig.conicity),
        spin=spin,
        spin_coupling=coupling,
        bending=None
        if bending is None or contacts is None
        else rig_bending(rig, nominal_radius, contacts, shaker),
    )


def simulation(
    setup: RigSetup, *, with_absorbers: bool, table_cache: dict | None = None
) -> Simulation:
    rig = assemble_rig(
        setup.model,
        setup.absorbers if with_absorbers else [],
        setup.contacts,
        speed=setup.speed,
        relaxation_length=setup.relaxation_length,
        extension=setup.extension,
    )
    try:
        sim = prepare(
            rig,
            setup.creep,
            time_step=setup.time_step,
            combined=setup.combined,
            lateral_force=setup.lateral_force,
        )
    except ValueError as exc:  # lateral force beyond the lateral adhesion
        raise ConfigError(setup.file, [Problem("rig.lateral_force", str(exc))]) from None
    if table_cache is not None:  # the two runs of one setup share their creep tables
        sim = replace(sim, table_cache=table_cache)
    return sim


# --------------------------------------------------------------------------------------------
# Analysis (seed Figure 15)
# --------------------------------------------------------------------------------------------


def amplitude_spectrum(signal: np.ndarray, sample_rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Fourier transform magnitude ``|X(f)| = |sum x e^{-j 2 pi f t}| dt`` of the fluctuation
    (mean removed). [Hz], [unit of x / Hz]"""
    x = np.asarray(signal, dtype=float)
    x = x - x.mean()
    spec = np.abs(np.fft.rfft(x)) / sample_rate
    return np.fft.rfftfreq(x.size, 1.0 / sample_rate), spec


def band_peak(
    frequency: np.ndarray, spectrum: np.ndarray, band: tuple[float, float]
) -> tuple[float, float]:
    """Largest value of a spectrum in a band and its frequency. [unit], [Hz]"""
    sel = (frequency >= band[0]) & (frequency <= band[1])
    i = int(np.argmax(spectrum[sel]))
    return float(spectrum[sel][i]), float(frequency[sel][i])


def loop_area(x: np.ndarray, y: np.ndarray) -> float:
    """Area enclosed by a closed path, per loop: |shoelace sum| (trapezoid rule). [x * y]"""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    return float(abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)) / 2.0)


def cycle_window(
    history: TimeHistory, centre: float, frequency_hz: float, cycles: int = 10
) -> slice:
    """Samples covering ``cycles`` whole periods centred on ``centre`` (clipped to the record)."""
    fs = history.sample_rate
    n = max(int(round(cycles * fs / frequency_hz)), 2)
    start = int(round(centre * fs)) - n // 2
    start = min(max(start, 0), max(history.time.size - n - 1, 0))
    return slice(start, start + n + 1)


def limit_cycle_area(
    history: TimeHistory, contact: int, centre: float, frequency_hz: float, cycles: int = 10
) -> float:
    """Mean area of one creepage-creep force cycle around ``centre`` (seed Fig. 15b). [N]

    The loops of ``cycles`` periods are summed by the shoelace formula and divided by their
    number; with a slowly varying sweep the path closes to within the drift of one period.
    """
    win = cycle_window(history, centre, frequency_hz, cycles)
    nu = history.creepage[win, contact]
    f = history.creep_force[win, contact]
    return loop_area(nu - nu.mean(), f - f.mean()) / cycles


def envelope_peak_time(signal: np.ndarray, sample_rate: float, window_s: float) -> float:
    """Time at which the moving RMS of the fluctuation peaks. [s]"""
    x = np.asarray(signal, float)
    x = x - x.mean()
    n = max(int(round(window_s * sample_rate)), 1)
    power = np.convolve(x**2, np.ones(n) / n, mode="same")
    return float(np.argmax(power) / sample_rate)


@dataclass(frozen=True)
class CaseResult:
    """One run (without or with absorbers) and its Figure 15 quantities."""

    label: str
    simulation: Simulation
    history: TimeHistory
    frequency: np.ndarray  # [Hz]
    velocity_spectrum: np.ndarray  # |FFT| of the measured wheel velocity [(rad/s)/Hz]
    peak: float
    peak_frequency_hz: float
    limit_cycle_area: float | None  # [N]
    creepage_peak_frequency_hz: float | None
    creepage_peak_time: float


def peak_band(ex: Excitation, first_torsion_hz: float) -> tuple[float, float]:
    """Frequency band of the spectrum peaks: the sweep's, around a dwell, or around f_1. [Hz]"""
    if isinstance(ex, SineSweep):
        return (min(ex.start_hz, ex.stop_hz), max(ex.start_hz, ex.stop_hz))
    if isinstance(ex, Dwell):
        return (0.5 * ex.frequency, 1.5 * ex.frequency)
    return (0.5 * first_torsion_hz, 2.0 * first_torsion_hz)


def analyse(
    label: str,
    sim: Simulation,
    history: TimeHistory,
    setup: RigSetup,
    first_torsion_hz: float,
) -> CaseResult:
    fs = history.sample_rate
    ex = setup.excitation
    f, spec = amplitude_spectrum(history.wheel_velocity[:, setup.measurement], fs)
    band = peak_band(ex, first_torsion_hz)
    peak, peak_f = band_peak(f, spec, band)
    nu = history.creepage[:, setup.shaker]
    window = 10.0 / max(first_torsion_hz, 1.0)
    t_peak = envelope_peak_time(nu, fs, window)
    freq_at = ex.frequency_hz(np.array([t_peak]))
    if freq_at is not None:
        creep_f = float(freq_at[0])
    else:
        creep_f = band_peak(*amplitude_spectrum(nu, fs), band)[1]
    centre = ex.time_at_frequency(first_torsion_hz)
    if isinstance(ex, Dwell):
        centre, cycle_f = 0.8 * ex.duration, ex.frequency
    else:
        cycle_f = first_torsion_hz
    area = (
        None
        if centre is None
        else limit_cycle_area(history, setup.shaker, centre, cycle_f, cycles=10)
    )
    return CaseResult(label, sim, history, f, spec, peak, peak_f, area, creep_f, t_peak)


def first_torsion_frequency(model: TorsionModel) -> float:
    return float(model.frequencies_hz[model.mode_position(1)])


def run_cases(
    setup: RigSetup,
    which: str = "both",
    *,
    progress: Callable[[str, float], None] | None = None,
) -> list[CaseResult]:
    """Run without and/or with absorbers (``which``: both | off | on) and analyse each run."""
    f1 = first_torsion_frequency(setup.model)
    plan = {"both": [False, True], "off": [False], "on": [True]}[which]
    out = []
    for with_abs in plan:
        label = "with absorber" if with_abs else "without absorber"
        sim = simulation(setup, with_absorbers=with_abs)
        cb = None if progress is None else (lambda x, lab=label: progress(lab, x))
        hist = sim.run(
            setup.excitation, output_stride=setup.output_stride, progress=cb, keep_state=False
        )
        out.append(analyse(label, sim, hist, setup, f1))
    return out
