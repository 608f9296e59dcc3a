"""Bounded Nelder-Mead that asks for its candidate points in batches.

The same algorithm, step for step, as ``scipy.optimize.minimize(method="Nelder-Mead")``
(scipy 1.17, non-adaptive: reflection 1, expansion 2, contraction 1/2, shrink 1/2; every
vertex clipped to the bounds; convergence when the simplex spans at most ``xatol`` and its
values ``fatol``; at most ``maxfev`` evaluations), written as a generator: each iteration
yields the reflection, expansion and both contractions together (they depend only on the
centroid and the worst vertex) and then takes the branch Nelder-Mead takes, so a vectorised
objective pays one call per iteration instead of one to three (``speculate``). Only the points
the sequential algorithm would have evaluated count as evaluations, so the trajectory, the
result and the count are those of the sequential method for the same objective values.

:func:`drive` runs one search on a batched objective; :func:`drive_many` runs several
searches in lock-step, one objective call per round for all of them.
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Sequence
from dataclasses import dataclass

import numpy as np

SUCCESS = "Optimization terminated successfully."
# x = a xbar + b x_worst of reflection (rho = 1), expansion (chi = 2), outside and inside
# contraction (psi = 1/2), scipy's coefficients: (1 + rho), -rho; (1 + rho chi), -rho chi; ...
_COEF = np.array([[2.0, -1.0], [3.0, -2.0], [1.5, -0.5], [0.5, 0.5]])
MAXFEV = "Maximum number of function evaluations has been exceeded."
SPECULATE_ALL = (0, 1, 2, 3)


@dataclass(frozen=True)
class SimplexResult:
    """What :func:`nelder_mead` found: the best vertex, its value, whether it converged
    (else the evaluation budget ran out), the message and the evaluations counted."""

    x: np.ndarray
    fun: float
    success: bool
    message: str
    nfev: int


Search = Generator[np.ndarray, np.ndarray, SimplexResult]
"""A search: yields points (n_p, n) to evaluate, is sent their values (n_p,)."""


class _Budget(Exception):
    """The evaluation budget is spent (scipy's ``_MaxFuncCallError``)."""


def nelder_mead(
    simplex: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    *,
    xatol: float,
    fatol: float,
    maxfev: int,
    speculate: bool | Sequence[int] = True,
) -> Search:
    """Bounded Nelder-Mead from ``simplex`` (n + 1, n), a generator (module docstring);
    ``speculate`` False: each iteration asks for one point at a time, as the sequential
    method evaluates them (for searches run many at once, where the points cost more than
    the calls); a sequence: the candidates (0 reflection, 1 expansion, 2 outside, 3 inside
    contraction) asked for together at the start of each iteration, any other the iteration
    needs then alone."""
    ahead = list(SPECULATE_ALL if speculate is True else () if speculate is False else speculate)
    sim = np.asarray(simplex, dtype=float).copy()
    n = sim.shape[1]
    sim = np.where(sim > upper, 2 * upper - sim, sim)
    sim = np.clip(sim, lower, upper)
    calls = 0

    def take(values: np.ndarray, count: int) -> list[float]:
        """The first ``count`` of a batch's values, each counted; the budget as scipy's."""
        nonlocal calls
        out = []
        for v in values[:count]:
            if calls >= maxfev:
                raise _Budget
            calls += 1
            out.append(float(v))
        return out

    def value(
        i: int, cand: np.ndarray, known: dict[int, float]
    ) -> Generator[np.ndarray, np.ndarray, list[float]]:
        """Candidate i's value, counted; asked for alone when not evaluated ahead."""
        return take([known[i]] if i in known else (yield cand[i : i + 1]), 1)

    fsim = np.full(n + 1, np.inf)
    values = yield sim.copy()
    try:
        for k, v in enumerate(take(values, n + 1)):
            fsim[k] = v
    except _Budget:
        pass
    ind = np.argsort(fsim)
    sim, fsim = np.take(sim, ind, 0), np.take(fsim, ind, 0)
    ind = np.argsort(fsim)
    fsim, sim = np.take(fsim, ind, 0), np.take(sim, ind, 0)
    while calls < maxfev:
        if (
            np.max(np.ravel(np.abs(sim[1:] - sim[0]))) <= xatol
            and np.max(np.abs(fsim[0] - fsim[1:])) <= fatol
        ):
            break
        try:
            xbar = np.add.reduce(sim[:-1], 0) / n
            worst = sim[-1]
            # reflection, expansion, outside and inside contraction, each clipped to the bounds
            # np.minimum(np.maximum(x, lower), upper) is np.clip(x, lower, upper)
            cand = np.minimum(np.maximum(_COEF[:, :1] * xbar + _COEF[:, 1:] * worst, lower), upper)
            known = dict(zip(ahead, (yield cand[ahead]), strict=True)) if ahead else {}

            xr = cand[0]
            (fxr,) = yield from value(0, cand, known)
            doshrink = False
            if fxr < fsim[0]:
                xe = cand[1]
                (fxe,) = yield from value(1, cand, known)
                sim[-1], fsim[-1] = (xe, fxe) if fxe < fxr else (xr, fxr)
            elif fxr < fsim[-2]:
                sim[-1], fsim[-1] = xr, fxr
            else:
                if fxr < fsim[-1]:
                    xc = cand[2]
                    (fxc,) = yield from value(2, cand, known)
                    if fxc <= fxr:
                        sim[-1], fsim[-1] = xc, fxc
                    else:
                        doshrink = True
                else:
                    xcc = cand[3]
                    (fxcc,) = yield from value(3, cand, known)
                    if fxcc < fsim[-1]:
                        sim[-1], fsim[-1] = xcc, fxcc
                    else:
                        doshrink = True
                if doshrink:
                    old = sim.copy()
                    for j in range(1, n + 1):
                        sim[j] = np.clip(sim[0] + 0.5 * (sim[j] - sim[0]), lower, upper)
                    shrunk = yield sim[1:].copy()
                    for j in range(1, n + 1):
                        try:
                            (fsim[j],) = take(shrunk[j - 1 :], 1)
                        except _Budget:
                            sim[j + 1 :] = old[j + 1 :]  # scipy moves a vertex, then evaluates
                            raise
        except _Budget:
            pass
        ind = np.argsort(fsim)
        sim, fsim = np.take(sim, ind, 0), np.take(fsim, ind, 0)
    ok = calls < maxfev
    return SimplexResult(sim[0].copy(), float(np.min(fsim)), ok, SUCCESS if ok else MAXFEV, calls)


def drive(search: Generator, objective: Callable[[np.ndarray], np.ndarray]):
    """Run ``search`` (any generator yielding point batches) on the batched ``objective``
    (points (n_p, n) -> values (n_p,)); its return value."""
    try:
        points = next(search)
        while True:
            points = search.send(objective(points))
    except StopIteration as stop:
        return stop.value


def drive_many(
    searches: Sequence[Generator],
    objective: Callable[[list[tuple[int, np.ndarray]]], list[np.ndarray]],
) -> list:
    """Run several searches in lock-step: each round, every running search's pending points
    go to one ``objective`` call (a list of (search index, points) -> their values, in
    order); the return values of the searches, in order."""
    out: list = [None] * len(searches)
    pending: dict[int, np.ndarray] = {}
    for i, s in enumerate(searches):
        try:
            pending[i] = next(s)
        except StopIteration as stop:
            out[i] = stop.value
    while pending:
        items = list(pending.items())
        values = objective(items)
        pending = {}
        for (i, _), v in zip(items, values, strict=True):
            try:
                pending[i] = searches[i].send(v)
            except StopIteration as stop:
                out[i] = stop.value
    return out
