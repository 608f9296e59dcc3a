"""The viscoelastic ring that realises an absorber (seed §3.3, Figure 6; physics.md §3).

Two steel half-rings (together an annulus of inner radius r_o = r_i + h, outer radius R, width
L) bonded to the axle (radius r_i) by an elastomer layer of thickness h:

- torsional stiffness of the bonded annular layer in shear, exact (physics.md §3):
  ``k = 4 pi G L / (1/r_i^2 - 1/r_o^2)``, tending to ``2 pi G r_i^3 L / h`` as h -> 0;
- inertia of the two half-rings: ``J = 1/2 rho pi L (R^4 - r_o^4)``.

Since both k and J are proportional to L, the ring's tuning ``omega_a^2 = k / J =
8 G / (rho (1/r_i^2 - 1/r_o^2) (R^4 - r_o^4))`` depends on h and R only; L then sets the
inertia. :func:`size_ring` uses this to find (h, R, L) for a target (J_a, k_a) inside the
constraints, or the closest feasible ring (the same tuning and the largest inertia that fits).

With a real elastomer the damping is not free: the complex stiffness is ``g G*(f, T)`` with the
ring's geometry factor ``g = 4 pi L / (1/r_i^2 - 1/r_o^2)`` [m^3], so choosing k_a fixes the
damping (c_a = eta k_a / omega_a, Kelvin-Voigt equivalent at the tuning). That spring is a
:class:`dvatool.materials.spring.MaterialSpring` of scale g (:func:`material_spring`); the
material-constrained optimum over g for the given inertia is
:func:`dvatool.design.optimise.material_design`, the same routine as the constant-loss-factor
method's.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from dvatool.design.absorber import Absorber, rolling_receptance_with
from dvatool.materials.models import Material
from dvatool.materials.spring import MaterialSpring
from dvatool.model.complexmath import complex_of_parts
from dvatool.model.peaks import (
    band_edges,
    golden_section_max,
    grid_points,
    smallest_damping_ratio,
)
from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TWO_PI, TorsionModel

# --------------------------------------------------------------------------------------------
# Geometry (pure, vectorised)
# --------------------------------------------------------------------------------------------


def layer_compliance_factor(axle_radius: np.ndarray, layer_thickness: np.ndarray) -> np.ndarray:
    """``c(h) = 1/r_i^2 - 1/r_o^2`` with r_o = r_i + h. [1/m^2]"""
    ri = np.asarray(axle_radius, dtype=float)
    ro = ri + np.asarray(layer_thickness, dtype=float)
    return 1.0 / ri**2 - 1.0 / ro**2


def geometry_factor(
    axle_radius: np.ndarray, layer_thickness: np.ndarray, width: np.ndarray
) -> np.ndarray:
    """``g = 4 pi L / (1/r_i^2 - 1/r_o^2)``, so that the layer's stiffness is ``k = g G``. [m^3]"""
    return (
        4.0
        * np.pi
        * np.asarray(width, dtype=float)
        / layer_compliance_factor(axle_radius, layer_thickness)
    )


def annulus_stiffness(
    shear_modulus: np.ndarray,
    width: np.ndarray,
    axle_radius: np.ndarray,
    layer_thickness: np.ndarray,
) -> np.ndarray:
    """Torsional stiffness of a bonded annular layer in shear (physics.md §3). [N m/rad]

    The torque T is carried at every radius r by the shear stress ``tau = T / (2 pi r^2 L)``;
    integrating the shear strain ``tau / G`` over r_i..r_o gives the twist, hence
    ``k = 4 pi G L / (1/r_i^2 - 1/r_o^2)``.

    Parameters
    ----------
    shear_modulus : G (real, or complex G* for a complex stiffness). [Pa]
    width : L, axial length of the layer. [m]
    axle_radius : r_i. [m]
    layer_thickness : h = r_o - r_i. [m]
    """
    return np.asarray(shear_modulus) * geometry_factor(axle_radius, layer_thickness, width)


