"""Shared CLI plumbing: consoles, exit codes, options, error reporting, writing ``--out``."""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from enum import StrEnum
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer

from dvatool.io.render import OutputFormat

if TYPE_CHECKING:
    from rich.console import Console

    from dvatool.config import Config
    from dvatool.evaluation import Evaluation

# Only the standard library, typer and dvatool.io.render at import time: ``dvatool --help``
# and ``--version`` load neither pydantic nor numpy nor the config models; each command
# imports what it needs when it runs. rich's console too is made when first written to
# (``dvatool design -f json`` without warnings never needs it).

EXIT_CRITERIA = 1
EXIT_INPUT = 2


@cache
def stderr_console() -> Console:
    """The console of messages (warnings, errors, progress): stderr, made on first use."""
    from rich.console import Console

    return Console(stderr=True, highlight=False, soft_wrap=True)


def __getattr__(name: str) -> Any:
    if name == "stderr":  # the name of the console before it was made on first use
        return stderr_console()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class PlotFormat(StrEnum):
    png = "png"
    svg = "svg"
    pdf = "pdf"


ConfigPath = Annotated[Path, typer.Argument(help="Input TOML file.", show_default=False)]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", "-f", help="Output on stdout.", case_sensitive=False)
]
PlotFormatOption = Annotated[
    PlotFormat, typer.Option("--plot-format", help="Format of the plots written with --out.")
]
OutOption = Annotated[
    Path | None, typer.Option("--out", "-o", help="Folder for result files and plots.")
]
StrictOption = Annotated[
    bool,
    typer.Option(
        "--strict", help="Implausible values (likely unit slips) are errors (exit 2), not warnings."
    ),
]


_PROCESS: list[bool] = []  # [True] once main() runs: this process is one dvatool command


def one_command_process() -> None:
    """Say that this process runs one command and exits (:func:`dvatool.cli.main`): its
    start-up objects may be frozen (:func:`lasting`)."""
    _PROCESS[:] = [True]


@contextmanager
def lasting() -> Iterator[None]:
    """A start-up step whose objects live as long as the command (modules, classes, the
    validated config): the garbage collector is paused while they are made and then never
    scans them again (``gc.freeze``), in a process that runs one command
    (:func:`one_command_process`; elsewhere, as under a test's ``CliRunner`` or in a notebook,
    nothing changes). Start-up makes ~10^5 such objects: the collections scanning them were a
    sixth to a fifth of ``dvatool design``'s CPU time (issue 29, paired runs)."""
    if not _PROCESS or not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        gc.enable()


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


PIPED_WIDTH = 200  # columns of tables written to a file or a pipe without COLUMNS


def stdout_console() -> Console:
    """The console of tables: as wide as the terminal; written to a file or a pipe, ``COLUMNS``
    if set, else :data:`PIPED_WIDTH` (a file has no width to follow: rows are not wrapped)."""
    from rich.console import Console

    piped = not sys.stdout.isatty() and "COLUMNS" not in os.environ
    return Console(highlight=False, soft_wrap=False, width=PIPED_WIDTH if piped else None)


def warn(message: str) -> None:
    stderr_console().print(f"[yellow]warning:[/] {_escape(message)}", markup=True, highlight=False)


def info(message: str) -> None:
    stderr_console().print(message, markup=False, highlight=False)


def fail_input(lines: list[str]) -> NoReturn:
    for line in lines:
        stderr_console().print(f"[red]error:[/] {_escape(line)}", markup=True, highlight=False)
    raise typer.Exit(EXIT_INPUT)


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)


_CHECKED: list[tuple[Config, list[str]]] = []  # the last configs checked, and their warnings


def implausible(config: Config) -> list[str]:
    """:func:`dvatool.plausibility.plausibility_warnings` of ``config``, checked once per
    command (loading, the evaluation and the JSON payload all ask; a config of 200 modes has
    2,000 numbers to look up)."""
    for checked, lines in _CHECKED:
        if checked is config:
            return list(lines)
    from dvatool.plausibility import plausibility_warnings

    lines = plausibility_warnings(config)
    _CHECKED[:] = [(config, lines), *_CHECKED[:3]]
    return list(lines)


def implausible_lines(config: Config, path: Path | str) -> list[str]:
    """The input's plausibility warnings (likely unit slips), one line each, naming the file."""
    return [f"{path}: {w}" for w in implausible(config)]


