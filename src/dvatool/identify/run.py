"""From a config with ``[[measurements]]`` to identified host modes and absorbers.

The physics is in :mod:`dvatool.identify.fit`; this module picks the measurements (one without
absorbers, any number with absorbers fitted at the same station), turns what the data cannot
give into :class:`~dvatool.io.problems.ConfigError` problems, and keeps the records the report,
the plots and ``--write-config`` need.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dvatool.design.schema import absorber_names
from dvatool.identify.fit import (
    AbsorberFit,
    AbsorberStart,
    FitQuality,
    HostFit,
    IdentificationError,
    WithAbsorbers,
    absorber_stiffness,
    fit_absorbers,
    fit_host,
    fit_quality,
    with_absorbers,
)
from dvatool.identify.shapes import StationShape, fit_station
from dvatool.io.problems import ConfigError, Problem
from dvatool.measurements.data import Measurement, load_measurements

if TYPE_CHECKING:
    from dvatool.config import Config


@dataclass(frozen=True)
class IdentifiedAbsorber:
    """The config's entry of a fitted absorber: name, targeted mode, station, position in the
    fit's arrays."""

    name: str
    mode: int
    station: str
    index: int


@dataclass(frozen=True)
class IdentifyResult:
    """Identified host at ``station`` and the absorbers fitted during the tests."""

    name: str
    config_file: str
    station: str
    rolling_radius: float
    host: HostFit
    without: Measurement
    with_absorbers: list[Measurement]
    absorbers: list[IdentifiedAbsorber]
    absorber_fit: AbsorberFit | None
    forced_modes: int | None = None
    warnings: list[str] = field(default_factory=list)
    quality: dict[str, FitQuality] = field(default_factory=dict)  # per measurement name
    band_hz: tuple[float, float] | None = None  # --band, when given
    shapes: list[StationShape] = field(default_factory=list)  # one per further station
    shape_measurements: list[Measurement] = field(default_factory=list)

    @property
    def poor_fit(self) -> bool:
        """Some measurement's fit misses what its noise does not explain (FitQuality.poor)."""
        return any(q.poor for q in self.quality.values())

    def host_receptance(self, frequency_hz: np.ndarray) -> np.ndarray:
        """Identified host receptance. [rad/(N m)]"""
        return self.host.receptance(2.0 * np.pi * np.asarray(frequency_hz, dtype=float))

    def model_receptance(self, measurement: Measurement) -> np.ndarray:
        """The identified model at a measurement's frequencies (with its absorbers). [rad/(N m)]"""
        h = self.host.receptance(measurement.omega)
        if not measurement.absorbers or self.absorber_fit is None:
            return h
        fit = self.absorber_fit
        idx = [fit.names.index(n) for n in measurement.absorbers]
        z = absorber_stiffness(
            measurement.omega, fit.inertia[idx], fit.stiffness[idx], fit.damping[idx]
        )
        return with_absorbers(h, z)


