"""``dvatool diagnose``: which mechanism fixes a measured corrugation wavelength."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import (
    ConfigPath,
    FormatOption,
    OutOption,
    StrictOption,
    evaluation_or_exit,
    fail_input,
    output,
    run_or_exit,
    write_files,
)
from dvatool.io.render import OutputFormat


def parse_list(text: str, option: str, unit: str, *, zero: bool = False) -> list[float]:
    """``a,b,c`` of positive finite numbers (``zero``: or 0); ValueError with one line."""
    what = "speeds >= 0" if zero else "positive numbers"
    values = []
    for part in text.split(","):
        try:
            v = float(part)
        except ValueError:
            raise ValueError(
                f"{option}: expected {what} in {unit} separated by commas (got {text!r})"
            ) from None
        if not (0.0 <= v if zero else 0.0 < v) or not v < float("inf"):
            raise ValueError(f"{option}: expected {what} in {unit} (got {part!r})")
        values.append(v)
    return values


def pair_up(wavelengths: list[float], speeds: list[float]) -> list[tuple[float, float]]:
    """One speed for every wavelength, one wavelength for every speed, or one each, pairwise."""
    if len(speeds) == 1:
        return [(wl, speeds[0]) for wl in wavelengths]
    if len(wavelengths) == 1:
        return [(wavelengths[0], v) for v in speeds]
    if len(speeds) == len(wavelengths):
        return list(zip(wavelengths, speeds, strict=True))
    raise ValueError(
        f"--speed: give one speed, one per wavelength ({len(wavelengths)}), or one wavelength "
        f"(got {len(speeds)} speeds)"
    )


def diagnose(
    file: ConfigPath,
    wavelength: Annotated[
        str | None,
        typer.Option(
            "--wavelength",
            "-l",
            help="Measured corrugation wavelength(s) [m], L[,L...].",
            show_default=False,
        ),
    ] = None,
    speed: Annotated[
        str | None,
        typer.Option(
            "--speed",
            "-v",
            help="Train speed(s) [m/s], V[,V...] [default: operation.speed of FILE].",
            show_default=False,
        ),
    ] = None,
    roughness: Annotated[
        Path | None,
        typer.Option(
            "--roughness",
            "-r",
            help="A measured rail roughness, CSV: a record (distance_m, roughness_m [m]) or a "
            "band spectrum (wavelength_m, level_db [dB re 1 um]); its peaks are diagnosed.",
            show_default=False,
        ),
    ] = None,
    prominence: Annotated[
        float,
        typer.Option(
            "--prominence",
            help="Least excess of a roughness peak over its background [dB].",
            min=0.0,
        ),
    ] = 6.0,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    strict: StrictOption = False,
) -> None:
    """Which mechanism fixes a corrugation of the given wavelength at the given speed: the
    frequency V / L and the candidates (torsion modes, bending modes, P2, pinned-pinned), best
    first, each with its growth rate and the configured absorbers' effect, and whether a
    torsional absorber addresses it.

    Ranked by the growth model (seed Eq. 16) when FILE has [operation], [vehicle], [track] and
    [wear], by nearness otherwise (docs/diagnose.md). --roughness FILE finds the wavelengths
    that stand out of a measured roughness and diagnoses each. --out DIR writes diagnose.json,
    one CSV per table and, with --roughness, the roughness spectrum and its plot.
    """
    problems = []
    wavelengths: list[float] = []
    speeds: list[float] = []
    if wavelength is None and roughness is None:
        problems.append("give --wavelength L[,L...] [m] or --roughness FILE (or both)")
    if wavelength is not None:
        try:
            wavelengths = parse_list(wavelength, "--wavelength", "m")
        except ValueError as exc:
            problems.append(str(exc))
    if speed is not None:
        try:
            speeds = parse_list(speed, "--speed", "m/s")
        except ValueError as exc:
            problems.append(str(exc))
    if problems:
        fail_input(problems)
    ev = evaluation_or_exit(file, strict=strict)
    if speed is None:
        if ev.config.operation is None:
            fail_input([f"{file}: no [operation] speed: give --speed V [m/s]"])
        speeds = [ev.config.operation.speed]
    if roughness is not None and len(speeds) != 1:
        fail_input(
            [
                f"--speed: a roughness record is diagnosed at one speed, the line's (got "
                f"{len(speeds)} speeds)"
            ]
        )
    pairs: list[tuple[float, float]] = []
    if wavelengths:
        try:
            pairs = pair_up(wavelengths, speeds)
        except ValueError as exc:
            fail_input([str(exc)])
    options: dict = {"wavelengths": [p[0] for p in pairs], "speeds": [p[1] for p in pairs]}
    if roughness is not None:
        options |= {
            "roughness": str(roughness),
            "roughness_speed": speeds[0],
            "prominence_db": prominence,
        }
    run_or_exit(ev, "diagnose", strict=strict, **options)
    if out is not None:
        from dvatool.io.files import OutputOptions

        write_files(out, ev.outputs("diagnose", OutputOptions(), **options))
    output(ev.report("diagnose", **options), format, config=ev.config)
