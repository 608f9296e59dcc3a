"""The sections of a design report: a registry, and the blocks a section is made of.

A :class:`Section` says whether it applies to a config and builds its blocks from the result
records of one feature, asked of :class:`~dvatool.report.analyses.Analyses` (which runs the
feature's own ``run`` once). Its tables are the feature's own ``tables()`` (the same rows,
headers and printed precision as the command's table), its figures the feature's own plots. A
new section is a function and one :func:`register_section` call::

    def _placement(analyses: Analyses) -> list[Block]:
        result = analyses.get("placement", lambda: run_placement(analyses.config, analyses.file))
        return [*tables(PlacementReport(result), "placement"), figure(plot_placement, result, ...)]

    register_section(Section("placement", "Placement", lambda c: c.placement is not None,
                             _placement, absent="no [placement] section"), after="design")
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from markupsafe import Markup

from dvatool.io.render import Table, _cell
from dvatool.report.analyses import Analyses, has_rings, has_scatter
from dvatool.report.svg import figure_svg, inline_svg

if TYPE_CHECKING:
    from dvatool.config import Config

COLLAPSE_ROWS = 25  # longer tables are folded (<details>) under their title and notes

# --------------------------------------------------------------------------------------------
# Blocks
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HtmlTable:
    """A table as printed: header cells, cell texts, which columns are numbers, notes."""

    id: str
    title: str
    headers: list[str]
    numeric: list[bool]
    rows: list[list[str]]
    notes: list[str] = field(default_factory=list)
    collapsed: bool = False
    kind: str = "table"


@dataclass(frozen=True)
class HtmlFigure:
    """A figure: its inline SVG, accessible title and caption (numbered when rendered)."""

    id: str
    title: str
    caption: str
    svg: Markup
    kind: str = "figure"


@dataclass(frozen=True)
class Paragraph:
    text: str
    kind: str = "paragraph"


@dataclass(frozen=True)
class Facts:
    """A short list of ``label: value`` lines."""

    items: list[tuple[str, str]]
    kind: str = "facts"


@dataclass(frozen=True)
class Items:
    """A bulleted list (warnings, verdict messages)."""

    title: str
    items: list[str]
    css: str = ""
    kind: str = "items"


@dataclass(frozen=True)
class Source:
    """A block of source text, already highlighted (escaped markup)."""

    title: str
    markup: Markup
    kind: str = "source"


Block = HtmlTable | HtmlFigure | Paragraph | Facts | Items | Source


def html_table(table: Table, id: str, *, collapse: int = COLLAPSE_ROWS) -> HtmlTable:
    """A feature's :class:`~dvatool.io.render.Table`, cells formatted as on the console."""
    return HtmlTable(
        id=id,
        title=table.title,
        headers=[c.header for c in table.columns],
        numeric=[c.fmt != "s" for c in table.columns],
        rows=[[_cell(row.get(c.key), c.fmt) for c in table.columns] for row in table.rows],
        notes=list(table.notes),
        collapsed=len(table.rows) > collapse,
    )


def tables(report: Any, prefix: str, *, skip: Sequence[str] = ()) -> list[HtmlTable]:
    """Every table of a feature's report object (its ``tables()``), ids ``<prefix>-<name>``."""
    return [
        html_table(t, f"{prefix}-{t.name or i}")
        for i, t in enumerate(report.tables())
        if t.name not in skip
    ]


_PYPLOT = threading.Lock()  # pyplot keeps global state: one figure at a time per process


def figure(
    plot: Callable[[Any], Any], record: Any, name: str, title: str, caption: str
) -> HtmlFigure:
    """``plot(record)`` (a feature's plot function and the record it draws), inlined as SVG;
    id ``fig-<name>``. Drawn under a lock: a Dask worker may run several configs in threads."""
    id = f"fig-{name}"
    with _PYPLOT:
        svg = figure_svg(plot(record))
    return HtmlFigure(id, title, caption, inline_svg(svg, prefix=f"{id}-", title=title))


