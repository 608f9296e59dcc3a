"""From a config with ``[absorbers.ring]`` sections to sized rings and their attenuation.

The physics is in :mod:`dvatool.ring.geometry`, :mod:`~dvatool.ring.sizing`,
:mod:`~dvatool.ring.mounted`, :mod:`~dvatool.ring.receptance`, :mod:`~dvatool.ring.worstcase`
and :mod:`dvatool.materials.models`; this module
wires a validated :class:`~dvatool.config.Config` and a
:class:`~dvatool.materials.models.MaterialLibrary` to them: the equal-peak design of the core
(the ideal), then for every absorber with a ring the material-constrained tuning
(:func:`dvatool.design.optimise.material_design` with the ring's ``g G*(f, T)``), the sizing,
the closest feasible ring when the constraints bind, the attenuation at the design temperature
and over the temperature range, and the comparison with
the unconstrained H-infinity optimum (:func:`dvatool.design.optimise.material_comparison`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from dvatool.design.absorber import Absorber, equal_peak_design
from dvatool.design.optimise import material_comparison, material_design
from dvatool.design.run import (
    DesignResult,
    build_model,
    design_absorbers,
    evaluate,
    response_stations,
)
from dvatool.io.problems import ConfigError, Problem
from dvatool.materials.models import Material, MaterialLibrary
from dvatool.model.wheelset import TWO_PI, TorsionModel
from dvatool.ring.mounted import Mounted, Ring, material_spring, tuned_frequency_hz
from dvatool.ring.receptance import band_peak, band_peaks
from dvatool.ring.records import (
    ModeResult,
    RingDesign,
    RingPart,
    RingPartDesign,
    RingResult,
    TemperaturePoint,
    TuningSummary,
)
from dvatool.ring.schema import AUTO, RingSpec, below_pole, lowest_temperature
from dvatool.ring.sizing import (
    Sizing,
    size_ring,
    smallest_width,
    spec_constraints,
    what_fits,
    what_fits_text,
)
from dvatool.ring.worstcase import WorstCaseProblem, continuous_worst, worst_case_design

if TYPE_CHECKING:
    from dvatool.config import Config

MAX_RESIZE = 8  # closest-feasible iterations (inertia that fits <-> tuning for that inertia)


REALISED_TOLERANCE = 0.005  # relative: a ring off its target J_a or tuning by more is infeasible


def _tuning(
    model: TorsionModel,
    station: str | Sequence[str],
    ideal: Absorber,
    inertia: float,
    spec: RingSpec,
    material: Material,
    others: list[Mounted],
) -> tuple[float, float]:
    """Geometry factor g [m^3] and tuned frequency [Hz] for an absorber of ``inertia``: the
    equal-peak k_a at its tuning, or the material-constrained optimum started from there (at
    the worst of the response stations ``station``)."""
    k = model.mode_position(ideal.mode)
    _, k_ep, c_ep = equal_peak_design(
        ideal.effective_inertia, model.frequencies_hz[k], inertia / ideal.effective_inertia
    )
    start = ideal.with_parameters(inertia=inertia, stiffness=float(k_ep), damping=float(c_ep))
    spring = material_spring(material, spec.temperature)
    if spec.resolved_tuning != "equal-peak":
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


def _shortfall(sizing: Sizing, ring: Ring, inertia: float, g_target: float) -> Sizing:
    """``sizing`` made infeasible, with the binding constraint and by how much, when the ring
    misses the target inertia or geometry factor (hence tuning) by more than 0.5 %."""
    short_j = ring.inertia < inertia * (1.0 - REALISED_TOLERANCE)
    off_g = abs(ring.geometry.geometry_factor / g_target - 1.0) > REALISED_TOLERANCE
    if not (short_j or off_g):
        return sizing
    g = ring.geometry
    limits = sizing.limits or ("max_width", "max_outer_radius")
    if short_j:
        what = (
            f"the inertia does not fit: the ring holds J_a = {ring.inertia:.4g} kg m^2, "
            f"{100 * (1 - ring.inertia / inertia):.1f} % short of the designed {inertia:.4g} "
            f"(R = {g.outer_radius:.4g} m, L = {g.width:.4g} m); a wider or larger ring, a "
            "thinner layer or a denser ring metal would be needed"
        )
    else:
        what = (
            f"the stiffness does not fit: g = {g.geometry_factor:.4g} m^3 against "
            f"{g_target:.4g} ({100 * (g.geometry_factor / g_target - 1):+.1f} %)"
        )
    message = what if short_j or not sizing.message or sizing.feasible else sizing.message
    return replace(sizing, feasible=False, limits=limits, message=message)


def _design_temperature_ring(
    model: TorsionModel,
    station: str | Sequence[str],
    spec: RingSpec,
    ideal: Absorber,
    material: Material,
    metal: Material,
    others: list[Mounted],
) -> tuple[Ring, Sizing]:
    """The material-optimum (or equal-peak) ring at the design temperature, or the closest
    feasible one (the largest inertia that fits, re-tuned for it)."""
    constraints = spec_constraints(spec)
    inertia = ideal.inertia
    g = float("nan")
    for _ in range(MAX_RESIZE):
        g, f_a = _tuning(model, station, ideal, inertia, spec, material, others)
        modulus = float(material.storage_modulus(f_a, spec.temperature))
        sizing = size_ring(inertia, g * modulus, modulus, metal.density, constraints)
        ring = Ring(sizing.geometry, material, metal)
        if sizing.feasible or abs(ring.inertia - inertia) <= 1e-6 * inertia:
            break
        inertia = ring.inertia  # closest feasible: tune again for the inertia that fits
    # the ring must realise the DESIGNED absorber, not the reduced one it was re-tuned for
    return ring, _shortfall(sizing, ring, ideal.inertia, g)


def _part(name: str, ideal: Absorber, ring: Ring, sizing: Sizing, temperature: float):
    f_a = ring.tuned_frequency_hz(temperature)
    g_star = ring.complex_stiffness(f_a, temperature)
    stiffness = float(np.real(g_star))
    eta = float(np.imag(g_star) / np.real(g_star))
    realised = ideal.with_parameters(
        name=name,
        inertia=ring.inertia,
        stiffness=stiffness,
        damping=eta * stiffness / (TWO_PI * f_a),
        loss_factor=0.0,
    )
    return RingPartDesign(name, ring, sizing, realised, f_a, eta)


def _size_parts(
    parts: tuple[RingPart, ...],
    spec: RingSpec,
    ideal: Absorber,
    metal: Material,
    feasible: bool,
) -> list[RingPartDesign]:
    """Rings of the worst-case parts: each sized inside its share of ``max_width``."""
    base = spec_constraints(spec)
    widths = smallest_width(
        np.array([p.inertia for p in parts]),
        np.array([p.geometry_factor for p in parts]),
        metal.density,
        base,
    )
    if not np.all(np.isfinite(widths)):
        widths = np.full(len(parts), spec.max_width / len(parts))
    budget = widths * max(spec.max_width / float(np.sum(widths)), 1.0)
    out = []
    target = ideal.inertia / len(parts) if not feasible else None
    for k, (p, w) in enumerate(zip(parts, budget, strict=True)):
        name = ideal.name if len(parts) == 1 else f"{ideal.name}-{k + 1}"
        f_a = tuned_frequency_hz(p.geometry_factor, p.inertia, p.material, spec.temperature)
        modulus = float(p.material.storage_modulus(f_a, spec.temperature))
        cons = spec_constraints(spec, min(float(w) * (1 + 1e-9), spec.max_width))
        sizing = size_ring(p.inertia, p.geometry_factor * modulus, modulus, metal.density, cons)
        ring = Ring(sizing.geometry, p.material, metal)
        sizing = _shortfall(
            sizing, ring, p.inertia if target is None else target, p.geometry_factor
        )
        if len(parts) > 1:  # a share of max_width is not the config's limit
            limits = tuple(x for x in sizing.limits if x != "max_width")
            if float(np.sum(budget)) >= spec.max_width * (1 - 1e-6):
                limits = ("max_width", *limits)
            sizing = replace(sizing, limits=limits)
        out.append(_part(name, ideal, ring, sizing, spec.temperature))
    return out


def _whole(ideal: Absorber, parts: list[RingPartDesign]) -> tuple[Absorber, Sizing]:
    """The absorber the parts make together (J, k_a and c_a summed) and the whole's sizing."""
    if len(parts) == 1:
        return parts[0].absorber, parts[0].sizing
    absorber = ideal.with_parameters(
        inertia=sum(p.absorber.inertia for p in parts),
        stiffness=sum(p.absorber.stiffness for p in parts),
        damping=sum(p.absorber.damping for p in parts),
        loss_factor=0.0,
    )
    limits = tuple(dict.fromkeys(x for p in parts for x in p.sizing.limits))
    bad = [p for p in parts if not p.sizing.feasible]
    message = "; ".join(f"{p.name}: {p.sizing.message}" for p in bad if p.sizing.message)
    total = absorber.inertia
    if total < ideal.inertia * (1 - REALISED_TOLERANCE):
        message = (
            f"the inertia does not fit: the {len(parts)} rings hold J_a = {total:.4g} kg m^2, "
            f"{100 * (1 - total / ideal.inertia):.1f} % short of the designed "
            f"{ideal.inertia:.4g}" + (f"; {message}" if message else "")
        )
    feasible = not bad and total >= ideal.inertia * (1 - REALISED_TOLERANCE)
    geometry = parts[0].sizing.geometry
    return absorber, Sizing(geometry, feasible, limits, message)


