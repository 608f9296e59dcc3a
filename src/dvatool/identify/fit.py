"""Identification from driving-point receptances: host modes, then absorbers (docs/measurements.md).

Host model at the measured station d (physics.md §1 with m_k = mu_k / phi_k(d)², the effective
inertia; residual terms for what lies outside the band):

    H(omega) = -L / omega² + U / (1 - omega² / omega_u²)
               + sum_k 1 / (m_k (omega_k² - omega² + 2 j zeta_k omega_k omega))

L [1/(kg m²)] is the mass line of the rigid-body motion and the modes below the band (1 / J_0
for a free wheelset); U [rad/(N m)] the static compliance of the modes above it, and omega_u
(above the band, infinite allowed) lets that compliance grow towards them as one undamped
residual mode does (exact for a single mode above the band, but for its damping). With absorbers
at d (physics.md §2, Woodbury with one station): ``H' = 1 / (1 / H + sum_i Z_i)``.

Both fits are nonlinear least squares (:func:`scipy.optimize.least_squares`) on the complex
relative error ``(H_model - H_meas) / |H_meas|`` (real and imaginary parts), in logarithmic
parameters (positive by construction), from peak-picking starts. Standard uncertainties are the
linearised ones, ``cov = s² (J^T J)^-1`` with ``s² = RSS / (2 n_freq - n_par)``, propagated to
derived values by their gradients; an absorber's include the host's uncertainty
(``G cov_host G^T``, ``G = -(J_a^T J_a)^-1 J_a^T J_host``, the host held at its estimate).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from dvatool.identify.lscf import StabilisationDiagram, StablePole, stabilisation, stable_poles
from dvatool.model.wheelset import TWO_PI

MAX_MODES = 8  # at most this many stable poles are tried by the automatic mode count
MAX_ORDER = 30  # the stabilisation diagram's largest denominator order
# a mode is significant when its modal compliance 1/m stands this many standard uncertainties
# from zero: sd(ln m) < 1 / SIGNIFICANT (a noise bump fitted as a "mode" has a compliance
# within its own uncertainty of zero)
SIGNIFICANT = 2.0
TOL = 1e-12  # least_squares ftol, xtol, gtol: noise-free data come back to round-off


class IdentificationError(Exception):
    """The data do not support the requested identification (a one-line reason)."""


# --------------------------------------------------------------------------------------------
# Models
# --------------------------------------------------------------------------------------------


def modal_receptance(
    omega: np.ndarray,
    natural_omega: np.ndarray,
    damping_ratio: np.ndarray,
    effective_inertia: np.ndarray,
    lower_residual: float,
    upper_residual: float,
    upper_curvature: float = 0.0,
) -> np.ndarray:
    """Driving-point receptance of the host model above (module docstring). [rad/(N m)]

    Parameters
    ----------
    omega : (n_freq,). [rad/s]
    natural_omega, damping_ratio, effective_inertia : (n_modes,). [rad/s], [-], [kg m^2]
    lower_residual : L, the mass-line coefficient of ``-L / omega²``. [1/(kg m^2)]
    upper_residual : U, the static compliance. [rad/(N m)]
    upper_curvature : 1 / omega_u², 0 for a constant compliance. [s^2/rad^2]
    """
    w = np.asarray(omega, dtype=float)
    d = natural_omega**2 - w[:, None] ** 2 + 2j * damping_ratio * natural_omega * w[:, None]
    upper = upper_residual / (1.0 - upper_curvature * w**2)
    return (1.0 / (effective_inertia * d)).sum(axis=1) - lower_residual / w**2 + upper


def absorber_stiffness(
    omega: np.ndarray, inertia: np.ndarray, stiffness: np.ndarray, damping: np.ndarray
) -> np.ndarray:
    """Each absorber's dynamic stiffness seen from the axle, summed over absorbers. [N m/rad]

    ``Z = -omega² J_a (k_a + j omega c_a) / (k_a + j omega c_a - omega² J_a)`` (physics.md §2).
    """
    w = np.asarray(omega, dtype=float)[:, None]
    kappa = stiffness + 1j * w * damping
    return (-(w**2) * inertia * kappa / (kappa - w**2 * inertia)).sum(axis=1)


def with_absorbers(host: np.ndarray, dynamic_stiffness: np.ndarray) -> np.ndarray:
    """Driving-point receptance with absorbers at the same station, ``1 / (1/H + Z)``."""
    return host / (1.0 + host * dynamic_stiffness)


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HostFit:
    """Identified host at one station: modes, residual terms, their covariance (SI, Hz).

    ``covariance`` is over (f_1, zeta_1, m_1, f_2, ..., L, U, 1/omega_u²) in those units;
    ``parameters`` and ``parameter_covariance`` are the fit's own (ln omega, ln zeta, ln m per
    mode, then L, U and 1/omega_u² divided by ``scales``).
    """

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    effective_inertia: np.ndarray
    lower_residual: float
    upper_residual: float
    upper_curvature: float  # 1 / omega_u^2 [s^2/rad^2]
    covariance: np.ndarray
    parameters: np.ndarray
    parameter_covariance: np.ndarray
    scales: tuple[float, float, float]
    residual_db_rms: float
    candidates: int  # stable poles found in the band (stabilisation diagram)
    criterion: dict[int, float] = field(default_factory=dict)  # mode count -> BIC
    quality: FitQuality | None = None
    diagram: StabilisationDiagram | None = None
    poles: tuple[StablePole, ...] = ()  # the stable poles, most orders first
    unused: tuple[StablePole, ...] = ()  # stable poles not in the chosen model
    in_band: np.ndarray | None = None  # bool per mode: inside the measured band

    @property
    def n_band(self) -> int:
        """The number of modes inside the measured band (the identified ones)."""
        return int(self.band_index.size)

    @property
    def band_index(self) -> np.ndarray:
        """Positions of the modes inside the measured band (mode k of the band, from 1, is
        ``band_index[k - 1]``); the others are out-of-band modes of the model, not
        identified."""
        if self.in_band is None:
            return np.arange(self.n_modes)
        return np.flatnonzero(self.in_band)

    @property
    def n_modes(self) -> int:
        return int(self.frequency_hz.size)

    def uncertainty(self) -> np.ndarray:
        """Standard uncertainties, (n_modes, 3) for (f [Hz], zeta [-], m [kg m^2])."""
        s = np.sqrt(np.clip(np.diag(self.covariance), 0.0, None))
        return s[: 3 * self.n_modes].reshape(-1, 3)

    def residual_uncertainty(self) -> tuple[float, float]:
        """Standard uncertainties of L [1/(kg m^2)] and U [rad/(N m)]."""
        s = np.sqrt(np.clip(np.diag(self.covariance), 0.0, None))
        return float(s[-3]), float(s[-2])

    def curvature_uncertainty(self) -> float:
        """Standard uncertainty of 1/omega_u². [s^2/rad^2]"""
        return float(np.sqrt(max(self.covariance[-1, -1], 0.0)))

    def receptance(self, omega: np.ndarray) -> np.ndarray:
        """The identified host's driving-point receptance. [rad/(N m)]"""
        return host_from_parameters(omega, self.parameters, self.scales)


