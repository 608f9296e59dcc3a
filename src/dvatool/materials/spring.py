"""Material springs: an absorber spring whose damping follows from its stiffness (physics.md §3).

A material spring is a complex spring ``k*(omega; s) = law(omega, s)`` known at every frequency,
with one free scale s that a designer chooses (k_a for a constant loss factor, a ring's geometry
factor g for ``g G*(f, T)``); the material fixes the damping (seed §3.4: "stiffness and damping
properties of viscoelastic materials cannot be chosen independently"). Three kinds:

- hysteretic, constant eta: ``k*(omega) = k_a (1 + j eta)`` (:func:`hysteretic_spring`);
- Kelvin-Voigt, constant eta at the tuning: ``k*(omega) = k_a + j omega eta sqrt(k_a J_a)``
  (:func:`voigt_spring`);
- a viscoelastic ring's ``g G*(f, T)`` (:func:`dvatool.ring.mounted.material_spring`).

:func:`dvatool.design.optimise.material_design` tunes any of them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Literal

import numpy as np

from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TWO_PI

DampingModel = Literal["hysteretic", "voigt"]

SpringLaw = Callable[[np.ndarray, float], np.ndarray]
"""``(omega [rad/s] (n_freq,), s) -> k*(omega; s) [N m/rad] (n_freq,)``."""


@dataclass(frozen=True)
class MaterialSpring:
    """An absorber spring whose damping comes from its material: ``k*(omega) = law(omega, s)``.

    The one free scale s is what a designer chooses (k_a for a constant loss factor, the ring's
    geometry factor g [m^3] for ``g G*(f, T)``); the material then fixes the damping at every
    frequency (seed §3.4). ``Re k*`` must be proportional to s (true of all three kinds).

    Attributes
    ----------
    law : the complex spring for a scale s. [N m/rad]
    model : "hysteretic", "voigt" or "viscoelastic" (reported as ``damping_model``).
    """

    law: SpringLaw
    model: str = "viscoelastic"

    def __call__(self, omega: np.ndarray, scale: float) -> np.ndarray:
        """``k*(omega; s)``. [N m/rad]"""
        return np.asarray(self.law(np.asarray(omega, dtype=float), float(scale)))

    def bound(self, scale: float) -> Spring:
        """The spring of scale s as ``omega -> k*(omega)``."""
        return partial(self.__call__, scale=float(scale))

    def scale_for(self, stiffness: float, omega: float) -> float:
        """The scale s whose real stiffness at ``omega`` [rad/s] is ``stiffness`` [N m/rad]."""
        return float(stiffness / np.real(self(np.array([omega]), 1.0)[0]))

    def tuned_omega(self, scale: float, inertia: float) -> float:
        """omega_a where ``Re k*(omega_a) = J_a omega_a^2`` (axle held fixed), by Brent on
        log f over 1 mHz - 10 MHz. [rad/s]"""
        from scipy.optimize import brentq

        def gap(log_f: float) -> float:
            w = TWO_PI * np.exp(log_f)
            return float(np.log(np.real(self(np.array([w]), scale)[0])) - np.log(inertia * w**2))

        return TWO_PI * float(np.exp(brentq(gap, np.log(1e-3), np.log(1e7), xtol=1e-12)))

    def absorber_parameters(self, scale: float, inertia: float) -> tuple[float, float, float]:
        """(k_a, c_a, eta) of the spring of scale s at its tuning: ``k_a = Re k*``, and the
        hysteretic ``eta = Im k* / Re k*`` (model "hysteretic", exact at every frequency) or the
        Kelvin-Voigt ``c_a = Im k* / omega_a`` (otherwise; exact for "voigt", the equivalent at
        the tuning for a viscoelastic material, physics.md §3). [N m/rad], [N m s/rad], [-]"""
        w = self.tuned_omega(scale, inertia)
        kappa = complex(self(np.array([w]), scale)[0])
        if self.model == "hysteretic":
            return kappa.real, 0.0, kappa.imag / kappa.real
        return kappa.real, kappa.imag / w, 0.0


def hysteretic_spring(loss_factor: float) -> MaterialSpring:
    """``k*(omega) = k_a (1 + j eta)`` at every frequency (s = k_a). [N m/rad]"""
    eta = float(loss_factor)
    return MaterialSpring(
        lambda w, s: np.full(np.shape(w), s * (1.0 + 1j * eta), dtype=complex), "hysteretic"
    )


def voigt_spring(loss_factor: float, inertia: float) -> MaterialSpring:
    """Kelvin-Voigt with ``c_a = eta k_a / omega_a = eta sqrt(k_a J_a)`` (physics.md §3):
    ``k*(omega) = k_a + j omega eta sqrt(k_a J_a)`` (s = k_a). [N m/rad]"""
    eta, ja = float(loss_factor), float(inertia)
    return MaterialSpring(lambda w, s: s + 1j * w * (eta * np.sqrt(s * ja)), "voigt")


def loss_factor_spring(
    loss_factor: float, damping_model: DampingModel, inertia: float
) -> MaterialSpring:
    """The constant-loss-factor spring of ``damping_model`` for an absorber of ``inertia``."""
    if damping_model == "voigt":
        return voigt_spring(loss_factor, inertia)
    return hysteretic_spring(loss_factor)
