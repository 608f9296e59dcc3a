"""Tables and JSON of ``dvatool place`` (docs/placement.md), drawn from the records."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dvatool.io.render import Column, Table
from dvatool.placement.study import Candidate, PlacementResult


def _keyed(values: dict[int, float | None]) -> dict[str, float | None]:
    """A per-mode figure keyed by the mode index as a string (JSON object keys)."""
    return {str(k): v for k, v in sorted(values.items())}


def candidate_record(c: Candidate) -> dict[str, Any]:
    """One candidate station of one absorber (SI, Hz, dB; JSON)."""
    rec: dict[str, Any] = {
        "station": c.station,
        "feasible": c.feasible,
        "effective_inertia": c.effective_inertia,  # inf (null) at a node
        "inertia": c.inertia if c.feasible else None,
        "inertia_ratio": c.inertia_ratio if c.feasible else None,
    }
    if not c.feasible:
        rec["reason"] = c.reason
        return rec
    a = c.design
    assert a is not None  # a feasible candidate is designed
    rec.update(
        {
            "method": a.method,
            "tuned_frequency_hz": a.tuned_frequency_hz,
            "stiffness": a.stiffness,
            "damping": a.damping,
            "attenuation_db": _keyed(c.attenuation_db),
            "worst_attenuation_db": c.worst_db,
            "change_db": _keyed(c.change_db),
            "by_station": {s: _keyed(v) for s, v in c.by_station.items()},
        }
    )
    if a.optimisation is not None:  # the candidate's search: did it converge, at what cost
        rec["converged"] = a.optimisation.converged
        rec["evaluations"] = a.optimisation.evaluations
        if not a.optimisation.converged:
            rec["convergence_message"] = a.optimisation.convergence_message
    return rec


@dataclass(frozen=True)
class PlacementReport:
    """``dvatool place``: candidates per absorber, the best station, the best combination."""

    result: PlacementResult

    @property
    def modes(self) -> list[int]:
        found = {m for p in self.result.absorbers for c in p.candidates for m in c.attenuation_db}
        return sorted(found)

    def payload(self) -> dict[str, Any]:
        r = self.result
        best = r.best
        return {
            "name": r.name,
            "response_stations": list(r.response_stations),
            "inertia_rule": r.rule.kind,
            "inertia_rule_description": r.rule.describe(),
            "absorbers": [
                {
                    "name": p.name,
                    "mode": p.mode,
                    "configured_station": p.configured_station,
                    "best_station": p.best_station,
                    "candidates": [candidate_record(c) for c in p.candidates],
                }
                for p in r.absorbers
            ],
            "best_combination": None
            if best is None
            else {
                "stations": dict(best.stations),
                "attenuation_db": _keyed(best.attenuation_db),
                "worst_attenuation_db": best.worst_db,
                "search": best.search,
                "combinations": best.combinations,
                "evaluated": best.evaluated,
            },
        }

    def candidate_rows(self) -> list[dict[str, Any]]:
        rows = []
        for p in self.result.absorbers:
            for c in p.candidates:
                row: dict[str, Any] = {
                    "absorber": f"{p.name} (mode {p.mode})",
                    "mode": p.mode,
                    "station": c.station,
                    "effective_inertia": c.effective_inertia if c.feasible else None,
                    "inertia": c.inertia if c.feasible else None,
                    "inertia_ratio": c.inertia_ratio if c.feasible else None,
                    "stiffness": c.design.stiffness if c.design else None,
                    "damping": c.design.damping if c.design else None,
                    "worst": c.worst_db,
                    "best": "best" if c.station == p.best_station else "",
                    "note": "node"
                    if not c.feasible
                    else ("as config" if c.station == p.configured_station else ""),
                }
                for m in self.modes:
                    row[f"db_{m}"] = c.attenuation_db.get(m)
                rows.append(row)
        return rows

    def tables(self) -> list[Table]:
        r = self.result
        stations = ", ".join(r.response_stations)
        columns = [
            Column("absorber", "absorber", "s"),
            Column("station", "station", "s"),
            Column("effective_inertia", "m [kg m²]", ".6g"),
            Column("inertia", "J_a [kg m²]", ".6g"),
            Column("inertia_ratio", "λ [-]", ".4g"),
            Column("stiffness", "k_a [N m/rad]", ".6g"),
            Column("damping", "c_a [N m s/rad]", ".5g"),
            *[Column(f"db_{m}", f"mode {m} [dB]", ".2f") for m in self.modes],
            Column("worst", "worst [dB]", ".2f"),
            Column("best", "best", "s"),
            Column("note", "note", "s"),
        ]
        notes = [
            f"inertia: {r.rule.describe()}. Each row is `dvatool design` with that absorber "
            "there (inertia_ratio = J_a / m), the others at their configured stations; mode k "
            f"[dB]: attenuation of the resonance peak (physics.md §2), worst of {stations}; "
            "worst: the smallest over the targeted modes; best: the most dB on the absorber's own "
            "mode (then the largest worst); a node of the "
            "absorber's mode is infeasible (an absorber there does nothing)."
        ]
        out = [
            Table(
                "Candidate stations", columns, self.candidate_rows(), name="placement", notes=notes
            )
        ]
        best = r.best
        if best is not None:
            row: dict[str, Any] = {
                **{f"at_{name}": s for name, s in best.stations.items()},
                **{f"db_{m}": v for m, v in best.attenuation_db.items()},
                "worst": best.worst_db,
            }
            cols = [Column(f"at_{name}", name, "s") for name in best.stations]
            cols += [
                Column(f"db_{m}", f"mode {m} [dB]", ".2f") for m in sorted(best.attenuation_db)
            ]
            cols.append(Column("worst", "worst [dB]", ".2f"))
            search = (
                f"exhaustive over all {best.combinations} combinations"
                if best.search == "exhaustive"
                else f"coordinate-wise ({best.combinations} combinations are more than "
                f"exhaustive search covers; {best.evaluated} evaluated): a local optimum"
            )
            out.append(
                Table(
                    "Best combination (largest worst-case attenuation)",
                    cols,
                    [row],
                    name="placement_best",
                    notes=[f"search: {search}."],
                )
            )
        return out
