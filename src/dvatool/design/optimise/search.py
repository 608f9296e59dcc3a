"""The searches: one absorber at a time, then jointly; nominal or robust (seed §3.5).

Bounded Nelder-Mead in log-parameters (log k_a, log c_a; log s alone for a material spring)
from the equal-peak design, on :meth:`OptimisationProblem.objective
<dvatool.design.optimise.problem.OptimisationProblem.objective>`, restarted once from its
result. Each absorber with a :class:`Goal` is optimised on its own mode's band, the others
present at their latest values; with ``joint`` all of them are then polished together on the
sum of their criteria. A robust goal's target holds the hosts scaled by s in
[1 - delta, 1 + delta] and the worst counts. The optimised designs are finally re-evaluated
with the core's peak finder (:func:`dvatool.design.absorber.worst_attenuation`) and described by
an :class:`~dvatool.design.absorber.Optimisation` record.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from dvatool.design.absorber import Absorber, Optimisation, Robustness, worst_attenuation
from dvatool.design.optimise import ckernel, stack
from dvatool.design.optimise.problem import (
    OptimisationProblem,
    Params,
    Target,
    grid_damping,
    scaled_model,
    scatter_scales,
)
from dvatool.design.optimise.simplex import SimplexResult, drive, nelder_mead
from dvatool.materials.spring import DampingModel, MaterialSpring, loss_factor_spring
from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TWO_PI, TorsionModel

Method = Literal["h-infinity", "h2", "loss-factor"]

REPORT_SCATTER_SAMPLES = 9  # host frequency scalings for the reported worst case
TUNING_RANGE = 4.0  # k_a may move by this factor either way from equal peak (tuning x2)
DAMPING_RANGE = 50.0  # c_a likewise
XATOL = 1e-5  # Nelder-Mead tolerance on the log-parameters (relative on k_a, c_a) [-]
# ... and on the objective (ln of measure ratios): fatol = FATOL_PER_XATOL2 xatol^2, the value
# error of a smooth minimum being quadratic in the parameters' (1e-10 for xatol 1e-6, 1e-8 -
# 8.7e-8 dB - for XATOL)
FATOL_PER_XATOL2 = 100.0


@dataclass(frozen=True)
class Goal:
    """What to optimise for one absorber.

    Attributes
    ----------
    method : "h-infinity", "h2" or "loss-factor".
    loss_factor : eta of the material ("loss-factor" only). [-]
    damping_model : "hysteretic" (k_a (1 + j eta) at every frequency) or "voigt"
        (c_a = eta k_a / omega_a, the Kelvin-Voigt equivalent at the tuning, physics.md §3).
    frequency_scatter : delta, relative scatter of the host's torsional frequencies for a
        robust design; 0 for a nominal one. [-]
    band_hz : (low, high) band replacing the mode's band of physics.md §2 (API only; e.g. a
        wide band to approach the white-noise H2 of the textbooks). [Hz]
    spring : the material's spring ("loss-factor" only); None: the constant loss factor above
        (:func:`dvatool.materials.spring.loss_factor_spring`).
    """

    method: Method = "h-infinity"
    loss_factor: float = 0.0
    damping_model: DampingModel = "hysteretic"
    frequency_scatter: float = 0.0
    band_hz: tuple[float, float] | None = None
    spring: MaterialSpring | None = None

    def material_spring(self, inertia: float) -> MaterialSpring | None:
        """The spring of a "loss-factor" goal for an absorber of ``inertia`` (else None)."""
        if self.method != "loss-factor":
            return None
        if self.spring is not None:
            return self.spring
        return loss_factor_spring(self.loss_factor, self.damping_model, inertia)

    @property
    def criterion(self) -> Literal["peak", "h2"]:
        return "h2" if self.method == "h2" else "peak"


# --------------------------------------------------------------------------------------------
# Free parameters and the minimiser
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FreeParameters:
    """The free parameters of one absorber: log(k/k0) and log(c/c0), or, for a material
    spring, log(s/s0) of its scale alone (the material fixes the damping)."""

    index: int
    k0: float  # starting k_a, or starting scale s_0 of the spring
    c0: float = 0.0
    spring: MaterialSpring | None = None

    @property
    def size(self) -> int:
        return 1 if self.spring is not None else 2

    def bounds(self) -> list[tuple[float, float]]:
        b = [(-np.log(TUNING_RANGE), np.log(TUNING_RANGE))]
        if self.size == 2:
            b.append((-np.log(DAMPING_RANGE), np.log(DAMPING_RANGE)))
        return b

    def steps(self) -> list[float]:
        return [0.04, 0.3][: self.size]

    def apply(self, z: np.ndarray) -> tuple[float, float, float, float]:
        """(k, c, eta, scale) of the absorber for parameters z; a material spring's (k, c, eta)
        are not used while it is tuned (NaN; :meth:`OptimisationProblem.springs` takes its
        scale)."""
        if self.spring is not None:
            return np.nan, np.nan, np.nan, self.k0 * float(np.exp(z[0]))
        return self.k0 * float(np.exp(z[0])), self.c0 * float(np.exp(z[1])), 0.0, np.nan


def apply_all(
    problem: OptimisationProblem, free: Sequence[FreeParameters], z: np.ndarray
) -> Params:
    """The problem's parameters with the free ones set from z (concatenated in ``free``'s
    order)."""
    params = tuple(p.copy() for p in problem.params)
    at = 0
    for f in free:
        for p, v in zip(params, f.apply(z[at : at + f.size]), strict=True):
            p[f.index] = v
        at += f.size
    return params


@dataclass(frozen=True)
class SearchOutcome:
    z: np.ndarray
    objective: float
    converged: bool
    evaluations: int
    message: str


def apply_batch(
    problem: OptimisationProblem, free: Sequence[FreeParameters], zs: np.ndarray
) -> Params:
    """:func:`apply_all` for a batch of parameter vectors ``zs`` (n_p, n): arrays (n_p, n_abs)."""
    n = len(zs)
    k, c, eta, scale = (np.repeat(p[None], n, axis=0) for p in problem.params)
    at = 0
    for f in free:  # FreeParameters.apply, for every row at once
        i = f.index
        if f.spring is not None:
            k[:, i] = c[:, i] = eta[:, i] = np.nan
            scale[:, i] = f.k0 * np.exp(zs[:, at])
        else:
            k[:, i] = f.k0 * np.exp(zs[:, at])
            c[:, i] = f.c0 * np.exp(zs[:, at + 1])
            eta[:, i] = 0.0
            scale[:, i] = np.nan
        at += f.size
    return k, c, eta, scale


@dataclass(frozen=True)
class Request:
    """Objective values asked for by a search: ``problem.objectives(targets, params)``."""

    problem: OptimisationProblem
    targets: Sequence[Target]
    params: Params

    def evaluate(self) -> np.ndarray:
        return self.problem.objectives(self.targets, self.params)


def minimise(
    problem: OptimisationProblem,
    free: Sequence[FreeParameters],
    targets: Sequence[Target],
    z0: np.ndarray,
    *,
    xatol: float,
    restarts: int = 1,
    first_step: float = 1.0,
) -> SearchOutcome:
    """Bounded Nelder-Mead in log-parameters on the sum of the targets' log measure ratios
    (each the worst over its hosts), restarted from its result to escape a collapsed simplex
    on the non-smooth minimax ridge (:func:`minimise_search`, its candidates evaluated in
    batches)."""
    search = minimise_search(
        problem, free, targets, z0, xatol=xatol, restarts=restarts, first_step=first_step
    )
    return drive(search, Request.evaluate)


def minimise_search(
    problem: OptimisationProblem,
    free: Sequence[FreeParameters],
    targets: Sequence[Target],
    z0: np.ndarray,
    *,
    xatol: float,
    restarts: int = 1,
    first_step: float = 1.0,
    speculate: bool | Sequence[int] = True,
) -> Generator[Request, np.ndarray, SearchOutcome]:
    """:func:`minimise` as a generator of :class:`Request` s (for :func:`drive` or
    :func:`~dvatool.design.optimise.simplex.drive_many`); the search is
    :func:`~dvatool.design.optimise.simplex.nelder_mead` (scipy's bounded Nelder-Mead, its
    candidates asked for together unless not ``speculate``)."""
    bounds = [b for f in free for b in f.bounds()]
    lows = np.array([b[0] for b in bounds])
    highs = np.array([b[1] for b in bounds])
    steps = np.array([s for f in free for s in f.steps()])

    def ask(zs: np.ndarray) -> Request:
        return Request(problem, targets, apply_batch(problem, free, zs))

    n = z0.size
    z = np.asarray(z0, dtype=float)
    converged = True
    message = ""
    value = None
    evaluations = 0
    fatol = FATOL_PER_XATOL2 * xatol**2
    ctx = ckernel.context(problem, targets, free)  # None: the numpy path
    for attempt in range(restarts + 1):
        scale = first_step if attempt == 0 else 0.1 * first_step
        simplex = np.vstack([z, z + np.diag(steps * scale)])
        simplex = np.clip(simplex, lows, highs)
        res: SimplexResult
        if ctx is not None:  # the whole search in C, the same steps
            if value is None:
                value, evaluations = float(ckernel.objectives(ctx, z[None])[0]), 1
            res = ckernel.nelder_mead(
                ctx, simplex, lows, highs, xatol=xatol, fatol=fatol, maxfev=500 * n
            )
            problem.evaluations += res.nfev + (1 if attempt == 0 else 0)
        else:
            nm = nelder_mead(
                simplex, lows, highs, xatol=xatol, fatol=fatol, maxfev=500 * n, speculate=speculate
            )
            points = next(nm)
            try:
                if value is None:  # the start, evaluated with the first simplex
                    values = yield ask(np.vstack([z[None], points]))
                    value, evaluations = float(values[0]), 1
                    points = nm.send(values[1:])
                while True:
                    points = nm.send((yield ask(points)))
            except StopIteration as stop:
                res = stop.value
        evaluations += res.nfev
        moved = float(np.max(np.abs(res.x - z))) if attempt else np.inf
        if res.fun <= value:
            z, value = np.asarray(res.x, dtype=float), float(res.fun)
        converged = bool(res.success)
        message = str(res.message)
        if attempt and moved < 10 * xatol:
            break
    if np.any(np.isclose(z, lows, atol=1e-6)) or np.any(np.isclose(z, highs, atol=1e-6)):
        converged = False
        message = "a parameter reached its bound (tuning x/÷2, damping x/÷50 of equal peak)"
    return SearchOutcome(z, float(value), converged, evaluations, message)


# --------------------------------------------------------------------------------------------
# The searches
# --------------------------------------------------------------------------------------------


def with_spring(absorber: Absorber, spring: MaterialSpring, scale: float) -> Absorber:
    """The absorber whose spring is ``spring`` of scale s: k_a, c_a, eta at its tuning."""
    k, c, eta = spring.absorber_parameters(scale, absorber.inertia)
    return replace(absorber, stiffness=float(k), damping=float(c), loss_factor=float(eta))


@dataclass
class _Search:
    """One :func:`optimise_absorbers` call: the absorbers being optimised (by index, with
    their goals), their free parameters, targets and latest parameters z, on one problem."""

    problem: OptimisationProblem
    goals: dict[int, Goal]  # the absorbers with a goal
    reference: list[Absorber]  # as given
    current: list[Absorber]  # material-spring absorbers at their starting scale
    laws: dict[int, MaterialSpring]  # the material springs being tuned
    free: dict[int, FreeParameters]
    targets: dict[int, Target]
    z: dict[int, np.ndarray]
    zmin: float  # damping ratio spacing the peak grids [-]
    speculate: bool | Sequence[int] = True  # Nelder-Mead's candidates asked for together

    @property
    def chosen(self) -> list[int]:
        return list(self.goals)


def _start(
    model: TorsionModel,
    reference: list[Absorber],
    station: str | Sequence[str],
    goals: dict[int, Goal],
    springs: Sequence[Spring | None] | None,
) -> _Search:
    """The search from the given designs; a material spring starts from the scale s whose
    real stiffness at the starting tuning is the starting k_a."""
    chosen = list(goals)
    laws: dict[int, MaterialSpring] = {}
    for i in chosen:
        law = goals[i].material_spring(reference[i].inertia)
        if law is not None:
            laws[i] = law
    scale0 = {
        i: law.scale_for(reference[i].stiffness, TWO_PI * reference[i].tuned_frequency_hz)
        for i, law in laws.items()
    }
    current = [
        with_spring(a, laws[i], scale0[i]) if i in laws else a for i, a in enumerate(reference)
    ]
    fixed = [None if springs is None or i in laws else springs[i] for i in range(len(reference))]
    zmin = grid_damping(model, reference)
    problem = OptimisationProblem(model, current, station, fixed, laws)
    for i, s0 in scale0.items():
        problem.scale[i] = s0
    free = {
        i: FreeParameters(i, scale0[i], spring=laws[i])
        if i in laws
        else FreeParameters(i, current[i].stiffness, max(current[i].damping, 1e-12))
        for i in chosen
    }
    targets: dict[int, Target] = {}
    for i in chosen:
        g = goals[i]
        targets[i] = problem.target(
            current[i].mode, g.criterion, scatter_scales(g.frequency_scatter), zmin, g.band_hz
        )
    z = {i: np.zeros(free[i].size) for i in chosen}
    return _Search(problem, goals, reference, current, laws, free, targets, z, zmin)


def _one_by_one(
    search: _Search, xatol: float
) -> Generator[Request, np.ndarray, dict[int, SearchOutcome]]:
    """Each absorber on its own target, in order, the others at their latest values."""
    s = search
    outcome: dict[int, SearchOutcome] = {}
    for i in s.chosen:
        out = yield from minimise_search(
            s.problem,
            [s.free[i]],
            [s.targets[i]],
            s.z[i],
            xatol=xatol,
            speculate=s.speculate,
        )
        s.z[i] = out.z
        s.problem.params = apply_all(s.problem, [s.free[i]], out.z)
        outcome[i] = out
    return outcome


def _jointly(
    search: _Search, outcome: dict[int, SearchOutcome], xatol: float
) -> Generator[Request, np.ndarray, dict[int, SearchOutcome]]:
    """All free parameters together on the sum of the targets' criteria (one per mode), from
    the one-by-one result; each absorber's outcome then counts both searches."""
    s = search
    order = [s.free[i] for i in s.chosen]
    by_mode = {s.targets[i].mode: s.targets[i] for i in s.chosen}
    z0 = np.concatenate([s.z[i] for i in s.chosen])
    out = yield from minimise_search(
        s.problem,
        order,
        list(by_mode.values()),
        z0,
        xatol=xatol,
        first_step=0.25,
        speculate=s.speculate,
    )
    s.problem.params = apply_all(s.problem, order, out.z)
    at = 0
    polished = dict(outcome)
    for i in s.chosen:
        s.z[i] = out.z[at : at + s.free[i].size]
        at += s.free[i].size
        polished[i] = replace(
            outcome[i],
            converged=outcome[i].converged and out.converged,
            evaluations=outcome[i].evaluations + out.evaluations,
            message=out.message if not out.converged else outcome[i].message,
        )
    return polished


