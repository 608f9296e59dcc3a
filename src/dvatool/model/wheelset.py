"""Wheelset torsion models: modal description and shaft-line finite elements.

Both descriptions end in the same object, :class:`TorsionModel`: natural frequencies, modal
damping ratios, modal (generalised) inertias and mode shapes at named stations. Everything
downstream (receptances, absorber design, corrugation) works on that object only.

Conventions (``physics.md`` §1): SI units; frequencies in Hz at the interface, rad/s inside;
mode number 0 is the rigid-body mode, 1, 2, ... the torsional modes in increasing frequency.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class TorsionModel:
    """Modal model of a wheelset in torsion.

    Parameters
    ----------
    stations : tuple of str
        Names of the stations where shapes are known. [-]
    frequencies_hz : ndarray, shape (n_modes,)
        Undamped natural frequencies, 0 for the rigid-body mode. [Hz]
    damping_ratios : ndarray, shape (n_modes,)
        Modal damping ratios (ratio of critical). [-]
    modal_inertias : ndarray, shape (n_modes,)
        Generalised inertias of ``shapes``. [kg m^2]
    shapes : ndarray, shape (n_stations, n_modes)
        Mode shapes at the stations (rotation per unit modal coordinate). [-]
    rolling_radius : float
        Wheel rolling radius, which turns rotations into rolling-direction motion. [m]
    mode_numbers : ndarray of int, shape (n_modes,)
        0 for the rigid-body mode, 1, 2, ... for the torsional modes.
    """

    stations: tuple[str, ...]
    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    modal_inertias: np.ndarray
    shapes: np.ndarray
    rolling_radius: float
    mode_numbers: np.ndarray
    source: str = "modal"
    fe_matrices: dict[str, np.ndarray] | None = field(default=None, repr=False, compare=False)

    @property
    def omega(self) -> np.ndarray:
        """Natural angular frequencies. [rad/s]"""
        return TWO_PI * self.frequencies_hz

    @property
    def n_modes(self) -> int:
        return int(self.frequencies_hz.size)

    def station_index(self, name: str) -> int:
        """Index of station ``name`` in :attr:`stations` (``KeyError`` if absent)."""
        try:
            return self.stations.index(name)
        except ValueError:
            raise KeyError(name) from None

    def mode_position(self, mode_number: int) -> int:
        """Column of mode ``mode_number`` (0 rigid, 1 first torsion, ...) in the arrays."""
        hits = np.flatnonzero(self.mode_numbers == mode_number)
        if hits.size == 0:
            raise KeyError(mode_number)
        return int(hits[0])

    @property
    def torsional_mode_numbers(self) -> list[int]:
        return [int(n) for n in self.mode_numbers if n > 0]

    def effective_inertia(self, mode_number: int, station: str) -> float:
        """Effective inertia of a mode seen from a station, ``m = mu_k / phi_k(d)^2``. [kg m^2]

        Seed §3.2; independent of how the shape is normalised. Infinite at a node.
        """
        k = self.mode_position(mode_number)
        phi = self.shapes[self.station_index(station), k]
        if phi == 0.0:
            return float("inf")
        return float(self.modal_inertias[k] / phi**2)

    def modal_amplitude_ratio(self, mode_number: int, station: str) -> float:
        """|phi_k(station)| / max over stations |phi_k|: 0 at a node, 1 at the antinode. [-]"""
        k = self.mode_position(mode_number)
        col = np.abs(self.shapes[:, k])
        peak = col.max()
        return float(col[self.station_index(station)] / peak) if peak > 0 else 0.0


# --------------------------------------------------------------------------------------------
# Shaft line: consistent-mass two-node torsion elements (physics.md §1)
# --------------------------------------------------------------------------------------------


def polar_moment(diameter: np.ndarray | float, bore: np.ndarray | float = 0.0) -> np.ndarray:
    """Polar second moment of area of a (hollow) circular section, ``pi (D^4 - d^4) / 32``. [m^4]

    Parameters
    ----------
    diameter : outer diameter D. [m]
    bore : inner diameter d, 0 for a solid axle. [m]
    """
    d_out = np.asarray(diameter, dtype=float)
    d_in = np.asarray(bore, dtype=float)
    return np.pi * (d_out**4 - d_in**4) / 32.0


def torsion_element_matrices(
    length: float, polar_moment_m4: float, shear_modulus: float, density: float
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass matrices of a two-node torsion element.

    ``K_e = (G I_p / L) [[1, -1], [-1, 1]]`` [N m/rad] and
    ``M_e = (rho I_p L / 6) [[2, 1], [1, 2]]`` [kg m^2] (physics.md §1; the same element as
    OpenTorsion's shaft element).

    Parameters
    ----------
    length : element length L_e. [m]
    polar_moment_m4 : I_p. [m^4]
    shear_modulus : G. [Pa]
    density : rho. [kg/m^3]
    """
    k = shear_modulus * polar_moment_m4 / length
    m = density * polar_moment_m4 * length / 6.0
    return (
        k * np.array([[1.0, -1.0], [-1.0, 1.0]]),
        m * np.array([[2.0, 1.0], [1.0, 2.0]]),
    )


