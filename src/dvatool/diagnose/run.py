"""Which mechanism fixes a measured corrugation wavelength (``dvatool diagnose``).

A corrugation of wavelength l at speed V is a phenomenon at the fixed frequency f = V / l
(Grassie, Proc. IMechE F 223 (2009) 581-596: every documented type is a constant-frequency
one; physics.md §8). The candidates are the wheelset's torsion modes (seed), its bending modes
(Torstensson & Nielsen, Wear 271 (2011)), the P2 resonance (the unsprung mass on the track's
stiffness) and the rail's pinned-pinned resonance.

Ranking (docs/diagnose.md):

- With ``[operation] [vehicle] [track] [wear]`` the growth model (seed Eq. 16, every contact,
  the worst) is evaluated at the measured speed over the band ``f_c / 1.1 ... 1.1 f_c`` of each
  candidate in the model; the candidate's reference frequency is then its growth peak in that
  band (where the mechanism makes roughness grow), else its natural frequency. Torsion is in the
  model through R_xx, P2 and pinned-pinned through R_zz, bending only with ``[vehicle]
  wheelset = "flexible"``.
- Candidates are ordered: those whose band holds f first, then those that make roughness grow
  (peak Re G > 0, or not in the growth model: unknown), then by nearness |ln(f / f_ref)|.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.corrugation.run import p2_estimate_hz
from dvatool.corrugation.track import pinned_pinned_frequency_hz
from dvatool.model.wheelset import TWO_PI

if TYPE_CHECKING:
    from dvatool.config import Config

BAND = 1.1  # a candidate's band: f_c / BAND ... BAND f_c
LISTED = 2.5  # candidates within a factor LISTED of the measured frequency are listed
GRID_PER_DECADE = 1000  # growth grid: f = 10^(k / 1000) Hz, the same points for every query
WAVELENGTH_PLAUSIBLE_M = 3.0  # a longer --wavelength is likely a unit slip (mm) [m]
ABSORBER_HELPS = 0.8  # growth peak with / without below which the absorber is said to help


@dataclass(frozen=True)
class Candidate:
    """One mechanism that could fix the wavelength. SI; Hz."""

    kind: str  # "torsion", "bending-symmetric", "bending-antisymmetric", "p2", "pinned-pinned"
    mode: int | None  # torsion / bending mode number; None for the track mechanisms
    frequency_hz: float  # natural frequency [Hz]
    reference_frequency_hz: float  # its growth peak in its band, else frequency_hz [Hz]
    offset: float  # f_measured / reference_frequency - 1 [-]
    in_band: bool  # the measured frequency lies in the candidate's band
    in_growth_model: bool
    growth_peak: float | None = None  # Re G at the reference frequency, without absorbers [-]
    growth_band_max: float | None = None  # Re G, without absorbers, max over the band [-]
    growth_peak_with: float | None = None  # Re G max over the band with the absorbers [-]
    receptance_change_db: float | None = None  # torsion: peak |R_xx| change by the absorbers
    description: str = ""
    # a bending mode of the spinning wheelset at the speed (docs/bending.md "At speed"): its
    # backward and forward whirl, and which of them is nearer the measured frequency [Hz]
    whirl_backward_hz: float | None = None
    whirl_forward_hz: float | None = None
    whirl: str | None = None  # "backward" / "forward": the one nearer, None: not a bending mode

    @property
    def whirl_frequency_hz(self) -> float | None:
        """The nearer whirl's frequency at the speed (None: no whirl). [Hz]"""
        if self.whirl is None:
            return None
        return self.whirl_backward_hz if self.whirl == "backward" else self.whirl_forward_hz

    @property
    def grows(self) -> bool | None:
        """Whether the growth model makes roughness grow in the band (None: not modelled)."""
        if not self.in_growth_model or self.growth_peak is None:
            return None
        return self.growth_peak > 0.0

    @property
    def absorber_growth_ratio(self) -> float | None:
        """Largest Re G over the band with / without the configured absorbers (0 when nothing
        grows there with them). [-]"""
        base, now = self.growth_band_max, self.growth_peak_with
        if base is None or now is None or base <= 0:
            return None
        return max(now, 0.0) / base