def _select(
    config: Config, measured: list[Measurement], file: str
) -> tuple[int, list[int], list[int]]:
    """The position of the reference measurement (the first bare driving point), of the
    with-absorber ones (driving points at its station) and of the further bare measurements
    (transfers from or to its station, driving points elsewhere) that give mode shapes."""
    without = [i for i, m in enumerate(measured) if not m.absorbers and m.driving_point]
    problems: list[Problem] = []
    if not without:
        raise ConfigError(
            file,
            [
                Problem(
                    "measurements",
                    "identify needs one driving-point measurement of the bare wheelset "
                    "(absorbers = [], excitation at its station) to identify the host modes",
                )
            ],
        )
    ref = without[0]
    station = measured[ref].station
    shapes: list[int] = []
    for i, m in enumerate(measured):
        if i == ref or m.absorbers:
            continue
        if m.driving_point and m.station == station:
            problems.append(
                Problem(
                    f"measurements[{i}].absorbers",
                    f'a second driving-point measurement without absorbers at "{station}" (the '
                    f'first is "{measured[ref].name}"); identify uses one: drop one or give it '
                    "its absorbers",
                )
            )
        elif not m.driving_point and station not in (m.station, m.excitation):
            problems.append(
                Problem(
                    f"measurements[{i}]",
                    f'a transfer from "{m.excitation}" to "{m.station}": identify takes transfers '
                    f'from or to the reference station "{station}" only (roving response or '
                    "roving excitation)",
                )
            )
        else:
            shapes.append(i)
    withs = [i for i, m in enumerate(measured) if m.absorbers]
    names = absorber_names(config)
    for i in withs:
        m = measured[i]
        if m.station != station:
            problems.append(
                Problem(
                    f"measurements[{i}].station",
                    f'"{m.station}": a with-absorber measurement must be at the station of the '
                    f'measurement without ("{station}"); the host is identified there only',
                )
            )
        for name in m.absorbers:
            j = names.index(name)
            a = config.absorbers[j]
            if a.station != m.station:
                problems.append(
                    Problem(
                        f"absorbers[{j}].station",
                        f'"{a.station}": identify needs the absorber at the measured station '
                        f'"{m.station}" (a driving-point test sees an absorber elsewhere only '
                        "through mode shapes it cannot measure)",
                    )
                )
    if problems:
        raise ConfigError(file, problems)
    return ref, withs, shapes


def _in_band(m: Measurement, band: tuple[float, float], where: str, file: str) -> Measurement:
    """The part of a measurement inside ``band`` [Hz] (``--band``)."""
    from dataclasses import replace

    from dvatool.measurements.readers import MIN_POINTS

    keep = (m.frequency_hz >= band[0]) & (m.frequency_hz <= band[1])
    if keep.sum() < MIN_POINTS:
        raise ConfigError(
            file,
            [
                Problem(
                    where,
                    f'"{m.name}" ({m.file}): --band {band[0]:g},{band[1]:g} Hz keeps '
                    f"{int(keep.sum())} of its points ({m.frequency_hz[0]:.5g}-"
                    f"{m.frequency_hz[-1]:.5g} Hz), at least {MIN_POINTS} are needed",
                )
            ],
        )
    return replace(
        m,
        frequency_hz=m.frequency_hz[keep],
        receptance=m.receptance[keep],
        coherence=None if m.coherence is None else m.coherence[keep],
    )


def _numerical(where: str, m: Measurement, what: str, exc: BaseException) -> Problem:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return Problem(
        where,
        f'"{m.name}" ({m.file}): numerical problem in the {what} ({text}); check the file '
        "(units, quantity, convention) or narrow the band (--band)",
    )


def quality_message(
    name: str, m: Measurement, q: FitQuality, host: HostFit, n_modes: int, edge: bool = True
) -> str:
    """What a poor fit likely misses (a mode, the band, the convention) and what to try."""
    lo, hi = m.frequency_hz[0], m.frequency_hz[-1]
    near = [p for p in host.unused if abs(p.frequency_hz / q.worst_frequency_hz - 1) < 0.05]
    span = np.log(hi / lo)
    at_edge = min(np.log(q.worst_frequency_hz / lo), np.log(hi / q.worst_frequency_hz)) < 0.1 * span
    if near:
        hint = (
            f"a mode: the stable pole at {near[0].frequency_hz:.5g} Hz is not in the model; try "
            f"--modes {n_modes + 1}"
        )
    elif at_edge and edge:
        hint = (
            "the band edge: a mode just outside the band or the edge of the measurement; try "
            f"--band to trim the edge near {q.worst_frequency_hz:.4g} Hz"
        )
    else:
        hint = (
            f"a mode, the band or the convention: try --modes {n_modes + 1} or --band, and look "
            "at fit.png (--out)"
        )
    return (
        f'{name} "{m.name}" ({m.file}): poor fit, residual {q.residual_db_rms:.3g} dB rms = '
        f"{q.ratio:.3g} x the noise ({q.noise_db_rms:.3g} dB rms), largest near "
        f"{q.worst_frequency_hz:.4g} Hz; likely missing {hint}. The ± are the noise's only and "
        "do not cover this model error"
    )


