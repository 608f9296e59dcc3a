"""The files of ``dvatool ring``, and the ring's criteria figures.

``--out DIR`` and ``dvatool batch`` write the dictionary of :func:`outputs`, so a file has the
same name and the same bytes whichever path wrote it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from dvatool.criteria import figure_name
from dvatool.io.files import OutputOptions, figure_bytes
from dvatool.io.render import Table, report_files
from dvatool.ring.report import RingReport

if TYPE_CHECKING:
    from dvatool.ring.records import RingResult

# ``dvatool design`` writes its own modes.csv, and batch puts both commands' files in one
# folder: the ring's per-mode table gets a file name of its own (the table is unchanged)
_CSV_STEMS = {"modes": "ring_modes"}


def _csv_stem(table: Table) -> str:
    return _CSV_STEMS.get(table.name, table.name or "ring")


def outputs(result: RingResult, options: OutputOptions) -> dict[str, bytes]:
    """``ring.json``, one CSV per table (``rings.csv``, ``ring_absorbers.csv``,
    ``ring_modes.csv``, ``temperature.csv``, ...) and, with plots, the cross-section
    ``ring_section_<absorber>.<fmt>`` of each ring (every ring of a multi-ring absorber),
    ``ring_ranking_<absorber>.<fmt>`` when a material is selected, and
    ``attenuation_temperature.<fmt>``."""
    files = report_files(RingReport(result), "ring", _csv_stem)
    if options.plots:
        from dvatool.ring.plots import (
            plot_attenuation_vs_temperature,
            plot_material_ranking,
            plot_ring_section,
            plot_rings_section,
        )

        fmt = options.plot_format
        for d in result.designs:
            section = plot_rings_section(d) if len(d.parts) > 1 else plot_ring_section(d)
            files[f"ring_section_{d.absorber.name}.{fmt}"] = figure_bytes(section, fmt)
            if d.candidates:
                files[f"ring_ranking_{d.absorber.name}.{fmt}"] = figure_bytes(
                    plot_material_ranking(d), fmt
                )
        files[f"attenuation_temperature.{fmt}"] = figure_bytes(
            plot_attenuation_vs_temperature(result), fmt
        )
    return files


def ring_figures(result: RingResult) -> dict[str, float | str]:
    """Figures of ``dvatool ring`` (a ``RingResult``): ``worst_case_attenuation_db[mode]`` over
    each ring's temperature range (the continuous worst case of the robust ring, the sweep and
    the design temperature included) [dB], ``realised_attenuation_db[mode]`` (with every ring at
    its design temperature) [dB], and ``ring_outer_radius[absorber]`` (the largest of its
    rings) [m].

    A targeted mode none of whose absorbers has an ``[absorbers.ring]`` has no realised or
    worst-case figure here: both are then a string saying why (a limit on them is "not
    evaluated", never dropped; a Monte Carlo's worst case of that mode replaces it)."""
    out: dict[str, float | str] = {}
    ringed = {d.absorber.mode for d in result.designs}
    for m in result.modes:
        if m.mode in ringed:
            out[figure_name("realised_attenuation_db", m.mode)] = float(m.attenuation_db)
    for mode in sorted({a.mode for a in result.whole} - ringed):
        names = ", ".join(a.name for a in result.whole if a.mode == mode)
        why = (
            f"no absorber on mode {mode} has an [absorbers.ring] ({names}: a designed ideal "
            f"absorber, its attenuation is the design's attenuation_db[{mode}])"
        )
        out[figure_name("realised_attenuation_db", mode)] = why
        out[figure_name("worst_case_attenuation_db", mode)] = why
    for d in result.designs:
        mode = d.absorber.mode
        worst = min(
            [p.attenuation_db for p in d.sweep] + [d.attenuation_db, d.worst_case.attenuation_db]
        )
        name = figure_name("worst_case_attenuation_db", mode)
        out[name] = min(out.get(name, math.inf), float(worst))
        radius = max(
            [p.ring.geometry.outer_radius for p in d.parts] or [d.ring.geometry.outer_radius]
        )
        out[figure_name("ring_outer_radius", d.absorber.name)] = float(radius)
    return out
