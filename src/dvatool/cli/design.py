"""``dvatool design``: design the absorbers of a config and report their attenuation."""

from __future__ import annotations

from typing import Annotated

import typer

from dvatool.cli.common import (
    ConfigPath,
    FormatOption,
    OutOption,
    PlotFormat,
    guarded,
    load_or_exit,
    output,
    warn,
    write_files,
)
from dvatool.io.render import OutputFormat


def design(
    file: ConfigPath,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    plot_format: Annotated[
        PlotFormat, typer.Option("--plot-format", help="Format of the plot written with --out.")
    ] = PlotFormat.png,
) -> None:
    """Design the absorbers of FILE (equal peak, H∞, H2, loss-factor, robust, or as given) and
    report their attenuation.

    Table: per absorber (mode, station, f_k, m, λ, J_a, f_a, k_a, c_a, ζ) and per mode (peaks of
    the rolling-direction receptance without/with absorbers, attenuation in dB). Exit code 1
    when a [criteria] limit fails (which one and by how much on stderr), 2 on bad input.
    """
    from dvatool.cli.verdicts import check_criteria
    from dvatool.criteria import figures_of
    from dvatool.design.report import DesignReport
    from dvatool.design.run import run_design

    config = load_or_exit(file)
    result = guarded(lambda: run_design(config, str(file)), str(file))
    for w in result.warnings:
        warn(f"{file}: {w}")
    if out is not None:  # the file writers (and matplotlib) only when files are asked for
        from dvatool.design.outputs import outputs
        from dvatool.io.files import OutputOptions

        write_files(out, outputs(result, OutputOptions(plot_format=plot_format.value)))
    output(DesignReport(result), format)
    check_criteria(config, figures_of("design", result), str(file))