def run_identify(
    config: Config,
    file: str,
    *,
    modes: int | None = None,
    band: tuple[float, float] | None = None,
    strict: bool = False,
    measured: list[Measurement] | None = None,
) -> IdentifyResult:
    """Read the measurements of ``config`` (file ``file``), identify the host, then the
    absorbers. Raises :class:`ConfigError` for what the data cannot give; with ``strict``, a
    poor fit (:class:`~dvatool.identify.fit.FitQuality`) is one too. ``measured``: the
    measurements already read (``Evaluation.result("measurements")``), else they are read."""
    if measured is None:
        measured = load_measurements(config, file)
    i0, withs, shape_at = _select(config, measured, file)
    if band is not None:
        measured = [
            _in_band(m, band, f"measurements[{i}]", file)
            if i == i0 or i in withs or i in shape_at
            else m
            for i, m in enumerate(measured)
        ]
    without = measured[i0]
    warnings: list[str] = []
    try:
        host = fit_host(
            without.frequency_hz, without.receptance, modes=modes, coherence=without.coherence
        )
    except IdentificationError as exc:
        raise ConfigError(
            file, [Problem(f"measurements[{i0}]", f'"{without.name}" ({without.file}): {exc}')]
        ) from None
    except (ArithmeticError, np.linalg.LinAlgError, ValueError) as exc:
        raise ConfigError(
            file, [_numerical(f"measurements[{i0}]", without, "host fit", exc)]
        ) from None
    lo, hi = without.frequency_hz[0], without.frequency_hz[-1]
    for k in range(host.n_modes):
        f_k, z_k = float(host.frequency_hz[k]), float(host.damping_ratio[k])
        if lo <= f_k <= hi and k not in host.band_index:
            warnings.append(
                f'measurements[{i0}] "{without.name}": the model\'s mode at {f_k:.4g} Hz '
                f"(zeta {z_k:.3g}) has its half-power band {f_k * (1 - z_k):.4g}-"
                f"{f_k * (1 + z_k):.4g} Hz beyond the measured {lo:.4g}-{hi:.4g} Hz: its "
                "resonance is not measured, so it describes what lies beyond the band and is "
                "not identified or numbered with the band's modes (measure past "
                f"{f_k * (1 + z_k):.4g} Hz to identify it)"
            )
    names = absorber_names(config)
    used = sorted({names.index(n) for i in withs for n in measured[i].absorbers})
    problems: list[Problem] = []
    for j in used:
        a = config.absorbers[j]
        if a.mode > host.n_band:
            problems.append(
                Problem(
                    f"absorbers[{j}].mode",
                    f"{a.mode}: only {host.n_band} mode(s) identified in the measured band "
                    f"({', '.join(f'{f:.4g}' for f in host.frequency_hz[host.band_index])} Hz; "
                    "numbered from 1)",
                )
            )
    if problems:
        raise ConfigError(file, problems)
    for j in range(len(config.absorbers)):
        if j not in used:
            warnings.append(
                f"absorbers[{j}] ({names[j]}): in no with-absorber measurement, not identified"
            )
    starts = [
        AbsorberStart(
            name=names[j],
            mode_frequency_hz=float(
                host.frequency_hz[host.band_index[config.absorbers[j].mode - 1]]
            ),
            mode_effective_inertia=float(
                host.effective_inertia[host.band_index[config.absorbers[j].mode - 1]]
            ),
            inertia=config.absorbers[j].inertia,
        )
        for j in used
    ]
    fitted = None
    if used:
        position = {names[j]: k for k, j in enumerate(used)}
        data = [
            WithAbsorbers(
                name=measured[i].name,
                frequency_hz=measured[i].frequency_hz,
                receptance=measured[i].receptance,
                absorbers=tuple(position[n] for n in measured[i].absorbers),
            )
            for i in withs
        ]
        try:
            fitted = fit_absorbers(host, starts, data)
        except (ArithmeticError, np.linalg.LinAlgError, ValueError) as exc:
            m = measured[withs[0]]
            raise ConfigError(
                file, [_numerical(f"measurements[{withs[0]}]", m, "absorber fit", exc)]
            ) from None
    shapes = []
    for i in shape_at:
        m = measured[i]
        other = m.excitation if m.station == without.station else m.station
        try:
            shapes.append(
                fit_station(
                    host,
                    m.frequency_hz,
                    m.receptance,
                    transfer=not m.driving_point,
                    station=other,
                    name=m.name,
                )  # fmt: skip
            )
        except (ArithmeticError, np.linalg.LinAlgError, ValueError) as exc:
            raise ConfigError(
                file, [_numerical(f"measurements[{i}]", m, "mode-shape fit", exc)]
            ) from None
    quality = {without.name: host.quality}
    quality.update({s.measurement: s.quality for s in shapes})
    problems = []
    if host.quality is not None and host.quality.poor:
        problems.append(
            Problem(
                f"measurements[{i0}]",
                quality_message("host fit of", without, host.quality, host, host.n_band),
            )
        )
    result = IdentifyResult(
        name=config.name or Path(file).stem,
        config_file=file,
        station=without.station,
        rolling_radius=config.wheelset.rolling_radius,
        host=host,
        without=without,
        with_absorbers=[measured[i] for i in withs],
        absorbers=[
            IdentifiedAbsorber(names[j], config.absorbers[j].mode, config.absorbers[j].station, k)
            for k, j in enumerate(used)
        ],
        absorber_fit=fitted,
        forced_modes=modes,
        warnings=warnings,
        quality=quality,
        band_hz=band,
        shapes=_combined(shapes),
        shape_measurements=[measured[i] for i in shape_at],
    )
    for i, sh in zip(shape_at, shapes, strict=True):
        if sh.quality.poor:
            problems.append(
                Problem(
                    f"measurements[{i}]",
                    quality_message(
                        "mode-shape fit of", measured[i], sh.quality, host, host.n_band, edge=False
                    ),
                )  # fmt: skip
            )
    for i in withs:
        m = measured[i]
        q = fit_quality(m.frequency_hz, result.model_receptance(m), m.receptance)
        quality[m.name] = q
        if q.poor and not host.quality.poor:
            problems.append(
                Problem(
                    f"measurements[{i}]",
                    quality_message("absorber fit of", m, q, host, host.n_band, edge=False).replace(
                        "likely missing a mode, the band or the convention: try --modes "
                        f"{host.n_band + 1} or --band,",
                        "likely missing an absorber or a "
                        "nonlinear or frequency-dependent absorber (the model is linear and "
                        "viscous); check the absorbers listed,",
                    ),  # fmt: skip
                )
            )
    if strict and problems:
        raise ConfigError(file, [replace_text(p, "(--strict)") for p in problems])
    warnings += [f"{p.path}: {p.message}" for p in problems]
    return result


def replace_text(problem: Problem, suffix: str) -> Problem:
    """``problem`` with ``suffix`` appended to its message."""
    return Problem(problem.path, f"{problem.message} {suffix}")


def _combined(shapes: list[StationShape]) -> list[StationShape]:
    """One shape per station: a transfer's (signed) where there is one, a driving point's
    magnitude otherwise; a driving point with a transfer to the same station lends its sign
    to nothing and is kept only when no transfer exists."""
    by_station: dict[str, StationShape] = {}
    for s in shapes:
        old = by_station.get(s.station)
        if old is None or (s.sign_known and not old.sign_known):
            by_station[s.station] = s
    return list(by_station.values())
