"""Criteria verdicts on stderr and the exit code they imply (shared by every command)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import typer

from dvatool.cli.common import EXIT_CRITERIA, _escape, info, stderr_console, warn

if TYPE_CHECKING:
    from dvatool.config import Config


def check_criteria(config: Config, figures: Mapping[str, float], file: str) -> None:
    """Print one line per criterion of ``config`` and exit 1 if any failed.

    Call it after the result is on stdout (and files are written): a failed criterion is a
    verdict on a valid result, not bad input. Criteria whose figure the command did not compute
    are reported as not evaluated and do not change the exit code.
    """
    from dvatool.criteria import evaluate_criteria, overall
    from dvatool.registry import ANALYSES

    absent = {
        a.name: a.why_absent(config)
        for a in ANALYSES.values()
        if not a.applies(config) and a.why_absent(config)
    }
    verdicts = evaluate_criteria(config.criteria, figures, absent)
    for v in verdicts:
        if v.status == "pass":
            info(f"criterion passed: {file}: {v.message()}")
        elif v.status == "fail":
            stderr_console().print(
                f"[red]criterion failed:[/] {_escape(f'{file}: {v.message()}')}",
                markup=True,
                highlight=False,
            )
        else:
            warn(f"{file}: criterion {v.message()}")
    if overall(verdicts) == "fail":
        raise typer.Exit(EXIT_CRITERIA)
