"""The records of ``dvatool ring``: each ring and its parts, their temperature sweeps, the
tuning summaries of a material selection, the per-mode attenuation, and the worst-case search's
rings and worst cases (SI, Hz, degC, dB).

Built by :func:`dvatool.ring.run.run_rings`; rendered by :mod:`dvatool.ring.report` and drawn
by :mod:`dvatool.ring.plots`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from dvatool.design.absorber import Absorber
    from dvatool.design.run import DesignResult
    from dvatool.materials.models import Material
    from dvatool.model.wheelset import TorsionModel
    from dvatool.ring.mounted import Mounted, Ring
    from dvatool.ring.schema import RingSpec
    from dvatool.ring.sizing import Sizing


@dataclass(frozen=True)
class RingPart:
    """One ring of an absorber: elastomer, inertia J [kg m^2] and geometry factor g [m^3]."""

    material: Material
    inertia: float
    geometry_factor: float


@dataclass(frozen=True)
class WorstCase:
    """Smallest attenuation of a mode over the temperature range and the host scatter."""

    attenuation_db: float  # [dB]
    temperature: float  # where [degC]
    frequency_scale: float = 1.0  # host scale s there [-]
    evaluations: int = 0  # band-peak evaluations spent by the refinement


@dataclass(frozen=True)
class WorstCaseDesign:
    """The rings of a worst-case design, their worst case and what the search spent."""

    parts: tuple[RingPart, ...]
    worst: WorstCase
    feasible: bool  # the target inertia fits (else the parts hold the largest that fits)
    evaluations: int
    single_ring_worst_db: float  # the best single ring's worst case (N rings: the comparison)


@dataclass(frozen=True)
class TemperaturePoint:
    """The realised ring at one temperature (geometry fixed, G*(f, T) changes)."""

    temperature: float  # degC
    tuned_frequency_hz: float
    storage_modulus: float  # Pa, at the tuning
    loss_factor: float
    stiffness: float  # N m/rad, at the tuning
    attenuation_db: float  # of the ring's mode, all absorbers installed


@dataclass(frozen=True)
class RingPartDesign:
    """One sized ring of an absorber (the only one, or one of its ``count`` rings)."""

    name: str  # "A1", or "A1-1", "A1-2", ... for several rings
    ring: Ring
    sizing: Sizing
    absorber: Absorber  # J of the ring, k_a and c_a at its tuning, design temperature
    tuned_frequency_hz: float
    loss_factor: float
    sweep: list[TemperaturePoint] = field(default_factory=list)


@dataclass(frozen=True)
class TuningSummary:
    """A ring design in brief: the design-temperature ring beside the worst-case one, or a
    candidate material of a selection (SI, dB, degC)."""

    material: str
    tuning: str
    feasible: bool
    limits: tuple[str, ...]
    layer_thickness: tuple[float, ...]  # per ring [m]
    outer_radius: tuple[float, ...]  # [m]
    width: tuple[float, ...]  # [m]
    mass: float  # all rings [kg]
    tuned_frequency_hz: tuple[float, ...]  # at the design temperature [Hz]
    attenuation_db: float  # at the design temperature, nominal host [dB]
    worst: WorstCase
    outside_data: str = ""  # why the material's data do not cover its use ("" when they do)
    sweep: tuple[tuple[float, float], ...] = ()  # (T [degC], attenuation [dB])
    message: str = ""
    inertia: float = float("nan")  # J_a all its rings hold [kg m^2]

    @property
    def eligible(self) -> bool:
        """Fits and is used inside its data: may head a ranking."""
        return self.feasible and not self.outside_data

    @property
    def why_not_eligible(self) -> str:
        """Why the design is no option ("" when :attr:`eligible`): the sizing's message (the
        ring does not realise its designed absorber), or the material's data not covering it."""
        if not self.feasible:
            return self.message or f"the ring does not fit ({', '.join(self.limits)} bind)"
        if self.outside_data:
            return f"the material is used outside its data ({self.outside_data})"
        return ""

    @property
    def short_why_not_eligible(self) -> str:
        """:attr:`why_not_eligible` in a few words, for a plot legend ("" when eligible)."""
        if not self.feasible:
            what = (self.message.split(":")[0] if self.message else "") or "it does not fit"
            binds = f" ({', '.join(self.limits)} bind)" if self.limits else ""
            return f"infeasible: {what}{binds}"
        return "outside its material data" if self.outside_data else ""


@dataclass(frozen=True)
class RingDesign:
    """One absorber realised as one ring or ``count`` rings side by side."""

    index: int  # position in config.absorbers
    spec: RingSpec
    ideal: Absorber  # the equal-peak design
    absorber: Absorber  # the realised absorber (rings together: J and k_a, c_a summed)
    ring: Ring  # the (first) ring
    sizing: Sizing  # of the whole: feasible only when every ring realises its target
    tuned_frequency_hz: float
    loss_factor: float
    attenuation_db: float
    sweep: list[TemperaturePoint]  # of the (first) ring
    # the unconstrained H-infinity optimum of the same inertia, others installed
    # (:func:`dvatool.design.optimise.material_comparison`)
    loss_factor_needed: float = float("nan")  # 2 zeta of that optimum
    attenuation_unconstrained_db: float = float("nan")  # its attenuation at the design T
    attenuation_lost_db: float = float("nan")  # it minus the ring's
    material: str = ""  # the elastomer used (the chosen one when selecting)
    tuning: str = "material-optimum"  # the tuning used
    worst: WorstCase | None = None  # over the continuous range and the host scatter
    parts: list[RingPartDesign] = field(default_factory=list)
    design_temperature_tuning: TuningSummary | None = None  # worst-case tuning only
    candidates: list[TuningSummary] = field(default_factory=list)  # ranked, when selecting
    single_ring_worst_db: float | None = None  # count > 1: the best single ring's worst case
    ideal_attenuation_db: float = float("nan")  # equal-peak ideal, its mode

    @property
    def worst_case(self) -> WorstCase | TemperaturePoint:
        """Smallest attenuation over the temperature range (continuous) and the scatter."""
        if self.worst is not None:
            return self.worst
        return min(self.sweep, key=lambda p: p.attenuation_db)


@dataclass(frozen=True)
class ModeResult:
    """Band peaks of one mode with the realised rings, and the equal-peak ideal's dB."""

    mode: int
    frequency_hz: float
    peak_without: float
    peak_with: float
    peak_frequency_with_hz: float
    attenuation_db: float
    equal_peak_attenuation_db: float
    station: str = ""  # the response station these figures are at (the worst, with several)
    # several response stations: each station's realised and ideal dB (station -> (ring, ideal))
    by_station: dict[str, tuple[float, float]] = field(default_factory=dict)


@dataclass(frozen=True)
class RingResult:
    """``dvatool ring``: rings, their attenuation at the design temperature and over T."""

    name: str
    model: TorsionModel
    station: str
    temperature: float
    mounted: list[Mounted]
    designs: list[RingDesign]
    modes: list[ModeResult]
    ideal: DesignResult
    warnings: list[str] = field(default_factory=list)
    absorbers: list[Absorber] = field(default_factory=list)  # one per config absorber

    @property
    def whole(self) -> list[Absorber]:
        """One absorber per config absorber: a ring absorber's rings together, the others as
        designed."""
        return self.absorbers or [m.absorber for m in self.mounted]
