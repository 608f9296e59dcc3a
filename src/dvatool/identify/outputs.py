"""The files of ``dvatool identify --out``."""

from __future__ import annotations

from dvatool.identify.report import IdentifyReport
from dvatool.identify.run import IdentifyResult
from dvatool.io.files import OutputOptions, figure_bytes
from dvatool.io.render import report_files


def outputs(result: IdentifyResult, options: OutputOptions) -> dict[str, bytes]:
    """``identify.json``, ``modes.csv``, ``absorbers.csv`` (when absorbers were fitted),
    ``fit.csv`` and, with plots, ``fit.<fmt>`` (measurement vs identified model)."""
    files = report_files(IdentifyReport(result), "identify")
    if options.plots:
        from dvatool.identify.plots import plot_fit

        files[f"fit.{options.plot_format}"] = figure_bytes(plot_fit(result), options.plot_format)
    return files
