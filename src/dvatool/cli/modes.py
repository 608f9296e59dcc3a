"""``dvatool modes``: the torsion modes of a config's wheelset."""

from __future__ import annotations

from typing import Annotated

import typer

from dvatool.cli.common import (
    ConfigPath,
    FormatOption,
    OutOption,
    StrictOption,
    guarded,
    load_or_exit,
    output,
    write_files,
)
from dvatool.io.render import OutputFormat


def modes(
    file: ConfigPath,
    format: FormatOption = OutputFormat.table,
    count: Annotated[
        int, typer.Option("--count", "-n", help="How many modes, from the rigid one (0: all).")
    ] = 6,
    out: OutOption = None,
    strict: StrictOption = False,
) -> None:
    """Print the torsion modes of FILE: frequency, damping, modal inertia, shape and effective
    inertia at each station."""
    from dvatool.design.outputs import modes_outputs
    from dvatool.design.report import ModesReport
    from dvatool.design.run import build_model
    from dvatool.io.files import OutputOptions

    config = load_or_exit(file, strict=strict)
    model = guarded(lambda: build_model(config), str(file))
    if out is not None:
        write_files(out, modes_outputs(model, OutputOptions(), count=count))
    output(ModesReport(model, count=max(count, 0)), format, config=config)
