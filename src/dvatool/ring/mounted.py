"""A sized ring on the model: its spring ``g G*(f, T)`` and inertia (physics.md §3).

With a real elastomer the damping is not free: the complex stiffness is ``g G*(f, T)`` with the
ring's geometry factor ``g = 4 pi L / (1/r_i^2 - 1/r_o^2)`` [m^3] (:mod:`dvatool.ring.geometry`),
so choosing k_a fixes the damping (c_a = eta k_a / omega_a, Kelvin-Voigt equivalent at the
tuning). That spring is a :class:`dvatool.materials.spring.MaterialSpring` of scale g
(:func:`material_spring`); the material-constrained optimum over g for the given inertia is
:func:`dvatool.design.optimise.material_design`, the same routine as the constant-loss-factor
method's. :class:`Ring` is the realised ring, :class:`Mounted` an absorber on the model (a
ring's or a constant spring), :class:`RingSpring` a ring's spring on one absorber of a design
batch (the sensitivity studies).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dvatool.design.absorber import Absorber
from dvatool.materials.models import Material
from dvatool.materials.spring import MaterialSpring
from dvatool.model.complexmath import complex_of_parts
from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TWO_PI
from dvatool.ring.geometry import RingGeometry

LN10 = math.log(10.0)


def modulus_parts(
    material: Material, omega: np.ndarray | float, temperature: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    """(G'(f, T), G''(f, T)) of ``material`` at ``omega`` [rad/s] and ``temperature`` [degC],
    broadcast against each other. [Pa]

    The values of :meth:`dvatool.materials.models.Material.complex_modulus` (to round-off,
    ~1e-15 relative), computed for a fractional Zener elastomer (Eq. 9 of Pritz 1996,
    :func:`dvatool.materials.models.fractional_zener_modulus`) in real arithmetic, several
    times faster than numpy's complex power: with the reduced frequency ``omega a_T``,
    ``x = (j omega a_T tau)^alpha = r (cos(alpha pi/2) + j sin(alpha pi/2))``,
    ``r = exp(alpha (ln omega + ln a_T + ln tau))``, and
    ``G* = (G_0 + G_inf x) / (1 + x)`` is
    ``G' = (G_0 (1 + x') + G_inf (x' (1 + x') + x''^2)) / |1 + x|^2``,
    ``G'' = (G_inf - G_0) x'' / |1 + x|^2``. Other models, and points where that form cannot
    be used (omega <= 0, or an overflow), take ``complex_modulus``.
    """
    fz = material.spec.fractional_zener
    w = np.asarray(omega, dtype=float)
    if fz is not None and np.all(w > 0.0):
        alpha = float(fz.order)
        ln_shift = LN10 * material.log_shift(temperature) + math.log(fz.relaxation_time)
        r = np.exp(alpha * (np.log(w) + ln_shift))
        xr = r * math.cos(0.5 * math.pi * alpha)
        xi = r * math.sin(0.5 * math.pi * alpha)
        one = 1.0 + xr
        inv = 1.0 / (one * one + xi * xi)
        g0, g_inf = float(fz.relaxed_modulus), float(fz.unrelaxed_modulus)
        storage = (g0 * one + g_inf * (xr * one + xi * xi)) * inv
        loss = ((g_inf - g0) * xi) * inv
        # not finite only when r overflows (a shift a_T far beyond any use)
        if np.isfinite(np.sum(storage) + np.sum(loss)):
            return storage, loss
    g = material.complex_modulus(w / TWO_PI, temperature)
    return np.real(g), np.imag(g)


def complex_modulus(
    material: Material, omega: np.ndarray | float, temperature: np.ndarray | float
) -> np.ndarray:
    """G*(f, T) at ``omega`` [rad/s] and ``temperature`` [degC] from :func:`modulus_parts`.
    [Pa]"""
    return complex_of_parts(*modulus_parts(material, omega, temperature))


@dataclass(frozen=True)
class Ring:
    """A realised ring: geometry, elastomer and ring metal. Stiffness is ``g G*(f, T)``."""

    geometry: RingGeometry
    material: Material
    ring_material: Material

    @property
    def inertia(self) -> float:
        """J_a of the two half-rings. [kg m^2]"""
        return self.geometry.inertia(self.ring_material.density)

    @property
    def mass(self) -> float:
        """[kg]"""
        return self.geometry.mass(self.ring_material.density)

    def complex_stiffness(
        self, frequency_hz: np.ndarray | float, temperature: np.ndarray | float
    ) -> np.ndarray:
        """``k* = g G*(f, T)``. [N m/rad]"""
        return self.geometry.geometry_factor * self.material.complex_modulus(
            frequency_hz, temperature
        )

    def tuned_frequency_hz(self, temperature: float) -> float:
        """f_a where ``g G'(f_a, T) = J_a (2 pi f_a)^2`` (axle held fixed). [Hz]"""
        return tuned_frequency_hz(
            self.geometry.geometry_factor, self.inertia, self.material, temperature
        )

    def mounted(self, absorber: Absorber) -> Mounted:
        """The ring as the spring and inertia of ``absorber`` on the model."""
        return Mounted(
            absorber.with_parameters(inertia=self.inertia),
            self.material,
            self.geometry.geometry_factor,
        )


