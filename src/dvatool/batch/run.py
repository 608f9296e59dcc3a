"""Many configs at once: expand paths, run each config's analyses, judge its criteria.

The unit of work is :func:`run_config`: a pure function of a picklable :class:`Job` that never
raises for a bad config (it returns an ``error`` record) and returns the config's output files
as bytes, so that only the calling process writes to disk. Any ``concurrent.futures.Executor``
runs it: a local process pool, or a Dask cluster's ``client.get_executor()`` - the same code
path. :func:`run_batch` drives an executor and writes the summaries.

Outputs are deterministic: records sorted by config id, JSON with sorted keys, floats rounded
to 10 significant digits, no timestamps or durations. Every file is written atomically, and a
config's folder appears complete or not at all (staged in a hidden folder, then renamed).
"""

from __future__ import annotations

import contextlib
import csv
import glob
import io
import json
import math
import os
import re
import shutil
import signal
import threading
import uuid
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from dvatool.io.files import OutputOptions, atomic_write_text, figure_bytes
from dvatool.io.render import report_files

Status = Literal["pass", "fail", "error"]
EXIT_CODES = {"pass": 0, "fail": 1, "error": 2}
EXIT_INTERRUPTED = 130
FLOAT_DIGITS = 10

# --------------------------------------------------------------------------------------------
# Analyses (pluggable)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AnalysisOutput:
    """What one analysis of one config gives: its figures, warnings and files (name -> bytes)."""

    figures: dict[str, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    files: dict[str, bytes] = field(default_factory=dict)


@dataclass(frozen=True)
class Analysis:
    """An analysis ``batch`` can run: ``applies(config)`` says whether a config asks for it;
    ``run(config, file, options)`` may raise ``ConfigError`` or an arithmetic error."""

    name: str
    applies: Callable[[Any], bool]
    run: Callable[[Any, str, BatchOptions], AnalysisOutput]


ANALYSES: dict[str, Analysis] = {}


def register_analysis(analysis: Analysis) -> None:
    """Add an analysis; configs run the applicable ones in registration order."""
    ANALYSES[analysis.name] = analysis


@dataclass(frozen=True)
class BatchOptions:
    """Options every analysis sees."""

    write_files: bool = True
    plots: bool = False
    plot_format: str = "png"

    def output_options(self) -> OutputOptions:
        """What every feature's ``outputs`` writes for this batch (the same files as --out)."""
        return OutputOptions(plots=self.plots, plot_format=self.plot_format)


def _design_applies(config: Any) -> bool:
    return True


def _run_design(config: Any, file: str, options: BatchOptions) -> AnalysisOutput:
    """``dvatool design``: the absorbers, their attenuation (figures ``attenuation_db[mode]``)."""
    from dvatool.criteria import figures_of
    from dvatool.design.outputs import outputs
    from dvatool.design.run import run_design

    result = run_design(config, file)
    files = outputs(result, options.output_options()) if options.write_files else {}
    return AnalysisOutput(figures_of("design", result), list(result.warnings), files)


def _ring_applies(config: Any) -> bool:
    return any(getattr(a, "ring", None) is not None for a in config.absorbers)


def _run_ring(config: Any, file: str, options: BatchOptions) -> AnalysisOutput:
    """``dvatool ring``: ring sizing, attenuation at the design temperature and over the range
    (figures ``worst_case_attenuation_db[mode]``, ``ring_outer_radius[absorber]``)."""
    from dvatool.criteria import figures_of
    from dvatool.materials.models import material_library
    from dvatool.ring.outputs import outputs
    from dvatool.ring.run import run_rings

    result = run_rings(config, material_library(config, []), file)
    files = outputs(result, options.output_options()) if options.write_files else {}
    return AnalysisOutput(figures_of("ring", result), list(result.warnings), files)


def _monte_carlo_applies(config: Any) -> bool:
    spec = config.sensitivity
    return spec is not None and any(
        getattr(spec.scatter, k) is not None for k in type(spec.scatter).model_fields
    )


def _run_monte_carlo(config: Any, file: str, options: BatchOptions) -> AnalysisOutput:
    """``dvatool sensitivity --monte-carlo``: ``[sensitivity] samples`` scattered designs of the
    first absorber's mode, seeded by ``[sensitivity] seed`` (figures ``yield``,
    ``worst_case_attenuation_db[mode]`` = 1st percentile)."""
    from dvatool.config import ConfigError, Problem
    from dvatool.criteria import figures_of
    from dvatool.design.run import run_design
    from dvatool.sensitivity import study as se

    spec = config.sensitivity
    try:
        if any(getattr(a, "ring", None) is not None for a in config.absorbers):
            from dvatool.materials.models import material_library

            # the realised ring (g G*(f, T)) at its design temperature, as dvatool sensitivity
            study, _ = se.ring_study(config, material_library(config, []), file=file)
        else:
            design = run_design(config, file)
            study = se.make_study(design.model, design.station, design.absorbers)
        mc = se.monte_carlo(
            study,
            se.scatter_distributions(spec.scatter),
            spec.samples,
            seed=spec.seed,
            threshold_db=spec.threshold_db,
            workers=1,
        )
    except se.SensitivityError as exc:
        raise ConfigError(file, [Problem("sensitivity", str(exc))]) from None
    files = _monte_carlo_files(mc, options.output_options()) if options.write_files else {}
    return AnalysisOutput(figures_of("monte-carlo", mc), [], files)


def _monte_carlo_files(mc: Any, options: OutputOptions) -> dict[str, bytes]:
    """``sensitivity.json``, ``sensitivity_<table>.csv`` and, with plots, ``histogram.<fmt>``
    of a Monte Carlo run (to be ``dvatool.sensitivity.outputs.outputs``)."""
    from dvatool.sensitivity.report import MonteCarloReport

    files = report_files(MonteCarloReport(mc), "sensitivity", lambda t: f"sensitivity_{t.name}")
    if options.plots:
        from dvatool.sensitivity.plots import plot_histogram

        files[f"histogram.{options.plot_format}"] = figure_bytes(
            plot_histogram(mc), options.plot_format
        )
    return files


register_analysis(Analysis("design", _design_applies, _run_design))
register_analysis(Analysis("ring", _ring_applies, _run_ring))
register_analysis(Analysis("monte-carlo", _monte_carlo_applies, _run_monte_carlo))

# --------------------------------------------------------------------------------------------
# Paths -> jobs
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Job:
    """One config to run (picklable: it crosses process and machine boundaries).

    The submitting process reads and parses the file, so workers (a Dask cluster's machines)
    need no access to it and resolve no relative path against their own folder.
    """

    config_id: str
    file: str
    document: dict[str, Any] | None = None  # the parsed TOML, read by the submitting process
    errors: tuple[str, ...] = ()  # the file could not be read: an error record, no run
    analyses: tuple[str, ...] = ()  # empty: every registered analysis that applies
    timeout: float | None = None  # seconds, per config
    strict: bool = False  # criteria not evaluated count as failed
    options: BatchOptions = BatchOptions()


_GLOB = re.compile(r"[*?\[]")


def expand_paths(paths: Iterable[str]) -> list[tuple[str, str]]:
    """Files, folders (every ``*.toml`` below, hidden folders skipped) and globs, as
    ``(path, problem)`` pairs sorted by path; ``problem`` is empty for a file to run."""
    found: dict[str, str] = {}
    seen: set[str] = set()

    def add(path: str, problem: str = "") -> None:
        key = os.path.realpath(path) if not problem else f"?{path}"
        if key not in seen:
            seen.add(key)
            found[path] = problem

    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            tomls = sorted(
                q
                for q in p.rglob("*.toml")
                if not any(part.startswith(".") for part in q.relative_to(p).parts)
            )
            if not tomls:
                add(raw, "folder contains no .toml file")
            for q in tomls:
                add(str(q))
        elif p.exists() or p.is_symlink():
            add(raw)
        elif _GLOB.search(raw):
            matches = sorted(glob.glob(raw, recursive=True))
            files = [m for m in matches if not Path(m).is_dir()]
            if not files:
                add(raw, "pattern matches no file")
            for m in files:
                add(m)
        else:
            add(raw, "no such file or folder")
    return sorted(found.items())


_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
RESERVED = {"summary.json", "summary.csv"}  # file names of the batch itself in DIR


def config_ids(paths: list[str]) -> list[str]:
    """Folder names for configs: the file stem, with parent folders prepended where two
    configs share a stem (``configs-bench``, ``broken-bench``); unique and deterministic."""
    parts = [
        [_UNSAFE.sub("_", x) for x in Path(p).with_suffix("").parts if x not in ("/", ".", "..")]
        or ["config"]
        for p in paths
    ]
    depth = [1] * len(paths)
    while True:
        ids = ["-".join(pp[-d:]) for pp, d in zip(parts, depth, strict=True)]
        clashes = {i for i in ids if ids.count(i) > 1}
        grow = [k for k, i in enumerate(ids) if i in clashes and depth[k] < len(parts[k])]
        if not grow:
            break
        for k in grow:
            depth[k] += 1
    out: list[str] = []
    for i in ids:
        name = i.lstrip(".") or "config"
        if name in RESERVED:
            name += "-config"
        unique, n = name, 1
        while unique in out:
            n += 1
            unique = f"{name}-{n}"
        out.append(unique)
    return out


def read_document(path: str) -> tuple[dict[str, Any] | None, tuple[str, ...]]:
    """The parsed TOML of a config file, or the one-line problems of reading it."""
    from dvatool.config import ConfigError, read_toml

    try:
        return read_toml(path), ()
    except ConfigError as exc:
        return None, tuple(exc.lines())


def make_jobs(paths: Iterable[str], **job_options: Any) -> list[Job]:
    """One job per config found in ``paths`` (see :func:`expand_paths`), files read here."""
    expanded = expand_paths(paths)
    ids = config_ids([p for p, _ in expanded])
    jobs = []
    for config_id, (path, problem) in zip(ids, expanded, strict=True):
        document, errors = (None, (f"{path}: {problem}",)) if problem else read_document(path)
        jobs.append(Job(config_id, path, document, errors, **job_options))
    return jobs


# --------------------------------------------------------------------------------------------
# One config
# --------------------------------------------------------------------------------------------


class ConfigTimeout(Exception):
    pass


@contextlib.contextmanager
def _alarm(seconds: float | None) -> Iterator[None]:
    """Raise ConfigTimeout after ``seconds`` (main thread of a process only)."""
    if not seconds:
        yield
        return

    def ring(signum: int, frame: Any) -> None:
        raise ConfigTimeout

    previous = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _round(value: float) -> float:
    return float(f"{value:.{FLOAT_DIGITS}g}") if math.isfinite(value) else value


def _error(job: Job, lines: list[str], name: str = "") -> tuple[dict[str, Any], dict]:
    record = _record(job, "error", name=name)
    record["errors"] = lines
    return record, {}


def _record(job: Job, status: Status, **extra: Any) -> dict[str, Any]:
    base: dict[str, Any] = {
        "config": job.config_id,
        "file": job.file,
        "name": "",
        "status": status,
        "analyses": [],
        "figures": {},
        "criteria": [],
        "warnings": [],
        "errors": [],
        "outputs": [],
    }
    base.update(extra)
    return base


def _evaluate(job: Job) -> tuple[dict[str, Any], dict[str, bytes]]:
    import numpy as np

    from dvatool.config import ConfigError, parse_config
    from dvatool.criteria import evaluate_criteria, merge_figures, overall
    from dvatool.design.run import numerical_problem

    try:
        config = parse_config(job.document or {}, job.file)
    except ConfigError as exc:
        return _error(job, exc.lines())
    name = config.name or ""
    names = job.analyses or tuple(a.name for a in ANALYSES.values() if a.applies(config))
    figures: dict[str, float] = {}
    warnings: list[str] = []
    files: dict[str, bytes] = {}
    for analysis_name in names:
        analysis = ANALYSES.get(analysis_name)
        if analysis is None:
            return _error(job, [f"{job.file}: unknown analysis {analysis_name!r}"], name)
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                result = analysis.run(config, job.file, job.options)
        except ConfigError as exc:
            return _error(job, exc.lines(), name)
        except (ArithmeticError, np.linalg.LinAlgError) as exc:
            return _error(job, [f"{job.file}: {analysis_name}: {numerical_problem(exc)}"], name)
        merge_figures(figures, result.figures)
        warnings += [f"{job.file}: {w}" for w in result.warnings]
        for rel, data in result.files.items():  # one folder; a clash goes to a subfolder
            files[f"{analysis_name}/{rel}" if rel in files else rel] = data
    verdicts = evaluate_criteria(config.criteria, figures)
    status = overall(verdicts, strict=job.strict)
    record = _record(
        job,
        status,
        name=name,
        analyses=list(names),
        figures={k: _round(v) for k, v in sorted(figures.items())},
        criteria=[
            {k: (_round(v) if isinstance(v, float) else v) for k, v in vr.record().items()}
            | {"message": vr.message()}
            for vr in verdicts
        ],
        warnings=warnings,
        outputs=sorted(f"{job.config_id}/{k}" for k in files),
    )
    return record, files


def run_config(job: Job) -> tuple[dict[str, Any], dict[str, bytes]]:
    """Run one config: ``(record, files)``. Never raises for a bad config or a failed
    computation: those become an ``error`` record with one line per problem.

    Honours ``job.timeout``: by a timer signal in a process's main thread (local pool,
    ``--jobs 1``); elsewhere (a Dask worker's thread) by waiting on a helper thread, which
    then keeps running in the background but no longer holds up the batch.
    """
    if job.errors or job.document is None:
        return _error(job, list(job.errors) or [f"{job.file}: not read"])
    timed_out = [f"{job.file}: timed out after {job.timeout or 0:g} s (--timeout)"]
    if not job.timeout or threading.current_thread() is threading.main_thread():
        try:
            with _alarm(job.timeout):
                return _guarded(job)
        except ConfigTimeout:
            return _error(job, timed_out)
    box: list[Any] = []
    worker = threading.Thread(target=lambda: box.append(_guarded(job)), daemon=True)
    worker.start()
    worker.join(job.timeout)
    return box[0] if box else _error(job, timed_out)


def _guarded(job: Job) -> tuple[dict[str, Any], dict[str, bytes]]:
    try:
        return _evaluate(job)
    except ConfigTimeout:
        raise
    except Exception as exc:  # a bug must not stop the batch: report it on one line
        text = " ".join(str(exc).split()) or "no message"
        return _error(job, [f"{job.file}: internal error: {type(exc).__name__}: {text}"])


def _ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the parent, which stops the batch cleanly."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def process_pool(jobs: int) -> Executor:
    """A local process pool whose workers start from a server that has imported dvatool."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx = multiprocessing.get_context("forkserver")
    # everything a design needs, imported once in the server instead of in every worker
    ctx.set_forkserver_preload(
        [
            "dvatool.batch.run",
            "dvatool.design.run",
            "dvatool.design.report",
            "dvatool.design.outputs",
            "scipy.linalg",
            "scipy.optimize",
        ]
    )
    return ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_ignore_sigint)


# --------------------------------------------------------------------------------------------
# The batch
# --------------------------------------------------------------------------------------------


@dataclass
class BatchResult:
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


def _in_order(executor: Executor | None, jobs: list[Job]) -> Iterator[tuple[Job, Any]]:
    """(job, (record, files)) as they complete; ``executor=None`` runs here, in order."""
    if executor is None:
        for job in jobs:
            yield job, run_config(job)
        return
    futures: dict[Future, Job] = {executor.submit(run_config, job): job for job in jobs}
    pending = set(futures)
    try:
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in sorted(done, key=lambda f: futures[f].config_id):
                job = futures[fut]
                try:
                    outcome = fut.result()
                except Exception as exc:  # a worker died (killed, out of memory, ...)
                    outcome = _error(job, [f"{job.file}: worker failed: {type(exc).__name__}"])
                yield job, outcome
    finally:
        for fut in pending:
            fut.cancel()


def run_batch(
    jobs: list[Job],
    *,
    executor: Executor | None = None,
    out: Path | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
) -> BatchResult:
    """Run every job; write each config's files to ``out/<config id>/`` as it completes.

    Ctrl-C (KeyboardInterrupt) stops the batch between configs: the result lists what ran and
    what did not, and every file on disk is complete.
    """
    if out is not None:
        clean_staging(out)
    records: dict[str, dict[str, Any]] = {}
    interrupted = False
    try:
        for job, (record, files) in _in_order(executor, jobs):
            if out is not None and files:
                try:
                    publish(out, job.config_id, files)
                except OSError as exc:  # disk full, permissions: that config's error
                    where = out / job.config_id
                    record, _ = _error(job, [f"{job.file}: cannot write {where}: {exc.strerror}"])
            records[job.config_id] = record
            if on_done is not None:
                on_done(record)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if out is not None:
            clean_staging(out)
    not_run = [j for j in jobs if j.config_id not in records]
    ordered = [records[k] for k in sorted(records)]
    return BatchResult(ordered, not_run, interrupted, strict=any(j.strict for j in jobs))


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
    if out.is_dir():
        for p in out.glob(f"{_STAGING}*"):
            _remove(p)


# --------------------------------------------------------------------------------------------
# Summaries: JSON, CSV, JUnit XML
# --------------------------------------------------------------------------------------------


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
    """A compact table for the terminal: config, status, criteria counts, what went wrong."""
    from dvatool.io.render import Column, Table

    rows = []
    for r in result.records:
        counts = {s: sum(c["status"] == s for c in r["criteria"]) for s in CRITERION_STATUSES}
        shown = ", ".join(f"{n} {s.replace('_', ' ')}" for s, n in counts.items() if n)
        problems = r["errors"] + [c["message"] for c in r["criteria"] if c["status"] == "fail"]
        rows.append(
            {
                "config": r["config"],
                "status": r["status"],
                "criteria": shown or "-",
                "details": "; ".join(problems),
            }
        )
    rows += [
        {"config": j.config_id, "status": "not run", "criteria": "-", "details": ""}
        for j in result.not_run
    ]
    columns = [
        Column("config", "config", "s"),
        Column("status", "status", "s"),
        Column("criteria", "criteria", "s"),
        Column("details", "failed criteria / errors", "s"),
    ]
    return Table("Batch summary", columns, rows, name="summary")


CRITERION_STATUSES = ("pass", "fail", "not_evaluated")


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
