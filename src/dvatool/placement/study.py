"""Where should each absorber go: every candidate station, designed there, compared.

For each absorber of a config, every candidate station in turn (the other absorbers at their
configured stations): the mode's effective inertia there (seed §3.2, m = mu_k / phi_k(d)^2),
the absorber designed there by its own method, the attenuation of every targeted mode at every
response station (physics.md §2), and the change it causes on the other targeted modes; the
best station per absorber, and the best combination of stations for the worst-case attenuation.

Each candidate is one ``dvatool design`` run: the config with the absorber moved and its
``inertia_ratio`` set to ``inertia / effective_inertia`` there (:func:`candidate_config`), so
that every figure is what ``dvatool design`` gives for that config. The inertia a candidate
gets is set by an :class:`InertiaRule` (docs/placement.md):

- ``designed`` (default): the absorber's designed inertia J_a at its configured station, the
  same at every station (a fixed mass budget);
- ``given``: an inertia J [kg m^2] per absorber, the same at every station;
- ``ratio``: the config's inertia ratio lambda at every station (J = lambda m there: a lighter
  absorber where the mode's amplitude is large).
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

from dvatool.design.absorber import Absorber
from dvatool.design.run import (
    NODE_TOLERANCE,
    DesignResult,
    build_model,
    design_absorbers,
    design_search,
    evaluate,
    response_stations,
)
from dvatool.design.schema import absorber_name, absorber_names
from dvatool.io.problems import ConfigError, Problem
from dvatool.model.wheelset import TorsionModel

if TYPE_CHECKING:
    from dvatool.config import Config

EXHAUSTIVE_LIMIT = 256  # combinations searched exhaustively; beyond, coordinate-wise
RATIO_ROUNDING = 1e-12  # relative: an inertia ratio this close to the configured one is it
# the Nelder-Mead candidates each lock-step search asks for ahead: reflection and inside
# contraction (the others, when needed, alone): in a round of 6 designs the points cost more
# than the calls (in process: 3-18 % less CPU than all four); the searches are unchanged
SPECULATE = (0, 3)

RuleKind = Literal["designed", "given", "ratio"]


@dataclass(frozen=True)
class InertiaRule:
    """The absorber inertia at a candidate station (module docstring).

    ``kind``: "designed", "given" or "ratio"; ``inertia``: absorber name -> J [kg m^2] for
    "given" ("" as the key: every absorber)."""

    kind: RuleKind = "designed"
    inertia: dict[str, float] = field(default_factory=dict)

    def describe(self) -> str:
        if self.kind == "designed":
            return "each absorber's designed inertia at every station (fixed mass budget)"
        if self.kind == "ratio":
            return "the config's inertia ratio at every station (J = lambda m there)"
        parts = [f"{k or 'every absorber'} = {v:.6g} kg m^2" for k, v in self.inertia.items()]
        return "given inertia at every station: " + ", ".join(parts)


@dataclass(frozen=True)
class Candidate:
    """One absorber at one candidate station, designed there (SI, dB).

    ``attenuation_db``: targeted mode -> attenuation, the worst over the response stations
    (None: not given, an undamped mode); ``by_station``: response station -> mode ->
    attenuation; ``change_db``: the other targeted modes' attenuation minus theirs with the
    absorber at its configured station; ``worst_db``: the smallest attenuation over the
    targeted modes and response stations. An infeasible candidate (a node of the absorber's
    mode) has ``feasible`` False, the reason, and no design.
    """

    station: str
    effective_inertia: float  # [kg m^2], inf at a node
    inertia: float  # J_a [kg m^2]
    feasible: bool
    reason: str = ""
    design: Absorber | None = None
    attenuation_db: dict[int, float | None] = field(default_factory=dict)
    by_station: dict[str, dict[int, float | None]] = field(default_factory=dict)
    change_db: dict[int, float | None] = field(default_factory=dict)
    worst_db: float | None = None

    @property
    def inertia_ratio(self) -> float:
        """lambda = J_a / m at this station. [-]"""
        return float(self.inertia / self.effective_inertia) if self.feasible else float("nan")


@dataclass(frozen=True)
class AbsorberPlacement:
    """The candidates of one absorber and the best of them."""

    name: str
    mode: int
    configured_station: str
    candidates: list[Candidate]
    best_station: str | None  # None: no feasible candidate


@dataclass(frozen=True)
class Combination:
    """The best combination of stations (absorber name -> station) for the worst case."""

    stations: dict[str, str]
    attenuation_db: dict[int, float | None]
    worst_db: float | None
    search: Literal["exhaustive", "coordinate-wise"]
    combinations: int  # possible combinations of feasible candidates
    evaluated: int  # designs run for the search


@dataclass(frozen=True)
class PlacementResult:
    """``dvatool place``: every absorber's candidates and the best combination."""

    name: str
    model: TorsionModel
    response_stations: list[str]
    rule: InertiaRule
    absorbers: list[AbsorberPlacement]
    best: Combination | None
    warnings: list[str] = field(default_factory=list)


