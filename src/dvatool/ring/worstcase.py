"""Worst-case tuning of viscoelastic rings over a service temperature range (docs/ring.md).

A ring's stiffness is ``g G*(f, T)`` (:mod:`dvatool.ring.mounted`): once the geometry (hence
the geometry factor g and the inertia J) is chosen, temperature moves its tuning and its damping
with the elastomer's G'(f, T) and eta(f, T). The worst-case ("minimax") design chooses the rings
that **maximise the smallest attenuation** of their mode over ``[T_low, T_high]`` (and over the
host frequency scatter ``s in [1 - delta, 1 + delta]`` when given), the robust tuning of the
tuned-mass-damper literature (Zuo & Nayfeh 2005, doi:10.1115/1.1924647; several absorbers spread
in frequency: Yamaguchi & Harnpornchai 1993, doi:10.1016/0022-460X(93)90255-Q).

Design variables. The absorber's inertia J_a is the target (its ``inertia_ratio``); a ring of
inertia J and geometry factor g is realisable inside the clearances when some layer thickness h
gives a width ``L = g c(h) / (4 pi) <= max_width`` and an outer radius ``R <= max_outer_radius``
with ``J = 1/2 rho pi L (R^4 - r_o^4)`` (physics.md §3); the dynamics depend on (J, g) only.
So one ring has one free variable, log g, on the interval where J_a fits
(:func:`dvatool.ring.sizing.largest_inertia` is non-decreasing in g up to g_max, so that set is
``[g_lo, g_max]``); N rings side
by side have 2N - 1: each ring's ``log(g_i / J_i)`` (its tuning) and the split of J_a, with
the widths adding up within ``max_width`` (:func:`dvatool.ring.sizing.smallest_width`).

Search. The minimum over T is taken on a set of sample temperatures during the search and
refined over the continuous range afterwards (zooming grids around every sampled local minimum,
to 0.01 degC, :func:`continuous_worst`); a worst temperature found between
the samples is added to them and the search repeated (an exchange method for the semi-infinite
minimax problem). One ring: a coarse grid over the feasible log g, then a bounded scalar
maximisation of the sampled worst case between the grid neighbours of the best point. N rings: a
coarse grid over the centre and spread of the rings' tunings (equal split) and the best N - 1
ring design with one ring split in two, then Nelder-Mead on all 2N - 1 variables with a penalty
for width beyond ``max_width``; N rings are never worse than N - 1 (the split design is kept
when the search ends below it).

Every attenuation is :func:`dvatool.ring.receptance.band_peak`'s (physics.md §2), the shared
definition of ``dvatool ring``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from dvatool.design.absorber import Absorber
from dvatool.design.optimise.problem import scaled_model, scatter_scales
from dvatool.materials.models import Material
from dvatool.model.wheelset import TorsionModel
from dvatool.ring.geometry import RingConstraints
from dvatool.ring.mounted import Mounted
from dvatool.ring.receptance import band_peak, band_peaks, band_peaks_many
from dvatool.ring.records import RingPart, WorstCase, WorstCaseDesign
from dvatool.ring.sizing import (
    fitting_scale_range,
    largest_geometry_factor,
    largest_inertia,
    smallest_width,
)

SEARCH_TEMPERATURES = 7  # sample temperatures of the search (the design temperature is added)
SCATTER_POINTS = 3  # host frequency scalings 1 - delta, 1, 1 + delta
GRID_POINTS = 13  # coarse grid of one ring's log g
MAX_EXCHANGES = 3  # worst temperatures found between the samples and added to them
WORST_XTOL = 0.01  # degC, continuous worst-case refinement
ZOOM_POINTS = 9  # temperatures of each zooming grid of the refinement
PENALTY_DB = 200.0  # dB per max_width of excess width (N rings)


# --------------------------------------------------------------------------------------------
# Attenuation of a set of rings over temperature and host scatter
# --------------------------------------------------------------------------------------------


@dataclass
class WorstCaseProblem:
    """The attenuation of ``mode`` by rings replacing one absorber, the others installed.

    ``attenuation(parts, T)`` is the smallest over the host scalings and the response stations
    of ``20 log10(peak without / peak with)`` (:func:`dvatool.ring.mounted.band_peak`), every
    absorber installed, the rings' spring ``g G*(f, T)``.

    Parameters
    ----------
    model : the wheelset.
    station : response station (the first of ``stations``).
    absorber : the absorber the rings realise (name, mode, station).
    others : every other absorber as installed (rings or constant springs).
    temperature_range : ``(T_low, T_high)`` [degC]; None: the design temperature only.
    design_temperature : [degC]
    frequency_scatter : delta of the host scatter [-] (0: none).
    stations : every response station, the worst counts (``dvatool design``'s rule); empty:
        ``station`` alone.
    """

    model: TorsionModel
    station: str
    absorber: Absorber
    others: Sequence[Mounted]
    temperature_range: tuple[float, float] | None
    design_temperature: float
    frequency_scatter: float = 0.0
    stations: Sequence[str] = ()
    evaluations: int = 0
    _hosts: list[tuple[float, TorsionModel, tuple[float, ...]]] = field(
        default_factory=list, repr=False
    )

    def __post_init__(self) -> None:
        self.stations = tuple(self.stations) or (self.station,)
        scales = scatter_scales(self.frequency_scatter, SCATTER_POINTS)
        for s in scales:
            host = self.model if s == 1.0 else scaled_model(self.model, float(s))
            self._hosts.append((float(s), host, self._peaks_without(host)))
        self._nominal = self._peaks_without(self.model)

    def _peaks_without(self, host: TorsionModel) -> tuple[float, ...]:
        """The band peak without absorbers at every station [m/N] (design temperature)."""
        return tuple(
            band_peak(host, s, self.absorber.mode, (), self.design_temperature)[1]
            for s in self.stations
        )

    def nominal_attenuations(
        self, mounted: Sequence[Mounted], temperatures: Sequence[float]
    ) -> list[float]:
        """Attenuation [dB] on the nominal host at each of ``temperatures`` [degC] with
        ``mounted`` (the others added), at the worst station."""
        installed = [*self.others, *mounted]
        worst = np.full(len(temperatures), np.inf)
        for s, p0 in zip(self.stations, self._nominal, strict=True):
            p1 = band_peaks(self.model, s, self.absorber.mode, installed, temperatures)[1]
            self.evaluations += len(temperatures)
            worst = np.minimum(20.0 * np.log10(p0 / p1), worst)
        return [float(x) for x in worst]

    def nominal_attenuation(self, mounted: Sequence[Mounted], temperature: float) -> float:
        """:meth:`nominal_attenuations` at one temperature [degC]."""
        return self.nominal_attenuations(mounted, [temperature])[0]

    @property
    def bounds(self) -> tuple[float, float]:
        """The temperature interval [degC]."""
        if self.temperature_range is None:
            return self.design_temperature, self.design_temperature
        return float(self.temperature_range[0]), float(self.temperature_range[1])

    def search_temperatures(self) -> list[float]:
        """Sample temperatures of the search: evenly over the range, the design one added."""
        lo, hi = self.bounds
        grid = np.linspace(lo, hi, SEARCH_TEMPERATURES) if hi > lo else np.array([lo])
        return sorted({*map(float, grid), float(self.design_temperature)})

    def mounted(self, parts: Sequence[RingPart]) -> list[Mounted]:
        """The rings as absorbers on the model (named ``A1``, or ``A1-1``, ``A1-2``, ...)."""
        a = self.absorber
        out = []
        for k, p in enumerate(parts):
            name = a.name if len(parts) == 1 else f"{a.name}-{k + 1}"
            out.append(
                Mounted(
                    a.with_parameters(name=name, inertia=p.inertia), p.material, p.geometry_factor
                )
            )
        return out

    def attenuations_with(
        self, mounted: Sequence[Mounted], temperatures: Sequence[float]
    ) -> tuple[np.ndarray, np.ndarray]:
        """(attenuation [dB], host scale s [-]) of the worst host and station at each of
        ``temperatures`` [degC] (n_T,) with the absorbers ``mounted`` (the others added)."""
        installed = [*self.others, *mounted]
        temps = np.asarray(temperatures, dtype=float)
        worst, where = np.full(temps.size, np.inf), np.ones(temps.size)
        for s, host, p0s in self._hosts:
            for station, p0 in zip(self.stations, p0s, strict=True):
                p1 = band_peaks(host, station, self.absorber.mode, installed, temps)[1]
                self.evaluations += temps.size
                att = 20.0 * np.log10(p0 / p1)
                where = np.where(att < worst, s, where)
                worst = np.minimum(att, worst)
        return worst, where

    def attenuations_many(
        self, sets: Sequence[Sequence[Mounted]], temperatures: Sequence[float]
    ) -> np.ndarray:
        """Worst-host, worst-station attenuation [dB] (n_sets, n_T) of several sets of absorbers
        that differ only in their rings' geometry factors, at each of ``temperatures`` [degC],
        all in one vectorised band-peak search per host and station
        (:func:`dvatool.ring.receptance.band_peaks_many`; each value exactly
        :meth:`attenuations_with`'s)."""
        temps = np.asarray(temperatures, dtype=float)
        installed = [[*self.others, *ms] for ms in sets]
        worst = np.full((len(sets), temps.size), np.inf)
        for _, host, p0s in self._hosts:
            for station, p0 in zip(self.stations, p0s, strict=True):
                p1 = band_peaks_many(host, station, self.absorber.mode, installed, temps)[1]
                self.evaluations += p1.size
                worst = np.minimum(20.0 * np.log10(p0 / p1), worst)
        return worst

    def sampled_worsts(
        self, candidates: Sequence[Sequence[RingPart]], temperatures: Sequence[float]
    ) -> np.ndarray:
        """:meth:`sampled_worst` of every candidate [dB] (n,): in one vectorised search when
        the candidates' rings share their inertias (only g differs), else one by one."""
        if not candidates:
            return np.zeros(0)
        inertias = {tuple(p.inertia for p in parts) for parts in candidates}
        materials = {tuple(p.material.name for p in parts) for parts in candidates}
        if len(inertias) > 1 or len(materials) > 1:
            return np.array([self.sampled_worst(parts, temperatures) for parts in candidates])
        sets = [self.mounted(parts) for parts in candidates]
        return np.min(self.attenuations_many(sets, temperatures), axis=1)

    def attenuation_with(
        self, mounted: Sequence[Mounted], temperature: float
    ) -> tuple[float, float]:
        """:meth:`attenuations_with` at one temperature [degC]."""
        att, s = self.attenuations_with(mounted, [temperature])
        return float(att[0]), float(s[0])

    def attenuation(self, parts: Sequence[RingPart], temperature: float) -> float:
        """Worst-host, worst-station attenuation [dB] of the rings ``parts`` at
        ``temperature`` [degC]."""
        return self.attenuation_with(self.mounted(parts), temperature)[0]

    def sampled_worst(self, parts: Sequence[RingPart], temperatures: Sequence[float]) -> float:
        """Smallest attenuation over the sample ``temperatures``. [dB]"""
        return float(np.min(self.attenuations_with(self.mounted(parts), temperatures)[0]))

    def worst(
        self, parts: Sequence[RingPart], temperatures: Sequence[float] | None = None
    ) -> WorstCase:
        """The worst case over the continuous range (:func:`continuous_worst`)."""
        mounted = self.mounted(parts)
        return continuous_worst(
            lambda t: self.attenuations_with(mounted, t),
            self.bounds,
            self.search_temperatures() if temperatures is None else temperatures,
        )


def continuous_worst(
    sampled: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    bounds: tuple[float, float],
    samples: Sequence[float],
    *,
    within_db: float = 1.0,
) -> WorstCase:
    """Smallest attenuation over the continuous ``bounds``, refined from ``samples``.

    Each sampled local minimum within ``within_db`` of the smallest is refined by zooming
    grids: ``ZOOM_POINTS`` temperatures between its neighbouring samples, the bracket
    narrowed to the neighbours of the smallest, until it is narrower than ``WORST_XTOL``; a
    minimum at an end of the range is refined the same way. The grids of every minimum are
    evaluated together (one vectorised call of ``sampled`` per zoom level).

    Parameters
    ----------
    sampled : ``T (n,) [degC] -> (attenuation (n,) [dB], host scale (n,) [-])``.
    bounds : (T_low, T_high). [degC]
    samples : sample temperatures inside ``bounds``. [degC]
    """
    lo, hi = bounds
    t = np.array(sorted({lo, hi, *map(float, samples)}))
    t = t[(t >= lo) & (t <= hi)]
    v, scales = sampled(t)
    best = int(np.argmin(v))
    worst = WorstCase(float(v[best]), float(t[best]), float(scales[best]))
    evaluations = t.size
    if t.size < 2:
        return replace(worst, evaluations=evaluations)
    n = t.size
    padded = np.concatenate([[np.inf], v, [np.inf]])
    local = [i for i in range(n) if padded[i + 1] <= padded[i] and padded[i + 1] <= padded[i + 2]]
    # the zooming grids of every minimum that may be refined are evaluated together, one call
    # per level (each bracket's grids depend on its own values only) ...
    chosen = [i for i in local if v[i] <= worst.attenuation_db + within_db]
    bracket = {i: (float(t[max(i - 1, 0)]), float(t[min(i + 1, n - 1)])) for i in chosen}
    levels: dict[int, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {i: [] for i in chosen}
    while active := [i for i in chosen if bracket[i][1] - bracket[i][0] > WORST_XTOL]:
        grids = [np.linspace(*bracket[i], ZOOM_POINTS) for i in active]
        gv, gs = sampled(np.concatenate(grids))
        for j, (i, grid) in enumerate(zip(active, grids, strict=True)):
            values = gv[j * ZOOM_POINTS : (j + 1) * ZOOM_POINTS]
            levels[i].append((grid, values, gs[j * ZOOM_POINTS : (j + 1) * ZOOM_POINTS]))
            k = int(np.argmin(values))
            bracket[i] = (float(grid[max(k - 1, 0)]), float(grid[min(k + 1, grid.size - 1)]))
    # ... and taken one minimum after the other: a minimum above the smallest found so far
    # (+ within_db) is not refined
    for i in local:
        if v[i] > worst.attenuation_db + within_db:
            continue
        for grid, gv, gs in levels[i]:
            evaluations += grid.size
            k = int(np.argmin(gv))
            if gv[k] < worst.attenuation_db:
                worst = WorstCase(float(gv[k]), float(grid[k]), float(gs[k]))
    return replace(worst, evaluations=evaluations)


# --------------------------------------------------------------------------------------------
# Search
# --------------------------------------------------------------------------------------------


def _one_ring(
    problem: WorstCaseProblem,
    material: Material,
    inertia: float,
    density: float,
    cons: RingConstraints,
    starts: Sequence[float],
) -> tuple[tuple[RingPart, ...], bool]:
    """Best single ring: grid on log g over the feasible interval, then bounded Brent."""
    from scipy.optimize import minimize_scalar

    span = fitting_scale_range(inertia, density, cons)
    g_max = largest_geometry_factor(cons)
    feasible = span is not None
    lo, hi = (
        (np.log(span[0]), np.log(span[1])) if feasible else (np.log(g_max) - 3.0, np.log(g_max))
    )

    def parts(x: float) -> tuple[RingPart, ...]:
        g = float(np.exp(x))
        j = inertia if feasible else float(largest_inertia(g, density, cons))
        return (RingPart(material, min(j, inertia), g),)

    temps = problem.search_temperatures()
    grid = np.linspace(lo, hi, GRID_POINTS)
    extra = [float(np.log(s)) for s in starts if s > 0 and lo <= np.log(s) <= hi]
    xs = np.array(sorted({*grid.tolist(), *extra}))
    values = problem.sampled_worsts([parts(x) for x in xs], temps)
    # best_v: the sampled worst case of best_x at the current temperatures, kept with it
    best_x, best_v = float(xs[int(np.argmax(values))]), float(values.max())
    for _ in range(MAX_EXCHANGES + 1):
        i = int(np.searchsorted(xs, best_x))
        a, b = float(xs[max(i - 1, 0)]), float(xs[min(i + 1, xs.size - 1)])
        if b > a:
            out = minimize_scalar(
                lambda x, temps=temps: -problem.sampled_worst(parts(x), temps),
                bounds=(a, b),
                method="bounded",
                options={"xatol": 1e-5},
            )
            if -out.fun > best_v:
                best_x, best_v = float(out.x), float(-out.fun)
        worst = problem.worst(parts(best_x), temps)
        sampled = best_v
        if (
            worst.attenuation_db >= sampled - 0.005
            or len(temps) > SEARCH_TEMPERATURES + 1 + MAX_EXCHANGES
        ):
            break
        temps = sorted({*temps, worst.temperature})
        values = problem.sampled_worsts([parts(x) for x in xs], temps)
        if values.max() > sampled:
            best_x, best_v = float(xs[int(np.argmax(values))]), float(values.max())
        else:
            best_v = problem.sampled_worst(parts(best_x), temps)
    return parts(best_x), feasible


def _many_rings(
    problem: WorstCaseProblem,
    material: Material,
    inertia: float,
    count: int,
    density: float,
    cons: RingConstraints,
    single: RingPart,
    previous: Sequence[RingPart] = (),
) -> tuple[RingPart, ...]:
    """Best N rings: grid over centre and spread of the tunings (equal split, around the single
    ring's tuning), and the best N - 1 rings ``previous`` with one ring split in two, then
    Nelder-Mead from the best of those starts."""
    from scipy.optimize import minimize

    temps = problem.search_temperatures()
    u_single = np.log(single.geometry_factor / single.inertia)

    def parts(z: np.ndarray) -> tuple[RingPart, ...]:
        u = z[:count]
        w = np.exp(np.concatenate([[0.0], z[count:]]))
        w = w / w.sum()
        j = inertia * w
        return tuple(
            RingPart(material, float(ji), float(ji * np.exp(ui)))
            for ji, ui in zip(j, u, strict=True)
        )

    def excess(ps: Sequence[RingPart]) -> float:
        widths = smallest_width(
            np.array([p.inertia for p in ps]),
            np.array([p.geometry_factor for p in ps]),
            density,
            cons,
        )
        return float(np.sum(widths) / cons.max_width - 1.0)

    def objective(z: np.ndarray, samples: Sequence[float]) -> float:
        ps = parts(z)
        over = excess(ps)
        if not np.isfinite(over):
            return 1e6
        if over > 0.0:  # outside the free axle length: not evaluated, pushed back inside
            return PENALTY_DB * (1.0 + over)
        return -problem.sampled_worst(ps, samples)

    def _objectives(zs: Sequence[np.ndarray], samples: Sequence[float]) -> list[float]:
        """:func:`objective` of every start, the ones inside the free axle length evaluated
        together (one vectorised search when their splits agree)."""
        out: list[float] = []
        inside: list[int] = []
        for z in zs:
            over = excess(parts(z))
            if not np.isfinite(over):
                out.append(1e6)
            elif over > 0.0:
                out.append(PENALTY_DB * (1.0 + over))
            else:
                inside.append(len(out))
                out.append(0.0)
        found = problem.sampled_worsts([parts(zs[k]) for k in inside], samples)
        for k, v in zip(inside, found, strict=True):
            out[k] = -float(v)
        return out

    offsets = np.arange(count) - 0.5 * (count - 1)
    starts = []
    for centre in u_single + np.linspace(-1.0, 1.0, 5):
        for spread in (0.0, 0.6, 1.2, 1.8):
            starts.append(np.concatenate([centre + spread * offsets, np.zeros(count - 1)]))
    if len(previous) == count - 1:
        starts.append(_vector(split_ring(previous)))
    values = _objectives(starts, temps)
    z0 = starts[int(np.argmin(values))]
    for _ in range(MAX_EXCHANGES + 1):
        simplex = [z0] + [z0 + 0.15 * np.eye(z0.size)[k] for k in range(z0.size)]
        out = minimize(
            objective,
            z0,
            args=(temps,),
            method="Nelder-Mead",
            options={
                "initial_simplex": np.array(simplex),
                "xatol": 1e-4,
                "fatol": 1e-4,
                "maxfev": 40 * z0.size,
            },
        )
        if out.fun < objective(z0, temps):
            z0 = out.x
        ps = parts(z0)
        worst = problem.worst(ps, temps)
        sampled = problem.sampled_worst(ps, temps)
        if worst.attenuation_db >= sampled - 0.005:
            break
        temps = sorted({*temps, worst.temperature})
    return parts(z0)


def split_ring(parts: Sequence[RingPart]) -> tuple[RingPart, ...]:
    """The same rings with the one of largest inertia split into two halves of its inertia
    and geometry factor: the same tuning ``g / J``, the same total width, the same dynamics
    (two equal absorbers at one station act as one of their summed J, k, c), one ring more."""
    k = int(np.argmax([p.inertia for p in parts]))
    half = replace(
        parts[k], inertia=0.5 * parts[k].inertia, geometry_factor=0.5 * parts[k].geometry_factor
    )
    return (*parts[:k], half, half, *parts[k + 1 :])


def _vector(parts: Sequence[RingPart]) -> np.ndarray:
    """:func:`_many_rings`' variables of ``parts``: each ring's log(g / J), then the log of
    each further ring's inertia relative to the first's."""
    j = np.array([p.inertia for p in parts])
    u = np.log(np.array([p.geometry_factor for p in parts]) / j)
    return np.concatenate([u, np.log(j[1:] / j[0])])


def worst_case_design(
    problem: WorstCaseProblem,
    material: Material,
    inertia: float,
    density: float,
    cons: RingConstraints,
    *,
    count: int = 1,
    starts: Sequence[float] = (),
) -> WorstCaseDesign:
    """The rings that maximise the worst-case attenuation (module docstring).

    Parameters
    ----------
    problem : the attenuation over temperature and host scatter.
    material : elastomer of the layers.
    inertia : J_a, the absorber's target inertia (all rings together). [kg m^2]
    density : rho of the ring metal. [kg/m^3]
    cons : the clearances (the rings' widths add up within ``max_width``).
    count : number of rings N (1-4).
    starts : geometry factors [m^3] to add to the single ring's grid (e.g. the
        design-temperature tuning), so that the result is never worse than they are.

    Returns
    -------
    WorstCaseDesign: the parts (one ring, or the N rings with J_a split), their continuous
    worst case (never below the best design with fewer rings: for N rings the searches for
    2, ..., N run in turn, each from the one before), whether J_a fits.
    """
    before = problem.evaluations
    single, feasible = _one_ring(problem, material, inertia, density, cons, starts)
    single_worst = problem.worst(single)
    parts, worst = single, single_worst
    # n rings hold what the single ring holds. Every n is searched from the best n - 1 rings
    # with one split in two (the same dynamics) and from equal splits around the single ring;
    # a search that ends below its n - 1 start keeps that start: n rings are never worse than
    # the best design with fewer
    for n in range(2, count + 1):
        found = _many_rings(
            problem, material, single[0].inertia, n, density, cons, single[0], parts
        )
        found_worst = problem.worst(found)
        if found_worst.attenuation_db >= worst.attenuation_db:
            parts, worst = found, found_worst
        else:
            parts = split_ring(parts)
    return WorstCaseDesign(
        parts, worst, feasible, problem.evaluations - before, single_worst.attenuation_db
    )
