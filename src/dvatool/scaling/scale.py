"""Scaling of documents by the table of :mod:`dvatool.scaling.rules` (seed §5.1).

Input configs (TOML, validated before and after), JSON results and the receptance CSV: every
numeric value is multiplied by e^n, n from its key's dimension; a numeric key without a rule is
an error, never left unscaled. :func:`scaled_text` reads a file and returns the scaled file's
text (``dvatool scale``).
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from dvatool.config import parse_config
from dvatool.io.csvtext import is_float
from dvatool.io.problems import ConfigError, Problem, key_path, show_value
from dvatool.io.render import to_json
from dvatool.io.toml import read_toml, toml_text
from dvatool.scaling.rules import PROVENANCE_KEY, TABLE, ScalingTable
from dvatool.units import Dimension

# --------------------------------------------------------------------------------------------
# Scaling documents
# --------------------------------------------------------------------------------------------


def is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def numeric_leaves(tree: Any, location: tuple[Any, ...] = ()) -> Iterator[tuple[tuple, Any]]:
    """Every numeric leaf of a nested dict/list document with its location."""
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from numeric_leaves(value, (*location, key))
    elif isinstance(tree, list | tuple):
        for i, value in enumerate(tree):
            yield from numeric_leaves(value, (*location, i))
    elif is_number(tree):
        yield location, tree


def check_factor(factor: float) -> float:
    """The length factor e, a finite number > 0. [-]"""
    if not is_number(factor) or not math.isfinite(factor) or factor <= 0.0:
        raise ValueError(f"the length factor must be a finite number > 0 (got {factor!r})")
    return float(factor)


def scale_value(value: int | float, dimension: Dimension, factor: float) -> int | float:
    """``value * e^n`` to 15 significant digits (a level in dB: ``value + 20 n log10 e``);
    counts and dimensionless values are returned unchanged (type kept)."""
    if dimension.exponent == 0:
        return value
    if dimension.decibel:
        return float(f"{float(value) + dimension.shift_db(factor):.15g}")
    # 15 significant digits: readable files (0.225, not 0.22499999999999998), and still
    # 1e-15 relative, far inside the 1e-12 of a round trip
    return float(f"{float(value) * dimension.factor(factor):.15g}")


def scale_tree(
    tree: Any, factor: float, table: ScalingTable, location: tuple[Any, ...] = ()
) -> tuple[Any, list[Problem]]:
    """A copy of a nested dict/list document with every numeric leaf scaled by its rule.

    Returns the copy and one :class:`Problem` per numeric leaf that has no rule or whose scaled
    value under- or overflows (the copy must then not be used). Strings, booleans and None are
    copied unchanged.
    """
    problems: list[Problem] = []

    def walk(node: Any, loc: tuple[Any, ...]) -> Any:
        if isinstance(node, dict):
            return {k: walk(v, (*loc, k)) for k, v in node.items()}
        if isinstance(node, list | tuple):
            return [walk(v, (*loc, i)) for i, v in enumerate(node)]
        if not is_number(node):
            return node
        rule = table.lookup(loc)
        if rule is None:
            problems.append(
                Problem(key_path(loc), "no scaling exponent for this key (dvatool scale --explain)")
            )
            return node
        scaled = scale_value(node, rule.dimension, factor)
        zero_moved = not rule.dimension.decibel and (scaled == 0.0) != (node == 0)
        if not math.isfinite(scaled) or zero_moved:
            problems.append(
                Problem(
                    key_path(loc),
                    f"{node!r} x e^{rule.dimension.exponent} is out of floating-point range "
                    f"(got {scaled!r})",
                )
            )
        return scaled

    return walk(tree, location), problems


def _needs_scaling(tree: Any, table: ScalingTable, location: tuple[Any, ...]) -> bool:
    for loc, value in numeric_leaves(tree, location):
        rule = table.lookup(loc)
        if value != 0 and (rule is None or rule.dimension.exponent != 0):
            return True
    return False


def with_dimensional_defaults(
    raw: Any, full: Any, table: ScalingTable, location: tuple[Any, ...] = ()
) -> Any:
    """``raw`` plus every key of ``full`` it omits whose value would scale.

    ``raw`` is the document as written, ``full`` the same document with the schema's defaults
    filled in. A default that scales (a non-zero length, say) must be written out in the scaled
    file, otherwise the scaled file would silently get the full-scale default back.
    """
    if isinstance(raw, dict) and isinstance(full, dict):
        out = dict(raw)
        for key, value in full.items():
            loc = (*location, key)
            if key not in raw:
                if _needs_scaling(value, table, loc):
                    out[key] = value
            else:
                out[key] = with_dimensional_defaults(raw[key], value, table, loc)
        return out
    if isinstance(raw, list) and isinstance(full, list | tuple) and len(raw) == len(full):
        return [
            with_dimensional_defaults(r, f, table, (*location, i))
            for i, (r, f) in enumerate(zip(raw, full, strict=True))
        ]
    return raw


def mismatches(
    expected: Any, actual: Any, *, rtol: float = 1e-12, location: tuple[Any, ...] = ()
) -> list[str]:
    """Key paths where two documents' numeric leaves differ by more than ``rtol``."""
    a = dict(numeric_leaves(expected, location))
    b = dict(numeric_leaves(actual, location))
    out = []
    for loc in sorted(set(a) | set(b), key=str):
        if loc not in a or loc not in b:
            out.append(key_path(loc))
        elif not math.isclose(a[loc], b[loc], rel_tol=rtol, abs_tol=0.0):
            out.append(key_path(loc))
    return out