def thin_layer_stiffness(
    shear_modulus: np.ndarray,
    width: np.ndarray,
    axle_radius: np.ndarray,
    layer_thickness: np.ndarray,
) -> np.ndarray:
    """Thin-layer limit of :func:`annulus_stiffness`, ``2 pi G r_i^3 L / h``. [N m/rad]"""
    ri = np.asarray(axle_radius, dtype=float)
    return (
        2.0
        * np.pi
        * np.asarray(shear_modulus)
        * ri**3
        * np.asarray(width, dtype=float)
        / np.asarray(layer_thickness, dtype=float)
    )


def half_rings_inertia(
    density: np.ndarray, width: np.ndarray, inner_radius: np.ndarray, outer_radius: np.ndarray
) -> np.ndarray:
    """Polar inertia of the two half-rings, ``1/2 rho pi L (R^4 - r_o^4)`` (physics.md §3).

    Parameters
    ----------
    density : rho of the ring metal. [kg/m^3]
    width : L. [m]
    inner_radius : r_o, the rings' bore (axle radius plus layer). [m]
    outer_radius : R. [m]

    Returns
    -------
    J [kg m^2].
    """
    ro = np.asarray(inner_radius, dtype=float)
    big = np.asarray(outer_radius, dtype=float)
    return 0.5 * np.asarray(density) * np.pi * np.asarray(width) * (big**4 - ro**4)


def half_rings_mass(
    density: np.ndarray, width: np.ndarray, inner_radius: np.ndarray, outer_radius: np.ndarray
) -> np.ndarray:
    """Mass of the two half-rings, ``rho pi L (R^2 - r_o^2)``. [kg]"""
    ro = np.asarray(inner_radius, dtype=float)
    big = np.asarray(outer_radius, dtype=float)
    return np.asarray(density) * np.pi * np.asarray(width) * (big**2 - ro**2)


def outer_radius_for_tuning(
    shear_modulus: np.ndarray,
    density: np.ndarray,
    omega: np.ndarray,
    axle_radius: np.ndarray,
    layer_thickness: np.ndarray,
) -> np.ndarray:
    """Outer radius that tunes the ring to ``omega``: ``R^4 = r_o^4 + 8 G / (rho omega^2 c(h))``.

    From ``omega^2 = k / J`` with the two formulas above; independent of the width. [m]
    """
    ro = np.asarray(axle_radius, dtype=float) + np.asarray(layer_thickness, dtype=float)
    c = layer_compliance_factor(axle_radius, layer_thickness)
    return (ro**4 + 8.0 * np.asarray(shear_modulus) / (density * omega**2 * c)) ** 0.25


def width_for_stiffness(
    stiffness: np.ndarray,
    shear_modulus: np.ndarray,
    axle_radius: np.ndarray,
    layer_thickness: np.ndarray,
) -> np.ndarray:
    """Layer width giving ``stiffness``: ``L = k c(h) / (4 pi G)``. [m]"""
    c = layer_compliance_factor(axle_radius, layer_thickness)
    return np.asarray(stiffness) * c / (4.0 * np.pi * np.asarray(shear_modulus))


# --------------------------------------------------------------------------------------------
# Sizing
# --------------------------------------------------------------------------------------------

CONSTRAINT_NAMES = {
    "max_width": "max_width (free axle length)",
    "max_outer_radius": "max_outer_radius (clearance)",
    "layer_thickness[0]": "layer_thickness[0] (thinnest layer)",
    "layer_thickness[1]": "layer_thickness[1] (thickest layer)",
}


@dataclass(frozen=True)
class RingConstraints:
    """Where the ring must fit (SI)."""

    axle_radius: float  # m
    max_outer_radius: float  # m
    max_width: float  # m
    min_layer_thickness: float  # m
    max_layer_thickness: float  # m


