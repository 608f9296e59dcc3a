"""The optimisers' objective: band measures of |R| at the response stations (physics.md §2).

An :class:`OptimisationProblem` holds the wheelset, the absorbers (their parameters change
during a search) and the host receptance blocks of the Woodbury form on each target's grid, so
that one evaluation of a design is one compliance per absorber and one small solve per
frequency. A :class:`Target` is the band of one absorber's mode on a batch of *hosts*: every
response station times every host whose natural frequencies are scaled together (a robust
design's scatter, seed §3.5), station-major. Its measure is

- peak (h-infinity, loss-factor): the resonance peak of |R| (physics.md §2: the highest local
  maximum inside the band, a band edge only when there is none), found on a log grid spaced
  by the smallest damping ratio present, every local maximum refined by vectorised successive
  parabolic interpolation of log|R| in log omega (a dedicated, faster version of
  :func:`dvatool.model.peaks.band_peaks`);
- h2: ``sqrt(int |R|^2 d omega)`` over the band by Gauss-Legendre panels.

:meth:`OptimisationProblem.objective` adds up the targets' log measure ratios, each the worst
over its hosts (stations and scatter), relative to the wheelset without absorbers so that
several modes, stations and hosts add up on one scale. An undamped targeted mode has no finite
peak without absorbers: its reference is 1 m/N.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from dvatool.design.absorber import Absorber, absorber_arrays, stations_of
from dvatool.materials.spring import MaterialSpring
from dvatool.model.peaks import band_edges, smallest_damping_ratio
from dvatool.model.receptance import Spring, absorber_compliance, host_receptance, woodbury_coupling
from dvatool.model.wheelset import TWO_PI, TorsionModel

SCATTER_SAMPLES = 5  # host frequency scalings used inside a robust optimisation
REFINE_STEPS = 3  # parabolic refinements of each grid maximum (step / 4 each)
CANDIDATES = 3  # local maxima refined per band and host


# --------------------------------------------------------------------------------------------
# Hosts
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


def grid_damping(model: TorsionModel, absorbers: Sequence[Absorber]) -> float:
    """The damping ratio that spaces the optimiser's peak grid
    (:func:`dvatool.model.peaks.smallest_damping_ratio`): the optimiser may halve an absorber's
    damping, so the grid is kept fine enough for that. [-]"""
    halved = [0.5 * a.equivalent_damping_ratio for a in absorbers]
    return smallest_damping_ratio(model, halved, default=1e-3)


# --------------------------------------------------------------------------------------------
# Targets and the problem
# --------------------------------------------------------------------------------------------


@dataclass
class Target:
    """One band (a targeted mode) evaluated on a batch of hosts: n_h = n_r x n_s, every
    response station (n_r) times every scaled host (n_s), station-major."""

    mode: int
    criterion: str
    scales: np.ndarray  # (n_s,)
    lo: np.ndarray  # peak: (n_h,) band of each host [rad/s]; h2: (n_s,)
    hi: np.ndarray
    x: np.ndarray  # peak: (n_f,) log omega of the shared grid; h2: (n_s, n_f) nodes per host
    step: float  # grid spacing in log omega (peak)
    inband: np.ndarray  # (n_h, n_f) bool (peak)
    weights: np.ndarray  # (n_s, n_f) quadrature weights of int .. d omega (h2)
    host: list[tuple[np.ndarray, ...]]  # Woodbury blocks on the grid (h2: one per scale)
    reference: np.ndarray = field(default_factory=lambda: np.ones(1))  # (n_h,) without absorbers


Params = tuple[np.ndarray, ...]
"""Absorber parameters (k, c, eta[, scale]) of an :class:`OptimisationProblem`, arrays
(n_abs,); a finite scale s_i selects the material spring ``law_i(omega, s_i)`` of absorber i
instead of its (k, c, eta)."""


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


class OptimisationProblem:
    """Receptance at the response stations for absorbers whose (k, c, eta) or material-spring
    scale change; ``station`` is one response station or several (each is a host of every
    target); ``springs`` are the fixed frequency-dependent springs of installed absorbers,
    ``laws`` the material springs of those being tuned (by absorber index)."""

    def __init__(
        self,
        model: TorsionModel,
        absorbers: Sequence[Absorber],
        station: str | Sequence[str],
        springs: Sequence[Spring | None] | None = None,
        laws: dict[int, MaterialSpring] | None = None,
    ) -> None:
        self.model = model
        self.responses = [model.station_index(s) for s in stations_of(station)]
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

    def host_blocks(self, omega: np.ndarray, scales: np.ndarray) -> tuple[np.ndarray, ...]:
        """Host receptance blocks (rc, rd, dd, dc) of the Woodbury form, (n_r, n_s, n_f, ., .)."""
        n_r = len(self.responses)
        pts = [*self.responses, *self.stations]
        hosts = self.model.omega[None, :] * scales[:, None]
        h = host_receptance(self.model, omega, pts, pts, natural_omega=hosts)
        rc = np.stack([h[..., r : r + 1, r : r + 1] for r in range(n_r)])
        rd = np.stack([h[..., r : r + 1, n_r:] for r in range(n_r)])
        dc = np.stack([h[..., n_r:, r : r + 1] for r in range(n_r)])
        dd = h[..., n_r:, n_r:]
        return rc, rd, np.broadcast_to(dd[None], (n_r, *dd.shape)), dc

    def response(
        self,
        omega: np.ndarray,
        scales: np.ndarray,
        params: Params | None,
        blocks: tuple[np.ndarray, ...] | None = None,
    ) -> np.ndarray:
        """|R| (n_r n_s, n_f) at the response stations (station-major) [m/N]; ``params``
        None: no absorbers."""
        h_rc, h_rd, h_dd, h_dc = blocks if blocks is not None else self.host_blocks(omega, scales)
        r2 = self.model.rolling_radius**2
        if params is None or not self.stations:
            r = r2 * h_rc[..., 0, 0]
        else:
            k, c, eta = params[:3]
            springs = self.springs(params[3] if len(params) > 3 else None)
            comp = absorber_compliance(omega, self.inertia, k, c, eta, springs=springs)
            if comp.shape[-1] == 2:
                r = r2 * _woodbury_two(h_rc, h_rd, h_dd, h_dc, comp)
            else:
                r = r2 * woodbury_coupling(h_rc, h_rd, h_dd, h_dc, comp)[..., 0, 0]
        return np.abs(r.reshape((-1,) + r.shape[2:]))

    def target(
        self,
        mode: int,
        criterion: str,
        scales: np.ndarray,
        min_damping: float,
        band_hz: tuple[float, float] | None = None,
    ) -> Target:
        """The band of ``mode`` (or ``band_hz`` [Hz]) on the hosts scaled by ``scales``, its
        grid or quadrature spaced by ``min_damping`` [-] (at least 1e-4), with its measure
        without absorbers as the reference."""
        if band_hz is None:
            lo0, hi0 = band_edges(self.model, mode)
        else:
            lo0, hi0 = TWO_PI * band_hz[0], TWO_PI * band_hz[1]
        lo, hi = lo0 * scales, hi0 * scales
        zeta = max(min_damping, 1e-4)
        if criterion == "h2":
            t = _h2_target(self, mode, scales, lo, hi, zeta)
        else:
            n_r = len(self.responses)
            t = _peak_target(
                self, mode, criterion, scales, np.tile(lo, n_r), np.tile(hi, n_r), zeta
            )
        undamped = self.model.damping_ratios[self.model.mode_position(mode)] <= 0.0
        # an undamped mode's peak without absorbers is unbounded: 1 m/N is the reference
        t.reference = np.ones(n_hosts(self, t)) if undamped else self.measure(t, None)
        return t

    def measure(self, t: Target, params: Params | None) -> np.ndarray:
        """Resonance peak of |R| (physics.md §2) or sqrt of the band H2 integral, for each
        host (n_h,)."""
        return self.measures(t, params)[0]

    def measures(self, t: Target, params: Params | None) -> tuple[np.ndarray, np.ndarray]:
        """(measure, band maximum of |R| with the edges) for each host; for H2 both are
        sqrt(int)."""
        return self.measures_all([t], params)[0]

    def measures_all(
        self, targets: Sequence[Target], params: Params | None
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """:meth:`measures` of several targets; peak targets on the same hosts share their
        receptance evaluations (one call per refinement step for all of them)."""
        out: list[tuple[np.ndarray, np.ndarray] | None] = [None] * len(targets)
        groups: dict[bytes, list[int]] = {}
        for i, t in enumerate(targets):
            if t.criterion == "h2":
                out[i] = _h2_measure(self, t, params)
            else:
                groups.setdefault(t.scales.tobytes(), []).append(i)
        for idx in groups.values():
            group = [targets[i] for i in idx]
            for i, r in zip(idx, _peak_measures(self, group, params), strict=True):
                out[i] = r
        return out  # type: ignore[return-value]

    def objective(self, targets: Sequence[Target], params: Params) -> float:
        """The search's criterion: over the targets, the sum of the worst host's (station's,
        scaled host's) ``log(measure / reference)``; inf if not finite."""
        self.evaluations += 1
        total = 0.0
        for t, (value, _) in zip(targets, self.measures_all(targets, params), strict=True):
            total += float(np.max(np.log(value / t.reference)))
        return total if np.isfinite(total) else np.inf

    def group_blocks(self, ts: Sequence[Target]) -> tuple[np.ndarray, ...]:
        """The host blocks of peak targets on the same hosts, joined along frequency (cached)."""
        key = tuple(id(t) for t in ts)
        if key not in self._blocks:
            self._blocks[key] = tuple(
                np.concatenate([t.host[0][b] for t in ts], axis=-3) for b in range(4)
            )
        return self._blocks[key]

    def own_host(self, scales: np.ndarray, pts: np.ndarray, params: Params | None) -> np.ndarray:
        """|R| of host i at its own points pts[i] (n_h, ...) -> (n_h, ...)."""
        n_h = pts.shape[0]
        flat = np.exp(pts.reshape(-1))
        mag = self.response(flat, scales, params)  # (n_h, n_h * rest)
        mag = mag.reshape((n_h, n_h) + pts.shape[1:])
        return mag[np.arange(n_h), np.arange(n_h)]


def n_hosts(problem: OptimisationProblem, t: Target) -> int:
    """Hosts of a target: response stations x scaled hosts."""
    return len(problem.responses) * t.scales.size


# --------------------------------------------------------------------------------------------
# Band measures
# --------------------------------------------------------------------------------------------


def _peak_target(
    problem: OptimisationProblem,
    mode: int,
    criterion: str,
    scales: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    zeta: float,
) -> Target:
    """One log grid over every host's band, spaced by zeta / 2 in log omega (200 to 40,000
    points), each host's band marked on it."""
    a, b = np.log(lo.min()), np.log(hi.max())
    n = int(np.clip(np.ceil((b - a) / (zeta / 2.0)), 200, 40_000)) + 1
    x = np.linspace(a, b, n)
    omega = np.exp(x)
    inband = (omega[None, :] >= lo[:, None] * (1 - 1e-12)) & (
        omega[None, :] <= hi[:, None] * (1 + 1e-12)
    )
    return Target(
        mode=mode,
        criterion=criterion,
        scales=scales,
        lo=lo,
        hi=hi,
        x=x,
        step=float(x[1] - x[0]),
        inband=inband,
        weights=np.zeros(0),
        host=[problem.host_blocks(omega, scales)],
    )


def _h2_target(
    problem: OptimisationProblem,
    mode: int,
    scales: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    zeta: float,
) -> Target:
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
        blocks.append(problem.host_blocks(np.exp(x), np.array([s])))
    return Target(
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


def _h2_measure(
    problem: OptimisationProblem, t: Target, params: Params | None
) -> tuple[np.ndarray, np.ndarray]:
    """sqrt of the band H2 integral for each host (station-major), twice (measure and band
    maximum)."""
    h2 = np.array(
        [
            np.sum(w * problem.response(np.exp(x), t.scales[i : i + 1], params, b) ** 2, axis=-1)
            for i, (x, w, b) in enumerate(zip(t.x, t.weights, t.host, strict=True))
        ]
    )  # (n_s, n_r)
    h2 = h2.T.reshape(-1)
    return np.sqrt(h2), np.sqrt(h2)


def _peak_measures(
    problem: OptimisationProblem, ts: Sequence[Target], params: Params | None
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Resonance peak and band maximum of |R| for targets on the same hosts.

    A grid maximum that is a local maximum inside the band is refined by successive
    parabolic interpolation of log|R| in log omega (:func:`_refine_peaks`); the resonance peak
    is the largest of them, the band maximum (edges included) where there is none
    (physics.md §2)."""
    scales = ts[0].scales
    mag_all = problem.response(
        np.exp(np.concatenate([t.x for t in ts])), scales, params, problem.group_blocks(ts)
    )
    bounds = np.cumsum([0] + [t.x.size for t in ts])
    band_max, cands = [], []
    for t, a, b in zip(ts, bounds[:-1], bounds[1:], strict=True):
        m = np.where(t.inband, mag_all[:, a:b], 0.0)
        band_max.append(m.max(axis=1))
        cands.append(_grid_candidates(t, m))
    xc, value, lo, hi, h = (np.concatenate(c, axis=1) for c in zip(*cands, strict=True))
    valid = value > 0.0
    best = np.where(valid, value, 0.0)
    if np.any(valid):
        best = _refine_peaks(problem, scales, params, xc, valid, best, lo, hi, h)
    out = []
    for k, peak_max in enumerate(band_max):
        part = slice(k * CANDIDATES, (k + 1) * CANDIDATES)
        has_peak = valid[:, part].any(axis=1)
        interior = np.where(has_peak, best[:, part].max(axis=1), peak_max)
        out.append((interior, np.maximum(peak_max, interior)))
    return out


def _grid_candidates(t: Target, m: np.ndarray) -> tuple[np.ndarray, ...]:
    """The ``CANDIDATES`` largest interior local maxima of |R| on the grid (``m``, zero out of
    band) for each host: (log omega, value (-1: none), log lo, log hi, step), (n_s, CANDIDATES).
    """
    inner = t.inband[:, 1:-1] & t.inband[:, :-2] & t.inband[:, 2:]
    is_max = inner & (m[:, 1:-1] > m[:, :-2]) & (m[:, 1:-1] >= m[:, 2:])
    values = np.where(is_max, m[:, 1:-1], -1.0)
    order = np.argsort(-values, axis=1)[:, :CANDIDATES]
    value = np.take_along_axis(values, order, axis=1)
    shape = value.shape
    return (
        t.x[1:-1][order],
        value,
        np.broadcast_to(np.log(t.lo)[:, None], shape),
        np.broadcast_to(np.log(t.hi)[:, None], shape),
        np.full(shape, t.step),
    )


def _refine_peaks(
    problem: OptimisationProblem,
    scales: np.ndarray,
    params: Params | None,
    xc: np.ndarray,
    valid: np.ndarray,
    best: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    h: np.ndarray,
) -> np.ndarray:
    """Successive parabolic interpolation of log|R| in log omega from the grid maxima ``xc``
    (stencil +-h, h / 4 per step, kept inside each band); the largest |R| seen at each
    candidate."""
    stencil = np.array([-1.0, 0.0, 1.0])
    for _ in range(REFINE_STEPS):
        pts = np.clip(xc[..., None] + h[..., None] * stencil, lo[..., None], hi[..., None])
        y = problem.own_host(scales, pts, params)
        ly = np.log(np.maximum(y, 1e-300))
        best = np.maximum(best, np.where(valid, y.max(axis=-1), 0.0))
        curv = ly[..., 0] - 2.0 * ly[..., 1] + ly[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            shift = 0.5 * h * (ly[..., 0] - ly[..., 2]) / curv
        uphill = np.where(ly[..., 2] > ly[..., 0], h, -h)
        shift = np.where(curv < 0.0, np.clip(shift, -h, h), uphill)
        xc = np.clip(xc + shift, lo, hi)
        h = 0.25 * h
    y = problem.own_host(scales, xc[..., None], params)[..., 0]
    return np.maximum(best, np.where(valid, y, 0.0))