def _sweep_temperatures(spec: RingSpec, extra: Sequence[float] = ()) -> list[float]:
    if spec.temperature_range is None:
        return [spec.temperature]
    lo, hi = spec.temperature_range
    grid = np.linspace(lo, hi, max(spec.temperature_points, 2))
    return sorted({*map(float, grid), float(spec.temperature), *map(float, extra)})


def _outside_data(spec: RingSpec, parts: Sequence[RingPartDesign]) -> list[str]:
    """Where the parts use their material beyond its stated data (ends and design T)."""
    out: list[str] = []
    temps = (
        _sweep_temperatures(spec)
        if spec.temperature_range is None
        else sorted({*spec.temperature_range, spec.temperature})
    )
    for p in parts:
        for t in temps:
            out += p.ring.material.outside_range(p.ring.tuned_frequency_hz(t), t)
    return out


def _candidate_names(
    spec: RingSpec, library: MaterialLibrary, name: str, warnings: list[str]
) -> list[str]:
    """The elastomers to design: the named one(s), or with ``"auto"`` every elastomer of the
    library that can be evaluated over the temperatures (those at or below their WLF pole
    left out, said in ``warnings``; :func:`~dvatool.ring.schema.ring_material_problems`
    refuses a config where none is left)."""
    if isinstance(spec.material, list):
        return list(dict.fromkeys(spec.material))
    if spec.material == AUTO:
        names = [n for n, m in library.materials.items() if m.kind == "elastomer"]
        left = [n for n in names if below_pole(spec, library[n].shift_pole)]
        if left:
            warnings.append(
                f"{name}: material auto: "
                + ", ".join(f"{n} (WLF pole {library[n].shift_pole:g} degC)" for n in left)
                + f" left out: {lowest_temperature(spec):g} degC is at or below the pole"
            )
        return [n for n in names if n not in left]
    return [spec.material]