@dataclass(frozen=True)
class Diagnosis:
    """One measured wavelength at one speed, candidates best first."""

    wavelength_m: float
    speed: float  # m/s
    frequency_hz: float
    candidates: list[Candidate]
    growth: float | None = None  # Re G at the measured frequency, worst contact, without
    growth_with: float | None = None  # the same with the absorbers
    verdict: str = ""
    source: str = "given"  # "given" (--wavelength) or "roughness" (a peak of --roughness)
    remark: str = ""  # e.g. a roughness peak that is a harmonic of a stronger one
    roll_slip: str = ""  # where the creep loop is unstable without absorbers ("at 62.5 Hz")


@dataclass(frozen=True)
class DiagnoseResult:
    name: str
    diagnoses: list[Diagnosis]
    absorbers: list[str]
    growth_model: bool
    bending: bool
    warnings: list[str] = field(default_factory=list)
    roughness: Any = None  # the measured roughness' RoughnessSpectrum (--roughness), or None

    @property
    def flags(self) -> list[str]:
        """Likely unit slips in the roughness file (``--strict`` makes them errors)."""
        return [] if self.roughness is None else list(self.roughness.slips)


P2_GRID = (20.0, 250.0, 1200)  # the grid's anchor and spacing: 20 Hz, 1199 steps to 250 Hz
P2_SPAN = 4.0  # the search spans f_est / 4 ... 4 f_est


def p2_frequency_hz(model: Any) -> float | None:
    """The P2 resonance: the lowest local maximum of the wheel-rail contact force per unit
    roughness, ``|1 / (R_zz^wheel + R_zz^rail + 1 / k_c)|``, between a quarter and four times
    :func:`p2_estimate_hz` (the unsprung mass on the track's stiffness: at full scale about
    20-250 Hz, at a quarter-scale rig 4 x that), at the first contact; None if there is none.
    The grid is log-spaced and anchored at 20 Hz (1,200 points from 20 to 250 Hz); its
    maximum is refined between its neighbours (bounded Brent), so that the resonance does not
    depend on where the grid's points fall. [Hz]"""
    f0, f1, n = P2_GRID
    lo, step = np.log10(f0), (np.log10(f1) - np.log10(f0)) / (n - 1)  # as np.geomspace
    est = p2_estimate_hz(model)
    if not np.isfinite(est) or est <= 0.0:
        return None
    k0 = np.floor((np.log10(est / P2_SPAN) - lo) / step)
    k1 = np.ceil((np.log10(est * P2_SPAN) - lo) / step)
    f = 10.0 ** (lo + np.arange(k0, k1 + 1) * step)
    w = TWO_PI * f
    force = np.abs(1.0 / (model.vertical(w) + 1.0 / model.contact.stiffness))
    peaks = np.flatnonzero((force[1:-1] > force[:-2]) & (force[1:-1] >= force[2:])) + 1
    if not peaks.size:
        return None
    from dvatool.model.peaks import refine_max

    k = int(peaks[0])  # refined between the grid's neighbours (the same at every scale)

    def force_at(x: float) -> float:
        wx = np.array([TWO_PI * x])
        return float(np.abs(1.0 / (model.vertical(wx) + 1.0 / model.contact.stiffness))[0])

    x, _ = refine_max(force_at, f[k - 1], f[k + 1], float(f[k]), force[k], xatol=1e-7 * f[k])
    return x


def _torsion_change_db(design: Any, frequency_hz: float) -> float | None:
    """Change of the peak |R_xx| near a torsion mode (f/1.25 ... 1.25 f) at the worst response
    station by the configured absorbers: 20 log10(without / with). [dB]"""
    if not design.absorbers:
        return None
    f = np.geomspace(frequency_hz / 1.25, frequency_hz * 1.25, 1500)
    worst = None
    for station in design.response_stations:
        r0 = np.abs(design.receptance(f, with_absorbers=False, station=station)).max()
        r1 = np.abs(design.receptance(f, with_absorbers=True, station=station)).max()
        db = float(20.0 * np.log10(r0 / r1))
        worst = db if worst is None else min(worst, db)
    return worst


