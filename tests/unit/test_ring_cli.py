"""``dvatool ring`` and ``dvatool materials`` through typer's CliRunner: output, files, errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

ROOT = Path(__file__).resolve().parents[2]
RING = ROOT / "configs" / "ltn_inrets_bench_ring.toml"
RING_KEYS = {
    "material", "axle_radius", "layer_thickness", "outer_radius", "width", "mass", "inertia",
    "stiffness", "damping", "loss_factor", "tuned_frequency_hz", "attenuation_db",
    "worst_case_attenuation_db",
}  # fmt: skip


def run(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def payload():
    res = run("ring", RING, "--format", "json")
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_ring_json_contract(payload):
    a1 = payload["absorbers"][0]
    assert a1["name"] == "A1"
    assert RING_KEYS <= set(a1["ring"])
    assert "ring" not in payload["absorbers"][1]  # A2 stays an equal-peak absorber
    ring = a1["ring"]
    assert ring["material"] == "butyl-60"
    assert ring["inertia"] == pytest.approx(a1["inertia"])
    assert ring["worst_case_attenuation_db"] <= ring["attenuation_db"]
    temps = [p["temperature"] for p in payload["temperature_sweep"]]
    assert min(temps) == -20.0 and max(temps) == 50.0 and 20.0 in temps


def test_ring_out_writes_files_and_table(tmp_path):
    res = run("ring", RING, "--out", tmp_path)
    assert res.exit_code == 0, res.output
    for name in (
        "ring.json", "rings.csv", "ring_absorbers.csv", "ring_modes.csv", "temperature.csv",
        "ring_section_A1.png", "attenuation_temperature.png",
    ):  # fmt: skip
        assert (tmp_path / name).stat().st_size > 0, name
    assert "Ring dimensions" in res.stdout and "butyl-60" in res.stdout
    assert (tmp_path / "ring_absorbers.csv").read_text().startswith("absorber,J_a")


def test_ring_reports_the_unconstrained_optimum():
    """Like dvatool design's loss-factor method, the ring record gives the loss factor the
    unconstrained optimum needs, that optimum's attenuation and the dB lost (new keys; the
    issue's keys stay), and a table of them."""
    res = run("ring", RING, "--format", "json")
    assert res.exit_code == 0, res.output
    ring = json.loads(res.stdout)["absorbers"][0]["ring"]
    assert ring["loss_factor_needed"] < ring["loss_factor"]
    assert ring["attenuation_lost_db"] == pytest.approx(
        ring["attenuation_unconstrained_db"] - ring["attenuation_db"], abs=1e-6
    )
    table = run("ring", RING, "--format", "csv").stdout
    assert "# Rings against the unconstrained optimum\nabsorber,layer,η given,η needed" in table


def test_ring_csv_is_payload_only():
    res = run("ring", RING, "--format", "csv")
    assert res.exit_code == 0
    assert res.stdout.startswith("# Ring dimensions\nabsorber,layer,rings,h [mm]")


def _config_with(tmp_path, ring_lines: str, extra: str = "") -> Path:
    text = RING.read_text()
    start = text.index("[absorbers.ring]")
    end = text.index("[[absorbers]]", start)
    path = tmp_path / "c.toml"
    path.write_text(text[:start] + "[absorbers.ring]\n" + ring_lines + "\n" + text[end:] + extra)
    return path


BASE = (
    'ring_material = "steel"\naxle_radius = 0.02\nmax_outer_radius = 0.06\nmax_width = 0.04\n'
    "layer_thickness = [0.0005, 0.006]\n"
)


def test_unknown_material_did_you_mean(tmp_path):
    path = _config_with(tmp_path, 'material = "butyl60"\n' + BASE)
    res = run("ring", path, "--out", tmp_path / "out")
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"error: {path}: absorbers[0].ring.material: unknown material")
    assert "did you mean 'butyl-60'?" in lines[0]
    assert "Traceback" not in res.output
    assert not (tmp_path / "out").exists()


def test_metal_as_elastomer_and_config_materials_errors(tmp_path):
    extra = (
        '\n[materials.soft]\nkind = "elastomer"\ndensity = 1000.0\nshear_modulus = -2.0\n'
        "loss_factor = 0.3\n"
    )
    path = _config_with(tmp_path, 'material = "soft"\n' + BASE, extra)
    res = run("ring", path)
    assert res.exit_code == 2
    assert res.stderr.strip() == (
        f"error: {path}: materials.soft.shear_modulus: must be > 0 (got -2.0)"
    )
    path = _config_with(tmp_path, 'material = "steel"\n' + BASE)
    res = run("ring", path)
    assert res.exit_code == 2
    assert '"steel" is a metal, expected an elastomer' in res.stderr


def test_user_materials_file_and_empty_table(tmp_path):
    mats = tmp_path / "m.toml"
    mats.write_text(
        '[materials.my-elastomer]\nkind = "elastomer"\ndensity = 1100.0\n'
        "shear_modulus = 2.0e6\nloss_factor = 0.3\n"
    )
    path = _config_with(tmp_path, 'material = "my-elastomer"\n' + BASE)
    res = run("ring", path, "--materials", mats, "--format", "json")
    assert res.exit_code == 0, res.output
    ring = json.loads(res.stdout)["absorbers"][0]["ring"]
    assert ring["loss_factor"] == pytest.approx(0.3)
    mats.write_text(
        '[materials.t]\nkind = "elastomer"\ndensity = 1000.0\n[materials.t.table]\n'
        "frequency_hz = []\nstorage_modulus = []\nloss_factor = []\n"
    )
    res = run("ring", path, "--materials", mats)
    assert res.exit_code == 2
    assert res.stderr.strip() == (
        f"error: {mats}: materials.t.table.frequency_hz: the table needs at least 2 rows (got 0)"
    )


def test_ring_section_rules(tmp_path):
    bad = BASE.replace("[0.0005, 0.006]", "[0.006, 0.0005]").replace("0.06\n", "0.0201\n")
    path = _config_with(
        tmp_path, 'material = "butyl-60"\ntemperature_range = [50.0, -20.0]\n' + bad
    )
    res = run("ring", path)
    assert res.exit_code == 2
    text = res.stderr
    assert "absorbers[0].ring.layer_thickness: must be [min, max] with min <= max" in text
    assert "absorbers[0].ring.max_outer_radius: must exceed axle_radius" in text
    assert "absorbers[0].ring.temperature_range: the range must be [low, high]" in text
    assert "Traceback" not in res.output


def test_no_ring_section_is_a_usage_error():
    res = run("ring", ROOT / "configs" / "ltn_inrets_bench.toml")
    assert res.exit_code == 2
    assert "no absorber has an [absorbers.ring] section" in res.stderr


def test_closest_feasible_ring_is_reported(tmp_path):
    path = _config_with(tmp_path, 'material = "butyl-60"\n' + BASE.replace("0.04\n", "0.01\n"))
    res = run("ring", path, "--format", "json")
    assert res.exit_code == 0, res.output
    ring = json.loads(res.stdout)["absorbers"][0]["ring"]
    assert ring["feasible"] is False
    assert "max_width" in ring["limits"]
    assert ring["width"] == pytest.approx(0.01)
    assert "no ring meets the targets (max_width" in res.stderr


def test_materials_command_lists_library():
    res = run("materials", "--format", "json")
    assert res.exit_code == 0
    names = [m["name"] for m in json.loads(res.stdout)["materials"]]
    assert "butyl-60" in names and "steel" in names
    res = run("materials", "--frequency", "100", "--temperature", "0")
    assert res.exit_code == 0 and "Materials at 100 Hz, 0 °C" in res.stdout
