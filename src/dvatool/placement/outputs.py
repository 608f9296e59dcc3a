"""The files of ``dvatool place`` (``--out DIR``): the same names and bytes on every path."""

from __future__ import annotations

from typing import TYPE_CHECKING

from dvatool.io.files import OutputOptions, figure_bytes
from dvatool.io.render import report_files
from dvatool.placement.report import PlacementReport

if TYPE_CHECKING:
    from dvatool.placement.study import PlacementResult


def outputs(result: PlacementResult, options: OutputOptions) -> dict[str, bytes]:
    """``placement.json``, ``placement.csv`` (one row per absorber and candidate station),
    ``placement_best.csv`` (the best combination) and, with plots, ``placement.<fmt>``."""
    files = report_files(PlacementReport(result), "placement")
    if options.plots:
        from dvatool.placement.plots import plot_placement

        files[f"placement.{options.plot_format}"] = figure_bytes(
            plot_placement(result), options.plot_format
        )
    return files
