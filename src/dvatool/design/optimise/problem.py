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
from dvatool.design.optimise import stack
from dvatool.materials.spring import MaterialSpring
from dvatool.model.peaks import band_edges, smallest_damping_ratio
from dvatool.model.receptance import Spring, host_receptance, woodbury_coupling
from dvatool.model.wheelset import TWO_PI, TorsionModel

SCATTER_SAMPLES = 5  # host frequency scalings used inside a robust optimisation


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
        self._pairs: np.ndarray | None = None
        self._stacks: dict[tuple[int, ...], stack.Stack] = {}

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
        None: no absorbers. One design: :meth:`magnitudes` of a batch of one."""
        return self.magnitudes(omega, scales, _batch(params), blocks)[0]

    def magnitudes(
        self,
        omega: np.ndarray,
        scales: np.ndarray,
        params: Params | None,
        blocks: tuple[np.ndarray, ...] | None = None,
    ) -> np.ndarray:
        """|R| (n_b, n_r n_s, n_f) for a batch of designs, ``params`` arrays (n_b, n_abs)
        [m/N]; None: no absorbers (n_b = 1)."""
        h_rc, h_rd, h_dd, h_dc = blocks if blocks is not None else self.host_blocks(omega, scales)
        r2 = self.model.rolling_radius**2
        if params is None or not self.stations:
            r = (r2 * h_rc[..., 0, 0])[None]
        else:
            comp = self.compliance(omega[None], params)[:, None, None]  # (n_b, 1, 1, n_f, n_abs)
            if comp.shape[-1] == 2:
                r = r2 * _woodbury_two(h_rc, h_rd, h_dd, h_dc, comp)
            else:
                r = r2 * woodbury_coupling(h_rc, h_rd, h_dd, h_dc, comp)[..., 0, 0]
        return np.abs(r.reshape(r.shape[:1] + (-1,) + r.shape[3:]))

    def compliance(self, omega: np.ndarray, params: Params) -> np.ndarray:
        """The absorbers' ``1 / Z`` (:func:`dvatool.model.receptance.absorber_compliance`) at
        frequencies ``omega`` (n_w, ...) [rad/s] for a batch of designs (arrays (n_b, n_abs),
        n_w 1 or n_b): (n_b, ..., n_abs), complex [rad/(N m)]. Fixed springs and the
        material springs of finite scales replace kappa."""
        k, c, eta = (np.asarray(p, dtype=float) for p in params[:3])
        n_b = k.shape[0]
        shape = (n_b,) + (1,) * (omega.ndim - 1) + (-1,)
        w = omega[..., None]
        kappa = k.reshape(shape) * (1.0 + 1j * eta.reshape(shape)) + 1j * w * c.reshape(shape)
        kappa = np.broadcast_to(kappa, (n_b,) + omega.shape[1:] + k.shape[-1:]).copy()
        for j, spring in enumerate(self.fixed):
            if spring is not None:
                for b in range(n_b):
                    wb = omega[b if omega.shape[0] > 1 else 0]
                    kappa[b, ..., j] = spring(wb.reshape(-1)).reshape(wb.shape)
        scale = params[3] if len(params) > 3 else None
        if scale is not None:
            for j, law in self.laws.items():
                for b in range(n_b):
                    if np.isfinite(scale[b, j]):
                        wb = omega[b if omega.shape[0] > 1 else 0]
                        kappa[b, ..., j] = law.bound(scale[b, j])(wb.reshape(-1)).reshape(wb.shape)
        return 1.0 / kappa - 1.0 / (w**2 * self.inertia)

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
        """:meth:`measures` of several targets for one design."""
        return [(m[0], mx[0]) for m, mx in self.measures_batch(targets, _batch(params))]

    def measures_batch(
        self, targets: Sequence[Target], params: Params | None
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """(measure, band maximum) (n_b, n_h) of several targets for a batch of designs
        (``params`` arrays (n_b, n_abs); None: no absorbers, n_b = 1); peak targets on the
        same hosts share their receptance evaluations (one call per refinement step for all
        of them and all designs)."""
        out: list[tuple[np.ndarray, np.ndarray] | None] = [None] * len(targets)
        groups: dict[bytes, list[int]] = {}
        for i, t in enumerate(targets):
            if t.criterion == "h2":
                out[i] = _h2_measure(self, t, params)
            else:
                groups.setdefault(t.scales.tobytes(), []).append(i)
        for idx in groups.values():
            st = self.peak_stack([targets[i] for i in idx])
            found = stack.measures(st, None if params is None else tuple(p[None] for p in params))
            for i, (value, band_max) in zip(idx, found, strict=True):
                out[i] = (value[0], band_max[0])
        return out  # type: ignore[return-value]

    def peak_stack(self, ts: Sequence[Target]) -> stack.Stack:
        """The one-member :class:`~dvatool.design.optimise.stack.Stack` of peak targets on the
        same hosts (cached)."""
        key = tuple(id(t) for t in ts)
        if key not in self._stacks:
            self._stacks[key] = stack.stack_of([(self, ts)])
        return self._stacks[key]

    def objective(self, targets: Sequence[Target], params: Params) -> float:
        """The search's criterion: over the targets, the sum of the worst host's (station's,
        scaled host's) ``log(measure / reference)``; inf if not finite."""
        return float(self.objectives(targets, _batch(params))[0])

    def objectives(self, targets: Sequence[Target], params: Params) -> np.ndarray:
        """:meth:`objective` of a batch of designs (``params`` arrays (n_b, n_abs)): (n_b,)."""
        self.evaluations += int(np.shape(params[0])[0])
        total = np.zeros(np.shape(params[0])[0])
        for t, value in zip(targets, self._values(targets, params), strict=True):
            total = total + np.max(np.log(value / t.reference), axis=-1)
        return np.where(np.isfinite(total), total, np.inf)

    def _values(self, targets: Sequence[Target], params: Params) -> list[np.ndarray]:
        """The measures (n_b, n_h) of :meth:`measures_batch` alone (no band maxima), peak
        targets by :func:`~dvatool.design.optimise.stack.peak_values`."""
        out: list[np.ndarray | None] = [None] * len(targets)
        groups: dict[bytes, list[int]] = {}
        for i, t in enumerate(targets):
            if t.criterion == "h2":
                out[i] = _h2_measure(self, t, params)[0]
            else:
                groups.setdefault(t.scales.tobytes(), []).append(i)
        for idx in groups.values():
            st = self.peak_stack([targets[i] for i in idx])
            found = stack.peak_values(st, tuple(p[None] for p in params))
            for i, value in zip(idx, found, strict=True):
                out[i] = value[0]
        return out  # type: ignore[return-value]

    def group_blocks(self, ts: Sequence[Target]) -> tuple[np.ndarray, ...]:
        """The host blocks of peak targets on the same hosts, joined along frequency (cached)."""
        key = tuple(id(t) for t in ts)
        if key not in self._blocks:
            self._blocks[key] = tuple(
                np.concatenate([t.host[0][b] for t in ts], axis=-3) for b in range(4)
            )
        return self._blocks[key]

    def pair_weights(self) -> np.ndarray:
        """(n_r, n_modes, 1 + n_abs + n_abs^2): per response station r, the modal weights
        ``phi_k(x) phi_k(y) / mu_k`` of (r, r), (d, r) for each absorber and (d, e)."""
        if self._pairs is None:
            phi, mu = self.model.shapes, self.model.modal_inertias
            pd = phi[self.stations, :]  # (n_abs, n_modes)
            dd = (pd[:, None, :] * pd[None, :, :]).reshape(-1, phi.shape[1])
            self._pairs = np.stack(
                [
                    np.concatenate([phi[r][None] ** 2, pd * phi[r][None], dd]).T / mu[:, None]
                    for r in self.responses
                ]
            )
        return self._pairs


def _batch(params: Params | None) -> Params | None:
    """One design's parameters (arrays (n_abs,)) as a batch of one (arrays (1, n_abs))."""
    return None if params is None else tuple(np.asarray(p, dtype=float)[None] for p in params)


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
    """sqrt of the band H2 integral for each design and host (station-major), (n_b, n_h),
    twice (measure and band maximum)."""
    h2 = np.stack(
        [
            np.sum(w * problem.magnitudes(np.exp(x), t.scales[i : i + 1], params, b) ** 2, axis=-1)
            for i, (x, w, b) in enumerate(zip(t.x, t.weights, t.host, strict=True))
        ],
        axis=-1,
    )  # (n_b, n_r, n_s)
    h2 = h2.reshape(h2.shape[0], -1)
    return np.sqrt(h2), np.sqrt(h2)
