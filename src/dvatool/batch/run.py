"""``dvatool batch``'s running: the analyses, one config, a pool of workers, the batch.

The unit of work is :func:`run_config`: a pure function of a picklable
:class:`~dvatool.batch.jobs.Job` that never raises for a bad config (it returns an ``error``
record) and returns the config's output files as bytes, so that only the calling process writes
to disk. Any ``concurrent.futures.Executor`` runs it: a local process pool, or a Dask cluster's
``client.get_executor()`` - the same code path. :func:`run_batch` drives an executor and
publishes each config's folder (:mod:`dvatool.batch.summary`).

A config runs every registered analysis with ``batch=True`` that applies to it
(:mod:`dvatool.registry`), on one :class:`~dvatool.evaluation.Evaluation`; each writes what its
command writes with ``--out`` (the analysis' ``outputs``), same names, same bytes.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from pathlib import Path
from typing import Any

from dvatool.batch.jobs import Job
from dvatool.batch.summary import BatchResult, Status, clean_staging, publish, rounded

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

    from dvatool.config import identify_only, parse_config
    from dvatool.criteria import evaluate_criteria, overall
    from dvatool.design.run import numerical_problem
    from dvatool.evaluation import Evaluation
    from dvatool.io.problems import ConfigError
    from dvatool.plausibility import plausibility_warnings
    from dvatool.registry import ANALYSES

    try:
        document = job.document or {}
        config = parse_config(document, job.file, need_model=not identify_only(document))
    except ConfigError as exc:
        return _error(job, exc.lines())
    name = config.name or ""
    implausible = [f"{job.file}: {w}" for w in plausibility_warnings(config)]
    if job.strict and implausible:
        return _error(job, [f"{line} (--strict)" for line in implausible], name)
    seed = {} if job.measurements is None else {"measurements": list(job.measurements)}
    ev = Evaluation(config, job.file, text=job.text or "", seed=seed)
    names = job.analyses or tuple(a.name for a in ev.applicable(batch=True))
    warnings: list[str] = implausible
    files: dict[str, bytes] = {}
    options = job.options.output_options()
    for analysis_name in names:
        analysis = ANALYSES.get(analysis_name)
        if analysis is None:
            return _error(job, [f"{job.file}: unknown analysis {analysis_name!r}"], name)
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                result = ev.result(analysis_name)
                made = (
                    analysis.outputs(result, options, ev)
                    if job.options.write_files and analysis.outputs is not None
                    else {}
                )
        except ConfigError as exc:
            return _error(job, exc.lines(), name)
        except (ArithmeticError, np.linalg.LinAlgError) as exc:
            return _error(job, [f"{job.file}: {analysis_name}: {numerical_problem(exc)}"], name)
        warnings += [f"{job.file}: {w}" for w in analysis.warnings(result)]
        for rel, data in made.items():  # one folder; a clash goes to a subfolder
            files[f"{analysis_name}/{rel}" if rel in files else rel] = data
    figures = ev.figures(names)
    if job.options.report and job.options.write_files and not ev.described:
        warnings.append(
            f"{job.file}: no report.html: the design report needs a wheelset description "
            "(an identify-only config; its identification files are written)"
        )
    elif job.options.report and job.options.write_files:
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                files.update(_report_files(job, ev))
        except ConfigError as exc:
            return _error(job, exc.lines(), name)
        except (ArithmeticError, np.linalg.LinAlgError) as exc:
            return _error(job, [f"{job.file}: report: {numerical_problem(exc)}"], name)
    verdicts = evaluate_criteria(config.criteria, figures, ev.absent())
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
    from dvatool.io.plotting import shared_figures

    both = job.options.plots and job.options.report and job.options.write_files
    # --plots --report: a figure written as PNG is written as SVG from the same drawing
    shared = shared_figures() if both else contextlib.nullcontext()
    try:
        with shared:
            return _evaluate(job)
    except ConfigTimeout:
        raise
    except Exception as exc:  # a bug must not stop the batch: report it on one line
        text = " ".join(str(exc).split()) or "no message"
        return _error(job, [f"{job.file}: internal error: {type(exc).__name__}: {text}"])


def _report_files(job: Job, ev: Any) -> dict[str, bytes]:
    """``--report``: the config's ``report.html``, by the code of ``dvatool report``, on the
    evaluation the analyses ran on (nothing computed twice)."""
    from dvatool.report.build import report_of
    from dvatool.report.outputs import outputs

    return outputs(report_of(ev, command=job.options.command))


def _ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the parent, which stops the batch cleanly."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


# everything a design needs, imported once in the forkserver instead of in every worker
PRELOAD = (
    "dvatool.batch.run",
    "dvatool.evaluation",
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