def _found(search: _Search) -> list[Absorber]:
    """The absorbers at the problem's parameters (a material spring's k_a, c_a, eta at its
    tuning)."""
    p = search.problem
    return [
        with_spring(a, search.laws[i], p.scale[i])
        if i in search.laws
        else replace(
            a,
            stiffness=float(p.stiffness[i]),
            damping=float(p.damping[i]),
            loss_factor=float(p.loss[i]),
        )
        if i in search.free
        else a
        for i, a in enumerate(search.current)
    ]


def optimise_absorbers(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    station: str | Sequence[str],
    goals: Sequence[Goal | None],
    *,
    joint: bool = True,
    xatol: float = XATOL,
    springs: Sequence[Spring | None] | None = None,
    compare_unconstrained: bool = True,
) -> list[Absorber]:
    """Optimise the absorbers that have a goal, on the full model, all absorbers present.

    Each absorber with a goal is optimised on its own mode's band, the others present at their
    latest values (one pass in order); with ``joint`` the free parameters of all of them are
    then polished together on the sum of their criteria. Absorbers whose goal is None keep
    their parameters. The inertias never change (they are set by lambda).

    A "loss-factor" goal tunes the scale s of the absorber's
    :class:`~dvatool.materials.spring.MaterialSpring` (the goal's ``spring``, or its constant
    loss factor): the material-constrained optimum. It starts from the s whose real stiffness
    at the starting tuning is the starting k_a.

    Parameters
    ----------
    model : the wheelset.
    absorbers : starting designs, normally equal peak
        (:func:`dvatool.design.absorber.equal_peak_design`).
    station : response station (name) where R is evaluated, or several: the worst of them
        counts (in the objective and in the records' attenuations).
    goals : one :class:`Goal` (or None: keep as is) per absorber.
    joint : polish all optimised absorbers together after the one-by-one pass.
    xatol : Nelder-Mead tolerance on the log-parameters (relative tolerance on k_a, c_a). [-]
    springs : frequency-dependent springs of installed absorbers (one per absorber or None;
        e.g. a ring already designed), whose ``stiffness``/``damping`` are then their values at
        the tuning; ignored for absorbers with a "loss-factor" goal.
    compare_unconstrained : for "loss-factor" goals, also find the unconstrained optimum
        (:func:`dvatool.design.optimise.material.material_comparison`).

    Returns
    -------
    list of Absorber, in input order; the optimised ones carry their
    :class:`~dvatool.design.absorber.Optimisation` record (``method`` set to the goal's). A
    "loss-factor" absorber's stiffness, damping and loss factor are those of
    :meth:`MaterialSpring.absorber_parameters`.
    """
    return drive(
        optimise_absorbers_search(
            model,
            absorbers,
            station,
            goals,
            joint=joint,
            xatol=xatol,
            springs=springs,
            compare_unconstrained=compare_unconstrained,
        ),
        Request.evaluate,
    )


