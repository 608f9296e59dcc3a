"""The figure of ``dvatool diagnose --roughness``: the measured roughness spectrum, the peaks
that stand out of it, and the wavelengths V / f_c of the candidate mechanisms."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.io.plotting import pyplot_module, wrap_title

if TYPE_CHECKING:
    from dvatool.diagnose.run import DiagnoseResult

KIND_STYLE = {
    "torsion": ("tab:red", "torsion"),
    "bending-symmetric": ("tab:purple", "bending (sym.)"),
    "bending-antisymmetric": ("tab:purple", "bending (antisym.)"),
    "p2": ("tab:green", "P2"),
    "pinned-pinned": ("tab:brown", "pinned-pinned"),
}


def _mechanisms(result: DiagnoseResult) -> list[tuple[str, int | None, float, float]]:
    """(kind, mode, lower, upper frequency [Hz]) of every candidate of the roughness peaks,
    once each: one frequency (lower = upper), or a bending mode at speed from its backward to
    its forward whirl."""
    seen: dict[tuple[str, int | None], tuple[float, float]] = {}
    for d in result.diagnoses:
        if d.source != "roughness":
            continue
        for c in d.candidates:
            if c.whirl is not None:
                pair = (float(c.whirl_backward_hz), float(c.whirl_forward_hz))
            else:
                pair = (c.reference_frequency_hz, c.reference_frequency_hz)
            seen.setdefault((c.kind, c.mode), pair)
    return [(k, m, f0, f1) for (k, m), (f0, f1) in seen.items()]


def _mark_mechanisms(ax: Any, result: DiagnoseResult, speed: float, lo: float, hi: float) -> None:
    """Each candidate's wavelength V / f dashed and named (a bending mode at speed: the span
    between its backward and forward whirls, shaded, dashed at both ends); a name within 5 % of
    the previous one's wavelength goes to the top of the axes instead of the bottom (no
    overlap)."""
    shown = sorted(
        (speed / np.sqrt(f0 * f1), kind, mode, speed / f1, speed / f0)
        for kind, mode, f0, f1 in _mechanisms(result)
        if lo <= speed / np.sqrt(f0 * f1) <= hi
    )
    last = None
    for lam, kind, mode, lam0, lam1 in shown:
        colour, label = KIND_STYLE.get(kind, ("grey", kind))
        if lam1 > lam0:
            ax.axvspan(lam0, lam1, color=colour, alpha=0.18, lw=0)
            for x in (lam0, lam1):
                ax.axvline(x, color=colour, ls="--", lw=0.6, alpha=0.8)
        else:
            ax.axvline(lam, color=colour, ls="--", lw=0.9, alpha=0.8)
        crowded = last is not None and abs(np.log(lam / last[0])) < 0.05 and not last[1]
        ax.annotate(
            label + ("" if mode is None else f" {mode}"),
            (lam, 1.0 if crowded else 0.0),
            xycoords=("data", "axes fraction"),
            xytext=(2, -4 if crowded else 4),
            textcoords="offset points",
            rotation=90,
            va="top" if crowded else "bottom",
            ha="left",
            fontsize=7,
            color=colour,
        )
        last = (lam, crowded)


def _number_peaks(ax: Any, peaks: Any, heights: Any, rise: float) -> None:
    """Each peak's number (as in the table) at its wavelength [m] and height, ``rise`` points
    above it."""
    for k, (p, y) in enumerate(zip(peaks, heights, strict=True)):
        ax.annotate(
            str(k + 1),
            (p.wavelength_m, float(y)),
            xytext=(0, rise),
            textcoords="offset points",
            ha="center",
            fontsize=9,
            color="tab:red",
            weight="bold",
        )


def _over(speed: float) -> Any:
    """x -> speed / x (wavelength [m] <-> frequency [Hz]), 0 -> inf without a warning."""

    def convert(x: Any) -> Any:
        x = np.asarray(x, dtype=float)
        with np.errstate(divide="ignore"):
            return speed / x

    return convert


def plot_roughness(result: DiagnoseResult) -> Any:
    """One-third-octave levels [dB re 1 um] over wavelength (long wavelengths left, as EN 15610
    plots them) and, for a record, the narrowband PSD with its background and threshold; the
    peaks numbered as in the table, the candidate mechanisms' wavelengths V / f dashed, the
    frequency at the speed on the top axis."""
    plt = pyplot_module()
    rough = result.roughness
    found = [d for d in result.diagnoses if d.source == "roughness"]
    speed = found[0].speed if found else None
    record = rough.psd is not None
    fig, axes = plt.subplots(
        2 if record else 1, 1, figsize=(7.5, 7.0 if record else 4.2), layout="constrained"
    )
    axes = np.atleast_1d(axes)
    ok = np.isfinite(rough.band_levels_db)
    lam_b, lev_b = rough.band_wavelengths_m[ok], rough.band_levels_db[ok]
    ax = axes[0]
    order = np.argsort(lam_b)
    lam_s, lev_s = lam_b[order], lev_b[order]
    s_lo, s_hi = rough.wavelength_range_m
    if lam_s.size:
        mid = np.sqrt(lam_s[1:] * lam_s[:-1]) if lam_s.size > 1 else lam_s
        half = np.sqrt(lam_s[1] / lam_s[0]) if lam_s.size > 1 else 2.0 ** (1 / 6)
        edges = np.concatenate([[lam_s[0] / half], mid, [lam_s[-1] * half]])
        ax.stairs(lev_s, edges, baseline=None, color="k", lw=1.4, label="roughness level per band")
        ax.plot(lam_s, lev_s, "k.", ms=4)
        lo, hi = min(float(edges[0]), s_lo) / 1.15, max(float(edges[-1]), s_hi) * 1.15
    else:  # e.g. a record in mm read as m: no EN 15610 band (1 m ... 3.2 mm) within it
        ax.text(
            0.5,
            0.5,
            "no one-third-octave band (EN 15610, 1 m to 3.2 mm) within this record's wavelengths",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=8,
        )
        lo, hi = s_lo / 1.15, s_hi * 1.15
    if record:
        nu, s, b = rough.wavenumber, rough.psd, rough.background
        keep = nu > 0
        lam = 1.0 / nu[keep]
        ax2 = axes[1]
        ref = 1e-12  # (1 um)^2 per 1/m
        ax2.plot(lam, 10 * np.log10(s[keep] / ref), color="0.35", lw=0.7, label="PSD (Welch)")
        good = keep & np.isfinite(b) & (b > 0)
        ax2.plot(
            1.0 / nu[good],
            10 * np.log10(b[good] / ref),
            color="tab:blue",
            lw=1.0,
            label="background (running median)",
        )
        ax2.plot(
            1.0 / nu[good],
            10 * np.log10(b[good] / ref) + rough.threshold_db,
            color="tab:blue",
            lw=0.8,
            ls=":",
            label=f"threshold (+{rough.threshold_db:.1f} dB)",
        )
        ax2.axvspan(*rough.wavelength_range_m, color="0.9", zorder=-1, label="searched")
        ax2.set_ylabel("PSD [dB re 1 µm² m]")
        psd_db = 10 * np.log10(np.maximum(s, 1e-300) / ref)
        _number_peaks(
            ax2, rough.peaks, [np.interp(1.0 / p.wavelength_m, nu, psd_db) for p in rough.peaks], 4
        )
    if lam_b.size:
        _number_peaks(
            ax,
            rough.peaks,
            [
                np.interp(np.log(p.wavelength_m), np.log(lam_b[::-1]), lev_b[::-1])
                for p in rough.peaks
            ],
            5,
        )
    for a in axes:
        y0, y1 = a.get_ylim()
        a.set_ylim(y0, y1 + 0.1 * (y1 - y0))  # headroom for the peaks' numbers
        a.set_xscale("log")
        a.set_xlim(hi, lo)
        a.set_xlabel("wavelength [m]")
        a.grid(True, which="both", alpha=0.3)
        if speed is not None:
            _mark_mechanisms(a, result, speed, lo, hi)
            top = a.secondary_xaxis("top", functions=(_over(speed), _over(speed)))
            top.set_xlabel(f"frequency at {speed:g} m/s [Hz]")
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7, loc="upper right")
    ax.set_ylabel("roughness level [dB re 1 µm]")
    ax.set_title(
        wrap_title(
            ax,
            f"Measured roughness {Path(rough.file).name}: peaks numbered as in the table; "
            "dashed: the candidate mechanisms' wavelengths V / f (shaded: a bending mode "
            "between its backward and forward whirl at V)",
        ),
        fontsize=9,
    )
    return fig
