"""``dvatool modes --format toml`` round trip: the modes of a shaft line, pasted back as
``[[wheelset.modes]]``, give the same model and the same absorbers (docs/input-format.md)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import load_config, parse_config
from dvatool.design.run import build_model, run_design
from dvatool.io.toml import read_toml
from dvatool.model.schema import RIGID_SHAPE_RTOL, rigid_shape_equal
from dvatool.plausibility import plausibility_warnings

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _modes_toml(path: Path, *args: str) -> str:
    result = CliRunner().invoke(app, ["modes", str(path), "--format", "toml", *args])
    assert result.exit_code == 0, result.stderr
    return result.stdout


def _with_modes(path: Path, text: str, tmp_path: Path):
    modal = tmp_path / "modes.toml"
    modal.write_text(text)
    doc = read_toml(path)
    doc["wheelset"] = read_toml(modal)["wheelset"]
    return parse_config(doc, str(modal))


@pytest.mark.parametrize("name", ["metro_wheelset.toml", "ltn_inrets_bench.toml"])
def test_modes_toml_designs_the_same_absorbers(name, tmp_path):
    path = CONFIGS / name
    original = load_config(path)
    pasted = _with_modes(path, _modes_toml(path), tmp_path)
    assert plausibility_warnings(pasted) == []
    a, b = run_design(original), run_design(pasted)
    for x, y in zip(a.absorbers, b.absorbers, strict=True):
        for key in ("inertia", "stiffness", "damping"):
            assert getattr(y, key) == pytest.approx(getattr(x, key), rel=1e-9, abs=0.0)
    for x, y in zip(a.modes, b.modes, strict=True):
        assert y.attenuation_db == pytest.approx(x.attenuation_db, rel=1e-9)


def test_modes_toml_is_a_fixed_point(tmp_path):
    """Modes of the pasted modes are the pasted modes (every float written in full)."""
    path = CONFIGS / "metro_wheelset.toml"
    first = _modes_toml(path)
    (tmp_path / "a.toml").write_text(first)
    pasted = _with_modes(path, first, tmp_path)
    m0, m1 = build_model(load_config(path)), build_model(pasted)
    np.testing.assert_array_equal(m1.frequencies_hz, m0.frequencies_hz)
    np.testing.assert_array_equal(m1.modal_inertias, m0.modal_inertias)
    rigid = m1.shapes[:, 0]
    assert np.all(rigid == rigid[0])  # the rigid-body shape is written exactly


def test_count_and_max_frequency_truncate_and_say_so():
    path = CONFIGS / "metro_wheelset.toml"
    text = _modes_toml(path, "--max-frequency", "200")
    assert text.count("[[wheelset.modes]]") == 3
    assert "a truncated modal sum" in text
    payload = CliRunner().invoke(app, ["modes", str(path), "-f", "json", "-n", "2"]).stdout
    assert len(json.loads(payload)["modes"]) == 2


def test_rigid_shape_tolerance_is_relative_1e6():
    assert RIGID_SHAPE_RTOL == 1e-6
    assert rigid_shape_equal([1.0, 0.99999999999, 1.0])
    assert rigid_shape_equal([2.0, 2.0 * (1 - 0.9e-6)])
    assert not rigid_shape_equal([1.0, 1.0 - 2e-6])


def test_unequal_rigid_shape_says_how_to_fix(tmp_path):
    doc = read_toml(CONFIGS / "ltn_inrets_bench.toml")
    doc["wheelset"]["modes"][0]["shape"]["gear"] = 0.999
    with pytest.raises(Exception) as info:
        parse_config(doc, "m.toml")
    (line,) = [x for x in info.value.lines() if "rigid-body" in x]
    assert "equal to a relative 1e-06" in line and "write the same amplitude" in line