# --------------------------------------------------------------------------------------------
# One candidate = one design run
# --------------------------------------------------------------------------------------------


def candidate_config(config: Config, moves: dict[int, tuple[str, float, float]]) -> Config:
    """The config with absorbers moved: ``moves[i] = (station, inertia J, effective inertia m
    there)``; the absorber's ``inertia_ratio`` becomes J / m (``inertia`` for method "given"
    with an inertia), exactly what a user would write to run ``dvatool design`` there."""
    specs = list(config.absorbers)
    for i, (station, inertia, m_eff) in moves.items():
        spec = specs[i]
        update: dict[str, object] = {"station": station, "name": absorber_name(spec, i)}
        if spec.method == "given" and spec.inertia is not None:
            update["inertia"] = inertia
        else:
            ratio = inertia / m_eff
            # J / m rounds the configured ratio back to within an ulp or two: it is the
            # configured absorber (one design, not two that differ in the 16th digit)
            if spec.inertia_ratio is not None and abs(ratio - spec.inertia_ratio) <= (
                RATIO_ROUNDING * abs(spec.inertia_ratio)
            ):
                ratio = spec.inertia_ratio
            update["inertia_ratio"] = ratio
        specs[i] = spec.model_copy(update=update)
    return config.model_copy(update={"absorbers": specs})


def _run(
    config: Config, model: TorsionModel, file: str, memo: dict[str, DesignResult]
) -> DesignResult:
    """``dvatool design`` of ``config`` on ``model``, once per distinct set of absorbers: the
    study asks for the same design more than once (the configured stations are among the
    candidates and among the combinations), and a design may be a whole optimisation."""
    key = _key(config)
    if key not in memo:
        absorbers, warnings = design_absorbers(config, model, file)
        memo[key] = _result(config, model, absorbers, warnings)
    return memo[key]


def _key(config: Config) -> str:
    """The absorbers of a config, as the memo of :func:`_run` knows them."""
    # an absorber's default name is what the design calls it anyway ("A1", ...)
    return json.dumps(
        [a.model_dump(mode="json", exclude={"name"}) for a in config.absorbers], sort_keys=True
    )


def _result(
    config: Config, model: TorsionModel, absorbers: list[Absorber], warnings: list[str]
) -> DesignResult:
    result = evaluate(model, absorbers, response_stations(config), config.name or "")
    return DesignResult(**{**result.__dict__, "warnings": warnings})


def _design_together(
    configs: Sequence[Config], model: TorsionModel, file: str, memo: dict[str, DesignResult]
) -> None:
    """Put the designs of ``configs`` in the memo of :func:`_run`, their optimisations run in
    lock-step (:func:`dvatool.design.optimise.simplex.drive_many`): each round, the candidate
    designs of every search are evaluated together, so that the study costs about one
    optimisation instead of one per design. Each design is what :func:`_run` gives alone. A
    config whose design fails is left out: :func:`_run` then raises its error where the study
    meets it."""
    from dvatool.design.optimise.search import RequestBatcher
    from dvatool.design.optimise.simplex import drive_many

    def guarded(search):
        try:
            return (yield from search)
        except (ConfigError, ValueError):
            return None

    todo: dict[str, Config] = {}
    for c in configs:
        key = _key(c)
        if key not in memo and key not in todo:
            todo[key] = c
    searches = [guarded(design_search(c, model, file, speculate=SPECULATE)) for c in todo.values()]
    for (key, c), found in zip(todo.items(), drive_many(searches, RequestBatcher()), strict=True):
        if found is not None:
            memo[key] = _result(c, model, *found)