@dataclass(frozen=True)
class AbsorberFit:
    """Identified absorbers (arrays over absorbers) with standard uncertainties (SI, Hz)."""

    names: tuple[str, ...]
    inertia: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    inertia_given: np.ndarray  # bool: held at the config's value
    covariance: np.ndarray  # over (J_1, k_1, c_1, J_2, ...), host uncertainty included
    residual_db_rms: dict[str, float]  # per measurement

    @property
    def tuned_frequency_hz(self) -> np.ndarray:
        return np.sqrt(self.stiffness / self.inertia) / TWO_PI

    @property
    def damping_ratio(self) -> np.ndarray:
        """``c_a / (2 sqrt(k_a J_a))``. [-]"""
        return self.damping / (2.0 * np.sqrt(self.stiffness * self.inertia))

    def uncertainty(self) -> np.ndarray:
        """(n_abs, 5): standard uncertainties of J, k, c, f_a [Hz], zeta_a."""
        out = np.zeros((len(self.names), 5))
        for i in range(len(self.names)):
            c = self.covariance[3 * i : 3 * i + 3, 3 * i : 3 * i + 3]
            x = np.array([self.inertia[i], self.stiffness[i], self.damping[i]])
            # relative gradients (log) of f_a = sqrt(k/J)/2pi and zeta = c / (2 sqrt(kJ))
            g_f = np.array([-0.5, 0.5, 0.0]) / x * self.tuned_frequency_hz[i]
            g_z = np.array([-0.5, -0.5, 1.0]) / x * self.damping_ratio[i]
            out[i, :3] = np.sqrt(np.clip(np.diag(c), 0.0, None))
            out[i, 3] = np.sqrt(max(g_f @ c @ g_f, 0.0))
            out[i, 4] = np.sqrt(max(g_z @ c @ g_z, 0.0))
        return out


def db_rms(model: np.ndarray, measured: np.ndarray) -> float:
    """Root mean square of ``20 log10 |model / measured|``. [dB]"""
    return float(np.sqrt(np.mean((20.0 * np.log10(np.abs(model / measured))) ** 2)))


# --------------------------------------------------------------------------------------------
# Fit quality: the residual against a noise floor estimated without the model
# --------------------------------------------------------------------------------------------

QUALITY_RATIO = 2.0  # residual / noise above this: the model misses something
QUALITY_FLOOR_DB = 0.02  # a residual below this [dB rms] is good whatever the noise estimate