# --------------------------------------------------------------------------------------------
# Whole files: input configs, JSON results, receptance CSV
# --------------------------------------------------------------------------------------------


def scale_config_document(
    raw: dict[str, Any], factor: float, *, file: str = "<config>"
) -> dict[str, Any]:
    """A validated input document scaled by the length factor ``factor`` (seed §5.1).

    ``raw`` is the parsed TOML as written; the result keeps its keys (plus any schema default
    that scales, written out) with every numeric value multiplied by e^n. The input is validated
    first and the result too, and the result is checked key by key against the scaled
    validated model. Raises :class:`~dvatool.config.ConfigError` on bad input.
    """
    e = check_factor(factor)
    config = parse_config(raw, file)
    if config.track is not None:
        raw = expand_named_rail(raw)
        config = parse_config(raw, file)
    table = TABLE.scope("toml")
    full = config.model_dump(mode="python", exclude_none=True)
    scaled, problems = scale_tree(with_dimensional_defaults(raw, full, table), e, table)
    if problems:
        raise ConfigError(file, problems)
    scaled_config = parse_config(scaled, f"{file} scaled by e = {e:g}")
    expected, _ = scale_tree(full, e, table)
    actual = scaled_config.model_dump(mode="python", exclude_none=True)
    bad = mismatches(expected, actual, rtol=1e-12)
    if bad:  # a bug in this module, not in the input; still no traceback
        raise ConfigError(
            file, [Problem(p, "scaled value differs from the scaled model") for p in bad]
        )
    return scaled


def expand_named_rail(raw: dict[str, Any]) -> dict[str, Any]:
    """Replace ``track.rail = "UIC60"`` (or the default rail) by its explicit section properties.

    A named rail stands for full-scale dimensional values (mass per length, EI, EA, kappa G A,
    rho I) that no key carries, so it cannot be scaled by name: the scaled file gets the
    properties written out (keeping any the user gave) and no name.
    """
    from dvatool.corrugation.track import rail_section

    track = dict(raw.get("track") or {})
    name = track.pop("rail", "UIC60")
    if name is None:
        return raw
    base = rail_section(name, timoshenko=True)
    named = {
        "rail_mass": base.mass,
        "bending_stiffness": base.bending_stiffness,
        "axial_stiffness": base.axial_stiffness,
        "shear_stiffness": base.shear_stiffness,
        "rotary_inertia": base.rotary_inertia,
    }
    for key, value in named.items():
        track.setdefault(key, value)
    return {**raw, "track": track}


