"""Sensitivity figures: the seed Figure 8 analogue, a two-parameter map and the Monte Carlo
histogram. matplotlib is imported lazily (through :mod:`dvatool.io.plotting`); each returns a
Figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dvatool.io.plotting import pyplot_module, shared, wrap_title
from dvatool.sensitivity.report import change_percent
from dvatool.sensitivity.stations import station_label
from dvatool.sensitivity.study import nominal_value

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from dvatool.sensitivity.run import MonteCarlo, Sweep
    from dvatool.sensitivity.study import Parameter, Study


def _axis_label(p: Parameter) -> str:
    if p.relative:
        return f"change of {p.label} [%]"
    return f"{p.label} [{p.unit}]"


def _design_x(p: Parameter, study: Study) -> float:
    """The design point on ``p``'s axis: 0 % change, or the nominal value in ``p.unit``."""
    return 0.0 if p.relative else nominal_value(study, p)


@shared
def plot_sweep(sweep: Sweep) -> Figure:
    """Seed Figure 8 analogue: attenuation [dB] vs the parameter's change [%], both metrics,
    with the threshold as a horizontal line and the design point marked."""
    plt = pyplot_module()
    p = sweep.parameters[0]
    x = change_percent(p, sweep.values[0])
    m = sweep.metrics
    fig, ax = plt.subplots(figsize=(7.5, 4.6), layout="constrained")
    ax.plot(
        x,
        m.resonance_attenuation_db,
        "-",
        color="tab:red",
        lw=1.6,
        label=f"at the resonance without absorber ({sweep.design.resonance_frequency_hz[0]:.1f} Hz)",  # noqa: E501
    )
    ax.plot(x, m.peak_attenuation_db, "--", color="tab:blue", lw=1.6, label="band peak")
    ax.axhline(
        sweep.threshold_db,
        color="0.3",
        lw=1.0,
        ls=":",
        label=f"threshold {sweep.threshold_db:g} dB",
    )
    x0 = _design_x(p, sweep.study)
    ax.plot([x0], sweep.design.resonance_attenuation_db, "o", color="tab:red", ms=5)
    ax.plot([x0], sweep.design.peak_attenuation_db, "o", color="tab:blue", ms=5)
    ax.axvline(x0, color="0.6", lw=0.8, ls="-", alpha=0.6, label="design point")
    ax.set_xlabel(_axis_label(p))
    ax.set_ylabel("attenuation [dB]")
    ax.grid(True, alpha=0.3)
    ax.set_ylim(bottom=min(0.0, float(np.nanmin(m.peak_attenuation_db)) - 1.0))
    ax.legend(loc="lower center", fontsize=8)
    names = ", ".join(sweep.study.absorbers[i].name for i in sweep.study.perturbed)
    ax.set_title(
        wrap_title(
            ax,
            f"Absorber efficiency in non-tuned conditions: mode {sweep.study.mode} "
            f"({names}), response at {station_label(sweep)}",
        ),
        fontsize=10,
    )
    return fig


@shared
def plot_map(sweep: Sweep) -> Figure:
    """Contour maps of both attenuations over two parameters, the threshold contour in bold
    and the design point marked."""
    plt = pyplot_module()
    pa, pb = sweep.parameters
    xa = change_percent(pa, sweep.values[0])
    xb = change_percent(pb, sweep.values[1])
    m = sweep.metrics
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.6), layout="constrained", sharey=True)
    data = [
        (m.peak_attenuation_db, "band-peak attenuation"),
        (m.resonance_attenuation_db, "attenuation at resonance"),
    ]
    lo = float(min(np.nanmin(d) for d, _ in data))
    hi = float(max(np.nanmax(d) for d, _ in data))
    from matplotlib.ticker import MaxNLocator

    levels = MaxNLocator(nbins=20).tick_values(lo, hi)
    for ax, (values, title) in zip(axes, data, strict=True):
        filled = ax.contourf(xb, xa, values, levels=levels, cmap="viridis")
        lines = ax.contour(xb, xa, values, levels=levels[::4], colors="white", linewidths=0.5)
        ax.clabel(lines, fmt="%.0f", fontsize=7)
        if lo < sweep.threshold_db < hi:
            ax.contour(
                xb, xa, values, levels=[sweep.threshold_db], colors="tab:red", linewidths=2.0
            )
        ax.plot(
            [_design_x(pb, sweep.study)],
            [_design_x(pa, sweep.study)],
            "*",
            color="tab:red",
            ms=12,
            mec="white",
        )
        ax.set_xlabel(_axis_label(pb))
        ax.set_title(title, fontsize=10)
    axes[0].set_ylabel(_axis_label(pa))
    cbar = fig.colorbar(filled, ax=axes, shrink=0.9)
    cbar.set_label("attenuation [dB]")
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], color="tab:red", lw=2.0, label=f"threshold {sweep.threshold_db:g} dB"),
        Line2D([], [], marker="*", color="tab:red", ls="", ms=10, label="design point"),
    ]
    axes[1].legend(handles=handles, loc="lower right", fontsize=8)
    fig.suptitle(
        wrap_title(
            fig,
            f"Mode {sweep.study.mode}: attenuation vs {pa.name} and {pb.name} "
            f"(response at {station_label(sweep)})",
        ),
        fontsize=10,
    )
    return fig


@shared
def plot_histogram(result: MonteCarlo, bins: int = 60) -> Figure:
    """Histogram of both attenuations over the Monte Carlo samples, threshold and yield."""
    plt = pyplot_module()
    m = result.metrics
    fig, ax = plt.subplots(figsize=(7.5, 4.6), layout="constrained")
    y_peak = result.yield_("peak_attenuation_db")
    y_res = result.yield_("resonance_attenuation_db")
    ax.hist(
        m.peak_attenuation_db,
        bins=bins,
        density=True,
        color="tab:blue",
        alpha=0.65,
        label=f"band peak: yield {100 * y_peak:.2f} %",
    )
    ax.hist(
        m.resonance_attenuation_db,
        bins=bins,
        density=True,
        histtype="step",
        color="tab:red",
        lw=1.4,
        label=f"at resonance: yield {100 * y_res:.2f} %",
    )
    ax.axvline(
        result.threshold_db,
        color="0.2",
        lw=1.2,
        ls="--",
        label=f"threshold {result.threshold_db:g} dB",
    )
    ax.axvline(
        result.design.peak_attenuation_db[0],
        color="tab:blue",
        lw=1.0,
        ls=":",
        label="design point (band peak)",
    )
    p5 = result.percentiles("peak_attenuation_db")["5"]
    ax.axvline(p5, color="tab:blue", lw=0.8, ls="-.", label=f"band peak P5 = {p5:.2f} dB")
    ax.set_xlabel("attenuation [dB]")
    ax.set_ylabel("probability density [1/dB]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    scatter = ", ".join(
        f"{d.parameter.name} {d.kind} {d.sigma:g}"
        if d.kind == "normal"
        else f"{d.parameter.name} uniform [{d.low:g}, {d.high:g}]"
        for d in result.distributions
    )
    ax.set_title(
        wrap_title(
            ax,
            f"Monte Carlo, {result.samples} samples, seed {result.seed} "
            f"(mode {result.study.mode})\nscatter: {scatter}",
            9.0,
        ),
        fontsize=9,
    )
    return fig
