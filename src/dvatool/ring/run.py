"""From a config with ``[absorbers.ring]`` sections to sized rings and their attenuation.

The physics is in :mod:`dvatool.ring.mounted` and :mod:`dvatool.materials.models`; this module
wires a validated :class:`~dvatool.config.Config` and a
:class:`~dvatool.materials.models.MaterialLibrary` to them: the equal-peak design of the core
(the ideal), then for every absorber with a ring the material-constrained tuning
(:func:`dvatool.design.optimise.material_design` with the ring's ``g G*(f, T)``), the sizing,
the closest feasible ring when the constraints bind, the attenuation at the design temperature
and over the temperature range, and the comparison with
the unconstrained H-infinity optimum (:func:`dvatool.design.optimise.material_comparison`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from dvatool.config import Config
from dvatool.design.absorber import Absorber, equal_peak_design
from dvatool.design.optimise import material_comparison, material_design
from dvatool.design.run import (
    DesignResult,
    build_model,
    design_absorbers,
    evaluate,
    response_station,
)
from dvatool.io.problems import ConfigError, Problem
from dvatool.materials.models import Material, MaterialLibrary, check_ring_materials
from dvatool.model.wheelset import TWO_PI, TorsionModel
from dvatool.ring.mounted import (
    Mounted,
    Ring,
    RingConstraints,
    Sizing,
    band_peak,
    material_spring,
    size_ring,
    tuned_frequency_hz,
)
from dvatool.ring.schema import RingSpec

MAX_RESIZE = 8  # closest-feasible iterations (inertia that fits <-> tuning for that inertia)


@dataclass(frozen=True)
class TemperaturePoint:
    """The realised ring at one temperature (geometry fixed, G*(f, T) changes)."""

    temperature: float  # degC
    tuned_frequency_hz: float
    storage_modulus: float  # Pa, at the tuning
    loss_factor: float
    stiffness: float  # N m/rad, at the tuning
    attenuation_db: float  # of the ring's mode, all absorbers installed


@dataclass(frozen=True)
class RingDesign:
    """One absorber realised as a ring."""

    index: int  # position in config.absorbers
    spec: RingSpec
    ideal: Absorber  # the equal-peak design
    absorber: Absorber  # the realised absorber: J of the ring, k_a and c_a at the tuning
    ring: Ring
    sizing: Sizing
    tuned_frequency_hz: float
    loss_factor: float
    attenuation_db: float
    sweep: list[TemperaturePoint]
    # the unconstrained H-infinity optimum of the same inertia, others installed
    # (:func:`dvatool.design.optimise.material_comparison`)
    loss_factor_needed: float = float("nan")  # 2 zeta of that optimum
    attenuation_unconstrained_db: float = float("nan")  # its attenuation at the design T
    attenuation_lost_db: float = float("nan")  # it minus the ring's

    @property
    def worst_case(self) -> TemperaturePoint:
        return min(self.sweep, key=lambda p: p.attenuation_db)


@dataclass(frozen=True)
class ModeResult:
    """Band peaks of one mode with the realised rings, and the equal-peak ideal's dB."""

    mode: int
    frequency_hz: float
    peak_without: float
    peak_with: float
    peak_frequency_with_hz: float
    attenuation_db: float
    equal_peak_attenuation_db: float


@dataclass(frozen=True)
class RingResult:
    """``dvatool ring``: rings, their attenuation at the design temperature and over T."""

    name: str
    model: TorsionModel
    station: str
    temperature: float
    mounted: list[Mounted]
    designs: list[RingDesign]
    modes: list[ModeResult]
    ideal: DesignResult
    warnings: list[str] = field(default_factory=list)


def _constraints(spec: RingSpec) -> RingConstraints:
    return RingConstraints(
        axle_radius=spec.axle_radius,
        max_outer_radius=spec.max_outer_radius,
        max_width=spec.max_width,
        min_layer_thickness=spec.layer_thickness[0],
        max_layer_thickness=spec.layer_thickness[1],
    )


