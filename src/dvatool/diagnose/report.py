"""``dvatool diagnose`` result record: JSON payload and tables (``io.render`` does the rest)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dvatool.diagnose.run import BAND, Candidate, DiagnoseResult
from dvatool.io.render import Column, Table

CANDIDATE_COLUMNS = [
    Column("rank", "rank", "d"),
    Column("kind", "mechanism", "s"),
    Column("mode", "mode", "s"),
    Column("frequency_hz", "f [Hz]", ".5g"),
    Column("reference_frequency_hz", "growth peak [Hz]", ".5g"),
    Column("offset_percent", "offset [%]", "+.1f"),
    Column("growth_peak", "Re G peak [1/passage]", ".3e"),
    Column("growth_band_max", "band max [1/passage]", ".3e"),
    Column("growth_peak_with", "band max with [1/passage]", ".3e"),
    Column("receptance_change_db", "R_xx peak change [dB]", ".1f"),
    Column("whirl_backward_hz", "backward whirl at V [Hz]", ".5g"),
    Column("whirl_forward_hz", "forward whirl at V [Hz]", ".5g"),
]


ROUGHNESS_COLUMNS = [
    Column("peak", "peak", "d"),
    Column("wavelength_m", "wavelength [m]", ".4g"),
    Column("resolution_percent", "± [%]", ".1f"),
    Column("level_db", "level [dB re 1 um]", ".1f"),
    Column("excess_db", "above background [dB]", ".1f"),
    Column("amplitude_m", "amplitude [m]", ".3g"),
    Column("frequency_hz", "f [Hz]", ".4g"),
    Column("mechanism", "first candidate", "s"),
    Column("harmonic", "harmonic", "s"),
]


def _finite(x: float | None) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def candidate_record(rank: int, c: Candidate) -> dict[str, Any]:
    return {
        "rank": rank,
        "kind": c.kind,
        "mode": c.mode,
        "frequency_hz": c.frequency_hz,
        "reference_frequency_hz": c.reference_frequency_hz,
        "offset": c.offset,
        "offset_percent": 100.0 * c.offset,
        "in_band": c.in_band,
        "in_growth_model": c.in_growth_model,
        "growth_peak": _finite(c.growth_peak),
        "growth_band_max": _finite(c.growth_band_max),
        "growth_peak_with": _finite(c.growth_peak_with),
        "absorber_growth_ratio": _finite(c.absorber_growth_ratio),
        "receptance_change_db": _finite(c.receptance_change_db),
        "description": c.description,
        "whirl": c.whirl,
        "whirl_backward_hz": c.whirl_backward_hz,
        "whirl_forward_hz": c.whirl_forward_hz,
        "whirl_frequency_hz": c.whirl_frequency_hz,
    }


@dataclass(frozen=True)
class DiagnoseReport:
    """``dvatool diagnose``: per measured wavelength, the candidate mechanisms, best first."""

    result: DiagnoseResult

    def payload(self) -> dict[str, Any]:
        r = self.result
        return {
            "name": r.name,
            "growth_model": r.growth_model,
            "bending_model": r.bending,
            "absorbers": list(r.absorbers),
            "band": BAND,
            "wavelengths": [
                {
                    "wavelength_m": d.wavelength_m,
                    "speed": d.speed,
                    "frequency_hz": d.frequency_hz,
                    "growth": _finite(d.growth),
                    "growth_with": _finite(d.growth_with),
                    "verdict": d.verdict,
                    "source": d.source,
                    "remark": d.remark,
                    "candidates": [candidate_record(i + 1, c) for i, c in enumerate(d.candidates)],
                }
                for d in r.diagnoses
            ],
            "roughness": None if r.roughness is None else r.roughness.payload(),
            "warnings": list(r.warnings),
        }

    def roughness_table(self) -> Table:
        """The peaks of ``--roughness``: wavelength, resolution, level, excess, amplitude, the
        frequency at the speed and the first candidate."""
        rough = self.result.roughness
        found = [d for d in self.result.diagnoses if d.source == "roughness"]
        rows = []
        for k, (p, d) in enumerate(zip(rough.peaks, found, strict=True)):
            top = d.candidates[0] if d.candidates else None
            rows.append(
                {
                    "peak": k + 1,
                    "wavelength_m": p.wavelength_m,
                    "resolution_percent": 100.0 * p.resolution,
                    "level_db": p.level_db,
                    "excess_db": p.excess_db,
                    "amplitude_m": p.amplitude_m,
                    "frequency_hz": d.frequency_hz,
                    "mechanism": "-"
                    if top is None
                    else top.kind + ("" if top.mode is None else f" {top.mode}"),
                    "harmonic": "-"
                    if p.harmonic is None
                    else f"{p.harmonic} x of {p.harmonic_of:.4g} m",
                }
            )
        what = (
            f"record of {rough.length_m:.4g} m, {rough.samples} samples at "
            f"{1e3 * rough.spacing_m:.3g} mm, RMS {1e6 * rough.rms_m:.3g} um at the searched "
            "wavelengths; Welch: "
            f"{rough.averages} Hann segments of "
            f"{rough.segment_m:.3g} m"
            if rough.form == "record"
            else f"band spectrum, {rough.band_wavelengths_m.size} bands"
        )
        lo, hi = rough.wavelength_range_m
        speed = found[0].speed if found else None
        return Table(
            f"Roughness {rough.file}: the wavelengths that stand out ({what})",
            ROUGHNESS_COLUMNS,
            rows,
            name="roughness_peaks",
            notes=[
                f"searched {lo:.3g}-{hi:.3g} m; a peak stands {rough.threshold_db:.1f} dB or more "
                "above its background (docs/diagnose.md); level: the peak's own power, dB re 1 um"
                + ("" if speed is None else f"; f = V / l at V = {speed:g} m/s")
            ]
            + ([] if rows else ["no wavelength stands out: no corrugation to attribute"]),
        )

    def roughness_tables(self) -> dict[str, Table]:
        """For ``--out``: the one-third-octave levels and (a record) the narrowband PSD."""
        rough = self.result.roughness
        bands = [
            {"wavelength_m": float(w), "level_db": float(v)}
            for w, v in zip(rough.band_wavelengths_m, rough.band_levels_db, strict=True)
            if np.isfinite(v)
        ]
        out = {
            "roughness_bands": Table(
                "Roughness level per band (one-third octave for a record: EN 15610)",
                [
                    Column("wavelength_m", "wavelength [m]", ".5g"),
                    Column("level_db", "level [dB re 1 um]", ".2f"),
                ],
                bands,
                name="roughness_bands",
            )
        }
        if rough.psd is not None:
            keep = rough.wavenumber > 0
            out["roughness_psd"] = Table(
                "Roughness PSD (Welch)",
                [
                    Column("wavenumber", "wavenumber [1/m]", ".6g"),
                    Column("wavelength_m", "wavelength [m]", ".6g"),
                    Column("psd", "PSD [m^2 m]", ".6e"),
                    Column("background", "background [m^2 m]", ".6e"),
                ],
                [
                    {
                        "wavenumber": float(n),
                        "wavelength_m": float(1.0 / n),
                        "psd": float(p),
                        "background": None if not np.isfinite(b) else float(b),
                    }
                    for n, p, b in zip(
                        rough.wavenumber[keep], rough.psd[keep], rough.background[keep], strict=True
                    )
                ],
                name="roughness_psd",
            )
        return out

    def tables(self) -> list[Table]:
        out = []
        if self.result.roughness is not None:
            out.append(self.roughness_table())
        for d in self.result.diagnoses:
            rows = []
            for i, c in enumerate(d.candidates):
                rec = candidate_record(i + 1, c)
                rec["mode"] = "-" if c.mode is None else str(c.mode)
                rows.append(rec)
            notes = ([f"{d.remark}."] if d.remark else []) + [f"→ {d.verdict}"]
            if d.growth is not None:
                notes.append(
                    f"Re G at {d.frequency_hz:.4g} Hz (worst contact): {d.growth:.3e} per "
                    f"passage without absorbers, {d.growth_with:.3e} with."
                )
            notes.append(
                f"band ±{100 * (BAND - 1):.0f} % around each mechanism; offset = f / growth "
                "peak - 1 (natural frequency where not in the growth model; a bending mode's "
                "whirl nearer f, the wheelset spinning at V / r); '-': not in the growth model."
            )
            out.append(
                Table(
                    ("Roughness peak: w" if d.source == "roughness" else "W")
                    + f"avelength {d.wavelength_m:.4g} m at {d.speed:g} m/s "
                    f"({3.6 * d.speed:.3g} km/h): f = V / l = {d.frequency_hz:.4g} Hz",
                    CANDIDATE_COLUMNS,
                    rows,
                    name=f"diagnose_{len([t for t in out if t.name.startswith('diagnose_')]) + 1}",
                    notes=notes,
                )
            )
        return out