def _planned(
    config: Config, model: TorsionModel, stations: Sequence[str], rule: InertiaRule
) -> list[Config]:
    """The configs the study designs, in its order: the config itself, every feasible
    candidate of every absorber, and every combination when they are searched exhaustively;
    none if the config's own absorbers cannot be designed (the study reports that)."""
    torsional = model.torsional_mode_numbers
    if any(a.mode not in torsional for a in config.absorbers):
        return []
    designed = designed_inertias(config, model)
    planned = [config]
    options: list[list[tuple[str, float, float]]] = []
    for i, spec in enumerate(config.absorbers):
        feasible = []
        for station in stations:
            if model.modal_amplitude_ratio(spec.mode, station) < NODE_TOLERANCE:
                continue
            m_eff = model.effective_inertia(spec.mode, station)
            move = (station, _inertia(rule, config, model, i, station, designed[i]), m_eff)
            feasible.append(move)
            planned.append(candidate_config(config, {i: move}))
        options.append(feasible)
    if all(options) and int(np.prod([len(o) for o in options])) <= EXHAUSTIVE_LIMIT:
        for choice in itertools.product(*options):
            planned.append(candidate_config(config, dict(enumerate(choice))))
    return planned


def _figures(
    result: DesignResult,
) -> tuple[dict[int, float | None], dict[str, dict[int, float | None]]]:
    worst = {m.mode: m.attenuation_db for m in result.modes}
    by_station = {
        s: {m.mode: m.attenuation_db for m in modes} for s, modes in result.by_station.items()
    }
    return worst, by_station


def _worst(values: Sequence[float | None]) -> float | None:
    given = [v for v in values if v is not None]
    return min(given) if given else None


def _score(worst: float | None) -> float:
    return -np.inf if worst is None else worst


def designed_inertias(config: Config, model: TorsionModel) -> list[float]:
    """Each absorber's inertia as the config designs it at its own station (lambda m there,
    or the given inertia; no method changes it). [kg m^2]"""
    return [
        float(a.inertia)
        if a.inertia is not None
        else float(a.inertia_ratio) * model.effective_inertia(a.mode, a.station)
        for a in config.absorbers
    ]


def _inertia(
    rule: InertiaRule, config: Config, model: TorsionModel, i: int, station: str, designed: float
) -> float:
    spec = config.absorbers[i]
    name = absorber_name(spec, i)
    if rule.kind == "given":
        return float(rule.inertia.get(name, rule.inertia.get("", designed)))
    if rule.kind == "ratio" and (spec.method != "given" or spec.inertia is None):
        return float(spec.inertia_ratio) * model.effective_inertia(spec.mode, station)
    return designed


# --------------------------------------------------------------------------------------------
# The study
# --------------------------------------------------------------------------------------------


def run_placement(
    config: Config,
    *,
    stations: Sequence[str] | None = None,
    rule: InertiaRule | None = None,
    file: str = "<config>",
) -> PlacementResult:
    """Every absorber at every candidate station (``stations``, default every station of the
    wheelset), the others at their configured stations; then the best combination.

    Raises :class:`ConfigError` for an unknown candidate station, an inertia for an unknown
    absorber, or the config's own model problems.
    """
    rule = rule or InertiaRule()
    model = build_model(config)
    candidates = list(stations) if stations is not None else list(model.stations)
    _check_inputs(config, model, candidates, rule, file)
    memo: dict[str, DesignResult] = {}
    _design_together(_planned(config, model, candidates, rule), model, file, memo)
    base = _run(config, model, file, memo)  # the config's own model problems are raised here
    designed = designed_inertias(config, model)
    base_worst, _ = _figures(base)
    warnings: list[str] = []
    placements: list[AbsorberPlacement] = []
    for i, spec in enumerate(config.absorbers):
        name = absorber_name(spec, i)
        found: list[Candidate] = []
        for station in candidates:
            found.append(
                _candidate(
                    config, model, i, station, rule, designed[i], base_worst, file, warnings, memo
                )
            )
        feasible = [c for c in found if c.feasible]
        # its own mode first (what the absorber is for), then the worst over every mode (how
        # much it detunes the others): the worst case alone would trade dB of the absorber's
        # own mode for a fraction of a dB of the weakest one
        best = (
            max(
                feasible,
                key=lambda c: (_score(c.attenuation_db.get(spec.mode)), _score(c.worst_db)),
            ).station
            if feasible
            else None
        )
        placements.append(AbsorberPlacement(name, spec.mode, spec.station, found, best))
    best = _best_combination(config, model, placements, file, memo)
    return PlacementResult(
        name=config.name or "",
        model=model,
        response_stations=response_stations(config),
        rule=rule,
        absorbers=placements,
        best=best,
        warnings=sorted(set(warnings), key=warnings.index),
    )


