"""Absorber optimisation on the full wheelset model: H-infinity, H2, loss factor, robust, joint.

Den Hartog's equal-peak rule (seed Eqs. 1-2) is exact only for an undamped single-mode host.
The functions here start from it and optimise the absorbers on the model as it is: every mode,
modal damping, the rigid-body mode and the other absorbers present, with the receptance engine
of :mod:`dvatool.model.receptance`. Each absorber's *target* is the band of its mode (physics.md §2)
in the rolling-direction receptance R at the response station. Criteria (all relative to the
wheelset without absorbers, so that several modes and hosts add up on one scale):

``"h-infinity"``
    the largest value of |R| in the band, edges included (the attenuation's definition), plus
    ``TIE_BREAK`` (0.1) times the largest resonance peak inside the band, which keeps the
    design well defined when a band edge (the skirt of a neighbouring mode) sets the maximum;
``"h2"``
    the integral of |R|^2 over the band, ``int |R|^2 d omega``;
``"loss-factor"``
    the H-infinity criterion with the damping tied to the stiffness by the material: the
    absorber's spring is a :class:`MaterialSpring` ``k*(omega) = law(omega, s)`` with one free
    scale s, so only the tuning is free (seed §3.4, physics.md §3). A constant loss factor eta,
    ``k_a (1 + j eta)`` (hysteretic) or ``c_a = eta k_a / omega_a`` (Voigt), and a viscoelastic
    ring's ``g G*(f, T)`` (:mod:`dvatool.ring.mounted`) are three such springs; :func:`material_design`
    tunes any of them and :func:`material_comparison` sets the result against the unconstrained
    optimum.

``frequency_scatter = delta`` makes any criterion robust: the host's torsional frequencies are
scaled together by s in [1 - delta, 1 + delta] (the wheelset's statistical scatter, seed §3.5)
and the worst s counts. Several absorbers are optimised one by one (each on its own mode, the
others present), then jointly (the sum of the targets' criteria) when ``joint``.

Numerics: Nelder-Mead in log-parameters (log k_a, log c_a; log s alone for a material
spring), bounded, from the equal-peak design; the band peak is found on a log grid spaced by
the smallest damping ratio present, every local maximum refined by vectorised successive
parabolic interpolation of log|R| in log omega (a dedicated, faster version of
:func:`dvatool.model.peaks.find_peak`). The optimised design is finally re-evaluated with the core's
peak finder.

References
----------
.. [1] O. Nishihara, T. Asami, "Closed-form solutions to the exact optimizations of dynamic
   vibration absorbers (minimizations of the maximum amplitude magnification factors)",
   J. Vib. Acoust. 124(4), 576-582, 2002. DOI: 10.1115/1.1500335
.. [2] G. B. Warburton, "Optimum absorber parameters for various combinations of response and
   excitation parameters", Earthquake Eng. Struct. Dyn. 10, 381-401, 1982.
   DOI: 10.1002/eqe.4290100304 (after S. H. Crandall, W. D. Mark, *Random Vibration in
   Mechanical Systems*, Academic Press, 1963).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from dvatool.design.absorber import Absorber, absorber_arrays, mode_attenuation
from dvatool.materials.spring import DampingModel, MaterialSpring, loss_factor_spring
from dvatool.model.peaks import band_edges, smallest_damping_ratio
from dvatool.model.receptance import Spring, absorber_compliance, host_receptance, woodbury_coupling
from dvatool.model.wheelset import TWO_PI, TorsionModel

Method = Literal["h-infinity", "h2", "loss-factor"]

SCATTER_SAMPLES = 5  # host frequency scalings used inside a robust optimisation
REPORT_SCATTER_SAMPLES = 9  # and for the reported worst case
TUNING_RANGE = 4.0  # k_a may move by this factor either way from equal peak (tuning x2)
DAMPING_RANGE = 50.0  # c_a likewise
_REFINE_STEPS = 3  # parabolic refinements of each grid maximum (step / 4 each)
_CANDIDATES = 3  # local maxima refined per band and host
TIE_BREAK = 0.1  # weight of the largest interior peak when a band edge sets the maximum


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
        (:func:`loss_factor_spring`).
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
# Band measures (peak, H2) on a batch of hosts
# --------------------------------------------------------------------------------------------


def scaled_model(model: TorsionModel, scale: float) -> TorsionModel:
    """The model with every natural frequency multiplied by ``scale`` (shapes, inertias and
    damping ratios unchanged): a stiffer or softer wheelset of the same design."""
    return replace(model, frequencies_hz=model.frequencies_hz * float(scale))


def scatter_scales(frequency_scatter: float, samples: int = SCATTER_SAMPLES) -> np.ndarray:
    """Host frequency scalings s spanning [1 - delta, 1 + delta] (just [1] for delta = 0)."""
    if frequency_scatter <= 0.0:
        return np.ones(1)
    return np.linspace(1.0 - frequency_scatter, 1.0 + frequency_scatter, samples)


@dataclass
class _Target:
    """One band (a targeted mode) evaluated on a batch of scaled hosts."""

    mode: int
    criterion: str
    scales: np.ndarray  # (n_s,)
    lo: np.ndarray  # (n_s,) band of each host [rad/s]
    hi: np.ndarray
    x: np.ndarray  # peak: (n_f,) log omega of the shared grid; h2: (n_s, n_f) nodes per host
    step: float  # grid spacing in log omega (peak)
    inband: np.ndarray  # (n_s, n_f) bool (peak)
    weights: np.ndarray  # (n_s, n_f) quadrature weights of int .. d omega (h2)
    host: list[tuple[np.ndarray, ...]]  # Woodbury blocks on the grid (h2: one per host)
    reference: np.ndarray = field(default_factory=lambda: np.ones(1))  # measure without absorbers


def _woodbury_two(h_rc, h_rd, h_dd, h_dc, comp) -> np.ndarray:
    """Direct receptance of :func:`dvatool.model.receptance.woodbury_coupling` for one response
    point and two absorbers, with the 2 x 2 inverse written out (the optimiser's inner loop).
    """
    a = h_dd[..., 0, 0] + comp[..., 0]
    d = h_dd[..., 1, 1] + comp[..., 1]
    b, c = h_dd[..., 0, 1], h_dd[..., 1, 0]
    u0, u1 = h_rd[..., 0, 0], h_rd[..., 0, 1]
    v0, v1 = h_dc[..., 0, 0], h_dc[..., 1, 0]
    det = a * d - b * c
    return h_rc[..., 0, 0] - (u0 * (d * v0 - b * v1) + u1 * (a * v1 - c * v0)) / det


Params = tuple[np.ndarray, ...]
"""Absorber parameters (k, c, eta[, scale]) of a :class:`_Problem`, arrays (n_abs,); a finite
scale s_i selects the material spring ``law_i(omega, s_i)`` of absorber i instead of its
(k, c, eta)."""


class _Problem:
    """Receptance at the response station for absorbers whose (k, c, eta) or material-spring
    scale change; ``springs`` are the fixed frequency-dependent springs of installed absorbers,
    ``laws`` the material springs of those being tuned (by absorber index)."""

    def __init__(
        self,
        model: TorsionModel,
        absorbers: Sequence[Absorber],
        station: str,
        springs: Sequence[Spring | None] | None = None,
        laws: dict[int, MaterialSpring] | None = None,
    ) -> None:
        self.model = model
        self.station = model.station_index(station)
        d, ja, ka, ca, eta = absorber_arrays(model, absorbers)
        self.stations = d
        self.inertia = ja
        self.stiffness, self.damping, self.loss = ka, ca, eta
        self.scale = np.full(len(d), np.nan)
        self.fixed: list[Spring | None] = list(springs) if springs else [None] * len(d)
        self.laws = dict(laws or {})
        self.evaluations = 0
        self._blocks: dict[tuple[int, ...], tuple[np.ndarray, ...]] = {}

    @property
    def params(self) -> Params:
        return self.stiffness, self.damping, self.loss, self.scale

    @params.setter
    def params(self, value: Params) -> None:
        self.stiffness, self.damping, self.loss, self.scale = value

    def springs(self, scale: np.ndarray | None) -> list[Spring | None] | None:
        """Frequency-dependent springs for ``scale`` (None where (k, c, eta) apply)."""
        out = list(self.fixed)
        for j, law in self.laws.items():
            if scale is not None and np.isfinite(scale[j]):
                out[j] = law.bound(scale[j])
        return out if any(s is not None for s in out) else None

    def _hosts(self, scales: np.ndarray) -> np.ndarray:
        return self.model.omega[None, :] * scales[:, None]

    def host_blocks(self, omega: np.ndarray, scales: np.ndarray) -> tuple[np.ndarray, ...]:
        """Host receptance blocks (rc, rd, dd, dc) of the Woodbury form, (n_s, n_f, ., .)."""
        pts = [self.station, *self.stations]
        h = host_receptance(self.model, omega, pts, pts, natural_omega=self._hosts(scales))
        return h[..., :1, :1], h[..., :1, 1:], h[..., 1:, 1:], h[..., 1:, :1]

    def response(
        self,
        omega: np.ndarray,
        scales: np.ndarray,
        params: Params | None,
        blocks: tuple[np.ndarray, ...] | None = None,
    ) -> np.ndarray:
        """|R| (n_s, n_f) at the response station [m/N]; ``params`` None: no absorbers."""
        h_rc, h_rd, h_dd, h_dc = blocks if blocks is not None else self.host_blocks(omega, scales)
        r2 = self.model.rolling_radius**2
        if params is None or not self.stations:
            return np.abs(r2 * h_rc[..., 0, 0])
        k, c, eta = params[:3]
        springs = self.springs(params[3] if len(params) > 3 else None)
        comp = absorber_compliance(omega, self.inertia, k, c, eta, springs=springs)
        if comp.shape[-1] == 2:
            return np.abs(r2 * _woodbury_two(h_rc, h_rd, h_dd, h_dc, comp))
        return np.abs(r2 * woodbury_coupling(h_rc, h_rd, h_dd, h_dc, comp)[..., 0, 0])

    # -- targets -------------------------------------------------------------------------------

    def target(
        self,
        mode: int,
        criterion: str,
        scales: np.ndarray,
        min_damping: float,
        band_hz: tuple[float, float] | None = None,
    ) -> _Target:
        if band_hz is None:
            lo0, hi0 = band_edges(self.model, mode)
        else:
            lo0, hi0 = TWO_PI * band_hz[0], TWO_PI * band_hz[1]
        lo, hi = lo0 * scales, hi0 * scales
        zeta = max(min_damping, 1e-4)
        if criterion == "h2":
            return self._h2_target(mode, scales, lo, hi, zeta)
        a, b = np.log(lo.min()), np.log(hi.max())
        n = int(np.clip(np.ceil((b - a) / (zeta / 2.0)), 200, 40_000)) + 1
        x = np.linspace(a, b, n)
        omega = np.exp(x)
        inband = (omega[None, :] >= lo[:, None] * (1 - 1e-12)) & (
            omega[None, :] <= hi[:, None] * (1 + 1e-12)
        )
        t = _Target(
            mode=mode,
            criterion=criterion,
            scales=scales,
            lo=lo,
            hi=hi,
            x=x,
            step=float(x[1] - x[0]),
            inband=inband,
            weights=np.zeros(0),
            host=[self.host_blocks(omega, scales)],
        )
        t.reference = self.measure(t, None)
        return t

    def _h2_target(
        self, mode: int, scales: np.ndarray, lo: np.ndarray, hi: np.ndarray, zeta: float
    ) -> _Target:
        """Gauss-Legendre panels (8 nodes, width zeta / 2 in log omega) over each host's band:
        the integrand is smooth, so the rule is exact to far below the optimiser's tolerance
        (a flat H2 optimum moves by sqrt of the quadrature error)."""
        nodes, gw = np.polynomial.legendre.leggauss(8)
        xs, ws, blocks = [], [], []
        for s_lo, s_hi, s in zip(lo, hi, scales, strict=True):
            a, b = np.log(s_lo), np.log(s_hi)
            panels = int(np.clip(np.ceil((b - a) / (zeta / 2.0)), 4, 5000))
            edges = np.linspace(a, b, panels + 1)
            half = 0.5 * (edges[1:] - edges[:-1])
            mid = 0.5 * (edges[1:] + edges[:-1])
            x = (mid[:, None] + half[:, None] * nodes[None, :]).reshape(-1)
            w = (half[:, None] * gw[None, :]).reshape(-1) * np.exp(x)  # d omega = omega dx
            xs.append(x)
            ws.append(w)
            blocks.append(self.host_blocks(np.exp(x), np.array([s])))
        t = _Target(
            mode=mode,
            criterion="h2",
            scales=scales,
            lo=lo,
            hi=hi,
            x=np.array(xs),
            step=0.0,
            inband=np.zeros(0, dtype=bool),
            weights=np.array(ws),
            host=blocks,
        )
        t.reference = self.measure(t, None)
        return t

    def measure(self, t: _Target, params: Params | None) -> np.ndarray:
        """Band maximum of |R| (edges included, physics.md §2) or sqrt of the band H2
        integral, for each host (n_s,)."""
        return self.measures(t, params)[0]

    def measures(self, t: _Target, params: Params | None) -> tuple[np.ndarray, np.ndarray]:
        """(band measure, largest interior peak) for each host; for H2 both are sqrt(int)."""
        return self.measures_all([t], params)[0]

    def measures_all(
        self, targets: Sequence[_Target], params: Params | None
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """:meth:`measures` of several targets; peak targets on the same hosts share their
        receptance evaluations (one call per refinement step for all of them)."""
        out: list[tuple[np.ndarray, np.ndarray] | None] = [None] * len(targets)
        groups: dict[bytes, list[int]] = {}
        for i, t in enumerate(targets):
            if t.criterion == "h2":
                out[i] = self._h2(t, params)
            else:
                groups.setdefault(t.scales.tobytes(), []).append(i)
        for idx in groups.values():
            for i, r in zip(idx, self._peak_group([targets[i] for i in idx], params), strict=True):
                out[i] = r
        return out  # type: ignore[return-value]

    def _h2(self, t: _Target, params) -> tuple[np.ndarray, np.ndarray]:
        h2 = np.array(
            [
                np.sum(w * self.response(np.exp(x), t.scales[i : i + 1], params, b)[0] ** 2)
                for i, (x, w, b) in enumerate(zip(t.x, t.weights, t.host, strict=True))
            ]
        )
        return np.sqrt(h2), np.sqrt(h2)

    def _group_blocks(self, ts: Sequence[_Target]) -> tuple[np.ndarray, ...]:
        key = tuple(id(t) for t in ts)
        if key not in self._blocks:
            self._blocks[key] = tuple(
                np.concatenate([t.host[0][b] for t in ts], axis=-3) for b in range(4)
            )
        return self._blocks[key]

    def _peak_group(
        self, ts: Sequence[_Target], params: Params | None
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Band maximum and largest interior peak of |R| for targets on the same hosts.

        A grid maximum that is a local maximum inside the band is refined by successive
        parabolic interpolation of log|R| in log omega (stencil +-h, h / 4 per step); the
        band maximum includes the edges (physics.md §2)."""
        scales = ts[0].scales
        mag_all = self.response(
            np.exp(np.concatenate([t.x for t in ts])), scales, params, self._group_blocks(ts)
        )
        bounds = np.cumsum([0] + [t.x.size for t in ts])
        band_max, cands = [], []
        for t, a, b in zip(ts, bounds[:-1], bounds[1:], strict=True):
            m = np.where(t.inband, mag_all[:, a:b], 0.0)
            band_max.append(m.max(axis=1))
            inner = t.inband[:, 1:-1] & t.inband[:, :-2] & t.inband[:, 2:]
            is_max = inner & (m[:, 1:-1] > m[:, :-2]) & (m[:, 1:-1] >= m[:, 2:])
            values = np.where(is_max, m[:, 1:-1], -1.0)
            order = np.argsort(-values, axis=1)[:, :_CANDIDATES]
            value = np.take_along_axis(values, order, axis=1)
            shape = value.shape
            cands.append(
                (
                    t.x[1:-1][order],
                    value,
                    np.broadcast_to(np.log(t.lo)[:, None], shape),
                    np.broadcast_to(np.log(t.hi)[:, None], shape),
                    np.full(shape, t.step),
                )
            )
        xc, value, lo, hi, h = (np.concatenate(c, axis=1) for c in zip(*cands, strict=True))
        valid = value > 0.0
        best = np.where(valid, value, 0.0)
        if np.any(valid):
            stencil = np.array([-1.0, 0.0, 1.0])
            for _ in range(_REFINE_STEPS):
                pts = np.clip(xc[..., None] + h[..., None] * stencil, lo[..., None], hi[..., None])
                y = self._own_host(scales, pts, params)
                ly = np.log(np.maximum(y, 1e-300))
                best = np.maximum(best, np.where(valid, y.max(axis=-1), 0.0))
                curv = ly[..., 0] - 2.0 * ly[..., 1] + ly[..., 2]
                with np.errstate(divide="ignore", invalid="ignore"):
                    shift = 0.5 * h * (ly[..., 0] - ly[..., 2]) / curv
                uphill = np.where(ly[..., 2] > ly[..., 0], h, -h)
                shift = np.where(curv < 0.0, np.clip(shift, -h, h), uphill)
                xc = np.clip(xc + shift, lo, hi)
                h = 0.25 * h
            y = self._own_host(scales, xc[..., None], params)[..., 0]
            best = np.maximum(best, np.where(valid, y, 0.0))
        out = []
        for k, peak_max in enumerate(band_max):
            part = slice(k * _CANDIDATES, (k + 1) * _CANDIDATES)
            has_peak = valid[:, part].any(axis=1)
            interior = np.where(has_peak, best[:, part].max(axis=1), peak_max)
            out.append((np.maximum(peak_max, interior), interior))
        return out

    def _own_host(self, scales: np.ndarray, pts: np.ndarray, params) -> np.ndarray:
        """|R| of host i at its own points pts[i] (n_s, ...) -> (n_s, ...)."""
        n_s = pts.shape[0]
        flat = np.exp(pts.reshape(-1))
        mag = self.response(flat, scales, params)  # (n_s, n_s * rest)
        mag = mag.reshape((n_s, n_s) + pts.shape[1:])
        return mag[np.arange(n_s), np.arange(n_s)]


# --------------------------------------------------------------------------------------------
# Free parameters
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Free:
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
        are not used while it is tuned (NaN; :meth:`_Problem.springs` takes its scale)."""
        if self.spring is not None:
            return np.nan, np.nan, np.nan, self.k0 * float(np.exp(z[0]))
        return self.k0 * float(np.exp(z[0])), self.c0 * float(np.exp(z[1])), 0.0, np.nan


def _apply_all(problem: _Problem, free: Sequence[_Free], z: np.ndarray) -> Params:
    params = tuple(p.copy() for p in problem.params)
    at = 0
    for f in free:
        for p, v in zip(params, f.apply(z[at : at + f.size]), strict=True):
            p[f.index] = v
        at += f.size
    return params


@dataclass(frozen=True)
class _Outcome:
    z: np.ndarray
    objective: float
    converged: bool
    evaluations: int
    message: str


def _minimise(
    problem: _Problem,
    free: Sequence[_Free],
    targets: Sequence[_Target],
    z0: np.ndarray,
    *,
    xatol: float,
    restarts: int = 1,
    first_step: float = 1.0,
) -> _Outcome:
    """Bounded Nelder-Mead in log-parameters on the sum of the targets' log measure ratios
    (each the worst over its hosts), restarted from its result to escape a collapsed simplex
    on the non-smooth minimax ridge."""
    from scipy.optimize import minimize

    bounds = [b for f in free for b in f.bounds()]
    steps = np.array([s for f in free for s in f.steps()])

    def objective(z: np.ndarray) -> float:
        problem.evaluations += 1
        total = 0.0
        measures = problem.measures_all(targets, _apply_all(problem, free, z))
        for t, (band, interior) in zip(targets, measures, strict=True):
            value = np.log(band / t.reference) + TIE_BREAK * np.log(interior / t.reference)
            total += float(np.max(value))
        return total if np.isfinite(total) else np.inf

    n = z0.size
    z = np.asarray(z0, dtype=float)
    start_evals = problem.evaluations
    converged = True
    message = ""
    value = objective(z)
    for attempt in range(restarts + 1):
        scale = first_step if attempt == 0 else 0.1 * first_step
        simplex = np.vstack([z, z + np.diag(steps * scale)])
        simplex = np.clip(simplex, [b[0] for b in bounds], [b[1] for b in bounds])
        res = minimize(
            objective,
            z,
            method="Nelder-Mead",
            bounds=bounds,
            options={
                "initial_simplex": simplex,
                "xatol": xatol,
                "fatol": 1e-10,
                "maxfev": 500 * n,
            },
        )
        moved = float(np.max(np.abs(res.x - z))) if attempt else np.inf
        if res.fun <= value:
            z, value = np.asarray(res.x, dtype=float), float(res.fun)
        converged = bool(res.success)
        message = str(res.message)
        if attempt and moved < 10 * xatol:
            break
    lows = np.array([b[0] for b in bounds])
    highs = np.array([b[1] for b in bounds])
    if np.any(np.isclose(z, lows, atol=1e-6)) or np.any(np.isclose(z, highs, atol=1e-6)):
        converged = False
        message = "a parameter reached its bound (tuning x/÷2, damping x/÷50 of equal peak)"
    return _Outcome(z, value, converged, problem.evaluations - start_evals, message)


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------


def _min_damping(model: TorsionModel, absorbers: Sequence[Absorber]) -> float:
    """The damping ratio that spaces the optimiser's peak grid: the optimiser may halve an
    absorber's damping, so the grid is kept fine enough for that."""
    halved = [0.5 * a.equivalent_damping_ratio for a in absorbers]
    return smallest_damping_ratio(model, halved, default=1e-3)


def _with_spring(absorber: Absorber, spring: MaterialSpring, scale: float) -> Absorber:
    """The absorber whose spring is ``spring`` of scale s: k_a, c_a, eta at its tuning."""
    k, c, eta = spring.absorber_parameters(scale, absorber.inertia)
    return replace(absorber, stiffness=float(k), damping=float(c), loss_factor=float(eta))


def optimise_absorbers(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    station: str,
    goals: Sequence[Goal | None],
    *,
    joint: bool = True,
    xatol: float = 1e-6,
    springs: Sequence[Spring | None] | None = None,
    compare_unconstrained: bool = True,
) -> list[Absorber]:
    """Optimise the absorbers that have a goal, on the full model, all absorbers present.

    Each absorber with a goal is optimised on its own mode's band, the others present at their
    latest values (one pass in order); with ``joint`` the free parameters of all of them are
    then polished together on the sum of their criteria. Absorbers whose goal is None keep
    their parameters. The inertias never change (they are set by lambda).

    A "loss-factor" goal tunes the scale s of the absorber's :class:`MaterialSpring` (the
    goal's ``spring``, or its constant loss factor): the material-constrained optimum. It
    starts from the s whose real stiffness at the starting tuning is the starting k_a.

    Parameters
    ----------
    model : the wheelset.
    absorbers : starting designs, normally equal peak (:func:`dvatool.design.absorber.equal_peak_design`).
    station : response station (name) where R is evaluated.
    goals : one :class:`Goal` (or None: keep as is) per absorber.
    joint : polish all optimised absorbers together after the one-by-one pass.
    xatol : Nelder-Mead tolerance on the log-parameters (relative tolerance on k_a, c_a). [-]
    springs : frequency-dependent springs of installed absorbers (one per absorber or None;
        e.g. a ring already designed), whose ``stiffness``/``damping`` are then their values at
        the tuning; ignored for absorbers with a "loss-factor" goal.
    compare_unconstrained : for "loss-factor" goals, also find the unconstrained optimum
        (:func:`material_comparison`).

    Returns
    -------
    list of Absorber, in input order; the optimised ones carry in ``extra``: ``objective``
    (the minimised measure, m/N for a peak, m^2/N^2 rad/s for H2; worst over the scatter),
    ``objective_db`` (20 log10 of it over the bare wheelset's), ``objective_equal_peak_db``,
    ``converged``, ``evaluations``, ``attenuation_db`` / ``attenuation_equal_peak_db`` /
    ``attenuation_gain_db`` (physics.md §2's attenuation of the absorber's mode, all absorbers
    installed), for "loss-factor" ``damping_model`` and (``compare_unconstrained``)
    ``loss_factor_given``, ``loss_factor_needed`` (2 zeta of the unconstrained H-infinity
    optimum), ``attenuation_unconstrained_db``, ``attenuation_lost_db``, and for a robust goal
    ``frequency_scatter``, ``attenuation_nominal_db``, ``attenuation_worst_db``,
    ``attenuation_worst_equal_peak_db``. A "loss-factor" absorber's stiffness, damping and
    loss factor are those of :meth:`MaterialSpring.absorber_parameters`.
    """
    if len(goals) != len(absorbers):
        raise ValueError("one goal (or None) per absorber")
    if springs is not None and len(springs) != len(absorbers):
        raise ValueError("one spring (or None) per absorber")
    reference = list(absorbers)
    chosen = [i for i, g in enumerate(goals) if g is not None]
    if not chosen:
        return reference
    laws: dict[int, MaterialSpring] = {}  # the material springs being tuned
    for i in chosen:
        law = goals[i].material_spring(reference[i].inertia)  # type: ignore[union-attr]
        if law is not None:
            laws[i] = law
    scale0 = {
        i: law.scale_for(reference[i].stiffness, TWO_PI * reference[i].tuned_frequency_hz)
        for i, law in laws.items()
    }
    current = [
        _with_spring(a, laws[i], scale0[i]) if i in laws else a for i, a in enumerate(reference)
    ]
    fixed = [None if springs is None or i in laws else springs[i] for i in range(len(reference))]
    zmin = _min_damping(model, reference)
    problem = _Problem(model, current, station, fixed, laws)
    for i, s0 in scale0.items():
        problem.scale[i] = s0
    free = {
        i: _Free(i, scale0[i], spring=laws[i])
        if i in laws
        else _Free(i, current[i].stiffness, max(current[i].damping, 1e-12))
        for i in chosen
    }
    z = {i: np.zeros(free[i].size) for i in chosen}
    targets: dict[int, _Target] = {}
    for i in chosen:
        g = goals[i]
        targets[i] = problem.target(
            current[i].mode, g.criterion, scatter_scales(g.frequency_scatter), zmin, g.band_hz
        )
    outcome: dict[int, _Outcome] = {}
    for i in chosen:
        out = _minimise(problem, [free[i]], [targets[i]], z[i], xatol=xatol)
        z[i] = out.z
        problem.params = _apply_all(problem, [free[i]], out.z)
        outcome[i] = out
    if joint and len(chosen) > 1:
        order = [free[i] for i in chosen]
        by_mode = {targets[i].mode: targets[i] for i in chosen}
        z0 = np.concatenate([z[i] for i in chosen])
        out = _minimise(problem, order, list(by_mode.values()), z0, xatol=xatol, first_step=0.25)
        problem.params = _apply_all(problem, order, out.z)
        at = 0
        for i in chosen:
            z[i] = out.z[at : at + free[i].size]
            at += free[i].size
            outcome[i] = replace(
                outcome[i],
                converged=outcome[i].converged and out.converged,
                evaluations=outcome[i].evaluations + out.evaluations,
                message=out.message if not out.converged else outcome[i].message,
            )
    final = [
        _with_spring(a, laws[i], problem.scale[i])
        if i in laws
        else replace(
            a,
            stiffness=float(problem.stiffness[i]),
            damping=float(problem.damping[i]),
            loss_factor=float(problem.loss[i]),
        )
        if i in free
        else a
        for i, a in enumerate(current)
    ]
    start_params = (
        np.array([a.stiffness for a in reference]),
        np.array([a.damping for a in reference]),
        np.array([a.loss_factor for a in reference]),
    )
    final_params = problem.params
    final_springs = problem.springs(problem.scale)
    start_springs = problem.springs(None)
    out_list = []
    for i, a in enumerate(final):
        if i not in free:
            out_list.append(a)
            continue
        g, t = goals[i], targets[i]
        m_final = problem.measure(t, final_params)
        m_start = problem.measure(t, start_params)
        worst = int(np.argmax(m_final / t.reference))
        power = 2.0 if g.criterion == "h2" else 1.0
        extra = {
            # peak criteria: |R| in m/N; h2: int |R|^2 d omega in (m/N)^2 rad/s
            ("objective_h2" if g.criterion == "h2" else "objective_peak"): float(
                m_final[worst] ** power
            ),
            "objective_db": float(20 * np.log10(np.max(m_final / t.reference))),
            "objective_equal_peak_db": float(20 * np.log10(np.max(m_start / t.reference))),
            "converged": outcome[i].converged,
            "evaluations": outcome[i].evaluations,
            "joint": bool(joint and len(chosen) > 1),
        }
        if not outcome[i].converged:
            extra["convergence_message"] = outcome[i].message
        extra.update(
            _attenuations(model, (reference, start_springs), (final, final_springs), i, station, g)
        )
        if i in laws:
            extra["damping_model"] = laws[i].model
            if compare_unconstrained:
                extra.update(
                    material_comparison(
                        model,
                        final,
                        i,
                        station,
                        springs=final_springs,
                        xatol=xatol,
                        min_damping=zmin,
                    )
                )
        out_list.append(replace(a, method=g.method, extra={**a.extra, **extra}))
    return out_list


_Installed = tuple[Sequence[Absorber], Sequence[Spring | None] | None]


def _attenuations(
    model: TorsionModel,
    start: _Installed,
    final: _Installed,
    i: int,
    station: str,
    goal: Goal,
) -> dict:
    """Attenuation of absorber i's mode with the ``final`` and the ``start`` designs (each the
    absorbers and their frequency-dependent springs)."""
    mode = final[0][i].mode
    att = mode_attenuation(model, final[0], mode, station, springs=final[1]).attenuation_db
    att0 = mode_attenuation(model, start[0], mode, station, springs=start[1]).attenuation_db
    out = {
        "attenuation_db": att,
        "attenuation_equal_peak_db": att0,
        "attenuation_gain_db": att - att0,
    }
    if goal.frequency_scatter > 0.0:
        scales = scatter_scales(goal.frequency_scatter, REPORT_SCATTER_SAMPLES)
        out.update(
            {
                "frequency_scatter": goal.frequency_scatter,
                "attenuation_nominal_db": att,
                "attenuation_worst_db": worst_case_attenuation(
                    model, final[0], mode, station, scales, springs=final[1]
                ),
                "attenuation_worst_equal_peak_db": worst_case_attenuation(
                    model, start[0], mode, station, scales, springs=start[1]
                ),
            }
        )
    return out


def worst_case_attenuation(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    mode: int,
    station: str,
    scales: np.ndarray,
    *,
    springs: Sequence[Spring | None] | None = None,
) -> float:
    """Smallest attenuation of ``mode`` (physics.md §2) over hosts whose natural frequencies
    are scaled by each of ``scales`` (the absorbers unchanged). [dB]"""
    return float(
        min(
            mode_attenuation(
                scaled_model(model, s), absorbers, mode, station, springs=springs
            ).attenuation_db
            for s in scales
        )
    )


def material_comparison(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    index: int,
    station: str,
    *,
    springs: Sequence[Spring | None] | None = None,
    xatol: float = 1e-6,
    min_damping: float | None = None,
) -> dict:
    """A material-constrained absorber against the unconstrained H-infinity optimum.

    ``absorbers[index]`` (its spring ``springs[index]``, or its own k_a (1 + j eta) + j omega
    c_a) is compared with the best free (k_a, c_a) of the same inertia, started from its
    tuning with the Kelvin-Voigt equivalent of its damping there; the other absorbers stay
    installed as given (physics.md §3: the equal-peak optimum needs eta = 2 zeta_opt).

    Parameters
    ----------
    model : the wheelset.
    absorbers : the absorbers as installed; ``absorbers[index]`` carries k_a and c_a at its
        tuning when it has a spring.
    index : the absorber to compare.
    station : response station.
    springs : frequency-dependent springs, one per absorber or None.
    xatol : Nelder-Mead tolerance of the unconstrained search. [-]
    min_damping : damping ratio that sets the peak grid (default: from the absorbers). [-]

    Returns
    -------
    dict: ``loss_factor_given`` (eta = Im k* / Re k* of the absorber at its tuning),
    ``loss_factor_needed`` (2 zeta of the unconstrained optimum), ``attenuation_unconstrained_db``
    (that optimum's attenuation of the absorber's mode), ``attenuation_lost_db`` (it minus the
    given absorber's). [-], [dB]
    """
    a = absorbers[index]
    springs = list(springs) if springs is not None else [None] * len(absorbers)
    omega_a = TWO_PI * a.tuned_frequency_hz
    spring = springs[index]
    kappa = complex(
        spring(np.array([omega_a]))[0]
        if spring is not None
        else a.stiffness * (1.0 + 1j * a.loss_factor) + 1j * omega_a * a.damping
    )
    seed = replace(a, damping=kappa.imag / omega_a, loss_factor=0.0)
    installed = [*absorbers[:index], seed, *absorbers[index + 1 :]]
    others = [*springs[:index], None, *springs[index + 1 :]]
    problem = _Problem(model, installed, station, others)
    free = _Free(index, seed.stiffness, seed.damping)
    zmin = _min_damping(model, installed) if min_damping is None else min_damping
    target = problem.target(a.mode, "peak", np.ones(1), zmin)
    out = _minimise(problem, [free], [target], np.zeros(2), xatol=xatol)
    k, c, _, _ = free.apply(out.z)
    best = replace(seed, stiffness=k, damping=c)
    installed[index] = best
    att_free = mode_attenuation(model, installed, a.mode, station, springs=others).attenuation_db
    att = mode_attenuation(model, absorbers, a.mode, station, springs=springs).attenuation_db
    return {
        "loss_factor_given": float(kappa.imag / kappa.real),
        "loss_factor_needed": float(2.0 * best.damping_ratio),
        "attenuation_unconstrained_db": float(att_free),
        "attenuation_lost_db": float(att_free - att),
    }


def optimise_absorber(
    model: TorsionModel,
    absorber: Absorber,
    station: str,
    goal: Goal,
    *,
    others: Sequence[Absorber] = (),
    xatol: float = 1e-6,
) -> Absorber:
    """Optimise one absorber (its equal-peak design) for ``goal``, ``others`` installed and
    kept fixed. See :func:`optimise_absorbers` for what ``extra`` holds."""
    designs = optimise_absorbers(
        model, [absorber, *others], station, [goal] + [None] * len(others), xatol=xatol
    )
    return designs[0]


def material_design(
    model: TorsionModel,
    absorber: Absorber,
    station: str,
    spring: MaterialSpring,
    *,
    others: Sequence[Absorber] = (),
    springs: Sequence[Spring | None] | None = None,
    frequency_scatter: float = 0.0,
    xatol: float = 1e-6,
    compare_unconstrained: bool = True,
) -> Absorber:
    """Material-constrained optimum: the best tuning of one absorber whose spring is
    ``k*(omega) = spring.law(omega, s)``.

    Only the scale s is free (seed §3.4: "stiffness and damping properties of viscoelastic
    materials cannot be chosen independently"); it minimises the largest peak of |R| in the
    mode's band with every other absorber installed, by the bounded search of
    :func:`optimise_absorbers` (s within a factor 4 of the start, which gives ``absorber``'s
    stiffness at its tuning). A constant loss factor (:func:`loss_factor_design`) and a
    viscoelastic ring (:mod:`dvatool.ring.run`) are both designed here.

    Parameters
    ----------
    model : the wheelset.
    absorber : the absorber (inertia, mode, station, starting stiffness: normally its
        equal-peak design).
    station : response station.
    spring : the material's spring law.
    others : other absorbers installed (kept fixed).
    springs : frequency-dependent springs of ``others`` (one per other absorber or None).
    frequency_scatter : robust design against this relative scatter of the host. [-]
    xatol : tolerance on log s. [-]
    compare_unconstrained : also report :func:`material_comparison`.

    Returns
    -------
    Absorber: k_a, c_a and eta at the tuning (:meth:`MaterialSpring.absorber_parameters`;
    the scale is ``spring.scale_for(k_a, omega_a)``), ``extra`` as in
    :func:`optimise_absorbers`.
    """
    goal = Goal("loss-factor", frequency_scatter=frequency_scatter, spring=spring)
    return optimise_absorbers(
        model,
        [absorber, *others],
        station,
        [goal] + [None] * len(others),
        xatol=xatol,
        springs=None if springs is None else [None, *springs],
        compare_unconstrained=compare_unconstrained,
    )[0]


def loss_factor_design(
    model: TorsionModel,
    absorber: Absorber,
    station: str,
    loss_factor: float,
    *,
    damping_model: DampingModel = "hysteretic",
    others: Sequence[Absorber] = (),
    frequency_scatter: float = 0.0,
) -> Absorber:
    """Best tuning of one absorber whose damping comes from a material of loss factor eta.

    :func:`material_design` with the spring ``k_a (1 + j eta)`` (hysteretic) or Kelvin-Voigt
    with ``c_a = eta k_a / omega_a`` (physics.md §3). ``absorber`` gives the inertia and the
    starting tuning (normally its equal-peak design).

    Parameters
    ----------
    model : the wheelset.
    absorber : the absorber (inertia, mode, station, starting stiffness).
    station : response station.
    loss_factor : eta of the material at the working frequency and temperature. [-]
    damping_model : "hysteretic" or "voigt".
    others : other absorbers installed (kept fixed).
    frequency_scatter : robust design against this relative scatter of the host. [-]

    Returns
    -------
    Absorber with ``extra`` as in :func:`optimise_absorbers`, including
    ``loss_factor_needed`` and ``attenuation_lost_db``.
    """
    spring = loss_factor_spring(loss_factor, damping_model, absorber.inertia)
    return material_design(
        model, absorber, station, spring, others=others, frequency_scatter=frequency_scatter
    )