def _summary(
    material: str,
    tuning: str,
    parts: list[RingPartDesign],
    sizing: Sizing,
    problem: WorstCaseProblem,
    spec: RingSpec,
    *,
    sweep: bool = False,
) -> TuningSummary:
    """A design in brief: its dimensions, dB at the design T, continuous worst case."""
    mounted = [p.ring.mounted(p.absorber) for p in parts]
    worst = continuous_worst(
        lambda t: problem.attenuations_with(mounted, t),
        problem.bounds,
        problem.search_temperatures(),
    )
    nominal = problem.nominal_attenuation(mounted, spec.temperature)
    curve: tuple[tuple[float, float], ...] = ()
    if sweep:
        temps = _sweep_temperatures(spec, [worst.temperature])
        curve = tuple(zip(temps, problem.nominal_attenuations(mounted, temps), strict=True))
    outside = _outside_data(spec, parts)
    return TuningSummary(
        material=material,
        tuning=tuning,
        feasible=sizing.feasible,
        limits=tuple(sizing.limits),
        layer_thickness=tuple(p.ring.geometry.layer_thickness for p in parts),
        outer_radius=tuple(p.ring.geometry.outer_radius for p in parts),
        width=tuple(p.ring.geometry.width for p in parts),
        mass=float(sum(p.ring.mass for p in parts)),
        tuned_frequency_hz=tuple(p.tuned_frequency_hz for p in parts),
        attenuation_db=nominal,
        worst=worst,
        outside_data=outside[0] if outside else "",
        sweep=curve,
        message=sizing.message,
        inertia=float(sum(p.ring.inertia for p in parts)),
    )