def load_or_exit(path: Path, *, strict: bool = False, need_model: bool = True) -> Config:
    """Read and validate ``path``; bad input exits 2. Implausible values (likely unit slips,
    :mod:`dvatool.plausibility`) are warnings on stderr, errors with ``strict``.
    ``need_model=False``: a config of ``[[measurements]]`` without modes is valid (identify)."""
    with lasting():  # the config models' modules, the validated config
        from dvatool.config import load_config
        from dvatool.io.problems import ConfigError

        try:
            config = load_config(path, need_model=need_model, warn=False)  # printed below
        except ConfigError as exc:
            fail_input(exc.lines())
        lines = implausible_lines(config, path)
    if strict and lines:
        fail_input([f"{line} (--strict)" for line in lines])
    for line in lines:
        warn(line)
    return config


def evaluation_or_exit(
    path: Path, *, strict: bool = False, seed: dict[str, Any] | None = None
) -> Evaluation:
    """The :class:`~dvatool.evaluation.Evaluation` of ``path`` (:func:`load_or_exit`):
    every analysis a command runs takes its design, rings and stations from it."""
    with lasting():
        from dvatool.evaluation import Evaluation  # and the registry of analyses

    config = load_or_exit(path, strict=strict)
    ev = Evaluation(config, path, seed=seed)
    ev.implausible = implausible_lines(config, path)
    return ev


def run_or_exit(ev: Evaluation, name: str, *, strict: bool = False, **options: Any) -> Any:
    """The result of the analysis ``name`` (:func:`guarded`: bad input exits 2), its
    warnings on stderr. An error after a plausibility warning (a likely unit slip) points
    back to it; ``strict``: a design that cannot be meant (``DesignResult.flags``) is an error.
    """
    from dvatool.io.problems import ConfigError
    from dvatool.registry import analysis

    try:
        result = guarded(lambda: ev.result(name, **options), ev.file, reraise=True)
    except ConfigError as exc:
        lines = exc.lines()
        slips = getattr(ev, "implausible", [])
        if slips:
            lines.append(
                f"{ev.file}: these errors may follow from the implausible value(s) warned above "
                f"(a unit slip?): {'; '.join(s.split(': ', 1)[-1] for s in slips)}"
            )
        fail_input(lines)
    flags = list(getattr(result, "flags", []) or [])
    if strict and flags:
        fail_input([f"{ev.file}: {f} (--strict)" for f in flags])
    for w in analysis(name).warnings(result):
        warn(f"{ev.file}: {w}")
    return result


def guarded(func: Callable[[], Any], file: str, *, reraise: bool = False) -> Any:
    """Run a computation; bad input becomes exit 2 with one line per problem.

    Overflow, division by zero and invalid operations raise (``numpy.errstate``) instead of
    leaving NaN or inf in the output; they are reported as a numerical problem of the file.
    ``reraise``: a ``ConfigError`` is raised on to the caller (who adds to its lines).
    """
    import numpy as np

    from dvatool.io.problems import ConfigError

    try:
        with np.errstate(over="raise", divide="raise", invalid="raise"):
            return func()
    except ConfigError as exc:
        if reraise:
            raise
        fail_input(exc.lines())
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        from dvatool.design.run import numerical_problem

        fail_input([f"{file}: {numerical_problem(exc)}"])


class _Warned:
    """A report whose JSON payload lists the input's plausibility warnings under ``warnings``
    (before the command's own warnings, if it has any)."""

    def __init__(self, report: Any, warnings: list[str]) -> None:
        self._report = report
        self._warnings = warnings

    def payload(self) -> dict[str, Any]:
        payload = dict(self._report.payload())
        payload["warnings"] = [*self._warnings, *payload.get("warnings", [])]
        return payload

    def tables(self) -> list[Any]:
        return self._report.tables()


def output(
    result: Any,
    fmt: OutputFormat,
    *,
    config: Config | None = None,
    warnings: list[str] | None = None,
) -> None:
    """The report on stdout; with ``config``, a JSON payload also lists its implausible values
    and the command's ``warnings`` (``warnings``, only when there are any)."""
    found: list[str] = []
    if config is not None:
        found = implausible(config)
    found += [w for w in warnings or [] if w not in found]
    if found:
        result = _Warned(result, found)
    from dvatool.io.render import emit

    console = stdout_console() if fmt is OutputFormat.table else None  # rich only for tables
    emit(result, fmt, console, sys.stdout.write)


def write_files(out: Path, files: dict[str, bytes]) -> list[Path]:
    """``--out DIR``: write a feature's ``outputs`` (each file atomically) and say so."""
    from dvatool.io.files import write_outputs
    from dvatool.io.problems import ConfigError

    try:
        written = write_outputs(out, files)
    except ConfigError as exc:  # a folder that cannot be made: nothing was written
        fail_input(exc.lines())
    info("wrote " + ", ".join(str(p) for p in written))
    return written
