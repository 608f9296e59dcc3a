"""``dvatool corrugation``: growth rate of rutting corrugation and months between grindings."""

from __future__ import annotations

from typing import Annotated

import typer

from dvatool.cli.common import (
    ConfigPath,
    FormatOption,
    OutOption,
    PlotFormat,
    PlotFormatOption,
    StrictOption,
    evaluation_or_exit,
    fail_input,
    output,
    run_or_exit,
    write_files,
)
from dvatool.io.render import OutputFormat

DEFAULT_FREQUENCY = "10:300:2901"
DEFAULT_INERTIA_RATIO = "0:0.05:11"


def parse_grid(
    text: str, option: str, *, lo_min: float, strict_lo: bool
) -> tuple[float, float, int]:
    """``LO:HI:N`` -> (lo, hi, n); raises ValueError with a one-line message."""
    parts = text.split(":")
    expect = f"{option}: expected LO:HI:N with {'0 < ' if strict_lo else '0 <= '}LO < HI, N >= 2"
    if len(parts) != 3:
        raise ValueError(f"{expect} (got {text!r})")
    try:
        lo, hi = float(parts[0]), float(parts[1])
        n = int(parts[2])
    except ValueError:
        raise ValueError(f"{expect} (got {text!r})") from None
    bad_lo = lo <= lo_min if strict_lo else lo < lo_min
    if bad_lo or not hi > lo or n < 2 or not (lo == lo and hi == hi) or hi == float("inf"):
        raise ValueError(f"{expect} (got {text!r})")
    return lo, hi, n


def corrugation(
    file: ConfigPath,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    frequency: Annotated[
        str | None,
        typer.Option(
            "--frequency",
            help="Frequency grid LO:HI:N in Hz (N points, linear). Default: 10:300 Hz in 0.1 "
            "Hz steps, its top raised to 1.3 x the first two torsion modes and the absorbers' "
            "(a scaled rig's).",
            show_default=False,
        ),
    ] = None,
    inertia_ratio: Annotated[
        str,
        typer.Option(
            "--inertia-ratio",
            help="Inertia ratios LO:HI:N for the grinding-interval sweep (absorbers redesigned).",
        ),
    ] = DEFAULT_INERTIA_RATIO,
    speeds: Annotated[
        str | None,
        typer.Option(
            "--speeds",
            help="Speed envelope LO:HI:STEP in m/s (e.g. 5:25:0.5): growth over wavelength x "
            "speed and the months between grindings at each speed.",
        ),
    ] = None,
    plot_format: PlotFormatOption = PlotFormat.png,
    strict: StrictOption = False,
) -> None:
    """Corrugation growth rate Re G vs frequency and wavelength (seed Eq. 16) without and with
    the absorbers of FILE, and the months between grindings (seed §4.3-4.4).

    Needs [operation], [vehicle], [track] and [wear] ([contact] and [creep] have defaults).
    --out DIR writes corrugation.json, the tables as CSV, growth_spectrum.csv and the plots
    fig01_track_receptance, fig02_contact_force, fig10_growth, fig11_grinding (with --speeds
    also speed_map, the growth over speed x wavelength, and speed_months).
    """
    import numpy as np

    problems = []
    grids = {}
    for name, text, lo_min, positive_lo in (
        ("--frequency", frequency or DEFAULT_FREQUENCY, 0.0, True),
        ("--inertia-ratio", inertia_ratio, 0.0, False),
    ):
        try:
            grids[name] = parse_grid(text, name, lo_min=lo_min, strict_lo=positive_lo)
        except ValueError as exc:
            problems.append(str(exc))
    speed_grid = None
    if speeds is not None:
        from dvatool.corrugation.envelope import parse_speeds

        try:
            speed_grid = parse_speeds(speeds)
        except ValueError as exc:
            problems.append(str(exc))
    if problems:
        fail_input(problems)
    f = None if frequency is None else np.linspace(*grids["--frequency"])  # None: the model's
    ratios = np.linspace(*grids["--inertia-ratio"])

    from dvatool.io.files import OutputOptions

    ev = evaluation_or_exit(file, strict=strict)
    grids = {"frequency_hz": f, "inertia_ratios": ratios, "speeds": speed_grid}
    run_or_exit(ev, "corrugation", **grids)
    if out is not None:
        options = OutputOptions(plot_format=plot_format.value)
        write_files(out, ev.outputs("corrugation", options, **grids))
    output(ev.report("corrugation", **grids), format, config=ev.config)
