"""The ``dvatool`` command line: one thin module per command (no physics here).

Each command: load the config -> the feature's ``run`` -> with ``--out`` the feature's
``outputs`` (the files ``dvatool batch`` writes too) -> the report on stdout -> criteria.
"""

from __future__ import annotations

import typer

from dvatool import __version__
from dvatool.cli import batch as _batch
from dvatool.cli import corrugation as _corrugation
from dvatool.cli import design as _design
from dvatool.cli import identify as _identify
from dvatool.cli import materials as _materials
from dvatool.cli import modes as _modes
from dvatool.cli import place as _place
from dvatool.cli import report as _report
from dvatool.cli import ring as _ring
from dvatool.cli import scale as _scale
from dvatool.cli import schema as _schema
from dvatool.cli import sensitivity as _sensitivity
from dvatool.cli import simulate as _simulate
from dvatool.cli.common import use_file_backend

app = typer.Typer(
    name="dvatool",
    help="Torsional vibration absorbers for railway wheelsets against rutting corrugation.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"dvatool {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version."
    ),
) -> None:
    """Torsional vibration absorbers for railway wheelsets against rutting corrugation."""
    use_file_backend()


app.command()(_design.design)
app.command()(_modes.modes)
app.command()(_ring.ring)
app.command()(_materials.materials)
app.command()(_simulate.simulate)
app.command()(_sensitivity.sensitivity)
app.command()(_scale.scale)
app.command()(_corrugation.corrugation)
app.command()(_batch.batch)
app.command()(_place.place)
app.command()(_schema.schema)
app.command()(_identify.identify)
app.command()(_report.report)


def main() -> None:
    app()
