"""From a validated config to a model, absorber designs and their attenuation.

The physics lives in :mod:`dvatool.model.wheelset`, :mod:`dvatool.model.receptance` and
:mod:`dvatool.design.absorber`; this module only wires a :class:`~dvatool.config.Config` to them and
turns the model-dependent checks (a mode that does not exist, an absorber at a node) into
:class:`~dvatool.config.ConfigError` problems.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from dvatool.design.absorber import (
    Absorber,
    ModeAttenuation,
    equal_peak_design,
    mode_attenuation,
    rolling_receptance_with,
    stations_of,
    worst_station,
)
from dvatool.design.schema import OPTIMISING_METHODS, absorber_name
from dvatool.io.problems import ConfigError, Problem
from dvatool.model.build import build_model
from dvatool.model.schema import config_stations, default_response_station
from dvatool.model.wheelset import TWO_PI, TorsionModel

if TYPE_CHECKING:
    from dvatool.config import Config

    # the optimisers are imported when an absorber is optimised
    from dvatool.design.optimise import Goal

NODE_TOLERANCE = 1e-3  # |phi(d)| / max |phi| below which a station is a node
NEAR_NODE = 0.2  # below which the absorber needs a very large inertia: warn


def response_stations(config: Config) -> list[str]:
    """Where receptances and attenuations are evaluated (default: the first wheel)."""
    given = config.wheelset.response_station
    if given is None:
        return [default_response_station(config_stations(config))]
    return stations_of(given)


def response_station(config: Config) -> str:
    """The first response station (:func:`response_stations`): the one features with a single
    response point (ring, sensitivity, corrugation) use."""
    return response_stations(config)[0]


def _largest_amplitude_station(model: TorsionModel, mode: int) -> str:
    k = model.mode_position(mode)
    return model.stations[int(np.argmax(np.abs(model.shapes[:, k])))]


def design_absorbers(
    config: Config, model: TorsionModel, file: str = "<config>"
) -> tuple[list[Absorber], list[str]]:
    """Absorbers of the config, designed (equal peak) or as given, plus warnings.

    Raises :class:`ConfigError` for absorbers on modes the model lacks or at a node.
    """
    search = design_search(config, model, file)
    try:
        request = next(search)
        while True:
            request = search.send(request.evaluate())
    except StopIteration as done:
        return done.value


def design_search(
    config: Config, model: TorsionModel, file: str = "<config>", *, speculate: bool = True
) -> Generator:
    """:func:`design_absorbers` as a generator of the optimisers' objective requests
    (:class:`dvatool.design.optimise.search.Request`; none when nothing is optimised), for
    :func:`dvatool.design.optimise.simplex.drive_many`: several designs in lock-step;
    ``speculate``: as in :func:`dvatool.design.optimise.simplex.nelder_mead`)."""
    problems: list[Problem] = []
    warnings: list[str] = []
    absorbers: list[Absorber] = []
    torsional = model.torsional_mode_numbers
    checked: set[int] = set()  # the modes whose response stations were checked
    for i, spec in enumerate(config.absorbers):
        where = f"absorbers[{i}]"
        if spec.mode not in torsional:
            problems.append(
                Problem(
                    f"{where}.mode",
                    f"the model has no torsional mode {spec.mode} "
                    f"(it has modes {torsional[0]}..{torsional[-1]})"
                    if torsional
                    else f"the model has no torsional mode {spec.mode} (only a rigid-body mode)",
                )
            )
            continue
        k = model.mode_position(spec.mode)
        ratio = model.modal_amplitude_ratio(spec.mode, spec.station)
        best = _largest_amplitude_station(model, spec.mode)
        if ratio < NODE_TOLERANCE:
            problems.append(
                Problem(
                    f"{where}.station",
                    f'"{spec.station}" is at a node of mode {spec.mode} (modal amplitude '
                    f"{ratio:.1e} of the largest): an absorber there does nothing; put it at "
                    f'"{best}", where the amplitude is largest',
                )
            )
            continue
        for r in response_stations(config) if spec.mode not in checked else ():
            at_r = model.modal_amplitude_ratio(spec.mode, r)
            if at_r < NODE_TOLERANCE:
                problems.append(
                    Problem(
                        "wheelset.response_station",
                        f'"{r}" is at a node of mode {spec.mode}, which {where} targets (modal '
                        f"amplitude {at_r:.1e} of the largest): the mode does not show in the "
                        "receptance there, so its attenuation is not defined; evaluate it "
                        f'where the wheel rolls, or at "{best}"',
                    )
                )
        checked.add(spec.mode)
        if ratio < NEAR_NODE:
            warnings.append(
                f'{where}.station: "{spec.station}" is near a node of mode {spec.mode} '
                f"(amplitude {ratio:.2f} of the largest): the absorber must be "
                f'{1 / ratio**2:.0f} times heavier than at "{best}"'
            )
        m_eff = model.effective_inertia(spec.mode, spec.station)
        name = absorber_name(spec, i)
        if spec.method == "den-hartog" or spec.method in OPTIMISING_METHODS:
            ja, ka, ca = equal_peak_design(m_eff, model.frequencies_hz[k], spec.inertia_ratio)
            loss = 0.0
        else:
            ja = spec.inertia if spec.inertia is not None else spec.inertia_ratio * m_eff
            ka, ca, loss = spec.stiffness, spec.damping, spec.loss_factor or 0.0
        absorbers.append(
            Absorber(
                name=name,
                mode=spec.mode,
                station=spec.station,
                method=spec.method,
                inertia=float(ja),
                stiffness=float(ka),
                damping=float(ca),
                loss_factor=float(loss),
                effective_inertia=m_eff,
            )
        )
    if problems:
        raise ConfigError(file, problems)
    goals = design_goals(config)
    if any(g is not None for g in goals):
        absorbers = yield from optimise(config, model, absorbers, goals, warnings, speculate)
    return absorbers, warnings


def design_goals(config: Config) -> list[Goal | None]:
    """The optimisation goal of each absorber (None: equal peak or given, not optimised)."""
    goals: list[Goal | None] = []
    for spec in config.absorbers:
        if spec.method not in OPTIMISING_METHODS:
            goals.append(None)
            continue
        from dvatool.design.optimise import Goal

        goals.append(
            Goal(
                method=spec.method,
                loss_factor=spec.loss_factor or 0.0,
                damping_model=spec.damping_model or "hysteretic",
                frequency_scatter=spec.robust.frequency_scatter if spec.robust else 0.0,
            )
        )
    return goals


def optimise(
    config: Config,
    model: TorsionModel,
    absorbers: list[Absorber],
    goals: list[Goal | None],
    warnings: list[str],
    speculate: bool = True,
) -> Generator:
    """Optimise the equal-peak designs on the full model (:mod:`dvatool.design.optimise`); a search
    that does not converge adds a warning (and ``converged: false`` in the absorber's record).
    A generator of objective requests (:func:`design_search`), returning the designs.
    """
    from dvatool.design.optimise.search import optimise_absorbers_search

    designs = yield from optimise_absorbers_search(
        model,
        absorbers,
        response_stations(config),
        goals,
        joint=config.design.joint,
        speculate=speculate,
    )
    robust_modes: dict[int, list[str]] = {}
    for g, a in zip(goals, designs, strict=True):
        if g is not None and g.frequency_scatter > 0.0:
            robust_modes.setdefault(a.mode, []).append(a.name)
    for mode, names in robust_modes.items():
        if len(names) > 1 and config.design.joint:
            warnings.append(
                f"{', '.join(names)}: a robust joint design of several absorbers on mode {mode} "
                "can end on a ridge that follows round-off (a generated case: a 1e-14 change "
                "of the start moved its worst case by 6.7 dB; docs/optimisation.md): compare "
                "with a second run from a slightly changed start (e.g. an inertia ratio in "
                "the 6th digit) before relying on the worst-case figure"
            )
    for i, a in enumerate(designs):
        done = a.optimisation
        if goals[i] is not None and done is not None and not done.converged:
            warnings.append(
                f"absorbers[{i}] ({a.name}): the {a.method} optimisation did not converge "
                f"({done.convergence_message}); the design is the best found, "
                "not a verified optimum"
            )
    return designs


@dataclass(frozen=True)
class DesignResult:
    """A designed wheelset: model, absorbers and the attenuation of each targeted mode.

    ``modes`` holds, per targeted mode, the figures of the worst response station (the
    smallest attenuation); ``by_station`` every station's, in ``stations`` order. ``station`` is
    the first response station (the one the single-station features use).
    """

    name: str
    model: TorsionModel
    station: str
    absorbers: list[Absorber]
    modes: list[ModeAttenuation]
    warnings: list[str] = field(default_factory=list)
    stations: tuple[str, ...] = ()
    by_station: dict[str, list[ModeAttenuation]] = field(default_factory=dict)
    flags: list[str] = field(default_factory=list)  # designs that cannot be meant (--strict)
    # with no absorbers: each torsion mode's resonance peak without them, per response station
    # (:func:`untreated_modes`; ``peak_with`` equals ``peak_without`` there)
    untreated: list[ModeAttenuation] = field(default_factory=list)

    @property
    def response_stations(self) -> tuple[str, ...]:
        """Every response station (just ``station`` when built with one)."""
        return self.stations or (self.station,)

    def receptance(
        self,
        frequency_hz: np.ndarray,
        *,
        with_absorbers: bool = True,
        station: str | None = None,
    ) -> np.ndarray:
        """Rolling-direction receptance at ``station`` (default: the first response station).
        [m/N]"""
        omega = TWO_PI * np.asarray(frequency_hz, dtype=float)
        absorbers = self.absorbers if with_absorbers else []
        return rolling_receptance_with(self.model, omega, station or self.station, absorbers)

    def frequency_grid_hz(self, points: int = 2000) -> np.ndarray:
        """Log grid covering every targeted band (without absorbers: every mode the result
        lists, else the first torsion's), with every peak used. [Hz]"""
        targets = (
            [m.frequency_hz for m in self.modes]
            or [m.frequency_hz for m in self.untreated]
            or [
                f
                for f, n in zip(self.model.frequencies_hz, self.model.mode_numbers, strict=True)
                if n == 1
            ]
        )
        lo, hi = 0.4 * min(targets), 2.5 * max(targets)
        grid = np.geomspace(lo, hi, points)
        every = [m for ms in self.by_station.values() for m in ms] or self.modes
        peaks = [m.peak_frequency_without_hz for m in every]
        peaks += [m.peak_frequency_with_hz for m in every]
        peaks += [m.band_max_frequency_with_hz for m in every]
        peaks += [m.peak_frequency_without_hz for m in self.untreated if lo <= m.frequency_hz <= hi]
        peaks = [f for f in peaks if np.isfinite(f)]
        return np.unique(np.concatenate([grid, peaks]))


def evaluate(
    model: TorsionModel,
    absorbers: list[Absorber],
    station: str | Sequence[str],
    name: str = "",
) -> DesignResult:
    """Attenuation of every mode targeted by an absorber at every response station, all
    absorbers installed; per mode the worst station's figures in ``modes``."""
    stations = stations_of(station)
    targeted = sorted({a.mode for a in absorbers})
    by_station = {s: [mode_attenuation(model, absorbers, m, s) for m in targeted] for s in stations}
    modes = [worst_station([by_station[s][i] for s in stations]) for i in range(len(targeted))]
    return DesignResult(
        name=name,
        model=model,
        station=stations[0],
        absorbers=absorbers,
        modes=modes,
        stations=tuple(stations),
        by_station=by_station,
    )


def close_mode_warnings(model: TorsionModel, targeted: list[int]) -> list[str]:
    """Targeted modes whose half-power bands overlap another torsional mode's."""
    out: list[str] = []
    numbers = model.torsional_mode_numbers
    for n in targeted:
        k = model.mode_position(n)
        fk, zk = model.frequencies_hz[k], model.damping_ratios[k]
        for m in numbers:
            j = model.mode_position(m)
            fj, zj = model.frequencies_hz[j], model.damping_ratios[j]
            if m != n and (m > n or m not in targeted) and abs(fj - fk) < zk * fk + zj * fj:
                out.append(
                    f"modes {min(n, m)} and {max(n, m)} ({fk:.6g} Hz, {fj:.6g} Hz) are closer "
                    "than their half-power bandwidths: their peaks merge and the attenuation of "
                    "each, taken in its own band, is not meaningful; treat them as one mode"
                )
    return out


WORSENED_DB = 3.0  # an untargeted mode's peak raised by more than this: flagged
HEAVY_FRACTION = 0.10  # absorber inertia over this share of the wheelset's inertia: flagged
FAR_ABOVE = 5.0  # a targeted mode this many times above the first torsion: flagged


def design_flags(model: TorsionModel, absorbers: list[Absorber], result: DesignResult) -> list[str]:
    """Designs that cannot be meant (warnings; ``--strict`` makes them errors): a targeted mode
    the absorbers do not attenuate (<= 0 dB), an untargeted torsional mode whose peak they
    raise by more than :data:`WORSENED_DB`, an absorber heavier than :data:`HEAVY_FRACTION` of
    the wheelset's rigid-body inertia, a targeted mode :data:`FAR_ABOVE` times or more above
    the first torsion (an element-level mode of the mesh, a mistyped mode number?)."""
    out: list[str] = []
    for m in result.modes:
        if m.attenuation_db is not None and m.attenuation_db <= 0.0:
            out.append(
                f"mode {m.mode}: the absorbers do not attenuate it ({m.attenuation_db:.2f} dB at "
                f"{m.station}): a detuned or misplaced absorber?"
            )
    torsion = model.torsional_mode_numbers
    f1 = float(model.frequencies_hz[model.mode_position(torsion[0])]) if torsion else None
    targeted = sorted({a.mode for a in absorbers})
    for n in targeted:
        f = float(model.frequencies_hz[model.mode_position(n)])
        if f1 and n != torsion[0] and f >= FAR_ABOVE * f1:
            out.append(
                f"mode {n} ({f:.4g} Hz) is {f / f1:.1f} times the first torsion ({f1:.4g} Hz): "
                "an element-level mode of the shaft line's mesh, or a mistyped mode number? "
                "(dvatool modes lists the modes)"
            )
    if 0 in model.mode_numbers and absorbers:
        total = model.effective_inertia(0, model.stations[0])
        for a in absorbers:
            if a.inertia > HEAVY_FRACTION * total:
                out.append(
                    f"absorber {a.name}: inertia {a.inertia:.4g} kg m² is {a.inertia / total:.1f} "
                    f"times the whole wheelset's {total:.4g} kg m² (more than "
                    f"{HEAVY_FRACTION:.0%}): no absorber of that size fits on an axle"
                )
    if absorbers and f1:
        top = max(float(model.frequencies_hz[model.mode_position(n)]) for n in targeted)
        for n in torsion:
            f = float(model.frequencies_hz[model.mode_position(n)])
            if n in targeted or f > 2.0 * top:
                continue
            for station in result.response_stations:
                att = mode_attenuation(model, absorbers, n, station)
                if att.attenuation_db is not None and att.attenuation_db < -WORSENED_DB:
                    out.append(
                        f"mode {n} ({f:.4g} Hz, not targeted): the absorbers raise its peak by "
                        f"{-att.attenuation_db:.2f} dB at {station}"
                    )
                    break
    return out


def untreated_modes(model: TorsionModel, stations: Sequence[str]) -> list[ModeAttenuation]:
    """Each torsion mode below :data:`FAR_ABOVE` times the first (the ones an absorber may
    target; higher ones are element-level modes of a shaft line's mesh) at every response
    station, without absorbers: the resonance peak of |R| in its band (physics.md §2), per
    station in ``stations`` order, modes ascending. ``peak_with`` equals ``peak_without``."""
    torsion = model.torsional_mode_numbers
    if not torsion:
        return []
    f1 = float(model.frequencies_hz[model.mode_position(torsion[0])])
    shown = [n for n in torsion if model.frequencies_hz[model.mode_position(n)] < FAR_ABOVE * f1]
    return [mode_attenuation(model, [], n, s) for s in stations for n in shown]


NO_ABSORBERS = (
    "no [[absorbers]]: nothing to design; the torsion modes' resonance peaks without absorbers "
    "are reported instead (add an [[absorbers]] entry per mode to treat: docs/input-format.md)"
)


def numerical_problem(exc: BaseException) -> str:
    """One line for an arithmetic failure (overflow, 0/0, ...) in a computation."""
    args = exc.args
    text = str(args[1]) if len(args) == 2 and isinstance(args[0], int) else str(exc)
    hint = "" if "physical range" in text else " (a value far outside the physical range?)"
    return f"numerical problem: {text or type(exc).__name__}{hint}"


def _check_finite(modes: list[ModeAttenuation]) -> None:
    for m in modes:
        # an undamped mode's peak without absorbers is unbounded by definition (m.note)
        peaks = (m.peak_with,) if m.note else (m.peak_without, m.peak_with)
        if not all(np.isfinite(p) and p > 0.0 for p in peaks):
            raise FloatingPointError(
                f"mode {m.mode}: the receptance peak is {m.peak_without:.3g} m/N without and "
                f"{m.peak_with:.3g} m/N with absorbers (zero or not finite): a value far "
                "outside the physical range?"
            )


def run_design(
    config: Config, file: str | None = None, *, model: TorsionModel | None = None
) -> DesignResult:
    """Build the model (or take ``model``, :func:`build_model`'s of this config), design every
    absorber and evaluate the attenuations.

    Raises :class:`ConfigError` for model-dependent input problems (named ``file``, default
    the file the config was read from) and ``FloatingPointError`` when a peak comes out zero
    or not finite (values far outside the physical range).
    """
    file = file or config.source
    model = build_model(config) if model is None else model
    absorbers, warnings = design_absorbers(config, model, file)
    result = evaluate(model, absorbers, response_stations(config), config.name or "")
    for per_station in result.by_station.values():
        _check_finite(per_station)
    warnings += close_mode_warnings(model, [m.mode for m in result.modes])
    warnings += [
        f"mode {m.mode} is undamped: {m.note}; its attenuation is not given (peak with "
        "absorbers reported)"
        for m in result.modes
        if m.note
    ]
    untreated: list[ModeAttenuation] = []
    if not absorbers:
        warnings.append(NO_ABSORBERS)
        untreated = untreated_modes(model, result.response_stations)
    flags = design_flags(model, absorbers, result)
    return DesignResult(
        **{**result.__dict__, "warnings": warnings + flags, "flags": flags, "untreated": untreated}
    )
