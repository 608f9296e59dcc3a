"""Shared CLI plumbing: consoles, exit codes, options, error reporting, writing ``--out``."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer
from rich.console import Console

from dvatool.io.render import OutputFormat

if TYPE_CHECKING:
    from dvatool.config import Config

# Only the standard library, typer, rich and dvatool.io.render at import time: ``dvatool
# --help`` and ``--version`` load neither pydantic nor numpy nor the config models; each
# command imports what it needs when it runs.

EXIT_CRITERIA = 1
EXIT_INPUT = 2

stderr = Console(stderr=True, highlight=False, soft_wrap=True)


class PlotFormat(StrEnum):
    png = "png"
    svg = "svg"
    pdf = "pdf"


ConfigPath = Annotated[Path, typer.Argument(help="Input TOML file.", show_default=False)]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", "-f", help="Output on stdout.", case_sensitive=False)
]
OutOption = Annotated[
    Path | None, typer.Option("--out", "-o", help="Folder for result files and plots.")
]


def use_file_backend() -> None:
    """Draw figures with matplotlib's Agg backend: the command line only writes them to files.

    The only place that chooses a backend (the library never does). ``MPLBACKEND`` is read
    when matplotlib is first imported, here and in ``dvatool batch``'s worker processes, which
    inherit it; a matplotlib imported already is switched now.
    """
    os.environ["MPLBACKEND"] = "Agg"
    if "matplotlib" in sys.modules:
        import matplotlib

        matplotlib.use("Agg")


def stdout_console() -> Console:
    return Console(highlight=False, soft_wrap=False, width=max(Console().width, 160))


def warn(message: str) -> None:
    stderr.print(f"[yellow]warning:[/] {_escape(message)}", markup=True, highlight=False)


def info(message: str) -> None:
    stderr.print(message, markup=False, highlight=False)


def fail_input(lines: list[str]) -> NoReturn:
    for line in lines:
        stderr.print(f"[red]error:[/] {_escape(line)}", markup=True, highlight=False)
    raise typer.Exit(EXIT_INPUT)


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)


def load_or_exit(path: Path) -> Config:
    from dvatool.config import load_config
    from dvatool.io.problems import ConfigError

    try:
        return load_config(path)
    except ConfigError as exc:
        fail_input(exc.lines())


def guarded(func: Callable[[], Any], file: str) -> Any:
    """Run a computation; bad input becomes exit 2 with one line per problem.

    Overflow, division by zero and invalid operations raise (``numpy.errstate``) instead of
    leaving NaN or inf in the output; they are reported as a numerical problem of the file.
    """
    import numpy as np

    from dvatool.io.problems import ConfigError

    try:
        with np.errstate(over="raise", divide="raise", invalid="raise"):
            return func()
    except ConfigError as exc:
        fail_input(exc.lines())
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        from dvatool.design.run import numerical_problem

        fail_input([f"{file}: {numerical_problem(exc)}"])


def output(result: Any, fmt: OutputFormat) -> None:
    from dvatool.io.render import emit

    emit(result, fmt, stdout_console(), sys.stdout.write)


def write_files(out: Path, files: dict[str, bytes]) -> list[Path]:
    """``--out DIR``: write a feature's ``outputs`` (each file atomically) and say so."""
    from dvatool.io.files import write_outputs

    written = write_outputs(out, files)
    info("wrote " + ", ".join(str(p) for p in written))
    return written