def _tuning(
    model: TorsionModel,
    station: str,
    ideal: Absorber,
    inertia: float,
    spec: RingSpec,
    material: Material,
    others: list[Mounted],
) -> tuple[float, float]:
    """Geometry factor g [m^3] and tuned frequency [Hz] for an absorber of ``inertia``: the
    equal-peak k_a at its tuning, or the material-constrained optimum started from there."""
    k = model.mode_position(ideal.mode)
    _, k_ep, c_ep = equal_peak_design(
        ideal.effective_inertia, model.frequencies_hz[k], inertia / ideal.effective_inertia
    )
    start = ideal.with_parameters(inertia=inertia, stiffness=float(k_ep), damping=float(c_ep))
    spring = material_spring(material, spec.temperature)
    if spec.tuning != "equal-peak":
        start = material_design(
            model,
            start,
            station,
            spring,
            others=[m.absorber for m in others],
            springs=[m.ring_spring(spec.temperature) for m in others],
            compare_unconstrained=False,
        )
    g = spring.scale_for(start.stiffness, TWO_PI * start.tuned_frequency_hz)
    return g, tuned_frequency_hz(g, inertia, material, spec.temperature)


def _design_one(
    model: TorsionModel,
    station: str,
    index: int,
    spec: RingSpec,
    ideal: Absorber,
    library: MaterialLibrary,
    others: list[Mounted],
) -> tuple[Ring, Sizing, Absorber, float, float]:
    material, metal = library[spec.material], library[spec.ring_material]
    constraints = _constraints(spec)
    inertia = ideal.inertia
    for _ in range(MAX_RESIZE):
        g, f_a = _tuning(model, station, ideal, inertia, spec, material, others)
        modulus = float(material.storage_modulus(f_a, spec.temperature))
        sizing = size_ring(inertia, g * modulus, modulus, metal.density, constraints)
        ring = Ring(sizing.geometry, material, metal)
        if sizing.feasible or abs(ring.inertia - inertia) <= 1e-6 * inertia:
            break
        inertia = ring.inertia  # closest feasible: tune again for the inertia that fits
    if not sizing.feasible and ring.inertia < ideal.inertia * (1 - 1e-6):
        g = ring.geometry
        sizing = replace(
            sizing,
            message=(
                f"the inertia does not fit: at the tuning the ring needs R = "
                f"{g.outer_radius:.4g} m, and max_width then holds J_a = {ring.inertia:.4g} "
                f"kg m^2 ({100 * ring.inertia / ideal.inertia:.0f} % of the designed "
                f"{ideal.inertia:.4g}); a wider or larger ring, a thinner layer or a denser ring "
                "metal would be needed"
            ),
        )
    f_a = ring.tuned_frequency_hz(spec.temperature)
    g_star = ring.complex_stiffness(f_a, spec.temperature)
    stiffness = float(np.real(g_star))
    eta = float(np.imag(g_star) / np.real(g_star))
    realised = ideal.with_parameters(
        inertia=ring.inertia,
        stiffness=stiffness,
        damping=eta * stiffness / (TWO_PI * f_a),
        loss_factor=0.0,
    )
    return ring, sizing, realised, f_a, eta


def _sweep_temperatures(spec: RingSpec) -> list[float]:
    if spec.temperature_range is None:
        return [spec.temperature]
    lo, hi = spec.temperature_range
    grid = np.linspace(lo, hi, max(spec.temperature_points, 2))
    return sorted({*map(float, grid), float(spec.temperature)})


