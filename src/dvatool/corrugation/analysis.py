"""``dvatool corrugation``'s analysis: growth rate (seed Figure 10) and months between
grindings (Figure 11), with the design's absorbers."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from dvatool.analysis import Analysis
from dvatool.criteria import Criterion
from dvatool.units import MASS, USER_LIMIT, Quantity

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.corrugation.run import CorrugationResult
    from dvatool.evaluation import Evaluation
    from dvatool.io.blocks import Block
    from dvatool.io.files import OutputOptions

INERTIA_RATIOS = (0.0, 0.05, 11)  # dvatool corrugation --inertia-ratio default (LO:HI:N)


def _run(
    ev: Evaluation, frequency_hz: Any = None, inertia_ratios: Any = None, speeds: Any = None
) -> CorrugationResult:
    """``frequency_hz`` [Hz], ``inertia_ratios`` [-] and ``speeds`` [m/s] as ``--frequency``,
    ``--inertia-ratio`` and ``--speeds`` (None: the command's defaults, no speed envelope)."""
    import numpy as np

    from dvatool.corrugation.run import ring_masses_of, run_corrugation
    from dvatool.ring.schema import has_rings

    ratios = np.linspace(*INERTIA_RATIOS) if inertia_ratios is None else inertia_ratios
    extra = {} if frequency_hz is None else {"frequency_hz": frequency_hz}
    # realised rings move with the axle: their mass and diametral inertia load the wheel
    rings = ring_masses_of(ev.result("ring")) if has_rings(ev.config) else None
    return run_corrugation(
        ev.config,
        ev.file,
        inertia_ratios=ratios,
        design=ev.design,
        speeds=speeds,
        ring_masses=rings,
        **extra,
    )


def _figures(result: CorrugationResult) -> dict[str, float]:
    """``absorber_mass`` [kg]: the rings' mass moving with the axle (with realised rings)."""
    rings = result.model.ring_masses
    return {"absorber_mass": sum(m for m, _ in rings.values())} if rings else {}


def _report(result: CorrugationResult, ev: Evaluation) -> Any:
    from dvatool.corrugation.report import CorrugationReport

    return CorrugationReport(result)


def _outputs(result: CorrugationResult, options: OutputOptions, ev: Evaluation) -> dict[str, bytes]:
    from dvatool.corrugation.outputs import outputs

    return outputs(result, options)


def _applies(config: Config) -> bool:
    from dvatool.corrugation.schema import REQUIRED_SECTIONS

    return all(getattr(config, s) is not None for s in REQUIRED_SECTIONS)


def _absent(config: Config) -> str:
    from dvatool.corrugation.schema import REQUIRED_SECTIONS

    missing = [f"[{s}]" for s in REQUIRED_SECTIONS if getattr(config, s) is None]
    return "needs " + ", ".join(missing)


def _section(ev: Evaluation, result: CorrugationResult) -> list[Block]:
    """Growth rate (seed Figure 10) and grinding interval (Figure 11)."""
    from dvatool.corrugation.plots import plot_grinding, plot_growth
    from dvatool.io.blocks import figure, tables

    months = (
        f"{result.without.months:.3g} months between grindings without absorbers, "
        f"{result.with_absorbers.months:.3g} with"
    )
    return [
        *tables(_report(result, ev), "corrugation"),
        figure(
            plot_growth,
            result,
            "corrugation-growth",
            "Corrugation growth rate vs frequency and wavelength",
            "Analogue of seed Figure 10: growth rate Re G per wheel passage vs frequency [Hz] "
            "and wavelength [m], without and with the absorbers.",
        ),
        figure(
            plot_grinding,
            result,
            "corrugation-grinding",
            "Months between grindings vs inertia ratio",
            f"Analogue of seed Figure 11: months between grindings vs the absorbers' inertia "
            f"ratio λ (absorbers redesigned by equal peak at each λ); {months}.",
        ),
    ]


ANALYSES = (
    Analysis(
        "corrugation",
        "Corrugation growth and grinding interval",
        _run,
        applies=_applies,
        absent=_absent,
        report=_report,
        outputs=_outputs,
        figures=_figures,
        section=_section,
        criteria=(
            Criterion(
                "max_absorber_mass",
                "absorber_mass",
                "max",
                "kg",
                "corrugation",
                quantity=Quantity(MASS, unchecked=USER_LIMIT),
            ),
        ),
    ),
)
