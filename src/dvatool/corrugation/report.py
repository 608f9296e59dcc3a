"""``dvatool corrugation`` result record: JSON payload and tables (render.py does the rest)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dvatool.corrugation.run import CorrugationResult, GrowthSpectrum
from dvatool.io.render import Column, Table

SUMMARY_COLUMNS = [
    Column("case", "case", "s"),
    Column("peak_frequency_hz", "f peak [Hz]", ".5g"),
    Column("peak_wavelength_m", "wavelength [m]", ".4g"),
    Column("peak_growth", "Re G peak [1/passage]", ".4e"),
    Column("grinding_interval_months", "grinding every [months]", ".3g"),
    Column("flagged_points", "roll-slip points", "d"),
]
OPERATING_COLUMNS = [
    Column("quantity", "quantity", "s"),
    Column("value", "value", ".5g"),
    Column("unit", "unit", "s"),
]
CONTACT_COLUMNS = [
    Column("contact", "contact", "s"),
    Column("case", "case", "s"),
    Column("peak_frequency_hz", "f peak [Hz]", ".5g"),
    Column("peak_wavelength_m", "wavelength [m]", ".4g"),
    Column("peak_growth", "Re G peak [1/passage]", ".4e"),
    Column("grinding_interval_months", "grinding every [months]", ".3g"),
    Column("added_mass", "rings' added unsprung mass [kg]", ".4g"),
    Column("governs", "governs", "s"),
]
SPEED_COLUMNS = [
    Column("speed", "V [m/s]", ".4g"),
    Column("speed_kmh", "V [km/h]", ".4g"),
    Column("peak_frequency_without_hz", "f peak without [Hz]", ".5g"),
    Column("peak_wavelength_without_m", "wavelength without [m]", ".4g"),
    Column("months_without", "grinding every, without [months]", ".3g"),
    Column("peak_frequency_with_hz", "f peak with [Hz]", ".5g"),
    Column("months_with", "grinding every, with [months]", ".3g"),
    Column("governing_without", "contact (without)", "s"),
    Column("roll_slip", "roll-slip", "s"),
]
SWEEP_COLUMNS = [
    Column("inertia_ratio", "λ [-]", ".4g"),
    Column("peak_frequency_hz", "f peak [Hz]", ".5g"),
    Column("peak_growth", "Re G peak [1/passage]", ".4e"),
    Column("grinding_interval_months", "grinding every [months]", ".3g"),
    Column("ratio_to_without", "× without", ".3g"),
    Column("roll_slip", "roll-slip", "s"),
]


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


@dataclass(frozen=True)
class CorrugationReport:
    """``dvatool corrugation``: growth spectra, peaks, grinding intervals, sweep."""

    result: CorrugationResult

    def _case(self, label: str, s: GrowthSpectrum) -> dict[str, Any]:
        v = self.result.model.operating_point.speed
        return {
            "case": label,
            "peak_frequency_hz": _finite(s.peak_frequency_hz),
            "peak_wavelength_m": _finite(v / s.peak_frequency_hz),
            "peak_growth": _finite(s.peak_growth),
            "grinding_interval_months": _finite(s.months),
            "flagged_points": int(np.count_nonzero(s.flags)),
        }

    def summary_records(self) -> list[dict[str, Any]]:
        r = self.result
        return [
            self._case("without absorbers", r.without),
            self._case("with absorbers", r.with_absorbers),
        ]

    def _added_mass(self, contact: str) -> float | None:
        """The rings' mass at this contact [kg]: its unsprung-mass share (rigid wheelset), or
        the rings' mass at that wheel station (flexible: the others load the line elsewhere)."""
        m = self.result.model
        if not m.ring_masses:
            return None
        if m.flexible is not None:
            return float(m.ring_masses.get(contact, (0.0, 0.0))[0])
        return float(m.added_unsprung.get(contact, 0.0))

    def contact_records(self) -> list[dict[str, Any]]:
        """Every contact's peaks, without and with absorbers; ``governs`` marks the contact
        needing grinding first in each case."""
        r = self.result
        out = []
        for c in r.contacts:
            for key, label, s in (
                ("without", "without absorbers", c.without),
                ("with", "with absorbers", c.with_absorbers),
            ):
                rec = {"contact": c.contact, **self._case(label, s)}
                rec["added_mass"] = self._added_mass(c.contact) if key == "with" else None
                rec["governs"] = "yes" if r.governing.get(key) == c.contact else ""
                out.append(rec)
        return out

    def speed_records(self) -> list[dict[str, Any]]:
        """Per speed of the envelope: the peak of Re G (refined) over every contact and the months
        between grindings, without and with absorbers."""
        e = self.result.envelope
        if e is None:
            return []
        out = []
        for i, v in enumerate(e.speeds):
            f0, f1 = e.peak_frequency_hz[0, i], e.peak_frequency_hz[1, i]
            out.append(
                {
                    "speed": float(v),
                    "speed_kmh": float(v) * 3.6,
                    "peak_frequency_without_hz": _finite(f0),
                    "peak_wavelength_without_m": _finite(v / f0),
                    "peak_growth_without": _finite(e.peak_growth[0, i]),
                    "months_without": _finite(e.months[0, i]),
                    "governing_without": e.governing[0][i],
                    "peak_frequency_with_hz": _finite(f1),
                    "peak_wavelength_with_m": _finite(v / f1),
                    "peak_growth_with": _finite(e.peak_growth[1, i]),
                    "months_with": _finite(e.months[1, i]),
                    "governing_with": e.governing[1][i],
                    "roll_slip": ", ".join(
                        label
                        for label, bad in zip(("without", "with"), e.undefined[:, i], strict=True)
                        if bad
                    ),
                }
            )
        return out

    def operating_records(self) -> list[dict[str, Any]]:
        m = self.result.model
        op, c, law = m.operating_point, m.contact, m.creep_law
        rows = [
            ("speed V", op.speed, "m/s"),
            ("wheel load N", c.normal_force, "N"),
            ("creepage ν_x", op.creepage, "-"),
            ("semi-axis a (rolling)", c.semi_axis_rolling, "m"),
            ("semi-axis b (lateral)", c.semi_axis_lateral, "m"),
            ("Hertz constant C_H = δ/N^(2/3)", c.hertz_constant, "m N^-2/3"),
            ("contact stiffness k_c = 3N/(2δ)", c.stiffness, "N/m"),
            ("Kalker C11", m.c11, "-"),
            ("creep coefficient C = G a b C11", law.creep_coefficient, "N"),
            ("friction μ(ν_x)", float(law.friction_coefficient(op.creepage)), "-"),
            ("creep force F_x", op.creep_force, "N"),
            ("α = ∂F_x/∂N", op.alpha, "-"),
            ("β = ∂F_x/∂ν_x", op.beta, "N"),
            ("k_0/(2ρbV)", op.wear_factor, "s/N"),
        ]
        return [{"quantity": q, "value": float(v), "unit": u} for q, v, u in rows]

    def sweep_records(self) -> list[dict[str, Any]]:
        r = self.result
        base = r.without.months
        out = []
        for lam, f, g, months, flagged in zip(
            r.inertia_ratios,
            r.sweep_peak_frequency_hz,
            r.sweep_peak_growth,
            r.sweep_months,
            r.sweep_flagged,
            strict=True,
        ):
            out.append(
                {
                    "inertia_ratio": float(lam),
                    "peak_frequency_hz": _finite(f),
                    "peak_growth": _finite(g),
                    "grinding_interval_months": _finite(months),
                    "ratio_to_without": _finite(months / base) if np.isfinite(base) else None,
                    "roll_slip": "flagged" if flagged else "",
                }
            )
        return out

    def payload(self) -> dict[str, Any]:
        r = self.result
        m = r.model
        return {
            "name": r.name,
            "frequency_hz": r.frequency_hz,
            "wavelength_m": r.wavelength_m,
            "growth": r.without.growth,
            "growth_with_absorbers": r.with_absorbers.growth,
            "roll_slip": {"without": r.without.flags, "with": r.with_absorbers.flags},
            "grinding_interval_months": {
                "without": _finite(r.without.months),
                "with": _finite(r.with_absorbers.months),
            },
            "peaks": {
                "without": self._case("without absorbers", r.without),
                "with": self._case("with absorbers", r.with_absorbers),
            },
            "operating_point": {
                "speed": m.operating_point.speed,
                "creepage": m.operating_point.creepage,
                "wheel_load": m.contact.normal_force,
                "creep_force": m.operating_point.creep_force,
                "alpha": m.operating_point.alpha,
                "beta": m.operating_point.beta,
                "contact_stiffness": m.contact.stiffness,
                "hertz_constant": m.contact.hertz_constant,
                "semi_axis_rolling": m.contact.semi_axis_rolling,
                "half_width": m.contact.semi_axis_lateral,
                "c11": m.c11,
                "creep_coefficient": m.creep_law.creep_coefficient,
                "creep_law": m.creep_law.law,
                "track_model": m.track_model,
            },
            "absorbers": [
                {
                    "name": a.name,
                    "mode": a.mode,
                    "station": a.station,
                    "inertia_ratio": a.inertia_ratio,
                }
                for a in m.design.absorbers  # type: ignore[attr-defined]
            ],
            "wheelset_model": "flexible" if m.flexible is not None else "rigid",
            "absorber_masses": {
                st: {"mass": mass, "diametral_inertia": jd}
                for st, (mass, jd) in m.ring_masses.items()
            },
            "added_unsprung_mass": {c: self._added_mass(c) for c in m.contacts}
            if m.ring_masses
            else {},
            "governing_contact": dict(r.governing),
            "contacts": [
                {
                    "contact": c.contact,
                    "without": self._case("without absorbers", c.without),
                    "with": self._case("with absorbers", c.with_absorbers),
                    "growth": c.without.growth,
                    "growth_with_absorbers": c.with_absorbers.growth,
                }
                for c in r.contacts
            ],
            "inertia_sweep": self.sweep_records(),
            **(
                {}
                if r.envelope is None
                else {
                    "speed_envelope": {
                        "speeds": r.envelope.speeds,
                        "frequency_hz": r.envelope.frequency_hz,
                        "growth_without": r.envelope.growth_without,
                        "growth_with": r.envelope.growth_with,
                        "by_speed": self.speed_records(),
                    }
                }
            ),
            "warnings": list(r.warnings),
        }

    def tables(self) -> list[Table]:
        r = self.result
        notes = [
            f"Re G per wheel passage (seed Eq. 16); wavelength = V / f, V = "
            f"{r.model.operating_point.speed:g} m/s; grid {r.frequency_hz[0]:g}-"
            f"{r.frequency_hz[-1]:g} Hz, {r.frequency_hz.size} points, peaks refined.",
            f"grinding at {r.model.grinding_amplitude:g} m amplitude from "
            f"{r.model.initial_amplitude:g} m, {r.model.axles_per_day:g} axles/day.",
        ]
        tables = [
            Table(
                "Corrugation growth", SUMMARY_COLUMNS, self.summary_records(), "growth_peaks", notes
            ),
            Table(
                "Operating point", OPERATING_COLUMNS, self.operating_records(), "operating_point"
            ),
        ]
        if r.contacts:
            wheel = (
                "flexible wheelset (bending)"
                if r.model.flexible is not None
                else ("rigid wheelset (unsprung mass)")
            )
            tables.insert(
                1,
                Table(
                    f"Growth per wheel-rail contact ({wheel})",
                    CONTACT_COLUMNS,
                    self.contact_records(),
                    "growth_contacts",
                    [
                        "Each contact with its own vertical and longitudinal receptance; the "
                        "contact needing grinding first governs (the table above is its)."
                    ],
                ),
            )
        if r.envelope is not None:
            tables.append(
                Table(
                    "Months between grindings vs speed (peak of Re G refined, worst contact)",
                    SPEED_COLUMNS,
                    self.speed_records(),
                    "speed_envelope",
                    ["Receptances fixed, operating point (creep law, Eq. 16) at each speed."],
                )
            )
        if r.inertia_ratios.size:
            tables.append(
                Table(
                    "Months between grindings vs inertia ratio (absorbers redesigned, equal peak)",
                    SWEEP_COLUMNS,
                    self.sweep_records(),
                    "inertia_sweep",
                )
            )
        return tables

    def spectrum_table(self) -> Table:
        r = self.result
        rows = [
            {"f": float(f), "l": float(wl), "g0": _finite(a), "g1": _finite(b)}
            for f, wl, a, b in zip(
                r.frequency_hz,
                r.wavelength_m,
                r.without.growth,
                r.with_absorbers.growth,
                strict=True,
            )
        ]
        cols = [
            Column("f", "frequency_hz"),
            Column("l", "wavelength_m"),
            Column("g0", "growth_without", ".8e"),
            Column("g1", "growth_with_absorbers", ".8e"),
        ]
        return Table("Growth spectrum", cols, rows, name="growth_spectrum")