def _growth_grid(config: Config, model: Any, speed: float, f_lo: float, f_hi: float, file: str):
    from dvatool.corrugation.envelope import speed_envelope

    # anchored at 1 Hz, so that a mechanism's growth peak and band maximum are the same numbers
    # whatever wavelength asks for them (a grid spanning each query's own range moved them)
    k = np.arange(
        np.floor(np.log10(f_lo) * GRID_PER_DECADE), np.ceil(np.log10(f_hi) * GRID_PER_DECADE) + 1
    )
    f = 10.0 ** (k / GRID_PER_DECADE)
    e = speed_envelope(config, model, np.array([speed]), f, file)
    return f, e.growth_without[0], e.growth_with[0]


def _growth_point(config: Config, model: Any, speed: float, file: str):
    """Re G [-] at one frequency [Hz], the worst contact, without (case 0) or with (case 1) the
    absorbers, at ``speed`` [m/s]: the grid's quantity (:func:`_growth_grid`, a contact in
    roll-slip left out, NaN when all are) between its points."""
    from dvatool.corrugation.envelope import operating_point_at, point_growth

    op = operating_point_at(config, float(speed), file)
    installed = list(model.design.absorbers)
    bare = model
    if model.ring_masses:
        from dvatool.corrugation.run import build_corrugation

        bare = build_corrugation(config, file, design=model.design)

    def at(f_hz: float, case: int) -> float:
        out = np.nan
        for c in model.contacts:
            growth, slips = point_growth(model, bare, c, installed if case else [], op, f_hz)
            if not slips:
                out = np.fmax(out, growth)
        return float(out)

    return at


def _refine(f: np.ndarray, g: np.ndarray, k: int, point) -> tuple[float, float]:
    """Re G [-] and frequency [Hz] of the grid's local maximum ``k`` refined between its
    neighbours by bounded Brent on ``point`` (as ``dvatool corrugation`` refines its peaks), so
    that the peak does not depend on where the grid's points fall (a full-scale wheelset and
    its scaled rig, physics.md §5). Without ``point`` or finite neighbours: the grid's."""
    from dvatool.model.peaks import refine_max

    if point is None or not (0 < k < f.size - 1) or not np.all(np.isfinite(g[k - 1 : k + 2])):
        return float(g[k]), float(f[k])
    x, y = refine_max(
        point, float(f[k - 1]), float(f[k + 1]), float(f[k]), float(g[k]), xatol=1e-7 * f[k]
    )
    return y, x


def _band_peak(
    f: np.ndarray, g: np.ndarray, centre: float, point=None
) -> tuple[float | None, float]:
    """The largest interior local maximum of Re G in the band around ``centre`` [Hz] and its
    frequency, refined (:func:`_refine`, ``point``: Re G at one frequency); without one (the
    band on a neighbour's flank) Re G at ``centre`` itself."""
    inside = np.flatnonzero((f >= centre / BAND) & (f <= centre * BAND))
    if inside.size < 3:
        return None, centre
    gi = g[inside]
    interior = np.flatnonzero((gi[1:-1] > gi[:-2]) & (gi[1:-1] >= gi[2:])) + 1
    interior = interior[np.isfinite(gi[interior])]
    if interior.size == 0:
        # Re G at the centre itself (not interpolated between grid points: the same at scale)
        at = float(point(centre)) if point is not None else float(np.interp(centre, f, g))
        return (at if np.isfinite(at) else None), centre
    k = interior[int(np.argmax(gi[interior]))]
    return _refine(f, g, int(inside[k]), point)


def _band_max(f: np.ndarray, g: np.ndarray, centre: float, point=None) -> float | None:
    """The largest Re G over the band around ``centre`` [Hz], an interior maximum refined as
    :func:`_refine`. [-]"""
    inside = np.flatnonzero((f >= centre / BAND) & (f <= centre * BAND) & np.isfinite(g))
    if inside.size == 0:
        return None
    k = int(inside[np.argmax(g[inside])])
    if f[max(k - 1, 0)] >= centre / BAND and f[min(k + 1, f.size - 1)] <= centre * BAND:
        return _refine(f, g, k, point)[0]
    if point is not None:  # the largest at an edge: the band's exact edges, not grid points
        edges = [point(centre / BAND), point(centre * BAND)]
        interior = inside[(inside > 0) & (inside < f.size - 1)]
        best = max((x for x in edges if np.isfinite(x)), default=-np.inf)
        top = [
            _refine(f, g, int(j), point)[0]
            for j in interior
            if g[j] > g[j - 1] and g[j] >= g[j + 1] and np.isfinite(g[j])
        ]
        return float(max([best, *top])) if np.isfinite(max([best, *top])) else float(g[k])
    return float(g[k])


