"""Bending of the spinning wheelset: forward and backward whirl, the Campbell diagram
(``dvatool modes --bending --speed V[,V...]``, docs/bending.md "At speed").

A wheelset rolling at train speed V spins at ``Omega = V / r`` (r the rolling radius). For an
axisymmetric shaft line the two bending planes combine into one complex coordinate
``u = w_lateral + i w_vertical`` (and ``psi`` for the rotations), and the free motion obeys

    M u'' - i Omega G u' + K u = 0

(Nelson, J. Mech. Des. 102 (1980) 793-803; Genta, *Dynamics of Rotating Systems*, 2005, §4),
with K and M the one-plane matrices of :mod:`dvatool.model.bending` and G the polar-inertia
(gyroscopic) matrix: each element's rotary-inertia matrix with the polar ``rho I_p = 2 rho I``
in place of the diametral ``rho I``, and each station's polar inertia ``J_p`` (its torsion
``inertia``) on its rotation. A whirl ``u = phi e^{i omega t}`` gives the quadratic eigenproblem

    (omega^2 M - Omega omega G - K) phi = 0,

linearised as ``A x = omega B x`` with ``A = [[0, I], [K, Omega G]]``, ``B = [[I, 0], [0, M]]``,
``x = (phi, omega phi)``. Its eigenvalues are real: omega > 0 is a forward whirl (with the
spin; it stiffens, ``d omega / d Omega > 0``), omega < 0 a backward whirl (it softens). For one
rigid disc this is ``J_d omega^2 - J_p Omega omega - k = 0``. At Omega = 0 both are the bending
modes at rest. The free-free line's rigid-body motions (translation, tilt; the tilt's nutation
at ``omega = J_p Omega / J_d``) have no strain energy and are dropped.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dvatool.model.bending import (
    RIGID_MODES_PER_PLANE,
    BendingShaft,
    BendingStation,
    assemble_bending_line,
    mirror_symmetry,
)
from dvatool.model.wheelset import TWO_PI


@dataclass(frozen=True)
class WhirlModes:
    """Bending modes of the spinning line at each speed.

    Parameters
    ----------
    speeds : train speeds V. [m/s]
    spin_hz : spin Omega / 2 pi = V / (2 pi r) at each speed. [Hz]
    rest_hz : the bending modes at rest (no spin), mode 1 first. [Hz]
    forward_hz, backward_hz : whirl frequencies, shape (n_speeds, n_modes), |omega| / 2 pi,
        mode k the k-th lowest of its kind. [Hz]
    symmetry : "symmetric" / "antisymmetric" of each mode at rest.
    rolling_radius : r. [m]
    """

    speeds: np.ndarray
    spin_hz: np.ndarray
    rest_hz: np.ndarray
    forward_hz: np.ndarray
    backward_hz: np.ndarray
    symmetry: tuple[str, ...]
    rolling_radius: float

    @property
    def n_modes(self) -> int:
        return int(self.rest_hz.size)

    @property
    def split(self) -> np.ndarray:
        """(forward - backward) / rest frequency per speed and mode. [-]"""
        return (self.forward_hz - self.backward_hz) / self.rest_hz[None, :]


def whirl_frequencies(
    stiffness: np.ndarray,
    mass: np.ndarray,
    polar: np.ndarray,
    spin: float,
    *,
    rigid: int = RIGID_MODES_PER_PLANE,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Elastic whirl of ``(omega^2 M - spin omega G - K) phi = 0`` (module docstring): forward
    omega > 0 ascending, backward |omega| ascending [rad/s], and the bending modes at rest
    [rad/s]. ``spin`` [rad/s]; ``rigid``: the rigid-body modes of the line (2 free-free, 0 for
    a supported one).

    Solved exactly (no truncation) in the at-rest modal basis ``phi = V q`` (``V^T M V = I``,
    ``V^T K V = Lambda``): ``omega^2 q - spin omega V^T G V q - Lambda q = 0``, linearised with
    the state ``(q, omega D^-1 q)``, ``D = diag(max(sqrt(Lambda_k), omega_1))``, which balances
    the FE's wide range of frequencies (at spin 0 the whirl is the rest frequencies to
    round-off). A mode is rigid when most of its ``|q|^2`` lies in the two rigid-body
    coordinates (translation and tilt, and the tilt's nutation at spin)."""
    from scipy.linalg import eig, eigh

    lam, v = eigh(stiffness, mass)
    lam = np.clip(lam, 0.0, None)
    first = np.sqrt(lam[rigid])
    d = np.maximum(np.sqrt(lam), first)
    g = v.T @ polar @ v
    n = lam.size
    a = np.block(
        [
            [np.zeros((n, n)), np.diag(d)],
            [np.diag(lam / d), spin * (g * d[None, :]) / d[:, None]],
        ]
    )
    values, vectors = eig(a)
    omega = values.real
    q = vectors[:n, :]
    content = np.sum(np.abs(q[:rigid, :]) ** 2, axis=0) / np.maximum(
        np.sum(np.abs(q) ** 2, axis=0), 1e-300
    )
    elastic = np.isfinite(omega) & (content < 0.5) & (np.abs(omega) > 1e-6 * first)
    fwd = np.sort(omega[elastic & (omega > 0)])
    bwd = np.sort(-omega[elastic & (omega < 0)])
    return fwd, bwd, np.sqrt(lam[rigid:])


def polar_inertias(ws: object) -> dict[str, float]:
    """Each station's polar inertia [kg m^2]: its torsion ``inertia`` (a validated
    ``[wheelset]`` with stations)."""
    return {s.name: float(s.inertia) for s in ws.stations or []}


def whirl_modes(
    stations: Sequence[BendingStation],
    shafts: Sequence[BendingShaft],
    *,
    polar: dict[str, float],
    speeds: Sequence[float],
    rolling_radius: float,
    count: int = 4,
) -> WhirlModes:
    """Forward and backward whirl of the first ``count`` bending modes at each train speed
    ``speeds`` [m/s] (spin V / ``rolling_radius`` [m]); ``polar`` [kg m^2] per station."""
    line = assemble_bending_line(stations, shafts, polar=polar)
    v = np.asarray(speeds, dtype=float)
    fwd = np.full((v.size, count), np.nan)
    bwd = np.full((v.size, count), np.nan)
    rest = None
    for i, speed in enumerate(v):
        f, b, rest = whirl_frequencies(
            line.stiffness, line.mass, line.polar, speed / rolling_radius
        )
        m = min(count, f.size, b.size)
        fwd[i, :m], bwd[i, :m] = f[:m], b[:m]
    from scipy.linalg import eigh

    _, vectors = eigh(line.stiffness, line.mass)  # the shapes at rest, for the symmetry
    shapes = vectors[0::2, RIGID_MODES_PER_PLANE : RIGID_MODES_PER_PLANE + count]
    sym = mirror_symmetry(line.x, shapes)
    return WhirlModes(
        speeds=v,
        spin_hz=v / rolling_radius / TWO_PI,
        rest_hz=np.asarray(rest[:count]) / TWO_PI,
        forward_hz=fwd / TWO_PI,
        backward_hz=bwd / TWO_PI,
        symmetry=tuple("symmetric" if s >= 0 else "antisymmetric" for s in sym),
        rolling_radius=float(rolling_radius),
    )
