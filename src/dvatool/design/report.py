"""Result objects of the commands, each rendering to JSON payload, tables and CSV files."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dvatool.design.absorber import Absorber, ModeAttenuation
from dvatool.design.run import DesignResult
from dvatool.io.render import Column, Table
from dvatool.model.wheelset import TorsionModel

ABSORBER_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("mode", "mode", "d"),
    Column("station", "station", "s"),
    Column("method", "method", "s"),
    Column("mode_frequency_hz", "f_k [Hz]", ".6g"),
    Column("effective_inertia", "m [kg m²]", ".6g"),
    Column("inertia_ratio", "λ [-]", ".4g"),
    Column("inertia", "J_a [kg m²]", ".6g"),
    Column("tuned_frequency_hz", "f_a [Hz]", ".6g"),
    Column("stiffness", "k_a [N m/rad]", ".6g"),
    Column("damping", "c_a [N m s/rad]", ".5g"),
    Column("damping_ratio", "ζ [-]", ".5g"),
]

OPTIMISATION_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("method", "method", "s"),
    Column("objective_db", "objective [dB]", ".3f"),
    Column("attenuation_equal_peak_db", "EP [dB]", ".2f"),
    Column("attenuation_db", "opt [dB]", ".2f"),
    Column("attenuation_gain_db", "gain [dB]", "+.2f"),
    Column("converged", "converged", "s"),
    Column("evaluations", "evaluations", "d"),
]
LOSS_FACTOR_COLUMNS = [
    Column("damping_model", "damping model", "s"),
    Column("loss_factor_given", "η given", ".3g"),
    Column("loss_factor_needed", "η needed", ".3g"),
    Column("attenuation_unconstrained_db", "free [dB]", ".2f"),
    Column("attenuation_lost_db", "lost [dB]", ".2f"),
]
ROBUST_COLUMNS = [
    Column("frequency_scatter", "scatter [-]", ".3g"),
    Column("attenuation_nominal_db", "nominal [dB]", ".2f"),
    Column("attenuation_worst_db", "worst [dB]", ".2f"),
    Column("attenuation_worst_equal_peak_db", "worst EP [dB]", ".2f"),
]

MODE_COLUMNS = [
    Column("index", "mode", "d"),
    Column("frequency_hz", "f [Hz]", ".6g"),
    Column("damping_ratio", "ζ [-]", ".4g"),
    Column("peak_without", "peak without [m/N]", ".5g"),
    Column("peak_with", "peak with [m/N]", ".5g"),
    Column("peak_frequency_with_hz", "f peak with [Hz]", ".6g"),
    Column("attenuation_db", "attenuation [dB]", ".2f"),
    Column("band_max_attenuation_db", "band max [dB]", ".2f"),
]
STATION_COLUMN = Column("station", "station", "s")
UNTREATED_COLUMNS = [
    Column("index", "mode", "d"),
    Column("frequency_hz", "f [Hz]", ".6g"),
    Column("damping_ratio", "ζ [-]", ".4g"),
    Column("peak_without", "peak [m/N]", ".5g"),
    Column("peak_frequency_without_hz", "f peak [Hz]", ".6g"),
    Column("peak_without_db", "peak [dB re 1 m/N]", ".2f"),
]


def _mode_without(m: ModeAttenuation) -> dict[str, Any]:
    """A mode's record without absorbers (SI, Hz): the first keys of every mode record."""
    return {
        "index": m.mode,
        "station": m.station,
        "frequency_hz": m.frequency_hz,
        "damping_ratio": m.damping_ratio,
        "band_hz": list(m.band_hz),
        "peak_without": m.peak_without,  # inf (JSON null) for an undamped mode
        "peak_frequency_without_hz": m.peak_frequency_without_hz,
    }


def mode_record(m: ModeAttenuation) -> dict[str, Any]:
    """The JSON/table record of one mode at one response station (SI, Hz, dB): resonance
    peaks, their attenuation, the band maxima and theirs (physics.md §2)."""
    rec = _mode_without(m)
    rec.update(
        {
            "peak_with": m.peak_with,
            "peak_frequency_with_hz": m.peak_frequency_with_hz,
            "peak_with_at_edge": m.peak_with_at_edge,
            "attenuation_db": m.attenuation_db,
            "band_max_without": m.band_max_without,
            "band_max_frequency_without_hz": m.band_max_frequency_without_hz,
            "band_max_with": m.band_max_with,
            "band_max_frequency_with_hz": m.band_max_frequency_with_hz,
            "band_max_attenuation_db": m.band_max_attenuation_db,
        }
    )
    if m.note:
        rec["attenuation_note"] = m.note
    return rec