def run_rings(config: Config, library: MaterialLibrary, file: str = "<config>") -> RingResult:
    """Design every absorber (equal peak), then realise those with a ring section as rings.

    Raises :class:`~dvatool.config.ConfigError` for unknown materials and model problems.
    """
    check_ring_materials(config, library, file)
    model = build_model(config)
    station = response_station(config)
    ideal_absorbers, warnings = design_absorbers(config, model, file)
    ideal = evaluate(model, ideal_absorbers, station, config.name or "")
    mounted = [Mounted(a) for a in ideal_absorbers]
    specs = [(i, s.ring) for i, s in enumerate(config.absorbers) if s.ring is not None]
    if not specs:
        raise ConfigError(
            file,
            [Problem("absorbers", "no absorber has an [absorbers.ring] section: nothing to size")],
        )
    temps = {s.temperature for _, s in specs}
    temperature = specs[0][1].temperature
    if len(temps) > 1:
        warnings.append(
            f"rings have different design temperatures {sorted(temps)} degC; the wheelset is "
            f"evaluated at {temperature:g} degC (the first ring's)"
        )
    built: dict[int, tuple[Ring, Sizing, Absorber, float, float]] = {}
    for i, spec in specs:
        others = [m for j, m in enumerate(mounted) if j != i]
        ring, sizing, realised, f_a, eta = _design_one(
            model, station, i, spec, ideal_absorbers[i], library, others
        )
        mounted[i] = ring.mounted(realised)
        built[i] = (ring, sizing, realised, f_a, eta)
        name = ideal_absorbers[i].name
        for problem in ring.material.outside_range(f_a, spec.temperature):
            warnings.append(f"{name}: material {spec.material}: {problem}")
        if not sizing.feasible:
            binding = ", ".join(sizing.limits)
            warnings.append(
                f"{name}: no ring meets the targets ({binding} binds): {sizing.message}"
            )

    targeted = [m.mode for m in ideal.modes]
    no_abs = {m: band_peak(model, station, m, (), temperature)[1] for m in targeted}

    def attenuation(mode: int, t: float) -> float:
        return float(20.0 * np.log10(no_abs[mode] / band_peak(model, station, mode, mounted, t)[1]))

    modes = []
    for m in ideal.modes:
        w1, p1 = band_peak(model, station, m.mode, mounted, temperature)
        modes.append(
            ModeResult(
                mode=m.mode,
                frequency_hz=m.frequency_hz,
                peak_without=no_abs[m.mode],
                peak_with=p1,
                peak_frequency_with_hz=w1 / TWO_PI,
                attenuation_db=float(20.0 * np.log10(no_abs[m.mode] / p1)),
                equal_peak_attenuation_db=m.attenuation_db,
            )
        )
    by_mode = {m.mode: m.attenuation_db for m in modes}
    designs = []
    for i, spec in specs:
        ring, sizing, realised, f_a, eta = built[i]
        vs_free = material_comparison(
            model,
            [m.absorber for m in mounted],
            i,
            station,
            springs=[m.ring_spring(spec.temperature) for m in mounted],
        )
        sweep = []
        outside = []
        for t in _sweep_temperatures(spec):
            f_t = ring.tuned_frequency_hz(t)
            g_t = ring.material.complex_modulus(f_t, t)
            att = by_mode[realised.mode] if t == temperature else attenuation(realised.mode, t)
            sweep.append(
                TemperaturePoint(
                    temperature=t,
                    tuned_frequency_hz=f_t,
                    storage_modulus=float(np.real(g_t)),
                    loss_factor=float(np.imag(g_t) / np.real(g_t)),
                    stiffness=float(np.real(g_t)) * ring.geometry.geometry_factor,
                    attenuation_db=att,
                )
            )
            outside += ring.material.outside_range(f_t, t)
        if outside:
            warnings.append(
                f"{realised.name}: material {spec.material} is used outside its stated data "
                f"range over the temperature sweep ({outside[0]}; {len(outside)} point(s))"
            )
        designs.append(
            RingDesign(
                index=i,
                spec=spec,
                ideal=ideal_absorbers[i],
                absorber=realised,
                ring=ring,
                sizing=sizing,
                tuned_frequency_hz=f_a,
                loss_factor=eta,
                attenuation_db=by_mode[realised.mode],
                sweep=sweep,
                loss_factor_needed=vs_free.loss_factor_needed,
                attenuation_unconstrained_db=vs_free.attenuation_unconstrained_db,
                attenuation_lost_db=vs_free.attenuation_lost_db,
            )
        )
    return RingResult(
        name=config.name or "",
        model=model,
        station=station,
        temperature=temperature,
        mounted=mounted,
        designs=designs,
        modes=modes,
        ideal=ideal,
        warnings=warnings,
    )
