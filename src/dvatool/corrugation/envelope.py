"""The speed envelope of ``dvatool corrugation --speeds``: growth over wavelength x speed.

The receptances (wheel and rail, vertical and longitudinal, at each contact) do not depend on
the speed; the operating point does (the creep law's slip velocity, seed Eq. 8's ``j omega /
V``, the wear factor ``k_0 / (2 rho b V)``). So each contact's receptances are computed once
on the frequency grid and seed Eq. 16 is evaluated at every speed. A mechanism at a fixed
frequency f shows in the map as the line ``wavelength = V / f`` through the origin, as a
Campbell diagram's constant-frequency lines.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dvatool.corrugation.growth import OperatingPoint, growth_coefficient, roll_slip_flags
from dvatool.model.wheelset import TWO_PI

if TYPE_CHECKING:
    from dvatool.config import Config

SPEED_STEPS_MAX = 2000  # speeds in one envelope (a typo like 5:25:0.0001 is refused)


def parse_speeds(text: str) -> np.ndarray:
    """``LO:HI:STEP`` [m/s] -> the speeds LO, LO + STEP, ... <= HI; ValueError with one line."""
    expect = "--speeds: expected LO:HI:STEP in m/s with 0 < LO < HI, STEP > 0, e.g. 5:25:0.5"
    parts = text.split(":")
    try:
        lo, hi, step = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"{expect} (got {text!r})") from None
    if not (0.0 < lo < hi < float("inf") and step > 0.0):
        raise ValueError(f"{expect} (got {text!r})")
    n = int(np.floor((hi - lo) / step + 1e-9)) + 1
    if n > SPEED_STEPS_MAX:
        raise ValueError(f"--speeds: {n} speeds, at most {SPEED_STEPS_MAX} (got {text!r})")
    return lo + step * np.arange(n)


def operating_point_at(config: Config, speed: float, file: str = "<config>") -> OperatingPoint:
    """The config's operating point at ``speed`` [m/s] (creep law re-evaluated there)."""
    from dvatool.corrugation.run import creep_law_of

    op, wear = config.operation, config.wear
    assert op is not None and wear is not None
    moved = config.model_copy(update={"operation": op.model_copy(update={"speed": speed})})
    contact, _, law = creep_law_of(moved, file)
    point = law.evaluate(op.creepage, op.wheel_load)
    return OperatingPoint(
        speed=speed,
        creepage=op.creepage,
        creep_force=float(point.force),
        alpha=float(point.alpha),
        beta=float(point.beta),
        contact_stiffness=contact.stiffness,
        half_width=contact.semi_axis_lateral,
        wear_coefficient=wear.coefficient,
        rail_density=wear.rail_density,
    )


@dataclass(frozen=True)
class SpeedEnvelope:
    """Re G over speed x frequency, the governing (worst) contact at each point.

    Parameters
    ----------
    speeds : [m/s], shape (n_v,).
    frequency_hz : [Hz], shape (n_f,).
    growth_without, growth_with : Re G per passage, shape (n_v, n_f); NaN where the linear
        model does not hold (roll-slip). [-]
    peak_frequency_hz, peak_growth, months : per speed, without / with absorbers, shape
        (2, n_v): the grid maximum over every contact. [Hz], [-], [month]
    governing : per speed, the contact needing grinding first, (2, n_v).
    undefined : per speed, (2, n_v): no frequency of any contact has a linear steady state
        (the creep loop is unstable: self-excited roll-slip).
    """

    speeds: np.ndarray
    frequency_hz: np.ndarray
    growth_without: np.ndarray
    growth_with: np.ndarray
    peak_frequency_hz: np.ndarray
    peak_growth: np.ndarray
    months: np.ndarray
    governing: tuple[tuple[str, ...], tuple[str, ...]]
    undefined: np.ndarray | None = None