def _rank_key(s: TuningSummary) -> tuple:
    """Eligible first, then worst-case dB, dB at the design temperature, ring mass."""
    return (not s.eligible, -round(s.worst.attenuation_db, 6), -round(s.attenuation_db, 6), s.mass)


@dataclass
class _Built:
    material: str
    parts: list[RingPartDesign]
    absorber: Absorber
    sizing: Sizing
    summary: TuningSummary
    single_ring_worst_db: float | None = None
    design_temperature: TuningSummary | None = None


def _design_candidate(
    model: TorsionModel,
    station: str | Sequence[str],
    spec: RingSpec,
    ideal: Absorber,
    material: Material,
    metal: Material,
    others: list[Mounted],
    problem: WorstCaseProblem,
    *,
    full: bool,
) -> _Built:
    """The ring(s) of one elastomer under the spec's tuning; ``full`` adds the
    design-temperature ring beside a worst-case design (and the sweep curves)."""
    tuning = spec.resolved_tuning
    dt_ring: tuple[Ring, Sizing] | None = None
    if tuning != "worst-case" or full:
        dt_ring = _design_temperature_ring(model, station, spec, ideal, material, metal, others)
    single_worst = None
    if tuning == "worst-case":
        cons = spec_constraints(spec)
        starts = [] if dt_ring is None else [dt_ring[0].geometry.geometry_factor]
        wc = worst_case_design(
            problem,
            material,
            ideal.inertia,
            metal.density,
            cons,
            count=spec.count,
            starts=starts,
        )
        parts = _size_parts(wc.parts, spec, ideal, metal, wc.feasible)
        single_worst = wc.single_ring_worst_db if spec.count > 1 else None
    else:
        assert dt_ring is not None
        parts = [_part(ideal.name, ideal, dt_ring[0], dt_ring[1], spec.temperature)]
    absorber, sizing = _whole(ideal, parts)
    summary = _summary(material.name, tuning, parts, sizing, problem, spec, sweep=full)
    design_t = None
    if tuning == "worst-case" and dt_ring is not None:
        dt_part = _part(ideal.name, ideal, dt_ring[0], dt_ring[1], spec.temperature)
        design_t = _summary(
            material.name,
            "material-optimum",
            [dt_part],
            dt_part.sizing,
            problem,
            spec,
            sweep=full,
        )
        better = design_t.worst.attenuation_db > summary.worst.attenuation_db
        if better and spec.count == 1 and (design_t.feasible or not summary.feasible):
            # the worst-case search is never to give less than the design-temperature ring
            # (a ring short of the designed inertia never replaces one that holds it)
            parts = [dt_part]
            absorber, sizing = _whole(ideal, parts)
            summary = replace(design_t, tuning="worst-case")
    return _Built(material.name, parts, absorber, sizing, summary, single_worst, design_t)


