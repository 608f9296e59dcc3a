"""``dvatool ring``'s analysis: the rings that realise the absorbers, at and over temperature."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from dvatool.analysis import Analysis
from dvatool.ring.schema import has_rings

if TYPE_CHECKING:
    from dvatool.evaluation import Evaluation
    from dvatool.io.blocks import Block
    from dvatool.io.files import OutputOptions
    from dvatool.ring.records import RingResult


def _run(ev: Evaluation) -> RingResult:
    from dvatool.ring.run import run_rings

    return run_rings(ev.config, ev.materials, ev.file, model=ev.model)


def _report(result: RingResult, ev: Evaluation) -> Any:
    from dvatool.ring.report import RingReport

    return RingReport(result)


def _outputs(result: RingResult, options: OutputOptions, ev: Evaluation) -> dict[str, bytes]:
    from dvatool.ring.outputs import outputs

    return outputs(result, options)


def _figures(result: RingResult) -> dict[str, float | str]:
    from dvatool.ring.outputs import ring_figures

    return ring_figures(result)


def _section(ev: Evaluation, result: RingResult) -> list[Block]:
    """``dvatool ring``: the rings' dimensions, attenuation at and over temperature."""
    from dvatool.io.blocks import figure, tables
    from dvatool.ring.plots import (
        plot_attenuation_vs_temperature,
        plot_ring_section,
        plot_rings_section,
    )

    blocks: list[Block] = [*tables(_report(result, ev), "ring")]
    for d in result.designs:
        material = d.material or d.spec.material  # the chosen elastomer (not "auto")
        if len(d.parts) > 1:
            dims = "; ".join(
                f"{p.name}: h = {1e3 * p.ring.geometry.layer_thickness:.3f} mm, R = "
                f"{1e3 * p.ring.geometry.outer_radius:.2f} mm, L = "
                f"{1e3 * p.ring.geometry.width:.2f} mm"
                for p in d.parts
            )
            blocks.append(
                figure(
                    plot_rings_section,
                    d,
                    f"ring-section-{d.absorber.name}",
                    f"Cross-section of the {len(d.parts)} rings of {d.absorber.name} on the axle",
                    f"{d.absorber.name}: {len(d.parts)} {material} rings side by side ({dims}; "
                    "dimensions in mm).",
                )
            )
            continue
        g = d.ring.geometry
        blocks.append(
            figure(
                plot_ring_section,
                d,
                f"ring-section-{d.absorber.name}",
                f"Cross-section of the ring of {d.absorber.name} on the axle",
                f"{d.absorber.name}: {material} layer h = {1e3 * g.layer_thickness:.3f} "
                f"mm, outer radius R = {1e3 * g.outer_radius:.2f} mm, width L = "
                f"{1e3 * g.width:.2f} mm (dimensions in mm).",
            )
        )
    worst = "; ".join(
        f"{d.absorber.name}: {d.attenuation_db:.2f} dB at {d.spec.temperature:g} °C, worst "
        f"{d.worst_case.attenuation_db:.2f} dB at {d.worst_case.temperature:g} °C"
        for d in result.designs
    )
    blocks.append(
        figure(
            plot_attenuation_vs_temperature,
            result,
            "ring-temperature",
            "Attenuation of the realised rings vs temperature",
            f"Attenuation [dB] of each ring's mode over the service temperature range [°C] "
            f"({worst}).",
        )
    )
    return blocks


ANALYSES = (
    Analysis(
        "ring",
        "Viscoelastic rings",
        _run,
        applies=has_rings,
        absent="no [absorbers.ring] section",
        report=_report,
        outputs=_outputs,
        figures=_figures,
        section=_section,
        batch=True,
    ),
)
