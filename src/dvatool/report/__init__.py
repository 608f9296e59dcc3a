"""``dvatool report``: one self-contained HTML design report per config, an index per batch.

:mod:`~dvatool.report.analyses` runs each feature once (its own ``run``), the registry of
:mod:`~dvatool.report.sections` turns the features' result records into tables and inline SVG
figures (their own ``tables()`` and plots), :mod:`~dvatool.report.build` renders the page with
Jinja2 (autoescaping), :mod:`~dvatool.report.index` the index of a batch and
:mod:`~dvatool.report.pdf` prints it with a headless Chromium.
"""

from dvatool.report.analyses import Analyses
from dvatool.report.build import Report, build_report, report_html
from dvatool.report.sections import SECTIONS, Section, register_section

__all__ = [
    "SECTIONS",
    "Analyses",
    "Report",
    "Section",
    "build_report",
    "register_section",
    "report_html",
]
