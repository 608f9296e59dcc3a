"""``dvatool batch``: many configs, their criteria, machine-readable verdicts, in parallel."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

from dvatool.cli.common import _escape, fail_input, info, stderr_console, stdout_console, warn
from dvatool.io.render import OutputFormat


def _cpu_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def batch(
    ctx: typer.Context,
    paths: Annotated[
        list[str],
        typer.Argument(
            help="Config files, folders (every *.toml below them) or quoted globs.",
            show_default=False,
            metavar="PATHS",
        ),
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", "-o", help="Folder for summary.json, summary.csv and DIR/<config>/ outputs."
        ),
    ] = None,
    junit: Annotated[
        Path | None, typer.Option("--junit", help="Write a JUnit XML report to this file.")
    ] = None,
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs",
            "-j",
            min=1,
            help="Parallel processes (default: the CPU count).",
            show_default=False,
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Dask scheduler address (tcp://host:8786): run on that cluster instead "
            "(needs the dask extra).",
        ),
    ] = None,
    timeout: Annotated[
        float, typer.Option("--timeout", min=0.0, help="Seconds per config (0: no limit).")
    ] = 600.0,
    strict: Annotated[
        bool,
        typer.Option(
            "--strict",
            help="A criterion that was not evaluated fails; an implausible value (a likely "
            "unit slip) is an error of its config.",
        ),
    ] = False,
    plots: Annotated[
        bool,
        typer.Option(
            "--plots", help="Also write each config's figures (as its commands' --out would)."
        ),
    ] = False,
    report: Annotated[
        bool,
        typer.Option(
            "--report",
            help="Also write each config's report.html (as dvatool report) and DIR/index.html.",
        ),
    ] = False,
    format: Annotated[
        OutputFormat,
        typer.Option("--format", "-f", help="Summary on stdout.", case_sensitive=False),
    ] = OutputFormat.table,
) -> None:
    """Run every config in PATHS, judge its [criteria] and report a verdict per config.

    Continues past failing and broken configs. Exit code: 2 if any config had an error (bad
    input, numerical problem, timeout), else 1 if any criterion failed, else 0; 130 when
    interrupted (Ctrl-C), after writing the summaries of what ran.
    """
    from dvatool.batch.jobs import BatchOptions, make_jobs
    from dvatool.batch.run import run_batch
    from dvatool.batch.summary import EXIT_INTERRUPTED, write_summaries
    from dvatool.io.files import folder_problem, shortened
    from dvatool.io.problems import ConfigError

    if out is not None and folder_problem(out):
        fail_input([f"--out {shortened(str(out))}: {folder_problem(out)}"])
    if report and out is None:
        fail_input(["--report needs --out DIR (the reports and index.html go there)"])
    if junit is not None and os.path.isdir(junit):
        fail_input([f"--junit {junit}: is a folder, expected a file name"])
    if scheduler is not None and jobs is not None:
        warn("--jobs is ignored with --scheduler (the cluster's workers run the configs)")
    try:
        job_list = make_jobs(
            paths,
            timeout=timeout or None,
            strict=strict,
            options=BatchOptions(
                write_files=out is not None, plots=plots, report=report, command=_command(ctx)
            ),
        )
        executor, client = _executor(scheduler, jobs, len(job_list))
    except KeyboardInterrupt:
        warn("interrupted before any config ran; nothing written")
        raise typer.Exit(EXIT_INTERRUPTED) from None
    where = (
        f"Dask scheduler {scheduler}"
        if scheduler
        else f"{_workers(jobs, len(job_list))} process(es)"
    )
    info(f"batch: {len(job_list)} config(s) on {where}")
    pool = executor is not None and client is None
    result = None
    try:
        with _progress(len(job_list)) as on_done:
            result = run_batch(job_list, executor=executor, out=out, on_done=on_done)
        _shutdown(executor, client, stop_running=result.interrupted)
        try:
            written = write_summaries(result, out, junit)
            if report and out is not None:
                from dvatool.report.index import write_index

                written.append(write_index(result, out, command=_command(ctx)))
        except ConfigError as exc:
            fail_input([f"cannot write the summaries: {line}" for line in exc.lines()])
        _emit(result, format)
        _closing(result, written)
    except KeyboardInterrupt:  # outside a config: starting the progress bar, writing summaries
        _shutdown(executor, client, stop_running=True)
        warn("interrupted while finishing: summaries may be missing; every file written is whole")
        _leave(EXIT_INTERRUPTED, pool)
    _leave(result.exit_code, pool and result.interrupted)


def _command(ctx: typer.Context) -> str:
    """The command line each report records (less --jobs, --scheduler, ...: see
    :data:`dvatool.cli.report.NOT_RECORDED`)."""
    from dvatool.cli.report import command_line

    return command_line(ctx)


def _leave(code: int, abandon_pool: bool) -> NoReturn:
    """Exit. After Ctrl-C the pool's workers were stopped mid-task and its manager thread may
    wait for ever on a half-sent result, which the interpreter would join at exit: leave
    without joining (everything is written and flushed)."""
    if abandon_pool:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    raise typer.Exit(code)


def _workers(jobs: int | None, n: int) -> int:
    return max(1, min(jobs or _cpu_count(), n))


def _executor(scheduler: str | None, jobs: int | None, n: int) -> tuple[Any, Any]:
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError:
            fail_input(["--scheduler needs Dask distributed: pip install 'dvatool[dask]'"])
        try:
            client = Client(scheduler)  # connect timeout: Dask config (30 s default)
        except (OSError, TimeoutError, ValueError) as exc:
            fail_input([f"--scheduler {scheduler}: cannot connect ({' '.join(str(exc).split())})"])
        return client.get_executor(pure=False), client
    workers = _workers(jobs, n)
    if workers == 1:
        return None, None  # run here: no process start, same run_config
    from dvatool.batch.run import process_pool

    return process_pool(workers), None


def _shutdown(executor: Any, client: Any, *, stop_running: bool = False) -> None:
    """Release the workers; after Ctrl-C also stop the configs still running (their results
    are not wanted, and workers write no files, so nothing is left half written)."""
    if executor is not None and stop_running:
        terminate = getattr(executor, "terminate_workers", None)  # Python >= 3.14
        if terminate is not None:
            terminate()
        else:
            for process in list(getattr(executor, "_processes", {}).values()):
                process.terminate()
    if executor is not None:
        try:
            executor.shutdown(wait=False, cancel_futures=True)
        except TypeError:  # Dask's ClientExecutor: no cancel_futures
            executor.shutdown(wait=False)
    if client is not None:
        client.close()


class _progress:
    """A rich progress bar on an interactive stderr; plain lines otherwise (CI logs)."""

    def __init__(self, total: int) -> None:
        self.total = total
        self.done = 0
        self.bar: Any = None
        self.interactive = sys.stderr.isatty() and not os.environ.get("CI")

    def __enter__(self) -> Any:
        if self.interactive:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

            self.bar = Progress(
                TextColumn("batch"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.description}"),
                console=stderr_console(),
                transient=True,
            )
            self.bar.start()
            self.task = self.bar.add_task("", total=self.total)
        return self.on_done

    def on_done(self, record: dict[str, Any]) -> None:
        self.done += 1
        status = record["status"]
        line = f"[{self.done}/{self.total}] {status:5s} {record['config']} ({record['file']})"
        details = list(record["errors"])
        details += [c["message"] for c in record["criteria"] if c["status"] == "fail"]
        if self.bar is not None:
            self.bar.update(self.task, advance=1, description=record["config"])
            if status != "pass":
                self.bar.console.print(_escape(line), markup=False, highlight=False)
        else:
            info(line)
        for d in details:
            info(f"    {d}")
        for w in record["warnings"]:
            warn(w)

    def __exit__(self, *exc: Any) -> None:
        if self.bar is not None:
            self.bar.stop()


def _emit(result: Any, fmt: OutputFormat) -> None:
    from dvatool.batch.summary import summary_csv, summary_json, summary_table
    from dvatool.io.render import print_tables

    if fmt is OutputFormat.json:
        sys.stdout.write(summary_json(result))
    elif fmt is OutputFormat.csv:
        sys.stdout.write(summary_csv(result))
    else:
        print_tables([summary_table(result)], stdout_console())


def _closing(result: Any, written: list[Path]) -> None:
    c = result.counts
    if written:
        info("wrote " + ", ".join(str(p) for p in written))
    if result.not_run:
        names = ", ".join(j.config_id for j in result.not_run)
        warn(f"interrupted: {len(result.not_run)} config(s) not run: {names}")
    info(
        f"batch: {c['pass']} pass, {c['fail']} fail, {c['error']} error"
        + (f", {c['not_run']} not run" if c["not_run"] else "")
        + f" (exit {result.exit_code})"
    )
