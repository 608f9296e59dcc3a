"""``dvatool sensitivity``: mistuning sweeps, maps and Monte Carlo robustness."""

from __future__ import annotations

import math
import threading
import time
from typing import TYPE_CHECKING, Annotated, Any

import typer

from dvatool.cli.common import (
    ConfigPath,
    FormatOption,
    OutOption,
    PlotFormat,
    PlotFormatOption,
    StrictOption,
    fail_input,
    guarded,
    info,
    load_or_exit,
    output,
    run_or_exit,
    stderr_console,
    write_files,
)
from dvatool.io.render import OutputFormat

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.sensitivity.run import MonteCarlo, Sweep
    from dvatool.sensitivity.study import Parameter, Study


class _ProgressBar:
    """A rich progress bar on stderr, shown only on a terminal and only once the run is
    projected to last more than about a second."""

    def __init__(self, total: int, label: str) -> None:
        self.total = total
        self.label = label
        self.done = 0
        self.start = time.perf_counter()
        self.enabled = stderr_console().is_terminal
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

                self.bar = Progress(console=stderr_console(), transient=True)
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
    plot_format: PlotFormatOption = PlotFormat.png,
    strict: StrictOption = False,
) -> None:
    """Mistuning of a designed absorber: how its attenuation changes when one or two
    parameters change (a sweep, a map), or over scattered wheelsets (Monte Carlo).

    Both metrics: the band-peak attenuation (physics.md §2) and the attenuation at the
    resonance frequency of the wheelset without absorber (seed Figure 8).
    """
    from dvatool.sensitivity.report import MonteCarloReport, SweepReport
    from dvatool.sensitivity.run import default_workers

    config = load_or_exit(file, strict=strict)
    name = str(file)
    params = _parameters(parameter or [], range_ or [], points, monte_carlo)
    spec = config.sensitivity
    threshold_db = threshold if threshold is not None else (spec.threshold_db if spec else 15.0)
    if not math.isfinite(threshold_db):
        fail_input([f"--threshold: expected a finite number (got {threshold_db})"])
    workers = jobs if jobs > 0 else default_workers()
    studies, upstream = _study(config, name, mode, absorber)  # the evaluation's (report, batch)
    if monte_carlo is None:
        ranges = [_parse_range(text) if text else None for text in range_ or []]
        result = _sweep(studies, params, ranges, points, threshold_db, workers, name)
        report = SweepReport(result, console=format is OutputFormat.table)
    else:
        scatter = spec.scatter if spec else None
        result = _monte_carlo(studies, scatter, monte_carlo, seed, threshold_db, workers, name)
        report = MonteCarloReport(result, console=format is OutputFormat.table)
    if out is not None:  # the file writers (and matplotlib) only when files are asked for
        from dvatool.io.files import OutputOptions
        from dvatool.sensitivity.outputs import outputs

        write_files(out, outputs(result, OutputOptions(plot_format=plot_format.value)))
    output(report, format, config=config)
    if monte_carlo is not None:
        from dvatool.cli.verdicts import check_criteria
        from dvatool.criteria import merged_figures
        from dvatool.sensitivity.analysis import monte_carlo_figures

        # the design's (or the ring's) figures too: both ran here, as in dvatool batch
        check_criteria(config, merged_figures(upstream, monte_carlo_figures(result)), name)


def _parameters(
    names: list[str], ranges: list[str], points: int | None, monte_carlo: int | None
) -> list[Parameter]:
    """The swept parameters, after the checks of the options' combination (exit 2)."""
    from dvatool.sensitivity.study import SensitivityError, parameter

    if monte_carlo is None and not names:
        fail_input(["give --parameter (a sweep; twice: a map) or --monte-carlo N"])
    if monte_carlo is not None and names:
        fail_input(
            ["--monte-carlo takes its parameters from [sensitivity.scatter], not --parameter"]
        )
    if len(names) > 2:
        fail_input([f"at most two --parameter (got {len(names)})"])
    if ranges and len(ranges) not in (1, len(names)):
        fail_input([f"give one --range, or one per --parameter (got {len(ranges)})"])
    if monte_carlo is not None and (ranges or points is not None):
        fail_input(["--range and --points are for sweeps and maps, not --monte-carlo"])
    try:
        return [parameter(p) for p in names]
    except SensitivityError as exc:
        fail_input([f"--parameter: {exc}"])


