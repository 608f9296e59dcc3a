"""dvatool modes --bending and the bending keys: JSON contract, files, clear errors."""

from __future__ import annotations

import copy
import json

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import parse_config
from dvatool.corrugation.run import build_corrugation
from dvatool.io.problems import ConfigError
from dvatool.io.toml import read_toml

runner = CliRunner()
METRO = "configs/metro_curve.toml"


def test_json_bending_modes():
    res = runner.invoke(app, ["modes", METRO, "--bending", "-f", "json", "-n", "3"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    modes = data["bending_modes"]
    assert [m["plane"] for m in modes] == ["vertical"] * 3 + ["lateral"] * 3
    assert [m["symmetry"] for m in modes[:3]] == ["symmetric", "antisymmetric", "symmetric"]
    assert set(modes[0]["shape"]) == {"wheel_left", "gear", "wheel_right"}
    assert modes[0]["frequency_hz"] < modes[1]["frequency_hz"]
    assert data["modes"][0]["index"] == 0  # the torsion modes stay


def test_out_writes_the_shape_plot(tmp_path):
    res = runner.invoke(app, ["modes", METRO, "--bending", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "bending_shapes.png").stat().st_size > 10_000
    assert (tmp_path / "bending_modes.csv").read_text().startswith("mode,plane,f [Hz]")


def test_missing_bending_keys_are_named():
    res = runner.invoke(app, ["modes", "configs/metro_wheelset.toml", "--bending"])
    assert res.exit_code == 2
    for key in (
        "wheelset.stations[0].mass",
        "wheelset.stations[0].diametral_inertia",
        "wheelset.shafts[1].youngs_modulus",
    ):
        assert key in res.stderr
    assert "Traceback" not in res.output


def test_modal_data_cannot_bend():
    res = runner.invoke(app, ["modes", "configs/ltn_inrets_bench.toml", "--bending"])
    assert res.exit_code == 2 and "shaft line" in res.stderr


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda d: d["wheelset"]["shafts"][0].update(youngs_modulus=2.1e5), "youngs_modulus"),
        (lambda d: d["wheelset"]["stations"][1].update(mass=-3.0), "stations[1].mass"),
    ],
)
def test_bad_values(tmp_path, edit, key):
    import tomli_w

    doc = read_toml(METRO)
    edit(doc)
    path = tmp_path / "bad.toml"
    path.write_bytes(tomli_w.dumps(doc).encode())
    res = runner.invoke(app, ["modes", str(path), "--bending"])
    assert res.exit_code == 2 and key in res.stderr


def test_flexible_corrugation_needs_the_bending_keys():
    doc = read_toml("configs/metro_curve.toml")
    doc = copy.deepcopy(doc)
    del doc["wheelset"]["stations"][0]["mass"]
    doc["vehicle"]["wheelset"] = "flexible"
    doc["vehicle"]["primary_stations"] = ["wheel_left", "axlebox"]
    with pytest.raises(ConfigError) as exc:
        build_corrugation(parse_config(doc, METRO), METRO)
    text = "\n".join(exc.value.lines())
    assert "wheelset.stations[0].mass" in text and "vehicle.primary_stations[1]" in text


def test_rigid_corrugation_needs_the_unsprung_mass():
    doc = read_toml("configs/metro_curve.toml")
    del doc["vehicle"]["unsprung_mass"]
    with pytest.raises(ConfigError, match="vehicle.unsprung_mass"):
        build_corrugation(parse_config(doc, METRO), METRO)


def test_speed_gives_forward_and_backward_whirl(tmp_path):
    res = runner.invoke(
        app,
        [
            "modes",
            METRO,
            "--bending",
            "-n",
            "2",
            "--speed",
            "10,30",
            "-f",
            "json",
            "--out",
            str(tmp_path),
        ],
    )
    assert res.exit_code == 0, res.output
    whirl = json.loads(res.stdout)["whirl"]
    assert whirl["speeds"] == [10.0, 30.0]
    assert whirl["spin_hz"][0] == pytest.approx(10.0 / 0.46 / (2 * 3.141592653589793))
    mode1 = whirl["modes"][0]
    assert mode1["symmetry"] == "symmetric"
    back, fwd, rest = mode1["backward_hz"], mode1["forward_hz"], mode1["rest_hz"]
    assert back[1] < back[0] < rest < fwd[0] < fwd[1]  # the split grows with speed
    assert (tmp_path / "campbell.png").stat().st_size > 10_000
    assert (tmp_path / "whirl.csv").read_text().startswith("V [m/s],V [km/h],spin [Hz],mode")


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--speed", "10"], "--speed: needs --bending"),
        (["--bending", "--speed", "ten"], "--speed: expected speeds >= 0 in m/s"),
        (["--bending", "--speed", "-5"], "--speed: expected speeds >= 0 in m/s"),
    ],
)
def test_speed_usage_errors(args, expected):
    res = runner.invoke(app, ["modes", METRO, *args])
    assert res.exit_code == 2
    assert expected in res.stderr
