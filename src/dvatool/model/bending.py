"""Wheelset bending: a shaft line of Timoshenko beam elements with rigid discs (physics.md §8).

The same shaft line as the torsion model (:mod:`dvatool.model.wheelset`): stations (wheels,
gear, brake discs, axle boxes) joined by axle segments, each segment split into equal
elements. In bending every node has two degrees of freedom per plane, the transverse
displacement ``w`` [m] and the section rotation ``theta`` [rad]; a station adds its mass to
``w`` and its diametral inertia to ``theta`` (a rigid disc; a thin disc has
``J_d ~ J_p / 2``).

Element: the two-node Timoshenko beam with the shear parameter
``Phi = 12 E I / (kappa G A L^2)``, stiffness and consistent mass with rotary inertia in the
closed form of Przemieniecki (*Theory of Matrix Structural Analysis*, 1968, §5.6 and §11.6;
the same matrices as Friedman & Kosmatka, Comput. Struct. 47 (1993) 473-481, and as ROSS's
shaft element). Shear coefficient of a hollow circular section (Cowper, J. Appl. Mech. 33
(1966) 335-340, Table 1), with ``m`` the bore-to-diameter ratio and ``nu = E / (2 G) - 1``:

    kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2)

(``6 (1 + nu) / (7 + 6 nu)`` for a solid axle).

A free-free line has two rigid-body modes per plane (bounce and roll in the vertical plane,
sway and yaw in the lateral); bending modes are numbered 1, 2, ... from the lowest. Without
spin the two planes are uncoupled and identical for an axisymmetric shaft line: each bending
mode appears once per plane. Each mode is called *symmetric* or *antisymmetric* by the sign
of the correlation of its deflection with its mirror image about the middle of the line.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dvatool.model.wheelset import TWO_PI, generalised_eigh

PLANES = ("vertical", "lateral")
RIGID_MODES_PER_PLANE = 2  # translation and rotation of a free-free line


@dataclass(frozen=True)
class BendingStation:
    """A rigid body on the shaft line: mass [kg] and diametral inertia [kg m^2]."""

    name: str
    mass: float = 0.0
    diametral_inertia: float = 0.0


@dataclass(frozen=True)
class BendingShaft:
    """An axle segment between two stations (SI: m, Pa, kg/m^3)."""

    start: str
    end: str
    length: float
    diameter: float
    youngs_modulus: float
    shear_modulus: float
    density: float
    bore: float = 0.0
    elements: int = 10


def shear_coefficient(poisson_ratio: float, bore_ratio: float = 0.0) -> float:
    """Timoshenko shear coefficient of a hollow circular section (Cowper 1966, Table 1). [-]

    Parameters
    ----------
    poisson_ratio : nu. [-]
    bore_ratio : bore / outer diameter, 0 for a solid section. [-]
    """
    nu, m2 = float(poisson_ratio), float(bore_ratio) ** 2
    a = (1.0 + m2) ** 2
    return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2)


def timoshenko_element_matrices(
    length: float,
    *,
    youngs_modulus: float,
    shear_modulus: float,
    density: float,
    diameter: float,
    bore: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness [N/m, N, N m] and consistent mass [kg, kg m, kg m^2] of a two-node Timoshenko
    beam element, DOFs ``(w_1, theta_1, w_2, theta_2)`` (Przemieniecki 1968).

    Parameters
    ----------
    length : element length L. [m]
    youngs_modulus, shear_modulus : E, G. [Pa]
    density : rho. [kg/m^3]
    diameter, bore : outer and inner diameter of the section. [m]
    """
    L = float(length)
    area = np.pi * (diameter**2 - bore**2) / 4.0
    inertia = np.pi * (diameter**4 - bore**4) / 64.0
    nu = youngs_modulus / (2.0 * shear_modulus) - 1.0
    kappa = shear_coefficient(nu, bore / diameter)
    phi = 12.0 * youngs_modulus * inertia / (kappa * shear_modulus * area * L**2)
    k = youngs_modulus * inertia / (L**3 * (1.0 + phi))
    stiffness = k * np.array(
        [
            [12.0, 6.0 * L, -12.0, 6.0 * L],
            [6.0 * L, (4.0 + phi) * L**2, -6.0 * L, (2.0 - phi) * L**2],
            [-12.0, -6.0 * L, 12.0, -6.0 * L],
            [6.0 * L, (2.0 - phi) * L**2, -6.0 * L, (4.0 + phi) * L**2],
        ]
    )
    p2 = phi**2
    m1 = 13.0 / 35.0 + 7.0 * phi / 10.0 + p2 / 3.0
    m2 = (11.0 / 210.0 + 11.0 * phi / 120.0 + p2 / 24.0) * L
    m3 = 9.0 / 70.0 + 3.0 * phi / 10.0 + p2 / 6.0
    m4 = (13.0 / 420.0 + 3.0 * phi / 40.0 + p2 / 24.0) * L
    m5 = (1.0 / 105.0 + phi / 60.0 + p2 / 120.0) * L**2
    m6 = (1.0 / 140.0 + phi / 60.0 + p2 / 120.0) * L**2
    translation = (density * area * L / (1.0 + phi) ** 2) * np.array(
        [
            [m1, m2, m3, -m4],
            [m2, m5, m4, -m6],
            [m3, m4, m1, -m2],
            [-m4, -m6, -m2, m5],
        ]
    )
    return stiffness, translation + rotary_matrix(L, phi, density * inertia)


