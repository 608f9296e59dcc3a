"""Figures of ``dvatool design`` (matplotlib, imported only when a figure is drawn).

:func:`plot_receptance` is the seed's Figure 7 analogue; :func:`plot_optimisation` shows the
optimised absorbers against their equal-peak start: one panel per targeted mode, |R_xx| at the
response station over the mode's band (physics.md §2), in dB re 1 m/N, without absorbers, with
the equal-peak designs and with the optimised ones; for a robust design also the optimised
design on the worst host of the frequency scatter. Each function returns a Figure drawn from
the result; data stay SI, only the axes show dB.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.design.absorber import Absorber, equal_peak_design, rolling_receptance_with
from dvatool.io.plotting import (
    db,
    plain_log_ticks,
    pyplot_module,
    shared,
    with_absorbers,
    wrap_title,
)
from dvatool.model.wheelset import TWO_PI

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from dvatool.design.absorber import ModeAttenuation
    from dvatool.design.run import DesignResult
    from dvatool.measurements.data import Measurement


@shared
def plot_receptance(
    result: DesignResult,
    points: int = 3000,
    *,
    measurements: Sequence[Measurement] = (),
    station: str | None = None,
) -> Figure:
    """Seed Figure 7 analogue: |R_xx| at a response station (default: the first) in dB re
    1 m/N, log frequency.

    Top: the whole range of the targeted modes; below, one zoom per targeted mode (Fig. 7a, 7b),
    titled with the attenuation at the station drawn (and, with several response stations,
    the worst one's). ``measurements`` are drawn solid, the model then dotted / dash-dotted
    (seed Fig. 7).
    """
    plt = pyplot_module()
    station = station or result.station
    f = result.frequency_grid_hz(points)
    r0 = db(result.receptance(f, with_absorbers=False, station=station))
    r1 = db(result.receptance(f, with_absorbers=True, station=station))
    n_zoom = len(result.modes)
    with_label = with_absorbers(len(result.absorbers))
    with_style = "-." if measurements else "-"
    without_label = "model, without absorber" if measurements else "without absorber"
    if measurements:
        with_label = f"model, {with_label}"
    fig = plt.figure(figsize=(9.0, 4.2 + (3.2 if n_zoom else 0.0)), layout="constrained")
    grid = fig.add_gridspec(
        2 if n_zoom else 1, max(n_zoom, 1), height_ratios=[1.2, 1] if n_zoom else [1]
    )
    ax = fig.add_subplot(grid[0, :])
    axes = [ax]
    for i, mode in enumerate(result.modes):
        zoom = fig.add_subplot(grid[1, i])
        lo, hi = mode.band_hz
        sel = (f >= lo) & (f <= hi)
        zoom.semilogx(f[sel], r0[sel], ":", color="0.25", label=without_label)
        zoom.semilogx(f[sel], r1[sel], with_style, color="tab:red", label=with_label)
        zoom.axvline(mode.frequency_hz, color="tab:blue", lw=0.8, ls="--", alpha=0.6)
        shown = result.by_station.get(station, result.modes)[i]
        _mark_peaks(zoom, shown, station)
        worst = ""
        if len(result.response_stations) > 1 and mode.station != station:
            worst = f"\n(worst: {mode.attenuation_db:.1f} dB at {mode.station})"
        zoom.set_title(f"mode {mode.mode}: {_attenuation_text(shown)}{worst}", fontsize=10)
        axes.append(zoom)
    ax.semilogx(f, r0, ":", color="0.25", lw=1.4, label=without_label)
    if result.absorbers:
        ax.semilogx(f, r1, with_style, color="tab:red", lw=1.4, label=with_label)
    else:  # nothing designed: the modes an absorber could target, their peaks marked
        _mark_untreated(ax, result, station, f)
    if measurements:
        from dvatool.measurements.plots import draw_measurements

        draw_measurements(axes, [m.band_hz for m in result.modes], measurements)
    for mode in result.modes:
        _label_mode(ax, mode)
    for a in axes:
        plain_log_ticks(a)
        a.set_xlabel("frequency [Hz]")
        a.set_ylabel("|R_xx| [dB re 1 m/N]")
        a.grid(True, which="both", alpha=0.3)
    # the zooms draw the same lines and their marks: one legend for the figure, below the
    # panels, where it covers no curve (no dip, no mode label)
    handles, labels = ax.get_legend_handles_labels()
    seen = set(labels)
    for zoom in axes[1:]:
        for handle, label in zip(*zoom.get_legend_handles_labels(), strict=True):
            if label not in seen:
                seen.add(label)
                handles.append(handle)
                labels.append(label + " (zooms)" if label == "attenuation band" else label)
    fig.legend(handles, labels, loc="outside lower center", fontsize=8, ncols=3, frameon=False)
    title = result.name or "wheelset"
    nothing = "" if result.absorbers else ", no [[absorbers]]: nothing designed"
    ax.set_title(
        wrap_title(
            ax,
            f"{title}: rolling-direction receptance at {station} "
            f"(r = {result.model.rolling_radius:g} m{nothing})",
        ),
        fontsize=10,
    )
    return fig


def _mark_untreated(ax: Any, result: DesignResult, station: str, f: np.ndarray) -> None:
    """No absorbers: each torsion mode in the plotted range labelled and its resonance peak at
    ``station`` marked (``result.untreated``; not a band edge: a station at a node of the
    mode has no resonance peak of it)."""
    label = "peak without"
    for mode in result.untreated:
        if mode.station != station or not f[0] <= mode.frequency_hz <= f[-1]:
            continue
        _label_mode(ax, mode)
        if np.isfinite(mode.peak_without) and not mode.peak_without_at_edge:
            _mark_peak_without(ax, mode, label)
            label = "_nolegend_"


def _label_mode(ax: Any, mode: ModeAttenuation) -> None:
    """A mode's natural frequency: a dashed line and its number and frequency at the top."""
    ax.axvline(mode.frequency_hz, color="tab:blue", lw=0.8, ls="--", alpha=0.6)
    ax.annotate(
        f"mode {mode.mode}\n{mode.frequency_hz:.1f} Hz",
        (mode.frequency_hz, 1.0),
        xycoords=("data", "axes fraction"),
        xytext=(4, -4),
        textcoords="offset points",
        va="top",
        fontsize=8,
        color="tab:blue",
    )


def _mark_peak_without(ax: Any, mode: ModeAttenuation, label: str = "peak without") -> None:
    """The resonance peak without absorbers of ``mode`` (a triangle)."""
    ax.plot(
        mode.peak_frequency_without_hz,
        db(np.array(mode.peak_without)),
        "v",
        color="0.25",
        ms=6,
        label=label,
    )


def _attenuation_text(mode: ModeAttenuation) -> str:
    if mode.attenuation_db is None:
        return f"attenuation not given ({mode.note})"
    return f"{mode.attenuation_db:.1f} dB attenuation"


def _mark_peaks(ax: Any, mode: ModeAttenuation, shown: str) -> None:
    """Shade the mode's band (physics.md §2) and mark the resonance peaks the attenuation uses
    (the band maximum too, where it is elsewhere); figures of ``mode.station``, marked only
    when that is the station whose receptance is shown."""
    lo, hi = mode.band_hz
    ax.axvspan(lo, hi, color="0.5", alpha=0.07, lw=0, label="attenuation band")
    if mode.station not in ("", shown):
        return
    if np.isfinite(mode.peak_without):
        _mark_peak_without(ax, mode)
    ax.plot(
        mode.peak_frequency_with_hz,
        db(np.array(mode.peak_with)),
        "v",
        color="tab:red",
        ms=6,
        label="peak with (used)",
    )
    if mode.band_max_with > mode.peak_with * (1 + 1e-9):
        ax.plot(
            mode.band_max_frequency_with_hz,
            db(np.array(mode.band_max_with)),
            "o",
            mfc="none",
            color="tab:red",
            ms=6,
            label="band maximum with (not used)",
        )


def equal_peak_versions(result: DesignResult) -> list[Absorber]:
    """The absorbers as the optimisers started from: equal peak (seed Eqs. 1-2) for every
    optimised absorber, the others unchanged."""
    out = []
    for a in result.absorbers:
        if a.optimisation is None:
            out.append(a)
            continue
        k = result.model.mode_position(a.mode)
        _, ka, ca = equal_peak_design(
            a.effective_inertia, result.model.frequencies_hz[k], a.inertia_ratio
        )
        out.append(replace(a, stiffness=float(ka), damping=float(ca), loss_factor=0.0))
    return out


@shared
def plot_optimisation(result: DesignResult, points: int = 2000) -> Figure:
    """|R_xx| in each targeted band: without absorbers, equal peak, optimised; with several
    response stations each band at the mode's worst one (the station of its figure)."""
    from dvatool.design.optimise import scaled_model

    plt = pyplot_module()
    start = equal_peak_versions(result)
    modes = result.modes
    fig, axes = plt.subplots(
        1, max(len(modes), 1), figsize=(max(6.4, 4.6 * len(modes)), 4.4), layout="constrained"
    )
    axes = np.atleast_1d(axes)
    several = len(result.response_stations) > 1
    for ax, mode in zip(axes, modes, strict=False):
        lo, hi = mode.band_hz
        f = np.geomspace(lo, hi, points)
        w = TWO_PI * f
        # the station whose figure the panel gives: the worst response station of the mode
        station = mode.station if several and mode.station else result.station
        ax.semilogx(
            f,
            db(result.receptance(f, with_absorbers=False, station=station)),
            ":",
            color="0.25",
            label="without absorber",
        )
        ax.semilogx(
            f,
            db(rolling_receptance_with(result.model, w, station, start)),
            "--",
            color="tab:blue",
            label=f"{with_absorbers(len(start))} (equal peak)",
        )
        ax.semilogx(
            f,
            db(result.receptance(f, station=station)),
            "-",
            color="tab:red",
            label=f"{with_absorbers(len(result.absorbers))} (optimised)",
        )
        robust = [
            a.optimisation.robust
            for a in result.absorbers
            if a.mode == mode.mode
            and a.optimisation is not None
            and a.optimisation.robust is not None
        ]
        if robust:
            delta = robust[0].frequency_scatter
            # the two hosts of the scatter drawn apart: lower dash-dot, higher dotted
            for s, style, colour in (
                (1 - delta, "-.", "tab:orange"),
                (1 + delta, ":", "tab:purple"),
            ):
                model = scaled_model(result.model, s)
                r = rolling_receptance_with(model, w, station, result.absorbers)
                ax.semilogx(
                    f,
                    db(r),
                    style,
                    color=colour,
                    lw=1.1,
                    label=f"optimised, host frequencies × {s:g}",
                )
        methods = ", ".join(sorted({a.method for a in result.absorbers if a.mode == mode.mode}))
        att = "-" if mode.attenuation_db is None else f"{mode.attenuation_db:.2f} dB"
        at = f" at {station}" if several else ""
        ax.set_title(f"mode {mode.mode} ({methods}){at}: {att}", fontsize=10)
        plain_log_ticks(ax)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("|R_xx| [dB re 1 m/N]")
        ax.grid(True, which="both", alpha=0.3)
    # one legend for every panel, below them, where it covers no curve
    entries: dict[str, object] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            entries.setdefault(label, handle)
    fig.legend(
        list(entries.values()),
        list(entries),
        loc="outside lower center",
        ncol=min(len(entries), 3 if len(axes) > 1 else 2),
        fontsize=8,
        frameon=False,
    )
    fig.suptitle(
        wrap_title(
            fig,
            f"{result.name or 'wheelset'}\noptimised absorbers, receptance at "
            + (
                "each mode's worst response station"
                if len(result.response_stations) > 1
                else result.station
            ),
        ),
        fontsize=10,
    )
    return fig
