"""The batched Nelder-Mead (design.optimise.simplex) is scipy's bounded Nelder-Mead step for step.

Identity: for the same objective, ``nelder_mead`` (candidates asked for together, or one at a
time) gives scipy.optimize.minimize(method="Nelder-Mead", bounds=..., initial_simplex=...)'s
x, fun, nfev, success and message exactly (scipy 1.17 algorithm, non-adaptive).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from dvatool.design.optimise.simplex import drive, drive_many, nelder_mead


def rosenbrock(x):
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


def minimax(x):  # non-smooth, like the H-infinity objective
    return float(max(abs(x[0] - 0.3) + 0.1 * x[1] ** 2, abs(x[1] + 0.2) - 0.5 * x[0]))


def batched(f):
    return lambda points: np.array([f(p) for p in points])


def scipy_nm(f, simplex, lower, upper, xatol, fatol, maxfev):
    return minimize(
        f,
        simplex[0],
        method="Nelder-Mead",
        bounds=list(zip(lower, upper, strict=True)),
        options={"initial_simplex": simplex, "xatol": xatol, "fatol": fatol, "maxfev": maxfev},
    )


CASES = [
    (rosenbrock, np.array([[-1.0, 1.5], [-0.9, 1.5], [-1.0, 1.7]]), 1e-8, 1e-10, 1000),
    (rosenbrock, np.array([[-1.0, 1.5], [-0.9, 1.5], [-1.0, 1.7]]), 1e-8, 1e-10, 37),  # budget
    (minimax, np.array([[0.0, 0.0], [0.3, 0.0], [0.0, 0.3]]), 1e-6, 1e-10, 1000),
    (minimax, np.array([[1.9, 1.9], [2.0, 1.9], [1.9, 2.0]]), 1e-6, 1e-10, 1000),  # bounds
]


@pytest.mark.parametrize("speculate", [True, False, (0,), (0, 3), (0, 2, 3), (3, 0, 1)])
@pytest.mark.parametrize(("f", "simplex", "xatol", "fatol", "maxfev"), CASES)
def test_same_as_scipy(f, simplex, xatol, fatol, maxfev, speculate):
    lower, upper = np.array([-2.0, -2.0]), np.array([2.0, 2.0])
    ref = scipy_nm(f, simplex, lower, upper, xatol, fatol, maxfev)
    nm = nelder_mead(
        simplex, lower, upper, xatol=xatol, fatol=fatol, maxfev=maxfev, speculate=speculate
    )
    res = drive(nm, batched(f))
    assert np.array_equal(res.x, ref.x)
    assert res.fun == ref.fun
    assert res.nfev == ref.nfev
    assert res.success == ref.success
    assert res.message == ref.message


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
    st.floats(0.01, 0.5),
    st.integers(5, 300),
)
def test_same_as_scipy_random_starts(start, step, maxfev):
    x0 = np.array(start)
    simplex = np.vstack([x0, x0 + step * np.eye(3)])
    lower, upper = -np.ones(3), np.ones(3)  # a start near a bound: vertices reflected inside

    def f(x):
        return rosenbrock(x) + abs(x[2] - 0.1)

    ref = scipy_nm(f, simplex, lower, upper, 1e-7, 1e-10, maxfev)
    res = drive(
        nelder_mead(simplex, lower, upper, xatol=1e-7, fatol=1e-10, maxfev=maxfev), batched(f)
    )
    assert np.array_equal(res.x, ref.x) and res.nfev == ref.nfev and res.fun == ref.fun


def test_drive_many_is_each_search_alone():
    """Lock-step searches give what each gives alone, whatever the others ask for."""
    lower, upper = np.array([-2.0, -2.0]), np.array([2.0, 2.0])
    searches = [
        (rosenbrock, CASES[0][1], True),
        (minimax, CASES[2][1], False),
        (minimax, CASES[3][1], True),
    ]

    def start(f, simplex, speculate):
        return nelder_mead(
            simplex, lower, upper, xatol=1e-8, fatol=1e-10, maxfev=400, speculate=speculate
        )

    alone = [drive(start(*s), batched(s[0])) for s in searches]
    calls = []

    def objective(items):
        calls.append(len(items))
        return [batched(searches[i][0])(points) for i, points in items]

    together = drive_many([start(*s) for s in searches], objective)
    for a, b in zip(alone, together, strict=True):
        assert np.array_equal(a.x, b.x) and a.nfev == b.nfev and a.fun == b.fun
    assert max(calls) == len(searches)
    assert len(calls) < sum(a.nfev for a in alone)