def scale_result_document(
    data: Any, factor: float, *, file: str = "<results>", source: str = ""
) -> dict[str, Any]:
    """A JSON result (``dvatool design`` / ``dvatool modes``) scaled by ``factor``.

    Every numeric value must have a rule of scope ``json``; the ``scaling`` entry records the
    source and the factor (it replaces that of an already scaled file).
    """
    e = check_factor(factor)
    if not isinstance(data, dict):
        raise ConfigError(file, [Problem("", "expected a JSON object (a dvatool result)")])
    body = {k: v for k, v in data.items() if k != PROVENANCE_KEY}
    scaled, problems = scale_tree(body, e, TABLE.scope("json"))
    if problems:
        raise ConfigError(file, problems)
    scaled[PROVENANCE_KEY] = {"source": source or file, "length_factor": e}
    return scaled


def scale_csv_text(
    text: str,
    factor: float,
    *,
    file: str = "<csv>",
    source: str = "",
    warnings: list[str] | None = None,
) -> str:
    """A CSV table with a header row scaled column by column: ``receptance.csv`` of ``dvatool
    design --out``, or a roughness file of ``dvatool diagnose --roughness`` (a record
    ``distance_m, roughness_m``: both lengths, x e; a band spectrum ``wavelength_m, level_db``:
    the wavelengths x e, the levels re 1 um + 20 log10 e, as the roughness is a length).

    Lines starting with ``#`` are dropped and replaced by one provenance comment line. Columns
    of text are copied; a numeric column without a rule is an error. Column names are matched
    as the readers match them (case and surrounding blanks ignored). ``warnings``: a list that
    gets the likely unit slips of a roughness record (its roughness in mm or um, its distance
    in mm: :func:`dvatool.diagnose.roughness.record_unit_slips`), one line each.
    """
    from dvatool.io.csvtext import delimiter_problem

    e = check_factor(factor)
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise ConfigError(file, [Problem("", "no header row")])
    numbered = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.startswith("#")
    ]
    delimiter = delimiter_problem(lines[0], numbered[1] if len(numbered) > 1 else None)
    if delimiter:
        raise ConfigError(file, [Problem("", delimiter)])
    header, body = rows[0], rows[1:]
    table = TABLE.scope("csv")
    rules = [table.lookup((name.strip().lower(),)) for name in header]
    if all(rule is None for rule in rules):
        known = ", ".join(r.key for r in table.rules)
        raise ConfigError(
            file,
            [
                Problem(
                    "",
                    f"not a receptance table or a roughness file (columns {known}); "
                    "scale the JSON results",
                )
            ],
        )
    problems = [
        Problem(f"column {name!r}", "no scaling exponent for this column (dvatool scale --explain)")
        for i, (name, rule) in enumerate(zip(header, rules, strict=True))
        if rule is None and any(is_float(row[i]) for row in body if i < len(row))
    ]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    for number, row in enumerate(body, start=1):
        if len(row) != len(header):
            problems.append(
                Problem(f"data row {number}", f"{len(row)} cells for {len(header)} columns")
            )
            continue
        cells = []
        for name, rule, cell in zip(header, rules, row, strict=True):
            if rule is None or cell.strip() == "":
                cells.append(cell)
                continue
            try:
                value = float(cell)
            except ValueError:
                where = f"data row {number}, column {name!r}"
                problems.append(Problem(where, f"not a number ({cell!r})"))
                continue
            cells.append(repr(float(scale_value(value, rule.dimension, e))))
        writer.writerow(cells)
    if problems:
        raise ConfigError(file, problems)
    if warnings is not None:
        warnings += _roughness_slips(file, header, body)
    return f"# {provenance_text(source or file, e)}\n" + out.getvalue()


