"""``dvatool ring``'s result: JSON payload and tables (SI in JSON)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dvatool.design.report import LOSS_FACTOR_COLUMNS, absorber_record
from dvatool.io.render import Column, Table
from dvatool.ring.records import RingDesign, RingPartDesign, RingResult, TuningSummary
from dvatool.ring.sizing import CONSTRAINT_NAMES


def summary_record(s: TuningSummary, rank: int | None = None) -> dict[str, Any]:
    """A design in brief (``design_temperature_tuning``, a ``candidates`` entry): per-ring
    dimensions as lists (SI units, Hz, degC, dB)."""
    out: dict[str, Any] = {} if rank is None else {"rank": rank}
    out.update(
        {
            "material": s.material,
            "tuning": s.tuning,
            "feasible": s.feasible,
            "eligible": s.eligible,
            "limits": list(s.limits),
            "layer_thickness": list(s.layer_thickness),
            "outer_radius": list(s.outer_radius),
            "width": list(s.width),
            "mass": s.mass,
            "inertia": s.inertia,
            "tuned_frequency_hz": list(s.tuned_frequency_hz),
            "attenuation_db": s.attenuation_db,
            "worst_case_attenuation_db": s.worst.attenuation_db,
            "worst_case_temperature": s.worst.temperature,
            "worst_case_frequency_scale": s.worst.frequency_scale,
            "outside_data": s.outside_data or None,
            "message": s.message or None,
        }
    )
    return out


def part_record(p: RingPartDesign) -> dict[str, Any]:
    """One ring of a multi-ring absorber (SI units, Hz), at the design temperature."""
    g = p.ring.geometry
    return {
        "name": p.name,
        "layer_thickness": g.layer_thickness,
        "ring_bore": g.ring_bore,
        "outer_radius": g.outer_radius,
        "width": g.width,
        "mass": p.ring.mass,
        "inertia": p.ring.inertia,
        "stiffness": p.absorber.stiffness,
        "damping": p.absorber.damping,
        "loss_factor": p.loss_factor,
        "geometry_factor": g.geometry_factor,
        "tuned_frequency_hz": p.tuned_frequency_hz,
        "feasible": p.sizing.feasible,
        "limits": list(p.sizing.limits),
        "message": p.sizing.message or None,
    }


def ring_record(d: RingDesign) -> dict[str, Any]:
    """The ``"ring"`` record of an absorber (SI units, Hz, degC)."""
    g = d.ring.geometry
    worst = d.worst_case
    n = len(d.parts)
    return {
        "material": d.material or d.spec.material,
        "ring_material": d.spec.ring_material,
        "axle_radius": g.axle_radius,
        "layer_thickness": g.layer_thickness,
        "ring_bore": g.ring_bore,
        "outer_radius": g.outer_radius,
        "width": g.width,
        "mass": sum(p.ring.mass for p in d.parts) if d.parts else d.ring.mass,
        "inertia": d.absorber.inertia,
        "stiffness": d.absorber.stiffness,
        "damping": d.absorber.damping,
        "loss_factor": d.loss_factor,
        "storage_modulus": d.absorber.stiffness / g.geometry_factor,
        "geometry_factor": g.geometry_factor,
        "tuned_frequency_hz": d.tuned_frequency_hz,
        "temperature": d.spec.temperature,
        "tuning": d.tuning,
        "count": max(n, 1),
        "frequency_scatter": d.spec.frequency_scatter,
        "attenuation_db": d.attenuation_db,
        "equal_peak_attenuation_db": None,  # filled by RingReport (per mode)
        "worst_case_attenuation_db": worst.attenuation_db,
        "worst_case_temperature": worst.temperature,
        "worst_case_frequency_scale": getattr(worst, "frequency_scale", 1.0),
        "single_ring_worst_case_attenuation_db": d.single_ring_worst_db,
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
        "design_temperature_tuning": (
            None
            if d.design_temperature_tuning is None
            else summary_record(d.design_temperature_tuning)
        ),
        "candidates": [summary_record(c, k + 1) for k, c in enumerate(d.candidates)],
        "parts": [part_record(p) for p in d.parts] if n > 1 else [],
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

TUNING_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("tuning", "tuning", "s"),
    Column("material", "layer", "s"),
    Column("h_mm", "h [mm]", "s"),
    Column("R_mm", "R [mm]", "s"),
    Column("L_mm", "L [mm]", "s"),
    Column("attenuation_db", "dB at design T", ".2f"),
    Column("worst_case_attenuation_db", "worst dB", ".2f"),
    Column("worst_case_temperature", "worst at [°C]", ".2f"),
    Column("feasible", "fits", "s"),
]

CANDIDATE_COLUMNS = [
    Column("name", "absorber", "s"),
    Column("rank", "rank", "d"),
    Column("material", "layer", "s"),
    Column("feasible", "fits", "s"),
    Column("limits", "binding", "s"),
    Column("h_mm", "h [mm]", "s"),
    Column("R_mm", "R [mm]", "s"),
    Column("L_mm", "L [mm]", "s"),
    Column("mass", "mass [kg]", ".4g"),
    Column("attenuation_db", "dB at design T", ".2f"),
    Column("worst_case_attenuation_db", "worst dB", ".2f"),
    Column("worst_case_temperature", "worst at [°C]", ".2f"),
    Column("data", "data", "s"),
]

PART_COLUMNS = [
    Column("name", "ring", "s"),
    Column("h_mm", "h [mm]", ".3f"),
    Column("R_mm", "R [mm]", ".2f"),
    Column("L_mm", "L [mm]", ".2f"),
    Column("mass", "mass [kg]", ".4g"),
    Column("inertia", "J [kg m²]", ".5g"),
    Column("stiffness", "k [N m/rad]", ".5g"),
    Column("loss_factor", "η [-]", ".3f"),
    Column("tuned_frequency_hz", "f_a [Hz]", ".5g"),
    Column("feasible", "fits", "s"),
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
        for i, a in enumerate(r.whole):
            rec = absorber_record(r.model, a)
            if i in rings:
                ring = ring_record(rings[i])
                ring["equal_peak_attenuation_db"] = ideal_db.get(a.mode)
                rec["ring"] = ring
            records.append(rec)
        return records

    def mode_records(self) -> list[dict[str, Any]]:
        """Per targeted mode, with several response stations the worst one's figures, its
        name and each station's realised and ideal dB (``stations``)."""
        out = []
        for m in self.result.modes:
            rec: dict[str, Any] = {
                "index": m.mode,
                "frequency_hz": m.frequency_hz,
                "peak_without": m.peak_without,
                "peak_with": m.peak_with,
                "peak_frequency_with_hz": m.peak_frequency_with_hz,
                "attenuation_db": m.attenuation_db,
                "equal_peak_attenuation_db": m.equal_peak_attenuation_db,
            }
            if m.by_station:
                rec["station"] = m.station
                rec["stations"] = {
                    s: {"attenuation_db": ring, "equal_peak_attenuation_db": ideal}
                    for s, (ring, ideal) in m.by_station.items()
                }
            out.append(rec)
        return out

    def sweep_records(self) -> list[dict[str, Any]]:
        return [
            {
                "absorber": name,
                "mode": d.absorber.mode,
                "temperature": p.temperature,
                "tuned_frequency_hz": p.tuned_frequency_hz,
                "storage_modulus": p.storage_modulus,
                "loss_factor": p.loss_factor,
                "stiffness": p.stiffness,
                "attenuation_db": p.attenuation_db,
            }
            for d in self.result.designs
            for part in (d.parts or [None])
            for p in (d.sweep if part is None else part.sweep)
            for name in [d.absorber.name if part is None else part.name]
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
                    "material": ring["material"],
                }
            )
        return rows

    def material_rows(self) -> list[dict[str, Any]]:
        """The rings against the unconstrained optimum, with the keys of ``dvatool design``'s
        material-constrained table (``loss_factor_given``: the material's eta at f_a)."""
        # one ring each: the comparison is of one spring against the free optimum
        return [
            {**r, "loss_factor_given": r["loss_factor"]}
            for r in self.ring_rows()
            if r["count"] == 1
        ]

    def notes(self) -> list[str]:
        out = []
        for d in self.result.designs:
            g = d.ring.geometry
            lim = ", ".join(CONSTRAINT_NAMES[x] for x in d.sizing.limits) or "none"
            rings = d.parts if len(d.parts) > 1 else []
            head = (
                f"{d.absorber.name}: {d.material} layer h = {1e3 * g.layer_thickness:.3f} mm "
                f"on r_i = {1e3 * g.axle_radius:g} mm, {d.spec.ring_material} rings "
                f"r_o = {1e3 * g.ring_bore:.3f} mm to R = {1e3 * g.outer_radius:.2f} mm, "
                f"L = {1e3 * g.width:.2f} mm; tuning: {d.tuning}, at "
                f"{d.spec.temperature:g} °C; limited by: {lim}"
            )
            if rings:
                head = (
                    f"{d.absorber.name}: {len(rings)} {d.material} rings side by side "
                    f"(see 'Rings of {d.absorber.name}'); tuning: {d.tuning}; limited by: {lim}"
                )
            out.append(head)
            w = d.worst_case
            scatter = (
                f" and host frequencies x (1 ± {d.spec.frequency_scatter:g})"
                if d.spec.frequency_scatter
                else ""
            )
            if d.spec.temperature_range is not None or scatter:
                lo, hi = d.spec.temperature_range or (d.spec.temperature, d.spec.temperature)
                out.append(
                    f"{d.absorber.name}: worst case over {lo:g}..{hi:g} °C{scatter} "
                    f"(continuous): {w.attenuation_db:.2f} dB at {w.temperature:.2f} °C"
                )
            dt = d.design_temperature_tuning
            if dt is not None and dt.eligible:
                out.append(
                    f"{d.absorber.name}: against the design-temperature ring (material-optimum): "
                    f"worst case {w.attenuation_db - dt.worst.attenuation_db:+.2f} dB, "
                    f"at {d.spec.temperature:g} °C {d.attenuation_db - dt.attenuation_db:+.2f} dB"
                )
            elif dt is not None:  # no option: its figures are not of the designed absorber
                out.append(
                    f"{d.absorber.name}: the design-temperature ring (material-optimum) is not "
                    f"an option, it is infeasible: {dt.why_not_eligible}; for reference only, "
                    f"that ring gives {dt.attenuation_db:.2f} dB at {d.spec.temperature:g} °C, "
                    f"worst case {dt.worst.attenuation_db:.2f} dB"
                )
                share = dt.inertia / d.ideal.inertia
                if share < 1.0 and dt.worst.attenuation_db > w.attenuation_db:
                    out.append(
                        f"{d.absorber.name}: that lighter ring ({100 * share:.1f} % of the "
                        f"designed J_a) does better in the worst case than the ring above "
                        f"({dt.worst.attenuation_db:.2f} against {w.attenuation_db:.2f} dB): "
                        f"the rings cannot use the designed inertia; an absorber designed with "
                        f"inertia_ratio x {share:.3g} may realise more (run dvatool ring with it)"
                    )
            if d.single_ring_worst_db is not None:
                gain = w.attenuation_db - d.single_ring_worst_db
                verdict = "beat" if gain >= 0.05 else "do not beat"
                out.append(
                    f"{d.absorber.name}: {len(d.parts)} rings {verdict} one ring: worst case "
                    f"{w.attenuation_db:.2f} dB against {d.single_ring_worst_db:.2f} dB "
                    f"({gain:+.2f} dB)"
                )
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

    def tuning_rows(self) -> list[dict[str, Any]]:
        """The worst-case ring beside the design-temperature ring (worst-case tuning only)."""
        rows = []
        for d in self.result.designs:
            dt = d.design_temperature_tuning
            if dt is None:
                continue
            w = d.worst_case
            rows.append(
                {
                    "name": d.absorber.name,
                    "tuning": d.tuning,
                    "material": d.material,
                    "h_mm": " / ".join(
                        f"{1e3 * p.ring.geometry.layer_thickness:.3f}" for p in d.parts
                    ),
                    "R_mm": " / ".join(
                        f"{1e3 * p.ring.geometry.outer_radius:.2f}" for p in d.parts
                    ),
                    "L_mm": " / ".join(f"{1e3 * p.ring.geometry.width:.2f}" for p in d.parts),
                    "attenuation_db": d.attenuation_db,
                    "worst_case_attenuation_db": w.attenuation_db,
                    "worst_case_temperature": w.temperature,
                    "feasible": "yes" if d.sizing.feasible else "no",
                }
            )
            rows.append(
                {
                    "name": d.absorber.name,
                    "tuning": "material-optimum (design T)"
                    + ("" if dt.eligible else ", no option"),
                    "feasible": "yes" if dt.feasible else "no",
                    "material": dt.material,
                    "h_mm": f"{1e3 * dt.layer_thickness[0]:.3f}",
                    "R_mm": f"{1e3 * dt.outer_radius[0]:.2f}",
                    "L_mm": f"{1e3 * dt.width[0]:.2f}",
                    "attenuation_db": dt.attenuation_db,
                    "worst_case_attenuation_db": dt.worst.attenuation_db,
                    "worst_case_temperature": dt.worst.temperature,
                }
            )
        return rows

    def tuning_notes(self) -> list[str]:
        """Why a design-temperature ring of :meth:`tuning_rows` is no option (its figures are
        those of a ring that does not realise the designed absorber)."""
        return [
            f"{d.absorber.name}: the design-temperature ring is no option: "
            f"{d.design_temperature_tuning.why_not_eligible}"
            for d in self.result.designs
            if d.design_temperature_tuning is not None and not d.design_temperature_tuning.eligible
        ]

    def candidate_rows(self) -> list[dict[str, Any]]:
        rows = []
        for d in self.result.designs:
            for k, c in enumerate(d.candidates):
                rows.append(
                    {
                        "name": d.absorber.name,
                        "rank": k + 1,
                        "material": c.material,
                        "feasible": "yes" if c.feasible else "no",
                        "limits": ", ".join(c.limits) or "-",
                        "h_mm": " / ".join(f"{1e3 * h:.3f}" for h in c.layer_thickness),
                        "R_mm": " / ".join(f"{1e3 * x:.2f}" for x in c.outer_radius),
                        "L_mm": " / ".join(f"{1e3 * x:.2f}" for x in c.width),
                        "mass": c.mass,
                        "attenuation_db": c.attenuation_db,
                        "worst_case_attenuation_db": c.worst.attenuation_db,
                        "worst_case_temperature": c.worst.temperature,
                        "data": "outside" if c.outside_data else "inside",
                    }
                )
        return rows

    def part_rows(self) -> list[dict[str, Any]]:
        rows = []
        for d in self.result.designs:
            if len(d.parts) < 2:
                continue
            for p in d.parts:
                rec = part_record(p)
                rows.append(
                    {
                        **rec,
                        "h_mm": 1e3 * rec["layer_thickness"],
                        "R_mm": 1e3 * rec["outer_radius"],
                        "L_mm": 1e3 * rec["width"],
                        "feasible": "yes" if rec["feasible"] else "no",
                    }
                )
        return rows

    def tables(self) -> list[Table]:
        r = self.result
        extra = []
        if self.tuning_rows():
            extra.append(
                Table(
                    "Worst-case tuning against the design-temperature tuning",
                    TUNING_COLUMNS,
                    self.tuning_rows(),
                    name="ring_tuning",
                    notes=[
                        "worst case: the smallest attenuation of the ring's mode over the "
                        "continuous temperature range (and the host scatter, when given); "
                        "h / R / L of each ring in mm",
                        *self.tuning_notes(),
                    ],
                )
            )
        if self.candidate_rows():
            extra.append(
                Table(
                    "Material ranking (worst-case dB, then dB at the design temperature, "
                    "then mass)",
                    CANDIDATE_COLUMNS,
                    self.candidate_rows(),
                    name="ring_ranking",
                    notes=[
                        "data outside: the material is used beyond the temperature or frequency "
                        "range its data are stated for; such a candidate, and one that does not "
                        "fit, ranks after every one that fits inside its data"
                    ],
                )
            )
        if self.part_rows():
            names = ", ".join(d.absorber.name for d in r.designs if len(d.parts) > 1)
            extra.append(
                Table(f"Rings of {names}", PART_COLUMNS, self.part_rows(), name="ring_parts")
            )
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
            self._modes_table(),
            *extra,
            *self.temperature_tables(),
        ]

    def _modes_table(self) -> Table:
        """The attenuation per mode with the rings as realised: at the response station, or
        at the worst of several (each station's dB in the table too)."""
        r = self.result
        several = any(m.by_station for m in r.modes)
        if not several:
            return Table(
                f"Attenuation at {r.station}, {r.temperature:g} °C (rings as realised)",
                RING_MODE_COLUMNS,
                self.mode_records(),
                name="modes",
            )
        stations = list(next(m.by_station for m in r.modes if m.by_station))
        columns = [*RING_MODE_COLUMNS, Column("station", "worst at", "s")]
        rows = []
        for rec in self.mode_records():
            row = dict(rec)
            for s in stations:
                row[f"db_{s}"] = rec["stations"][s]["attenuation_db"]
            rows.append(row)
        columns += [Column(f"db_{s}", f"{s} [dB]", ".2f") for s in stations]
        return Table(
            f"Attenuation, worst of {', '.join(stations)}, {r.temperature:g} °C (rings as "
            "realised; sized and swept over temperature at the worst of the stations; the "
            "equal-peak ideal at the station where the ring is worst)",
            columns,
            rows,
            name="modes",
        )

    def temperature_tables(self) -> list[Table]:
        """One table per ring absorber over temperature: its rings' tuning, modulus, loss
        factor and stiffness, and the absorber's attenuation (one row per temperature; with
        several rings, each ring's f_a, eta and k_a side by side). A config with one ring
        absorber keeps the name ``temperature`` (``temperature.csv``); with several, each is
        ``temperature_<absorber>``."""
        designs = self.result.designs
        out = []
        for d in designs:
            name = "temperature" if len(designs) == 1 else f"temperature_{d.absorber.name}"
            what = f"{d.absorber.name} ({d.material or d.spec.material}"
            if len(d.parts) <= 1:
                rows = [r for r in self.sweep_records() if r["absorber"] == d.absorber.name]
                title = (
                    "Realised rings over temperature"
                    if len(designs) == 1
                    else f"Realised ring {what}) over temperature"
                )
                out.append(Table(title, SWEEP_COLUMNS, rows, name=name))
                continue
            columns = [
                Column("temperature", "T [°C]", ".1f"),
                Column("attenuation_db", "attenuation [dB]", ".2f"),
            ]
            rows = [
                {"temperature": p.temperature, "attenuation_db": p.attenuation_db}
                for p in d.parts[0].sweep
            ]
            for part in d.parts:
                n = part.name
                columns += [
                    Column(f"{n}_tuned_frequency_hz", f"{n} f_a [Hz]", ".5g"),
                    Column(f"{n}_loss_factor", f"{n} η [-]", ".3f"),
                    Column(f"{n}_stiffness", f"{n} k_a [N m/rad]", ".5g"),
                ]
                for row, p in zip(rows, part.sweep, strict=True):
                    row[f"{n}_tuned_frequency_hz"] = p.tuned_frequency_hz
                    row[f"{n}_loss_factor"] = p.loss_factor
                    row[f"{n}_stiffness"] = p.stiffness
            title = f"{what}, {len(d.parts)} rings) over temperature"
            out.append(Table(title, columns, rows, name=name))
        return out