@dataclass(frozen=True)
class RingGeometry:
    """Dimensions of a ring on the axle (SI)."""

    axle_radius: float  # r_i [m]
    layer_thickness: float  # h [m]
    outer_radius: float  # R [m]
    width: float  # L [m]

    @property
    def ring_bore(self) -> float:
        """r_o = r_i + h, the half-rings' inner radius. [m]"""
        return self.axle_radius + self.layer_thickness

    @property
    def geometry_factor(self) -> float:
        """g, with k = g G. [m^3]"""
        return float(geometry_factor(self.axle_radius, self.layer_thickness, self.width))

    def inertia(self, density: float) -> float:
        """[kg m^2]"""
        return float(half_rings_inertia(density, self.width, self.ring_bore, self.outer_radius))

    def mass(self, density: float) -> float:
        """[kg]"""
        return float(half_rings_mass(density, self.width, self.ring_bore, self.outer_radius))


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
    # lowers the frequency most, L for the inertia (capped by max_width)
    i = int(np.argmin(r_h))
    hh = float(h[i])
    ro = ri + hh
    big = c.max_outer_radius
    length = min(c.max_width, 2.0 * inertia / (density * np.pi * (big**4 - ro**4)))
    geo = RingGeometry(ri, hh, big, float(length))
    f_got = np.sqrt(shear_modulus * geo.geometry_factor / geo.inertia(density)) / TWO_PI
    message = (
        f"the elastomer is too stiff for this tuning inside max_outer_radius: the ring tunes to "
        f"{f_got:.4g} Hz instead of {np.sqrt(omega2) / TWO_PI:.4g} Hz; a thicker layer, a "
        "softer material or more radial clearance would be needed"
    )
    return Sizing(geo, False, _active(hh, big, geo.width, c) or ("max_outer_radius",), message)


# --------------------------------------------------------------------------------------------
# A ring on the model
# --------------------------------------------------------------------------------------------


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
    return MaterialSpring(lambda w, g: g * material.complex_modulus(w / TWO_PI, t), "viscoelastic")


def tuned_frequency_hz(
    geometry_factor_m3: float, inertia: float, material: Material, temperature: float
) -> float:
    """Frequency at which ``g G'(f, T) = J (2 pi f)^2``, by Brent on log f. [Hz]"""
    spring = material_spring(material, temperature)
    return spring.tuned_omega(geometry_factor_m3, inertia) / TWO_PI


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
        # without the temporaries of ``storage + 1j * loss`` (the fast peak finder's inner loop)
        return complex_of_parts(stiffness * sp, (damping * self.omega_a) * lp)


def receptance_with_rings(
    model: TorsionModel,
    omega: np.ndarray,
    station: str,
    mounted: Sequence[Mounted],
    temperature: float,
) -> np.ndarray:
    """Rolling-direction receptance at ``station`` with frequency-dependent absorber springs.

    Like :func:`dvatool.model.receptance.rolling_receptance`, with each absorber's compliance
    ``1 / k*(omega) - 1 / (omega^2 J_a)`` (physics.md §2) and k* from the elastomer's G*(f, T)
    for a ring. [m/N]
    """
    return rolling_receptance_with(
        model,
        np.asarray(omega, dtype=float),
        station,
        [m.absorber for m in mounted],
        springs=[m.ring_spring(temperature) for m in mounted],
    )


def _receptance_at(
    model: TorsionModel,
    omega: np.ndarray,
    station: str,
    mounted: Sequence[Mounted],
    temperature: np.ndarray,
) -> np.ndarray:
    """|R| at the points ``omega`` [rad/s] (n,), each at its ``temperature`` [degC] (n,). [m/N]"""

    def spring(m: Mounted) -> Spring | None:
        if m.material is None:
            return None
        material, g = m.material, m.geometry_factor
        return lambda w: g * material.complex_modulus(w / TWO_PI, temperature)

    r = rolling_receptance_with(
        model, omega, station, [m.absorber for m in mounted], springs=[spring(m) for m in mounted]
    )
    return np.abs(r)