def optimise_absorbers_search(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    station: str | Sequence[str],
    goals: Sequence[Goal | None],
    *,
    joint: bool = True,
    xatol: float = XATOL,
    springs: Sequence[Spring | None] | None = None,
    compare_unconstrained: bool = True,
    speculate: bool | Sequence[int] = True,
) -> Generator[Request, np.ndarray, list[Absorber]]:
    """:func:`optimise_absorbers` as a generator of :class:`Request` s (for
    :func:`~dvatool.design.optimise.simplex.drive_many`: several optimisations in lock-step,
    their candidates evaluated together; ``speculate`` False: each search asks for the points
    the sequential Nelder-Mead evaluates, one at a time)."""
    if len(goals) != len(absorbers):
        raise ValueError("one goal (or None) per absorber")
    if springs is not None and len(springs) != len(absorbers):
        raise ValueError("one spring (or None) per absorber")
    reference = list(absorbers)
    chosen = {i: g for i, g in enumerate(goals) if g is not None}
    if not chosen:
        return reference
    search = _start(model, reference, station, chosen, springs)
    search.speculate = speculate
    joint = bool(joint and len(search.chosen) > 1)
    outcome = yield from _one_by_one(search, xatol)
    if joint:
        outcome = yield from _jointly(search, outcome, xatol)
    final = _found(search)
    records = _records(
        model,
        station,
        search,
        final,
        outcome,
        joint=joint,
        xatol=xatol,
        compare_unconstrained=compare_unconstrained,
    )
    return [
        replace(a, method=chosen[i].method, optimisation=records[i]) if i in chosen else a
        for i, a in enumerate(final)
    ]


