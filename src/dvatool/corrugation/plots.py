"""Figures of ``dvatool corrugation``: analogues of seed Figures 1, 2, 10 and 11.

matplotlib is imported lazily (through :mod:`dvatool.io.plotting`); each function returns a Figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dvatool.corrugation.growth import DAYS_PER_MONTH, amplitude_after
from dvatool.io.plotting import db, plain_log_ticks, pyplot_module, with_absorbers
from dvatool.model.wheelset import TWO_PI

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from dvatool.corrugation.run import CorrugationResult

WIDE_BAND_HZ = (10.0, 2000.0)  # Figures 1 and 2: track, P2, sleeper and contact resonances


def wide_band_hz(model) -> tuple[float, float]:
    """Figures 1 and 2's band: 10-2000 Hz at full scale (seed Figures 1 and 2), widened upwards
    to 24 x the P2 estimate and 1.5 x the pinned-pinned frequency of a discrete track, so that a
    scaled rig (frequencies 1/e, physics.md §5) shows the same resonances. [Hz]"""
    from dvatool.corrugation.run import p2_estimate_hz
    from dvatool.corrugation.track import pinned_pinned_frequency_hz

    hi = max(WIDE_BAND_HZ[1], 24.0 * p2_estimate_hz(model))
    if model.track_model == "discrete":
        hi = max(hi, 1.5 * pinned_pinned_frequency_hz(model.rail, model.support.spacing))
    return WIDE_BAND_HZ[0], float(hi)


def _wide_grid(model, points: int = 1500) -> np.ndarray:
    return np.geomspace(*wide_band_hz(model), points)


def track_with_wheel(result: CorrugationResult, omega: np.ndarray, position: float | None = None):
    """Rail receptance alone and with the unsprung mass laid on it through the contact spring.

    ``R' = R_r / (1 + Z_w R_r)``, ``Z_w = 1 / (R_zz^wheel + 1/k_c)``. [m/N]
    """
    m = result.model
    r_rail = m.rail_vertical(omega, position=position)
    z_wheel = 1.0 / (m.wheel_vertical(omega) + 1.0 / m.contact.stiffness)
    return r_rail, r_rail / (1.0 + z_wheel * r_rail)


def plot_track_receptance(result: CorrugationResult) -> Figure:
    """Seed Figure 1: track vertical receptance without and with the unsprung mass."""
    plt = pyplot_module()
    f = _wide_grid(result.model)
    w = TWO_PI * f
    m = result.model
    fig, ax = plt.subplots(figsize=(8.0, 4.6), layout="constrained")
    r0, r1 = track_with_wheel(result, w)
    where = ""
    if m.track_model == "discrete":
        where = " above a sleeper" if m.position == 0.0 else " at mid-span"
        other = 0.5 if m.position == 0.0 else 0.0
        o0, _ = track_with_wheel(result, w, position=other)
        label = "track alone, at mid-span" if other == 0.5 else "track alone, above a sleeper"
        ax.semilogx(f, db(o0), "-", color="0.6", lw=0.9, label=label)
    ax.semilogx(f, db(r0), "-", color="k", lw=1.4, label=f"(a) track alone{where}")
    wheel = "flexible wheelset" if m.flexible is not None else "unsprung mass"
    ax.semilogx(f, db(r1), ":", color="tab:red", lw=1.6, label=f"(b) with {wheel}")
    plain_log_ticks(ax)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("rail vertical receptance |R_zz| [dB re 1 m/N]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    about = (
        f"flexible wheelset at {m.station}"
        if m.flexible is not None
        else f"unsprung mass {m.unsprung_mass:g} kg"
    )
    ax.set_title(
        f"Track vertical receptance ({m.track_model} support; {about})",
        fontsize=10,
    )
    return fig


def plot_contact_force(result: CorrugationResult) -> Figure:
    """Seed Figure 2: normalised contact force N/(k_c z) and relative displacement u_z/z."""
    plt = pyplot_module()
    f = _wide_grid(result.model)
    w = TWO_PI * f
    m = result.model
    kc = m.contact.stiffness
    r_zz = m.vertical(w)
    force = 1.0 / (kc * (r_zz + 1.0 / kc))  # ΔN/(k_c Δz) = Δd/Δz, seed Eqs. 3-6
    relative = 1.0 - force  # Δu_z/Δz (Eq. 4)
    fig, ax = plt.subplots(figsize=(8.0, 4.6), layout="constrained")
    ax.loglog(f, np.abs(force), "-", color="k", lw=1.4, label="contact force |ΔN/(k_c Δz)|")
    ax.loglog(
        f, np.abs(relative), "--", color="tab:blue", lw=1.2, label="relative displacement |Δu_z/Δz|"
    )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("ratio [-]")
    ax.grid(True, which="both", alpha=0.3)
    # below the axes: inside, it covered the contact force at 10-13 Hz
    fig.legend(loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    ax.set_title(
        "Vertical contact force and wheel-rail displacement per unit roughness", fontsize=10
    )
    return fig


def plot_growth(result: CorrugationResult) -> Figure:
    """Seed Figure 10: (a) wheelset longitudinal receptance, (b) growth coefficient Re G,
    without and with absorbers, wavelength on a second axis."""
    plt = pyplot_module()
    f = result.frequency_hz
    w = TWO_PI * f
    m = result.model
    absorbers = list(m.design.absorbers)  # type: ignore[attr-defined]
    v = m.operating_point.speed
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.5, 7.5), sharex=True, layout="constrained")
    ax1.plot(
        f, db(m.wheel_longitudinal(w, [])), ":", color="0.25", lw=1.4, label="without absorber"
    )
    ax1.plot(
        f,
        db(m.wheel_longitudinal(w, absorbers)),
        "-",
        color="tab:red",
        lw=1.2,
        label=with_absorbers(len(absorbers)),
    )
    ax1.set_ylabel("|r² H_ww| [dB re 1 m/N]")
    ax1.set_title("(a) wheelset receptance in the longitudinal (rolling) direction", fontsize=10)
    ax1.legend(loc="upper right", fontsize=8)
    # Re G in a scaled unit (10^n per passage) rather than matplotlib's detached offset text
    peak = max(
        (float(np.nanmax(np.abs(c.growth))) for c in (result.without, result.with_absorbers)),
        default=0.0,
    )
    exponent = int(np.floor(np.log10(peak))) if np.isfinite(peak) and peak > 0 else 0
    scale = 10.0**-exponent
    for label, s, style, color in (
        ("without absorber", result.without, ":", "0.25"),
        (with_absorbers(len(absorbers)), result.with_absorbers, "-", "tab:red"),
    ):
        ax2.plot(f, scale * s.growth, style, color=color, lw=1.4, label=label)
        if np.any(s.flags):
            ax2.plot(
                f[s.flags],
                np.zeros(np.count_nonzero(s.flags)),
                "x",
                color=color,
                ms=4,
                label=f"{label}: roll-slip (linear model invalid)",
            )
        if np.isfinite(s.peak_growth):
            ax2.plot([s.peak_frequency_hz], [scale * s.peak_growth], "o", color=color, ms=4)
    ax2.axhline(0.0, color="0.5", lw=0.8)
    ax2.set_xlabel("frequency [Hz]")
    unit = "1" if exponent == 0 else f"$10^{{{exponent}}}$"
    ax2.set_ylabel(f"Re G [{unit} per wheel passage]")
    ax2.set_title("(b) corrugation growth coefficient (seed Eq. 16)", fontsize=10)
    ax2.legend(loc="upper right", fontsize=8)
    top = ax1.twiny()
    top.set_xlim(ax1.get_xlim())
    lo, hi = ax1.get_xlim()
    nice = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0])
    ticks: list[float] = []
    for t in nice:  # from short to long wavelengths = high to low frequency
        x = v / t
        if max(lo, 1e-9) < x < hi and (not ticks or v / ticks[-1] - x > 0.08 * (hi - lo)):
            ticks.append(float(t))
    top.set_xticks([v / t for t in ticks], [f"{t:g}" for t in ticks])
    top.set_xlabel(f"wavelength [m] (V = {v:g} m/s)")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    return fig


def plot_grinding(result: CorrugationResult, *, curves: int = 6) -> Figure:
    """Seed Figure 11: (a) amplitude vs time for several inertia ratios, (b) months between
    grindings vs inertia ratio."""
    plt = pyplot_module()
    m = result.model
    lam = result.inertia_ratios
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.6), layout="constrained")
    finite = np.isfinite(result.sweep_months)
    horizon = 1.5 * float(np.nanmax(result.sweep_months[finite])) if np.any(finite) else 12.0
    t = np.linspace(0.0, horizon, 400)
    passages = t * m.axles_per_day * DAYS_PER_MONTH
    pick = np.unique(np.linspace(0, lam.size - 1, min(curves, lam.size)).round().astype(int))
    cmap = plt.get_cmap("viridis")
    for i, k in enumerate(pick):
        g = result.sweep_peak_growth[k]
        if not np.isfinite(g):
            continue
        amp = amplitude_after(g, passages, initial_amplitude=m.initial_amplitude)
        ax1.semilogy(t, 2e3 * amp, color=cmap(i / max(len(pick) - 1, 1)), label=f"λ = {lam[k]:.3g}")
    ax1.axhline(
        2e3 * m.grinding_amplitude, color="tab:red", ls="--", lw=1.0, label="grinding limit"
    )
    ax1.set_ylim(2e3 * m.initial_amplitude * 0.8, 2e3 * m.grinding_amplitude * 3.0)
    ax1.set_xlabel("time since grinding [months]")
    ax1.set_ylabel("corrugation depth, peak to peak [mm]")
    ax1.set_title("(a) growth of the fastest wavelength", fontsize=10)
    ax1.legend(fontsize=8)
    ax2.plot(lam, result.sweep_months, "o-", color="k", ms=4)
    ax2.set_xlabel("inertia ratio λ [-]")
    ax2.set_ylabel("months between grindings")
    ax2.set_title("(b) grinding interval vs absorber inertia", fontsize=10)
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
    return fig


def mechanism_frequencies(result: CorrugationResult) -> list[tuple[str, float]]:
    """The wheelset's fixed frequencies inside the grid, for the constant-frequency lines:
    torsion modes and, with the flexible wheelset, free-free bending modes. [Hz]"""
    hi = float(result.frequency_hz[-1])
    tm = result.model.design.model  # type: ignore[attr-defined]
    out = [
        (f"torsion {n}", float(f))
        for n, f in zip(tm.mode_numbers, tm.frequencies_hz, strict=True)
        if n > 0 and f <= hi
    ]
    if result.model.flexible is not None:
        from dvatool.model.bending import mirror_symmetry, plane_modes

        line = result.model.flexible.line
        eigvals, vectors = plane_modes(line)
        freqs = np.sqrt(np.clip(eigvals, 0.0, None)) / TWO_PI
        sym = mirror_symmetry(line.x, vectors[0::2, :])
        for k, f in enumerate(freqs):
            if f <= hi:
                kind = "sym." if sym[k] >= 0 else "antisym."
                out.append((f"bending {k + 1} ({kind})", float(f)))
    return out


def plot_speed_map(result: CorrugationResult) -> Figure:
    """Re G over speed x wavelength, without and with absorbers, the worst contact at each
    point, with the constant-frequency lines wavelength = V / f of the wheelset's modes (a
    Campbell diagram of the corrugation)."""
    e = result.envelope
    plt = pyplot_module()
    fig, axes = plt.subplots(1, 2, figsize=(12.0, 5.0), layout="constrained", sharey=True)
    v = e.speeds
    lines = mechanism_frequencies(result)
    # linear axes: a mechanism at a fixed frequency f is the straight line l = V / f through
    # the origin; the wavelengths shown reach twice the longest such line (or the grid's)
    longest = v.max() / min([f for _, f in lines] or [e.frequency_hz[0]])
    top = min(v.max() / e.frequency_hz[0], 2.0 * longest)
    wl = np.linspace(v.min() / e.frequency_hz[-1], top, 400)
    maps = []
    for g in (e.growth_without, e.growth_with):
        # wavelength l at speed V is the frequency V / l (NaN outside the frequency grid)
        grid = np.full((v.size, wl.size), np.nan)
        for i, vi in enumerate(v):
            f = vi / wl
            inside = (f >= e.frequency_hz[0]) & (f <= e.frequency_hz[-1])
            grid[i, inside] = np.interp(f[inside], e.frequency_hz, g[i])
        maps.append(grid)
    finite = np.concatenate([m[np.isfinite(m)] for m in maps])
    limit = 1e5 * float(np.max(np.abs(finite))) if finite.size else 1.0
    from matplotlib.colors import SymLogNorm

    norm = SymLogNorm(linthresh=limit / 100.0, vmin=-limit, vmax=limit, base=10)
    cases = zip(axes, maps, ("without absorber", "with absorber(s)"), e.undefined, strict=True)
    for ax, grid, label, undefined in cases:
        mesh = ax.pcolormesh(
            v, wl, 1e5 * grid.T, cmap="RdBu_r", norm=norm, shading="nearest", rasterized=True
        )
        for n, (name, f) in enumerate(lines):
            style = "-" if name.startswith("torsion") else "--"
            ax.plot(v, v / f, style, color="k", lw=0.9)
            at = v.min() + (0.95 - 0.3 * (n % 3)) * (v.max() - v.min())
            ax.annotate(
                f"{name}: {f:.4g} Hz",
                (at, at / f),
                xytext=(0, 4),
                textcoords="offset points",
                ha="center",
                fontsize=7,
                rotation=0,
                bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7},
            )
        if np.any(undefined):
            lo_v = float(v[undefined].min())
            ax.axvspan(lo_v, v.max(), color="0.85", hatch="//", alpha=0.5, lw=0)
            ax.text(
                0.5 * (lo_v + v.max()),
                0.5 * top,
                "self-excited roll-slip:\nno linear growth",
                ha="center",
                va="center",
                fontsize=8,
            )
        ax.set_xlim(v.min(), v.max())
        ax.set_ylim(0.0, top)
        ax.set_xlabel("speed V [m/s]")
        ax.set_title(f"Re G, {label}", fontsize=10)
        ax.grid(True, alpha=0.2)
    axes[0].set_ylabel("corrugation wavelength [m]")
    fig.colorbar(
        mesh, ax=axes, label="Re G [10⁻⁵ per wheel passage] (red grows; log beyond 1 % of max)"
    )
    return fig


def plot_speed_months(result: CorrugationResult) -> Figure:
    """Months between grindings vs speed, without and with absorbers (the worst contact)."""
    e = result.envelope
    plt = pyplot_module()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.2), layout="constrained", sharex=True)
    ax1.plot(e.speeds, e.months[0], "o-", color="k", ms=3, label="without absorber")
    ax1.plot(e.speeds, e.months[1], "s-", color="tab:red", ms=3, label="with absorber(s)")
    for case, (color, label) in enumerate((("k", "without"), ("tab:red", "with"))):
        bad = e.undefined[case]
        if np.any(bad):
            ax1.plot(
                e.speeds[bad],
                np.full(bad.sum(), np.nanmax(e.months[np.isfinite(e.months)])),
                "x",
                color=color,
                label=f"{label}: roll-slip, undefined",
            )
    ax1.set_ylabel("months between grindings")
    ax1.set_yscale("log")
    ax1.legend(fontsize=8)
    ax1.set_title("(a) grinding interval vs speed (fastest wavelength, worst contact)", fontsize=10)
    ax2.plot(
        e.speeds, e.speeds / e.peak_frequency_hz[0], "o-", color="k", ms=3, label="without absorber"
    )
    ax2.plot(
        e.speeds,
        e.speeds / e.peak_frequency_hz[1],
        "s-",
        color="tab:red",
        ms=3,
        label="with absorber(s)",
    )
    ax2.set_xlabel("speed V [m/s]")
    ax2.set_ylabel("fastest-growing wavelength [m]")
    ax2.set_title("(b) wavelength of the growth peak", fontsize=10)
    ax2.legend(fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
    return fig
