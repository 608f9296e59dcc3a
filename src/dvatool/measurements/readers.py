"""Reading measured frequency responses: CSV and universal file dataset 58 (docs/measurements.md).

Both readers return the frequencies [Hz] and the complex values in the SI unit of the quantity,
or raise :class:`MeasurementFileError` with one line per problem naming the line (CSV) or the
dataset (UFF).
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dvatool.io.csvtext import delimiter_problem as _delimiter_problem
from dvatool.io.csvtext import is_float as _is_float
from dvatool.measurements.quantities import QUANTITIES

MIN_POINTS = 20
MAX_POINTS = 1_000_000  # a measurement longer than this is refused (memory and time)
MAX_BYTES = 200_000_000  # a CSV file larger than this is refused before it is read


class MeasurementFileError(Exception):
    """A measurement file that cannot be used: one line per problem, without the file name."""

    def __init__(self, problems: list[str]) -> None:
        super().__init__("; ".join(problems))
        self.problems = problems


@dataclass(frozen=True)
class FrequencyResponse:
    """A measured frequency response as read: frequencies [Hz], complex values [SI of the
    quantity], and the quantity the file itself declares (UFF), or None (CSV)."""

    frequency_hz: np.ndarray
    values: np.ndarray
    declared_quantity: str | None = None
    coherence: np.ndarray | None = None  # [-], 0-1, per point (CSV column ``coherence``)


def _check_axis(frequency_hz: np.ndarray, values: np.ndarray, where: list[str]) -> list[str]:
    """Rules every file meets: MIN_POINTS to MAX_POINTS, finite and non-zero values,
    frequencies > 0 and increasing."""
    out: list[str] = []
    for name, arr in (("frequency", frequency_hz), ("value", values)):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            out.append(
                f"{where[bad[0]]}: {name} is not finite ({arr[bad[0]]}; {bad.size} point(s))"
            )
    zero = np.flatnonzero(values == 0)
    if zero.size:
        out.append(
            f"{where[zero[0]]}: the value is zero ({zero.size} point(s)): a measured response "
            "is never exactly 0 (a dropped or clipped sample?); remove those lines"
        )
    if frequency_hz.size > MAX_POINTS:
        out.append(f"{frequency_hz.size} points: at most {MAX_POINTS} are read (decimate it)")
    if frequency_hz.size and not out:
        if frequency_hz[0] <= 0.0:
            out.append(f"{where[0]}: frequency must be > 0 Hz (got {frequency_hz[0]:g})")
        step = np.diff(frequency_hz)
        bad = np.flatnonzero(step <= 0.0)
        if bad.size:
            i = int(bad[0]) + 1
            what = "duplicate" if step[bad[0]] == 0.0 else "decreasing"
            out.append(
                f"{where[i]}: {what} frequency {frequency_hz[i]:g} Hz (after "
                f"{frequency_hz[i - 1]:g} Hz); frequencies must increase"
            )
    if frequency_hz.size < MIN_POINTS:
        out.append(f"{frequency_hz.size} points: at least {MIN_POINTS} are needed")
    return out


# --------------------------------------------------------------------------------------------
# CSV
# --------------------------------------------------------------------------------------------

CSV_FORMS = (("real", "imag"), ("magnitude", "phase_deg"), ("magnitude", "phase_rad"))


def read_csv(path: str | Path) -> FrequencyResponse:
    """A CSV file: a header line naming ``frequency_hz`` and ``real``, ``imag`` or
    ``magnitude`` with ``phase_deg`` (or ``phase_rad``), and optionally ``coherence`` (0-1,
    used as weights by ``dvatool identify``); lines starting with ``#`` are comments.

    Raises :class:`MeasurementFileError` (missing columns, a cell that is not a number, a line
    with more or fewer cells than the header, non-increasing or duplicate frequencies, NaN,
    infinite or zero values, real/imag and magnitude/phase columns that disagree, a phase in
    radians under ``phase_deg``, a ``;``-delimited or decimal-comma file, fewer than 20 or more
    than :data:`MAX_POINTS` points).
    """
    text = _read_text(path)
    rows = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not rows:
        raise MeasurementFileError(
            ["no header line (frequency_hz and real, imag or magnitude, phase_deg)"]
        )
    if len(rows) - 1 > MAX_POINTS:
        raise MeasurementFileError(
            [
                f"{len(rows) - 1} data lines: at most {MAX_POINTS} points are read (decimate "
                "the measurement, or give only the band to identify)"
            ]
        )
    header_line, header = rows[0]
    delimiter = _delimiter_problem(header, rows[1] if len(rows) > 1 else None)
    if delimiter:
        raise MeasurementFileError([f"line {header_line}: {delimiter}"])
    names = [c.strip().lower() for c in next(csv.reader([header]))]
    forms = [f for f in CSV_FORMS if all(c in names for c in f)]
    if "frequency_hz" not in names or not forms:
        missing = [c for c in ("frequency_hz",) if c not in names]
        raise MeasurementFileError(
            [
                f"line {header_line}: header "
                + ", ".join(names)
                + ": missing column(s) "
                + ", ".join(missing + ([] if forms else ["real, imag (or magnitude, phase_deg)"]))
            ]
        )
    if ("phase_deg" in names) and ("phase_rad" in names):
        raise MeasurementFileError(
            [f"line {header_line}: both phase_deg and phase_rad columns: give one"]
        )
    wanted = ["frequency_hz", *dict.fromkeys(c for f in forms for c in f)]
    if "coherence" in names:
        wanted.append("coherence")
    cols = [names.index(c) for c in wanted]
    problems: list[str] = []
    data: list[tuple[float, ...]] = []
    where: list[str] = []
    for n, line in rows[1:]:
        cells = next(csv.reader(io.StringIO(line)))
        if len(cells) != len(names):
            if len(cells) > len(names) and all(not c.strip() for c in cells[len(names) :]):
                cells = cells[: len(names)]  # trailing delimiters only
            else:
                problems.append(f"line {n}: {len(cells)} cells, the header names {len(names)}")
                continue
        try:
            row = tuple(float(cells[c]) for c in cols)
        except ValueError:
            bad = next(cells[c] for c in cols if not _is_float(cells[c]))
            problems.append(f"line {n}: not a number: {bad.strip()!r}")
            continue
        data.append(row)
        where.append(f"line {n}")
    if problems:
        raise MeasurementFileError(problems[:5] + _more(problems))
    arr = np.array(data, dtype=float).reshape(-1, len(wanted))
    column = {c: arr[:, k] for k, c in enumerate(wanted)}
    f = column["frequency_hz"]
    polar = None
    if "magnitude" in column:
        mag = column["magnitude"]
        if np.any(mag < 0):
            i = int(np.flatnonzero(mag < 0)[0])
            problems.append(f"{where[i]}: magnitude must be >= 0 (got {mag[i]:g})")
        if "phase_deg" in column:
            phase = column["phase_deg"]
            problems += _radians_problem(phase, where)
            polar = mag * np.exp(1j * np.deg2rad(phase))
        else:
            polar = mag * np.exp(1j * column["phase_rad"])
    if "real" in column:
        values = column["real"] + 1j * column["imag"]
        if polar is not None:
            problems += _disagreement(values, polar, where)
    else:
        values = polar
    coherence = column.get("coherence")
    if coherence is not None:
        bad = np.flatnonzero(~((coherence >= 0) & (coherence <= 1)))
        if bad.size:
            i = int(bad[0])
            problems.append(f"{where[i]}: coherence must be in [0, 1] (got {coherence[i]:g})")
    problems += _check_axis(f, np.where(np.isfinite(values), values, np.nan), where)
    if problems:
        raise MeasurementFileError(problems[:5] + _more(problems))
    return FrequencyResponse(f, values, coherence=coherence)


def _radians_problem(phase_deg: np.ndarray, where: list[str]) -> list[str]:
    """A ``phase_deg`` column whose values all lie within +-pi yet vary by more than 1: the
    phase of a resonance swings by ~180 deg, so this is a phase in radians."""
    if phase_deg.size and np.max(np.abs(phase_deg)) <= np.pi + 1e-6 and np.ptp(phase_deg) > 1.0:
        return [
            f"phase_deg: every phase lies within +-pi (from {np.min(phase_deg):.4g} to "
            f"{np.max(phase_deg):.4g}): the column looks like radians; multiply it by 180/pi or "
            "name the column phase_rad"
        ]
    return []


def _disagreement(cartesian: np.ndarray, polar: np.ndarray, where: list[str]) -> list[str]:
    """real/imag and magnitude/phase columns of one file must say the same (0.1 % of |H|)."""
    scale = np.maximum(np.abs(cartesian), np.abs(polar))
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.abs(cartesian - polar) / scale
    bad = np.flatnonzero(rel > 1e-3)
    if not bad.size:
        return []
    i = int(bad[0])
    return [
        f"{where[i]}: real, imag ({cartesian[i].real:.6g}, {cartesian[i].imag:.6g}) and "
        f"magnitude, phase ({abs(polar[i]):.6g}, {np.rad2deg(np.angle(polar[i])):.6g} deg) "
        f"disagree ({bad.size} line(s)); give one pair of columns"
    ]


def _more(problems: list[str]) -> list[str]:
    return [f"... and {len(problems) - 5} more bad lines"] if len(problems) > 5 else []


def _read_text(path: str | Path) -> str:
    p = Path(path)
    if not p.is_file():
        raise MeasurementFileError(["no such file" if not p.exists() else "is not a regular file"])
    if p.stat().st_size > MAX_BYTES:
        raise MeasurementFileError(
            [
                f"{p.stat().st_size / 1e6:.0f} MB: a measurement file over {MAX_BYTES / 1e6:.0f} "
                f"MB is not read (at most {MAX_POINTS} points; decimate it)"
            ]
        )
    try:
        return p.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise MeasurementFileError(
            [f"is not UTF-8 text (bad byte at offset {exc.start})"]
        ) from None
    except OSError as exc:
        raise MeasurementFileError([f"cannot be read ({exc.strerror})"]) from None


def write_csv(
    frequency_hz: np.ndarray, values: np.ndarray, header: list[str] | tuple[str, ...] = ()
) -> str:
    """CSV text in the form :func:`read_csv` reads (``frequency_hz,real,imag``), after ``#``
    comment lines."""
    lines = [f"# {h}".rstrip() for h in header] + ["frequency_hz,real,imag"]
    lines += [
        f"{f:.10g},{v.real:.10e},{v.imag:.10e}" for f, v in zip(frequency_hz, values, strict=True)
    ]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------------------------
# Universal file, dataset 58 (pyuff)
# --------------------------------------------------------------------------------------------

UFF_FRF = 4  # dataset 58 record 6 field 1, function type: frequency response function
UFF_FREQUENCY = 18  # abscissa specific data type
UFF_RESPONSE = {8: 0, 11: 1, 12: 2}  # displacement, velocity, acceleration -> j omega power
UFF_FORCE = 13  # ordinate denominator: excitation force
# ordinate unit labels we convert (the factor to SI); an empty or "NONE" label is taken as SI
UFF_UNITS = {
    "m/n": 1.0, "mm/n": 1e-3, "um/n": 1e-6,
    "m/s/n": 1.0, "(m/s)/n": 1.0, "mm/s/n": 1e-3, "(mm/s)/n": 1e-3,
    "m/s^2/n": 1.0, "m/s2/n": 1.0, "(m/s^2)/n": 1.0, "(m/s2)/n": 1.0, "g/n": 9.80665,
    "rad/nm": 1.0, "rad/(n m)": 1.0, "rad/n m": 1.0, "rad/n/m": 1.0,
    "rad/s/nm": 1.0, "(rad/s)/(n m)": 1.0, "rad/s^2/nm": 1.0, "(rad/s^2)/(n m)": 1.0,
}  # fmt: skip


def read_uff(path: str | Path, quantity: str) -> FrequencyResponse:
    """The first dataset 58 of a universal file holding an FRF in Hz (read with pyuff).

    ``quantity`` is the config's: the dataset's data-type fields, where present, must agree with
    it (displacement, velocity or acceleration over force; a rotational or translational
    response direction); its ordinate unit label is converted to SI (:data:`UFF_UNITS`).
    Raises :class:`MeasurementFileError` for an unreadable file or a dataset that is not an FRF.
    """
    import pyuff

    if not Path(path).is_file():
        raise MeasurementFileError(
            ["no such file" if not Path(path).exists() else "is not a regular file"]
        )
    try:
        uff = pyuff.UFF(str(path))
        types = list(uff.get_set_types())
    except Exception as exc:  # pyuff raises bare Exceptions for unreadable files
        raise MeasurementFileError([f"not a readable universal file ({_short(exc)})"]) from None
    found = [i for i, t in enumerate(types) if int(t) == 58]
    if not found:
        listed = ", ".join(str(int(t)) for t in types) or "none"
        raise MeasurementFileError([f"no dataset 58 (function at a DOF); datasets: {listed}"])
    n = found[0]
    try:
        dset = uff.read_sets(n)
    except Exception as exc:
        raise MeasurementFileError([f"dataset {n + 1} (58): unreadable ({_short(exc)})"]) from None
    where = f"dataset {n + 1} (58)"
    problems = _uff_problems(dset, quantity, where)
    if problems:
        raise MeasurementFileError(problems)
    label = str(dset.get("ordinate_axis_units_lab", "") or "").strip()
    key = label.lower().replace(" ", "") if label.upper() != "NONE" else ""
    scale = 1.0
    if key:
        table = {k.replace(" ", ""): v for k, v in UFF_UNITS.items()}
        if key not in table:
            raise MeasurementFileError(
                [
                    f"{where}: ordinate unit {label!r} not known; known: "
                    + ", ".join(sorted(UFF_UNITS))
                    + " (or leave it empty for SI)"
                ]
            )
        scale = table[key]
    f = np.asarray(dset["x"], dtype=float)
    values = np.asarray(dset["data"]) * scale
    if not np.iscomplexobj(values):
        raise MeasurementFileError([f"{where}: real data; an FRF must be complex"])
    problems = _check_axis(f, values, [f"{where} point {i + 1}" for i in range(f.size)])
    if problems:
        raise MeasurementFileError(problems)
    return FrequencyResponse(f, values.astype(complex))


def _uff_problems(dset: dict, quantity: str, where: str) -> list[str]:
    out: list[str] = []
    if int(dset.get("func_type", -1)) != UFF_FRF:
        out.append(
            f"{where}: function type {dset.get('func_type')} is not a frequency response "
            f"function ({UFF_FRF})"
        )
        return out
    abscissa = int(dset.get("abscissa_spec_data_type", 0) or 0)
    if abscissa not in (0, UFF_FREQUENCY):
        out.append(f"{where}: abscissa data type {abscissa} is not frequency ({UFF_FREQUENCY})")
    info = QUANTITIES[quantity]
    response = int(dset.get("ordinate_spec_data_type", 0) or 0)
    if response in UFF_RESPONSE and UFF_RESPONSE[response] != info.derivative:
        kind = {8: "displacement", 11: "velocity", 12: "acceleration"}[response]
        out.append(
            f"{where}: the ordinate is {kind} ({response}) but the config says quantity = "
            f'"{quantity}"'
        )
    denominator = int(dset.get("orddenom_spec_data_type", 0) or 0)
    if denominator not in (0, 1, UFF_FORCE):
        out.append(f"{where}: ordinate denominator data type {denominator} is not force (13)")
    direction = abs(int(dset.get("rsp_dir", 0) or 0))
    if direction in (1, 2, 3) and not info.rolling:
        out.append(
            f"{where}: translational response direction {direction}, but quantity = "
            f'"{quantity}" is rotational (use a rolling-* quantity)'
        )
    if direction in (4, 5, 6) and info.rolling:
        out.append(
            f"{where}: rotational response direction {direction}, but quantity = "
            f'"{quantity}" is rolling (use receptance, mobility or accelerance)'
        )
    return out


def _short(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 80 else text[:77] + "..."
