"""The corrugation sections: ``[operation] [contact] [creep] [vehicle] [track] [wear]``.

What ``dvatool corrugation`` needs besides the wheelset (docs/input-format.md "Corrugation";
physics.md §4, §4a). They have no load-time rules: ``dvatool corrugation`` checks that they are
given and consistent before it computes (:func:`dvatool.corrugation.run.corrugation_problems`).
"""

from typing import Annotated, Literal

from dvatool.io.fields import DampingRatio, NonNegative, Number, Positive, Section, Text
from dvatool.units import (
    BENDING_STIFFNESS,
    DAMPING_RATIO,
    DENSITY,
    FORCE,
    INVERSE_SPEED,
    KMH,
    KN,
    LENGTH,
    LINEAR_DAMPING,
    LINEAR_STIFFNESS,
    LOSS_FACTOR,
    MASS,
    MASS_PER_LENGTH,
    MODULUS,
    NOT_REVIEWED,
    PERCENT,
    RATE,
    RATIO,
    ROTARY_INERTIA_PER_LENGTH,
    SPEED,
    WEAR_COEFFICIENT,
    Quantity,
)

# the fields whose plausible range is not reviewed yet, by dimension
_RATIO = Quantity(RATIO, unchecked=NOT_REVIEWED)
_LENGTH = Quantity(LENGTH, unchecked=NOT_REVIEWED)
_FORCE = Quantity(FORCE, unchecked=NOT_REVIEWED)
_STIFFNESS = Quantity(LINEAR_STIFFNESS, unchecked=NOT_REVIEWED)
_MASS = Quantity(MASS, unchecked=NOT_REVIEWED)
_LOSS = Quantity(LOSS_FACTOR, plausible=(0.0, 2.0), what="a loss factor", slips=(PERCENT,))

CreepLawName = Literal["kalker-linear", "shen-hedrick-elkins", "polach", "exponential"]


# the sections a corrugation study needs (with [contact] and [creep] optional)
REQUIRED_SECTIONS = ("operation", "vehicle", "track", "wear")


class CreepSpec(Section):
    law: CreepLawName = "polach"
    friction: Annotated[Positive, _RATIO] = 0.35  # mu_0, friction at zero slip velocity
    falling_friction_ratio: Annotated[Positive, _RATIO] = 1.0  # A = mu_inf / mu_0 (1: constant)
    falling_friction_rate: Annotated[  # B
        NonNegative, Quantity(INVERSE_SPEED, unchecked=NOT_REVIEWED)
    ] = 0.0
    adhesion_reduction: Annotated[Positive, _RATIO] = 1.0  # Polach k_A
    slip_reduction: Annotated[Positive, _RATIO] = 1.0  # Polach k_S
    c11: Annotated[Positive | None, _RATIO] = None  # Kalker's C11; default: his table at a/b
    combined: bool = False  # simulate: longitudinal + lateral creep (Polach 2005; SHE 1983)


class OperationSpec(Section):
    speed: Annotated[  # V
        Positive,
        Quantity(SPEED, plausible=(0.1, 100.0), what="a running speed", slips=(KMH,)),
    ]
    wheel_load: Annotated[  # static vertical load on the wheel
        Positive,
        Quantity(FORCE, plausible=(500.0, 250e3), what="a wheel load", slips=(KN,)),
    ]
    creepage: Annotated[Number, _RATIO]  # mean longitudinal creepage nu_x


class ContactSpec(Section):
    rail_crown_radius: Annotated[Positive | None, _LENGTH] = 0.3
    wheel_profile_radius: Annotated[Positive | None, _LENGTH] = None  # none: straight tread
    youngs_modulus: Annotated[Positive, Quantity(MODULUS, unchecked=NOT_REVIEWED)] = 2.1e11
    poisson_ratio: Annotated[  # 0 ... 0.5
        Number, Quantity(RATIO, unchecked="checked with the corrugation model (0 ... 0.5)")
    ] = 0.3
    stiffness: Annotated[Positive | None, _STIFFNESS] = None  # k_c, given directly
    half_width: Annotated[Positive | None, _LENGTH] = None  # b, given directly
    rolling_semi_axis: Annotated[Positive | None, _LENGTH] = None  # a, given directly