def untreated_record(m: ModeAttenuation) -> dict[str, Any]:
    """The JSON/table record of one torsion mode at one response station without absorbers
    (SI, Hz, dB re 1 m/N): its band and resonance peak (physics.md §2)."""
    peak = m.peak_without
    rec = _mode_without(m)
    rec["peak_without_db"] = 20.0 * float(np.log10(peak)) if 0.0 < peak < np.inf else None
    rec["peak_without_at_edge"] = m.peak_without_at_edge
    if m.damping_ratio == 0.0:
        rec["note"] = "undamped: the peak is unbounded"
    return rec


def absorber_record(model: TorsionModel, a: Absorber) -> dict[str, Any]:
    """The JSON/table record of one absorber (SI, Hz), its optimisation record merged in."""
    k = model.mode_position(a.mode)
    rec = {
        "name": a.name,
        "mode": a.mode,
        "station": a.station,
        "method": a.method,
        "mode_frequency_hz": float(model.frequencies_hz[k]),
        "effective_inertia": a.effective_inertia,
        "inertia_ratio": a.inertia_ratio,
        "inertia": a.inertia,
        "tuned_frequency_hz": a.tuned_frequency_hz,
        "stiffness": a.stiffness,
        "damping": a.damping,
        "damping_ratio": a.damping_ratio,
    }
    if a.loss_factor:
        rec["loss_factor"] = a.loss_factor
    if a.optimisation is not None:
        rec.update(a.optimisation.record())
    return rec


