"""``dvatool identify``'s analysis: host modes and fitted absorbers from the measurements, in
``dvatool batch`` (its files) and ``dvatool report`` (a section), for every config with a
measurement of the bare wheelset (docs/measurements.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from dvatool.analysis import Analysis

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.evaluation import Evaluation
    from dvatool.identify.run import IdentifyResult
    from dvatool.io.blocks import Block
    from dvatool.io.files import OutputOptions


def _run(ev: Evaluation, **options: Any) -> IdentifyResult:
    """``options``: ``modes``, ``band`` and ``strict`` of
    :func:`~dvatool.identify.run.run_identify` (``dvatool identify --modes``, ``--band``,
    ``--strict``); the measurements as the evaluation read them."""
    from dvatool.identify.run import run_identify

    return run_identify(ev.config, ev.file, measured=ev.result("measurements"), **options)


def _applies(config: Config) -> bool:
    return any(not m.absorbers for m in config.measurements)


def _absent(config: Config) -> str:
    if not config.measurements:
        return "no [[measurements]]"
    return "no measurement of the bare wheelset (absorbers = []) to identify the host from"


def _report(result: IdentifyResult, ev: Evaluation) -> Any:
    from dvatool.identify.report import IdentifyReport

    return IdentifyReport(result)


def _outputs(result: IdentifyResult, options: OutputOptions, ev: Evaluation) -> dict[str, bytes]:
    from dvatool.identify.outputs import outputs

    return outputs(result, options)


def _section(ev: Evaluation, result: IdentifyResult) -> list[Block]:
    """The identified modes, absorbers and fit quality; the fit and the stabilisation diagram."""
    from dvatool.identify.plots import plot_fit, plot_stabilisation
    from dvatool.io.blocks import figure, tables

    return [
        *tables(_report(result, ev), "identify"),
        figure(
            plot_fit,
            result,
            "identify-fit",
            "Measured and identified driving-point receptance",
            "Each measurement (solid) and the identified model (dashed without, dash-dotted with "
            "absorbers), rolling-direction receptance [dB re 1 m/N] and phase [deg]; the "
            "identified modes marked.",
        ),
        figure(
            plot_stabilisation,
            result,
            "identify-stabilisation",
            "Stabilisation diagram",
            "LSCF poles of the measurement without absorber by model order: stable poles "
            "(frequency within 1 %, damping within 25 % of the previous order) filled; the "
            "identified modes dashed; the measured |R| behind.",
        ),
    ]


ANALYSES = (
    Analysis(
        "identify",
        "Identification from the measurements",
        _run,
        applies=_applies,
        absent=_absent,
        report=_report,
        outputs=_outputs,
        section=_section,
        batch=True,
        needs_model=False,
    ),
)
