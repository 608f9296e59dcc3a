"""Physical dimensions of dvatool's quantities, and the metadata of every numeric input field.

A :class:`Dimension` names the SI dimension m^length kg^mass s^time of a quantity and its unit.
A :class:`Quantity` is what a numeric field of the input file declares, once, on the field
(``Annotated[Positive, Quantity(LENGTH, plausible=(0.02, 0.3), what="an axle diameter",
slips=(MM, CM))]``): its dimension, its plausible range and the unit slips a value out of range
may be. :func:`dvatool.io.fields.field_quantities` collects them from the schema; the input
half of :data:`dvatool.scaling.rules.SCALING_TABLE`, :func:`dvatool.plausibility.plausible_ranges`,
the descriptions of ``dvatool schema`` and the report's units table are derived from them.
:attr:`Dimension.exponent` is the power of the length factor e that the dimension takes under
the similitude laws of seed §5.1 (physics.md §5: same materials, same speed V, so a length
scales as e, a mass as e³ and a time as e).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Dimension:
    """A physical dimension by its SI base powers m^length kg^mass s^time.

    ``count`` marks integers that number things (elements, mode numbers): never scaled.
    ``decibel`` marks a level 20 log10(q / q_ref) of a quantity q of these base powers (a
    roughness level in dB re 1 um): scaling adds 20 n log10 e to it instead of multiplying
    it by e^n (:meth:`shift_db`).
    """

    name: str
    unit: str
    length: int = 0
    mass: int = 0
    time: int = 0
    count: bool = False
    decibel: bool = False

    @property
    def exponent(self) -> int:
        """Power of e: length e, mass e³ (same density), time e (same speed). [-]"""
        return self.length + 3 * self.mass + self.time

    def factor(self, e: float) -> float:
        """The multiplier e^n of this dimension for length factor ``e`` (1 for a level, which
        is shifted instead: :meth:`shift_db`). [-]"""
        return 1.0 if self.decibel else float(e) ** self.exponent

    def shift_db(self, e: float) -> float:
        """What scaling adds to a level of this dimension, 20 n log10 e (0 unless
        ``decibel``). [dB]"""
        return 20.0 * self.exponent * math.log10(float(e)) if self.decibel else 0.0


# The named dimensions of the quantities in dvatool's files (input, results, tables)
LENGTH = Dimension("length", "m", length=1)
MASS = Dimension("mass", "kg", mass=1)
MASS_PER_LENGTH = Dimension("mass per length", "kg/m", mass=1, length=-1)
INERTIA = Dimension("polar inertia", "kg m²", mass=1, length=2)
FREQUENCY = Dimension("frequency", "Hz", time=-1)
ANGULAR_SPEED = Dimension("rotational speed", "rad/s", time=-1)
TIME = Dimension("time", "s", time=1)
SPEED = Dimension("speed", "m/s", length=1, time=-1)
INVERSE_SPEED = Dimension("inverse speed", "s/m", length=-1, time=1)
FORCE = Dimension("force", "N", mass=1, length=1, time=-2)
TORQUE = Dimension("torque", "N m", mass=1, length=2, time=-2)
LINEAR_STIFFNESS = Dimension("linear stiffness", "N/m", mass=1, time=-2)
LINEAR_DAMPING = Dimension("linear damping", "N s/m", mass=1, time=-1)
TORSIONAL_STIFFNESS = Dimension("torsional stiffness", "N m/rad", mass=1, length=2, time=-2)
TORSIONAL_DAMPING = Dimension("torsional damping", "N m s/rad", mass=1, length=2, time=-1)
LINEAR_RECEPTANCE = Dimension("linear receptance", "m/N", mass=-1, time=2)
INVERSE_INERTIA = Dimension("inverse polar inertia", "1/(kg m²)", mass=-1, length=-2)
ROTATIONAL_RECEPTANCE = Dimension("rotational receptance", "rad/(N m)", mass=-1, length=-2, time=2)
MODULUS = Dimension("modulus, stress", "Pa", mass=1, length=-1, time=-2)
DENSITY = Dimension("density", "kg/m³", mass=1, length=-3)
RATIO = Dimension("dimensionless", "-")
SHAPE = Dimension("mode shape", "-")
DAMPING_RATIO = Dimension("damping ratio", "-")
LOSS_FACTOR = Dimension("loss factor", "-")
INERTIA_RATIO = Dimension("inertia ratio", "-")
ANGLE = Dimension("angle", "deg")
LEVEL = Dimension("level", "dB")
# a roughness level 20 log10(r / 1 um) (EN 15610, ISO 3095): the roughness r is a length
ROUGHNESS_LEVEL = Dimension("roughness level re 1 µm", "dB", length=1, decibel=True)
RELATIVE = Dimension("relative change (factor)", "-")
COUNT = Dimension("count, not scaled", "-", count=True)
BENDING_STIFFNESS = Dimension("bending stiffness EI", "N m²", mass=1, length=3, time=-2)
ROTARY_INERTIA_PER_LENGTH = Dimension("rotary inertia per length", "kg m", mass=1, length=1)
RATE = Dimension("rate (per day)", "1/day", time=-1)
WEAR_COEFFICIENT = Dimension("wear coefficient", "kg/J", length=-2, time=2)
H2_NORM = Dimension("band integral of |R|^2", "(m/N)² rad/s", mass=-2, time=3)
TEMPERATURE = Dimension("temperature (same conditions)", "°C")
# A material is the same at both scales (seed §5.1): its constants, including the frequencies
# and times of its viscoelastic curve, do not follow the geometry.
MATERIAL = Dimension("material property (same material)", "SI")


# --------------------------------------------------------------------------------------------
# Unit slips and the metadata of a numeric input field
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Slip:
    """A unit the value may have been written in: ``SI = value * factor + offset``."""

    unit: str
    factor: float = 1.0
    offset: float = 0.0

    def to_si(self, value: float) -> float:
        return value * self.factor + self.offset


MM = Slip("mm", 1e-3)
CM = Slip("cm", 1e-2)
GPA = Slip("GPa", 1e9)
MPA = Slip("MPa", 1e6)
G_CM3 = Slip("g/cm³", 1e3)
KG_CM2 = Slip("kg cm²", 1e-4)
KELVIN = Slip("K", 1.0, -273.15)
KMH = Slip("km/h", 1 / 3.6)
KN = Slip("kN", 1e3)
PERCENT = Slip("%", 1e-2)
RAD_S = Slip("rad/s (give Hz)", 1 / (2 * 3.141592653589793))

# Why a field has no plausible range (Quantity.unchecked): say which, or write your own reason.
COUNTED = "a count: its type bounds it"
MATERIAL_MODEL = "a constant of a material's modulus model: material_problems checks it"
USER_LIMIT = "an acceptance limit or threshold the user chooses, not a property of the rig"
SCATTER = "a scatter width: sensitivity_problems bounds it"
NOT_REVIEWED = "no plausible range reviewed yet: only the bound of its type is checked"


def number_text(value: float) -> str:
    """A value as the plausibility warnings write it (4 significant digits)."""
    return f"{value:.4g}"


def range_text(low: float, high: float, unit: str) -> str:
    """``"0.02–0.3 m"`` (no unit for ``"-"``)."""
    shown = "" if unit == "-" else f" {unit}"
    return f"{number_text(low)}–{number_text(high)}{shown}"


@dataclass(frozen=True)
class Quantity:
    """The metadata of a numeric input field, declared once on the field (``Annotated``).

    ``dimension`` gives the unit and the power of e under scaling (seed §5.1). ``plausible``
    is the range ``(low, high)`` [SI, ``range_unit``] of a railway wheelset from a 1/5 rig to
    full scale, with margin: a value outside it is a warning (:mod:`dvatool.plausibility`)
    naming ``what`` ("an axle diameter") and the first of ``slips`` in which it would be
    plausible; ``zero_ok`` lets 0 through (an absent bore, a massless station). A field with
    no plausible range says why in ``unchecked`` (:data:`COUNTED`, :data:`NOT_REVIEWED`, ...).
    ``unit`` is the unit of the range when the dimension's is not one (a material property's
    dimension says only "SI"). The metadata applies to every number below the field: both
    items of a pair, every value of a free-keyed table.
    """

    dimension: Dimension
    plausible: tuple[float, float] | None = None
    what: str = ""
    slips: tuple[Slip, ...] = ()
    zero_ok: bool = False
    unit: str = ""
    unchecked: str = ""

    def __post_init__(self) -> None:
        if (self.plausible is None) == (not self.unchecked):
            raise ValueError(
                "a Quantity gives either plausible=(low, high) or unchecked=<why it has none>"
            )
        if self.plausible is not None:
            low, high = self.plausible
            if not low <= high or not self.what:
                raise ValueError(f"plausible={self.plausible!r} needs low <= high and a what=")

    @property
    def range_unit(self) -> str:
        """The unit of the plausible range: ``unit``, else the dimension's."""
        return self.unit or self.dimension.unit
