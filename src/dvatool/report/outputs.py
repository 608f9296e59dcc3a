"""The file of a report: ``report.html`` (``dvatool report --out`` and ``dvatool batch
--report`` write these bytes)."""

from __future__ import annotations

from dvatool.report.build import Report, report_html

REPORT_FILE = "report.html"


def outputs(report: Report) -> dict[str, bytes]:
    """``report.html``: the whole report in one file (UTF-8)."""
    return {REPORT_FILE: report_html(report).encode("utf-8")}
