"""``dvatool batch``'s output: the batch result, its summaries and each config's folder.

Outputs are deterministic: records sorted by config id, JSON with sorted keys, floats rounded
to 10 significant digits, no timestamps or durations. Every file is written atomically, and a
config's folder appears complete or not at all (staged in a hidden folder, then renamed).
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
import shutil
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from dvatool.batch.jobs import Job
from dvatool.io.files import atomic_write_text

Status = Literal["pass", "fail", "error"]
EXIT_CODES = {"pass": 0, "fail": 1, "error": 2}
EXIT_INTERRUPTED = 130
FLOAT_DIGITS = 10


def rounded(value: float | str) -> float | str:
    """``value`` to :data:`FLOAT_DIGITS` significant digits (the records' figures; a str, the
    reason why a figure has no value, unchanged)."""
    if isinstance(value, str):
        return value
    return float(f"{value:.{FLOAT_DIGITS}g}") if math.isfinite(value) else value


@dataclass
class BatchResult:
    """A batch: one record per config that ran (sorted by config id), the jobs not run (the
    batch was interrupted), and whether criteria not evaluated count as failed."""

    records: list[dict[str, Any]]
    not_run: list[Job]
    interrupted: bool = False
    strict: bool = False

    @property
    def counts(self) -> dict[str, int]:
        out = {"pass": 0, "fail": 0, "error": 0}
        for r in self.records:
            out[r["status"]] += 1
        return out | {"not_run": len(self.not_run), "total": len(self.records) + len(self.not_run)}

    @property
    def status(self) -> Status:
        """error beats fail beats pass: an error means a verdict is unknown."""
        statuses = {r["status"] for r in self.records}
        return "error" if "error" in statuses else "fail" if "fail" in statuses else "pass"

    @property
    def exit_code(self) -> int:
        return EXIT_INTERRUPTED if self.interrupted else EXIT_CODES[self.status]

    def payload(self) -> dict[str, Any]:
        from dvatool import __version__

        return {
            "dvatool": __version__,
            "status": "interrupted" if self.interrupted else self.status,
            "exit_code": self.exit_code,
            "counts": self.counts,
            "configs": self.records,
            "not_run": [{"config": j.config_id, "file": j.file} for j in self.not_run],
        }


_STAGING = ".dvatool-staging-"


def publish(out: Path, config_id: str, files: dict[str, bytes]) -> None:
    """Put a config's files in ``out/<config_id>/`` all at once (staged, then renamed)."""
    out.mkdir(parents=True, exist_ok=True)
    stage = out / f"{_STAGING}{config_id}-{uuid.uuid4().hex[:8]}"
    stage.mkdir()
    for rel, data in sorted(files.items()):
        target = stage / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)
    final = out / config_id
    old = None
    if final.exists():
        old = out / f"{_STAGING}old-{config_id}-{uuid.uuid4().hex[:8]}"
        final.rename(old)
    stage.rename(final)
    if old is not None:
        _remove(old)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def clean_staging(out: Path) -> None:
    """Remove what an interrupted :func:`publish` left in ``out``."""
    if out.is_dir():
        for p in out.glob(f"{_STAGING}*"):
            _remove(p)


def summary_json(result: BatchResult) -> str:
    """Deterministic: sorted keys, rounded floats, no timestamps."""
    return json.dumps(result.payload(), indent=2, sort_keys=True, allow_nan=False) + "\n"


def _fmt(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.{FLOAT_DIGITS}g}"
    return str(value)


def summary_rows(result: BatchResult) -> tuple[list[str], list[list[str]]]:
    figures = sorted({f for r in result.records for f in r["figures"]})
    header = ["config", "file", "status", "failed", "not_evaluated", *figures, "message"]
    rows = []
    for r in result.records:
        failed = [c["name"] for c in r["criteria"] if c["status"] == "fail"]
        skipped = [c["name"] for c in r["criteria"] if c["status"] == "not_evaluated"]
        rows.append(
            [
                r["config"],
                r["file"],
                r["status"],
                " ".join(failed),
                " ".join(skipped),
                *[_fmt(r["figures"].get(f)) for f in figures],
                " | ".join(r["errors"]),
            ]
        )
    for j in result.not_run:
        rows.append([j.config_id, j.file, "not_run", "", "", *[""] * len(figures), "not run"])
    return header, rows


