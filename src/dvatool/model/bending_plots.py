"""The bending mode-shape figure of ``dvatool modes --bending --out``: deflection along the axle.

Drawn from :class:`dvatool.model.bending.BendingModes` (every FE node, the stations marked).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dvatool.io.plotting import pyplot_module
from dvatool.model.bending import BendingModes


def plot_bending_shapes(modes: BendingModes, *, max_modes: int = 4, title: str = "") -> Any:
    """Deflection w(x) of the first ``max_modes`` vertical-plane bending modes along the axle,
    stations marked and named.

    Parameters
    ----------
    modes : the bending modes.
    max_modes : how many modes to draw.
    title : figure title (the config's name), optional.

    Returns
    -------
    matplotlib Figure.
    """
    plt = pyplot_module()
    fig, ax = plt.subplots(figsize=(7.5, 4.4), layout="constrained")
    vertical = modes.in_plane("vertical")[:max_modes]
    styles = ("-", "--", "-.", ":")
    for n, k in enumerate(vertical):
        ax.plot(
            modes.node_x,
            modes.node_shapes[:, k],
            linestyle=styles[n % len(styles)],
            label=f"mode {modes.numbers[k]} ({modes.symmetry[k]}): "
            f"{modes.frequencies_hz[k]:.4g} Hz",
        )
        ax.plot(modes.positions_m, modes.shapes[:, k], "o", color=ax.lines[-1].get_color())
    ax.axhline(0.0, color="0.5", linewidth=0.8)
    middle = 0.5 * (modes.node_x.min() + modes.node_x.max())
    ax.axvline(middle, color="0.7", linewidth=0.8, linestyle=":")
    top = ax.secondary_xaxis("top")
    top.set_xticks(list(modes.positions_m), list(modes.stations), fontsize="small", rotation=30)
    for x in modes.positions_m:
        ax.axvline(x, color="0.85", linewidth=0.8, zorder=0)
    ax.set_xlabel("position along the axle x [m]")
    ax.set_ylabel("deflection w [-] (largest station amplitude 1)")
    ax.set_ylim(
        min(-1.15, float(np.min(modes.node_shapes[:, vertical])) - 0.1),
        max(1.15, float(np.max(modes.node_shapes[:, vertical])) + 0.1),
    )
    heading = "Free-free bending mode shapes (vertical plane; lateral identical)"
    ax.set_title(heading + (f"\n{title}" if title else ""), fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(
        loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize="small", frameon=False
    )
    return fig


def plot_campbell(whirl: Any, *, marked: Any = (), title: str = "") -> Any:
    """Campbell diagram: backward (dashed) and forward (solid) whirl of each bending mode
    [Hz] against train speed [m/s] (km/h on the top axis), the spin frequency V / (2 pi r) and
    the speeds asked for (``marked`` [m/s]) dotted.

    Parameters
    ----------
    whirl : a :class:`dvatool.model.gyroscopic.WhirlModes` over a speed grid.
    marked : speeds to mark. [m/s]
    title : figure title (the config's name), optional.
    """
    plt = pyplot_module()
    fig, ax = plt.subplots(figsize=(7.5, 5.6), layout="constrained")
    v = whirl.speeds
    for k in range(whirl.n_modes):
        line = ax.plot(
            v,
            whirl.forward_hz[:, k],
            "-",
            label=f"mode {k + 1} ({whirl.symmetry[k]}), forward",
        )[0]
        ax.plot(
            v,
            whirl.backward_hz[:, k],
            "--",
            color=line.get_color(),
            label=f"mode {k + 1}, backward",
        )
    ax.plot(v, whirl.spin_hz, ":", color="0.3", label="spin V / (2π r)")
    for s in marked:
        ax.axvline(float(s), color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("train speed V [m/s]")
    ax.set_ylabel("whirl frequency [Hz]")
    top = ax.secondary_xaxis("top", functions=(lambda x: 3.6 * x, lambda x: x / 3.6))
    top.set_xlabel("train speed [km/h]")
    ax.set_xlim(0.0, float(v.max()))
    ax.set_ylim(0.0, None)
    heading = "Bending modes at speed: forward (solid) and backward (dashed) whirl"
    ax.set_title(heading + (f"\n{title}" if title else ""), fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(
        loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize="small", frameon=False
    )
    return fig
