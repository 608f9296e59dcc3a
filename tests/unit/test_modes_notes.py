"""The notes under `dvatool modes`' tables say in words which modes are shown (issue 24,
item 7)."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from dvatool.cli import app

METRO = str(Path(__file__).resolve().parents[2] / "configs" / "metro_wheelset.toml")


def footer(*args: str) -> list[str]:
    result = CliRunner().invoke(app, ["modes", METRO, *args], env={"COLUMNS": "400"})
    assert result.exit_code == 0, result.output
    return result.stdout.strip().splitlines()[-2:]


def test_default_table_says_it_shows_the_first_six():
    meff, shown = footer()
    assert meff.startswith("m_eff = μ / φ²: the inertia of the mode as seen at that station")
    assert shown == (
        "These are 6 of the 21 modes (the first 6); --count 0 without --max-frequency gives "
        "them all."
    )


def test_frequency_limit_is_named():
    _, shown = footer("--count", "0", "--max-frequency", "500")
    assert shown == (
        "These are 3 of the 21 modes (up to 500 Hz); --count 0 without --max-frequency gives "
        "them all."
    )


def test_all_modes_need_no_note():
    assert footer("--count", "0")[-1].startswith("m_eff")


def test_a_negative_count_or_frequency_is_one_line_exit_2():
    for args, line in (
        (["--count", "-1"], "error: --count: expected a number of modes >= 0 (0: all) (got -1)"),
        (["--max-frequency", "-5"], "error: --max-frequency: expected a frequency > 0 Hz (got -5)"),
    ):
        r = CliRunner().invoke(app, ["modes", METRO, *args])
        assert r.exit_code == 2
        assert r.stderr.strip() == line