def summary_table(result: BatchResult) -> Any:
    """The terminal's summary, narrow whatever the batch: per config its status, how many of
    its criteria passed and its key figure (the design's attenuation per mode [dB]); below the
    table one line per failed criterion or error, then per criterion not evaluated, which the
    terminal wraps. Every figure of every config is in summary.json / summary.csv (``-f json``
    / ``-f csv``)."""
    from dvatool.io.render import Column, Table

    rows, problems, skipped = [], [], []
    for r in result.records:
        passed = sum(c["status"] == "pass" for c in r["criteria"])
        shown = f"{passed} of {len(r['criteria'])}" if r["criteria"] else ""
        problems += [f"{r['config']}: {e}" for e in r["errors"]]
        problems += [
            f"{r['config']}: {c['message']}"
            for c in r["criteria"]
            if c["status"] == "fail" or (result.strict and c["status"] == "not_evaluated")
        ]  # --strict: a criterion not evaluated fails the config; say which (as JUnit does)
        if not result.strict:
            skipped += [
                f"{r['config']}: {c['message']}"
                for c in r["criteria"]
                if c["status"] == "not_evaluated"
            ]
        rows.append(
            {
                "config": r["config"],
                "status": r["status"],
                "criteria": shown or "-",
                "attenuation": _attenuations(r["figures"]),
            }
        )
    rows += [
        {"config": j.config_id, "status": "not run", "criteria": "-", "attenuation": "-"}
        for j in result.not_run
    ]
    columns = [
        Column("config", "config", "s", wrap=True),
        Column("status", "status", "s"),
        Column("criteria", "criteria passed", "s"),
        Column("attenuation", "attenuation [dB] by mode", "s"),
    ]
    c = result.counts
    title = f"Batch summary: {c['total']} config(s), {c['pass']} pass, {c['fail']} fail, " + (
        f"{c['error']} error" + (f", {c['not_run']} not run" if c["not_run"] else "")
    )
    notes = ["Failed criteria and errors:", *problems] if problems else []
    notes = notes or ["No failed criterion, no error."]
    notes += ["Criteria not evaluated:", *skipped] if skipped else []
    notes.append(
        "attenuation: the design's, at the worst response station (attenuation_db[mode]). "
        "Every figure of every config: summary.json and summary.csv (--out), or -f json / -f csv."
    )
    return Table(title, columns, rows, name="summary", notes=notes)


ATTENUATION = re.compile(r"attenuation_db\[(\d+)\]")


def _attenuations(figures: dict[str, Any]) -> str:
    """``1: 22.88, 2: 17.60``: a record's ``attenuation_db[mode]`` figures [dB] (``-``: none)."""
    found = sorted(
        (int(m.group(1)), v)
        for k, v in figures.items()
        if (m := ATTENUATION.fullmatch(k)) and isinstance(v, int | float)
    )
    return ", ".join(f"{mode}: {value:.2f}" for mode, value in found) or "-"


def summary_csv(result: BatchResult) -> str:
    header, rows = summary_rows(result)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buf.getvalue()


def junit_xml(result: BatchResult, suite: str = "dvatool batch") -> str:
    """JUnit XML: a testsuite per config, a testcase ``run`` plus one per criterion.

    ``run`` carries an ``<error>`` for a config that could not be run; a failed criterion is a
    ``<failure>``; a criterion not evaluated is ``<skipped>`` (a ``<failure>`` with --strict).
    """
    import xml.etree.ElementTree as ET

    suites = ET.Element("testsuites", {"name": suite})
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    cases: list[tuple[str, str, list[dict[str, Any]]]] = []  # config, file, testcases
    for r in result.records:
        tests = [{"name": "run", "error": r["errors"], "warnings": r["warnings"]}]
        for c in r["criteria"]:
            tests.append({"name": c["name"], "criterion": c})
        cases.append((r["config"], r["file"], tests))
    for j in result.not_run:
        cases.append((j.config_id, j.file, [{"name": "run", "not_run": True}]))
    for config, file, tests in sorted(cases, key=lambda c: c[0]):
        counts = {"tests": len(tests), "failures": 0, "errors": 0, "skipped": 0}
        ts = ET.SubElement(suites, "testsuite", {"name": config, "file": file})
        for t in tests:
            tc = ET.SubElement(
                ts, "testcase", {"classname": f"dvatool.{config}", "name": t["name"], "file": file}
            )
            if t.get("warnings"):
                ET.SubElement(tc, "system-err").text = "\n".join(t["warnings"])
            if t.get("error"):
                counts["errors"] += 1
                el = ET.SubElement(tc, "error", {"message": t["error"][0], "type": "error"})
                el.text = "\n".join(t["error"])
            elif t.get("not_run"):
                counts["skipped"] += 1
                ET.SubElement(tc, "skipped", {"message": "not run: the batch was interrupted"})
            elif "criterion" in t:
                c = t["criterion"]
                if c["status"] == "fail" or (result.strict and c["status"] == "not_evaluated"):
                    counts["failures"] += 1
                    el = ET.SubElement(
                        tc, "failure", {"message": c["message"], "type": "criterion"}
                    )
                    el.text = c["message"]
                elif c["status"] == "not_evaluated":
                    counts["skipped"] += 1
                    ET.SubElement(tc, "skipped", {"message": c["message"]})
                else:
                    ET.SubElement(tc, "system-out").text = c["message"]
        for k, v in counts.items():
            ts.set(k, str(v))
            totals[k] += v
    for k, v in totals.items():
        suites.set(k, str(v))
    ET.indent(suites)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(suites, "unicode") + "\n"


def write_summaries(result: BatchResult, out: Path | None, junit: Path | None) -> list[Path]:
    written: list[Path] = []
    if out is not None:
        atomic_write_text(out / "summary.json", summary_json(result))
        atomic_write_text(out / "summary.csv", summary_csv(result))
        written += [out / "summary.json", out / "summary.csv"]
    if junit is not None:
        atomic_write_text(junit, junit_xml(result))
        written.append(junit)
    return written