def point_growth(model, bare, contact: str, absorbers: list, op: OperatingPoint, f_hz: float):
    """Re G [-] at one frequency [Hz] at ``contact`` (seed Eq. 16 at the operating point
    ``op``), with ``absorbers`` on ``model``, or without any on ``bare`` (its R_zz: no rings on
    the axle), and whether the creep loop is in roll-slip there (then Re G is not defined)."""
    w = np.array([TWO_PI * f_hz])
    m = (model if absorbers else bare).at(contact)
    r_xx = m.wheel_longitudinal(w, absorbers) + m.rail_longitudinal(w)
    growth = float(growth_coefficient(w, m.vertical(w), r_xx, op).real[0])
    return growth, bool(roll_slip_flags(w, r_xx, op)[0])


def _refined_peak(model, bare, contact, case, installed, op, f, k, g_k, f_k):
    """The grid peak ``k`` refined between its neighbours (:func:`dvatool.model.peaks.
    refine_max`, as the main spectrum's, :func:`dvatool.corrugation.run.spectrum`): at the
    operating speed the envelope's months are then the main table's. Returns (frequency [Hz],
    Re G [-])."""
    from dvatool.model.peaks import refine_max

    absorbers = [] if case == 0 else installed

    def growth_at(x: float) -> float:
        return point_growth(model, bare, contact, absorbers, op, x)[0]

    return refine_max(growth_at, f[k - 1], f[k + 1], f_k, g_k, xatol=1e-6)


def speed_envelope(
    config: Config,
    model,
    speeds: np.ndarray,
    frequency_hz: np.ndarray,
    file: str = "<config>",
) -> SpeedEnvelope:
    """Seed Eq. 16 at every speed and frequency, every contact of ``model`` (a
    :class:`~dvatool.corrugation.run.CorrugationModel`), without and with its absorbers."""
    f = np.asarray(frequency_hz, dtype=float)
    omega = TWO_PI * f
    installed = list(model.design.absorbers)
    bare = model
    if model.ring_masses:  # without absorbers, no rings on the axle: the bare wheel's R_zz
        from dvatool.corrugation.run import build_corrugation

        bare = build_corrugation(config, file, design=model.design)
    receptances = []
    for c in model.contacts:
        m, m0 = model.at(c), bare.at(c)
        r_zz = [m0.vertical(omega), m.vertical(omega)]
        rail_x = m.rail_longitudinal(omega)
        r_xx = [m.wheel_longitudinal(omega, a) + rail_x for a in ([], installed)]
        receptances.append((c, r_zz, r_xx))
    n_v = speeds.size
    maps = np.full((2, n_v, f.size), np.nan)
    peak_f = np.full((2, n_v), np.nan)
    peak_g = np.full((2, n_v), np.nan)
    months = np.full((2, n_v), np.nan)
    governing: list[list[str]] = [[], []]
    for i, v in enumerate(speeds):
        op = operating_point_at(config, float(v), file)
        for case in (0, 1):
            best = ("", -np.inf, np.nan, -1, None)
            for c, r_zz, r_xx in receptances:
                flags = roll_slip_flags(omega, r_xx[case], op)
                g = growth_coefficient(omega, r_zz[case], r_xx[case], op).real
                g = np.where(flags, np.nan, g)
                maps[case, i] = np.fmax(maps[case, i], g)
                if np.any(np.isfinite(g)):
                    k = int(np.nanargmax(g))
                    if g[k] > best[1]:
                        best = (c, float(g[k]), float(f[k]), k, flags)
            governing[case].append(best[0])
            if best[0]:
                c, g_k, f_k, k, flags = best
                if 0 < k < f.size - 1 and not (flags[k - 1] or flags[k + 1]):
                    f_k, g_k = _refined_peak(model, bare, c, case, installed, op, f, k, g_k, f_k)
                peak_g[case, i], peak_f[case, i] = g_k, f_k
                months[case, i] = float(model.months(g_k))
    return SpeedEnvelope(
        speeds=np.asarray(speeds, dtype=float),
        frequency_hz=f,
        growth_without=maps[0],
        growth_with=maps[1],
        peak_frequency_hz=peak_f,
        peak_growth=peak_g,
        months=months,
        governing=(tuple(governing[0]), tuple(governing[1])),
        undefined=~np.any(np.isfinite(maps), axis=2),
    )