def mechanisms(config: Config, design: Any, corrugation: Any, file: str) -> list[dict[str, Any]]:
    """Every candidate mechanism of the config: kind, mode, natural frequency [Hz], whether the
    growth model holds it, and a description."""
    from dvatool.model.schema import has_bending

    out: list[dict[str, Any]] = []
    tm = design.model
    for n, f in zip(tm.mode_numbers, tm.frequencies_hz, strict=True):
        if n > 0:
            out.append(
                {
                    "kind": "torsion",
                    "mode": int(n),
                    "frequency_hz": float(f),
                    "in_growth_model": corrugation is not None,
                    "description": f"wheelset torsion mode {int(n)}",
                }
            )
    if has_bending(config.wheelset):
        from dvatool.model.bending import bending_modes, shaft_line_of

        stations, shafts = shaft_line_of(config.wheelset)
        bm = bending_modes(stations, shafts, count=12)
        flexible = corrugation is not None and corrugation.flexible is not None
        for k in bm.in_plane("vertical"):
            out.append(
                {
                    "kind": f"bending-{bm.symmetry[k]}",
                    "mode": int(bm.numbers[k]),
                    "frequency_hz": float(bm.frequencies_hz[k]),
                    "in_growth_model": flexible,
                    "description": f"wheelset bending mode {int(bm.numbers[k])} "
                    f"({bm.symmetry[k]}, free-free; vertical and lateral)",
                }
            )
    p2 = None if corrugation is None else p2_frequency_hz(corrugation)
    if p2 is not None:
        out.append(
            {
                "kind": "p2",
                "mode": None,
                "frequency_hz": p2,
                "in_growth_model": True,
                "description": "P2 resonance: the unsprung mass on the track's stiffness "
                "(peak of the contact force per unit roughness)",
            }
        )
    if corrugation is not None:
        if corrugation.track_model == "discrete":
            out.append(
                {
                    "kind": "pinned-pinned",
                    "mode": None,
                    "frequency_hz": pinned_pinned_frequency_hz(
                        corrugation.rail, corrugation.support.spacing
                    ),
                    "in_growth_model": True,
                    "description": "rail pinned-pinned resonance (half a bending wave "
                    "between sleepers)",
                }
            )
    return out


