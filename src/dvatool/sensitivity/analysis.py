"""The sensitivity analyses: the studied design (the realised rings, or the design), the
absorber-inertia sweep of seed Figure 8 (a report section) and the Monte Carlo of
``[sensitivity.scatter]`` (``dvatool batch`` runs it; figures ``yield`` and
``worst_case_attenuation_db[mode]``)."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from dvatool.analysis import Analysis
from dvatool.sensitivity.schema import has_scatter

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.evaluation import Evaluation
    from dvatool.io.blocks import Block
    from dvatool.io.files import OutputOptions
    from dvatool.sensitivity.run import MonteCarlo, Sweep
    from dvatool.sensitivity.study import Study

FIGURE8_RANGE = (0.5, 1.5)  # dvatool sensitivity --parameter inertia: --range default
DEFAULT_THRESHOLD_DB = 15.0  # dvatool sensitivity --threshold default without [sensitivity]


def _as_input_error(run: Callable[..., Any]) -> Callable[..., Any]:
    """A study's own error (``SensitivityError``: a mode no absorber targets, multi-ring
    absorbers) is a ``ConfigError`` of the file, one line under ``sensitivity``."""

    @functools.wraps(run)
    def wrapped(ev: Evaluation, **options: Any) -> Any:
        from dvatool.io.problems import ConfigError, Problem
        from dvatool.sensitivity.study import SensitivityError

        try:
            return run(ev, **options)
        except SensitivityError as exc:
            raise ConfigError(ev.file, [Problem("sensitivity", str(exc))]) from None

    return wrapped


def threshold_db(config: Config) -> float:
    """``[sensitivity] threshold_db``, else the command's default 15 dB. [dB]"""
    spec = config.sensitivity
    return spec.threshold_db if spec is not None else DEFAULT_THRESHOLD_DB


@_as_input_error
def _studies(
    ev: Evaluation, mode: int | None = None, absorber: str | None = None
) -> tuple[Study, ...]:
    """The studies of ``dvatool sensitivity``, one per response station (``ev.stations``): the
    realised rings (``[absorbers.ring]``) at their design temperature, or the design;
    ``mode`` and ``absorber`` as its ``--mode`` and ``--absorber``."""
    from dvatool.ring.schema import has_rings
    from dvatool.sensitivity import study as se

    if has_rings(ev.config):
        rings = ev.result("ring")
        return tuple(
            se.ring_study(
                ev.config, ev.materials, mode, absorber, file=ev.file, rings=rings, station=s
            )[0]
            for s in ev.stations
        )
    d = ev.design
    return tuple(se.make_study(d.model, s, d.absorbers, mode, absorber) for s in ev.stations)


def _study(ev: Evaluation, mode: int | None = None, absorber: str | None = None) -> Study:
    """The study at the first response station (the others: ``studies``)."""
    return ev.result("studies", mode=mode, absorber=absorber)[0]


@_as_input_error
def _inertia_sweep(ev: Evaluation) -> Sweep:
    """``dvatool sensitivity FILE --parameter inertia`` (seed Figure 8), at the worst response
    station design by design."""
    from dvatool.sensitivity.run import sweep, sweep_grids
    from dvatool.sensitivity.stations import run_per_station
    from dvatool.sensitivity.study import parameter

    studies = ev.result("studies")
    p = parameter("inertia")
    values = sweep_grids(studies[0], [p], [FIGURE8_RANGE])
    return run_per_station(
        studies, lambda st: sweep(st, [p], values, threshold_db=threshold_db(ev.config))
    )


@_as_input_error
def _monte_carlo(ev: Evaluation) -> MonteCarlo:
    """``dvatool sensitivity FILE --monte-carlo N --seed S`` with ``N``, ``S`` of
    ``[sensitivity]`` (``samples``, ``seed``), at the worst response station design by
    design."""
    from dvatool.sensitivity import study as se
    from dvatool.sensitivity.run import monte_carlo
    from dvatool.sensitivity.stations import run_per_station

    spec = ev.config.sensitivity
    return run_per_station(
        ev.result("studies"),
        lambda st: monte_carlo(
            st,
            se.scatter_distributions(spec.scatter),
            spec.samples,
            seed=spec.seed,
            threshold_db=spec.threshold_db,
            workers=1,
        ),
    )


