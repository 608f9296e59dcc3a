"""Tables follow the console's width: headers wrap at spaces, values never break, a table too
wide for the console is printed row by row; CSV and JSON do not depend on the width."""

from __future__ import annotations

import io

from rich.console import Console

from dvatool.io.render import Column, Table, print_tables, tables_to_csv

TABLE = Table(
    "Absorbers",
    [
        Column("name", "absorber", "s"),
        Column("f", "tuned frequency f_a [Hz]", ".6g"),
        Column("k", "stiffness k_a [N m/rad]", ".6g"),
        Column("c", "damping c_a [N m s/rad]", ".6g"),
    ],
    [{"name": "A1", "f": 226.34169884, "k": 4140.504158, "c": 0.66470016}],
)


def _printed(width: int) -> str:
    buf = io.StringIO()
    print_tables([TABLE], Console(file=buf, width=width, highlight=False, soft_wrap=False))
    return buf.getvalue()


def test_wide_console_one_line_headers():
    text = _printed(160)
    assert "tuned frequency f_a [Hz]" in text and "226.342" in text
    assert max(len(line) for line in text.splitlines()) <= 160


def test_narrow_console_wraps_headers_not_values():
    text = _printed(60)
    assert max(len(line) for line in text.splitlines()) <= 60
    for value in ("226.342", "4140.5", "0.6647"):
        assert value in text  # never broken or cut
    assert "…" not in text


def test_too_narrow_console_prints_rows_as_blocks():
    text = _printed(36)
    assert max(len(line) for line in text.splitlines()) <= 36
    assert "Absorbers (1 of 1)" in text
    assert "4140.5" in text and "…" not in text


def test_csv_does_not_depend_on_width():
    assert tables_to_csv([TABLE]).splitlines()[0] == (
        "absorber,tuned frequency f_a [Hz],stiffness k_a [N m/rad],damping c_a [N m s/rad]"
    )