def diagnose_one(
    config: Config,
    design: Any,
    corrugation: Any,
    found: list[dict[str, Any]],
    wavelength: float,
    speed: float,
    file: str,
    whirl: dict[int, tuple[float, float]] | None = None,
) -> Diagnosis:
    """Candidates for one (wavelength [m], speed [m/s]), best first, and the verdict.

    ``whirl``: {bending mode number: (backward, forward) whirl at this speed [Hz]} (None: the
    modes at rest). A bending mode outside the growth model is then judged at the whirl
    nearer the measured frequency: the frequency a contact fixed in space sees."""
    f = speed / wavelength
    whirl = whirl or {}

    def at_speed(c: dict[str, Any]) -> tuple[float, str | None]:
        pair = whirl.get(c["mode"]) if c["kind"].startswith("bending") else None
        if pair is None or not all(np.isfinite(pair)):
            return c["frequency_hz"], None
        b, fw = pair
        return (b, "backward") if abs(np.log(f / b)) <= abs(np.log(f / fw)) else (fw, "forward")

    near = [c for c in found if any(f / LISTED <= x <= f * LISTED for x in _frequencies(c, whirl))]
    grid = None
    if corrugation is not None:
        lo = min([f] + [c["frequency_hz"] for c in near]) / (BAND * 1.05)
        hi = max([f] + [c["frequency_hz"] for c in near]) * BAND * 1.05
        grid = _growth_grid(config, corrugation, speed, lo, hi, file)
        point = _growth_point(config, corrugation, speed, file)

        def without(x: float) -> float:
            return point(x, 0)

        def with_(x: float) -> float:
            return point(x, 1)

    candidates = []
    for c in near:
        peak = peak_with = band_max = None
        ref, which = at_speed(c)
        pair = whirl.get(c["mode"]) if which is not None else None
        modelled = grid is not None and c["in_growth_model"]
        if modelled:  # the growth model's wheelset does not spin: its band is the one at rest
            ref = c["frequency_hz"]
        centre = ref
        if modelled:
            fg, g0, g1 = grid
            peak, ref = _band_peak(fg, g0, c["frequency_hz"], without)
            band_max = _band_max(fg, g0, c["frequency_hz"], without)
            peak_with = _band_max(fg, g1, c["frequency_hz"], with_)
        candidates.append(
            Candidate(
                kind=c["kind"],
                mode=c["mode"],
                frequency_hz=c["frequency_hz"],
                reference_frequency_hz=ref,
                offset=f / ref - 1.0,
                in_band=centre / BAND <= f <= centre * BAND,
                in_growth_model=bool(c["in_growth_model"] and grid is not None),
                growth_peak=peak,
                growth_band_max=band_max,
                growth_peak_with=peak_with,
                receptance_change_db=_torsion_change_db(design, c["frequency_hz"])
                if c["kind"] == "torsion"
                else None,
                description=c["description"],
                whirl_backward_hz=None if pair is None else float(pair[0]),
                whirl_forward_hz=None if pair is None else float(pair[1]),
                whirl=which,
            )
        )
    candidates.sort(key=lambda c: (not c.in_band, c.grows is False, abs(np.log(1.0 + c.offset))))
    g_at = g_at_with = None
    if grid is not None:
        fg, g0, g1 = grid
        g_at = float(np.interp(f, fg, g0))
        g_at_with = float(np.interp(f, fg, g1))
    said = verdict(candidates, design, f) if grid is None or np.isfinite(g_at) else None
    shared = sharing_the_peak(candidates)
    if said is not None and len(shared) > 1:
        names = " and ".join(_name(c) for c in shared)
        said = (
            f"Attribution uncertain: {names} share the growth peak at "
            f"{shared[0].reference_frequency_hz:.4g} Hz (their bands overlap; the growth model "
            "cannot tell them apart). First listed: " + said[0].lower() + said[1:]
        )
    where = ""
    if said is None:  # roll-slip at f without absorbers: at f alone, or over the whole grid
        where = (
            f"at {f:.4g} Hz"
            if np.any(np.isfinite(grid[1]))
            else f"at every frequency from {grid[0][0]:.4g} to {grid[0][-1]:.4g} Hz"
        )
        said = roll_slip_verdict(candidates, design, f, g_at_with, where=where)
    return Diagnosis(
        wavelength_m=wavelength,
        speed=speed,
        frequency_hz=f,
        candidates=candidates,
        growth=g_at,
        growth_with=g_at_with,
        verdict=said,
        roll_slip=where,
    )


def sharing_the_peak(candidates: list[Candidate]) -> list[Candidate]:
    """The first candidate and every other in its band whose reference is the same growth peak
    (within 1e-4: their bands overlap and both found the same maximum of Re G), when the first
    is in the growth model; more than one, and the growth does not tell them apart."""
    if not candidates or not candidates[0].in_growth_model or not candidates[0].in_band:
        return candidates[:1]
    top = candidates[0]
    return [top] + [
        c
        for c in candidates[1:]
        if c.in_band
        and c.in_growth_model
        and abs(np.log(c.reference_frequency_hz / top.reference_frequency_hz)) < 1e-4
    ]


def within_resolution(candidates: list[Candidate], resolution: float) -> list[Candidate]:
    """The candidates in their band whose frequency the measured one matches within the
    measurement's relative ``resolution`` [-] (a roughness peak's wavelength half width): more
    than one, and the attribution is uncertain."""
    return [c for c in candidates if c.in_band and abs(np.log1p(c.offset)) <= np.log1p(resolution)]


def _frequencies(c: dict[str, Any], whirl: dict[int, tuple[float, float]]) -> list[float]:
    """A mechanism's frequencies: its natural one and, for a bending mode at speed, both
    whirls. [Hz]"""
    pair = whirl.get(c["mode"]) if c["kind"].startswith("bending") else None
    return [c["frequency_hz"], *(x for x in (pair or ()) if np.isfinite(x))]


