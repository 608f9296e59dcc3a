"""``dvatool sensitivity``: mistuning sweeps, maps and Monte Carlo robustness."""

from __future__ import annotations

import math
import threading
import time
from pathlib import Path
from typing import Annotated

import typer

from dvatool.cli.common import fail_input, guarded, info, load_or_exit, output, stderr, warn
from dvatool.cli.design import ConfigPath, FormatOption, OutOption, PlotFormat
from dvatool.io.render import OutputFormat

DEFAULT_RANGES = {True: (0.5, 1.5), False: (-20.0, 50.0)}  # relative factors / absolute (degC)


class _ProgressBar:
    """A rich progress bar on stderr, shown only on a terminal and only once the run is
    projected to last more than about a second."""

    def __init__(self, total: int, label: str) -> None:
        self.total = total
        self.label = label
        self.done = 0
        self.start = time.perf_counter()
        self.enabled = stderr.is_terminal
        self.bar = None
        self.task = None
        self.lock = threading.Lock()

    def __call__(self, finished: int) -> None:
        if not self.enabled:
            return
        with self.lock:
            self.done += finished
            elapsed = time.perf_counter() - self.start
            if self.bar is None:
                projected = elapsed / max(self.done, 1) * self.total
                if projected < 1.0 or self.done >= self.total:
                    return
                from rich.progress import Progress

                self.bar = Progress(console=stderr, transient=True)
                self.bar.start()
                self.task = self.bar.add_task(self.label, total=self.total)
            self.bar.update(self.task, completed=self.done)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _parse_range(text: str) -> tuple[float, float]:
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        lo, hi = float(parts[0]), float(parts[1])
    except ValueError:
        fail_input([f"--range: expected LOW:HIGH, e.g. 0.5:1.5 (got {text!r})"])
    if not (math.isfinite(lo) and math.isfinite(hi)) or not lo < hi:
        fail_input([f"--range: expected finite LOW < HIGH (got {text!r})"])
    return lo, hi