def run_rings(
    config: Config,
    library: MaterialLibrary,
    file: str | None = None,
    *,
    model: TorsionModel | None = None,
) -> RingResult:
    """Design every absorber (equal peak), then realise those with a ring section as rings;
    ``model``: :func:`build_model`'s of this config when it is built already.

    Raises :class:`~dvatool.config.ConfigError` for unknown materials and model problems
    (named ``file``, default the file the config was read from).
    """
    file = file or config.source
    check_ring_materials(config, library, file)
    model = build_model(config) if model is None else model
    stations = response_stations(config)
    station = stations[0]  # the result's station (the studies'); rings see every station
    ideal_absorbers, warnings = design_absorbers(config, model, file)
    ideal = evaluate(model, ideal_absorbers, stations, config.name or "")
    installed: list[list[Mounted]] = [[Mounted(a)] for a in ideal_absorbers]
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
    built: dict[int, _Built] = {}
    ranked: dict[int, list[TuningSummary]] = {}
    for i, spec in specs:
        built[i], ranked[i] = _choose_ring(
            model, stations, spec, ideal_absorbers[i], installed, i, library, warnings
        )
        installed[i] = [p.ring.mounted(p.absorber) for p in built[i].parts]
    mounted = [m for ms in installed for m in ms]
    modes = _mode_results(model, stations, mounted, ideal, temperature)
    designs = [
        _ring_design(
            model,
            station,
            spec,
            i,
            ideal_absorbers[i],
            built[i],
            ranked[i],
            installed,
            modes,
            ideal,
            temperature,
            warnings,
            stations=stations,
        )
        for i, spec in specs
    ]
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
        absorbers=[built[i].absorber if i in built else a for i, a in enumerate(ideal_absorbers)],
    )


def _choose_ring(
    model: TorsionModel,
    stations: Sequence[str],
    spec: RingSpec,
    a: Absorber,
    installed: list[list[Mounted]],
    i: int,
    library: MaterialLibrary,
    warnings: list[str],
) -> tuple[_Built, list[TuningSummary]]:
    """The ring(s) of absorber ``i`` with the others installed, judged at the worst of the
    response ``stations``: every candidate material designed and ranked (a selection), the
    best designed in full; warnings appended."""
    others = [m for j, ms in enumerate(installed) if j != i for m in ms]
    metal = library[spec.ring_material]
    problem = WorstCaseProblem(
        model,
        stations[0],
        a,
        others,
        spec.temperature_range,
        spec.temperature,
        spec.frequency_scatter,
        stations=stations,
    )
    station = _where(stations)
    names = _candidate_names(spec, library, a.name, warnings)
    selecting = spec.selecting
    candidates = [
        _design_candidate(
            model, station, spec, a, library[n], metal, others, problem, full=not selecting
        )
        for n in names
    ]
    order = sorted(range(len(candidates)), key=lambda k: _rank_key(candidates[k].summary))
    chosen = candidates[order[0]]
    ranking: list[TuningSummary] = []
    if selecting:
        ranking = [candidates[k].summary for k in order]
        chosen = _design_candidate(
            model,
            station,
            spec,
            a,
            library[chosen.material],
            metal,
            others,
            problem,
            full=True,
        )
        top = ranking[0]
        if not top.eligible:
            why = "fits" if not top.feasible else "is used inside its data range"
            warnings.append(
                f"{a.name}: no candidate material {why}; {chosen.material} is the best of "
                "those that remain (see the ranking)"
            )
    for p in chosen.parts:
        for problem_text in p.ring.material.outside_range(p.tuned_frequency_hz, spec.temperature):
            warnings.append(f"{p.name}: material {chosen.material}: {problem_text}")
    if not chosen.sizing.feasible:
        hint = _what_would_fit(model, station, spec, a, library[chosen.material], metal, others)
        if hint:
            message = "; ".join(x for x in (chosen.sizing.message, hint) if x)
            chosen.sizing = replace(chosen.sizing, message=message)
        binding = ", ".join(chosen.sizing.limits)
        warnings.append(
            f"{a.name}: no ring meets the targets ({binding} binds): {chosen.sizing.message}"
        )
    return chosen, ranking


