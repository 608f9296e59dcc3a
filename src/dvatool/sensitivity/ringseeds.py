"""Pole predictions of a ring study at several temperatures (:mod:`dvatool.model.fastpeak`).

The fast peak finder of a ring study tracks the poles of each design with its ring springs
frozen at their own tuning (constant k_a, c_a), by Newton's method from a linear prediction
around the nominal design (:class:`~dvatool.model.fastpeak.PoleSeeds`). The elastomer's
G*(f, T) changes steeply with temperature (the WLF shift), so far from the design temperature
that prediction is off by several half-bandwidths: Newton needs more steps, and for some
designs the tracking is not conclusive and the eigenproblem is solved instead. Here the
nominal design frozen at its own tuning at temperatures ``T_0 + k step`` gets its exact poles
(tracked from the neighbouring temperature's prediction, so every temperature has the same
poles in the same order) and their derivatives (:func:`~dvatool.model.poles.pole_jacobian`),
and each design is predicted from the nearest of them in its frozen ring stiffness and
damping. The poles are found as before (converged by Newton on the full receptance, the
eigenproblem where that is not conclusive): only the starting points are better.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field, replace

import numpy as np

from dvatool.model.design_batch import DesignBatch, PeakSystem, design_vector
from dvatool.model.fastpeak import PoleSeeds
from dvatool.model.poles import own_tuning_batch, pole_jacobian, track_poles

TEMPERATURE_STEP = 20.0  # degC between the temperatures whose poles are known
MAX_STEPS = 6  # at most this many steps either side of the design temperature


@dataclass(frozen=True)
class _Point:
    """The nominal design frozen at its own tuning at one temperature: its design vector (q,),
    poles (m,) [rad/s] and their derivatives (q, m)."""

    vector: np.ndarray
    poles: np.ndarray
    jacobian: np.ndarray


@dataclass
class RingSeeds:
    """The nominal design's poles at ``T_0 + k TEMPERATURE_STEP``, found when a batch first
    needs them (:meth:`for_batch`).

    Parameters
    ----------
    system : the study's system (its ring springs).
    nominal : the one-row nominal batch at the design temperature T_0.
    base : the study's seeds at T_0 (:func:`~dvatool.model.fastpeak.pole_seeds`).
    """

    system: PeakSystem
    nominal: DesignBatch
    base: PoleSeeds
    _points: dict[int, _Point | None] = field(default_factory=dict, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def __post_init__(self) -> None:
        self._points[0] = _Point(self.base.vector, self.base.poles, self.base.jacobian)
        self._rings = [a for a, s in enumerate(self.system.springs) if s is not None]
        self._t0 = float(self.nominal.temperature[0, 0])

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state.pop("_lock")  # a lock does not pickle (a study sent to another process)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._lock = threading.Lock()

    def for_batch(self, temperature: np.ndarray) -> PoleSeeds:
        """Seeds that predict each design of a batch with ring ``temperature`` (n, 1) [degC]
        from the nearest known temperature (those the batch spans found first)."""
        t = np.asarray(temperature, dtype=float)
        k = np.rint((t - self._t0) / TEMPERATURE_STEP)
        lo = int(max(np.min(k), -MAX_STEPS)) if t.size else 0
        hi = int(min(np.max(k), MAX_STEPS)) if t.size else 0
        with self._lock:
            for step in range(1, max(-lo, hi) + 1):
                for side in (-1, 1):
                    if lo <= side * step <= hi:
                        self._extend(side * step)
            points = [p for p in self._points.values() if p is not None]
        if len(points) == 1:
            return self.base
        rings = self._ring_columns()
        differ = [np.flatnonzero(p.vector != self.base.vector) for p in points]
        return _NearestSeeds(
            self.base.poles,
            self.base.vector,
            self.base.jacobian,
            self.base.offsets,
            points=tuple(points),
            columns=rings,
            moved=np.union1d(rings, np.concatenate(differ)).astype(int),
        )

    def _ring_columns(self) -> np.ndarray:
        """Indices into the design vector of the ring absorbers' k_a and c_a."""
        n_abs = self.system.n_absorbers
        return np.array([b * n_abs + a for b in (1, 2) for a in self._rings], dtype=int)

    def _extend(self, k: int) -> None:
        """The poles at step ``k``, tracked from the prediction of step ``k - sign(k)`` (none
        where that neighbour is not known or the tracking is not conclusive)."""
        if k in self._points:
            return
        before = self._points.get(k - int(np.sign(k)))
        if before is None:
            self._points[k] = None
            return
        nominal = replace(self.nominal, temperature=np.array([[self._t0 + k * TEMPERATURE_STEP]]))
        frozen = own_tuning_batch(self.system, nominal)
        x = design_vector(frozen)[0]
        start = before.poles + (x - before.vector) @ before.jacobian
        plain = replace(self.system, springs=())
        with np.errstate(all="ignore"):
            poles, ok = track_poles(plain, frozen, start[None, :], iterations=40, tol=1e-10)
            ok &= np.all(np.abs(poles - start) <= 0.1 * np.abs(start), axis=1)
        if not ok[0]:
            self._points[k] = None
            return
        self._points[k] = _Point(x, poles[0], pole_jacobian(plain, frozen, poles[0]))


@dataclass(frozen=True)
class _NearestSeeds(PoleSeeds):
    """:class:`~dvatool.model.fastpeak.PoleSeeds` whose prediction of each design starts
    from the known temperature nearest to it in the frozen rings' log k_a and log c_a."""

    points: tuple[_Point, ...] = ()
    columns: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))  # k_a, c_a
    moved: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))  # points differ

    def predict(self, batch: DesignBatch) -> np.ndarray:
        used, dx = self._changes(batch)  # the columns that differ from the base (T_0) point
        cols = np.union1d(used, self.moved).astype(int)
        moved = np.zeros((len(batch), cols.size))
        moved[:, np.searchsorted(cols, used)] = dx
        x = self.vector[cols] + moved  # (n, len(cols)): every other column is the base's
        at = np.searchsorted(cols, self.columns)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            own = np.log(np.abs(x[:, at]))
            known = np.log(np.abs(np.array([p.vector[self.columns] for p in self.points])))
            distance = np.sum((own[:, None, :] - known[None, :, :]) ** 2, axis=2)
        nearest = np.argmin(np.where(np.isfinite(distance), distance, np.inf), axis=1)
        out = np.empty((len(batch), self.poles.size), dtype=complex)
        for j, p in enumerate(self.points):
            rows = np.flatnonzero(nearest == j)
            if rows.size:
                out[rows] = p.poles + (x[rows] - p.vector[cols]) @ p.jacobian[cols]
        return out

    def predict_peaks(self, batch: DesignBatch) -> np.ndarray | None:
        return None
