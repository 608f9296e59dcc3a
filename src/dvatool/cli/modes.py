"""``dvatool modes``: the torsion modes of a config's wheelset."""

from __future__ import annotations

import sys
from enum import StrEnum
from typing import Annotated

import typer

from dvatool.cli.common import (
    ConfigPath,
    OutOption,
    PlotFormat,
    PlotFormatOption,
    StrictOption,
    evaluation_or_exit,
    fail_input,
    guarded,
    output,
    warn,
    write_files,
)
from dvatool.io.render import OutputFormat

TABLE_COUNT = 6  # modes in a table or CSV on stdout without --count


class ModesFormat(StrEnum):
    table = "table"
    json = "json"
    csv = "csv"
    toml = "toml"


def modes(
    file: ConfigPath,
    format: Annotated[
        ModesFormat,
        typer.Option(
            "--format",
            "-f",
            help="Output on stdout; toml: a [wheelset] of [[wheelset.modes]] that dvatool "
            "design reads as it is.",
            case_sensitive=False,
        ),
    ] = ModesFormat.table,
    count: Annotated[
        int | None,
        typer.Option(
            "--count",
            "-n",
            help=f"How many modes, from the rigid one (0: all) [default: {TABLE_COUNT} in a "
            "table or CSV, all in JSON, TOML and --out files].",
            show_default=False,
        ),
    ] = None,
    max_frequency: Annotated[
        float | None,
        typer.Option("--max-frequency", help="Only the modes up to this frequency [Hz]."),
    ] = None,
    bending: Annotated[
        bool,
        typer.Option(
            "--bending",
            help="Add the free-free bending modes (Timoshenko FE, vertical and lateral planes; "
            "stations need mass and diametral_inertia, shafts youngs_modulus; docs/bending.md).",
        ),
    ] = False,
    speed: Annotated[
        str | None,
        typer.Option(
            "--speed",
            "-v",
            help="With --bending: the bending modes of the wheelset spinning at these train "
            "speeds [m/s], V[,V...]: forward and backward whirl (gyroscopic; docs/bending.md).",
            show_default=False,
        ),
    ] = None,
    out: OutOption = None,
    plot_format: PlotFormatOption = PlotFormat.png,
    strict: StrictOption = False,
) -> None:
    """Print the torsion modes of FILE: frequency, damping, modal inertia, shape and effective
    inertia at each station.

    --out DIR writes modes.json, modes.csv, shapes.csv and mode_shapes.png (amplitude per
    station for each mode, stations in axle order); with --bending also bending_modes.csv,
    bending_shapes.csv and bending_shapes.png; with --speed also whirl.csv and campbell.png.
    """
    from dvatool.io.files import OutputOptions

    if count is not None and count < 0:
        fail_input([f"--count: expected a number of modes >= 0 (0: all) (got {count})"])
    if max_frequency is not None and not max_frequency > 0:
        fail_input([f"--max-frequency: expected a frequency > 0 Hz (got {max_frequency:g})"])
    speeds: list[float] = []
    if speed is not None:
        problems = [] if bending else ["--speed: needs --bending (the whirl of the bending modes)"]
        try:
            from dvatool.cli.diagnose import parse_list

            speeds = parse_list(speed, "--speed", "m/s", zero=True)
        except ValueError as exc:
            problems.append(str(exc))
        if problems:
            fail_input(problems)
        for v in speeds:
            if v > MAX_PLAUSIBLE_SPEED:
                warn(
                    f"--speed: {v:g} m/s is {3.6 * v:.0f} km/h, faster than any train: is it "
                    f"in km/h ({v / 3.6:.3g} m/s)?"
                )
    ev = evaluation_or_exit(file, strict=strict)
    model = guarded(lambda: ev.model, str(file))
    if bending:
        if format is ModesFormat.toml:
            fail_input(
                ["--bending: --format toml writes torsion modes only; use table, json or csv"]
            )
        _bending(ev, file, format, count, max_frequency, out, plot_format, speeds)
        return
    if out is not None:
        options = OutputOptions(plot_format=plot_format.value)
        every = {"count": max(count or 0, 0), "max_frequency_hz": max_frequency}
        write_files(out, ev.outputs("modes", options, **every))
    shown = TABLE_COUNT if format in (ModesFormat.table, ModesFormat.csv) else 0
    report = ev.result(
        "modes", count=max(shown if count is None else count, 0), max_frequency_hz=max_frequency
    )
    config = ev.config
    if format is ModesFormat.toml:
        text = report.to_toml(
            response_station=config.wheelset.response_station, source=f"{file} ({model.source})"
        )
        sys.stdout.write(text)
        return
    output(report, OutputFormat(format.value), config=config)