def sensitivity(
    file: ConfigPath,
    parameter: Annotated[
        list[str] | None,
        typer.Option(
            "--parameter",
            "-p",
            metavar="NAME",
            help="inertia, stiffness, damping (absorber), frequency, host-damping (host mode), "
            "temperature. Once: a sweep; twice: a map.",
            show_default=False,
        ),
    ] = None,
    range_: Annotated[
        list[str] | None,
        typer.Option(
            "--range",
            "-r",
            metavar="LOW:HIGH",
            help="LOW:HIGH factors on the designed value (one per --parameter, or one for "
            "all). Default 0.5:1.5.",
            show_default=False,
        ),
    ] = None,
    points: Annotated[
        int | None,
        typer.Option(
            "--points",
            "-n",
            help="Points per parameter (default 101; maps 41).",
            min=2,
            metavar="N",
        ),
    ] = None,
    monte_carlo: Annotated[
        int | None,
        typer.Option(
            "--monte-carlo",
            metavar="N",
            help="Samples of a Monte Carlo run with the distributions of [sensitivity.scatter].",
            min=1,
        ),
    ] = None,
    seed: Annotated[int, typer.Option("--seed", help="Monte Carlo random seed.", min=0)] = 0,
    threshold: Annotated[
        float | None,
        typer.Option(
            "--threshold",
            help="Attenuation threshold [dB] (default: sensitivity.threshold_db, else 15).",
        ),
    ] = None,
    mode: Annotated[
        int | None,
        typer.Option("--mode", help="Torsional mode studied (default: the first absorber's)."),
    ] = None,
    absorber: Annotated[
        str | None,
        typer.Option(
            "--absorber", help="Absorber perturbed (default: every absorber tuned to the mode)."
        ),
    ] = None,
    jobs: Annotated[
        int,
        typer.Option(
            "--jobs",
            "-j",
            help="Workers (0: the machine's cores, at most 4); runs of >= 65,536 designs use "
            "worker processes, shorter ones threads.",
        ),
    ] = 0,
    format: FormatOption = OutputFormat.table,
    out: OutOption = None,
    plot_format: Annotated[
        PlotFormat, typer.Option("--plot-format", help="Format of the plot written with --out.")
    ] = PlotFormat.png,
) -> None:
    """Mistuning of a designed absorber: how its attenuation changes when one or two
    parameters change (a sweep, a map), or over scattered wheelsets (Monte Carlo).

    Both metrics: the band-peak attenuation (physics.md §2) and the attenuation at the
    resonance frequency of the wheelset without absorber (seed Figure 8).
    """
    import numpy as np

    from dvatool.design.run import run_design
    from dvatool.sensitivity import study as se

    config = load_or_exit(file)
    name = str(file)
    parameters = parameter or []
    if monte_carlo is None and not parameters:
        fail_input(["give --parameter (a sweep; twice: a map) or --monte-carlo N"])
    if monte_carlo is not None and parameters:
        fail_input(
            ["--monte-carlo takes its parameters from [sensitivity.scatter], not --parameter"]
        )
    if len(parameters) > 2:
        fail_input([f"at most two --parameter (got {len(parameters)})"])
    ranges = range_ or []
    if ranges and len(ranges) not in (1, len(parameters)):
        fail_input([f"give one --range, or one per --parameter (got {len(ranges)})"])
    if monte_carlo is not None and (ranges or points is not None):
        fail_input(["--range and --points are for sweeps and maps, not --monte-carlo"])
    try:
        params = [se.parameter(p) for p in parameters]
    except se.SensitivityError as exc:
        fail_input([f"--parameter: {exc}"])
    spec = config.sensitivity
    threshold_db = threshold if threshold is not None else (spec.threshold_db if spec else 15.0)
    if not math.isfinite(threshold_db):
        fail_input([f"--threshold: expected a finite number (got {threshold_db})"])
    workers = jobs if jobs > 0 else se.default_workers()

    has_ring = any(getattr(a, "ring", None) is not None for a in config.absorbers)
    if has_ring:
        from dvatool.cli.ring import _library

        library = _library(config, [], name)
        try:
            study, rings = guarded(
                lambda: se.ring_study(config, library, mode, absorber, name), name
            )
        except se.SensitivityError as exc:
            fail_input([f"{name}: {exc}"])
        for w in rings.warnings:
            warn(f"{name}: {w}")
        info(f"{name}: studies the {study.note}")
    else:
        result = guarded(lambda: run_design(config, name), name)
        for w in result.warnings:
            warn(f"{name}: {w}")
        try:
            study = se.make_study(result.model, result.station, result.absorbers, mode, absorber)
        except se.SensitivityError as exc:
            fail_input([f"{name}: {exc}"])

    if monte_carlo is None:
        n_points = points if points is not None else (101 if len(params) == 1 else 41)
        values = []
        for i, p in enumerate(params):
            text = ranges[i if len(ranges) > 1 else 0] if ranges else None
            lo, hi = _parse_range(text) if text else DEFAULT_RANGES[p.relative]
            grid = np.linspace(lo, hi, n_points)
            x0 = 1.0 if p.relative else se.nominal_value(study, p)
            if lo < x0 < hi:  # the design point itself is always a point
                near = int(np.argmin(np.abs(grid - x0)))
                if abs(grid[near] - x0) < 1e-9 * max(1.0, abs(x0)):
                    grid[near] = x0
                else:
                    grid = np.sort(np.append(grid, x0))
            values.append(grid)
        bar = _ProgressBar(int(np.prod([v.size for v in values])), "sensitivity")
        try:
            sw = se.sweep(
                study, params, values, threshold_db=threshold_db, workers=workers, progress=bar
            )
        except se.SensitivityError as exc:
            fail_input([f"{name}: {exc}"])
        finally:
            bar.close()
        info(
            f"{sw.metrics.peak_attenuation_db.size} designs in {sw.seconds:.2f} s "
            f"({workers} worker{'s' if workers > 1 else ''})"
        )
        from dvatool.sensitivity.report import SweepReport

        report = SweepReport(sw, console=format is OutputFormat.table)
        if out is not None:
            _write(out, SweepReport(sw), sw, plot_format, "map" if len(params) == 2 else "sweep")
        output(report, format)
        return

    distributions = se.scatter_distributions(spec.scatter if spec else None)
    bar = _ProgressBar(monte_carlo, "Monte Carlo")
    try:
        mc = se.monte_carlo(
            study,
            distributions,
            monte_carlo,
            seed=seed,
            threshold_db=threshold_db,
            workers=workers,
            progress=bar,
        )
    except se.SensitivityError as exc:
        fail_input([f"{name}: sensitivity.scatter: {exc}"])
    finally:
        bar.close()
    info(
        f"{mc.samples} designs in {mc.seconds:.2f} s ({mc.samples / mc.seconds:,.0f} designs/s, "
        f"{workers} worker{'s' if workers > 1 else ''})"
    )
    from dvatool.sensitivity.report import MonteCarloReport

    if out is not None:
        _write(out, MonteCarloReport(mc), mc, plot_format, "histogram")
    output(MonteCarloReport(mc, console=format is OutputFormat.table), format)
    from dvatool.cli.verdicts import check_criteria
    from dvatool.criteria import figures_of

    check_criteria(config, figures_of("monte-carlo", mc), name)


def _write(out: Path, report, result, plot_format: PlotFormat, kind: str) -> None:
    """sensitivity.json, one CSV per table and the plot, each written atomically."""
    from dvatool.cli.common import write_result_files
    from dvatool.io.files import atomic_write_bytes, figure_bytes
    from dvatool.sensitivity.plots import plot_histogram, plot_map, plot_sweep

    written = write_result_files(out, report, "sensitivity")
    plot = {"sweep": plot_sweep, "map": plot_map, "histogram": plot_histogram}[kind]
    path = out / f"{kind}.{plot_format.value}"
    atomic_write_bytes(path, figure_bytes(plot(result), plot_format.value))
    written.append(path)
    info("wrote " + ", ".join(str(p) for p in written))