def rotary_matrix(length: float, phi: float, rho_i: float) -> np.ndarray:
    """The rotary-inertia part of the consistent Timoshenko mass matrix (Przemieniecki 1968
    §11.6), DOFs ``(w_1, theta_1, w_2, theta_2)``, for the section's mass moment of inertia per
    length ``rho_i`` [kg m] (rho I for the diametral one, rho I_p = 2 rho I for the polar one:
    the element's gyroscopic matrix, Nelson, J. Mech. Des. 102 (1980) 793-803). [kg m^2 ...]"""
    L, p2 = float(length), phi**2
    r1 = 6.0 / 5.0
    r2 = (1.0 / 10.0 - phi / 2.0) * L
    r3 = (2.0 / 15.0 + phi / 6.0 + p2 / 3.0) * L**2
    r4 = (-1.0 / 30.0 - phi / 6.0 + p2 / 6.0) * L**2
    return (rho_i / (L * (1.0 + phi) ** 2)) * np.array(
        [
            [r1, r2, -r1, r2],
            [r2, r3, -r2, r4],
            [-r1, -r2, r1, -r2],
            [r2, r4, -r2, r3],
        ]
    )


def shear_parameter(length: float, shaft: BendingShaft) -> float:
    """Phi = 12 E I / (kappa G A L^2) of an element of ``shaft`` of ``length`` [m]. [-]"""
    area = np.pi * (shaft.diameter**2 - shaft.bore**2) / 4.0
    inertia = np.pi * (shaft.diameter**4 - shaft.bore**4) / 64.0
    nu = shaft.youngs_modulus / (2.0 * shaft.shear_modulus) - 1.0
    kappa = shear_coefficient(nu, shaft.bore / shaft.diameter)
    return 12.0 * shaft.youngs_modulus * inertia / (kappa * shaft.shear_modulus * area * length**2)


def station_positions(
    station_names: Sequence[str], shafts: Sequence[BendingShaft]
) -> dict[str, float]:
    """Axial position of each station [m] along a line that is one chain of shafts, from the
    end station met first in ``station_names`` order. Raises ValueError for a branched or
    disconnected line (bending needs an axis)."""
    links: dict[str, list[tuple[str, float]]] = {name: [] for name in station_names}
    for s in shafts:
        links[s.start].append((s.end, s.length))
        links[s.end].append((s.start, s.length))
    if any(len(v) > 2 for v in links.values()):
        raise ValueError("bending needs the shaft line as one chain of shafts (it branches)")
    ends = [name for name in station_names if len(links[name]) == 1]
    if len(station_names) < 2 or not ends:
        raise ValueError("bending needs the shaft line as one chain of shafts")
    positions = {ends[0]: 0.0}
    here = ends[0]
    while True:
        step = [(n, length) for n, length in links[here] if n not in positions]
        if not step:
            break
        nxt, length = step[0]
        positions[nxt] = positions[here] + length
        here = nxt
    if len(positions) != len(station_names):
        raise ValueError("bending needs the shaft line as one chain of shafts (disconnected)")
    return positions