MAX_PLAUSIBLE_SPEED = 100.0  # m/s (360 km/h): a faster --speed is warned about
WHIRL_MODES = 4  # bending modes whirled without --count


def _bending(ev, file, format, count, max_frequency, out, plot_format, speeds=()) -> None:
    """``--bending``: torsion and bending modes in one report (table, JSON, CSV, --out)."""
    import numpy as np

    from dvatool.io.files import OutputOptions, figure_bytes
    from dvatool.io.render import report_files
    from dvatool.model.bending import bending_modes, checked_shaft_line_of
    from dvatool.model.bending_report import BendingModesReport
    from dvatool.model.report import ModesReport

    config = ev.config
    model = guarded(lambda: ev.model, str(file))
    stations, shafts = guarded(lambda: checked_shaft_line_of(config.wheelset, str(file)), str(file))
    shown = TABLE_COUNT if format in (ModesFormat.table, ModesFormat.csv) else 0
    n = max(shown if count is None else count, 0)
    modes = guarded(
        lambda: bending_modes(stations, shafts, count=n or None, max_frequency_hz=max_frequency),
        str(file),
    )
    whirl = None
    if speeds:
        from dvatool.model.gyroscopic import polar_inertias, whirl_modes

        bent = WHIRL_MODES if not count else count
        whirl = guarded(
            lambda: whirl_modes(
                stations,
                shafts,
                polar=polar_inertias(config.wheelset),
                speeds=speeds,
                rolling_radius=config.wheelset.rolling_radius,
                count=max(bent, 1),
            ),
            str(file),
        )
    report = BendingModesReport(
        ModesReport(model, count=n, max_frequency_hz=max_frequency), modes, whirl
    )
    if out is not None:
        from dvatool.model.bending_plots import plot_bending_shapes

        all_modes = bending_modes(
            stations, shafts, count=max(count or 0, 0) or None, max_frequency_hz=max_frequency
        )
        full = BendingModesReport(
            ModesReport(model, count=max(count or 0, 0), max_frequency_hz=max_frequency),
            all_modes,
            whirl,
        )
        files = report_files(full, "modes")
        options = OutputOptions(plot_format=plot_format.value)
        if options.plots:
            figure = plot_bending_shapes(all_modes, title=config.name or "")
            files[f"bending_shapes.{options.plot_format}"] = figure_bytes(
                figure, options.plot_format
            )
            if whirl is not None:
                from dvatool.model.bending_plots import plot_campbell
                from dvatool.model.gyroscopic import polar_inertias, whirl_modes

                grid = whirl_modes(
                    stations,
                    shafts,
                    polar=polar_inertias(config.wheelset),
                    speeds=np.linspace(0.0, 1.25 * max(max(speeds), 1.0), 61),
                    rolling_radius=config.wheelset.rolling_radius,
                    count=whirl.n_modes,
                )
                figure = plot_campbell(grid, marked=speeds, title=config.name or "")
                files[f"campbell.{options.plot_format}"] = figure_bytes(figure, options.plot_format)
        write_files(out, files)
    output(report, OutputFormat(format.value), config=config)
