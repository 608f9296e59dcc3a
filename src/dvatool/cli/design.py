"""``dvatool design``: design the absorbers of a config and report their attenuation."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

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
from dvatool.io.render import OutputFormat

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.measurements.data import Measurement


def design(
    file: ConfigPath,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    plot_format: PlotFormatOption = PlotFormat.png,
    strict: StrictOption = False,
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

    config = load_or_exit(file, strict=strict)
    result = guarded(lambda: run_design(config, str(file)), str(file))
    for w in result.warnings:
        warn(f"{file}: {w}")
    measured = measured_or_exit(config, file)
    if out is not None:  # the file writers (and matplotlib) only when files are asked for
        from dvatool.design.outputs import outputs
        from dvatool.io.files import OutputOptions

        options = OutputOptions(plot_format=plot_format.value)
        write_files(out, outputs(result, options, measurements=measured))
    report = DesignReport(result)
    if measured:
        from dvatool.measurements.attenuation import MeasuredDesignReport

        report = MeasuredDesignReport(report, measured)
    output(report, format, config=config)
    check_criteria(config, figures_of("design", result), str(file))


def measured_or_exit(config: Config, file: Path) -> list[Measurement]:
    """The config's ``[[measurements]]``, read (exit 2 with one line per bad file)."""
    if not config.measurements:
        return []
    from dvatool.measurements.data import load_measurements

    return guarded(lambda: load_measurements(config, file), str(file))