# --------------------------------------------------------------------------------------------
# The registry
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Section:
    """A report section.

    name : its anchor in the page (``#design``).
    applies : whether a config has this analysis at all.
    build : its blocks, from the results that ``analyses`` runs (once) for it.
    absent : why a config without it has none (listed in the summary): a text, or a function
        of the config giving it.
    """

    name: str
    title: str
    applies: Callable[[Config], bool]
    build: Callable[[Analyses], list[Block]]
    absent: str | Callable[[Config], str] = ""

    def why_absent(self, config: Config) -> str:
        return self.absent(config) if callable(self.absent) else self.absent


SECTIONS: dict[str, Section] = {}


def register_section(
    section: Section, *, after: str | None = None, before: str | None = None
) -> None:
    """Add a section at the end, or right after ``after`` / right before ``before`` (section
    names); a section of the same name is replaced."""
    items = [(k, v) for k, v in SECTIONS.items() if k != section.name]
    names = [k for k, _ in items]
    if after in names:
        at = names.index(after) + 1
    elif before in names:
        at = names.index(before)
    else:
        at = len(items)
    items.insert(at, (section.name, section))
    SECTIONS.clear()
    SECTIONS.update(items)


def _always(config: Config) -> bool:
    return True


def _has_absorbers(config: Config) -> bool:
    return bool(config.absorbers)


# --------------------------------------------------------------------------------------------
# Built-in sections (the summary and the inputs live in dvatool.report.summary)
# --------------------------------------------------------------------------------------------


def _modes(analyses: Analyses) -> list[Block]:
    """``dvatool modes`` (its default, the first 6 modes)."""
    from dvatool.design.report import ModesReport
    from dvatool.model.plots import plot_mode_shapes
    from dvatool.model.schema import axle_positions

    model = analyses.design().model
    report = ModesReport(model, count=6)
    positions = axle_positions(analyses.config.wheelset)
    order = sorted(positions, key=positions.get) if positions else list(model.stations)
    return [
        *tables(report, "modes"),
        figure(
            lambda records: plot_mode_shapes(records, order, positions=positions),
            report.records(),
            "modes-shapes",
            "Torsion mode shapes",
            "Amplitude of each mode at every station, stations in axle order (as "
            "`dvatool modes --out` draws it).",
        ),
    ]


def _design(analyses: Analyses) -> list[Block]:
    """``dvatool design``: the absorbers, their optimisation, the attenuation, seed Figure 7."""
    from dvatool.design.plots import plot_optimisation, plot_receptance
    from dvatool.design.report import DesignReport

    result = analyses.design()
    measured = analyses.measurements()
    report: Any = DesignReport(result)
    if measured:
        from dvatool.measurements.attenuation import MeasuredDesignReport

        report = MeasuredDesignReport(report, measured)
    blocks: list[Block] = [*tables(report, "design")]
    att = "; ".join(
        f"mode {m.mode}: "
        + (f"{m.attenuation_db:.2f} dB" if m.attenuation_db is not None else "not given")
        for m in result.modes
    )
    label = "absorbers" if len(result.absorbers) > 1 else "absorber"
    blocks.append(
        figure(
            lambda r: plot_receptance(r, measurements=measured),
            result,
            "design-receptance",
            f"Rolling-direction receptance at {result.station} without and with the {label}",
            "Analogue of seed Figure 7: |R_xx| at the response station in dB re 1 m/N over "
            f"log frequency, without and with the {label}, and a zoom on each targeted mode "
            f"({att})" + ("; the measurements solid, the model dotted." if measured else "."),
        )
    )
    if any(a.optimisation is not None for a in result.absorbers):
        blocks.append(
            figure(
                plot_optimisation,
                result,
                "design-optimisation",
                "Optimised absorbers against their equal-peak start",
                "|R_xx| over each targeted mode's band in dB re 1 m/N: without absorbers, with "
                "the equal-peak designs and with the optimised ones.",
            )
        )
    return blocks