def _check_inputs(
    config: Config, model: TorsionModel, stations: list[str], rule: InertiaRule, file: str
) -> None:
    problems: list[Problem] = []
    known = list(model.stations)
    if not stations:
        problems.append(Problem("--stations", "an empty list: name at least one station"))
    for s in stations:
        if s not in known:
            problems.append(
                Problem("--stations", f'unknown station "{s}"; stations are {", ".join(known)}')
            )
    names = absorber_names(config)
    for key in rule.inertia:
        if key and key not in names:
            problems.append(
                Problem(
                    "--inertia",
                    f'no absorber named "{key}"; absorbers are {", ".join(names) or "none"}',
                )
            )
    if not config.absorbers:
        problems.append(Problem("absorbers", "no [[absorbers]]: nothing to place"))
    if problems:
        raise ConfigError(file, problems)


def _candidate(
    config: Config,
    model: TorsionModel,
    i: int,
    station: str,
    rule: InertiaRule,
    designed: float,
    base_worst: dict[int, float | None],
    file: str,
    warnings: list[str],
    memo: dict[str, DesignResult],
) -> Candidate:
    spec = config.absorbers[i]
    ratio = model.modal_amplitude_ratio(spec.mode, station)
    m_eff = model.effective_inertia(spec.mode, station)
    if ratio < NODE_TOLERANCE:
        return Candidate(
            station=station,
            effective_inertia=m_eff,
            inertia=float("nan"),
            feasible=False,
            reason=f"at a node of mode {spec.mode} (modal amplitude {ratio:.1e} of the "
            "largest): an absorber there does nothing",
        )
    inertia = _inertia(rule, config, model, i, station, designed)
    moved = candidate_config(config, {i: (station, inertia, m_eff)})
    result = _run(moved, model, file, memo)
    name = absorber_name(spec, i)
    warnings += [f"{name} at {station}: {w}" for w in result.warnings]
    worst, by_station = _figures(result)
    change = {
        m: None if worst[m] is None or base_worst.get(m) is None else worst[m] - base_worst[m]
        for m in worst
        if m != spec.mode
    }
    return Candidate(
        station=station,
        effective_inertia=m_eff,
        inertia=inertia,
        feasible=True,
        design=result.absorbers[i],
        attenuation_db=worst,
        by_station=by_station,
        change_db=change,
        worst_db=_worst(list(worst.values())),
    )


def _best_combination(
    config: Config,
    model: TorsionModel,
    placements: list[AbsorberPlacement],
    file: str,
    memo: dict[str, DesignResult],
) -> Combination | None:
    """Exhaustive over the feasible candidates when there are at most ``EXHAUSTIVE_LIMIT``
    combinations, else coordinate-wise from the best station of each absorber."""
    options = [[c for c in p.candidates if c.feasible] for p in placements]
    if any(not o for o in options):
        return None
    total = int(np.prod([len(o) for o in options]))
    cache: dict[tuple[str, ...], tuple[float | None, dict[int, float | None]]] = {}

    def score(choice: tuple[int, ...]) -> float:
        key = tuple(options[i][j].station for i, j in enumerate(choice))
        if key not in cache:
            moves = {
                i: (options[i][j].station, options[i][j].inertia, options[i][j].effective_inertia)
                for i, j in enumerate(choice)
            }
            worst, _ = _figures(_run(candidate_config(config, moves), model, file, memo))
            cache[key] = (_worst(list(worst.values())), worst)
        return _score(cache[key][0])

    if total <= EXHAUSTIVE_LIMIT:
        search: Literal["exhaustive", "coordinate-wise"] = "exhaustive"
        best = max(itertools.product(*(range(len(o)) for o in options)), key=score)
    else:
        search = "coordinate-wise"
        best = tuple(
            next(j for j, c in enumerate(o) if c.station == p.best_station)
            for o, p in zip(options, placements, strict=True)
        )
        improved = True
        while improved:
            improved = False
            for i in range(len(options)):
                trial = max(
                    range(len(options[i])), key=lambda j: score(best[:i] + (j,) + best[i + 1 :])
                )
                if score(best[:i] + (trial,) + best[i + 1 :]) > score(best):
                    best = best[:i] + (trial,) + best[i + 1 :]
                    improved = True
    score(best)
    key = tuple(options[i][j].station for i, j in enumerate(best))
    worst_db, per_mode = cache[key]
    return Combination(
        stations={p.name: s for p, s in zip(placements, key, strict=True)},
        attenuation_db=per_mode,
        worst_db=worst_db,
        search=search,
        combinations=total,
        evaluated=len(cache),
    )