def longest_wavelength_m(
    found: list[dict[str, Any]], whirl: dict[int, tuple[float, float]] | None, speed: float
) -> tuple[float, str]:
    """The longest wavelength a roughness record must be searched to at ``speed`` [m/s]: the
    top of the band of the slowest candidate mechanism, ``BAND V / f_min`` (f_min its lowest
    frequency: natural, or a bending mode's backward whirl at the speed), and why; without a
    candidate, :data:`dvatool.diagnose.roughness.CORRUGATION_MAX_M`. It scales with the case: a
    quarter-scale rig at the same speed has four times the frequencies, a quarter of the
    wavelengths. [m]"""
    from dvatool.diagnose.roughness import CORRUGATION_MAX_M

    slowest = [
        (min(f for f in _frequencies(c, whirl or {}) if f > 0.0), c)
        for c in found
        if any(f > 0.0 for f in _frequencies(c, whirl or {}))
    ]
    if not slowest or speed <= 0.0:
        return CORRUGATION_MAX_M, ""
    f_min, c = min(slowest, key=lambda pair: pair[0])
    longest = BAND * speed / f_min
    what = c["description"].split(" (")[0]
    return longest, (
        f"the band of the slowest mechanism, {what} at {f_min:.4g} Hz: {BAND:g} V / f at "
        f"{speed:g} m/s"
    )


def _name(c: Candidate) -> str:
    if c.kind == "torsion":
        return f"torsion mode {c.mode}"
    if c.kind.startswith("bending"):
        return f"the {c.kind.split('-')[1]} bending mode {c.mode}"
    return {"p2": "the P2 resonance", "pinned-pinned": "the rail's pinned-pinned resonance"}.get(
        c.kind, c.kind
    )


def roll_slip_verdict(
    candidates: list[Candidate],
    design: Any,
    frequency_hz: float,
    growth_with: float | None,
    *,
    where: str,
) -> str:
    """The verdict where, without absorbers, the growth model is undefined at the measured
    frequency: the creep loop ``1 + (beta/V) j omega R_xx`` is unstable (self-excited roll-slip,
    the contact sticking and slipping periodically: seed §4, the rutting regime). R_xx is the
    wheelset's torsion (r^2 H) plus the rail, so the roll-slip is torsional: the mechanisms are
    not ranked by a growth that does not exist, and the nearest torsion mode is named.
    ``where``: where the loop is unstable ("at 62.5 Hz", "at every frequency from ...")."""
    torsion = sorted(
        (c for c in candidates if c.kind == "torsion"),
        key=lambda c: abs(np.log(frequency_hz / c.frequency_hz)),
    )
    head = (
        f"Roll-slip {where} without absorbers at this speed: the creep loop is unstable (the "
        "contact sticks and slips periodically, seed §4), so the linear growth model does not "
        "hold there and does not rank the mechanisms"
    )
    if not torsion:
        return head + "; no torsion mode is near: attribution uncertain."
    t = torsion[0]
    off = 100.0 * (frequency_hz / t.frequency_hz - 1.0)
    cause = (
        f". R_xx, whose loop is unstable, is the wheelset's torsion: torsion mode {t.mode} "
        f"({t.frequency_hz:.4g} Hz, {off:+.1f} %) is the nearest"
    )
    if growth_with is not None and np.isfinite(growth_with):
        effect = (
            "; with the configured absorbers the loop is stable at this frequency (Re G "
            f"{growth_with:.3e} per passage): a torsional absorber addresses this corrugation."
        )
    elif design.absorbers:
        effect = "; the configured absorbers do not stabilise it at this frequency."
    else:
        effect = f"; a torsional absorber tuned to mode {t.mode} is indicated (none is configured)."
    return head + cause + effect


