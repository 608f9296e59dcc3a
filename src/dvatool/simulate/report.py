"""The report of ``dvatool simulate``: Figure 15 quantities without/with absorbers.

:class:`SimulateReport` turns the analysed runs of :func:`dvatool.simulate.run.run_cases` into
the payload (``--format json``) and the tables; :func:`history_csv` and :func:`history_npz` write
the time histories (docs/simulate.md).
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Any

import numpy as np

from dvatool.io.render import Column, Table
from dvatool.simulate.model import Dwell, linear_velocity_response
from dvatool.simulate.run import CaseResult, RigSetup, first_torsion_frequency, peak_band

CASE_COLUMNS = [
    Column("case", "case", "s"),
    Column("reference_speed", "Ω_ref [rad/s]", ".6g"),
    Column("creepage_shaker", "ν shaker [-]", ".4g"),
    Column("creepage_other", "ν other [-]", ".4g"),
    Column("peak", "velocity peak [(rad/s)/Hz]", ".5g"),
    Column("peak_frequency_hz", "at [Hz]", ".5g"),
    Column("limit_cycle_area", "loop area [N]", ".5g"),
    Column("creepage_peak_frequency_hz", "ν peak at [Hz]", ".5g"),
]
SUMMARY_COLUMNS = [
    Column("quantity", "quantity", "s"),
    Column("value", "value", ".4g"),
    Column("note", "note", "s"),
]


@dataclass(frozen=True)
class SimulateReport:
    """``dvatool simulate``: Figure 15 quantities without/with absorbers."""

    name: str
    setup: RigSetup
    cases: list[CaseResult]
    wall_time: float = 0.0

    def _case(self, label: str) -> CaseResult | None:
        return next((c for c in self.cases if c.label == label), None)

    def case_records(self) -> list[dict[str, Any]]:
        out = []
        for c in self.cases:
            nu = c.simulation.point.creepage
            out.append(
                {
                    "case": c.label,
                    "reference_speed": c.simulation.point.reference_speed,
                    "creepage_shaker": float(nu[self.setup.shaker]),
                    "creepage_other": float(nu[1 - self.setup.shaker]),
                    "creep_slope": [float(b) for b in c.simulation.point.beta],
                    "peak": c.peak,
                    "peak_frequency_hz": c.peak_frequency_hz,
                    "limit_cycle_area": c.limit_cycle_area,
                    "creepage_peak_frequency_hz": c.creepage_peak_frequency_hz,
                    "steps": c.history.steps,
                    "time_step": c.history.time_step,
                }
            )
        return out

    def summary(self) -> dict[str, Any]:
        off = self._case("without absorber")
        on = self._case("with absorber")
        ratio = off.peak / on.peak if off and on else None
        area = (
            off.limit_cycle_area / on.limit_cycle_area
            if off and on and off.limit_cycle_area and on.limit_cycle_area
            else None
        )
        first = off or on
        linear = self.linear_peak_ratio() if off and on else None
        return {
            "peak_without": off.peak if off else None,
            "peak_with": on.peak if on else None,
            "peak_ratio": ratio,
            "limit_cycle_area_without": off.limit_cycle_area if off else None,
            "limit_cycle_area_with": on.limit_cycle_area if on else None,
            "limit_cycle_area_ratio": area,
            "creepage_peak_frequency_hz": first.creepage_peak_frequency_hz if first else None,
            "linear_peak_ratio": linear,
        }

    def linear_peak_ratio(self, points: int = 4001) -> float:
        """Peak ratio of the linear frequency-domain model at the same operating point.

        :func:`dvatool.simulate.model.linear_velocity_response` (creep linearised, closed around
        the core's receptance), peaks of the measured wheel's velocity over the excitation band
        (for a dwell: at its frequency).
        """
        s = self.setup
        band = peak_band(s.excitation, first_torsion_frequency(s.model))
        omega = 2.0 * np.pi * np.linspace(band[0], band[1], points)
        if isinstance(s.excitation, Dwell):  # the response at the dwell frequency
            omega = np.array([2.0 * np.pi * s.excitation.frequency])
        peaks = []
        for c, absorbers in zip(self.cases, ([], s.absorbers), strict=True):
            v = linear_velocity_response(
                s.model,
                absorbers,
                s.contacts,
                c.simulation.point,
                omega,
                speed=s.speed,
                relaxation_length=s.relaxation_length,
            )
            peaks.append(float(np.abs(v[:, s.measurement]).max()))
        return peaks[0] / peaks[1]

    def payload(self) -> dict[str, Any]:
        s = self.setup
        return {
            **self.summary(),
            "name": self.name,
            "first_torsion_frequency_hz": first_torsion_frequency(s.model),
            "speed": s.speed,
            "rolling_radii": [c.rolling_radius for c in s.contacts],
            "lateral_offset": s.lateral_offset,
            "contacts": [c.station for c in s.contacts],
            "shaker_station": s.contacts[s.shaker].station,
            "measurement_station": s.contacts[s.measurement].station,
            "absorbers": [a.name for a in s.absorbers],
            "cases": self.case_records(),
            "wall_time_s": self.wall_time,
        }

    def tables(self) -> list[Table]:
        s = self.summary()
        rows = [
            {
                "quantity": "peak ratio without/with",
                "value": s["peak_ratio"],
                "note": "rotational-velocity spectrum peak (seed Fig. 15c-d: a little less than 2)",
            },
            {
                "quantity": "limit-cycle area ratio without/with",
                "value": s["limit_cycle_area_ratio"],
                "note": "creepage-creep force loop at the first torsion frequency (Fig. 15b)",
            },
            {
                "quantity": "linear-theory peak ratio",
                "value": s["linear_peak_ratio"],
                "note": "same operating point, creep linearised (frequency domain)",
            },
            {
                "quantity": "creepage peak frequency [Hz]",
                "value": s["creepage_peak_frequency_hz"],
                "note": "excitation frequency at the creepage envelope's maximum (Fig. 15a)",
            },
        ]
        st = self.setup
        notes = [
            f"velocity measured at {st.contacts[st.measurement].station}, shaker at "
            f"{st.contacts[st.shaker].station}; Ω_ref = steady rolling speed; ν = steady "
            "creepages; velocity peak = peak of |FFT| of the measured wheel's velocity; loop "
            "area = creepage-creep force cycle at the first torsion frequency"
        ]
        return [
            Table("Roller-rig runs", CASE_COLUMNS, self.case_records(), name="cases", notes=notes),
            Table("Figure 15 summary", SUMMARY_COLUMNS, rows, name="summary"),
        ]


def history_arrays(case: CaseResult) -> dict[str, np.ndarray]:
    """Columns of a time-history file (docs/simulate.md)."""
    h = case.history
    out = {"time_s": h.time, "shaker_force_n": h.shaker_force}
    for i, st in enumerate(h.stations):
        out[f"velocity_{st}_rad_s"] = h.wheel_velocity[:, i]
        out[f"creepage_{st}"] = h.creepage[:, i]
        out[f"creep_force_{st}_n"] = h.creep_force[:, i]
        out[f"normal_force_{st}_n"] = h.normal_force[:, i]
    return out


def history_csv(case: CaseResult) -> str:
    """The time history as CSV text: a header row, then one row per stored step."""
    cols = history_arrays(case)
    buf = io.StringIO()
    names = list(cols)
    buf.write(",".join(names) + "\n")
    data = np.column_stack([cols[n] for n in names])
    np.savetxt(buf, data, delimiter=",", fmt="%.9g")
    return buf.getvalue()


def history_npz(case: CaseResult) -> bytes:
    """The time history as a compressed numpy archive, one array per column."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **history_arrays(case))
    return buf.getvalue()
