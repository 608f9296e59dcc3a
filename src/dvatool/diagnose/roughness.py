"""A measured rail roughness: its spectrum and the wavelengths that stand out of it
(``dvatool diagnose --roughness FILE``, docs/diagnose.md "From a measured roughness").

Two CSV forms (a header line, ``#`` comments, SI):

- a **record** ``distance_m, roughness_m``: the rail head's vertical profile along the rail
  [m, m] (a trolley or CAT record), uniformly sampled;
- a **spectrum** ``wavelength_m, level_db``: roughness levels in dB re 1 um per wavelength band
  (the one-third-octave form of EN 15610:2019 and ISO 3095:2013).

A record's one-sided PSD over wavenumber nu = 1/lambda [1/m] is Welch's estimate (Welch, IEEE
Trans. Audio Electroacoust. 15 (1967) 70-73: Hann window, 50 % overlap, linear detrend per
segment), S(nu) [m^2 / (1/m)]; its one-third-octave levels are
``L(lambda_c) = 10 log10(integral of S over the band / r0^2)``, r0 = 1 um, on the EN 15610
band series lambda_c = 10^(-n/10) m with edges lambda_c 2^(+-1/6).

A wavelength *stands out* of a record where S exceeds its background b(nu) (the running median
of S over +-1/3 octave, divided by the median of the estimate's chi^2_v / v distribution so that
it estimates the mean) by more than a threshold: the larger of ``prominence_db`` and the level
a chi^2_v / v estimate exceeds by chance in fewer than 1 % of records over all the bins searched
(Bonferroni; v = 2K / (1 + 2 (1 - 1/K) 0.167^2) for K Hann segments at 50 % overlap, Welch 1967).
The peak's wavelength is the parabolic interpolation of log S over the three bins at its top;
its power is the excess ``sum (S - b) d nu`` over the bins above b around it, its level
``10 log10(power / r0^2)`` and its amplitude ``sqrt(2 power)`` (the sinusoid of that power).
In a spectrum a band stands out when it is a local maximum exceeding the median of the three
bands on each side by ``prominence_db``; its wavelength is the parabolic interpolation of the
levels over log lambda, and its resolution the band's half width (1/6 octave, +-12 %).
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

R0 = 1e-6  # m, reference roughness of the dB levels (EN 15610, ISO 3095)
PROMINENCE_DB = 6.0  # dB, default least excess of a peak over its background
FALSE_ALARM = 0.01  # chance that noise alone makes one peak anywhere in the searched bins
MAX_PEAKS = 5  # peaks reported (largest power first)
MIN_RECORD = 256  # samples
MIN_BANDS = 7
MAX_LINES = 5_000_000
MAX_BYTES = 400_000_000
HANN_OVERLAP_CORRELATION = 0.167  # Hann window at 50 % overlap (Welch 1967, Table 1)
BANDS_M = 10.0 ** (-np.arange(0, 26) / 10.0)  # EN 15610 one-third-octave centres, 1 m..3.16 mm
HALF_BAND = 2.0 ** (1.0 / 6.0)
SEGMENT_BINS_MIN = 8  # a peak lies at least 8 bins above zero wavenumber (lambda <= L_seg / 8)
GAP_BINS = 2  # bins on each side of a bin left out of its background (Hann main lobe)
LEAST_BINS = 6  # bins on each side at least in a bin's background
MEDIAN_SAMPLES = 2001  # bins at most in one background median (a longer window is strided)
SPLIT_DB = 3.0  # two maxima in one region above the threshold are two peaks when the dip
# between them is this much below the lower one [dB]
SIDELOBE_DB = 25.0  # a maximum within SIDELOBE_BINS of a stronger one and this much lower is
SIDELOBE_BINS = 4  # that one's window sidelobe, not a peak
JITTER = 0.1  # positions may depart from the uniform grid by this fraction of the step
CORRUGATION_MAX_M = 0.5  # the longest wavelength to search when no mechanism sets it [m]
NYQUIST_MARGIN = 4  # a peak's wavelength is at least 4 samples
RESOLUTION_WARNING = 0.05  # relative wavelength resolution above which a warning is given


class RoughnessFileError(Exception):
    """A roughness file that cannot be used: one line per problem, without the file name."""

    def __init__(self, problems: list[str]) -> None:
        super().__init__("; ".join(problems))
        self.problems = problems


@dataclass(frozen=True)
class RoughnessPeak:
    """One wavelength that stands out of the roughness. SI."""

    wavelength_m: float
    resolution: float  # relative half width of the wavelength estimate [-]
    level_db: float  # the peak's own roughness level [dB re 1 um]
    excess_db: float  # the peak above its background [dB]
    amplitude_m: float | None  # the sinusoid of the peak's power [m] (a record only)
    harmonic_of: float | None = None  # the stronger peak's wavelength if this is its n-th [m]
    harmonic: int | None = None  # n

    def record(self) -> dict[str, object]:
        return {
            "wavelength_m": self.wavelength_m,
            "wavelength_resolution": self.resolution,
            "level_db": self.level_db,
            "excess_db": self.excess_db,
            "amplitude_m": self.amplitude_m,
            "harmonic_of_m": self.harmonic_of,
            "harmonic": self.harmonic,
        }


@dataclass(frozen=True)
class RoughnessSpectrum:
    """What ``diagnose --roughness`` found in a file. SI; wavenumbers [1/m]."""

    file: str
    form: str  # "record" or "spectrum"
    band_wavelengths_m: np.ndarray  # band centres [m]
    band_levels_db: np.ndarray  # [dB re 1 um]
    peaks: list[RoughnessPeak]
    threshold_db: float  # the excess a peak needed [dB]
    wavelength_range_m: tuple[float, float]  # where peaks were searched [m]
    samples: int | None = None  # record: number of samples
    spacing_m: float | None = None  # record: sample spacing [m]
    length_m: float | None = None  # record: its length [m]
    segment_m: float | None = None  # record: Welch segment length [m]
    averages: int | None = None  # record: Welch segments K
    rms_m: float | None = None  # record: RMS roughness after detrending [m]
    wavenumber: np.ndarray | None = None  # record: narrowband nu [1/m]
    psd: np.ndarray | None = None  # record: S(nu) [m^2 / (1/m)]
    background: np.ndarray | None = None  # record: b(nu) [m^2 / (1/m)]
    warnings: list[str] = field(default_factory=list)
    slips: list[str] = field(default_factory=list)  # likely unit slips (--strict: errors)

    def payload(self) -> dict[str, object]:
        return {
            "file": self.file,
            "form": self.form,
            "samples": self.samples,
            "spacing_m": self.spacing_m,
            "length_m": self.length_m,
            "segment_m": self.segment_m,
            "averages": self.averages,
            "rms_m": self.rms_m,
            "threshold_db": self.threshold_db,
            "wavelength_range_m": list(self.wavelength_range_m),
            "peaks": [p.record() for p in self.peaks],
            "bands": [
                {"wavelength_m": float(w), "level_db": float(v)}
                for w, v in zip(self.band_wavelengths_m, self.band_levels_db, strict=True)
                if np.isfinite(v)
            ],
        }


# --------------------------------------------------------------------------------------------
# reading
# --------------------------------------------------------------------------------------------

FORMS = {"record": ("distance_m", "roughness_m"), "spectrum": ("wavelength_m", "level_db")}


def read_roughness(path: str | Path) -> tuple[str, np.ndarray, np.ndarray]:
    """The form ("record" / "spectrum") and its two columns, as floats.

    Raises :class:`RoughnessFileError`: no such file, no header naming one of the forms, a line
    with another number of cells than the header, a cell that is not a number, a non-finite
    value, an axis that does not increase (a spectrum may also decrease), too few points.
    """
    from dvatool.io.csvtext import delimiter_problem, is_float

    p = Path(path)
    if not p.is_file():
        raise RoughnessFileError(["no such file" if not p.exists() else "is not a regular file"])
    if p.stat().st_size > MAX_BYTES:
        raise RoughnessFileError(
            [
                f"{p.stat().st_size / 1e6:.0f} MB: a roughness file over {MAX_BYTES / 1e6:.0f} MB "
                "is not read (decimate the record)"
            ]
        )
    try:
        text = p.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise RoughnessFileError([f"is not UTF-8 text (bad byte at offset {exc.start})"]) from None
    lines = text.splitlines()
    rows = [
        (n, line)
        for n, line in enumerate(lines, start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    expected = " or ".join(", ".join(c) for c in FORMS.values())
    if not rows:
        raise RoughnessFileError([f"no header line ({expected})"])
    if len(rows) - 1 > MAX_LINES:
        raise RoughnessFileError([f"{len(rows) - 1} data lines: at most {MAX_LINES} are read"])
    header_line, header = rows[0]
    delimiter = delimiter_problem(header, rows[1] if len(rows) > 1 else None)
    if delimiter:
        raise RoughnessFileError([f"line {header_line}: {delimiter}"])
    names = [c.strip().lower() for c in next(csv.reader([header]))]
    form = next((f for f, cols in FORMS.items() if all(c in names for c in cols)), None)
    if form is None:
        hint = ""
        if "distance" in names or "roughness" in names:
            hint = " (the columns carry their unit: distance_m, roughness_m, both in m)"
        raise RoughnessFileError(
            [
                f"line {header_line}: header {', '.join(names)}: expected the columns {expected}"
                + hint
            ]
        )
    cols = [names.index(c) for c in FORMS[form]]
    body = "\n".join(line for _, line in rows[1:])
    try:  # the fast path: every line well formed
        if not body.strip():
            arr = np.zeros((0, len(names)))  # a header alone: "0 points" below
        else:
            arr = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, dtype=float)
        if arr.shape[1] != len(names):
            raise ValueError
        data = arr[:, cols]
    except ValueError:
        problems = []
        for n, line in rows[1:]:
            cells = next(csv.reader([line]))
            if len(cells) != len(names):
                problems.append(f"line {n}: {len(cells)} cells, the header names {len(names)}")
            else:
                bad = [cells[c].strip() for c in cols if not is_float(cells[c])]
                if bad:
                    problems.append(f"line {n}: not a number: {bad[0]!r}")
            if len(problems) > 5:
                break
        if not problems:  # e.g. a number in an unused column that is not one
            data = np.array(
                [[float(next(csv.reader([line]))[c]) for c in cols] for _, line in rows[1:]]
            ).reshape(-1, 2)
        else:
            raise RoughnessFileError(
                problems[:5] + (["... and more bad lines"] if len(problems) > 5 else [])
            ) from None
    x, y = data[:, 0], data[:, 1]
    line_of = [n for n, _ in rows[1:]]
    problems = []
    for name, arr in ((FORMS[form][0], x), (FORMS[form][1], y)):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            problems.append(
                f"line {line_of[bad[0]]}: {name} is not finite ({arr[bad[0]]}; {bad.size} point(s))"
            )
    least = MIN_RECORD if form == "record" else MIN_BANDS
    if x.size < least:
        problems.append(f"{x.size} points: a {form} needs at least {least}")
    if problems:
        raise RoughnessFileError(problems)
    if form == "spectrum" and x[0] > x[-1]:
        x, y, line_of = x[::-1], y[::-1], line_of[::-1]
    step = np.diff(x)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        what = "repeated" if step[bad[0]] == 0 else "out-of-order"
        raise RoughnessFileError(
            [
                f"line {line_of[i]}: {what} {FORMS[form][0]} {x[i]:g} (after {x[i - 1]:g}): it "
                "must increase" + (" (or decrease)" if form == "spectrum" else "")
            ]
        )
    if form == "spectrum" and np.any(x <= 0):
        i = int(np.flatnonzero(x <= 0)[0])
        raise RoughnessFileError([f"line {line_of[i]}: wavelength_m must be > 0 (got {x[i]:g})"])
    return form, x, y


# --------------------------------------------------------------------------------------------
# the spectrum of a record
# --------------------------------------------------------------------------------------------


def welch_dof(segments: int) -> float:
    """Equivalent degrees of freedom of a Welch estimate of ``segments`` Hann segments at 50 %
    overlap (Welch 1967, only the neighbouring segments correlated). [-]"""
    k = max(int(segments), 1)
    return 2.0 * k / (1.0 + 2.0 * (1.0 - 1.0 / k) * HANN_OVERLAP_CORRELATION**2)


def segment_samples(n: int) -> int:
    """Welch segment length for ``n`` samples: ``n // 3``, five segments at 50 % overlap (the
    longest segments, the finest resolution, that still average five estimates), at least 64
    samples and at most n."""
    return int(min(n, max(64, n // 3)))


def record_psd(distance_m: np.ndarray, roughness_m: np.ndarray, nperseg: int | None = None):
    """Welch's one-sided PSD of a uniformly sampled record: (nu [1/m], S [m^2 / (1/m)],
    K segments, segment length [samples])."""
    from scipy.signal import welch

    dx = float((distance_m[-1] - distance_m[0]) / (distance_m.size - 1))
    n = nperseg or segment_samples(distance_m.size)
    nu, s = welch(
        roughness_m, fs=1.0 / dx, window="hann", nperseg=n, noverlap=n // 2, detrend="linear"
    )
    k = 1 + (distance_m.size - n) // (n - n // 2)
    return nu, s, k, n


def background_median(
    nu: np.ndarray,
    s: np.ndarray,
    ratio: float = 2.0 ** (1.0 / 3.0),
    *,
    gap: int = GAP_BINS,
    least: int = LEAST_BINS,
) -> np.ndarray:
    """The background of ``s`` at each bin: the median over nu / ratio ... nu ratio, leaving
    out the ``gap`` bins on each side of the bin itself (a Hann line's main lobe, so that a
    peak does not raise its own background), and widened to at least ``least`` bins on each
    side where the octave window holds fewer (low wavenumbers). A window of more than
    :data:`MEDIAN_SAMPLES` bins (a long record's high wavenumbers) takes every k-th of them:
    the median of thousands of chi^2 estimates is the same to a fraction of a dB, and the cost
    stays linear in the record's length. [unit of s]"""
    out = np.full_like(s, np.nan)
    n = nu.size
    lo = np.searchsorted(nu, nu / ratio, side="left")
    hi = np.searchsorted(nu, nu * ratio, side="right")
    for i in range(1, n):
        a = min(int(lo[i]), i - gap - least)
        b = max(int(hi[i]), i + gap + least + 1)
        left = s[max(a, 1) : max(i - gap, 1)]
        right = s[min(i + gap + 1, n) : min(b, n)]
        window = np.concatenate([left, right])
        if window.size > MEDIAN_SAMPLES:  # a long record's wide window: every k-th bin
            window = window[:: -(-window.size // MEDIAN_SAMPLES)]
        if window.size:
            out[i] = np.median(window)
    return out


def third_octave_levels(nu: np.ndarray, s: np.ndarray) -> np.ndarray:
    """EN 15610 one-third-octave band levels of a PSD [dB re 1 um] at :data:`BANDS_M` (NaN for
    a band the PSD does not cover): ``10 log10(integral_band S d nu / r0^2)``."""
    levels = np.full(BANDS_M.size, np.nan)
    dnu = nu[1] - nu[0]
    for i, lam in enumerate(BANDS_M):
        a, b = 1.0 / (lam * HALF_BAND), HALF_BAND / lam  # wavenumber edges [1/m]
        if a < nu[1] or b > nu[-1]:
            continue
        inside = (nu >= a) & (nu < b)
        if np.count_nonzero(inside) >= 2:
            levels[i] = 10.0 * np.log10(max(np.sum(s[inside]) * dnu, 1e-300) / R0**2)
    return levels


def _parabola(y0: float, y1: float, y2: float) -> float:
    """Offset in (-0.5, 0.5) of the top of the parabola through (-1, y0), (0, y1), (1, y2)."""
    d = y0 - 2.0 * y1 + y2
    return 0.0 if d >= 0 else float(np.clip(0.5 * (y0 - y2) / d, -0.5, 0.5))


def record_spectrum(
    distance_m: np.ndarray,
    roughness_m: np.ndarray,
    *,
    file: str = "",
    prominence_db: float = PROMINENCE_DB,
    max_peaks: int = MAX_PEAKS,
) -> RoughnessSpectrum:
    """The spectrum, one-third-octave levels and peaks of a measured record (module docstring)."""
    from scipy.signal import find_peaks
    from scipy.stats import chi2

    warnings: list[str] = []
    n = distance_m.size
    dx = float((distance_m[-1] - distance_m[0]) / (n - 1))
    drift = np.abs(distance_m - (distance_m[0] + dx * np.arange(n)))
    if float(np.max(drift)) > JITTER * dx:
        i = int(np.argmax(drift))
        raise RoughnessFileError(
            [
                f"distance_m: not uniformly sampled: sample {i + 1} (line order) is "
                f"{drift[i]:.3g} m from the uniform grid of the mean step {dx:.6g} m (at most "
                f"{100 * JITTER:.0f} % of a step): resample the record to a uniform spacing"
            ]
        )
    nu, s, k, nseg = record_psd(distance_m, roughness_m)
    seg_m = nseg * dx
    dnu = nu[1] - nu[0]
    lam_max = seg_m / SEGMENT_BINS_MIN
    lam_min = NYQUIST_MARGIN * dx
    searched = (nu >= 1.0 / lam_max) & (nu <= 1.0 / lam_min)
    rms = float(np.sqrt(np.sum(s[searched]) * dnu))  # RMS in the searched band [m]
    dof = welch_dof(k)
    bias = float(chi2.median(dof) / dof)
    background = background_median(nu, s) / bias
    m = int(np.count_nonzero(searched))
    chance_db = float(10.0 * np.log10(chi2.isf(FALSE_ALARM / max(m, 1), dof) / dof))
    threshold_db = max(prominence_db, chance_db)
    ratio_db = np.full_like(s, -np.inf)
    ok = searched & (background > 0) & (s > 0)
    ratio_db[ok] = 10.0 * np.log10(s[ok] / background[ok])
    level = 10.0 * np.log10(np.maximum(s, 1e-300))
    tops, _ = find_peaks(level, prominence=SPLIT_DB)
    tops = [int(t) for t in tops if ratio_db[t] > threshold_db]
    tops = _without_sidelobes(tops, level)
    peaks: list[RoughnessPeak] = []
    for n_top, top in enumerate(tops):
        # the peak's bins: above the background, not past the dip to a neighbouring peak
        left_end = 1 if n_top == 0 else tops[n_top - 1] + int(np.argmin(s[tops[n_top - 1] : top]))
        right_end = (
            nu.size - 1
            if n_top == len(tops) - 1
            else top + int(np.argmin(s[top : tops[n_top + 1] + 1]))
        )
        lo, hi = top, top
        while lo - 1 >= max(left_end, 1) and s[lo - 1] > background[lo - 1]:
            lo -= 1
        while hi + 1 <= right_end and s[hi + 1] > background[hi + 1]:
            hi += 1
        power = float(np.sum(s[lo : hi + 1] - background[lo : hi + 1]) * dnu)
        delta = _parabola(*np.log(s[top - 1 : top + 2])) if 0 < top < nu.size - 1 else 0.0
        nu_peak = float(nu[top] + delta * dnu)
        peaks.append(
            RoughnessPeak(
                wavelength_m=1.0 / nu_peak,
                resolution=float(0.5 * dnu / nu_peak),
                level_db=float(10.0 * np.log10(max(power, 1e-300) / R0**2)),
                excess_db=float(ratio_db[top]),
                amplitude_m=float(np.sqrt(2.0 * max(power, 0.0))),
            )
        )
    peaks = _harmonics(sorted(peaks, key=lambda p: -p.level_db))[:max_peaks]
    for p in peaks:
        if p.resolution > RESOLUTION_WARNING:
            need = p.wavelength_m / (2.0 * 0.02)  # segment for ±2 % [m]
            warnings.append(
                f"--roughness {file}: the {p.wavelength_m:.4g} m peak is resolved to "
                f"±{100 * p.resolution:.0f} % only (Welch segments of {seg_m:.3g} m): "
                f"a record of at least {3 * need:.3g} m fixes it to ±2 %"
            )
    slips, notes = _record_plausibility(file, dx, rms)
    warnings += notes
    return RoughnessSpectrum(
        file=file,
        form="record",
        band_wavelengths_m=BANDS_M.copy(),
        band_levels_db=third_octave_levels(nu, s),
        peaks=peaks,
        threshold_db=threshold_db,
        wavelength_range_m=(lam_min, lam_max),
        samples=n,
        spacing_m=dx,
        length_m=float(distance_m[-1] - distance_m[0]),
        segment_m=seg_m,
        averages=k,
        rms_m=rms,
        wavenumber=nu,
        psd=s,
        background=background,
        warnings=slips + warnings,
        slips=slips,
    )


def unsearched_warning(spectrum: RoughnessSpectrum, longest_m: float, why: str = "") -> str | None:
    """The warning for a record too short to search up to ``longest_m`` [m], the longest
    wavelength the case needs (``why`` says where it comes from); None when it does, or for a
    band spectrum. A record of L m searches up to L / 24 (Welch segments of L / 3, at least 8
    bins above zero wavenumber), so it needs 24 ``longest_m``."""
    if spectrum.form != "record" or spectrum.samples is None or spectrum.spacing_m is None:
        return None
    lam_max = spectrum.wavelength_range_m[1]
    if not lam_max < longest_m:
        return None
    length = spectrum.samples * spectrum.spacing_m
    return (
        f"--roughness {spectrum.file}: wavelengths above {lam_max:.3g} m are not searched (a "
        f"{length:.3g} m record: Welch segments of {spectrum.segment_m:.3g} m, 8 bins at least); "
        f"a record of {3 * SEGMENT_BINS_MIN * longest_m:.3g} m or longer searches up to "
        f"{longest_m:.3g} m" + (f" ({why})" if why else "")
    )


def _without_sidelobes(tops: list[int], level: np.ndarray) -> list[int]:
    """``tops`` (ascending bins) without the window sidelobes of a stronger top: within
    :data:`SIDELOBE_BINS` of it and :data:`SIDELOBE_DB` lower."""
    keep = []
    for t in tops:
        near = [u for u in tops if u != t and abs(u - t) <= SIDELOBE_BINS]
        if any(level[u] - level[t] >= SIDELOBE_DB for u in near):
            continue
        keep.append(t)
    return keep


ROUGHNESS_PLAUSIBLE_M = (1e-7, 1e-3)  # rail roughness, RMS: 0.1 um (ground) to 1 mm [m]
ROUGHNESS_TYPICAL_M = 1e-5  # the middle of that range on a log scale, for the likelier slip [m]
SPACING_SLIP_M = 0.5  # a record's sample spacing from which it is likely in mm [m]


def roughness_unit_slip(file: str, typical_m: float, how: str) -> str | None:
    """The warning for a record's roughness outside :data:`ROUGHNESS_PLAUSIBLE_M` (None
    inside): the file, the column, the typical value (``how``: which statistic) and what was
    expected, and the unit (mm, um) that puts it in the range, the likelier first (nearer
    :data:`ROUGHNESS_TYPICAL_M` on a log scale). ``typical_m`` [m]."""
    lo, hi = ROUGHNESS_PLAUSIBLE_M
    if lo <= typical_m <= hi:
        return None
    units = [(name, f) for name, f in (("mm", 1e-3), ("um", 1e-6)) if lo <= typical_m * f <= hi]
    units.sort(key=lambda u: abs(np.log10(typical_m * u[1] / ROUGHNESS_TYPICAL_M)))
    guess = " or ".join(f"{name} (x {_power(f)})" for name, f in units)
    return (
        f"{file}: roughness_m: {how} {typical_m:.3g} m; rail roughness is "
        f"{_power(lo)} to {_power(hi)} m (SI metres: microns to a fraction of a millimetre)"
        + (f": is it in {guess}?" if guess else "")
    )


def _power(x: float) -> str:
    """``1e-7``, not ``1e-07``."""
    mantissa, _, exponent = f"{x:.0e}".partition("e")
    return f"{mantissa}e{int(exponent)}"


def spacing_unit_slip(file: str, dx: float) -> str | None:
    """The warning for a record sampled :data:`SPACING_SLIP_M` apart or more (likely mm). [m]"""
    if dx < SPACING_SLIP_M:
        return None
    return (
        f"{file}: distance_m: sample spacing {dx:.3g} m; a roughness record is sampled every "
        "few mm: is distance_m in mm (x 1e-3)?"
    )


def detrended_rms(distance_m: np.ndarray, roughness_m: np.ndarray) -> float:
    """The RMS of a record about its least-squares straight line (an offset and a slope of
    the trolley's reference removed). [m]"""
    x = np.asarray(distance_m, dtype=float)
    y = np.asarray(roughness_m, dtype=float)
    if y.size < 3 or np.ptp(x) == 0.0:
        return float(np.sqrt(np.mean((y - np.mean(y)) ** 2))) if y.size else 0.0
    slope, offset = np.polyfit(x - x.mean(), y, 1)
    return float(np.sqrt(np.mean((y - offset - slope * (x - x.mean())) ** 2)))


def record_unit_slips(file: str, distance_m: np.ndarray, roughness_m: np.ndarray) -> list[str]:
    """Likely unit slips of a roughness record read by another command than diagnose (``dvatool
    scale``): its roughness by :func:`detrended_rms` (the whole record: a long-wave undulation
    counts here), its mean spacing. One line each, naming the file and column."""
    x = np.asarray(distance_m, dtype=float)
    out = [roughness_unit_slip(file, detrended_rms(x, roughness_m), "RMS (straight line removed)")]
    if x.size > 1:
        out.append(spacing_unit_slip(file, float((x[-1] - x[0]) / (x.size - 1))))
    return [line for line in out if line]


def spectrum_unit_slips(file: str, wavelength_m: np.ndarray, level_db: np.ndarray) -> list[str]:
    """Likely unit slips of a band spectrum: wavelengths beyond 5 m (mm?), a largest level
    beyond +-60 dB re 1 um (another reference?). One line each, naming the file and column."""
    slips = []
    if np.max(wavelength_m) > 5.0:
        slips.append(
            f"{file}: wavelength_m: up to {np.max(wavelength_m):.4g} m; a roughness "
            "spectrum spans about 1 mm to 1 m: is it in mm (x 1e-3)?"
        )
    if np.max(level_db) > 60.0 or np.max(level_db) < -60.0:
        slips.append(
            f"{file}: level_db: largest {np.max(level_db):.3g} dB; levels are "
            "dB re 1 um (corrugation: about -20 to +40 dB): is another reference used?"
        )
    return slips


def _record_plausibility(file: str, dx: float, rms: float) -> tuple[list[str], list[str]]:
    """(likely unit slips, other warnings) of a record's spacing [m] and RMS [m] at the
    searched wavelengths. Above the plausible roughness is a slip (``--strict``: an error);
    below it only a warning (a freshly ground rail may come close)."""
    slips, notes = [], []
    rough = roughness_unit_slip(f"--roughness {file}", rms, "RMS at the searched wavelengths")
    if rough and rms > ROUGHNESS_PLAUSIBLE_M[1]:
        slips.append(rough)
    elif rough:
        notes.append(rough)
    spacing = spacing_unit_slip(f"--roughness {file}", dx)
    if spacing:
        slips.append(spacing)
    if dx < SPACING_SLIP_M and dx > 0.02:
        notes.append(
            f"--roughness {file}: distance_m: sample spacing {dx:.3g} m resolves wavelengths of "
            f"{NYQUIST_MARGIN * dx:.3g} m and longer only (corrugation: 0.02-0.5 m)"
        )
    return slips, notes


def _harmonics(peaks: list[RoughnessPeak], *, bands: bool = False) -> list[RoughnessPeak]:
    """Mark a peak at lambda / n (n = 2, 3) of a stronger one: the stronger corrugation's
    waveform, not a mechanism of its own. ``peaks`` strongest first. A record's peaks must agree
    within twice their resolutions (+1 %); a band spectrum's within half their bands' widths
    (it cannot tell more: docs/diagnose.md)."""
    out: list[RoughnessPeak] = []
    for p in peaks:
        mark = None
        for q in out:
            if q.harmonic is not None:
                continue
            for order in (2, 3):
                tol = (
                    0.5 * (p.resolution + q.resolution)
                    if bands
                    else 2.0 * (p.resolution + q.resolution) + 0.01
                )
                if abs(p.wavelength_m * order / q.wavelength_m - 1.0) <= tol:
                    mark = (q.wavelength_m, order)
                    break
            if mark:
                break
        if mark:
            p = RoughnessPeak(**{**p.__dict__, "harmonic_of": mark[0], "harmonic": mark[1]})
        out.append(p)
    return out


# --------------------------------------------------------------------------------------------
# a spectrum given in bands
# --------------------------------------------------------------------------------------------


def band_spectrum(
    wavelength_m: np.ndarray,
    level_db: np.ndarray,
    *,
    file: str = "",
    prominence_db: float = PROMINENCE_DB,
    max_peaks: int = MAX_PEAKS,
) -> RoughnessSpectrum:
    """Peaks of a band spectrum (module docstring); ``wavelength_m`` increasing."""
    warnings: list[str] = []
    ratios = wavelength_m[1:] / wavelength_m[:-1]
    half = float(np.sqrt(np.median(ratios)))  # the bands' half width, as a wavelength ratio
    if np.max(ratios) / np.min(ratios) > 1.1:
        warnings.append(
            f"--roughness {file}: the wavelengths are not evenly spaced on a log scale "
            f"(band ratios {np.min(ratios):.3g}-{np.max(ratios):.3g}): "
            "each peak's resolution is taken as "
            "half the median band"
        )
    slips = spectrum_unit_slips(f"--roughness {file}", wavelength_m, level_db)
    peaks: list[RoughnessPeak] = []
    n = level_db.size
    for i in range(1, n - 1):
        if not (level_db[i] > level_db[i - 1] and level_db[i] >= level_db[i + 1]):
            continue
        around = np.concatenate([level_db[max(0, i - 3) : i], level_db[i + 1 : i + 4]])
        excess = float(level_db[i] - np.median(around))
        if excess < prominence_db:
            continue
        delta = _parabola(level_db[i - 1], level_db[i], level_db[i + 1])
        lam = float(
            np.exp(np.log(wavelength_m[i]) + delta * np.log(ratios[i if delta > 0 else i - 1]))
        )
        peaks.append(
            RoughnessPeak(
                wavelength_m=lam,
                resolution=half - 1.0,
                level_db=float(level_db[i]),
                excess_db=excess,
                amplitude_m=None,
            )
        )
    peaks = _harmonics(sorted(peaks, key=lambda p: -p.level_db), bands=True)[:max_peaks]
    if peaks:
        warnings.append(
            f"--roughness {file}: a band spectrum fixes a wavelength to "
            f"±{100 * (half - 1):.0f} % (half a band), about a mechanism's ±10 % band: "
            "give the measured record "
            "(distance_m, roughness_m) for a sharper attribution"
        )
    return RoughnessSpectrum(
        file=file,
        form="spectrum",
        band_wavelengths_m=wavelength_m[::-1].copy(),
        band_levels_db=level_db[::-1].copy(),
        peaks=peaks,
        threshold_db=prominence_db,
        wavelength_range_m=(float(wavelength_m[1]), float(wavelength_m[-2])),
        warnings=slips + warnings,
        slips=slips,
    )


def roughness_spectrum(
    path: str | Path, *, prominence_db: float = PROMINENCE_DB, max_peaks: int = MAX_PEAKS
) -> RoughnessSpectrum:
    """Read a roughness file (either form) and find its peaks. Raises RoughnessFileError."""
    form, x, y = read_roughness(path)
    if form == "record":
        return record_spectrum(
            x, y, file=str(path), prominence_db=prominence_db, max_peaks=max_peaks
        )
    return band_spectrum(x, y, file=str(path), prominence_db=prominence_db, max_peaks=max_peaks)