def noise_db(magnitude_db: np.ndarray) -> float:
    """Model-free estimate of the scatter of a log-magnitude curve: the median absolute
    deviation of its second differences, as a standard deviation (1.4826 MAD), over sqrt(6)
    (a second difference of white noise has 6 times its variance). Smooth curvature (a peak
    a few points wide) touches few points and does not move a median. [dB]"""
    d2 = np.diff(magnitude_db, 2)
    return float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / np.sqrt(6.0))


@dataclass(frozen=True)
class FitQuality:
    """A fit's residual [dB rms] against the data's own noise floor [dB rms] (:func:`noise_db`
    of 20 log10 |H|) and their ratio; ``poor`` when the ratio exceeds :data:`QUALITY_RATIO`
    and the residual :data:`QUALITY_FLOOR_DB`: the model then misses something the noise does
    not explain, and the standard uncertainties (noise only) do not cover the model error."""

    residual_db_rms: float
    noise_db_rms: float
    ratio: float
    worst_frequency_hz: float  # centre of the 5 % of the band where the residual is largest

    @property
    def poor(self) -> bool:
        return self.ratio > QUALITY_RATIO and self.residual_db_rms > QUALITY_FLOOR_DB

    def record(self) -> dict[str, float | bool]:
        return {
            "residual_db_rms": self.residual_db_rms,
            "noise_db_rms": self.noise_db_rms,
            "ratio": self.ratio,
            "poor": self.poor,
        }