# --------------------------------------------------------------------------------------------
# What the searches found
# --------------------------------------------------------------------------------------------


def _records(
    model: TorsionModel,
    station: str | Sequence[str],
    search: _Search,
    final: list[Absorber],
    outcome: dict[int, SearchOutcome],
    *,
    joint: bool,
    xatol: float,
    compare_unconstrained: bool,
) -> dict[int, Optimisation]:
    """The :class:`Optimisation` record of each optimised absorber: its target's measure with
    the final and the starting designs, and the attenuations by the core's peak finder."""
    from dvatool.design.optimise.material import material_comparison  # it builds on this module

    p, reference = search.problem, search.reference
    start_params = (
        np.array([a.stiffness for a in reference]),
        np.array([a.damping for a in reference]),
        np.array([a.loss_factor for a in reference]),
    )
    final_params = p.params
    final_springs = p.springs(p.scale)
    start_springs = p.springs(None)
    out: dict[int, Optimisation] = {}
    for i, g in search.goals.items():
        t = search.targets[i]
        m_final = p.measure(t, final_params)
        m_start = p.measure(t, start_params)
        worst = int(np.argmax(m_final / t.reference))
        power = 2.0 if g.criterion == "h2" else 1.0
        mode = final[i].mode
        att = worst_attenuation(model, final, mode, station, springs=final_springs).attenuation_db
        att0 = worst_attenuation(
            model, reference, mode, station, springs=start_springs
        ).attenuation_db
        robust = None
        if g.frequency_scatter > 0.0:
            start, found = (reference, start_springs), (final, final_springs)
            robust = _robustness(model, station, g, start, found, mode, att)
        comparison = None
        if i in search.laws and compare_unconstrained:
            comparison = material_comparison(
                model,
                final,
                i,
                station,
                springs=final_springs,
                xatol=xatol,
                min_damping=search.zmin,
            )
        converged = outcome[i].converged
        out[i] = Optimisation(
            criterion=g.criterion,
            objective=float(m_final[worst] ** power),
            objective_db=float(20 * np.log10(np.max(m_final / t.reference))),
            objective_equal_peak_db=float(20 * np.log10(np.max(m_start / t.reference))),
            converged=converged,
            evaluations=outcome[i].evaluations,
            joint=joint,
            attenuation_db=att,
            attenuation_equal_peak_db=att0,
            convergence_message="" if converged else outcome[i].message,
            robust=robust,
            damping_model=search.laws[i].model if i in search.laws else None,
            comparison=comparison,
        )
    return out


