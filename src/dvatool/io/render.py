"""Result records -> rich table, JSON or CSV, from one place.

A command's result provides ``payload()`` (a JSON-able dict, SI units, ``_hz`` for Hz) and
``tables()`` (a list of :class:`Table`). Every output format is derived from those two.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any


class OutputFormat(StrEnum):
    table = "table"
    json = "json"
    csv = "csv"


@dataclass(frozen=True)
class Column:
    """A table column: record key, header (with its unit) and display format."""

    key: str
    header: str
    fmt: str = ".5g"
    wrap: bool = False  # text whose values may fold (a name) when the table does not fit


@dataclass(frozen=True)
class Table:
    title: str
    columns: Sequence[Column]
    rows: Sequence[dict[str, Any]]
    name: str = ""  # file stem when written as CSV
    notes: Sequence[str] = field(default_factory=tuple)


def _cell(value: Any, fmt: str) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float | int) and not isinstance(value, bool):
        if isinstance(value, float) and not math.isfinite(value):
            return str(value)
        return format(value, fmt)
    return str(value)


def _clean(value: Any) -> Any:
    """JSON-safe: numpy scalars and arrays to Python, non-finite floats to None."""
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_json(payload: dict[str, Any]) -> str:
    """Deterministic JSON: keys in insertion order, full float precision, trailing newline."""
    return json.dumps(_clean(payload), indent=2, allow_nan=False) + "\n"


def table_to_csv(table: Table) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([c.header for c in table.columns])
    for row in table.rows:
        writer.writerow([_csv_cell(row.get(c.key)) for c in table.columns])
    return buf.getvalue()


def _csv_cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def tables_to_csv(tables: Sequence[Table]) -> str:
    """One CSV; several tables are separated by a blank line and a ``# title`` line."""
    if len(tables) == 1:
        return table_to_csv(tables[0])
    return "\n".join(f"# {t.title}\n{table_to_csv(t)}" for t in tables)


def print_tables(tables: Sequence[Table], console: Any) -> None:
    """Each table as wide as the console allows: headers wrap at spaces, values never break;
    a table whose values cannot fit side by side is printed one row at a time (header: value)."""
    from rich.table import Table as RichTable
    from rich.text import Text

    for t in tables:
        rich_table = RichTable(title=Text(t.title), title_justify="left", header_style="bold")
        natural, least = _widths(t)
        fixed = _table_width(natural) > console.width  # then headers wrap at spaces
        slack = console.width - _table_width(least)
        for i, c in enumerate(t.columns):  # a folding column takes the room left
            if c.wrap and slack > 0:
                grow = min(slack, natural[i] - least[i])
                least[i] += grow
                slack -= grow
        for c, width in zip(t.columns, least, strict=True):
            rich_table.add_column(
                Text(c.header),
                justify="left" if c.fmt == "s" else "right",
                width=width if fixed else None,
                overflow="fold" if c.wrap else "ellipsis",
            )
        for row in t.rows:
            rich_table.add_row(*[Text(_cell(row.get(c.key), c.fmt)) for c in t.columns])
        if _table_width(least) <= console.width or not t.rows:
            console.print(rich_table)
        else:
            _print_rows(t, console)
        for note in t.notes:
            console.print(Text(note))


WRAP_WIDTH = 24  # the narrowest a folding column (Column.wrap) gets [characters]


def _widths(t: Table) -> tuple[list[int], list[int]]:
    """Each column's width with its header on one line, and with the header wrapped at spaces
    (values are never broken, but those of a ``wrap`` column fold beyond
    :data:`WRAP_WIDTH`). [characters]"""
    from rich.cells import cell_len

    natural, least = [], []
    for c in t.columns:
        values = max((cell_len(_cell(row.get(c.key), c.fmt)) for row in t.rows), default=0)
        natural.append(max(cell_len(c.header), values))
        fold = min(values, WRAP_WIDTH) if c.wrap else values
        least.append(max(max((cell_len(w) for w in c.header.split()), default=0), fold))
    return natural, least


def _table_width(widths: list[int]) -> int:
    """A rich table's width: one space each side of every column, and the borders. [chars]"""
    return sum(widths) + 3 * len(widths) + 1


def _print_rows(t: Table, console: Any) -> None:
    """A table too wide for the console: one two-column block (header, value) per row."""
    from rich.table import Table as RichTable
    from rich.text import Text

    for i, row in enumerate(t.rows):
        block = RichTable(
            title=Text(f"{t.title} ({i + 1} of {len(t.rows)})"),
            title_justify="left",
            show_header=False,
        )
        block.add_column(style="bold")
        block.add_column(justify="right", overflow="fold")  # a long value folds, whole
        for c in t.columns:
            block.add_row(Text(c.header), Text(_cell(row.get(c.key), c.fmt)))
        console.print(block)


def emit(result: Any, fmt: OutputFormat, console: Any, write: Callable[[str], None]) -> None:
    """Print a result on stdout in the chosen format."""
    if fmt is OutputFormat.json:
        write(to_json(result.payload()))
    elif fmt is OutputFormat.csv:
        write(tables_to_csv(result.tables()))
    else:
        print_tables(result.tables(), console)


def report_files(
    result: Any, stem: str, csv_stem: Callable[[Table], str] | None = None
) -> dict[str, bytes]:
    """A result's ``<stem>.json`` (its payload) and one CSV per table, as file bytes in order.

    A table's CSV is ``<table.name>.csv`` (``<stem>.csv`` for an unnamed table) unless
    ``csv_stem`` names it otherwise.
    """
    files = {f"{stem}.json": to_json(result.payload()).encode()}
    for table in result.tables():
        name = csv_stem(table) if csv_stem is not None else (table.name or stem)
        files[f"{name}.csv"] = tables_to_csv([table]).encode()
    return files