def _where(stations: Sequence[str]) -> str | tuple[str, ...]:
    """The ``station`` argument of the material-constrained optimisations: the one response
    station, or all of them (the worst counts)."""
    return stations[0] if len(stations) == 1 else tuple(stations)


def _what_would_fit(
    model: TorsionModel,
    station: str | Sequence[str],
    spec: RingSpec,
    ideal: Absorber,
    material: Material,
    metal: Material,
    others: list[Mounted],
) -> str:
    """What would let one ring of ``material`` realise the designed absorber: the width,
    outer radius or layer thickness (each alone) at which the ring tuned at the design
    temperature for the full J_a fits (:func:`~dvatool.ring.sizing.what_fits`); "" if none
    within the search's factor."""
    g, f_a = _tuning(model, station, ideal, ideal.inertia, spec, material, others)
    modulus = float(material.storage_modulus(f_a, spec.temperature))
    cons = spec_constraints(spec)
    text = what_fits_text(what_fits(ideal.inertia, g * modulus, modulus, metal.density, cons), cons)
    if not text:
        return ""
    return f"one {material.name} ring tuned at {spec.temperature:g} degC: {text}"


def _mode_results(
    model: TorsionModel,
    stations: Sequence[str],
    mounted: Sequence[Mounted],
    ideal: DesignResult,
    temperature: float,
) -> list[ModeResult]:
    """The resonance peaks of every targeted mode without and with the rings at the design
    temperature, beside the equal-peak ideal's attenuation (physics.md §2), at the worst of
    the response ``stations`` (the smallest realised attenuation; ``dvatool design``'s rule),
    each station's figures in ``by_station`` when there are several."""
    modes = []
    for i, m in enumerate(ideal.modes):
        per = []
        for station in stations:
            p0 = band_peak(model, station, m.mode, (), temperature)[1]
            w1, p1 = band_peak(model, station, m.mode, mounted, temperature)
            ideal_db = ideal.by_station.get(station, ideal.modes)[i].attenuation_db
            per.append((float(20.0 * np.log10(p0 / p1)), station, p0, p1, w1, ideal_db))
        att, station, p0, p1, w1, ideal_db = min(per, key=lambda x: x[0])
        modes.append(
            ModeResult(
                mode=m.mode,
                frequency_hz=m.frequency_hz,
                peak_without=p0,
                peak_with=p1,
                peak_frequency_with_hz=w1 / TWO_PI,
                attenuation_db=att,
                equal_peak_attenuation_db=ideal_db,
                station=station,
                by_station={x[1]: (x[0], x[5]) for x in per} if len(per) > 1 else {},
            )
        )
    return modes


def _temperature_points(
    part: RingPartDesign, temps: Sequence[float], att_t: dict[float, float], outside: list[str]
) -> list[TemperaturePoint]:
    """One ring's tuning, modulus, loss factor and stiffness at every temperature, with the
    attenuation of its mode there; uses outside the material's data appended to ``outside``."""
    points = []
    for t in temps:
        f_t = part.ring.tuned_frequency_hz(t)
        g_t = part.ring.material.complex_modulus(f_t, t)
        points.append(
            TemperaturePoint(
                temperature=t,
                tuned_frequency_hz=f_t,
                storage_modulus=float(np.real(g_t)),
                loss_factor=float(np.imag(g_t) / np.real(g_t)),
                stiffness=float(np.real(g_t)) * part.ring.geometry.geometry_factor,
                attenuation_db=att_t[t],
            )
        )
        outside += part.ring.material.outside_range(f_t, t)
    return points