def verdict(candidates: list[Candidate], design: Any, frequency_hz: float) -> str:
    """One sentence: which mechanism, and whether a torsional absorber addresses it."""
    if not candidates:
        return (
            f"No wheelset or track mechanism within a factor {LISTED:g} of {frequency_hz:.4g} "
            "Hz: the wavelength is not explained by this model; a torsional absorber is not "
            "indicated."
        )
    top = candidates[0]
    where = f"{_name(top)} ({top.frequency_hz:.4g} Hz, {100 * top.offset:+.1f} % from its " + (
        "growth peak)" if top.in_growth_model else "natural frequency)"
    )
    if top.whirl is not None and not top.in_growth_model:
        where = (
            f"{_name(top)} ({top.frequency_hz:.4g} Hz at rest; its {top.whirl} whirl at this "
            f"speed, {top.whirl_frequency_hz:.4g} Hz, {100 * top.offset:+.1f} % from it)"
        )
    if not top.in_band:
        return (
            f"Nearest mechanism {where}, outside its ±{100 * (BAND - 1):.0f} % band: "
            "attribution uncertain; a torsional absorber is not indicated."
        )
    if top.kind != "torsion":
        torsion = [c for c in candidates if c.kind == "torsion"]
        other = (
            f"; the nearest torsion mode, {torsion[0].mode}, is at {torsion[0].frequency_hz:.4g} Hz"
            if torsion
            else ""
        )
        return (
            f"Fixed by {where}, not by torsion{other}: a torsional absorber does not address "
            "this corrugation."
        )
    ratio = top.absorber_growth_ratio
    if not design.absorbers:
        return (
            f"Fixed by {where}: a torsional absorber tuned to mode {top.mode} addresses this "
            "corrugation (none is configured)."
        )
    targeted = any(a.mode == top.mode for a in design.absorbers)
    effect = []
    if top.receptance_change_db is not None:
        effect.append(f"its R_xx peak by {top.receptance_change_db:.1f} dB")
    if ratio is not None:
        effect.append(f"the largest growth in its band to {100 * ratio:.0f} %")
    said = " and ".join(effect) or "nothing measurable"
    helps = (ratio is not None and ratio < ABSORBER_HELPS) or (
        ratio is None and (top.receptance_change_db or 0.0) > 3.0
    )
    if helps:
        return (
            f"Fixed by {where}: a torsional absorber addresses this corrugation (the configured "
            f"absorbers cut {said})."
        )
    hint = "" if targeted else f"; none targets mode {top.mode}"
    return (
        f"Fixed by {where}: a torsional absorber would address it, but the configured "
        f"absorbers change {said}{hint}."
    )


def whirl_by_speed(
    config: Config, found: list[dict[str, Any]], speeds: list[float]
) -> dict[float, dict[int, tuple[float, float]]]:
    """{speed [m/s]: {bending mode number: (backward, forward) whirl [Hz]}} of the listed
    bending modes, the wheelset spinning at V / r (:func:`dvatool.model.gyroscopic.whirl_modes`:
    Nelson 1980, Genta 2005); empty without bending candidates or at no speed > 0."""
    numbers = sorted({c["mode"] for c in found if c["kind"].startswith("bending")})
    moving = sorted({float(v) for v in speeds if v > 0.0})
    if not numbers or not moving:
        return {}
    from dvatool.model.bending import shaft_line_of
    from dvatool.model.gyroscopic import polar_inertias, whirl_modes

    stations, shafts = shaft_line_of(config.wheelset)
    wm = whirl_modes(
        stations,
        shafts,
        polar=polar_inertias(config.wheelset),
        speeds=moving,
        rolling_radius=config.wheelset.rolling_radius,
        count=max(numbers),
    )
    return {
        v: {n: (float(wm.backward_hz[i, n - 1]), float(wm.forward_hz[i, n - 1])) for n in numbers}
        for i, v in enumerate(moving)
    }