def monte_carlo_figures(result: MonteCarlo) -> dict[str, float | str]:
    """Figures of a Monte Carlo run: ``yield`` = P(band-peak attenuation >= threshold) [-] and
    ``worst_case_attenuation_db[mode]``, its 1st percentile over the scattered designs [dB], of
    the studied mode. Every other targeted mode's ``worst_case_attenuation_db[mode]`` is a
    string saying why it has no value (the run studies one mode): a limit on it is "not
    evaluated", never dropped (a ring's worst case of that mode, if any, replaces it)."""
    from dvatool.criteria import figure_name

    mode = result.study.mode
    out: dict[str, float | str] = {
        "yield": float(result.yield_("peak_attenuation_db")),
        figure_name("worst_case_attenuation_db", mode): float(
            result.percentiles("peak_attenuation_db", (1,))["1"]
        ),
    }
    for other in sorted({a.mode for a in result.study.absorbers} - {mode}):
        out[figure_name("worst_case_attenuation_db", other)] = (
            f"the Monte Carlo studies mode {mode} only (dvatool sensitivity FILE "
            f"--monte-carlo N --mode {other} studies mode {other})"
        )
    return out


def _sweep_report(result: Sweep, ev: Evaluation) -> Any:
    from dvatool.sensitivity.report import SweepReport

    return SweepReport(result)


def _mc_report(result: MonteCarlo, ev: Evaluation) -> Any:
    from dvatool.sensitivity.report import MonteCarloReport

    return MonteCarloReport(result)


def _outputs(result: Any, options: OutputOptions, ev: Evaluation) -> dict[str, bytes]:
    from dvatool.sensitivity.outputs import outputs

    return outputs(result, options)


def _sweep_section(ev: Evaluation, sw: Sweep) -> list[Block]:
    """``dvatool sensitivity FILE --parameter inertia``: seed Figure 8."""
    from dvatool.io.blocks import figure, tables
    from dvatool.sensitivity.plots import plot_sweep

    report = _sweep_report(sw, ev)
    blocks: list[Block] = [*tables(report, "sensitivity")]
    design = sw.design
    blocks.append(
        figure(
            plot_sweep,
            sw,
            "sensitivity-inertia",
            f"Attenuation of mode {sw.study.mode} vs the change of the absorber inertia",
            "Analogue of seed Figure 8: attenuation [dB] vs the change of the absorber's "
            f"inertia J_a [%] (stiffness and damping as designed), at the resonance without "
            f"absorber and at the band peak, threshold {sw.threshold_db:g} dB; design point "
            f"{float(design.peak_attenuation_db[0]):.2f} dB band peak, "
            f"{float(design.resonance_attenuation_db[0]):.2f} dB at resonance"
            + (f", at the worst of {', '.join(sw.by_station)}." if sw.by_station else "."),
        )
    )
    return blocks


def _mc_section(ev: Evaluation, mc: MonteCarlo) -> list[Block]:
    """``dvatool sensitivity --monte-carlo`` with ``[sensitivity]`` samples and seed."""
    from dvatool.io.blocks import figure, tables
    from dvatool.sensitivity.plots import plot_histogram

    blocks: list[Block] = [*tables(_mc_report(mc, ev), "monte-carlo")]
    blocks.append(
        figure(
            plot_histogram,
            mc,
            "monte-carlo-histogram",
            f"Distribution of the attenuation of mode {mc.study.mode} over scattered designs",
            f"Histogram of the attenuation [dB] over {mc.samples} designs drawn from "
            f"[sensitivity.scatter] (seed {mc.seed}); yield P(band peak >= "
            f"{mc.threshold_db:g} dB) = {mc.yield_():.4f}.",
        )
    )
    return blocks


def _has_absorbers(config: Config) -> bool:
    return bool(config.absorbers)


def _no_warnings(result: Any) -> list[str]:
    return []


ANALYSES = (
    Analysis("studies", "", _studies, applies=_has_absorbers, warnings=_no_warnings),
    Analysis("study", "", _study, applies=_has_absorbers, warnings=_no_warnings),
    Analysis(
        "sensitivity",
        "Mistuning: absorber inertia (seed Figure 8)",
        _inertia_sweep,
        applies=_has_absorbers,
        absent="no [[absorbers]]",
        report=_sweep_report,
        outputs=_outputs,
        section=_sweep_section,
    ),
    Analysis(
        "monte-carlo",
        "Fleet scatter: Monte Carlo",
        _monte_carlo,
        applies=has_scatter,
        absent="no [sensitivity.scatter]",
        report=_mc_report,
        outputs=_outputs,
        figures=monte_carlo_figures,
        warnings=_no_warnings,
        section=_mc_section,
        batch=True,
    ),
)