WheelsetModelName = Literal["rigid", "flexible"]


class VehicleSpec(Section):
    unsprung_mass: Annotated[Positive | None, _MASS] = None  # per wheel (rigid; required then)
    primary_stiffness: Annotated[NonNegative, _STIFFNESS] = 0.0  # per wheel (per box if flexible)
    primary_damping: Annotated[  # per wheel (per axle box if flexible)
        NonNegative, Quantity(LINEAR_DAMPING, unchecked=NOT_REVIEWED)
    ] = 0.0
    wheelset: WheelsetModelName = "rigid"  # flexible: the bending model (docs/bending.md)
    primary_stations: list[Text] | None = None  # flexible: where the springs act (default: ends)
    bending_damping_ratio: Annotated[  # flexible: every bending mode (assumption)
        DampingRatio,
        Quantity(
            DAMPING_RATIO, plausible=(0.0, 0.2), what="a bending damping ratio", slips=(PERCENT,)
        ),
    ] = 0.01


TrackModel = Literal["continuous", "discrete"]
RailName = Literal["UIC60", "UIC54"]
BeamTheory = Literal["euler-bernoulli", "timoshenko"]
TrackPosition = Literal["sleeper", "midspan"]


class TrackSpec(Section):
    model: TrackModel = "continuous"
    beam: BeamTheory = "euler-bernoulli"
    position: TrackPosition = "sleeper"  # discrete model: where the wheel is
    rail: RailName | None = "UIC60"
    rail_mass: Annotated[  # overrides the rail's
        Positive | None, Quantity(MASS_PER_LENGTH, unchecked=NOT_REVIEWED)
    ] = None
    bending_stiffness: Annotated[  # EI
        Positive | None, Quantity(BENDING_STIFFNESS, unchecked=NOT_REVIEWED)
    ] = None
    axial_stiffness: Annotated[Positive | None, _FORCE] = None  # EA
    shear_stiffness: Annotated[Positive | None, _FORCE] = None  # kappa G A (Timoshenko)
    rotary_inertia: Annotated[  # rho I (Timoshenko)
        NonNegative | None, Quantity(ROTARY_INERTIA_PER_LENGTH, unchecked=NOT_REVIEWED)
    ] = None
    pad_stiffness: Annotated[Positive, _STIFFNESS]  # per pad
    pad_loss_factor: Annotated[NonNegative, _LOSS] = 0.25
    sleeper_mass: Annotated[Positive, _MASS]  # per rail seat
    sleeper_spacing: Annotated[Positive, _LENGTH] = 0.6
    ballast_stiffness: Annotated[Positive, _STIFFNESS]  # per rail seat
    ballast_loss_factor: Annotated[NonNegative, _LOSS] = 1.0
    longitudinal_pad_stiffness: Annotated[Positive, _STIFFNESS]  # per pad
    longitudinal_pad_loss_factor: Annotated[NonNegative, _LOSS] = 0.25


class WearSpec(Section):
    coefficient: Annotated[  # k_0
        Positive, Quantity(WEAR_COEFFICIENT, unchecked=NOT_REVIEWED)
    ]
    rail_density: Annotated[Positive, Quantity(DENSITY, unchecked=NOT_REVIEWED)] = 7850.0
    initial_amplitude: Annotated[Positive, _LENGTH]  # after grinding
    grinding_amplitude: Annotated[Positive, _LENGTH] = 4.0e-4  # 0.8 mm peak to peak
    axles_per_day: Annotated[  # axles per day over the rail
        Positive, Quantity(RATE, unchecked=NOT_REVIEWED)
    ]
