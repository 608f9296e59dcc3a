"""Figures of ``dvatool ring``: the ring's dimensioned cross-section and attenuation vs T.

matplotlib is imported only when a plot is asked for; each function returns a Figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dvatool.io.plotting import pyplot_module, shared, wrap_title

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from dvatool.ring.records import RingDesign, RingResult

ELASTOMER = "#e8a33d"
METAL = "#8fa8c8"
AXLE = "0.82"


def _dimension(ax, p0, p1, text, *, offset=(0, 0), ha="center", va="center", fontsize=8, at=0.5):
    """A dimension arrow from p0 to p1, its text at fraction ``at`` of the way (plus offset)."""
    ax.annotate(
        "",
        xy=p1,
        xytext=p0,
        arrowprops={"arrowstyle": "<->", "lw": 0.8, "color": "k", "shrinkA": 0, "shrinkB": 0},
    )
    mid = (p0[0] + at * (p1[0] - p0[0]), p0[1] + at * (p1[1] - p0[1]))
    ax.annotate(
        text,
        mid,
        xytext=offset,
        textcoords="offset points",
        ha=ha,
        va=va,
        fontsize=fontsize,
        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85},
    )


@shared
def plot_ring_section(design: RingDesign) -> Figure:
    """Dimensioned ring on the axle: axial section (left) and end view (right), in mm."""
    from matplotlib.patches import Circle, Rectangle

    plt = pyplot_module()
    g = design.ring.geometry
    spec = design.spec
    mm = 1e3
    ri, ro, big, length = mm * g.axle_radius, mm * g.ring_bore, mm * g.outer_radius, mm * g.width
    rmax, lmax = mm * spec.max_outer_radius, mm * spec.max_width
    z0, z1 = -0.6 * length, 1.6 * length
    y0, y1 = -1.3 * max(big, 0.6 * rmax), 1.12 * rmax
    # panel widths in proportion to their data (both drawn to the same mm scale): no gap
    left = (z1 - z0) / (y1 - y0)
    fig, (ax, end) = plt.subplots(
        1,
        2,
        figsize=(1.6 + 5.0 * (left + 1.0), 5.4),
        layout="constrained",
        gridspec_kw={"width_ratios": [left, 1.0]},
    )
    # axle (cut), elastomer, rings, mirrored about the axis
    ax.add_patch(Rectangle((z0, -ri), z1 - z0, 2 * ri, fc=AXLE, ec="0.4", hatch="//", lw=0.8))
    for sign in (1, -1):
        lo = ri if sign > 0 else -ro
        ax.add_patch(Rectangle((0, lo), length, ro - ri, fc=ELASTOMER, ec="k", lw=0.6))
        lo = ro if sign > 0 else -big
        ax.add_patch(Rectangle((0, lo), length, big - ro, fc=METAL, ec="k", lw=0.8, hatch="\\\\"))
    ax.add_patch(Rectangle((0, ri), lmax, rmax - ri, fill=False, ec="tab:red", ls="--", lw=0.8))
    ax.annotate(
        "clearance (max_outer_radius, max_width)",
        (lmax, rmax),
        xytext=(-2, 3),
        textcoords="offset points",
        ha="right",
        va="bottom",
        fontsize=7,
        color="tab:red",
    )
    ax.axhline(0, color="k", lw=0.7, ls=(0, (8, 3, 1, 3)))
    _dimension(
        ax, (z0 + 0.15 * length, 0), (z0 + 0.15 * length, ri), f"r_i = {ri:.1f}", offset=(22, 0)
    )
    # R's text between the axle's outline and the ring's outer radius, clear of both
    _dimension(
        ax,
        (1.25 * length, 0),
        (1.25 * length, big),
        f"R = {big:.2f}",
        offset=(4, 0),
        ha="left",
        at=0.5 * (1.0 + ri / big),
    )
    _dimension(
        ax, (0, -big - 0.12 * big), (length, -big - 0.12 * big), f"L = {length:.2f}", offset=(0, -9)
    )
    ax.annotate(
        f"h = {mm * g.layer_thickness:.3f} mm\n{design.material or spec.material}",
        (0.5 * length, 0.5 * (ri + ro)),
        xytext=(z0 + 0.04 * length, 0.5 * (ri + rmax)),  # inside the axes: no tick label hidden
        fontsize=8,
        ha="left",
        va="center",
        arrowprops={"arrowstyle": "->", "lw": 0.8},
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": ELASTOMER},
    )
    ax.annotate(
        f"{spec.ring_material} half-rings\nr_o = {ro:.2f}",
        (0.5 * length, 0.5 * (ro + big)),
        xytext=(1.05 * length, 0.8 * big + 0.2 * rmax),
        fontsize=8,
        ha="left",
        arrowprops={"arrowstyle": "->", "lw": 0.8},
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": METAL},
    )
    ax.text(z0 + 0.02 * length, -0.5 * ri, "axle", fontsize=8, va="center")
    ax.set_xlim(z0, z1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("axial position z [mm]")
    ax.set_ylabel("radius r [mm]")
    ax.set_title("axial section through the axle", fontsize=10)
    # end view: two half-rings split on a diameter, the layer, the axle
    end.add_patch(Circle((0, 0), big, fc=METAL, ec="k", lw=0.8))
    end.add_patch(Circle((0, 0), ro, fc=ELASTOMER, ec="k", lw=0.6))
    end.add_patch(Circle((0, 0), ri, fc=AXLE, ec="0.4", lw=0.8, hatch="//"))
    end.add_patch(Circle((0, 0), rmax, fill=False, ec="tab:red", ls="--", lw=0.8))
    end.plot([-big, -ro], [0, 0], color="k", lw=1.6)
    end.plot([ro, big], [0, 0], color="k", lw=1.6)
    end.annotate(
        "split line of\nthe half-rings",
        (-(ro + big) / 2, 0),
        xytext=(-big, -1.25 * big),
        fontsize=7,
        arrowprops={"arrowstyle": "->", "lw": 0.6},
    )
    end.set_xlim(-1.15 * rmax, 1.15 * rmax)
    end.set_ylim(-1.15 * rmax, 1.15 * rmax)
    end.set_aspect("equal")
    end.set_xlabel("[mm]")
    end.set_title("end view", fontsize=10)
    a = design.absorber
    title = (
        f"{a.name}: ring on the axle (dimensions in mm)\nJ_a = {design.ring.inertia:.4g} kg m², "
        f"k_a = {a.stiffness:.4g} N m/rad, c_a = {a.damping:.3g} N m s/rad, "
        f"f_a = {design.tuned_frequency_hz:.1f} Hz, ring mass {design.ring.mass:.3g} kg"
    )
    if not design.sizing.feasible:
        title += f"\nclosest feasible ring: {', '.join(design.sizing.limits)} binds"
    fig.suptitle(
        wrap_title(fig, title, 9.5),
        fontsize=9.5,
        color="k" if design.sizing.feasible else "tab:red",
    )
    return fig


@shared
def plot_attenuation_vs_temperature(result: RingResult) -> Figure:
    """Attenuation of each ring's mode (top) and its tuning and loss factor (bottom) vs T."""
    plt = pyplot_module()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8.5, 7.0), sharex=True, layout="constrained")
    eta_ax = bottom.twinx()
    ideal = {m.mode: m.equal_peak_attenuation_db for m in result.modes}
    modes = {m.mode: m.frequency_hz for m in result.modes}
    colors = ["tab:red", "tab:green", "tab:purple", "tab:brown"]
    for i, d in enumerate(result.designs):
        color = colors[i % len(colors)]
        t = [p.temperature for p in d.sweep]
        rings = f"{len(d.parts)} rings" if len(d.parts) > 1 else "ring"
        label = f"{d.absorber.name} ({d.material or d.spec.material}), mode {d.absorber.mode}"
        top.plot(
            t,
            [p.attenuation_db for p in d.sweep],
            "o-",
            ms=3,
            color=color,
            label=f"with {rings} {label}, {d.tuning} tuning",
        )
        top.axhline(
            ideal[d.absorber.mode],
            color=color,
            ls="--",
            lw=0.9,
            label=f"equal-peak ideal, mode {d.absorber.mode}",
        )
        dt = d.design_temperature_tuning
        if dt is not None and dt.sweep:
            # an infeasible one (no option: it does not realise the designed absorber) in grey
            why = f"\nno option, {dt.short_why_not_eligible}" if not dt.eligible else ""
            top.plot(
                [x[0] for x in dt.sweep],
                [x[1] for x in dt.sweep],
                "^:",
                ms=3,
                color=color if dt.eligible else "0.55",
                alpha=0.75,
                label=f"design-temperature ring ({dt.material}, material-optimum at "
                f"{d.spec.temperature:g} °C){why}",
            )
        w = d.worst_case
        top.axhline(w.attenuation_db, color=color, lw=0.6, ls="-.", alpha=0.6)
        scatter = f", host ×(1 ± {d.spec.frequency_scatter:g})" if d.spec.frequency_scatter else ""
        # below the worst point, on the side away from the rest of the curve: not crossed by it
        inward = 1 if w.temperature <= 0.5 * (t[0] + t[-1]) else -1
        top.annotate(
            f"worst {w.attenuation_db:.2f} dB at {w.temperature:.1f} °C{scatter}",
            (w.temperature, w.attenuation_db),
            xytext=(6 * inward, -8),
            textcoords="offset points",
            ha="left" if inward > 0 else "right",
            va="top",
            fontsize=8,
            color=color,
        )
        for k, part in enumerate(d.parts if len(d.parts) > 1 else [None]):
            points = d.sweep if part is None else part.sweep
            bottom.plot(
                t,
                [p.tuned_frequency_hz for p in points],
                ["o-", "s-", "^-", "v-"][k % 4],
                ms=3,
                color=color,
                alpha=1.0 - 0.2 * k,
                label=f"f_a of {d.absorber.name if part is None else part.name}",
            )
        bottom.axhline(
            modes[d.absorber.mode],
            color=color,
            ls=":",
            lw=0.9,
            label=f"mode {d.absorber.mode} without absorber",
        )
        eta_ax.plot(
            t,
            [p.loss_factor for p in d.sweep],
            "s--",
            ms=3,
            color="0.45",
            label=f"η of {d.material or d.spec.material}",
        )
    for a in (top, bottom):
        a.axvline(result.temperature, color="tab:blue", lw=0.8, ls="--", alpha=0.7)
        a.grid(True, alpha=0.3)
    top.annotate(
        "design",
        (result.temperature, 1.0),
        xycoords=("data", "axes fraction"),
        xytext=(3, -22),
        textcoords="offset points",
        fontsize=8,
        color="tab:blue",
    )
    top.set_ylabel("attenuation [dB]")
    low = (
        min(min(p.attenuation_db for p in d.sweep) for d in result.designs) if result.designs else 0
    )
    top.set_ylim(bottom=min(0.0, low - 3.0))
    top.set_title(
        wrap_title(top, f"{result.name or 'wheelset'}: realised ring(s) over temperature"),
        fontsize=10,
    )
    bottom.set_xlabel("temperature [°C]")
    bottom.set_ylabel("absorber tuning f_a [Hz]")
    eta_ax.set_ylabel("loss factor η [-]")
    eta_ax.set_ylim(bottom=0)
    # one legend below the panels, where it covers no curve; one entry per label (two rings of
    # one material share their η curve, two rings of one mode their ideal)
    entries: dict[str, object] = {}
    for a in (top, bottom, eta_ax):
        for handle, label in zip(*a.get_legend_handles_labels(), strict=True):
            entries.setdefault(label, handle)
    fig.legend(
        list(entries.values()),
        list(entries),
        loc="outside lower center",
        ncol=2,
        fontsize=8,
        frameon=False,
    )
    return fig


