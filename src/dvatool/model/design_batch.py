"""Many designs as arrays: the host's fixed modal data, a batch of designs, ring springs.

The batched peak finder (:mod:`dvatool.model.fastpeak`) works on a :class:`PeakSystem` (what
every design shares: mode shapes at the response and absorber stations, modal inertias, rolling
radius) and a :class:`DesignBatch` (one row per design: absorber parameters and host modal
data). A :class:`RingSpring` makes one absorber's spring frequency- and temperature-dependent.
SI units; angular frequency in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from dvatool.model.complexmath import complex_of_parts
from dvatool.model.wheelset import TorsionModel


@dataclass(frozen=True)
class RingSpring:
    """A viscoelastic ring's spring ``k*(omega, T) = g G*(f, T)`` on one absorber.

    The batch's ``stiffness`` and ``damping`` of that absorber are read as the ring's
    values at its nominal tuning (``k_a = g G'(f_a, T_0)``, ``c_a = g G''(f_a, T_0) / omega_a``)
    and scale the storage and loss parts of the spring at every frequency and temperature:
    ``k*(omega, T) = k_a G'(f, T) / G'_0 + j c_a omega_a G''(f, T) / G''_0``, which is
    ``g G*(f, T)`` for the nominal k_a, c_a (a factor on k_a scales g, a factor on c_a the
    elastomer's loss modulus). ``material`` has ``complex_modulus(f_hz, T)`` (a
    :class:`dvatool.materials.models.Material`).
    """

    material: Any
    omega_a: float  # [rad/s] nominal tuning omega_a = 2 pi f_a
    storage0: float  # G'(f_a, T_0) [Pa]
    loss0: float  # G''(f_a, T_0) [Pa]

    def parts(
        self, omega: np.ndarray, temperature: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(G' / G'_0, G'' / G''_0) at ``omega`` [rad/s] and ``temperature`` [degC]."""
        g = self.material.complex_modulus(omega / (2.0 * np.pi), temperature)
        return g.real / self.storage0, g.imag / self.loss0

    def spring(
        self,
        omega: np.ndarray,
        temperature: np.ndarray | float,
        stiffness: np.ndarray | float,
        damping: np.ndarray | float,
    ) -> np.ndarray:
        """k*(omega, T) for the batch's k_a, c_a. [N m/rad]"""
        sp, lp = self.parts(omega, temperature)
        return complex_of_parts(stiffness * sp, (damping * self.omega_a) * lp)


@dataclass(frozen=True)
class PeakSystem:
    """What does not change from design to design: the mode shapes at the response and
    absorber stations, the modal inertias and the rolling radius.

    Attributes
    ----------
    shapes : ndarray (n_modes, 1 + n_abs), phi_k at [response station, absorber stations]. [-]
    modal_inertias : ndarray (n_modes,). [kg m^2]
    rolling_radius : r. [m]
    """

    shapes: np.ndarray
    modal_inertias: np.ndarray
    rolling_radius: float
    springs: tuple[RingSpring | None, ...] = ()  # per absorber; () or None: constant springs

    @property
    def has_rings(self) -> bool:
        return any(s is not None for s in self.springs)

    @classmethod
    def from_model(
        cls, model: TorsionModel, station: int, absorber_stations: list[int]
    ) -> PeakSystem:
        idx = [station, *absorber_stations]
        return cls(
            shapes=np.asarray(model.shapes[idx, :].T, dtype=float),
            modal_inertias=np.asarray(model.modal_inertias, dtype=float),
            rolling_radius=float(model.rolling_radius),
        )

    def without_absorbers(self) -> PeakSystem:
        """The same host with no absorber attached."""
        return PeakSystem(self.shapes[:, :1], self.modal_inertias, self.rolling_radius)

    def with_springs(self, springs: tuple[RingSpring | None, ...]) -> PeakSystem:
        """The same host with frequency-dependent (ring) springs on some absorbers."""
        return replace(self, springs=tuple(springs))

    @property
    def n_absorbers(self) -> int:
        return self.shapes.shape[1] - 1

    @property
    def n_modes(self) -> int:
        return self.shapes.shape[0]


@dataclass(frozen=True)
class DesignBatch:
    """A batch of n designs: absorber parameters and host modal data, one row per design.

    Attributes
    ----------
    inertia, stiffness, damping, loss_factor : ndarray (n, n_abs).
        [kg m^2], [N m/rad], [N m s/rad], [-]
    natural_omega, damping_ratio : ndarray (n, n_modes), host modal data. [rad/s], [-]
    """

    inertia: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    loss_factor: np.ndarray
    natural_omega: np.ndarray
    damping_ratio: np.ndarray
    temperature: np.ndarray | None = None  # (n, 1) ring temperature [degC]; None: no ring

    def __len__(self) -> int:
        return int(self.natural_omega.shape[0])

    def rows(self, index: slice | np.ndarray) -> DesignBatch:
        return DesignBatch(
            **{
                f.name: None if getattr(self, f.name) is None else getattr(self, f.name)[index]
                for f in fields(self)
            }
        )

    def without_absorbers(self) -> DesignBatch:
        empty = np.zeros((len(self), 0))
        return DesignBatch(empty, empty, empty, empty, self.natural_omega, self.damping_ratio)


_VECTOR_FIELDS = (
    "inertia",
    "stiffness",
    "damping",
    "loss_factor",
    "natural_omega",
    "damping_ratio",
)


def design_vector(batch: DesignBatch) -> np.ndarray:
    """Every design quantity side by side (n, 4 n_abs + 2 n_modes): J, k, c, eta, omega_k,
    zeta_k (SI; the order of :class:`DesignBatch`)."""
    return np.concatenate([getattr(batch, name) for name in _VECTOR_FIELDS], axis=1)


def batch_from_vector(x: np.ndarray, n_abs: int, n_modes: int) -> DesignBatch:
    parts = np.split(x, np.cumsum([n_abs] * 4 + [n_modes]), axis=1)
    return DesignBatch(*parts[:6])