@dataclass(frozen=True)
class DesignReport:
    """``dvatool design``: absorber parameters and per-mode attenuation."""

    result: DesignResult

    def absorber_records(self) -> list[dict[str, Any]]:
        return [absorber_record(self.result.model, a) for a in self.result.absorbers]

    def mode_records(self) -> list[dict[str, Any]]:
        """Per targeted mode, the worst response station's figures."""
        return [mode_record(m) for m in self.result.modes]

    def station_records(self) -> list[dict[str, Any]]:
        """Every response station's figures, per station."""
        return [
            {"station": s, "modes": [mode_record(m) for m in self.result.by_station[s]]}
            for s in self.result.response_stations
            if s in self.result.by_station
        ]

    def untreated_records(self) -> list[dict[str, Any]]:
        """With no absorbers: every torsion mode's resonance peak at every response station."""
        return [untreated_record(m) for m in self.result.untreated]

    def payload(self) -> dict[str, Any]:
        payload = {
            "name": self.result.name,
            "response_station": self.result.station,
            "response_stations": list(self.result.response_stations),
            "rolling_radius": self.result.model.rolling_radius,
            "modes": self.mode_records(),
            "stations": self.station_records(),
            "absorbers": self.absorber_records(),
        }
        if self.result.untreated:
            payload["peaks_without"] = self.untreated_records()
        return payload

    def untreated_tables(self) -> list[Table]:
        """No absorbers: the torsion modes' resonance peaks without them (nothing designed)."""
        stations = self.result.response_stations
        several = len(stations) > 1
        at = "each response station" if several else stations[0]
        notes = [
            "no [[absorbers]]: nothing designed. peak: the highest local maximum of |R| inside "
            "the mode's band (physics.md §2), what an absorber on the mode would attenuate. "
            "Modes at 5 times the first torsion's frequency and above (element-level modes of a "
            "shaft line's mesh) are left out: dvatool modes lists every mode."
        ]
        if not self.result.untreated:
            notes = [
                "no [[absorbers]]: nothing designed; the model has no torsion mode (only "
                "the rigid-body rotation): there is no resonance to attenuate."
            ]
        notes += [
            f"mode {m.mode} at {m.station}: the peak is a band edge (no resonance inside the "
            "band: the station is at or near a node of the mode)"
            for m in self.result.untreated
            if m.peak_without_at_edge
        ]
        return [
            Table(
                f"Without absorbers: resonance peaks at {at}",
                [STATION_COLUMN, *UNTREATED_COLUMNS] if several else UNTREATED_COLUMNS,
                self.untreated_records(),
                name="peaks_without",
                notes=notes,
            )
        ]

    def mode_tables(self) -> list[Table]:
        """The attenuation table (worst station per mode) and, for several response stations,
        every station's figures."""
        stations = self.result.response_stations
        notes = [
            "peak: the resonance peak, the highest local maximum of |R| inside the mode's band "
            "(a band edge only when there is none); band max: the attenuation of the band "
            "maxima, edges included (physics.md §2)."
        ]
        notes += sorted(
            {f"mode {m.mode}: attenuation not given: {m.note}" for m in self.result.modes if m.note}
        )
        notes += [
            f"mode {m.mode}: the peak with absorbers is a band edge (no resonance inside the band)"
            for m in self.result.modes
            if m.peak_with_at_edge
        ]
        if len(stations) == 1:
            return [
                Table(
                    f"Attenuation at {stations[0]} (rolling-direction receptance, resonance peaks)",
                    MODE_COLUMNS,
                    self.mode_records(),
                    name="modes",
                    notes=notes,
                )
            ]
        every = [rec for group in self.station_records() for rec in group["modes"]]
        return [
            Table(
                f"Attenuation, worst of {', '.join(stations)} (rolling-direction receptance, "
                "resonance peaks)",
                [MODE_COLUMNS[0], STATION_COLUMN, *MODE_COLUMNS[1:]],
                self.mode_records(),
                name="modes",
                notes=notes,
            ),
            Table(
                "Attenuation at each response station",
                [STATION_COLUMN, *MODE_COLUMNS],
                every,
                name="modes_by_station",
            ),
        ]

    def optimisation_tables(self) -> list[Table]:
        """Per optimised absorber: criterion value, dB gained over equal peak; loss factor
        needed vs given; worst case under frequency scatter (empty when nothing optimised)."""
        optimised = [
            (a.optimisation, rec)
            for a, rec in zip(self.result.absorbers, self.absorber_records(), strict=True)
            if a.optimisation is not None
        ]
        rows = [rec for _, rec in optimised]
        if not rows:
            return []
        notes = [
            "objective: the minimised criterion in dB re the wheelset without absorbers (resonance "
            "peak for h-infinity and loss-factor, band H2 for h2; worst response station, worst "
            "host if robust; re 1 m/N for an undamped mode). "
            "EP / opt: attenuation of the absorber's mode (physics.md §2) with the equal-peak "
            "designs / the optimised ones, all absorbers installed."
        ]
        out = [Table("Optimisation", OPTIMISATION_COLUMNS, rows, name="optimisation", notes=notes)]
        lf = [rec for o, rec in optimised if o.comparison is not None]
        if lf:
            notes = [
                "η needed: 2 ζ of the unconstrained h-infinity optimum; free: its attenuation; "
                "lost: free minus the material-constrained design's."
            ]
            out.append(
                Table(
                    "Material-constrained design (loss-factor)",
                    [OPTIMISATION_COLUMNS[0], *LOSS_FACTOR_COLUMNS],
                    lf,
                    name="loss_factor",
                    notes=notes,
                )
            )
        rb = [rec for o, rec in optimised if o.robust is not None]
        if rb:
            notes = [
                "worst: smallest attenuation when every host frequency is scaled by "
                "1 ± scatter; worst EP: the same for the equal-peak design."
            ]
            out.append(
                Table(
                    "Robust design (host frequency scatter)",
                    [OPTIMISATION_COLUMNS[0], *ROBUST_COLUMNS],
                    rb,
                    name="robust",
                    notes=notes,
                )
            )
        return out

    def tables(self) -> list[Table]:
        if not self.result.absorbers:
            return self.untreated_tables()
        return [
            Table("Absorbers", ABSORBER_COLUMNS, self.absorber_records(), name="absorbers"),
            *self.optimisation_tables(),
            *self.mode_tables(),
        ]

    def receptance_table(self, points: int = 2000, *, station: str | None = None) -> Table:
        """Receptance at ``station`` (default: the first response station) without and with
        absorbers on a log grid (for receptance.csv)."""
        f = self.result.frequency_grid_hz(points)
        r0 = self.result.receptance(f, with_absorbers=False, station=station)
        r1 = self.result.receptance(f, with_absorbers=True, station=station)
        columns = {
            "f": f,
            "m0": np.abs(r0),
            "p0": np.degrees(np.angle(r0)),
            "m1": np.abs(r1),
            "p1": np.degrees(np.angle(r1)),
        }
        keys = list(columns)
        rows = [
            dict(zip(keys, values, strict=True))
            for values in zip(
                *(np.asarray(v, dtype=float).tolist() for v in columns.values()), strict=True
            )
        ]
        cols = [
            Column("f", "frequency_hz"),
            Column("m0", "magnitude_without_m_per_n"),
            Column("p0", "phase_without_deg"),
            Column("m1", "magnitude_with_m_per_n"),
            Column("p1", "phase_with_deg"),
        ]
        return Table("Receptance", cols, rows, name="receptance")
