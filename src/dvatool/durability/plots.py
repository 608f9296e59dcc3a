"""Figures of ``dvatool durability``, drawn from its records (never recomputing)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dvatool.io.plotting import pyplot_module, shared

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from dvatool.durability.records import RingCheck


@shared
def plot_strain_power(ring: RingCheck) -> Figure:
    """Shear strain amplitude and dissipated power of one ring against frequency, every load
    at the governing ambient temperature and its steady layer temperature (a roughness load:
    its bands at the worst speed)."""
    plt = pyplot_module()
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0), layout="constrained")
    a = ring.service
    for x in a.loads:
        f, g, p = x.curve_frequency_hz, x.curve_strain, x.curve_power_w
        style = "-" if x.bands == () and f.size > 1 else "o-"
        label = f"{x.name} ({x.layer_temperature:.1f} °C)"
        ax1.plot(f, 100.0 * g, style, label=label)
        ax2.plot(f, p, style, label=label)
        order = np.argsort(f)
        ax1.plot([x.frequency_hz], [100.0 * np.interp(x.frequency_hz, f[order], g[order])], "kx")
    allowed = ring.service.checks[0].limit if ring.service.checks else None
    if allowed is not None:
        ax1.axhline(100.0 * allowed, color="r", ls="--", lw=1, label="allowable strain")
    ax1.set_ylabel("max shear strain γ_max [%]")
    ax2.set_ylabel("dissipated power [W]")
    ax2.set_xlabel("frequency [Hz]")
    ax1.set_yscale("log")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax1.legend(fontsize=8)
    ax1.grid(True, alpha=0.3)
    ax2.grid(True, alpha=0.3, which="both")
    ax1.set_title(
        f"{ring.name}: {ring.material} layer, ambient {a.ambient_temperature:g} °C "
        "(x: the checked frequency)",
        fontsize=10,
    )
    return fig


@shared
def plot_layer_temperature(ring: RingCheck) -> Figure:
    """Steady layer temperature of one ring against the load level (x the load's amplitude)
    or, for a roughness load over a speed range, against speed; the material's limit."""
    plt = pyplot_module()
    names = list(dict.fromkeys(p.load for p in ring.levels))
    by_speed = [n for n in names if len({p.speed for p in ring.levels if p.load == n}) > 1]
    by_level = [n for n in names if n not in by_speed]
    panels = [x for x in (by_level, by_speed) if x]
    fig, axes = plt.subplots(
        1, len(panels), figsize=(5.0 * len(panels), 4.0), squeeze=False, layout="constrained"
    )
    limit = next((c.limit for c in ring.service.checks if c.name == "max_layer_temperature"), None)
    amb = ring.ambient[0].ambient_temperature
    for ax, group in zip(axes[0], panels, strict=True):
        speed = group is by_speed
        for n in group:
            pts = [p for p in ring.levels if p.load == n]
            x = [p.speed if speed else p.factor for p in pts]
            y = [max(p.layer_temperature - amb, 1e-6) for p in pts]
            ax.plot(x, y, "o-", label=n)
            run = [(xx, yy) for xx, yy, p in zip(x, y, pts, strict=True) if p.heating == "runaway"]
            if run:
                ax.plot(*zip(*run, strict=True), "rv", label="thermal runaway")
        if limit is not None and limit > amb:
            ax.axhline(limit - amb, color="r", ls="--", lw=1, label="max service temperature")
        ax.set_xlabel("speed [m/s]" if speed else "load level [× the load]")
        ax.set_ylabel(f"layer temperature rise above {amb:g} °C [K]")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{ring.name}: steady layer temperature, ambient {amb:g} °C", fontsize=10)
    return fig
