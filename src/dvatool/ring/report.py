"""``dvatool ring`` and ``dvatool materials`` results: JSON payload and tables (SI in JSON)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dvatool.design.report import LOSS_FACTOR_COLUMNS, absorber_record
from dvatool.io.render import Column, Table
from dvatool.materials.models import MaterialLibrary
from dvatool.ring.mounted import CONSTRAINT_NAMES
from dvatool.ring.run import RingDesign, RingResult


def ring_record(d: RingDesign) -> dict[str, Any]:
    """The ``"ring"`` record of an absorber (SI units, Hz, degC)."""
    g = d.ring.geometry
    worst = d.worst_case
    return {
        "material": d.spec.material,
        "ring_material": d.spec.ring_material,
        "axle_radius": g.axle_radius,
        "layer_thickness": g.layer_thickness,
        "ring_bore": g.ring_bore,
        "outer_radius": g.outer_radius,
        "width": g.width,
        "mass": d.ring.mass,
        "inertia": d.ring.inertia,
        "stiffness": d.absorber.stiffness,
        "damping": d.absorber.damping,
        "loss_factor": d.loss_factor,
        "storage_modulus": d.absorber.stiffness / g.geometry_factor,
        "geometry_factor": g.geometry_factor,
        "tuned_frequency_hz": d.tuned_frequency_hz,
        "temperature": d.spec.temperature,
        "tuning": d.spec.tuning,
        "attenuation_db": d.attenuation_db,
        "equal_peak_attenuation_db": None,  # filled by RingReport (per mode)
        "worst_case_attenuation_db": worst.attenuation_db,
        "worst_case_temperature": worst.temperature,
        "loss_factor_needed": d.loss_factor_needed,
        "attenuation_unconstrained_db": d.attenuation_unconstrained_db,
        "attenuation_lost_db": d.attenuation_lost_db,
        "temperature_range": list(d.spec.temperature_range) if d.spec.temperature_range else None,
        "feasible": d.sizing.feasible,
        "limits": list(d.sizing.limits),
        "message": d.sizing.message or None,
        "equal_peak": {
            "inertia": d.ideal.inertia,
            "stiffness": d.ideal.stiffness,
            "damping": d.ideal.damping,
            "tuned_frequency_hz": d.ideal.tuned_frequency_hz,
        },
    }


RING_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("material", "layer", "s"),
    Column("ring_material", "rings", "s"),
    Column("h_mm", "h [mm]", ".3f"),
    Column("r_o_mm", "r_o [mm]", ".3f"),
    Column("R_mm", "R [mm]", ".2f"),
    Column("L_mm", "L [mm]", ".2f"),
    Column("mass", "mass [kg]", ".4g"),
    Column("feasible", "fits", "s"),
]

RING_ABSORBER_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("inertia", "J_a [kg m²]", ".5g"),
    Column("stiffness", "k_a [N m/rad]", ".5g"),
    Column("damping", "c_a [N m s/rad]", ".4g"),
    Column("loss_factor", "η [-]", ".3f"),
    Column("tuned_frequency_hz", "f_a [Hz]", ".5g"),
    Column("attenuation_db", "dB at T", ".2f"),
    Column("equal_peak_attenuation_db", "ideal dB", ".2f"),
    Column("worst_case_attenuation_db", "worst dB", ".2f"),
    Column("worst_case_temperature", "worst at [°C]", ".1f"),
]

RING_MODE_COLUMNS = [
    Column("index", "mode", "d"),
    Column("frequency_hz", "f [Hz]", ".6g"),
    Column("peak_without", "peak without [m/N]", ".5g"),
    Column("peak_with", "peak with [m/N]", ".5g"),
    Column("peak_frequency_with_hz", "f peak with [Hz]", ".6g"),
    Column("attenuation_db", "attenuation [dB]", ".2f"),
    Column("equal_peak_attenuation_db", "equal-peak ideal [dB]", ".2f"),
]

RING_MATERIAL_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("material", "layer", "s"),
    *[c for c in LOSS_FACTOR_COLUMNS if c.key != "damping_model"],
]

SWEEP_COLUMNS = [
    Column("absorber", "absorber", "s"),
    Column("temperature", "T [°C]", ".1f"),
    Column("tuned_frequency_hz", "f_a [Hz]", ".5g"),
    Column("storage_modulus", "G' [Pa]", ".4g"),
    Column("loss_factor", "η [-]", ".3f"),
    Column("stiffness", "k_a [N m/rad]", ".5g"),
    Column("attenuation_db", "attenuation [dB]", ".2f"),
]


@dataclass(frozen=True)
class RingReport:
    """``dvatool ring``: the rings, per-mode attenuation and the temperature sweep."""

    result: RingResult

    def _ideal_db(self) -> dict[int, float]:
        return {m.mode: m.equal_peak_attenuation_db for m in self.result.modes}

    def absorber_records(self) -> list[dict[str, Any]]:
        """The core's absorber records (``dvatool design``), a ``"ring"`` record added to each
        absorber realised as a ring."""
        r = self.result
        rings = {d.index: d for d in r.designs}
        ideal_db = self._ideal_db()
        records = []
        for i, m in enumerate(r.mounted):
            rec = absorber_record(r.model, m.absorber)
            if i in rings:
                ring = ring_record(rings[i])
                ring["equal_peak_attenuation_db"] = ideal_db.get(m.absorber.mode)
                rec["ring"] = ring
            records.append(rec)
        return records

    def mode_records(self) -> list[dict[str, Any]]:
        return [
            {
                "index": m.mode,
                "frequency_hz": m.frequency_hz,
                "peak_without": m.peak_without,
                "peak_with": m.peak_with,
                "peak_frequency_with_hz": m.peak_frequency_with_hz,
                "attenuation_db": m.attenuation_db,
                "equal_peak_attenuation_db": m.equal_peak_attenuation_db,
            }
            for m in self.result.modes
        ]

    def sweep_records(self) -> list[dict[str, Any]]:
        return [
            {
                "absorber": d.absorber.name,
                "mode": d.absorber.mode,
                "temperature": p.temperature,
                "tuned_frequency_hz": p.tuned_frequency_hz,
                "storage_modulus": p.storage_modulus,
                "loss_factor": p.loss_factor,
                "stiffness": p.stiffness,
                "attenuation_db": p.attenuation_db,
            }
            for d in self.result.designs
            for p in d.sweep
        ]

    def payload(self) -> dict[str, Any]:
        r = self.result
        return {
            "name": r.name,
            "response_station": r.station,
            "rolling_radius": r.model.rolling_radius,
            "temperature": r.temperature,
            "modes": self.mode_records(),
            "absorbers": self.absorber_records(),
            "temperature_sweep": self.sweep_records(),
        }

    def ring_rows(self) -> list[dict[str, Any]]:
        rows = []
        for rec in self.absorber_records():
            ring = rec.get("ring")
            if ring is None:
                continue
            rows.append(
                {
                    "name": rec["name"],
                    **ring,
                    "h_mm": 1e3 * ring["layer_thickness"],
                    "R_mm": 1e3 * ring["outer_radius"],
                    "L_mm": 1e3 * ring["width"],
                    "r_o_mm": 1e3 * ring["ring_bore"],
                    "feasible": "yes" if ring["feasible"] else "no (closest)",
                }
            )
        return rows

    def material_rows(self) -> list[dict[str, Any]]:
        """The rings against the unconstrained optimum, with the keys of ``dvatool design``'s
        material-constrained table (``loss_factor_given``: the material's eta at f_a)."""
        return [{**r, "loss_factor_given": r["loss_factor"]} for r in self.ring_rows()]

    def notes(self) -> list[str]:
        out = []
        for d in self.result.designs:
            g = d.ring.geometry
            lim = ", ".join(CONSTRAINT_NAMES[x] for x in d.sizing.limits) or "none"
            head = (
                f"{d.absorber.name}: {d.spec.material} layer h = {1e3 * g.layer_thickness:.3f} mm "
                f"on r_i = {1e3 * g.axle_radius:g} mm, {d.spec.ring_material} rings "
                f"r_o = {1e3 * g.ring_bore:.3f} mm to R = {1e3 * g.outer_radius:.2f} mm, "
                f"L = {1e3 * g.width:.2f} mm; tuning: {d.spec.tuning}, at "
                f"{d.spec.temperature:g} °C; limited by: {lim}"
            )
            out.append(head)
            if d.sizing.message:
                out.append(f"{d.absorber.name}: {d.sizing.message}")
            out.append(
                f"{d.absorber.name}: equal-peak ideal k_a = {d.ideal.stiffness:.5g} N m/rad, "
                f"c_a = {d.ideal.damping:.4g} N m s/rad (needs η = "
                f"{2 * d.ideal.damping_ratio:.3f}; the material gives {d.loss_factor:.3f})"
            )
        out.append(
            "c_a is the Kelvin-Voigt equivalent η k_a / ω_a at the tuning; attenuations use "
            "the full G*(f, T) of the material."
        )
        return out

    def tables(self) -> list[Table]:
        r = self.result
        return [
            Table("Ring dimensions", RING_COLUMNS, self.ring_rows(), name="rings"),
            Table(
                f"Rings as absorbers ({r.temperature:g} °C; worst case over the temperature range)",
                RING_ABSORBER_COLUMNS,
                self.ring_rows(),
                name="ring_absorbers",
                notes=self.notes(),
            ),
            Table(
                "Rings against the unconstrained optimum",
                RING_MATERIAL_COLUMNS,
                self.material_rows(),
                name="ring_loss_factor",
                notes=[
                    "η given: the material's at f_a; η needed: 2 ζ of the unconstrained "
                    "h-infinity optimum (same J_a, the other absorbers installed); free: its "
                    "attenuation; lost: free minus the ring's, at the design temperature."
                ],
            ),
            Table(
                f"Attenuation at {r.station}, {r.temperature:g} °C (rings as realised)",
                RING_MODE_COLUMNS,
                self.mode_records(),
                name="modes",
            ),
            Table(
                "Realised rings over temperature",
                SWEEP_COLUMNS,
                self.sweep_records(),
                name="temperature",
            ),
        ]


MATERIAL_COLUMNS = [
    Column("name", "material", "s"),
    Column("kind", "kind", "s"),
    Column("model", "model", "s"),
    Column("density", "ρ [kg/m³]", ".5g"),
    Column("storage_modulus", "G' [Pa]", ".4g"),
    Column("loss_factor", "η [-]", ".3f"),
    Column("frequency_range", "data f [Hz]", "s"),
    Column("temperature_range", "data T [°C]", "s"),
    Column("origin", "from", "s"),
]


@dataclass(frozen=True)
class MaterialsReport:
    """``dvatool materials``: the library, each material at a frequency and temperature."""

    library: MaterialLibrary
    frequency_hz: float = 200.0
    temperature: float = 20.0

    def records(self) -> list[dict[str, Any]]:
        out = []
        for name, m in self.library.materials.items():
            g = complex(m.complex_modulus(self.frequency_hz, self.temperature))
            fr, tr = m.frequency_range_hz, m.temperature_range
            out.append(
                {
                    "name": name,
                    "kind": m.kind,
                    "model": m.model,
                    "description": m.spec.description,
                    "density": m.density,
                    "storage_modulus": g.real,
                    "loss_factor": g.imag / g.real,
                    "frequency_range_hz": list(fr) if fr else None,
                    "temperature_range": list(tr) if tr else None,
                    "frequency_range": f"{fr[0]:g}-{fr[1]:g}" if fr else "-",
                    "temperature_range_text": f"{tr[0]:g}..{tr[1]:g}" if tr else "-",
                    "origin": m.origin,
                    "sources": dict(m.sources),
                }
            )
        return out

    def payload(self) -> dict[str, Any]:
        records = self.records()
        for r in records:
            r.pop("frequency_range")
            r.pop("temperature_range_text")
        return {
            "frequency_hz": self.frequency_hz,
            "temperature": self.temperature,
            "materials": records,
        }

    def tables(self) -> list[Table]:
        rows = [{**r, "temperature_range": r["temperature_range_text"]} for r in self.records()]
        notes = [
            f"G' and η at {self.frequency_hz:g} Hz and {self.temperature:g} °C; elastomer values "
            "are estimates unless their sources say otherwise (dvatool materials -f json lists "
            "the source of every value; docs/materials.md)."
        ]
        return [
            Table(
                f"Materials at {self.frequency_hz:g} Hz, {self.temperature:g} °C",
                MATERIAL_COLUMNS,
                rows,
                name="materials",
                notes=notes,
            )
        ]