def band_peaks(
    model: TorsionModel,
    station: str,
    mode: int,
    mounted: Sequence[Mounted],
    temperatures: Sequence[float] | np.ndarray,
    *,
    refine_within_db: float = 2.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Resonance peak of |R| in the mode's band (physics.md §2) with ``mounted``, at every
    temperature.

    :func:`dvatool.model.peaks.band_peaks`' resonance peak for all temperatures at once: one log
    grid (spaced by the smallest damping ratio present at any of the temperatures) evaluated for
    every temperature in one call; every interior local maximum within ``refine_within_db`` of
    its row's largest interior one refined by one vectorised golden-section search; the largest
    kept, a band edge only for a row with no interior maximum.

    Parameters
    ----------
    model : the wheelset.
    station : response station.
    mode : torsional mode number.
    mounted : the absorbers installed.
    temperatures : (n_T,). [degC]

    Returns
    -------
    omega_peak (n_T,) [rad/s], peak |R| (n_T,) [m/N].
    """
    temps = np.atleast_1d(np.asarray(temperatures, dtype=float))
    lo, hi = band_edges(model, mode)
    zmin = min(
        smallest_damping_ratio(model, [m.equivalent_damping_ratio(float(t)) for m in mounted])
        for t in np.unique(temps)
    )
    x = np.linspace(np.log(lo), np.log(hi), grid_points(lo, hi, zmin))
    n_t, n_x = temps.size, x.size
    with np.errstate(divide="ignore", invalid="ignore"):
        v = _receptance_at(
            model, np.tile(np.exp(x), n_t), station, mounted, np.repeat(temps, n_x)
        ).reshape(n_t, n_x)
    if not np.all(np.isfinite(v)):
        raise FloatingPointError("receptance is not finite inside the band")
    # rows without an interior maximum: the higher band edge
    edge = np.where(v[:, 0] >= v[:, -1], 0, n_x - 1)
    best_x, best_v = x[edge], v[np.arange(n_t), edge]
    inner = (v[:, 1:-1] > v[:, :-2]) & (v[:, 1:-1] >= v[:, 2:])
    inner_v = np.where(inner, v[:, 1:-1], -np.inf)
    top = inner_v.max(axis=1)
    inner &= inner_v >= top[:, None] * 10 ** (-refine_within_db / 20)
    rows, cols = np.nonzero(inner)
    cols = cols + 1
    if rows.size:
        t_rows = temps[rows]
        xs, vs = golden_section_max(
            lambda w: _receptance_at(model, w, station, mounted, t_rows), x[cols - 1], x[cols + 1]
        )
        # golden section returns the better of its last two points: never below the grid value
        grid_v = v[rows, cols]
        xs = np.where(vs > grid_v, xs, x[cols])
        vs = np.maximum(vs, grid_v)
        order = np.lexsort((vs, rows))  # per row, its largest refined maximum last
        last = np.r_[rows[order][1:] != rows[order][:-1], True]
        r_best, x_best, v_best = rows[order][last], xs[order][last], vs[order][last]
        best_x[r_best] = x_best
        best_v[r_best] = v_best
    return np.exp(best_x), best_v


def band_peak(
    model: TorsionModel,
    station: str,
    mode: int,
    mounted: Sequence[Mounted],
    temperature: float,
) -> tuple[float, float]:
    """Resonance peak of |R| in the mode's band (physics.md §2: the highest local maximum inside
    the band, an edge only when there is none) with ``mounted``. [rad/s], [m/N]

    :func:`band_peaks` at one temperature (one definition of the ring's peak).
    """
    w, p = band_peaks(model, station, mode, mounted, [temperature])
    return float(w[0]), float(p[0])


def attenuation_db(
    model: TorsionModel,
    station: str,
    mode: int,
    mounted: Sequence[Mounted],
    temperature: float,
) -> float:
    """20 log10(band peak without / with ``mounted``) (physics.md §2). [dB]"""
    _, p0 = band_peak(model, station, mode, (), temperature)
    _, p1 = band_peak(model, station, mode, mounted, temperature)
    return float(20.0 * np.log10(p0 / p1))