def _ring_design(
    model: TorsionModel,
    station: str,
    spec: RingSpec,
    i: int,
    a: Absorber,
    b: _Built,
    ranking: list[TuningSummary],
    installed: list[list[Mounted]],
    modes: list[ModeResult],
    ideal: DesignResult,
    temperature: float,
    warnings: list[str],
    stations: Sequence[str] = (),
) -> RingDesign:
    """The record of absorber ``i``'s ring(s), every ring installed: the comparison with the
    unconstrained optimum (one ring), the temperature sweep, the worst case; warnings appended."""
    mounted = [m for ms in installed for m in ms]
    first = b.parts[0]
    compare = len(b.parts) == 1
    if compare:
        own = [p.ring.mounted(p.absorber) for p in b.parts]
        rest = [m for j, ms in enumerate(installed) if j != i for m in ms]
        everything = [*rest, *own]
        vs_free = material_comparison(
            model,
            [m.absorber for m in everything],
            len(everything) - 1,
            _where(stations or (station,)),
            springs=[m.ring_spring(spec.temperature) for m in everything],
        )
    worst = b.summary.worst
    by_mode = {m.mode: m.attenuation_db for m in modes}
    sweep_t = _sweep_temperatures(spec, [worst.temperature] if spec.temperature_range else [])
    # the sweep at every response station, the worst per temperature (dvatool design's rule)
    per_station = []
    for s in stations or (station,):
        p0 = band_peak(model, s, a.mode, (), temperature)[1]
        peaks = band_peaks(model, s, a.mode, mounted, sweep_t)[1]
        per_station.append(20.0 * np.log10(p0 / peaks))
    worst_db = np.min(np.asarray(per_station), axis=0)
    swept = dict(zip(sweep_t, [float(x) for x in worst_db], strict=True))
    att_t = {t: by_mode[a.mode] if t == temperature else swept[t] for t in sweep_t}
    outside: list[str] = []
    parts = [replace(p, sweep=_temperature_points(p, sweep_t, att_t, outside)) for p in b.parts]
    if outside:
        warnings.append(
            f"{a.name}: material {b.material} is used outside its stated data "
            f"range over the temperature sweep ({outside[0]}; {len(outside)} point(s))"
        )
    if b.single_ring_worst_db is not None:
        gain = worst.attenuation_db - b.single_ring_worst_db
        if gain < 0.05:
            warnings.append(
                f"{a.name}: {spec.count} rings do not beat one ring "
                f"({worst.attenuation_db:.2f} dB against {b.single_ring_worst_db:.2f} dB "
                "worst case)"
            )
    ideal_db = {m.mode: m.attenuation_db for m in ideal.modes}
    nan = float("nan")
    return RingDesign(
        index=i,
        spec=spec,
        ideal=a,
        absorber=b.absorber,
        ring=first.ring,
        sizing=b.sizing,
        tuned_frequency_hz=first.tuned_frequency_hz,
        loss_factor=first.loss_factor,
        attenuation_db=by_mode[a.mode],
        sweep=parts[0].sweep,
        loss_factor_needed=vs_free.loss_factor_needed if compare else nan,
        attenuation_unconstrained_db=vs_free.attenuation_unconstrained_db if compare else nan,
        attenuation_lost_db=vs_free.attenuation_lost_db if compare else nan,
        material=b.material,
        tuning=spec.resolved_tuning,
        worst=worst,
        parts=parts,
        design_temperature_tuning=b.design_temperature,
        candidates=ranking,
        single_ring_worst_db=b.single_ring_worst_db,
        ideal_attenuation_db=ideal_db.get(a.mode, nan),
    )


def check_ring_materials(config: Config, library: MaterialLibrary, file: str) -> None:
    """Raise :class:`ConfigError` for ring materials that are unknown, of the wrong kind, or
    asked for at temperatures at or below their WLF pole."""
    from dvatool.ring.schema import ring_material_problems

    poles = {name: m.shift_pole for name, m in library.materials.items()}
    problems: list[Problem] = ring_material_problems(config, library.kinds(), poles)
    if problems:
        raise ConfigError(file, problems)