@dataclass(frozen=True)
class BendingLine:
    """The assembled bending model of one plane: nodes along the axis, K and M.

    DOF ``2 i`` is node i's displacement ``w`` [m], ``2 i + 1`` its rotation ``theta`` [rad];
    nodes are sorted by axial position ``x`` [m].
    """

    stations: tuple[str, ...]
    x: np.ndarray  # node positions [m], ascending
    station_nodes: np.ndarray  # node of each station, in ``stations`` order
    stiffness: np.ndarray  # [N/m, N, N m]
    mass: np.ndarray  # [kg, kg m, kg m^2]
    polar: np.ndarray | None = None  # gyroscopic (polar inertia) matrix G [kg m^2 ...], or None

    @property
    def station_dofs(self) -> np.ndarray:
        """The ``w`` DOF of each station."""
        return 2 * self.station_nodes

    @property
    def total_mass(self) -> float:
        """Mass of the line: stations and shafts. [kg]"""
        w = np.arange(0, self.x.size * 2, 2)
        ones = np.zeros(self.mass.shape[0])
        ones[w] = 1.0
        return float(ones @ self.mass @ ones)


def assemble_bending_line(
    stations: Sequence[BendingStation],
    shafts: Sequence[BendingShaft],
    *,
    added: dict[str, tuple[float, float]] | None = None,
    polar: dict[str, float] | None = None,
) -> BendingLine:
    """Assemble K and M of one bending plane (every shaft split into ``elements`` elements).

    Parameters
    ----------
    stations, shafts : the shaft line.
    added : extra rigid bodies per station, ``{name: (mass [kg], diametral inertia [kg m^2])}``
        (absorber rings, which move with the axle).
    polar : the stations' polar inertias [kg m^2]: also assemble the gyroscopic matrix G (the
        shafts' ``rho I_p`` rotary matrices and the stations' J_p on theta; Nelson 1980), for
        :mod:`dvatool.model.gyroscopic`. None: no G.
    """
    names = [s.name for s in stations]
    pos = station_positions(names, shafts)
    xs: list[float] = [pos[n] for n in names]
    shaft_nodes: list[list[int]] = []
    for s in shafts:
        a, b = pos[s.start], pos[s.end]
        chain = [names.index(s.start)]
        for j in range(1, s.elements):
            chain.append(len(xs))
            xs.append(a + (b - a) * j / s.elements)
        chain.append(names.index(s.end))
        shaft_nodes.append(chain)
    x = np.asarray(xs)
    order = np.argsort(x, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    n_dof = 2 * x.size
    stiffness = np.zeros((n_dof, n_dof))
    mass = np.zeros((n_dof, n_dof))
    gyro = None if polar is None else np.zeros((n_dof, n_dof))
    for s, chain in zip(shafts, shaft_nodes, strict=True):
        ke, me = timoshenko_element_matrices(
            s.length / s.elements,
            youngs_modulus=s.youngs_modulus,
            shear_modulus=s.shear_modulus,
            density=s.density,
            diameter=s.diameter,
            bore=s.bore,
        )
        for a, b in zip(chain[:-1], chain[1:], strict=True):
            left, right = sorted((int(rank[a]), int(rank[b])), key=lambda n: x[order[n]])
            dofs = [2 * left, 2 * left + 1, 2 * right, 2 * right + 1]
            ix = np.ix_(dofs, dofs)
            stiffness[ix] += ke
            mass[ix] += me
            if gyro is not None:
                length = s.length / s.elements
                polar_per_length = s.density * np.pi * (s.diameter**4 - s.bore**4) / 32.0
                gyro[ix] += rotary_matrix(length, shear_parameter(length, s), polar_per_length)
    extra = added or {}
    for i, st in enumerate(stations):
        node = int(rank[i])
        m_add, j_add = extra.get(st.name, (0.0, 0.0))
        mass[2 * node, 2 * node] += st.mass + m_add
        mass[2 * node + 1, 2 * node + 1] += st.diametral_inertia + j_add
        if gyro is not None:
            gyro[2 * node + 1, 2 * node + 1] += float(polar.get(st.name, 0.0))
    return BendingLine(
        stations=tuple(names),
        x=x[order],
        station_nodes=rank[: len(names)].astype(int),
        stiffness=stiffness,
        mass=mass,
        polar=gyro,
    )


@dataclass(frozen=True)
class BendingModes:
    """Free-free bending modes of a shaft line in the vertical and lateral planes.

    Parameters
    ----------
    stations : station names. [-]
    positions_m : axial position of each station from the first end. [m]
    frequencies_hz : natural frequency of each mode, ascending within a plane. [Hz]
    planes : "vertical" or "lateral" per mode.
    numbers : bending mode number within its plane, 1 = lowest. [-]
    symmetry : "symmetric" or "antisymmetric" about the middle of the line, per mode.
    symmetry_index : correlation of the deflection with its mirror image, +1 symmetric, -1
        antisymmetric. [-]
    shapes : deflection at each station, shape (n_stations, n_modes), largest station
        amplitude 1. [-]
    rotations : section rotation at each station for the same scaling, (n_stations, n_modes).
        [1/m]
    modal_masses : generalised masses of ``shapes``. [kg]
    node_x, node_shapes : every node's position [m] and deflection (for plots). [-]
    """

    stations: tuple[str, ...]
    positions_m: np.ndarray
    frequencies_hz: np.ndarray
    planes: tuple[str, ...]
    numbers: np.ndarray
    symmetry: tuple[str, ...]
    symmetry_index: np.ndarray
    shapes: np.ndarray
    rotations: np.ndarray
    modal_masses: np.ndarray
    node_x: np.ndarray = field(repr=False)
    node_shapes: np.ndarray = field(repr=False)
    total_mass: float = 0.0

    @property
    def n_modes(self) -> int:
        return int(self.frequencies_hz.size)

    def in_plane(self, plane: str) -> np.ndarray:
        """Positions of the modes of ``plane`` ("vertical" or "lateral")."""
        return np.flatnonzero(np.asarray(self.planes) == plane)


def mirror_symmetry(x: np.ndarray, deflection: np.ndarray) -> np.ndarray:
    """Correlation of each column of ``deflection`` (nodes x modes) with its mirror image about
    ``(x_min + x_max) / 2``: +1 symmetric, -1 antisymmetric. [-]"""
    mirrored = x.min() + x.max() - x
    flipped = np.stack(
        [np.interp(mirrored, x, deflection[:, k]) for k in range(deflection.shape[1])], axis=1
    )
    num = np.einsum("ik,ik->k", deflection, flipped)
    den = np.sqrt(np.einsum("ik,ik->k", deflection, deflection)) * np.sqrt(
        np.einsum("ik,ik->k", flipped, flipped)
    )
    return num / np.where(den > 0, den, 1.0)


def _shape_scale(deflection: np.ndarray, station_nodes: np.ndarray) -> np.ndarray:
    """Per mode: the largest station deflection (every node's if the stations are nodes), signed
    so that the first clearly non-zero station deflection is positive."""
    at_stations = deflection[station_nodes, :]
    everywhere = np.abs(deflection).max(axis=0)
    ref = np.abs(at_stations).max(axis=0)
    ref = np.where(ref > 1e-9 * everywhere, ref, everywhere)
    first = np.argmax(np.abs(at_stations) > 1e-6 * ref, axis=0)
    sign = np.sign(at_stations[first, np.arange(ref.size)])
    return ref * np.where(sign == 0, 1.0, sign)


def plane_modes(line: BendingLine) -> tuple[np.ndarray, np.ndarray]:
    """Undamped free-free modes of one plane, ``K v = omega^2 M v``: (omega^2 [rad^2/s^2],
    M-orthonormal vectors), the rigid-body pair removed."""
    eigvals, vectors = generalised_eigh(line.stiffness, line.mass)
    keep = slice(RIGID_MODES_PER_PLANE, None)
    return eigvals[keep], vectors[:, keep]


def bending_modes(
    stations: Sequence[BendingStation],
    shafts: Sequence[BendingShaft],
    *,
    count: int | None = None,
    max_frequency_hz: float | None = None,
    added: dict[str, tuple[float, float]] | None = None,
) -> BendingModes:
    """Free-free bending modes of a shaft line, vertical and lateral planes (no spin).

    Parameters
    ----------
    stations, shafts : the shaft line (one chain).
    count : bending modes per plane (None: every FE mode).
    max_frequency_hz : only the modes up to this frequency. [Hz]
    added : extra mass [kg] and diametral inertia [kg m^2] per station (absorber rings).

    Returns
    -------
    BendingModes, vertical-plane modes first, then lateral; within a plane ascending.
    """
    line = assemble_bending_line(stations, shafts, added=added)
    eigvals, vectors = plane_modes(line)
    freqs = np.sqrt(np.clip(eigvals, 0.0, None)) / TWO_PI
    keep = np.ones(freqs.size, dtype=bool)
    if count is not None:
        keep &= np.arange(freqs.size) < count
    if max_frequency_hz is not None:
        keep &= freqs <= max_frequency_hz
    freqs, vectors = freqs[keep], vectors[:, keep]
    vectors = vectors / _shape_scale(vectors[0::2, :], line.station_nodes)
    deflection = vectors[0::2, :]
    mu = np.einsum("ik,ij,jk->k", vectors, line.mass, vectors)
    sym = mirror_symmetry(line.x, deflection)
    n = freqs.size
    label = tuple("symmetric" if s >= 0.0 else "antisymmetric" for s in sym)
    shapes = deflection[line.station_nodes, :]
    rotations = vectors[1::2, :][line.station_nodes, :]
    names = line.stations
    positions = line.x[line.station_nodes]
    return BendingModes(
        stations=names,
        positions_m=positions,
        frequencies_hz=np.concatenate([freqs, freqs]),
        planes=("vertical",) * n + ("lateral",) * n,
        numbers=np.concatenate([np.arange(1, n + 1)] * 2),
        symmetry=label + label,
        symmetry_index=np.concatenate([sym, sym]),
        shapes=np.concatenate([shapes, shapes], axis=1),
        rotations=np.concatenate([rotations, rotations], axis=1),
        modal_masses=np.concatenate([mu, mu]),
        node_x=line.x,
        node_shapes=np.concatenate([deflection, deflection], axis=1),
        total_mass=line.total_mass,
    )


@dataclass(frozen=True)
class SuspendedLine:
    """One bending plane of the shaft line on its suspension, assembled once.

    ``(K + K_p + j omega (C + C_p) - omega^2 M) x = f``: the suspension's springs and dashpots
    act from a station's ``w`` to ground (a fixed bogie frame, as the unsprung-mass model of
    :func:`dvatool.corrugation.track.wheel_vertical_receptance`), and the free-free bending
    modes are damped at one ratio by the modal damping matrix
    ``C = M V diag(2 zeta omega_k) V^T M`` (V M-orthonormal; the rigid-body modes undamped).
    """

    line: BendingLine
    stiffness: np.ndarray  # K + K_p [N/m ...]
    damping: np.ndarray  # C + C_p [N s/m ...]

    def dof(self, station: str) -> int:
        """The ``w`` DOF of ``station``."""
        return 2 * int(self.line.station_nodes[self.line.stations.index(station)])

    def receptance(self, omega: np.ndarray, at: Sequence[str]) -> np.ndarray:
        """Direct receptance ``w / f`` at each station of ``at``, shape (len(at), n). [m/N]"""
        dofs = [self.dof(n) for n in at]
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        rhs = np.zeros((self.line.mass.shape[0], len(dofs)), dtype=complex)
        rhs[dofs, np.arange(len(dofs))] = 1.0
        out = np.empty((len(dofs), w.size), dtype=complex)
        for i, wi in enumerate(w):
            dyn = self.stiffness + 1j * wi * self.damping - wi**2 * self.line.mass
            x = np.linalg.solve(dyn, rhs)
            out[:, i] = x[dofs, np.arange(len(dofs))]
        return out


def suspended_line(
    stations: Sequence[BendingStation],
    shafts: Sequence[BendingShaft],
    *,
    suspension: dict[str, tuple[float, float]],
    damping_ratio: float = 0.0,
    added: dict[str, tuple[float, float]] | None = None,
) -> SuspendedLine:
    """Assemble :class:`SuspendedLine`.

    Parameters
    ----------
    stations, shafts : the shaft line.
    suspension : ``{station: (stiffness [N/m], damping [N s/m])}``.
    damping_ratio : modal damping ratio of the free-free bending modes. [-]
    added : extra mass [kg] and diametral inertia [kg m^2] per station (absorber rings).
    """
    line = assemble_bending_line(stations, shafts, added=added)
    eigvals, vectors = plane_modes(line)
    omega_k = np.sqrt(np.clip(eigvals, 0.0, None))
    mv = line.mass @ vectors
    damping = (mv * (2.0 * damping_ratio * omega_k)) @ mv.T
    stiffness = line.stiffness.copy()
    for name, (k_p, c_p) in suspension.items():
        dof = 2 * int(line.station_nodes[line.stations.index(name)])
        stiffness[dof, dof] += k_p
        damping[dof, dof] += c_p
    return SuspendedLine(line, stiffness, damping)


def vertical_receptance(
    omega: np.ndarray,
    stations: Sequence[BendingStation],
    shafts: Sequence[BendingShaft],
    *,
    at: Sequence[str],
    suspension: dict[str, tuple[float, float]],
    damping_ratio: float = 0.0,
    added: dict[str, tuple[float, float]] | None = None,
) -> np.ndarray:
    """Direct vertical receptance of the flexible wheelset on its primary suspension at the
    stations ``at`` (:class:`SuspendedLine`), shape (len(at), n_freq). [m/N]

    Parameters
    ----------
    omega : angular frequencies. [rad/s]
    stations, shafts : the shaft line.
    at : stations where the force acts and the response is taken (the wheels).
    suspension : ``{station: (stiffness [N/m], damping [N s/m])}``.
    damping_ratio : modal damping ratio of the bending modes. [-]
    added : extra mass [kg] and diametral inertia [kg m^2] per station.
    """
    model = suspended_line(
        stations, shafts, suspension=suspension, damping_ratio=damping_ratio, added=added
    )
    return model.receptance(omega, at)


def rigid_vertical_receptance(
    omega: np.ndarray,
    stations: Sequence[BendingStation],
    shafts: Sequence[BendingShaft],
    *,
    at: Sequence[str],
    suspension: dict[str, tuple[float, float]],
    added: dict[str, tuple[float, float]] | None = None,
) -> np.ndarray:
    """The rigid limit of :func:`vertical_receptance`: the line's mass and roll inertia (its
    two rigid-body modes, bounce and roll) on the same suspension, shape (len(at), n). [m/N]"""
    line = assemble_bending_line(stations, shafts, added=added)
    n = line.x.size
    # rigid-body motion u = T q, q = (translation at x = 0, rotation): w = q0 + x q1, theta = q1
    t = np.zeros((2 * n, 2))
    t[0::2, 0] = 1.0
    t[0::2, 1] = line.x
    t[1::2, 1] = 1.0
    m_r = t.T @ line.mass @ t
    k_r = np.zeros((2, 2))
    c_r = np.zeros((2, 2))
    for name, (k_p, c_p) in suspension.items():
        x = line.x[line.station_nodes[line.stations.index(name)]]
        v = np.array([1.0, x])
        k_r += k_p * np.outer(v, v)
        c_r += c_p * np.outer(v, v)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    xs = np.array([line.x[line.station_nodes[line.stations.index(a)]] for a in at])
    b = np.stack([np.ones_like(xs), xs])  # (2, n_at)
    dyn = k_r[None] + 1j * w[:, None, None] * c_r[None] - w[:, None, None] ** 2 * m_r[None]
    x = np.linalg.solve(dyn, np.broadcast_to(b, (w.size, 2, xs.size)))
    return np.einsum("ia,wia->aw", b, x)


def shaft_line_of(ws: Any) -> tuple[list[BendingStation], list[BendingShaft]]:
    """The bending shaft line of a validated ``[wheelset]`` (a
    :class:`dvatool.model.schema.WheelsetSpec` with no :func:`bending_problems`)."""
    stations = [
        BendingStation(s.name, float(s.mass or 0.0), float(s.diametral_inertia or 0.0))
        for s in ws.stations
    ]
    shafts = [
        BendingShaft(
            start=s.between[0],
            end=s.between[1],
            length=s.length,
            diameter=s.diameter,
            youngs_modulus=float(s.youngs_modulus),
            shear_modulus=s.shear_modulus,
            density=s.density,
            bore=s.bore,
            elements=s.elements,
        )
        for s in ws.shafts
    ]
    return stations, shafts


def checked_shaft_line_of(
    ws: Any, file: str = "<config>", *, needed_by: str = "bending"
) -> tuple[list[BendingStation], list[BendingShaft]]:
    """:func:`shaft_line_of` after :func:`dvatool.model.schema.bending_problems`; raises
    :class:`dvatool.io.problems.ConfigError` naming every missing key."""
    from dvatool.io.problems import ConfigError
    from dvatool.model.schema import bending_problems

    problems = bending_problems(ws, needed_by=needed_by)
    if problems:
        raise ConfigError(file, problems)
    return shaft_line_of(ws)
