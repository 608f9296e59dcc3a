"""``dvatool ring``: size the viscoelastic rings that realise a config's absorbers."""

from __future__ import annotations

from dvatool.cli.common import (
    ConfigPath,
    FormatOption,
    OutOption,
    PlotFormat,
    PlotFormatOption,
    StrictOption,
    guarded,
    load_or_exit,
    output,
    warn,
    write_files,
)
from dvatool.cli.materials import MaterialsOption, _library
from dvatool.io.render import OutputFormat


def ring(
    file: ConfigPath,
    materials: MaterialsOption = None,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    plot_format: PlotFormatOption = PlotFormat.png,
    strict: StrictOption = False,
) -> None:
    """Size the viscoelastic ring of every absorber with an [absorbers.ring] section of FILE.

    For each: layer thickness h, outer radius R and width L realising the absorber with the
    material's loss factor (material-constrained tuning), or the closest ring that fits and the
    constraint that binds; its attenuation at the design temperature and the worst case over
    the temperature range. --out DIR writes ring.json, one CSV per table (the per-mode table as
    ring_modes.csv), ring_section_<absorber>.png and attenuation_temperature.png.
    """
    from dvatool.cli.verdicts import check_criteria
    from dvatool.criteria import figures_of
    from dvatool.io.files import OutputOptions
    from dvatool.ring.outputs import outputs
    from dvatool.ring.report import RingReport
    from dvatool.ring.run import run_rings

    config = load_or_exit(file, strict=strict)
    library = _library(config, list(materials or []), str(file))
    result = guarded(lambda: run_rings(config, library, str(file)), str(file))
    for w in result.warnings:
        warn(f"{file}: {w}")
    if out is not None:
        write_files(out, outputs(result, OutputOptions(plot_format=plot_format.value)))
    output(RingReport(result), format, config=config)
    check_criteria(config, figures_of("ring", result), str(file))