def _ring(analyses: Analyses) -> list[Block]:
    """``dvatool ring``: the rings' dimensions, attenuation at and over temperature."""
    from dvatool.ring.plots import plot_attenuation_vs_temperature, plot_ring_section
    from dvatool.ring.report import RingReport

    result = analyses.rings()
    blocks: list[Block] = [*tables(RingReport(result), "ring")]
    for d in result.designs:
        g = d.ring.geometry
        blocks.append(
            figure(
                plot_ring_section,
                d,
                f"ring-section-{d.absorber.name}",
                f"Cross-section of the ring of {d.absorber.name} on the axle",
                f"{d.absorber.name}: {d.spec.material} layer h = {1e3 * g.layer_thickness:.3f} "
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


def _sensitivity(analyses: Analyses) -> list[Block]:
    """``dvatool sensitivity FILE --parameter inertia``: seed Figure 8."""
    from dvatool.sensitivity.plots import plot_sweep
    from dvatool.sensitivity.report import SweepReport

    sw = analyses.inertia_sweep()
    report = SweepReport(sw)
    blocks: list[Block] = [*tables(report, "sensitivity")]
    design = report.payload()["design"]
    blocks.append(
        figure(
            plot_sweep,
            sw,
            "sensitivity-inertia",
            f"Attenuation of mode {sw.study.mode} vs the change of the absorber inertia",
            "Analogue of seed Figure 8: attenuation [dB] vs the change of the absorber's "
            f"inertia J_a [%] (stiffness and damping as designed), at the resonance without "
            f"absorber and at the band peak, threshold {sw.threshold_db:g} dB; design point "
            f"{design['peak_attenuation_db']:.2f} dB band peak, "
            f"{design['resonance_attenuation_db']:.2f} dB at resonance.",
        )
    )
    return blocks


def _monte_carlo(analyses: Analyses) -> list[Block]:
    """``dvatool sensitivity --monte-carlo`` with ``[sensitivity]`` samples and seed."""
    from dvatool.sensitivity.plots import plot_histogram
    from dvatool.sensitivity.report import MonteCarloReport

    mc = analyses.monte_carlo()
    blocks: list[Block] = [*tables(MonteCarloReport(mc), "monte-carlo")]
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


def _corrugation_applies(config: Config) -> bool:
    from dvatool.corrugation.run import REQUIRED_SECTIONS

    return all(getattr(config, s) is not None for s in REQUIRED_SECTIONS)


def _corrugation(analyses: Analyses) -> list[Block]:
    """``dvatool corrugation``: growth rate (seed Figure 10) and grinding interval (Figure 11)."""
    from dvatool.corrugation.plots import plot_grinding, plot_growth
    from dvatool.corrugation.report import CorrugationReport

    result = analyses.corrugation()
    months = (
        f"{result.without.months:.3g} months between grindings without absorbers, "
        f"{result.with_absorbers.months:.3g} with"
    )
    return [
        *tables(CorrugationReport(result), "corrugation"),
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


def _placement_applies(config: Config) -> bool:
    from dvatool.design.schema import OPTIMISING_METHODS

    return bool(config.absorbers) and not any(
        a.method in OPTIMISING_METHODS for a in config.absorbers
    )


def _placement_absent(config: Config) -> str:
    if not config.absorbers:
        return "no [[absorbers]]"
    return (
        "optimised absorbers: every candidate station re-runs the optimiser; run "
        "`dvatool place` for the study"
    )


def _placement(analyses: Analyses) -> list[Block]:
    """``dvatool place``: every candidate station of every absorber (fixed mass budget)."""
    from dvatool.placement.plots import plot_placement
    from dvatool.placement.report import PlacementReport
    from dvatool.placement.study import run_placement

    result = analyses.get("placement", lambda: run_placement(analyses.config, file=analyses.file))
    return [
        *tables(PlacementReport(result), "placement"),
        figure(
            plot_placement,
            result,
            "placement",
            "Attenuation vs absorber station",
            "Attenuation of every targeted mode [dB] with each absorber at each candidate "
            "station (the others at theirs, each absorber's designed inertia), grouped per "
            "absorber; a star marks the best station, a frame the configured one.",
        ),
    ]


def _simulate_applies(config: Config) -> bool:
    return getattr(config, "rig", None) is not None


def _simulate(analyses: Analyses) -> list[Block]:
    """``dvatool simulate`` (``--absorbers both``, or ``off`` without absorbers): the roller-rig
    runs and the Figure 15 analogues."""
    from dvatool.simulate.plots import (
        plot_creepage_spectrogram,
        plot_phase_plane,
        plot_velocity_spectrum,
    )
    from dvatool.simulate.report import SimulateReport
    from dvatool.simulate.run import first_torsion_frequency, rig_setup, run_cases

    def compute() -> SimulateReport:
        config, file = analyses.config, analyses.file
        setup = rig_setup(config, file)
        cases = run_cases(setup, "both" if setup.absorbers else "off")
        return SimulateReport(config.name or "", setup, cases, wall_time=0.0)

    report = analyses.get("simulate", compute)
    setup, cases = report.setup, report.cases
    f1 = first_torsion_frequency(setup.model)
    s = report.summary()
    labels = " and ".join(c.label for c in cases)
    ratio = (
        f"; peak ratio without/with {s['peak_ratio']:.4g}" if len(cases) > 1 else ""
    )  # one run: no ratio
    return [
        *tables(report, "simulate"),
        figure(
            lambda c: plot_creepage_spectrogram(c, setup),
            cases[0],
            "simulate-spectrogram",
            f"Creepage spectrogram, {cases[0].label}",
            "Analogue of seed Figure 15a: the longitudinal creepage at the shaker's wheel "
            f"({setup.contacts[setup.shaker].station}) over time [s] and frequency [Hz] during "
            f"the sine sweep, {cases[0].label}.",
        ),
        figure(
            lambda cs: plot_phase_plane(cs, setup, f1),
            cases,
            "simulate-phase-plane",
            "Creepage against creep force at the first torsion frequency",
            "Analogue of seed Figure 15b: the creepage-creep force limit cycle at the first "
            f"torsion frequency ({f1:.2f} Hz), {labels}.",
        ),
        figure(
            lambda cs: plot_velocity_spectrum(cs, setup),
            cases,
            "simulate-velocity-spectrum",
            "Spectrum of the wheel's rotational velocity",
            "Analogue of seed Figures 15c-d: amplitude spectrum of the measured wheel's "
            f"rotational velocity, {labels}{ratio}.",
        ),
    ]


def _corrugation_absent(config: Config) -> str:
    from dvatool.corrugation.run import REQUIRED_SECTIONS

    missing = [f"[{s}]" for s in REQUIRED_SECTIONS if getattr(config, s) is None]
    return "needs " + ", ".join(missing)


register_section(Section("modes", "Torsion modes", _always, _modes))
register_section(
    Section(
        "design",
        "Absorbers and attenuation",
        _has_absorbers,
        _design,
        absent="no [[absorbers]]",
    )
)
register_section(
    Section(
        "placement",
        "Absorber placement",
        _placement_applies,
        _placement,
        absent=_placement_absent,
    )
)
register_section(
    Section(
        "ring",
        "Viscoelastic rings",
        has_rings,
        _ring,
        absent="no [absorbers.ring] section",
    )
)
register_section(
    Section(
        "sensitivity",
        "Mistuning: absorber inertia (seed Figure 8)",
        _has_absorbers,
        _sensitivity,
        absent="no [[absorbers]]",
    )
)
register_section(
    Section(
        "monte-carlo",
        "Fleet scatter: Monte Carlo",
        has_scatter,
        _monte_carlo,
        absent="no [sensitivity.scatter]",
    )
)
register_section(
    Section(
        "simulate",
        "Roller rig: time-domain simulation (seed Figure 15)",
        _simulate_applies,
        _simulate,
        absent="no [rig] section",
    )
)
register_section(
    Section(
        "corrugation",
        "Corrugation growth and grinding interval",
        _corrugation_applies,
        _corrugation,
        absent=_corrugation_absent,
    )
)