@dataclass(frozen=True)
class Shaft:
    """An axle segment between two stations (SI units: m, Pa, kg/m^3)."""

    start: str
    end: str
    length: float
    diameter: float
    shear_modulus: float
    density: float
    bore: float = 0.0
    elements: int = 10


def assemble_shaft_line(
    station_names: Sequence[str], station_inertias: Sequence[float], shafts: Sequence[Shaft]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Assemble global stiffness and mass matrices of a shaft line.

    Stations are nodes 0..n_stations-1 (their lumped polar inertias [kg m^2] on the mass
    diagonal); each shaft is split into ``elements`` equal elements whose interior nodes follow.

    Returns
    -------
    K : ndarray (n_nodes, n_nodes), torsional stiffness. [N m/rad]
    M : ndarray (n_nodes, n_nodes), polar inertia. [kg m^2]
    station_nodes : ndarray of int, the node of each station.
    """
    index = {name: i for i, name in enumerate(station_names)}
    n_nodes = len(station_names) + sum(s.elements - 1 for s in shafts)
    stiffness = np.zeros((n_nodes, n_nodes))
    mass = np.zeros((n_nodes, n_nodes))
    mass[np.arange(len(station_names)), np.arange(len(station_names))] += np.asarray(
        station_inertias, dtype=float
    )
    next_node = len(station_names)
    for shaft in shafts:
        ip = float(polar_moment(shaft.diameter, shaft.bore))
        ke, me = torsion_element_matrices(
            shaft.length / shaft.elements, ip, shaft.shear_modulus, shaft.density
        )
        chain = [index[shaft.start]]
        chain += list(range(next_node, next_node + shaft.elements - 1))
        chain += [index[shaft.end]]
        next_node += shaft.elements - 1
        for a, b in zip(chain[:-1], chain[1:], strict=True):
            dofs = np.ix_([a, b], [a, b])
            stiffness[dofs] += ke
            mass[dofs] += me
    return stiffness, mass, np.arange(len(station_names))


def _normalise_shapes(vectors: np.ndarray, station_nodes: np.ndarray) -> np.ndarray:
    """Scale each mode so that its largest station amplitude is 1 and the first clearly
    non-zero station amplitude is positive (a deterministic sign)."""
    out = vectors.copy()
    for k in range(out.shape[1]):
        at_stations = out[station_nodes, k]
        ref = np.abs(at_stations).max()
        if ref < 1e-9 * np.abs(out[:, k]).max():
            at_stations = out[:, k]  # mode lives between the stations
            ref = np.abs(at_stations).max()
        first = np.flatnonzero(np.abs(at_stations) > 1e-6 * ref)[0]
        out[:, k] /= ref * np.sign(at_stations[first])
    # round-off at a node of a symmetric line is not a modal amplitude
    out[np.abs(out) < 1e-10] = 0.0
    return out


def generalised_eigh(stiffness: np.ndarray, mass: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``K v = lambda M v`` for symmetric K and symmetric positive definite M, by Cholesky
    reduction: ``M = L L^T``, ``A = L^-1 K L^-T`` (symmetric), ``A y = lambda y``,
    ``v = L^-T y`` (after a diagonal equilibration of M) - what LAPACK's ``sygvd`` behind
    ``scipy.linalg.eigh(K, M)`` does, with
    numpy alone (scipy.linalg costs more to import than the whole eigenproblem of a shaft
    line). Eigenvalues ascending, eigenvectors M-orthonormal (``V^T M V = I``).
    """
    # equilibrate first (D = diag(M)^-1/2, D M D has a unit diagonal): the lumped station
    # inertias and the shaft elements' inertias differ by orders of magnitude, and the scaled
    # problem's round-off is then below LAPACK's own (receptances at antiresonances, where the
    # modal sum cancels, are the sensitive figure)
    d = 1.0 / np.sqrt(np.diag(mass))
    k_s = stiffness * d[:, None] * d[None, :]
    m_s = mass * d[:, None] * d[None, :]
    chol = np.linalg.cholesky(m_s)
    left = np.linalg.solve(chol, k_s)  # L^-1 K
    reduced = np.linalg.solve(chol, left.T)  # L^-1 (L^-1 K)^T = L^-1 K L^-T (K symmetric)
    reduced = 0.5 * (reduced + reduced.T)
    eigvals, y = np.linalg.eigh(reduced)
    return eigvals, d[:, None] * np.linalg.solve(chol.T, y)


def shaft_line_model(
    station_names: Sequence[str],
    station_inertias: Sequence[float],
    shafts: Sequence[Shaft],
    *,
    rolling_radius: float,
    damping_ratio: float = 0.005,
    damping_ratios: Sequence[float] = (),
) -> TorsionModel:
    """Modes of a free-free shaft line from ``K phi = omega^2 M phi`` (:func:`generalised_eigh`).

    Every finite-element mode is kept, so the modal sum reproduces the FE receptance exactly
    at the stations. Modal damping: ``damping_ratios[i]`` for torsional mode i+1, ``damping_ratio``
    for the others; the rigid-body mode is undamped.

    Parameters
    ----------
    station_names, station_inertias : stations and their lumped polar inertias. [kg m^2]
    shafts : the axle segments.
    rolling_radius : wheel rolling radius. [m]
    damping_ratio : modal damping ratio of every torsional mode. [-]
    damping_ratios : per-torsional-mode damping ratios, overriding ``damping_ratio``. [-]
    """
    stiffness, mass, station_nodes = assemble_shaft_line(station_names, station_inertias, shafts)
    eigvals, vectors = generalised_eigh(stiffness, mass)
    # a connected free-free line has exactly one rigid-body mode, the lowest; its computed
    # eigenvalue is round-off (the config layer rejects disconnected lines)
    rigid = np.zeros(eigvals.size, dtype=bool)
    rigid[0] = True
    eigvals = np.where(rigid, 0.0, eigvals)
    vectors = _normalise_shapes(vectors, station_nodes)
    mu = np.einsum("ik,ij,jk->k", vectors, mass, vectors)
    freqs = np.sqrt(eigvals) / TWO_PI
    numbers = np.where(rigid, 0, np.cumsum(~rigid))
    zeta = np.where(rigid, 0.0, damping_ratio)
    for i, value in enumerate(damping_ratios):
        zeta = np.where(numbers == i + 1, value, zeta)
    return TorsionModel(
        stations=tuple(station_names),
        frequencies_hz=freqs,
        damping_ratios=zeta,
        modal_inertias=mu,
        shapes=vectors[station_nodes, :],
        rolling_radius=float(rolling_radius),
        mode_numbers=numbers.astype(int),
        source="shaft-line",
        fe_matrices={"stiffness": stiffness, "mass": mass, "shapes": vectors},
    )


def modal_model(
    stations: Sequence[str],
    frequencies_hz: Sequence[float],
    damping_ratios: Sequence[float],
    modal_inertias: Sequence[float],
    shapes: np.ndarray,
    *,
    rolling_radius: float,
) -> TorsionModel:
    """A :class:`TorsionModel` from modal data, sorted by frequency; a 0 Hz mode is rigid."""
    freqs = np.asarray(frequencies_hz, dtype=float)
    order = np.argsort(freqs, kind="stable")
    freqs = freqs[order]
    rigid = freqs == 0.0
    numbers = np.where(rigid, 0, np.cumsum(~rigid))
    return TorsionModel(
        stations=tuple(stations),
        frequencies_hz=freqs,
        damping_ratios=np.asarray(damping_ratios, dtype=float)[order],
        modal_inertias=np.asarray(modal_inertias, dtype=float)[order],
        shapes=np.asarray(shapes, dtype=float)[:, order],
        rolling_radius=float(rolling_radius),
        mode_numbers=numbers.astype(int),
        source="modal",
    )


def two_inertia_frequency_hz(inertia_1: float, inertia_2: float, stiffness: float) -> float:
    """Torsion frequency of two inertias on a massless spring, sqrt(k (J1+J2)/(J1 J2)). [Hz]"""
    return float(np.sqrt(stiffness * (inertia_1 + inertia_2) / (inertia_1 * inertia_2)) / TWO_PI)