def fit_quality(frequency_hz: np.ndarray, model: np.ndarray, measured: np.ndarray) -> FitQuality:
    """:class:`FitQuality` of ``model`` against ``measured`` (complex, same frequencies)."""
    err = 20.0 * np.log10(np.abs(model / measured))
    residual = float(np.sqrt(np.mean(err**2)))
    noise = noise_db(20.0 * np.log10(np.abs(measured)))
    width = max(3, err.size // 20)
    local = np.convolve(err**2, np.ones(width) / width, mode="same")
    worst = float(np.asarray(frequency_hz)[int(np.argmax(local))])
    ratio = residual / noise if noise > 0 else (np.inf if residual > 0 else 1.0)
    return FitQuality(residual, noise, float(ratio), worst)


# --------------------------------------------------------------------------------------------
# Host fit
# --------------------------------------------------------------------------------------------


def host_from_parameters(
    omega: np.ndarray, p: np.ndarray, scales: tuple[float, float, float]
) -> np.ndarray:
    """Host receptance from the fit's parameter vector (see :class:`HostFit`). [rad/(N m)]"""
    n = (p.size - 3) // 3
    x = p[: 3 * n].reshape(n, 3)
    return modal_receptance(
        omega,
        np.exp(x[:, 0]),
        np.exp(x[:, 1]),
        np.exp(x[:, 2]),
        p[-3] * scales[0],
        p[-2] * scales[1],
        p[-1] * scales[2],
    )


def _host_jacobian(
    omega: np.ndarray, p: np.ndarray, scales: tuple[float, float, float], weight: np.ndarray
) -> np.ndarray:
    n = (p.size - 3) // 3
    x = p[: 3 * n].reshape(n, 3)
    wk, zk, mk = np.exp(x[:, 0]), np.exp(x[:, 1]), np.exp(x[:, 2])
    w = omega[:, None]
    d = wk**2 - w**2 + 2j * zk * wk * w
    q = 1.0 / (mk * d)
    cols = np.empty((omega.size, p.size), dtype=complex)
    cols[:, 0 : 3 * n : 3] = -q / d * (2.0 * wk**2 + 2j * zk * wk * w)
    cols[:, 1 : 3 * n : 3] = -q / d * (2j * zk * wk * w)
    cols[:, 2 : 3 * n : 3] = -q
    growth = 1.0 / (1.0 - p[-1] * scales[2] * omega**2)
    cols[:, -3] = -scales[0] / omega**2
    cols[:, -2] = scales[1] * growth
    cols[:, -1] = p[-2] * scales[1] * scales[2] * omega**2 * growth**2
    cols *= weight[:, None]
    return np.concatenate([cols.real, cols.imag])


def _stack(z: np.ndarray) -> np.ndarray:
    return np.concatenate([z.real, z.imag])


UPPER_LIMIT = 0.95  # omega_u >= omega_max / sqrt(0.95): the residual mode stays above the band


def lsfd(
    omega: np.ndarray,
    measured: np.ndarray,
    weight: np.ndarray,
    natural_omega: np.ndarray,
    damping_ratio: np.ndarray,
    scales: tuple[float, float, float],
) -> np.ndarray:
    """Least-squares frequency-domain residues for given poles (linear least squares): the
    real coefficients ``(1/m_1, ..., 1/m_n, L / scales[0], U / scales[1])`` of the host model
    (module docstring, omega_u infinite), weighted by ``weight`` (1/|H| for relative errors)."""
    w = omega[:, None]
    modes = 1.0 / (natural_omega**2 - w**2 + 2j * damping_ratio * natural_omega * w)
    basis = np.column_stack(
        [modes, -scales[0] / omega**2, np.full(omega.size, scales[1], dtype=complex)]
    )
    a = _stack(basis * weight[:, None])
    b = _stack(measured * weight)
    return np.linalg.lstsq(a, b, rcond=None)[0]


def _scales(omega: np.ndarray, measured: np.ndarray) -> tuple[float, float, float]:
    return (
        float(np.abs(measured[0]) * omega[0] ** 2),
        float(np.abs(measured[-1])),
        float(1.0 / omega[-1] ** 2),
    )


def _fit_host_once(
    omega: np.ndarray,
    measured: np.ndarray,
    starts: Sequence[tuple[float, float]],
    extra_weight: np.ndarray | None = None,
) -> tuple[np.ndarray, tuple[float, float, float], float, np.ndarray]:
    """One least-squares fit from the poles ``starts`` = [(f [Hz], zeta)], residues by
    :func:`lsfd`; returns parameters, scales, RSS and the final Jacobian.

    Raises :class:`IdentificationError` when a residue 1/m_k comes out <= 0 (not a mode of a
    driving point: the pole is spurious or belongs to another mode)."""
    extra = np.ones(omega.size) if extra_weight is None else extra_weight
    weight = extra / np.abs(measured)
    starts = sorted(starts)
    wk = np.array([TWO_PI * f for f, _ in starts])
    zk = np.array([z for _, z in starts])
    scales = _scales(omega, measured)
    coef = lsfd(omega, measured, weight, wk, zk, scales)
    inv_m = coef[: wk.size]
    if np.any(inv_m <= 0):
        bad = [f"{f:.5g} Hz" for (f, _), c in zip(starts, inv_m, strict=True) if c <= 0]
        raise IdentificationError(
            "the stable pole(s) at " + ", ".join(bad) + " have a negative modal compliance at "
            "this driving point (not a mode of it)"
        )
    p0 = np.concatenate(
        [np.column_stack([np.log(wk), np.log(zk), -np.log(inv_m)]).ravel(), coef[wk.size :], [0.0]]
    )
    lower = np.full(p0.size, -np.inf)
    upper = np.full(p0.size, np.inf)
    lower[-1], upper[-1] = 0.0, UPPER_LIMIT
    # a mode stays within a factor 2 of the band and below critical damping
    n = wk.size
    lower[0 : 3 * n : 3], upper[0 : 3 * n : 3] = np.log(omega[0] / 2), np.log(2 * omega[-1])
    lower[1 : 3 * n : 3], upper[1 : 3 * n : 3] = np.log(1e-6), 0.0
    p0[: 3 * n] = np.clip(p0[: 3 * n], lower[: 3 * n] + 1e-9, upper[: 3 * n] - 1e-9)

    def residual(p: np.ndarray) -> np.ndarray:
        return _stack((host_from_parameters(omega, p, scales) - measured) * weight)

    def jacobian(p: np.ndarray) -> np.ndarray:
        return _host_jacobian(omega, p, scales, weight)

    options = dict(
        jac=jacobian,
        bounds=(lower, upper),
        method="trf",
        x_scale="jac",
        ftol=TOL,
        xtol=TOL,
        gtol=TOL,
        max_nfev=200,
    )
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        sol = least_squares(residual, p0, **options)
        # reweight by the model, not the noisy data: weights 1/|H_meas| favour the points where
        # the noise lowered |H| and bias the peaks low (a 2-3 sigma bias of m at 5 % noise)
        weight = extra / np.abs(host_from_parameters(omega, sol.x, scales))
        sol = least_squares(residual, sol.x, **options)
    fk = np.sort(np.exp(sol.x[0 : 3 * n : 3]))
    zk_fit = np.exp(sol.x[1 : 3 * n : 3])
    if fk.size > 1 and np.any(np.diff(fk) / fk[1:] < 0.5 * np.max(zk_fit)):
        raise IdentificationError(
            "two modes converged within a quarter of a half-power bandwidth of each other (one "
            f"mode fitted twice) from the poles at {', '.join(f'{f:.5g} Hz' for f, _ in starts)}"
        )
    if not np.all(np.isfinite(sol.x)) or not np.all(np.isfinite(sol.fun)):
        raise IdentificationError(
            "the least-squares fit diverged from the stabilisation diagram's poles at "
            + ", ".join(f"{f:.5g} Hz" for f, _ in starts)
        )
    return sol.x, scales, float(sol.fun @ sol.fun), sol.jac


def _covariance(jac: np.ndarray, rss: float) -> np.ndarray:
    """``s² (J^T J)^-1`` with ``s² = RSS / (rows - columns)`` (pseudo-inverse by SVD)."""
    dof = max(jac.shape[0] - jac.shape[1], 1)
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    keep = sv > sv[0] * 1e-12
    inv = (vt[keep].T / sv[keep] ** 2) @ vt[keep]
    return rss / dof * inv


def coherence_weight(coherence: np.ndarray | None, size: int) -> np.ndarray:
    """Least-squares weights from an ordinary coherence gamma² [0-1]: the relative standard
    deviation of an H1 estimate is proportional to sqrt((1 - gamma²) / gamma²) (Bendat & Piersol,
    Random Data, 4th ed., eq. 9.73), so the weight is its inverse, normalised to mean 1;
    gamma² is clipped to [0.01, 0.999] (a coherence of 1 would be an infinite weight)."""
    if coherence is None:
        return np.ones(size)
    g = np.clip(np.asarray(coherence, dtype=float), 0.01, 0.999)
    w = np.sqrt(g / (1.0 - g))
    return w / np.mean(w)


def fit_host(
    frequency_hz: np.ndarray,
    receptance: np.ndarray,
    *,
    modes: int | None = None,
    coherence: np.ndarray | None = None,
    max_order: int = MAX_ORDER,
) -> HostFit:
    """Identify the host modes and residual terms from one driving-point receptance.

    Poles from the LSCF stabilisation diagram (:mod:`dvatool.identify.lscf`, orders 2 to
    ``max_order``, relative weights), residues by :func:`lsfd`, then the nonlinear polish.

    Parameters
    ----------
    frequency_hz : (n_freq,), increasing. [Hz]
    receptance : (n_freq,) complex rotational receptance H. [rad/(N m)]
    modes : the number of modes to fit; None chooses it: every count from 1 to the number of
        stable poles in the band (at most :data:`MAX_MODES`, the most stable first) is fitted and
        the one with the smallest Bayesian information criterion ``2N ln(RSS/2N) + p ln(2N)``
        kept.
    coherence : (n_freq,) ordinary coherence [0-1] for the weights (:func:`coherence_weight`).

    Raises
    ------
    IdentificationError : no stable pole in the data, or fewer stable poles than ``modes``.
    """
    f_hz = np.asarray(frequency_hz, dtype=float)
    omega = TWO_PI * f_hz
    measured = np.asarray(receptance, dtype=complex)
    extra = coherence_weight(coherence, omega.size)
    weight = extra / np.abs(measured)
    diagram = stabilisation(omega, measured[None], weight[None], max_order)
    found = stable_poles(diagram, f_hz[0], f_hz[-1])
    # a driving point's modes have positive modal compliances: poles whose LSFD residue comes
    # out negative (with all the stable poles) are not modes of this measurement
    if found:
        coef = lsfd(
            omega, measured, weight,
            np.array([TWO_PI * p.frequency_hz for p in found]),
            np.array([p.damping_ratio for p in found]),
            _scales(omega, measured),
        )  # fmt: skip
        # most prominent first: the modal peak height 1 / (2 zeta m omega_k²) [rad/(N m)]
        height = [
            c / (2.0 * p.damping_ratio * (TWO_PI * p.frequency_hz) ** 2)
            for p, c in zip(found, coef, strict=False)
        ]
        cands = [p for _, p in sorted(((h, p) for h, p in zip(height, found, strict=True)
                                       if h > 0), key=lambda hp: -hp[0])]  # fmt: skip
    else:
        cands = []
    if not cands:
        raise IdentificationError(
            "no stable pole found in the measured band (stabilisation diagram to order "
            f"{max_order}: no mode stands out of the noise)"
        )
    if modes is not None and modes > len(cands):
        raise IdentificationError(
            f"--modes {modes}: only {len(cands)} stable pole(s) in the measured band "
            f"(at {', '.join(f'{c.frequency_hz:.5g}' for c in cands)} Hz; stabilisation "
            f"diagram to order {max_order})"
        )
    counts = [modes] if modes is not None else list(range(1, min(len(cands), MAX_MODES) + 1))
    outside = _outside_poles(diagram, omega, measured, weight, f_hz[0], f_hz[-1])
    rows = 2 * omega.size
    scales0 = _scales(omega, measured)
    # every model (n in-band poles, the nearest out-of-band ones) first by the BIC of its LSFD
    # fit at the diagram's poles (linear, cheap); the best POLISHED of them are then polished
    ranked = []
    for n in counts:
        for extra_modes in range(min(len(outside), MAX_OUTSIDE) + 1):
            poles = cands[:n] + outside[:extra_modes]
            wk = np.array([TWO_PI * c.frequency_hz for c in poles])
            zk = np.array([c.damping_ratio for c in poles])
            coef = lsfd(omega, measured, weight, wk, zk, scales0)
            model = modal_receptance(
                omega, wk, zk, 1.0 / coef[: wk.size], coef[-2] * scales0[0], coef[-1] * scales0[1]
            ) if np.all(coef[: wk.size] > 0) else None  # fmt: skip
            if model is None:
                continue
            r = _stack((model - measured) * weight)
            k = 3 * wk.size + 3
            ranked.append((rows * np.log(max(float(r @ r), 1e-300) / rows) + k * np.log(rows),
                           n, poles))  # fmt: skip
    ranked.sort(key=lambda t: t[0])
    if modes is None:
        # the best few, and each count's best (so that the criterion table covers every count)
        chosen = ranked[:POLISHED]
    else:
        chosen = ranked[:POLISHED] or [(0.0, modes, cands[:modes])]
    best: tuple[float, int, tuple] | None = None
    criterion: dict[int, float] = {}
    failures: list[str] = []
    band = (f_hz[0], f_hz[-1])
    # with the count chosen automatically, a model with an insignificant in-band mode is
    # rejected and the next one by the LSFD criterion polished instead (at most 3 x POLISHED)
    queue = chosen if modes is not None else ranked[: 3 * POLISHED]
    accepted = 0
    fallback: tuple[float, int, tuple] | None = None
    for _, n, poles in queue:
        if accepted >= POLISHED:
            break
        starts = [(c.frequency_hz, c.damping_ratio) for c in poles]
        try:
            p, scales, rss, jac = _fit_host_once(omega, measured, starts, extra)
        except IdentificationError as exc:
            failures.append(f"{n} mode(s): {exc}")
            continue
        bic = rows * np.log(max(rss, 1e-300) / rows) + p.size * np.log(rows)
        weak = [] if modes is not None else insignificant_modes(p, _covariance(jac, rss), band)
        if weak:  # kept aside: used only if every model polished has such a mode
            if fallback is None or bic < fallback[0]:
                fallback = (bic, n, (p, scales, rss, jac))
            continue
        accepted += 1
        criterion[n] = min(float(bic), criterion.get(n, np.inf))
        if best is None or bic < best[0]:
            best = (bic, n, (p, scales, rss, jac))
    if best is None:
        best = fallback
    if best is None:
        raise IdentificationError("; ".join(failures))
    best = _with_residual_mode(omega, measured, extra, best, rows, check=modes is None)
    p, scales, rss, jac = best[2]
    n_band = best[1]
    n = (p.size - 3) // 3
    cov_p = _covariance(jac, rss)
    x = p[: 3 * n].reshape(n, 3)
    order = np.argsort(x[:, 0])
    x = x[order]
    perm = np.concatenate([(3 * order[:, None] + np.arange(3)).ravel(), 3 * n + np.arange(3)])
    p = np.concatenate([x.ravel(), p[-3:]])
    cov_p = cov_p[np.ix_(perm, perm)]
    modal = np.column_stack([np.exp(x[:, 0]) / TWO_PI, np.exp(x[:, 1]), np.exp(x[:, 2])])
    t = np.concatenate([modal.ravel(), scales])  # d natural / d parameter (log or scaled)
    model = host_from_parameters(omega, p, scales)
    return HostFit(
        frequency_hz=modal[:, 0],
        damping_ratio=modal[:, 1],
        effective_inertia=modal[:, 2],
        lower_residual=float(p[-3] * scales[0]),
        upper_residual=float(p[-2] * scales[1]),
        upper_curvature=float(p[-1] * scales[2]),
        covariance=t[:, None] * cov_p * t[None, :],
        parameters=p,
        parameter_covariance=cov_p,
        scales=scales,
        residual_db_rms=db_rms(model, measured),
        candidates=len(cands),
        criterion=criterion,
        quality=fit_quality(f_hz, model, measured),
        diagram=diagram,
        poles=tuple(cands),
        unused=tuple(cands[n_band:]),
        in_band=resolved_in_band(modal[:, 0], modal[:, 1], band),
    )


def resolved_in_band(
    frequency_hz: np.ndarray, damping_ratio: np.ndarray, band: tuple[float, float]
) -> np.ndarray:
    """Whether each mode's resonance is measured: its half-power band f (1 -+ zeta) inside the
    measured band [Hz]. A mode outside it is a mode of the model (it describes what lies beyond
    the band), not an identified one: a heavily damped "mode" at the edge (588 Hz, zeta 0.16,
    over 100-600 Hz: a 900 Hz mode's tail) is not numbered with the band's modes."""
    f = np.asarray(frequency_hz, dtype=float)
    z = np.asarray(damping_ratio, dtype=float)
    return (f * (1.0 - z) >= band[0]) & (f * (1.0 + z) <= band[1])


def insignificant_modes(p: np.ndarray, cov_p: np.ndarray, band: tuple[float, float]) -> list[float]:
    """The frequencies [Hz] of the in-band modes (:func:`resolved_in_band`) of a polished
    parameter vector ``p`` (ln omega, ln zeta, ln m per mode, then the residual terms) whose
    modal compliance 1/m is within :data:`SIGNIFICANT` standard uncertainties of zero,
    ``sd(ln m) >= 1 / SIGNIFICANT`` (``cov_p``: the parameters' covariance)."""
    n = (p.size - 3) // 3
    x = p[: 3 * n].reshape(n, 3)
    f, z = np.exp(x[:, 0]) / TWO_PI, np.exp(x[:, 1])
    sd = np.sqrt(np.clip(np.diag(cov_p)[: 3 * n].reshape(n, 3)[:, 2], 0.0, None))
    weak = resolved_in_band(f, z, band) & (sd >= 1.0 / SIGNIFICANT)
    return sorted(float(v) for v in f[weak])


MAX_OUTSIDE = 2  # stable poles outside the band tried as modes of the model (not identified)


def _with_residual_mode(
    omega: np.ndarray,
    measured: np.ndarray,
    extra: np.ndarray,
    best: tuple,
    rows: int,
    *,
    check: bool = True,
) -> tuple:
    """The chosen model, or the same with its undamped residual mode (U, omega_u above the
    band) made a damped mode of the model (zeta 0.02 to start) when that lowers the BIC: a damped
    mode above the band leaves an imaginary part in the band that the undamped residual cannot
    follow and that biases the top mode's damping (0.2 % on a 900 Hz mode over 100-600 Hz)."""
    bic, n_band, (p, scales, _, _) = best
    curvature = p[-1] * scales[2]
    upper = p[-2] * scales[1]
    if curvature <= 0 or upper <= 0 or curvature * omega[-1] ** 2 > UPPER_LIMIT * 0.999:
        return best
    wu = 1.0 / np.sqrt(curvature)
    if wu > 2.0 * omega[-1]:
        return best
    n = (p.size - 3) // 3
    starts = [(np.exp(p[3 * k]) / TWO_PI, np.exp(p[3 * k + 1])) for k in range(n)]
    starts.append((wu / TWO_PI, 0.02))
    try:
        q, sc, rss, jac = _fit_host_once(omega, measured, starts, extra)
    except IdentificationError:
        return best
    band = (omega[0] / TWO_PI, omega[-1] / TWO_PI)
    if check and insignificant_modes(q, _covariance(jac, rss), band):
        return best
    bic_q = rows * np.log(max(rss, 1e-300) / rows) + q.size * np.log(rows)
    return (bic_q, n_band, (q, sc, rss, jac)) if bic_q < bic else best


POLISHED = 3  # models polished by nonlinear least squares, the best by their LSFD criterion


def _outside_poles(
    diagram: StabilisationDiagram,
    omega: np.ndarray,
    measured: np.ndarray,
    weight: np.ndarray,
    f_lo: float,
    f_hi: float,
) -> list[StablePole]:
    """Stable poles within a factor 2 outside the band whose modal compliance at this driving
    point is positive: a strong damped mode just outside the band that the residual terms
    (undamped) cannot follow; nearest the band first."""
    out = [
        p
        for p in stable_poles(diagram, f_hi, 2.0 * f_hi) + stable_poles(diagram, f_lo / 2.0, f_lo)
        if not f_lo <= p.frequency_hz <= f_hi
    ]
    if not out:
        return []
    coef = lsfd(
        omega, measured, weight,
        np.array([TWO_PI * p.frequency_hz for p in out]),
        np.array([p.damping_ratio for p in out]),
        _scales(omega, measured),
    )  # fmt: skip
    keep = [p for p, c in zip(out, coef, strict=False) if c > 0]
    return sorted(keep, key=lambda p: min(abs(np.log(p.frequency_hz / f)) for f in (f_lo, f_hi)))


# --------------------------------------------------------------------------------------------
# Absorber fit
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AbsorberStart:
    """What is known of an absorber before the fit: its name, the effective inertia and
    frequency of the mode it targets, and its inertia if it was weighed."""

    name: str
    mode_frequency_hz: float  # [Hz]
    mode_effective_inertia: float  # [kg m^2]
    inertia: float | None = None  # [kg m^2]


@dataclass(frozen=True)
class WithAbsorbers:
    """A with-absorber measurement: its name, frequencies [Hz], receptance [rad/(N m)] and the
    positions (in the absorber list) of the absorbers it had fitted."""

    name: str
    frequency_hz: np.ndarray
    receptance: np.ndarray
    absorbers: tuple[int, ...]


LAMBDA_START = 0.03  # inertia-ratio start when an absorber's inertia is not given


def fit_absorbers(
    host: HostFit, starts: Sequence[AbsorberStart], measurements: Sequence[WithAbsorbers]
) -> AbsorberFit:
    """Identify every absorber's stiffness and damping (and inertia when not given) from the
    with-absorber measurements, the host held at ``host`` (module docstring).

    Starts: the equal-peak design of each absorber's inertia ratio (physics.md §2), then the best
    point of a grid of tuning ratios 0.7-1.2 and damping ratios 0.01-0.5 around it.
    """
    n_abs = len(starts)
    free_j = np.array([s.inertia is None for s in starts])
    ja0 = np.array(
        [
            s.inertia if s.inertia is not None else LAMBDA_START * s.mode_effective_inertia
            for s in starts
        ]
    )
    data = [
        (
            TWO_PI * np.asarray(m.frequency_hz, dtype=float),
            np.asarray(m.receptance, dtype=complex),
            np.array(m.absorbers, dtype=int),
        )
        for m in measurements
    ]
    host_h = [host.receptance(w) for w, _, _ in data]
    weights = [1.0 / np.abs(h) for _, h, _ in data]

    def unpack(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ka = np.exp(p[:n_abs])
        ca = np.exp(p[n_abs : 2 * n_abs])
        ja = ja0.copy()
        ja[free_j] = np.exp(p[2 * n_abs :])
        return ja, ka, ca

    def residual_with(p: np.ndarray, hosts: Sequence[np.ndarray]) -> np.ndarray:
        ja, ka, ca = unpack(p)
        parts = []
        for (w, h, idx), hh, wt in zip(data, hosts, weights, strict=True):
            z = absorber_stiffness(w, ja[idx], ka[idx], ca[idx])
            parts.append(_stack((with_absorbers(hh, z) - h) * wt))
        return np.concatenate(parts)

    def residual(p: np.ndarray) -> np.ndarray:
        return residual_with(p, host_h)

    # starts: equal peak, then a grid per absorber (coordinate-wise)
    lam = ja0 / np.array([s.mode_effective_inertia for s in starts])
    wk = np.array([TWO_PI * s.mode_frequency_hz for s in starts])
    beta0 = 1.0 / (1.0 + lam)
    zeta0 = np.sqrt(3.0 * lam / (8.0 * (1.0 + lam)))
    wa = beta0 * wk
    p = np.concatenate([np.log(ja0 * wa**2), np.log(2.0 * zeta0 * wa * ja0), np.log(ja0[free_j])])
    for i in range(n_abs):
        best = (float(residual(p) @ residual(p)), p)
        for beta in np.geomspace(0.7, 1.2, 21):
            for zeta in np.geomspace(0.01, 0.5, 13):
                q = p.copy()
                w_a = beta * wk[i]
                q[i] = np.log(ja0[i] * w_a**2)
                q[n_abs + i] = np.log(2.0 * zeta * w_a * ja0[i])
                r = residual(q)
                cost = float(r @ r)
                if cost < best[0]:
                    best = (cost, q)
        p = best[1]
    sol = least_squares(residual, p, method="lm", ftol=TOL, xtol=TOL, gtol=TOL, max_nfev=4000)
    # reweight by the model (as in the host fit), then the final fit
    weights[:] = [
        1.0 / np.abs(with_absorbers(hh, absorber_stiffness(w, *[v[idx] for v in unpack(sol.x)])))
        for (w, _, idx), hh in zip(data, host_h, strict=True)
    ]
    sol = least_squares(residual, sol.x, method="lm", ftol=TOL, xtol=TOL, gtol=TOL, max_nfev=4000)
    rss = float(sol.fun @ sol.fun)
    ja_jac = sol.jac
    cov_a = _covariance(ja_jac, rss)
    # the host's uncertainty, by the sensitivity of the estimate to the host parameters
    hp = host.parameters
    jh = np.empty((sol.fun.size, hp.size))
    for j in range(hp.size):
        step = 1e-6 * max(1.0, abs(hp[j]))
        hq = hp.copy()
        hq[j] += step
        hosts = [host_from_parameters(w, hq, host.scales) for w, _, _ in data]
        jh[:, j] = (residual_with(sol.x, hosts) - sol.fun) / step
    gain = -np.linalg.pinv(ja_jac.T @ ja_jac) @ ja_jac.T @ jh
    cov_p = cov_a + gain @ host.parameter_covariance @ gain.T
    ja, ka, ca = unpack(sol.x)
    # to natural units, ordered (J, k, c) per absorber; a given inertia has no variance
    t = np.zeros((3 * n_abs, sol.x.size))
    free_pos = np.cumsum(free_j) - 1
    for i in range(n_abs):
        if free_j[i]:
            t[3 * i, 2 * n_abs + free_pos[i]] = ja[i]
        t[3 * i + 1, i] = ka[i]
        t[3 * i + 2, n_abs + i] = ca[i]
    rms = {}
    for m, (w, h, idx), hh in zip(measurements, data, host_h, strict=True):
        rms[m.name] = db_rms(
            with_absorbers(hh, absorber_stiffness(w, ja[idx], ka[idx], ca[idx])), h
        )
    return AbsorberFit(
        names=tuple(s.name for s in starts),
        inertia=ja,
        stiffness=ka,
        damping=ca,
        inertia_given=~free_j,
        covariance=t @ cov_p @ t.T,
        residual_db_rms=rms,
    )