def run_diagnose(
    config: Config,
    file: str,
    wavelengths: list[float],
    speeds: list[float],
    *,
    design: Any = None,
    roughness: Any = None,
    roughness_speed: float | None = None,
) -> DiagnoseResult:
    """Diagnose each (wavelength [m], speed [m/s]) pair of a config (``design``: its
    ``DesignResult`` when computed already), then each peak of a measured ``roughness``
    (a :class:`~dvatool.diagnose.roughness.RoughnessSpectrum`) at ``roughness_speed`` [m/s].
    Raises ConfigError."""
    from dvatool.corrugation.run import REQUIRED_SECTIONS, build_corrugation
    from dvatool.design.run import run_design
    from dvatool.model.schema import has_bending

    if design is None:
        design = run_design(config, file)
    warnings = list(design.warnings)
    for wl in wavelengths:
        if wl > WAVELENGTH_PLAUSIBLE_M:
            warnings.append(
                f"--wavelength {wl:g} m: rail corrugation is shorter than "
                f"{WAVELENGTH_PLAUSIBLE_M:g} m (EN 15610 measures 3 mm to 1 m): is it in mm "
                "(x 1e-3)?"
            )
    growth = all(getattr(config, s) is not None for s in REQUIRED_SECTIONS)
    corrugation = build_corrugation(config, file, design=design) if growth else None
    if not growth:
        warnings.append(
            "no [operation], [vehicle], [track] and [wear]: candidates are the wheelset's modes, "
            "ranked by nearness only"
        )
    if not has_bending(config.wheelset):
        warnings.append(
            "no bending model (stations' mass and diametral_inertia, shafts' youngs_modulus): "
            "bending modes are not candidates (docs/bending.md)"
        )
    found = mechanisms(config, design, corrugation, file)
    all_speeds = [*speeds, *([roughness_speed] if roughness is not None else [])]
    whirls = whirl_by_speed(config, found, all_speeds)
    if whirls and corrugation is not None and corrugation.flexible is not None:
        warnings.append(
            "the growth model's flexible wheelset does not spin: its bending peaks are those at "
            "rest; the candidates' whirl columns give the modes at speed (docs/bending.md)"
        )
    diagnoses = [
        diagnose_one(config, design, corrugation, found, wl, v, file, whirls.get(v))
        for wl, v in zip(wavelengths, speeds, strict=True)
    ]
    for d in diagnoses:
        if d.roll_slip:
            warnings.append(
                f"{d.wavelength_m:.4g} m at {d.speed:g} m/s: roll-slip without absorbers "
                f"{d.roll_slip} (the creep loop is unstable): the linear growth model does not "
                "hold there (dvatool corrugation --speeds maps where)"
            )
    if roughness is not None:
        from dataclasses import replace

        from dvatool.diagnose.roughness import unsearched_warning

        assert roughness_speed is not None
        longest, why = longest_wavelength_m(found, whirls.get(roughness_speed), roughness_speed)
        short = unsearched_warning(roughness, longest, why)
        for peak in roughness.peaks:
            d = diagnose_one(
                config,
                design,
                corrugation,
                found,
                peak.wavelength_m,
                roughness_speed,
                file,
                whirls.get(roughness_speed),
            )
            remark, said = "", d.verdict
            if peak.harmonic and roughness.form == "spectrum":
                remark = (
                    f"possibly harmonic {peak.harmonic} of the {peak.harmonic_of:.4g} m peak "
                    "(within the bands' resolution: the record would tell)"
                )
            elif peak.harmonic:
                remark = (
                    f"harmonic {peak.harmonic} of the {peak.harmonic_of:.4g} m peak: the waveform "
                    "of that corrugation (a profile that is not a pure sine has one), which it "
                    "follows"
                )
                said = (
                    f"Harmonic {peak.harmonic} of the {peak.harmonic_of:.4g} m corrugation: it "
                    "goes with that one's mechanism; on its own: "
                    + d.verdict[0].lower()
                    + d.verdict[1:]
                )
            tied = within_resolution(d.candidates, peak.resolution)
            if len(tied) > 1 and not said.startswith("Attribution uncertain"):
                names = " or ".join(f"{_name(c)} ({100 * c.offset:+.1f} %)" for c in tied)
                said = (
                    f"Attribution uncertain: within this peak's ±{100 * peak.resolution:.1f} % "
                    f"resolution it may be {names}. Nearest: " + said[0].lower() + said[1:]
                )
            diagnoses.append(replace(d, source="roughness", remark=remark, verdict=said))
        warnings += list(roughness.warnings) + ([short] if short else [])
        if not roughness.peaks:
            lo, hi = roughness.wavelength_range_m
            warnings.append(
                f"--roughness {roughness.file}: no wavelength between {lo:.3g} and {hi:.3g} m "
                f"stands out of its background by {roughness.threshold_db:.1f} dB or more: no "
                "corrugation to attribute"
            )
    return DiagnoseResult(
        name=config.name or "",
        diagnoses=diagnoses,
        absorbers=[a.name for a in design.absorbers],
        growth_model=growth,
        bending=has_bending(config.wheelset),
        warnings=warnings,
        roughness=roughness,
    )