def material_spring(material: Material, temperature: float) -> MaterialSpring:
    """The layer's spring ``k*(omega) = g G*(f, T)`` as a material spring of scale g [m^3]
    (physics.md §3), at ``temperature`` [degC]."""
    t = float(temperature)
    return MaterialSpring(lambda w, g: g * complex_modulus(material, w, t), "viscoelastic")


def tuned_frequency_hz(
    geometry_factor_m3: float, inertia: float, material: Material, temperature: float
) -> float:
    """Frequency at which ``g G'(f, T) = J (2 pi f)^2``, by Brent on log f. [Hz]"""
    spring = material_spring(material, temperature)
    return spring.tuned_omega(geometry_factor_m3, inertia) / TWO_PI


def tuned_frequencies_hz(
    geometry_factor_m3: np.ndarray | float,
    inertia: np.ndarray | float,
    material: Material,
    temperatures: np.ndarray,
    *,
    iterations: int = 64,
) -> np.ndarray:
    """:func:`tuned_frequency_hz` at every temperature [degC] (and geometry factor [m^3] and
    inertia [kg m^2], broadcast against the temperatures) at once: bisection on log f over
    1 mHz - 10 MHz of ``log(g G'(f, T)) - log(J (2 pi f)^2)`` (decreasing in f: G' grows
    slower than f^2), ``iterations`` halvings (64: the bracket below the float spacing of
    log f). Elementwise: each value is the one a call for that element alone gives. [Hz]"""
    t = np.asarray(temperatures, dtype=float)
    shape = np.broadcast_shapes(t.shape, np.shape(geometry_factor_m3), np.shape(inertia))
    storage = _storage_of_log_omega(material, t)
    log_g = np.log(geometry_factor_m3)
    log_j = np.log(inertia)
    lo = np.full(shape, np.log(1e-3))
    hi = np.full(shape, np.log(1e7))
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        u = mid + np.log(TWO_PI)  # ln omega
        above = log_g + np.log(storage(u)) > log_j + 2.0 * u
        lo, hi = np.where(above, mid, lo), np.where(above, hi, mid)
    return np.exp(0.5 * (lo + hi))


def _storage_of_log_omega(material: Material, temperature: np.ndarray):
    """``u -> G'(e^u / 2 pi, T)`` [Pa] at the fixed ``temperature`` [degC], u = ln omega; for a
    fractional Zener elastomer the temperature's part of :func:`modulus_parts` (the shift)
    computed once."""
    fz = material.spec.fractional_zener
    if fz is None:
        return lambda u: modulus_parts(material, np.exp(u), temperature)[0]
    alpha = float(fz.order)
    beta = alpha * (np.log(10.0) * material.log_shift(temperature) + np.log(fz.relaxation_time))
    c, s = np.cos(0.5 * np.pi * alpha), np.sin(0.5 * np.pi * alpha)
    g0, g_inf = float(fz.relaxed_modulus), float(fz.unrelaxed_modulus)

    def storage(u: np.ndarray) -> np.ndarray:
        r = np.exp(alpha * u + beta)
        xr, xi = r * c, r * s
        one = 1.0 + xr
        return (g0 * one + g_inf * (xr * one + xi * xi)) / (one * one + xi * xi)

    return storage


