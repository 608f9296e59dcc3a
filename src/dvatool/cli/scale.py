"""``dvatool scale``: full scale to roller-rig scale and back (seed §5.1 similitude laws)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import fail_input, info, output
from dvatool.io.files import atomic_write_text
from dvatool.io.problems import ConfigError, Problem, show_value
from dvatool.io.render import OutputFormat, to_json
from dvatool.io.toml import read_toml, toml_text

KINDS = {".toml": "input", ".json": "results", ".csv": "receptance"}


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


def _read_text(path: Path) -> str:
    name = str(path)
    if path.is_dir():
        raise ConfigError(name, [Problem("", "is a folder, not a file")])
    try:
        return path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise ConfigError(name, [Problem("", "no such file")]) from None
    except OSError as exc:
        raise ConfigError(name, [Problem("", f"cannot be read ({exc.strerror})")]) from None
    except UnicodeDecodeError as exc:
        raise ConfigError(
            name, [Problem("", f"is not UTF-8 text (bad byte at offset {exc.start})")]
        ) from None


def scaled_text(file: Path, factor: float) -> tuple[str, str]:
    """The scaled file's text and what was scaled (for the message). Raises ConfigError."""
    from dvatool.scaling.rules import (
        TABLE,
        numeric_leaves,
        provenance_text,
        scale_config_document,
        scale_csv_text,
        scale_result_document,
    )

    kind = KINDS.get(file.suffix.lower())
    name = str(file)
    if kind == "input":
        scaled = scale_config_document(read_toml(file), factor, file=name)
        header = [
            "S" + provenance_text(name, factor)[1:] + ".",
            "Lengths x e, masses x e^3, polar inertias x e^5, torsional stiffness x e^3, torsional",
            "damping x e^4, frequencies x 1/e; speeds, ratios, moduli and densities unchanged",
            "(physics.md §5, seed §5.1; dvatool scale --explain). Comments of the source are not",
            "carried over.",
        ]
        text = toml_text(scaled, header)
        table = TABLE.scope("toml")
    elif kind == "results":
        try:
            data = json.loads(_read_text(file))
        except json.JSONDecodeError as exc:
            where = f"line {exc.lineno}, column {exc.colno}"
            raise ConfigError(name, [Problem(where, f"invalid JSON: {exc.msg}")]) from None
        scaled = scale_result_document(data, factor, file=name)
        text = to_json(scaled)
        table = TABLE.scope("json")
    elif kind == "receptance":
        text = scale_csv_text(_read_text(file), factor, file=name)
        return text, f"{text.count(chr(10)) - 2} rows"
    else:
        raise ConfigError(
            name,
            [
                Problem(
                    "",
                    f"unknown file type {show_value(file.suffix or '(none)')}: expected .toml "
                    "(input), .json (design or modes results) or .csv (receptance)",
                )
            ],
        )
    count = sum(
        1
        for loc, _ in numeric_leaves(scaled)
        if (rule := table.lookup(loc)) is not None and rule.dimension.exponent != 0
    )
    return text, f"{count} values scaled"


def scale(
    file: Annotated[
        Path | None,
        typer.Argument(
            help="Input TOML, design/modes results JSON or receptance CSV.", show_default=False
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
        from dvatool.scaling.rules import ScalingReport

        if file is not None:
            fail_input(["--explain prints the whole table and takes no FILE"])
        output(ScalingReport(factor=e), format)
        return
    if file is None:
        fail_input(["missing FILE to scale (or --explain for the table)"])
    if e is None:
        fail_input(["--factor: missing: give the length factor e, e.g. --factor 0.25"])
    if out is not None:
        if out.is_dir():
            fail_input([f"{out}: is a folder; --out names the scaled file"])
        if out.exists() and not force:
            fail_input([f"{out}: exists; use --force to overwrite it"])
    try:
        text, what = scaled_text(file, e)
    except ConfigError as exc:
        fail_input(exc.lines())
    if out is None:
        typer.echo(text, nl=False)
        return
    atomic_write_text(out, text)
    info(f"wrote {out} ({file} scaled by e = {e:g}: {what})")