_Installed = tuple[Sequence[Absorber], Sequence[Spring | None] | None]


def _robustness(
    model: TorsionModel,
    station: str | Sequence[str],
    goal: Goal,
    start: _Installed,
    final: _Installed,
    mode: int,
    nominal_db: float | None,
) -> Robustness:
    """The worst case of the ``final`` and the ``start`` designs (each the absorbers and their
    frequency-dependent springs) over the goal's host frequency scatter."""
    scales = scatter_scales(goal.frequency_scatter, REPORT_SCATTER_SAMPLES)
    return Robustness(
        frequency_scatter=goal.frequency_scatter,
        attenuation_nominal_db=nominal_db,
        attenuation_worst_db=worst_case_attenuation(
            model, final[0], mode, station, scales, springs=final[1]
        ),
        attenuation_worst_equal_peak_db=worst_case_attenuation(
            model, start[0], mode, station, scales, springs=start[1]
        ),
    )


def worst_case_attenuation(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    mode: int,
    station: str | Sequence[str],
    scales: np.ndarray,
    *,
    springs: Sequence[Spring | None] | None = None,
) -> float | None:
    """Smallest attenuation of ``mode`` (physics.md §2, worst response station) over hosts
    whose natural frequencies are scaled by each of ``scales`` (the absorbers unchanged);
    None for an undamped host. [dB]"""
    values = [
        worst_attenuation(
            scaled_model(model, s), absorbers, mode, station, springs=springs
        ).attenuation_db
        for s in scales
    ]
    return None if any(v is None for v in values) else float(min(values))  # type: ignore[type-var]


