"""Physical dimensions of dvatool's quantities: SI base powers and the unit they are written in.

A :class:`Dimension` names the SI dimension m^length kg^mass s^time of a quantity and its unit.
This is the one place the units of schema fields and docs are read from;
:data:`dvatool.scaling.rules.SCALING_TABLE` gives every numeric key of the files its dimension.
:attr:`Dimension.exponent` is the power of the length factor e that the dimension takes under
the similitude laws of seed §5.1 (physics.md §5: same materials, same speed V, so a length
scales as e, a mass as e³ and a time as e).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Dimension:
    """A physical dimension by its SI base powers m^length kg^mass s^time.

    ``count`` marks integers that number things (elements, mode numbers): never scaled.
    """

    name: str
    unit: str
    length: int = 0
    mass: int = 0
    time: int = 0
    count: bool = False

    @property
    def exponent(self) -> int:
        """Power of e: length e, mass e³ (same density), time e (same speed). [-]"""
        return self.length + 3 * self.mass + self.time

    def factor(self, e: float) -> float:
        """The multiplier e^n of this dimension for length factor ``e``. [-]"""
        return float(e) ** self.exponent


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
