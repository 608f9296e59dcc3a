"""``dvatool scale``: full scale to roller-rig scale and back (seed §5.1 similitude laws)."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import fail_input, info, output, warn
from dvatool.io.render import OutputFormat


def parse_factor(text: str) -> float:
    """``"0.25"``, ``"4"`` or ``"1/4"`` -> a finite length factor > 0; else a one-line error."""
    value: float | None
    try:
        if "/" in text:
            num, _, den = text.partition("/")
            value = float(num) / float(den)
        else:
            value = float(text)
    except (ValueError, ZeroDivisionError):
        value = None
    if value is None or not math.isfinite(value) or value <= 0.0:
        shown = text if text.strip() else '""'
        fail_input([f"--factor: expected a length factor > 0 such as 0.25, 4 or 1/4 (got {shown})"])
    return value


def scale(
    file: Annotated[
        Path | None,
        typer.Argument(
            help="Input TOML, design/modes results JSON, receptance or roughness CSV.",
            show_default=False,
        ),
    ] = None,
    factor: Annotated[
        str | None,
        typer.Option(
            "--factor",
            "-e",
            help="Length factor e: 0.25 (or 1/4) from full scale to a quarter-scale rig, 4 back.",
            metavar="E",
            show_default=False,
        ),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Output file (default: stdout).")
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite --out if it exists.")] = False,
    explain: Annotated[
        bool, typer.Option("--explain", help="Print the scaling table (key, dimension, power).")
    ] = False,
    format: Annotated[
        OutputFormat,
        typer.Option("--format", "-f", help="Format of --explain.", case_sensitive=False),
    ] = OutputFormat.table,
) -> None:
    """Scale FILE by the similitude laws of seed §5.1 (same materials and speed, lengths x e).

    Every numeric key is multiplied by e^n, n from its dimension (lengths e, inertias e^5,
    torsional stiffness e^3, torsional damping e^4, frequencies 1/e, linear receptances 1/e);
    ratios, mode shapes, moduli and densities are unchanged. The scaled file goes to stdout or
    to --out (never overwritten without --force).
    """
    e = parse_factor(factor) if factor is not None else None
    if explain:
        from dvatool.scaling.report import ScalingReport

        if file is not None:
            fail_input(["--explain prints the whole table and takes no FILE"])
        output(ScalingReport(factor=e), format)
        return
    if file is None:
        fail_input(["missing FILE to scale (or --explain for the table)"])
    if format is not OutputFormat.table:
        fail_input(
            [
                f"--format {format.value}: --format is for --explain; a scaled file keeps its "
                "own format (TOML, JSON or CSV, as FILE)"
            ]
        )
    if e is None:
        fail_input(["--factor: missing: give the length factor e, e.g. --factor 0.25"])
    if out is not None:
        if os.path.isdir(out):  # os.path: False for a name too long (Path.is_dir raises)
            fail_input([f"{out}: is a folder; --out names the scaled file"])
        if os.path.exists(out) and not force:
            fail_input([f"{out}: exists; use --force to overwrite it"])
    from dvatool.io.files import atomic_write_text, shortened
    from dvatool.io.problems import ConfigError
    from dvatool.scaling.scale import scaled_text

    slips: list[str] = []
    try:
        text, what = scaled_text(file, e, warnings=slips)
    except ConfigError as exc:
        fail_input(exc.lines())
    for line in slips:  # the file scales; a value in another unit would scale wrong
        warn(line)
    if out is None:
        typer.echo(text, nl=False)
        return
    try:
        atomic_write_text(out, text, where=f"--out {shortened(str(out))}")
    except ConfigError as exc:
        fail_input(exc.lines())
    info(f"wrote {out} ({file} scaled by e = {e:g}: {what})")