def _roughness_slips(file: str, header: list[str], body: list[list[str]]) -> list[str]:
    """The likely unit slips of a roughness file's columns (a record, or a band spectrum), by
    the checks ``dvatool diagnose --roughness`` makes (:mod:`dvatool.diagnose.roughness`)."""
    import numpy as np

    from dvatool.diagnose.roughness import FORMS, record_unit_slips, spectrum_unit_slips

    names = [name.strip().lower() for name in header]
    for form, columns in FORMS.items():
        if not set(columns) <= set(names):
            continue
        i, j = (names.index(c) for c in columns)
        both = [(float(r[i]), float(r[j])) for r in body if r[i].strip() and r[j].strip()]
        if not both:
            return []
        x, y = np.array(both).T
        check = record_unit_slips if form == "record" else spectrum_unit_slips
        return check(file, x, y)
    return []


def provenance_text(source: str, factor: float) -> str:
    return f"scaled by dvatool scale from {source}, length factor e = {factor:g}"


# --------------------------------------------------------------------------------------------
# A file on disk (dvatool scale FILE)
# --------------------------------------------------------------------------------------------

KINDS = {".toml": "input", ".json": "results", ".csv": "receptance"}


def _read_text(path: Path) -> str:
    name = str(path)
    if path.is_dir():
        raise ConfigError(name, [Problem("", "is a folder, not a file")])
    try:
        return path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise ConfigError(name, [Problem("", "no such file")]) from None
    except OSError as exc:
        raise ConfigError(name, [Problem("", f"cannot be read ({exc.strerror})")]) from None
    except UnicodeDecodeError as exc:
        raise ConfigError(
            name, [Problem("", f"is not UTF-8 text (bad byte at offset {exc.start})")]
        ) from None


def scaled_text(file: Path, factor: float, *, warnings: list[str] | None = None) -> tuple[str, str]:
    """The scaled file's text and what was scaled (for the message). Raises ConfigError.
    ``warnings`` gets what looks wrong in a file that scales (:func:`scale_csv_text`)."""
    kind = KINDS.get(file.suffix.lower())
    name = str(file)
    if kind == "input":
        scaled = scale_config_document(read_toml(file), factor, file=name)
        header = [
            "S" + provenance_text(name, factor)[1:] + ".",
            "Lengths x e, masses x e^3, polar inertias x e^5, torsional stiffness x e^3, torsional",
            "damping x e^4, frequencies x 1/e; speeds, ratios, moduli and densities unchanged",
            "(physics.md §5, seed §5.1; dvatool scale --explain). Comments of the source are not",
            "carried over.",
        ]
        text = toml_text(scaled, header)
        table = TABLE.scope("toml")
    elif kind == "results":
        try:
            data = json.loads(_read_text(file))
        except json.JSONDecodeError as exc:
            where = f"line {exc.lineno}, column {exc.colno}"
            raise ConfigError(name, [Problem(where, f"invalid JSON: {exc.msg}")]) from None
        scaled = scale_result_document(data, factor, file=name)
        text = to_json(scaled)
        table = TABLE.scope("json")
    elif kind == "receptance":
        text = scale_csv_text(_read_text(file), factor, file=name, warnings=warnings)
        return text, f"{text.count(chr(10)) - 2} rows"
    else:
        raise ConfigError(
            name,
            [
                Problem(
                    "",
                    f"unknown file type {show_value(file.suffix or '(none)')}: expected .toml "
                    "(input), .json (design or modes results) or .csv (receptance or "
                    "roughness)",
                )
            ],
        )
    count = sum(
        1
        for loc, _ in numeric_leaves(scaled)
        if (rule := table.lookup(loc)) is not None and rule.dimension.exponent != 0
    )
    return text, f"{count} values scaled"
