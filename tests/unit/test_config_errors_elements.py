"""An element of an array checked by a custom validator is named with its index
(`service.loads[1].frequency_hz[0]`), as pydantic's own array errors are: found by the mutated
config property test (tests/unit/test_batch_hardening.py) once its examples reached it."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from dvatool.cli import app

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def test_a_bad_element_of_a_range_names_its_index(tmp_path):
    text = (CONFIGS / "metro_curve_ring_service.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("frequency_hz = [55.0, 62.0]", 'frequency_hz = ["two", 62.0]'))
    r = CliRunner().invoke(app, ["design", str(bad), "--format", "json"])
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        f'error: {bad}: service.loads[1].frequency_hz[0]: expected a number (got "two")'
    )
