"""``dvatool batch``'s running: the analyses, one config, a pool of workers, the batch.

The unit of work is :func:`run_config`: a pure function of a picklable
:class:`~dvatool.batch.jobs.Job` that never raises for a bad config (it returns an ``error``
record) and returns the config's output files as bytes, so that only the calling process writes
to disk. Any ``concurrent.futures.Executor`` runs it: a local process pool, or a Dask cluster's
``client.get_executor()`` - the same code path. :func:`run_batch` drives an executor and
publishes each config's folder (:mod:`dvatool.batch.summary`).

Each analysis writes what its command writes with ``--out``: the feature's
``outputs(result, options)`` (``design/outputs.py``, ``ring/outputs.py``), same names, same bytes.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dvatool.batch.jobs import BatchOptions, Job
from dvatool.batch.summary import BatchResult, Status, clean_staging, publish, rounded
from dvatool.config import has_rings, has_scatter

# --------------------------------------------------------------------------------------------
# Analyses (pluggable)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AnalysisOutput:
    """What one analysis of one config gives: its figures, warnings and files (name -> bytes),
    and its result object (``--report`` builds the report from it instead of a second run)."""

    figures: dict[str, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    files: dict[str, bytes] = field(default_factory=dict)
    result: Any = None


@dataclass(frozen=True)
class Analysis:
    """An analysis ``batch`` can run: ``applies(config)`` says whether a config asks for it;
    ``run(config, file, options)`` may raise ``ConfigError`` or an arithmetic error.

    ``uses_results``: ``run`` also takes ``results=``, the result objects of the analyses run
    before it on this config (by name), to build on them instead of computing them again.
    """

    name: str
    applies: Callable[[Any], bool]
    run: Callable[..., AnalysisOutput]
    uses_results: bool = False


ANALYSES: dict[str, Analysis] = {}


def register_analysis(analysis: Analysis) -> None:
    """Add an analysis; configs run the applicable ones in registration order."""
    ANALYSES[analysis.name] = analysis


def _design_applies(config: Any) -> bool:
    return True


def _run_design(config: Any, file: str, options: BatchOptions) -> AnalysisOutput:
    """``dvatool design``: the absorbers, their attenuation (figures ``attenuation_db[mode]``)."""
    from dvatool.criteria import figures_of
    from dvatool.design.outputs import outputs
    from dvatool.design.run import run_design

    result = run_design(config, file)
    files = outputs(result, options.output_options()) if options.write_files else {}
    return AnalysisOutput(figures_of("design", result), list(result.warnings), files, result)


def _run_ring(config: Any, file: str, options: BatchOptions) -> AnalysisOutput:
    """``dvatool ring``: ring sizing, attenuation at the design temperature and over the range
    (figures ``worst_case_attenuation_db[mode]``, ``ring_outer_radius[absorber]``)."""
    from dvatool.criteria import figures_of
    from dvatool.materials.models import material_library
    from dvatool.ring.outputs import outputs
    from dvatool.ring.run import run_rings

    result = run_rings(config, material_library(config, []), file)
    files = outputs(result, options.output_options()) if options.write_files else {}
    return AnalysisOutput(figures_of("ring", result), list(result.warnings), files, result)


def _run_monte_carlo(
    config: Any, file: str, options: BatchOptions, results: dict[str, Any] | None = None
) -> AnalysisOutput:
    """``dvatool sensitivity --monte-carlo``: ``[sensitivity] samples`` scattered designs of the
    first absorber's mode, seeded by ``[sensitivity] seed`` (figures ``yield``,
    ``worst_case_attenuation_db[mode]`` = 1st percentile). The design and the rings are the
    ``design`` and ``ring`` analyses' results where those ran."""
    from dvatool.criteria import figures_of
    from dvatool.design.run import run_design
    from dvatool.io.problems import ConfigError, Problem
    from dvatool.sensitivity import study as se
    from dvatool.sensitivity.outputs import outputs
    from dvatool.sensitivity.run import monte_carlo

    spec = config.sensitivity
    done = results or {}
    try:
        if has_rings(config):
            from dvatool.materials.models import material_library

            # the realised ring (g G*(f, T)) at its design temperature, as dvatool sensitivity;
            # the library only sizes rings the ring analysis has not
            rings = done.get("ring")
            library = material_library(config, []) if rings is None else None
            study, _ = se.ring_study(config, library, file=file, rings=rings)
        else:
            design = done.get("design") or run_design(config, file)
            study = se.make_study(design.model, design.station, design.absorbers)
        mc = monte_carlo(
            study,
            se.scatter_distributions(spec.scatter),
            spec.samples,
            seed=spec.seed,
            threshold_db=spec.threshold_db,
            workers=1,
        )
    except se.SensitivityError as exc:
        raise ConfigError(file, [Problem("sensitivity", str(exc))]) from None
    files = outputs(mc, options.output_options()) if options.write_files else {}
    return AnalysisOutput(figures_of("monte-carlo", mc), [], files, mc)


