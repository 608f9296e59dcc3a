"""``dvatool modes --bending``: the torsion modes and the free-free bending modes, one report.

Records of :class:`dvatool.model.bending.BendingModes` (docs/bending.md); the table, JSON and
CSV come from ``payload()`` and ``tables()`` as every report's (``io.render``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dvatool.io.render import Column, Table
from dvatool.model.bending import BendingModes


def bending_records(modes: BendingModes) -> list[dict[str, Any]]:
    """One record per bending mode: ``index`` (within its plane, 1 = lowest), ``frequency_hz``
    [Hz], ``plane``, ``symmetry``, ``symmetry_index`` [-], ``modal_mass`` [kg], ``shape``
    (deflection at each station, largest 1) [-] and ``rotation`` [1/m]."""
    return [
        {
            "index": int(modes.numbers[k]),
            "frequency_hz": float(modes.frequencies_hz[k]),
            "plane": modes.planes[k],
            "symmetry": modes.symmetry[k],
            "symmetry_index": float(modes.symmetry_index[k]),
            "modal_mass": float(modes.modal_masses[k]),
            "shape": {s: float(modes.shapes[i, k]) for i, s in enumerate(modes.stations)},
            "rotation": {s: float(modes.rotations[i, k]) for i, s in enumerate(modes.stations)},
        }
        for k in range(modes.n_modes)
    ]


@dataclass(frozen=True)
class BendingModesReport:
    """The torsion report (``torsion``, a ``ModesReport``; None: bending only) with the
    bending modes added."""

    torsion: Any
    bending: BendingModes
    whirl: Any = None  # a gyroscopic.WhirlModes (--speed), or None

    def payload(self) -> dict[str, Any]:
        out = {} if self.torsion is None else dict(self.torsion.payload())
        out["station_positions_m"] = {
            s: float(x)
            for s, x in zip(self.bending.stations, self.bending.positions_m, strict=True)
        }
        out["wheelset_mass"] = self.bending.total_mass
        out["bending_modes"] = bending_records(self.bending)
        if self.whirl is not None:
            out["whirl"] = whirl_payload(self.whirl)
        return out

    def tables(self) -> list[Table]:
        records = bending_records(self.bending)
        summary = [
            Column("index", "mode", "d"),
            Column("plane", "plane", "s"),
            Column("frequency_hz", "f [Hz]", ".6g"),
            Column("symmetry", "symmetry", "s"),
            Column("symmetry_index", "mirror corr. [-]", "+.3f"),
            Column("modal_mass", "modal mass [kg]", ".5g"),
        ]
        shape_cols = [
            Column("index", "mode", "d"),
            Column("station", "station", "s"),
            Column("position", "x [m]", ".4g"),
            Column("shape", "w [-]", "+.4f"),
            Column("rotation", "θ [1/m]", "+.4f"),
        ]
        positions = dict(zip(self.bending.stations, self.bending.positions_m, strict=True))
        order = sorted(self.bending.stations, key=positions.get)
        rows = [
            {
                "index": r["index"],
                "station": s,
                "position": float(positions[s]),
                "shape": r["shape"][s],
                "rotation": r["rotation"][s],
            }
            for r in records
            if r["plane"] == "vertical"
            for s in order
        ]
        notes = [
            "Free-free, no spin: the lateral plane's modes are the vertical plane's. symmetry: "
            "sign of the correlation of the deflection with its mirror image about the middle "
            "of the line (mirror corr. +1 symmetric, -1 antisymmetric).",
            f"wheelset mass (stations and shafts) {self.bending.total_mass:.5g} kg",
        ]
        whirl = [] if self.whirl is None else [whirl_table(self.whirl)]
        return [
            *([] if self.torsion is None else self.torsion.tables()),
            Table("Bending modes (free-free)", summary, records, name="bending_modes"),
            *whirl,
            Table(
                "Bending mode shapes (vertical plane; deflection w, rotation θ)",
                shape_cols,
                rows,
                name="bending_shapes",
                notes=notes,
            ),
        ]


def whirl_payload(w: Any) -> dict[str, Any]:
    """JSON ``whirl``: ``rolling_radius`` [m], ``speeds`` [m/s], ``spin_hz`` [Hz] and per mode
    ``index``, ``symmetry``, ``rest_hz``, ``backward_hz[]``, ``forward_hz[]`` (one per speed)."""
    return {
        "rolling_radius": w.rolling_radius,
        "speeds": [float(v) for v in w.speeds],
        "spin_hz": [float(f) for f in w.spin_hz],
        "modes": [
            {
                "index": k + 1,
                "symmetry": w.symmetry[k],
                "rest_hz": float(w.rest_hz[k]),
                "backward_hz": [float(f) for f in w.backward_hz[:, k]],
                "forward_hz": [float(f) for f in w.forward_hz[:, k]],
            }
            for k in range(w.n_modes)
        ],
    }


def whirl_table(w: Any) -> Table:
    """Per speed and mode: the spin, the rest frequency, backward and forward whirl, split."""
    rows = [
        {
            "speed": float(v),
            "kmh": 3.6 * float(v),
            "spin_hz": float(w.spin_hz[i]),
            "index": k + 1,
            "symmetry": w.symmetry[k],
            "rest_hz": float(w.rest_hz[k]),
            "backward_hz": float(w.backward_hz[i, k]),
            "forward_hz": float(w.forward_hz[i, k]),
            "split_percent": 100.0 * float(w.split[i, k]),
        }
        for i, v in enumerate(w.speeds)
        for k in range(w.n_modes)
    ]
    columns = [
        Column("speed", "V [m/s]", ".4g"),
        Column("kmh", "V [km/h]", ".4g"),
        Column("spin_hz", "spin [Hz]", ".4g"),
        Column("index", "mode", "d"),
        Column("symmetry", "symmetry", "s"),
        Column("rest_hz", "at rest [Hz]", ".5g"),
        Column("backward_hz", "backward [Hz]", ".5g"),
        Column("forward_hz", "forward [Hz]", ".5g"),
        Column("split_percent", "split [%]", ".2f"),
    ]
    return Table(
        "Bending modes of the spinning wheelset: backward and forward whirl (gyroscopic)",
        columns,
        rows,
        name="whirl",
        notes=[
            f"spin = V / (2 pi r), r = {w.rolling_radius:g} m; split = (forward - backward) / "
            "at rest; free-free line, gyroscopic coupling of the shafts' and stations' polar "
            "inertia (docs/bending.md, At speed)"
        ],
    )
