"""Shared CLI plumbing: consoles, exit codes, error reporting, output writing."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

import typer
from rich.console import Console

from dvatool.config import Config, load_config
from dvatool.io.files import atomic_write_text
from dvatool.io.problems import ConfigError
from dvatool.io.render import OutputFormat, emit, tables_to_csv, to_json

EXIT_OK = 0
EXIT_CRITERIA = 1
EXIT_INPUT = 2

stderr = Console(stderr=True, highlight=False, soft_wrap=True)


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

    try:
        with np.errstate(over="raise", divide="raise", invalid="raise"):
            return func()
    except ConfigError as exc:
        fail_input(exc.lines())
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        from dvatool.design.run import numerical_problem

        fail_input([f"{file}: {numerical_problem(exc)}"])


def output(result: Any, fmt: OutputFormat) -> None:
    emit(result, fmt, stdout_console(), sys.stdout.write)


def write_result_files(out: Path, result: Any, stem: str) -> list[Path]:
    """``stem``.json and one CSV per table of the result, each written atomically."""
    written = [out / f"{stem}.json"]
    atomic_write_text(written[0], to_json(result.payload()))
    for table in result.tables():
        path = out / f"{table.name or stem}.csv"
        atomic_write_text(path, tables_to_csv([table]))
        written.append(path)
    return written
