"""The scaling table as a result: ``dvatool scale --explain`` (records, payload, tables)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dvatool.io.render import Column, Table
from dvatool.scaling.rules import SCOPE_TEXT, TABLE, ScalingTable


@dataclass(frozen=True)
class ScalingReport:
    """The scaling table: key, dimension, unit, power of e and, for a given e, the factor (or,
    for a level in dB, what is added to it)."""

    table: ScalingTable = TABLE
    factor: float | None = None

    def records(self) -> list[dict[str, Any]]:
        return [
            {
                "file": r.scope,
                "key": r.key,
                "dimension": r.dimension.name,
                "unit": r.dimension.unit,
                "exponent": r.dimension.exponent,
                "factor": None
                if self.factor is None or r.dimension.decibel
                else r.dimension.factor(self.factor),
                "shift_db": None
                if self.factor is None or not r.dimension.decibel
                else r.dimension.shift_db(self.factor),
            }
            for r in self.table.rules
        ]

    def payload(self) -> dict[str, Any]:
        return {"length_factor": self.factor, "keys": self.records()}

    def tables(self) -> list[Table]:
        columns = [
            Column("key", "key", "s"),
            Column("dimension", "dimension", "s"),
            Column("unit", "unit", "s"),
            Column("exponent", "power of e", "d"),
        ]
        if self.factor is not None:
            columns.append(Column("factor", f"factor (e = {self.factor:g})", ".6g"))
            columns.append(Column("shift_db", "added (dB)", ".6g"))
        records = self.records()
        notes = [
            "value_scaled = value x e^n (physics.md §5, seed §5.1): lengths e, masses e³, "
            "times e; same materials, same speed V, forces e².",
            "count: whole numbers (mode numbers, elements), never scaled.",
            "A level in dB re a reference (level_db of a roughness spectrum, dB re 1 µm) is "
            "shifted, not multiplied: value + 20 n log10 e.",
        ]
        out = []
        for scope, title in SCOPE_TEXT.items():
            rows = [r for r in records if r["file"] == scope]
            if rows:
                out.append(
                    Table(
                        f"Scaling exponents: {title}",
                        columns,
                        rows,
                        name=f"scaling_{scope}",
                        notes=notes if scope == "csv" else (),
                    )
                )
        return out
