"""The files of a sensitivity run: ``dvatool sensitivity --out`` and ``dvatool batch`` write
these, with the same names and bytes.

Every CSV is prefixed ``sensitivity_`` so that a config's batch folder (which also holds
design.json, modes.csv, ...) has no clashes.
"""

from __future__ import annotations

from dvatool.io.files import OutputOptions, figure_bytes
from dvatool.io.render import tables_to_csv, to_json
from dvatool.sensitivity.plots import plot_histogram, plot_map, plot_sweep
from dvatool.sensitivity.report import MonteCarloReport, SweepReport
from dvatool.sensitivity.run import MonteCarlo, Sweep


def outputs(result: Sweep | MonteCarlo, options: OutputOptions) -> dict[str, bytes]:
    """File name -> bytes of a sweep, a map or a Monte Carlo run, in writing order.

    ``sensitivity.json`` (the report's payload), one ``sensitivity_<table>.csv`` per table
    (``sweep``; ``summary`` and ``map``; ``summary`` and ``histogram``) and, with
    ``options.plots``, the figure ``sweep``, ``map`` or ``histogram`` in
    ``options.plot_format``.
    """
    if isinstance(result, MonteCarlo):
        report: SweepReport | MonteCarloReport = MonteCarloReport(result)
        figure, plot = "histogram", plot_histogram
    else:
        report = SweepReport(result)
        figure, plot = ("map", plot_map) if report.is_map else ("sweep", plot_sweep)
    files = {"sensitivity.json": to_json(report.payload()).encode()}
    for table in report.tables():
        files[f"sensitivity_{table.name}.csv"] = tables_to_csv([table]).encode()
    if options.plots:
        fmt = options.plot_format
        files[f"{figure}.{fmt}"] = figure_bytes(plot(result), fmt)
    return files
