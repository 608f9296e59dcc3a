"""Figures (matplotlib, imported only when a plot is asked for). Each function returns a Figure.

Data stay SI; only the axes show dB, as the seed's figures do.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from dvatool.design.run import DesignResult


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def db(values: np.ndarray, reference: float = 1.0) -> np.ndarray:
    """20 log10(|values| / reference). [dB]"""
    return 20.0 * np.log10(np.abs(values) / reference)


def _plain_log_ticks(ax) -> None:
    """Log frequency axis labelled 100, 200, 500 rather than 10^2."""
    from matplotlib.ticker import FuncFormatter, LogLocator

    ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    ax.xaxis.set_minor_formatter(FuncFormatter(lambda x, _: ""))


def plot_receptance(result: DesignResult, points: int = 3000) -> Figure:
    """Seed Figure 7 analogue: |R_xx| at the response station in dB re 1 m/N, log frequency.

    Top: the whole range of the targeted modes; below, one zoom per targeted mode (Fig. 7a, 7b).
    """
    plt = _pyplot()
    f = result.frequency_grid_hz(points)
    r0 = db(result.receptance(f, with_absorbers=False))
    r1 = db(result.receptance(f, with_absorbers=True))
    n_zoom = len(result.modes)
    with_label = "with absorbers" if len(result.absorbers) > 1 else "with absorber"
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
        zoom.semilogx(f[sel], r0[sel], ":", color="0.25", label="without absorber")
        zoom.semilogx(f[sel], r1[sel], "-", color="tab:red", label=with_label)
        zoom.axvline(mode.frequency_hz, color="tab:blue", lw=0.8, ls="--", alpha=0.6)
        zoom.set_title(f"mode {mode.mode}: {mode.attenuation_db:.1f} dB attenuation", fontsize=10)
        axes.append(zoom)
    ax.semilogx(f, r0, ":", color="0.25", lw=1.4, label="without absorber")
    ax.semilogx(f, r1, "-", color="tab:red", lw=1.4, label=with_label)
    for mode in result.modes:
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
    for a in axes:
        _plain_log_ticks(a)
        a.set_xlabel("frequency [Hz]")
        a.set_ylabel("|R_xx| [dB re 1 m/N]")
        a.grid(True, which="both", alpha=0.3)
    axes[-1].legend(loc="lower left", fontsize=8) if n_zoom else None
    ax.legend(loc="lower left")
    title = result.name or "wheelset"
    ax.set_title(
        f"{title}: rolling-direction receptance at {result.station} "
        f"(r = {result.model.rolling_radius:g} m)",
        fontsize=10,
    )
    return fig


def save_figure(fig: Figure, path: str, *, fmt: str = "png") -> None:
    """Save through a temporary file and rename (atomic), then close the figure."""
    import io

    from dvatool.io.files import atomic_write_bytes

    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=150)
    _pyplot().close(fig)
    atomic_write_bytes(path, buf.getvalue())