def optimise_absorber(
    model: TorsionModel,
    absorber: Absorber,
    station: str | Sequence[str],
    goal: Goal,
    *,
    others: Sequence[Absorber] = (),
    xatol: float = XATOL,
) -> Absorber:
    """Optimise one absorber (its equal-peak design) for ``goal``, ``others`` installed and
    kept fixed. See :func:`optimise_absorbers` for its ``optimisation`` record."""
    designs = optimise_absorbers(
        model, [absorber, *others], station, [goal] + [None] * len(others), xatol=xatol
    )
    return designs[0]


# --------------------------------------------------------------------------------------------
# Several searches at once
# --------------------------------------------------------------------------------------------


STACKS_KEPT = 6  # stacks of alike requests a RequestBatcher keeps (each ~1 MB on the bench)


class RequestBatcher:
    """Evaluates the requests of several searches (:func:`~dvatool.design.optimise.simplex.
    drive_many`) together: requests alike (peak targets on the same hosts of one wheelset, the
    same absorber count, no frequency-dependent springs) become one
    :class:`~dvatool.design.optimise.stack.Stack` evaluation, the others are evaluated one by
    one. The objective values are those of :meth:`Request.evaluate`."""

    def __init__(self) -> None:
        self._stacks: dict[tuple, stack.Stack] = {}
        self._signatures: dict[tuple, tuple] = {}

    def _signature(self, r: Request) -> tuple | None:
        """:func:`_signature`, remembered per (problem, targets): it depends on them alone
        (the entry holds them, so that their ids are not reused while it is kept)."""
        key = (id(r.problem), tuple(id(t) for t in r.targets), len(r.params))
        found = self._signatures.get(key)
        if found is None or found[0] is not r.problem:
            found = (r.problem, tuple(r.targets), _signature(r))
            self._signatures[key] = found
        return found[2]

    def __call__(self, items: Sequence[tuple[int, Request]]) -> list[np.ndarray]:
        out: list[np.ndarray | None] = [None] * len(items)
        groups: dict[tuple, list[int]] = {}
        for j, (_, r) in enumerate(items):
            key = self._signature(r)
            if key is None:
                out[j] = r.evaluate()
            else:
                groups.setdefault(key, []).append(j)
        for idx in groups.values():
            reqs = [items[j][1] for j in idx]
            if len(reqs) == 1:
                out[idx[0]] = reqs[0].evaluate()
                continue
            skey = tuple((id(r.problem), tuple(id(t) for t in r.targets)) for r in reqs)
            if skey not in self._stacks:
                if len(self._stacks) >= STACKS_KEPT:  # the oldest: searches moved on
                    del self._stacks[next(iter(self._stacks))]
                self._stacks[skey] = stack.stack_of([(r.problem, r.targets) for r in reqs])
            counts = [len(r.params[0]) for r in reqs]
            most = max(counts)
            if min(counts) == most:
                params = tuple(np.stack(q) for q in zip(*(r.params for r in reqs), strict=True))
            else:  # rows repeated up to the longest request
                params = tuple(
                    np.stack(
                        [
                            np.concatenate([r.params[q], np.repeat(r.params[q][-1:], most - n, 0)])
                            for r, n in zip(reqs, counts, strict=True)
                        ]
                    )
                    for q in range(len(reqs[0].params))
                )
            values = stack.objectives(self._stacks[skey], params)
            for row, (j, r, n) in enumerate(zip(idx, reqs, counts, strict=True)):
                r.problem.evaluations += n
                out[j] = values[row, :n]
        return out  # type: ignore[return-value]


def _signature(r: Request) -> tuple | None:
    """What requests must share to be stacked; None: evaluated alone."""
    p, ts = r.problem, r.targets
    if any(t.criterion == "h2" for t in ts) or p.laws or any(s is not None for s in p.fixed):
        return None
    if len({t.scales.tobytes() for t in ts}) != 1:
        return None
    return (
        id(p.model),
        tuple(p.responses),
        len(p.stations),
        len(r.params),
        ts[0].scales.tobytes(),
        tuple((t.mode, t.x.size) for t in ts),
    )
