"""The ``dvatool`` command line: one thin module per command (no physics here).

Each command: load the config -> the feature's ``run`` -> with ``--out`` the feature's
``outputs`` (the files ``dvatool batch`` writes too) -> the report on stdout -> criteria.

Start-up: :func:`main` registers only the command it was asked to run (its module, its
parameters): typer turns every parameter of every registered command into a click parameter
and a pydantic ``TypeAdapter``, and thirteen commands cost more than the whole design. Every
other invocation (``--help``, ``--version``, no command, an unknown command, shell completion)
registers them all; ``dvatool.cli.app``, as the tests and notebooks import it, has them all.
"""

from __future__ import annotations

import importlib
import os
import sys
from typing import Any

import typer

from dvatool import __version__
from dvatool.cli.common import lasting, one_command_process, use_file_backend

# command name -> module of dvatool.cli defining a function of that name, in --help order
COMMANDS: dict[str, str] = {
    "design": "design",
    "modes": "modes",
    "ring": "ring",
    "materials": "materials",
    "simulate": "simulate",
    "sensitivity": "sensitivity",
    "scale": "scale",
    "corrugation": "corrugation",
    "diagnose": "diagnose",
    "batch": "batch",
    "place": "place",
    "schema": "schema",
    "identify": "identify",
    "report": "report",
    "durability": "durability",
}

HELP = "Torsional vibration absorbers for railway wheelsets against rutting corrugation."


def _version(value: bool) -> None:
    if value:
        typer.echo(f"dvatool {__version__}")
        raise typer.Exit(0)


def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version."
    ),
) -> None:
    """Torsional vibration absorbers for railway wheelsets against rutting corrugation."""
    use_file_backend()


def _listed(name: str) -> Any:
    """A stand-in for the command ``name`` in the root help's list: its name and docstring
    (all that list shows), none of its parameters (typer would resolve every parameter's type
    of all fifteen commands to print their one-line summaries)."""
    command = getattr(importlib.import_module(f"dvatool.cli.{COMMANDS[name]}"), name)

    def listed() -> None:  # pragma: no cover - only listed, never run
        raise AssertionError(f"{name} is only listed in the help")

    listed.__name__ = listed.__qualname__ = name
    listed.__doc__ = command.__doc__
    return listed


def make_app(names: list[str] | None = None, *, listing: bool = False) -> typer.Typer:
    """The ``dvatool`` application with the commands ``names`` (None: all of them).

    ``listing``: the commands only as the root help lists them (:func:`_listed`), for
    ``dvatool --help`` and a bare ``dvatool``: the same text, without building the commands.
    """
    app = typer.Typer(
        name="dvatool",
        help=HELP,
        no_args_is_help=True,
        add_completion=True,
        pretty_exceptions_enable=False,
        rich_markup_mode=None,
    )
    app.callback()(_root)
    for name in COMMANDS if names is None else names:
        if listing:
            app.command()(_listed(name))
            continue
        module = importlib.import_module(f"dvatool.cli.{COMMANDS[name]}")
        app.command()(getattr(module, name))
    return app


def requested_command(argv: list[str]) -> str | None:
    """The command an argument list runs, when it runs one (the first argument, a command
    name); None for ``--help``, ``--version``, nothing, an unknown word, and shell completion
    (its environment variable is set)."""
    if any(k.startswith("_DVATOOL_COMPLETE") for k in os.environ):
        return None
    if argv and argv[0] in COMMANDS:
        return argv[0]
    return None


def __getattr__(name: str) -> Any:
    if name == "app":  # the whole application, built on first use
        app = make_app()
        globals()["app"] = app
        return app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def main() -> None:
    # no pydantic plugin instruments dvatool's config models; looking for one (an entry-point
    # scan of every installed distribution) is a tenth of `dvatool design`'s start-up
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "1")
    argv = sys.argv[1:]
    command = requested_command(argv)
    if argv == ["--version"]:  # the root callback prints it and exits: no command needed
        names: list[str] | None = []
    else:
        names = None if command is None else [command]
    completing = any(k.startswith("_DVATOOL_COMPLETE") for k in os.environ)
    listing = argv in ([], ["--help"]) and not completing  # the root help: the list only
    one_command_process()
    with lasting():  # the command's module, its typer command and what typer parses it with
        if command is not None:  # a pydantic TypeAdapter per parameter (typer 0.29)
            from pydantic import BaseModel, TypeAdapter  # noqa: F401
        app = make_app(names, listing=listing)
    app(prog_name="dvatool")
