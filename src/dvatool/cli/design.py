"""``dvatool design`` and ``dvatool modes``."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import (
    guarded,
    info,
    load_or_exit,
    output,
    warn,
    write_result_files,
)
from dvatool.io.files import atomic_write_text
from dvatool.io.render import OutputFormat, tables_to_csv


class PlotFormat(StrEnum):
    png = "png"
    svg = "svg"
    pdf = "pdf"


ConfigPath = Annotated[Path, typer.Argument(help="Input TOML file.", show_default=False)]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", "-f", help="Output on stdout.", case_sensitive=False)
]
OutOption = Annotated[
    Path | None, typer.Option("--out", "-o", help="Folder for result files and plots.")
]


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
    from dvatool.design.report import DesignReport
    from dvatool.design.run import run_design

    config = load_or_exit(file)
    result = guarded(lambda: run_design(config, str(file)), str(file))
    for w in result.warnings:
        warn(f"{file}: {w}")
    report = DesignReport(result)
    if out is not None:
        written = write_result_files(out, report, "design")
        table = report.receptance_table()
        atomic_write_text(out / "receptance.csv", tables_to_csv([table]))
        written.append(out / "receptance.csv")
        from dvatool.io.plotting import plot_receptance, save_figure

        plot_path = out / f"receptance.{plot_format.value}"
        save_figure(plot_receptance(result), str(plot_path), fmt=plot_format.value)
        written.append(plot_path)
        if any(a.optimisation is not None for a in result.absorbers):
            from dvatool.design.plots_optimisation import plot_optimisation

            opt_path = out / f"optimisation.{plot_format.value}"
            save_figure(plot_optimisation(result), str(opt_path), fmt=plot_format.value)
            written.append(opt_path)
        info("wrote " + ", ".join(str(p) for p in written))
    output(report, format)
    from dvatool.cli.verdicts import check_criteria
    from dvatool.criteria import figures_of

    check_criteria(config, figures_of("design", result), str(file))


def modes(
    file: ConfigPath,
    format: FormatOption = OutputFormat.table,
    count: Annotated[
        int, typer.Option("--count", "-n", help="How many modes, from the rigid one (0: all).")
    ] = 6,
    out: OutOption = None,
) -> None:
    """Print the torsion modes of FILE: frequency, damping, modal inertia, shape and effective
    inertia at each station."""
    from dvatool.design.report import ModesReport
    from dvatool.design.run import build_model

    config = load_or_exit(file)
    model = guarded(lambda: build_model(config), str(file))
    report = ModesReport(model, count=max(count, 0))
    if out is not None:
        written = write_result_files(out, report, "modes")
        info("wrote " + ", ".join(str(p) for p in written))
    output(report, format)
