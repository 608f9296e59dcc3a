"""``dvatool simulate``: time-domain roll-slip simulation of the roller-rig experiment."""

from __future__ import annotations

import sys
import time
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import (
    FormatOption,
    StrictOption,
    guarded,
    info,
    load_or_exit,
    output,
    stderr_console,
    warn,
    write_files,
)
from dvatool.io.render import OutputFormat


class AbsorberCases(StrEnum):
    both = "both"
    on = "on"
    off = "off"


class HistoryFormat(StrEnum):
    npz = "npz"
    csv = "csv"
    none = "none"


def simulate(
    file: Annotated[Path, typer.Argument(help="Input TOML file with a [rig] table.")],
    absorbers: Annotated[
        AbsorberCases,
        typer.Option("--absorbers", "-a", help="Run without (off), with (on) or both."),
    ] = AbsorberCases.both,
    format: FormatOption = OutputFormat.table,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Folder for histories, plots, results.")
    ] = None,
    history: Annotated[
        HistoryFormat,
        typer.Option("--history", help="Time-history files written with --out."),
    ] = HistoryFormat.npz,
    progress: Annotated[
        bool | None,
        typer.Option(
            "--progress/--no-progress", help="Progress bar on stderr (default: if a tty)."
        ),
    ] = None,
    strict: StrictOption = False,
) -> None:
    """Simulate the roller rig of FILE (seed §5.2-5.4) without and with the absorbers.

    Prints the peak of the wheel's rotational-velocity spectrum without/with absorbers and their
    ratio, the creepage-creep force limit-cycle areas at the first torsion frequency and the
    frequency at which the creepage peaks. --out DIR writes simulate.json, CSV tables, the time
    histories (npz or csv, docs/simulate.md) and the Figure 15 analogues (PNG).
    """
    from dvatool.simulate.kernel import KERNEL
    from dvatool.simulate.report import SimulateReport
    from dvatool.simulate.run import rig_setup, run_cases

    config = load_or_exit(file, strict=strict)
    setup = guarded(lambda: rig_setup(config, str(file)), str(file))
    for w in setup.warnings:
        warn(f"{file}: {w}")
    if absorbers is not AbsorberCases.off and not setup.absorbers:
        if absorbers is AbsorberCases.on:
            from dvatool.cli.common import fail_input

            fail_input([f"{file}: absorbers: --absorbers on needs at least one [[absorbers]]"])
        warn(f"{file}: no [[absorbers]]: running without absorber only")
        absorbers = AbsorberCases.off
    if KERNEL == "python":
        warn(
            "the C kernel is not built and numba is not importable: using the slow "
            "pure-Python loop (pip install numba, or reinstall dvatool with a C compiler)"
        )
    show = sys.stderr.isatty() if progress is None else progress
    start = time.perf_counter()
    if show:
        from rich.progress import Progress

        with Progress(console=stderr_console(), transient=True) as bar:
            tasks: dict[str, int] = {}

            def tick(label: str, fraction: float) -> None:
                if label not in tasks:
                    tasks[label] = bar.add_task(label, total=1.0)
                bar.update(tasks[label], completed=fraction)

            cases = guarded(lambda: run_cases(setup, absorbers.value, progress=tick), str(file))
    else:
        cases = guarded(lambda: run_cases(setup, absorbers.value), str(file))
    report = SimulateReport(config.name or "", setup, cases, time.perf_counter() - start)
    for c in cases:
        if c.history.out_of_table:
            warn(f"{c.label}: creepage left the creep table's range; results near its edge")
    if out is not None:
        from dvatool.io.files import OutputOptions
        from dvatool.simulate.outputs import outputs

        write_files(out, outputs(report, OutputOptions(), history=history.value))
    info(f"simulated {sum(c.history.steps for c in cases)} steps in {report.wall_time:.2f} s")
    output(report, format, config=config)