@shared
def plot_rings_section(design: RingDesign) -> Figure:
    """Axial section of every ring of a multi-ring absorber side by side on the axle, in mm.

    Laid out for its data: the section to scale (equal axes) inside the clearance, each ring's
    dimensions in a column of labels to its right, the figure's width in proportion.
    """
    from matplotlib.patches import Rectangle

    plt = pyplot_module()
    spec = design.spec
    mm = 1e3
    ri, rmax, lmax = mm * spec.axle_radius, mm * spec.max_outer_radius, mm * spec.max_width
    n = len(design.parts)
    gap = 0.02 * lmax
    widths = [mm * p.ring.geometry.width for p in design.parts]
    used = sum(widths) + gap * (n - 1)
    right = max(lmax, used)
    label_w = 0.95 * rmax  # the labels' column [mm of the drawing]
    z0, z1 = -0.3 * right, right + 0.12 * rmax + label_w
    y0, y1 = -1.12 * rmax, 1.18 * rmax
    aspect = (z1 - z0) / (y1 - y0)
    fig, ax = plt.subplots(figsize=(1.3 + 5.0 * aspect, 5.8), layout="constrained")
    ax.add_patch(Rectangle((z0, -ri), right - z0 + 0.05 * rmax, 2 * ri, fc=AXLE, ec="0.4",
                           hatch="//", lw=0.8))  # fmt: skip
    ax.add_patch(Rectangle((0, ri), lmax, rmax - ri, fill=False, ec="tab:red", ls="--", lw=0.8))
    ax.annotate(
        "clearance (max_outer_radius, max_width)",
        (0, rmax),
        xytext=(0, 3),
        textcoords="offset points",
        ha="left",
        va="bottom",
        fontsize=7,
        color="tab:red",
    )
    # the labels' column, from the top of the clearance down, each pointing at its ring's top
    slots = rmax - 0.44 * rmax * np.arange(n)
    z = 0.0
    for k, (p, length) in enumerate(zip(design.parts, widths, strict=True)):
        g = p.ring.geometry
        ro, big = mm * g.ring_bore, mm * g.outer_radius
        for sign in (1, -1):
            lo = ri if sign > 0 else -ro
            ax.add_patch(Rectangle((z, lo), length, ro - ri, fc=ELASTOMER, ec="k", lw=0.6))
            lo = ro if sign > 0 else -big
            ax.add_patch(
                Rectangle((z, lo), length, big - ro, fc=METAL, ec="k", lw=0.8, hatch="\\\\")
            )
        ax.annotate(
            f"{p.name}: h = {mm * g.layer_thickness:.3f}, R = {big:.2f}, L = {length:.2f}\n"
            f"f_a = {p.tuned_frequency_hz:.0f} Hz at {spec.temperature:g} °C\n"
            f"J = {p.ring.inertia:.3g} kg m²",
            (z + length, big),
            xytext=(right + 0.12 * rmax, float(slots[k])),
            ha="left",
            va="top",
            fontsize=7.5,
            bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": METAL},
            arrowprops={"arrowstyle": "-", "lw": 0.6, "color": "0.35", "shrinkB": 2},
        )
        z += length + (gap if k + 1 < n else 0.0)
    ax.axhline(0, color="k", lw=0.7, ls=(0, (8, 3, 1, 3)))
    ax.text(z0 + 0.03 * right, -0.5 * ri, "axle", fontsize=8, va="center")
    ax.text(
        0.5 * used,
        -rmax,
        f"layers: {design.material}; rings: {spec.ring_material}",
        fontsize=7.5,
        ha="center",
        va="bottom",
    )
    ax.set_xlim(z0, z1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("axial position z [mm] (rings drawn with a small gap)")
    ax.set_ylabel("radius r [mm]")
    a = design.absorber
    title = (
        f"{a.name}: {n} {design.material} rings on the axle (dimensions in mm); "
        f"J_a = {a.inertia:.4g} kg m², ring mass {sum(p.ring.mass for p in design.parts):.3g} kg"
    )
    if not design.sizing.feasible:
        title += f"\nclosest feasible rings: {', '.join(design.sizing.limits)} binds"
    ax.set_title(
        wrap_title(ax, title, 9.5), fontsize=9.5, color="k" if design.sizing.feasible else "tab:red"
    )
    return fig


@shared
def plot_material_ranking(design: RingDesign) -> Figure:
    """The candidate materials of a selection: worst-case dB and dB at the design T (bars)."""
    import numpy as np

    plt = pyplot_module()
    cands = design.candidates
    fig, ax = plt.subplots(figsize=(8.5, 0.9 + 0.55 * len(cands) + 1.2), layout="constrained")
    y = np.arange(len(cands))[::-1]
    worst = [c.worst.attenuation_db for c in cands]
    at_t = [c.attenuation_db for c in cands]
    ax.barh(y + 0.2, at_t, height=0.38, color="0.75", label=f"at {design.spec.temperature:g} °C")
    colors = ["tab:green" if c.eligible else "tab:red" for c in cands]
    ax.barh(y - 0.2, worst, height=0.38, color=colors, label="worst case over the range")
    for yy, c, wv in zip(y, cands, worst, strict=True):
        tags = []
        if not c.feasible:
            tags.append("does not fit")
        if c.outside_data:
            tags.append("outside its data")
        text = f"{wv:.2f} dB at {c.worst.temperature:.1f} °C" + (
            f" ({', '.join(tags)})" if tags else ""
        )
        ax.text(max(wv, 0) + 0.3, yy - 0.2, text, va="center", fontsize=7.5)
    ax.set_yticks(y, [f"{k + 1}. {c.material}" for k, c in enumerate(cands)])
    ax.axvline(
        design.ideal_attenuation_db, color="tab:blue", ls="--", lw=0.9, label="equal-peak ideal"
    )
    ax.set_xlabel("attenuation of the ring's mode [dB]")
    ax.set_xlim(0, 1.35 * max([*worst, *at_t, design.ideal_attenuation_db, 1.0]))
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    lo, hi = design.spec.temperature_range or (design.spec.temperature,) * 2
    ax.set_title(
        wrap_title(
            ax,
            f"{design.absorber.name}: candidate elastomers ({design.tuning} tuning, "
            f"{lo:g}..{hi:g} °C); chosen: {design.material}",
            9.5,
        ),
        fontsize=9.5,
    )
    return fig