@dataclass(frozen=True)
class Mounted:
    """An absorber on the model: the core's Kelvin-Voigt/hysteretic spring, or, with a
    ``material``, a viscoelastic layer whose spring is ``g G*(f, T)``."""

    absorber: Absorber
    material: Material | None = None  # elastomer of the layer
    geometry_factor: float = 0.0  # g [m^3]

    @property
    def inertia(self) -> float:
        return self.absorber.inertia

    def spring(self, omega: np.ndarray, temperature: float) -> np.ndarray:
        """Complex spring k* between axle and inertia at ``omega`` [rad/s]. [N m/rad]"""
        ring = self.ring_spring(temperature)
        if ring is not None:
            return ring(omega)
        a = self.absorber
        return a.stiffness * (1.0 + 1j * a.loss_factor) + 1j * omega * a.damping

    def ring_spring(self, temperature: float) -> Spring | None:
        """The layer's ``g G*(f, T)`` as ``omega -> k*`` (None without a material)."""
        if self.material is None:
            return None
        return material_spring(self.material, temperature).bound(self.geometry_factor)

    def tuned_frequency_hz(self, temperature: float) -> float:
        """Absorber frequency with the axle held fixed. [Hz]"""
        if self.material is None:
            return self.absorber.tuned_frequency_hz
        return tuned_frequency_hz(self.geometry_factor, self.inertia, self.material, temperature)

    def equivalent_damping_ratios(self, temperatures: np.ndarray) -> np.ndarray:
        """:meth:`equivalent_damping_ratio` at every temperature [degC] (n,) at once, the
        ring's tuning by :func:`tuned_frequencies_hz`. [-]"""
        t = np.asarray(temperatures, dtype=float)
        if self.material is None:
            return np.full(t.shape, self.absorber.equivalent_damping_ratio)
        f = tuned_frequencies_hz(self.geometry_factor, self.inertia, self.material, t)
        return 0.5 * np.asarray(self.material.loss_factor(f, t), dtype=float)

    def equivalent_damping_ratio(self, temperature: float) -> float:
        """Its damping as an equivalent ratio at its tuning, eta / 2 of the elastomer for a
        ring (sets the peak finder's grid). [-]"""
        if self.material is not None:
            f = self.tuned_frequency_hz(temperature)
            return 0.5 * float(self.material.loss_factor(f, temperature))
        return self.absorber.equivalent_damping_ratio


@dataclass(frozen=True)
class RingSpring:
    """A viscoelastic ring's spring ``k*(omega, T) = g G*(f, T)`` on one absorber of a design
    batch (:mod:`dvatool.model.fastpeak`, the sensitivity studies).

    The batch's ``stiffness`` and ``damping`` of that absorber are read as the ring's
    values at its nominal tuning (``k_a = g G'(f_a, T_0)``, ``c_a = g G''(f_a, T_0) / omega_a``)
    and scale the storage and loss parts of the spring at every frequency and temperature:
    ``k*(omega, T) = k_a G'(f, T) / G'_0 + j c_a omega_a G''(f, T) / G''_0``, which is
    ``g G*(f, T)`` for the nominal k_a, c_a (a factor on k_a scales g, a factor on c_a the
    elastomer's loss modulus).
    """

    material: Material
    omega_a: float  # [rad/s] nominal tuning omega_a = 2 pi f_a
    storage0: float  # G'(f_a, T_0) [Pa]
    loss0: float  # G''(f_a, T_0) [Pa]

    def parts(
        self, omega: np.ndarray, temperature: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(G' / G'_0, G'' / G''_0) at ``omega`` [rad/s] and ``temperature`` [degC]."""
        storage, loss = modulus_parts(self.material, omega, temperature)
        return storage / self.storage0, loss / self.loss0

    def spring(
        self,
        omega: np.ndarray,
        temperature: np.ndarray | float,
        stiffness: np.ndarray | float,
        damping: np.ndarray | float,
    ) -> np.ndarray:
        """k*(omega, T) for the batch's k_a, c_a. [N m/rad]"""
        sp, lp = self.parts(omega, temperature)
        # without the temporaries of ``storage + 1j * loss`` (the fast peak finder's inner loop)
        return complex_of_parts(stiffness * sp, (damping * self.omega_a) * lp)
