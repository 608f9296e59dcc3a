"""``dvatool ring`` (size viscoelastic rings) and ``dvatool materials`` (list the library)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import guarded, info, load_or_exit, output, warn, write_result_files
from dvatool.cli.design import ConfigPath, FormatOption, OutOption, PlotFormat
from dvatool.io.render import OutputFormat

MaterialsOption = Annotated[
    list[Path] | None,
    typer.Option(
        "--materials",
        "-m",
        help="User materials file ([materials.NAME] tables); may be repeated. Its names "
        "replace the shipped library's.",
    ),
]


def _library(config, files: list[Path], file: str):
    from dvatool.materials.models import material_library

    library = guarded(lambda: material_library(config, files), file)
    for name in library.overridden:
        info(f"{file}: material {name} replaces an earlier definition")
    return library


def ring(
    file: ConfigPath,
    materials: MaterialsOption = None,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    plot_format: Annotated[
        PlotFormat, typer.Option("--plot-format", help="Format of the plots written with --out.")
    ] = PlotFormat.png,
) -> None:
    """Size the viscoelastic ring of every absorber with an [absorbers.ring] section of FILE.

    For each: layer thickness h, outer radius R and width L realising the absorber with the
    material's loss factor (material-constrained tuning), or the closest ring that fits and the
    constraint that binds; its attenuation at the design temperature and the worst case over
    the temperature range. --out DIR writes ring.json, one CSV per table,
    ring_section_<absorber>.png and attenuation_temperature.png.
    """
    from dvatool.ring.report import RingReport
    from dvatool.ring.run import run_rings

    config = load_or_exit(file)
    library = _library(config, list(materials or []), str(file))
    result = guarded(lambda: run_rings(config, library, str(file)), str(file))
    for w in result.warnings:
        warn(f"{file}: {w}")
    report = RingReport(result)
    if out is not None:
        from dvatool.io.plotting import save_figure
        from dvatool.ring.plots import plot_attenuation_vs_temperature, plot_ring_section

        figures = [
            (f"ring_section_{d.absorber.name}", plot_ring_section(d)) for d in result.designs
        ]
        figures.append(("attenuation_temperature", plot_attenuation_vs_temperature(result)))
        written = write_result_files(out, report, "ring")
        for stem, fig in figures:
            path = out / f"{stem}.{plot_format.value}"
            save_figure(fig, str(path), fmt=plot_format.value)
            written.append(path)
        info("wrote " + ", ".join(str(p) for p in written))
    output(report, format)
    from dvatool.cli.verdicts import check_criteria
    from dvatool.criteria import figures_of

    check_criteria(config, figures_of("ring", result), str(file))


def materials(
    file: Annotated[
        Path | None,
        typer.Argument(
            help="Optional config whose [materials] are listed too.", show_default=False
        ),
    ] = None,
    materials: MaterialsOption = None,
    frequency: Annotated[
        float, typer.Option("--frequency", help="Frequency of the G', η columns [Hz].", min=1e-9)
    ] = 200.0,
    temperature: Annotated[
        float, typer.Option("--temperature", help="Temperature of the G', η columns [°C].")
    ] = 20.0,
    format: FormatOption = OutputFormat.table,
) -> None:
    """List the materials library (shipped, --materials files, FILE's [materials])."""
    from dvatool.ring.report import MaterialsReport

    config = load_or_exit(file) if file is not None else None
    library = _library(config, list(materials or []), str(file or "materials"))
    output(MaterialsReport(library, frequency, temperature), format)
