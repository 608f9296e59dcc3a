"""``dvatool batch --report``'s ``index.html``: one row per config, failed and errored first.

Each row: the config, its name, its verdict, the key figures (the values ``[criteria]``
limits, as in ``summary.csv``), the reason when it failed or could not be run, and a link to
its ``report.html``. Built from the batch records only (no analysis is run here).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from markupsafe import Markup, escape

from dvatool.io.files import atomic_write_text
from dvatool.report.outputs import REPORT_FILE

if TYPE_CHECKING:
    from dvatool.batch.summary import BatchResult

INDEX_FILE = "index.html"
ORDER = {"error": 0, "fail": 1, "not_run": 2, "pass": 3}
VERDICTS = {"error": "error", "fail": "fail", "not_run": "not run", "pass": "pass"}


def figure_text(name: str, value: float | str | None) -> str:
    """A figure as printed in a report: dB to 0.01 dB, a yield to 4 decimals, else 4 digits."""
    from dvatool.criteria import figure_unit

    if value is None or isinstance(value, str):  # a str: why the figure has no value
        return "-"
    unit = figure_unit(name)
    if unit == "dB":
        return f"{value:.2f}"
    if name == "yield":
        return f"{value:.4f}"
    return f"{value:.4g}"


@dataclass(frozen=True)
class IndexRow:
    config: str
    file: str
    name: str
    status: str
    verdict: str
    figures: list[str]
    reasons: list[str]
    link: str  # relative URL of the report, "" when there is none


def index_rows(result: BatchResult) -> tuple[list[str], list[IndexRow]]:
    """The figure columns and one row per config, errors and failures first."""
    from dvatool.criteria import natural_order

    names = sorted({f for r in result.records for f in r["figures"]}, key=natural_order)
    rows: list[IndexRow] = []
    for r in result.records:
        reasons = list(r["errors"]) + [
            c["message"] for c in r["criteria"] if c["status"] in ("fail", "not_evaluated")
        ]
        report = f"{r['config']}/{REPORT_FILE}"
        rows.append(
            IndexRow(
                config=r["config"],
                file=r["file"],
                name=r["name"],
                status=r["status"],
                verdict=VERDICTS[r["status"]],
                figures=[figure_text(n, r["figures"].get(n)) for n in names],
                reasons=reasons,
                link=report if report in r["outputs"] else "",
            )
        )
    for j in result.not_run:
        rows.append(
            IndexRow(
                j.config_id,
                j.file,
                "",
                "not_run",
                "not run",
                ["-"] * len(names),
                ["not run: the batch was interrupted"],
                "",
            )
        )
    rows.sort(key=lambda row: (ORDER[row.status], row.config))
    return names, rows


def breakable(name: str) -> Markup:
    """A figure name for a column header, escaped, that may wrap after ``_`` and before
    ``[`` (``worst_case_attenuation_db[1]``) rather than inside a word."""
    parts = re.split(r"(?<=_)|(?=\[)", name)
    return Markup("<wbr>").join(escape(p) for p in parts if p)


def index_html(result: BatchResult, *, command: str = "") -> str:
    from dvatool.report.build import environment, versions

    names, rows = index_rows(result)
    counts: dict[str, Any] = result.counts
    return (
        environment()
        .get_template("index.html.j2")
        .render(
            figures=[breakable(n) for n in names],
            rows=rows,
            counts=counts,
            status="interrupted" if result.interrupted else result.status,
            provenance=[("command", command), *versions()] if command else versions(),
        )
    )


def write_index(result: BatchResult, out: Path, *, command: str = "") -> Path:
    """Write ``out/index.html`` atomically; its path."""
    path = Path(out) / INDEX_FILE
    atomic_write_text(path, index_html(result, command=command))
    return path
