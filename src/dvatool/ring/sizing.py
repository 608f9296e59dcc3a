"""Sizing a ring inside its clearances (physics.md §3).

:func:`size_ring` finds the layer thickness h, outer radius R and width L realising a target
(J_a, k_a) inside the constraints, or the closest feasible ring (the same tuning and the
largest inertia that fits). The worst-case search (:mod:`dvatool.ring.worstcase`) works on
(J, g) instead: :func:`largest_inertia`, :func:`smallest_width`, :func:`fitting_scale_range`
say which rings of inertia J and geometry factor g fit (vectorised over g).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from dvatool.model.wheelset import TWO_PI
from dvatool.ring.geometry import (
    RingConstraints,
    RingGeometry,
    half_rings_inertia,
    layer_compliance_factor,
    outer_radius_for_tuning,
    width_for_stiffness,
)

if TYPE_CHECKING:
    from dvatool.ring.schema import RingSpec

THICKNESS_POINTS = 400  # layer thicknesses scanned by the feasibility functions


def spec_constraints(spec: RingSpec, max_width: float | None = None) -> RingConstraints:
    """The clearances of an ``[absorbers.ring]`` section (``max_width`` replaced when given:
    one ring's share of the free axle length). [m]"""
    return RingConstraints(
        axle_radius=spec.axle_radius,
        max_outer_radius=spec.max_outer_radius,
        max_width=spec.max_width if max_width is None else max_width,
        min_layer_thickness=spec.layer_thickness[0],
        max_layer_thickness=spec.layer_thickness[1],
    )


CONSTRAINT_NAMES = {
    "max_width": "max_width (free axle length)",
    "max_outer_radius": "max_outer_radius (clearance)",
    "layer_thickness[0]": "layer_thickness[0] (thinnest layer)",
    "layer_thickness[1]": "layer_thickness[1] (thickest layer)",
}


@dataclass(frozen=True)
class Sizing:
    """Result of :func:`size_ring`: the ring, whether it meets the targets, and why not.

    ``limits`` are the constraints active at the chosen ring (the config keys of
    ``CONSTRAINT_NAMES``);
    when ``feasible`` is False they are the ones that bind, and the ring is the closest feasible
    one: the target tuning with the largest inertia that fits, or, when even that tuning cannot
    be reached, the lowest tuning that fits.
    """

    geometry: RingGeometry
    feasible: bool
    limits: tuple[str, ...]
    message: str = ""


def _active(h: float, radius: float, width: float, cons: RingConstraints) -> tuple[str, ...]:
    tol = 1e-6
    out = []
    if width >= cons.max_width * (1 - tol):
        out.append("max_width")
    if radius >= cons.max_outer_radius * (1 - tol):
        out.append("max_outer_radius")
    if h <= cons.min_layer_thickness * (1 + tol):
        out.append("layer_thickness[0]")
    if h >= cons.max_layer_thickness * (1 - tol):
        out.append("layer_thickness[1]")
    return tuple(out)


def _refine(fun: Callable[[float], float], a: float, b: float) -> float:
    """Root of ``fun`` between a (fun <= 0) and b (fun > 0), the feasible end returned."""
    from scipy.optimize import brentq

    root = brentq(fun, a, b, xtol=1e-12 * max(a, b), rtol=1e-12)
    # step to the feasible side of the root
    return root if fun(root) <= 0 else a + (root - a) * (1 - 1e-9)


def size_ring(
    inertia: float,
    stiffness: float,
    shear_modulus: float,
    density: float,
    constraints: RingConstraints,
    *,
    points: int = 2001,
) -> Sizing:
    """Layer thickness h, outer radius R and width L realising (J_a, k_a) (physics.md §3).

    For each h the tuning fixes R (:func:`outer_radius_for_tuning`) and k_a fixes L
    (:func:`width_for_stiffness`); among the h that fit, the thickest layer is chosen (the
    least strain in the elastomer and the least sensitivity of k_a to a thickness tolerance).
    When none fits, see :class:`Sizing`.

    Parameters
    ----------
    inertia : J_a. [kg m^2]
    stiffness : k_a at the tuning frequency. [N m/rad]
    shear_modulus : G' of the elastomer at the tuning frequency and design temperature. [Pa]
    density : rho of the ring metal. [kg/m^3]
    constraints : the space available.
    """
    c = constraints
    ri = c.axle_radius
    omega2 = stiffness / inertia
    h = np.geomspace(c.min_layer_thickness, c.max_layer_thickness, points)
    if c.max_layer_thickness == c.min_layer_thickness:
        h = h[:1]

    def radius(hh):
        return outer_radius_for_tuning(shear_modulus, density, np.sqrt(omega2), ri, hh)

    def width(hh):
        return width_for_stiffness(stiffness, shear_modulus, ri, hh)

    def excess(hh):  # > 0 where a constraint is violated
        return float(max(radius(hh) / c.max_outer_radius, width(hh) / c.max_width) - 1.0)

    r_h, w_h = radius(h), width(h)
    fits = (r_h <= c.max_outer_radius) & (w_h <= c.max_width)
    if fits.any():
        i = int(np.flatnonzero(fits)[-1])
        hh = float(h[i])
        if i + 1 < h.size:
            hh = _refine(excess, hh, float(h[i + 1]))
        geo = RingGeometry(
            ri, hh, min(float(radius(hh)), c.max_outer_radius), min(float(width(hh)), c.max_width)
        )
        return Sizing(geo, True, _active(hh, geo.outer_radius, geo.width, c))

    tuned = r_h <= c.max_outer_radius
    if tuned.any():
        # the tuning fits radially but the inertia needs more width than there is: keep the
        # tuning, take the largest inertia (L = max_width), i.e. the smallest c(h): thinnest h
        i = int(np.flatnonzero(tuned)[0])
        hh = float(h[i])
        if i > 0:
            hh = _refine(lambda x: float(radius(x) / c.max_outer_radius - 1.0), hh, h[i - 1])
        geo = RingGeometry(ri, hh, min(float(radius(hh)), c.max_outer_radius), c.max_width)
        got = geo.inertia(density)
        message = (
            f"the inertia does not fit: the tuning needs R = {geo.outer_radius:.4g} m, at which "
            f"max_width gives J_a = {got:.4g} kg m^2 ({100 * got / inertia:.0f} % of "
            f"{inertia:.4g}); a wider or larger ring, or a denser ring metal, would be needed"
        )
        return Sizing(geo, False, _active(hh, geo.outer_radius, geo.width, c), message)

    # even the most compliant layer tunes too high inside the clearance: R = max, the h that
    # lowers the frequency most, L for the inertia (capped by max_width); among the layers that
    # leave room for the rings (r_i + h < R: a thick layer may not, the schema checks the
    # thinnest only)
    big = c.max_outer_radius
    i = int(np.argmin(np.where(ri + h < big, r_h, np.inf)))
    hh = float(h[i])
    ro = ri + hh
    length = min(c.max_width, 2.0 * inertia / (density * np.pi * (big**4 - ro**4)))
    geo = RingGeometry(ri, hh, big, float(length))
    f_got = np.sqrt(shear_modulus * geo.geometry_factor / geo.inertia(density)) / TWO_PI
    message = (
        f"the elastomer is too stiff for this tuning inside max_outer_radius: the ring tunes to "
        f"{f_got:.4g} Hz instead of {np.sqrt(omega2) / TWO_PI:.4g} Hz; a thicker layer, a "
        "softer material or more radial clearance would be needed"
    )
    return Sizing(geo, False, _active(hh, big, geo.width, c) or ("max_outer_radius",), message)


RELAX_FACTOR = 16.0  # what_fits looks this far (times, or divided for the thinnest layer)


def _relaxed(cons: RingConstraints, key: str, factor: float) -> RingConstraints:
    if key == "max_width":
        return replace(cons, max_width=cons.max_width * factor)
    if key == "max_outer_radius":
        return replace(cons, max_outer_radius=cons.max_outer_radius * factor)
    if key == "layer_thickness[0]":
        return replace(cons, min_layer_thickness=cons.min_layer_thickness / factor)
    return replace(cons, max_layer_thickness=cons.max_layer_thickness * factor)


def relaxed_value(cons: RingConstraints, key: str) -> float:
    """The value of the clearance ``key`` (a key of ``CONSTRAINT_NAMES``) in ``cons``. [m]"""
    return {
        "max_width": cons.max_width,
        "max_outer_radius": cons.max_outer_radius,
        "layer_thickness[0]": cons.min_layer_thickness,
        "layer_thickness[1]": cons.max_layer_thickness,
    }[key]


def what_fits(
    inertia: float,
    stiffness: float,
    shear_modulus: float,
    density: float,
    constraints: RingConstraints,
) -> list[tuple[str, float]]:
    """The clearances that, each changed alone, would let :func:`size_ring` realise
    (J_a, k_a): for every key of ``CONSTRAINT_NAMES`` the smallest change (within
    ``RELAX_FACTOR``) at which the ring fits, as ``(key, value [m])`` - a wider or larger
    ring, a thinner thinnest layer, a thicker thickest layer. Empty when the ring fits, or
    when no single change within the factor makes it fit. Bisection on the log of the factor
    to 0.1 %.
    """

    def fits(key: str, factor: float) -> bool:
        cons = _relaxed(constraints, key, factor)
        if cons.max_layer_thickness < cons.min_layer_thickness:
            return False
        if cons.axle_radius + cons.min_layer_thickness >= cons.max_outer_radius:
            return False
        return size_ring(inertia, stiffness, shear_modulus, density, cons, points=401).feasible

    if fits("max_width", 1.0):
        return []
    out = []
    for key in CONSTRAINT_NAMES:
        if not fits(key, RELAX_FACTOR):
            continue
        lo, hi = 0.0, float(np.log(RELAX_FACTOR))
        while hi - lo > 1e-3:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if fits(key, float(np.exp(mid))) else (mid, hi)
        out.append((key, relaxed_value(_relaxed(constraints, key, float(np.exp(hi))), key)))
    return out


def what_fits_text(found: list[tuple[str, float]], constraints: RingConstraints) -> str:
    """:func:`what_fits` as a sentence ("" when it found nothing)."""
    if not found:
        return ""
    return "it would fit with " + ", or ".join(
        f"{key} = {value:.4g} m (now {relaxed_value(constraints, key):.4g} m)"
        for key, value in found
    )


# --------------------------------------------------------------------------------------------
# Feasibility of (J, g) inside the clearances (pure, vectorised over g)
# --------------------------------------------------------------------------------------------


def _thicknesses(cons: RingConstraints) -> np.ndarray:
    if cons.max_layer_thickness == cons.min_layer_thickness:
        return np.array([cons.min_layer_thickness])
    return np.geomspace(cons.min_layer_thickness, cons.max_layer_thickness, THICKNESS_POINTS)


def largest_inertia(
    geometry_factor_m3: np.ndarray, density: float, cons: RingConstraints
) -> np.ndarray:
    """Largest J of a ring of geometry factor g inside the clearances. [kg m^2]

    Over the allowed layer thicknesses h, ``L = g c(h) / (4 pi) <= max_width`` and
    ``R = max_outer_radius``: ``J = 1/2 rho pi L (R_max^4 - r_o^4)`` (physics.md §3); 0 where no
    thickness fits (g above :func:`largest_geometry_factor`). Non-decreasing in g up to there.

    Parameters
    ----------
    geometry_factor_m3 : g. [m^3]
    density : rho of the ring metal. [kg/m^3]
    cons : the clearances.
    """
    g0 = np.asarray(geometry_factor_m3, dtype=float)
    g = g0.reshape(-1, 1)
    ri = cons.axle_radius
    # the grid of thicknesses and, exactly, the layer at which the width reaches max_width,
    # c(h*) = 4 pi L_max / g (where the largest inertia usually is)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / ri**2 - 4.0 * np.pi * cons.max_width / g
        h_star = 1.0 / np.sqrt(np.where(inv > 0, inv, np.nan)) - ri
    lo, hi = cons.min_layer_thickness, cons.max_layer_thickness
    h_star = np.where((h_star >= lo) & (h_star <= hi), h_star, lo)
    h = np.concatenate(
        [np.broadcast_to(_thicknesses(cons), (g.shape[0], _thicknesses(cons).size)), h_star], axis=1
    )
    width = g * layer_compliance_factor(ri, h) / (4.0 * np.pi)
    bore = ri + h
    j = half_rings_inertia(density, width, bore, np.maximum(cons.max_outer_radius, bore))
    best = np.max(np.where(width <= cons.max_width * (1 + 1e-12), j, 0.0), axis=1)
    return best.reshape(g0.shape)


def smallest_width(
    inertia: np.ndarray, geometry_factor_m3: np.ndarray, density: float, cons: RingConstraints
) -> np.ndarray:
    """Narrowest ring of inertia J and geometry factor g with R <= max_outer_radius. [m]

    ``L = g c(h) / (4 pi)`` grows with h, so it is the thinnest allowed layer whose ring holds J
    at ``R = max_outer_radius``; inf where none does.
    """
    j = np.asarray(inertia, dtype=float)[..., None]
    g = np.asarray(geometry_factor_m3, dtype=float)[..., None]
    h = _thicknesses(cons)
    width = g * layer_compliance_factor(cons.axle_radius, h) / (4.0 * np.pi)
    bore = cons.axle_radius + h
    cap = half_rings_inertia(density, width, bore, np.maximum(cons.max_outer_radius, bore))
    return np.min(np.where(cap >= j, width, np.inf), axis=-1)


def largest_geometry_factor(cons: RingConstraints) -> float:
    """g of the widest ring on the thinnest layer, ``4 pi max_width / c(h_min)``. [m^3]"""
    c = layer_compliance_factor(cons.axle_radius, cons.min_layer_thickness)
    return float(4.0 * np.pi * cons.max_width / c)


def fitting_scale_range(
    inertia: float, density: float, cons: RingConstraints
) -> tuple[float, float] | None:
    """``[g_lo, g_max]``: the geometry factors of rings that hold ``inertia`` inside the
    clearances (None when none does). [m^3]"""
    from scipy.optimize import brentq

    g_max = largest_geometry_factor(cons)
    if largest_inertia(g_max, density, cons) < inertia:
        return None
    lo = g_max
    while largest_inertia(lo, density, cons) >= inertia and lo > 1e-12 * g_max:
        lo /= 2.0
    if lo <= 1e-12 * g_max:
        return lo, g_max

    def gap(x: float) -> float:
        return float(largest_inertia(np.exp(x), density, cons) - inertia)

    x = brentq(lambda x: gap(x) if gap(x) < 0 else max(gap(x), 1e-30), np.log(lo), np.log(g_max))
    # the feasible side of the root
    g_lo = float(np.exp(x))
    while largest_inertia(g_lo, density, cons) < inertia:
        g_lo *= 1.0 + 1e-9
    return g_lo, g_max