register_analysis(Analysis("design", _design_applies, _run_design))
register_analysis(Analysis("ring", has_rings, _run_ring))
register_analysis(Analysis("monte-carlo", has_scatter, _run_monte_carlo, uses_results=True))

# --------------------------------------------------------------------------------------------
# One config
# --------------------------------------------------------------------------------------------


class ConfigTimeout(Exception):
    """A config ran longer than its ``--timeout``."""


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

    from dvatool.config import parse_config
    from dvatool.criteria import evaluate_criteria, merge_figures, overall
    from dvatool.design.run import numerical_problem
    from dvatool.io.problems import ConfigError
    from dvatool.plausibility import plausibility_warnings

    try:
        config = parse_config(job.document or {}, job.file)
    except ConfigError as exc:
        return _error(job, exc.lines())
    name = config.name or ""
    implausible = [f"{job.file}: {w}" for w in plausibility_warnings(config)]
    if job.strict and implausible:
        return _error(job, [f"{line} (--strict)" for line in implausible], name)
    names = job.analyses or tuple(a.name for a in ANALYSES.values() if a.applies(config))
    figures: dict[str, float] = {}
    warnings: list[str] = implausible
    files: dict[str, bytes] = {}
    results: dict[str, Any] = {}
    for analysis_name in names:
        analysis = ANALYSES.get(analysis_name)
        if analysis is None:
            return _error(job, [f"{job.file}: unknown analysis {analysis_name!r}"], name)
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                if analysis.uses_results:
                    result = analysis.run(config, job.file, job.options, results=results)
                else:
                    result = analysis.run(config, job.file, job.options)
        except ConfigError as exc:
            return _error(job, exc.lines(), name)
        except (ArithmeticError, np.linalg.LinAlgError) as exc:
            return _error(job, [f"{job.file}: {analysis_name}: {numerical_problem(exc)}"], name)
        merge_figures(figures, result.figures)
        warnings += [f"{job.file}: {w}" for w in result.warnings]
        results[analysis_name] = result.result
        for rel, data in result.files.items():  # one folder; a clash goes to a subfolder
            files[f"{analysis_name}/{rel}" if rel in files else rel] = data
    if job.options.report and job.options.write_files:
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                files.update(_report_files(job, config, results))
        except ConfigError as exc:
            return _error(job, exc.lines(), name)
        except (ArithmeticError, np.linalg.LinAlgError) as exc:
            return _error(job, [f"{job.file}: report: {numerical_problem(exc)}"], name)
    verdicts = evaluate_criteria(config.criteria, figures)
    status = overall(verdicts, strict=job.strict)
    record = _record(
        job,
        status,
        name=name,
        analyses=list(names),
        figures={k: rounded(v) for k, v in sorted(figures.items())},
        criteria=[
            {k: (rounded(v) if isinstance(v, float) else v) for k, v in vr.record().items()}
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


def _report_files(job: Job, config: Any, results: dict[str, Any]) -> dict[str, bytes]:
    """``--report``: the config's ``report.html``, by the code of ``dvatool report``, from the
    results the analyses computed already."""
    from dvatool.report.build import build_report
    from dvatool.report.outputs import outputs

    text = job.text if job.text is not None else ""
    return outputs(build_report(config, job.file, text, command=job.options.command, seed=results))


def _ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the parent, which stops the batch cleanly."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


# everything a design needs, imported once in the forkserver instead of in every worker
PRELOAD = (
    "dvatool.batch.run",
    "dvatool.design.run",
    "dvatool.design.report",
    "dvatool.design.outputs",
    "scipy.linalg",
    "scipy.optimize",
)


def process_pool(jobs: int) -> Executor:
    """A local process pool whose workers start from a server that has imported dvatool."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(list(PRELOAD))
    return ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_ignore_sigint)


# --------------------------------------------------------------------------------------------
# The batch
# --------------------------------------------------------------------------------------------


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
