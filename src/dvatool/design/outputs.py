"""The files of ``dvatool design``, and the design's criteria figures.

``--out DIR`` of either command and ``dvatool batch`` write these dictionaries, so a file has
the same name and the same bytes whichever path wrote it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from dvatool.criteria import figure_name
from dvatool.design.report import DesignReport
from dvatool.io.files import OutputOptions, figure_bytes
from dvatool.io.render import report_files, tables_to_csv

if TYPE_CHECKING:
    from dvatool.design.run import DesignResult
    from dvatool.measurements.data import Measurement


def outputs(
    result: DesignResult, options: OutputOptions, *, measurements: Sequence[Measurement] = ()
) -> dict[str, bytes]:
    """``design.json``, one CSV per table (``absorbers.csv``, ``modes.csv``, ...),
    ``receptance.csv`` (frequency [Hz], magnitude [m/N] and phase without/with absorbers) and,
    with plots, ``receptance.<fmt>`` (seed Figure 7 analogue), each ``receptance_<station>`` for
    every response station when there are several and, when an absorber was
    optimised, ``optimisation.<fmt>`` (no receptance files for a model without a torsion mode,
    a rigid body alone). With ``measurements`` (docs/measurements.md): the
    measured attenuation (``measured.csv``, in ``design.json``) and the measured curves in
    ``receptance.<fmt>``."""
    report: Any = DesignReport(result)
    if measurements:
        from dvatool.measurements.attenuation import MeasuredDesignReport

        report = MeasuredDesignReport(report, measurements)
    files = report_files(report, "design")
    if not result.model.torsional_mode_numbers:  # a rigid body alone: no resonance to draw
        return files
    stations = result.response_stations
    for station in stations:
        table = report.receptance_table(station=station)
        files[f"{receptance_stem(result, station)}.csv"] = tables_to_csv([table]).encode()
    if options.plots:
        from dvatool.design.plots import plot_optimisation, plot_receptance

        fmt = options.plot_format
        for station in stations:
            drawn = [m for m in measurements if m.station == station]
            figure = plot_receptance(result, measurements=drawn, station=station)
            files[f"{receptance_stem(result, station)}.{fmt}"] = figure_bytes(figure, fmt)
        if any(a.optimisation is not None for a in result.absorbers):
            files[f"optimisation.{fmt}"] = figure_bytes(plot_optimisation(result), fmt)
    return files


def receptance_stem(result: DesignResult, station: str) -> str:
    """``receptance`` (one response station), ``receptance_<station>`` (several)."""
    return "receptance" if len(result.response_stations) == 1 else f"receptance_{station}"


def design_figures(result: DesignResult) -> dict[str, float | str]:
    """Figures of ``dvatool design`` (a ``DesignResult``): ``attenuation_db[mode]`` [dB], the
    worst response station's; the reason instead where it is not given (an undamped mode, or
    no absorbers: then for every torsion mode shown without them)."""
    if not result.absorbers:
        return {
            figure_name("attenuation_db", n): "the config has no [[absorbers]]: nothing designed"
            for n in sorted({m.mode for m in result.untreated})
        }
    return {
        figure_name("attenuation_db", m.mode): m.note
        if m.attenuation_db is None
        else float(m.attenuation_db)
        for m in result.modes
    }