def _study(
    config: Config, name: str, mode: int | None, absorber: str | None
) -> tuple[tuple[Study, ...], dict[str, Any]]:
    """The studies (one per response station) of the config's realised rings (with
    [absorbers.ring]) or of its design: the evaluation's ``studies``, as ``dvatool report``
    and ``batch`` study it; and the ``[criteria]`` figures of that ring or design."""
    from dvatool.evaluation import Evaluation
    from dvatool.io.problems import ConfigError
    from dvatool.ring.schema import has_rings

    seed = {}
    if has_rings(config):
        from dvatool.cli.materials import _library

        seed["materials"] = _library(config, [], name)
    ev = Evaluation(config, name, seed=seed)
    upstream = "ring" if has_rings(config) else "design"
    run_or_exit(ev, upstream)
    try:
        studies = guarded(lambda: ev.result("studies", mode=mode, absorber=absorber), name)
    except ConfigError as exc:  # pragma: no cover - guarded exits
        fail_input(exc.lines())
    if upstream == "ring":
        info(f"{name}: studies the {studies[0].note}")
    if len(studies) > 1:
        stations = ", ".join(st.station for st in studies)
        info(f"{name}: at the worst of the response stations {stations}, design by design")
    return studies, ev.figures([upstream])


def _sweep(
    studies: tuple[Study, ...],
    params: list[Parameter],
    ranges: list[tuple[float, float] | None],
    points: int | None,
    threshold_db: float,
    workers: int,
    name: str,
) -> Sweep:
    """The sweep (one parameter) or map (two) around the design point, with a progress bar."""
    import numpy as np

    from dvatool.sensitivity.run import sweep, sweep_grids
    from dvatool.sensitivity.stations import run_per_station
    from dvatool.sensitivity.study import SensitivityError

    values = sweep_grids(studies[0], params, ranges, points)
    size = int(np.prod([v.size for v in values]))
    bar = _ProgressBar(size * len(studies), "sensitivity")
    try:
        sw = run_per_station(
            studies,
            lambda st: sweep(
                st, params, values, threshold_db=threshold_db, workers=workers, progress=bar
            ),
        )
    except SensitivityError as exc:
        fail_input([f"{name}: {exc}"])
    finally:
        bar.close()
    info(
        f"{sw.metrics.peak_attenuation_db.size * len(studies)} designs in {sw.seconds:.2f} s "
        f"({workers} worker{'s' if workers > 1 else ''})"
    )
    return sw


def _monte_carlo(
    studies: tuple[Study, ...],
    scatter: object,
    samples: int,
    seed: int,
    threshold_db: float,
    workers: int,
    name: str,
) -> MonteCarlo:
    """The Monte Carlo run over the distributions of [sensitivity.scatter], with a progress
    bar."""
    from dvatool.sensitivity.run import monte_carlo
    from dvatool.sensitivity.stations import run_per_station
    from dvatool.sensitivity.study import SensitivityError, scatter_distributions

    distributions = scatter_distributions(scatter)
    bar = _ProgressBar(samples * len(studies), "Monte Carlo")
    try:
        mc = run_per_station(
            studies,
            lambda st: monte_carlo(
                st,
                distributions,
                samples,
                seed=seed,
                threshold_db=threshold_db,
                workers=workers,
                progress=bar,
            ),
        )
    except SensitivityError as exc:
        fail_input([f"{name}: sensitivity.scatter: {exc}"])
    finally:
        bar.close()
    per = f" ({mc.samples} samples x {len(studies)} response stations)" if len(studies) > 1 else ""
    info(
        f"{mc.samples * len(studies)} designs{per} in {mc.seconds:.2f} s "
        f"({mc.samples * len(studies) / mc.seconds:,.0f} designs/s, "
        f"{workers} worker{'s' if workers > 1 else ''})"
    )
    return mc
