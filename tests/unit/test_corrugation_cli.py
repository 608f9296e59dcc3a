"""dvatool corrugation: CLI contract (JSON keys, grids, exit codes, files) and the schema."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import parse_config
from dvatool.io.problems import ConfigError
from dvatool.io.toml import read_toml

CONFIG = "configs/metro_curve.toml"
SMALL = ["--frequency", "40:140:201", "--inertia-ratio", "0:0.02:2"]
runner = CliRunner()


def run(*args):
    return runner.invoke(app, ["corrugation", *args])


def test_json_contract():
    res = run(CONFIG, "--format", "json", *SMALL)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    for key in ("frequency_hz", "wavelength_m", "growth", "growth_with_absorbers"):
        assert len(data[key]) == 201
    assert set(data["grinding_interval_months"]) == {"without", "with"}
    assert data["grinding_interval_months"]["with"] > data["grinding_interval_months"]["without"]
    assert data["wavelength_m"][0] == pytest.approx(10.0 / 40.0)
    assert [r["inertia_ratio"] for r in data["inertia_sweep"]] == [0.0, 0.02]


def test_table_and_csv():
    res = run(CONFIG, *SMALL)
    assert res.exit_code == 0
    assert "without absorbers" in res.stdout and "grinding every" in res.stdout
    res = run(CONFIG, "--format", "csv", *SMALL)
    assert res.exit_code == 0 and "# Corrugation growth" in res.stdout


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--frequency", "100:10:5"),
        ("--frequency", "0:100:5"),
        ("--frequency", "10:100"),
        ("--frequency", "a:b:c"),
        ("--inertia-ratio", "0:0.05:1"),
        ("--inertia-ratio", "-0.1:0.05:3"),
    ],
)
def test_bad_grid_is_exit_2(option, value, tmp_path):
    res = run(CONFIG, option, value, "--out", str(tmp_path / "o"))
    assert res.exit_code == 2
    assert option in res.output and "LO:HI:N" in res.output
    assert not (tmp_path / "o").exists()


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "c.toml"
    p.write_text(text)
    return p


def test_missing_sections_are_named(tmp_path):
    p = write(tmp_path, Path("configs/metro_wheelset.toml").read_text())
    res = run(str(p), *SMALL)
    assert res.exit_code == 2
    for section in ("operation", "vehicle", "track", "wear"):
        assert f"missing section [{section}]" in res.output


def test_bad_values_are_reported_with_key_path(tmp_path):
    text = Path(CONFIG).read_text().replace('law = "polach"', 'law = "coulomb"')
    text = text.replace("poisson_ratio = 0.3 ", "poisson_ratio = 0.7 ")
    res = run(str(write(tmp_path, text)), *SMALL)
    assert res.exit_code == 2
    assert "creep.law" in res.output and "coulomb" in res.output


def test_poisson_out_of_range(tmp_path):
    text = Path(CONFIG).read_text().replace("poisson_ratio = 0.3 ", "poisson_ratio = 0.7 ")
    res = run(str(write(tmp_path, text)), *SMALL)
    assert res.exit_code == 2 and "contact.poisson_ratio" in res.output


def test_unknown_key_suggests():
    doc = read_toml(CONFIG)
    doc["creep"]["frictoin"] = 0.3
    with pytest.raises(ConfigError) as exc:
        parse_config(doc, "x.toml")
    assert "creep.frictoin: unknown key (did you mean 'friction'?)" in str(exc.value)


def test_out_writes_figures_and_tables(tmp_path):
    out = tmp_path / "out"
    res = run(CONFIG, *SMALL, "--out", str(out))
    assert res.exit_code == 0, res.output
    names = {p.name for p in out.iterdir()}
    for stem in ("fig01_track_receptance", "fig02_contact_force", "fig10_growth", "fig11_grinding"):
        assert f"{stem}.png" in names
    assert {"corrugation.json", "growth_spectrum.csv", "growth_peaks.csv"} <= names


def test_undamped_wave_track_is_rejected(tmp_path):
    text = Path(CONFIG).read_text()
    text = text.replace("pad_loss_factor = 0.25 ", "pad_loss_factor = 0.0 ")
    text = text.replace("ballast_loss_factor = 1.0 ", "ballast_loss_factor = 0.0 ")
    res = run(str(write(tmp_path, text)), *SMALL)
    assert res.exit_code == 2 and "track.pad_loss_factor" in res.output


def test_creep_law_of_needs_only_operation():
    from dvatool.corrugation.run import creep_law_of

    doc = read_toml(CONFIG)
    for key in ("track", "vehicle", "wear"):
        doc.pop(key)
    contact, c11, law = creep_law_of(parse_config(doc, "x"), "x")
    assert law.law == "polach" and law.reference_load == 5.0e4
    shear = 2.1e11 / (2 * 1.3)  # G = E / (2 (1 + nu)), metro_curve.toml [contact]
    expected = shear * contact.semi_axis_rolling * contact.semi_axis_lateral * c11
    assert law.creep_coefficient == pytest.approx(expected, rel=1e-12)


def test_schema_creep_laws_match_the_physics():
    import typing

    from dvatool.corrugation.schema import CreepLawName
    from dvatool.wheelrail.creep import CREEP_LAWS

    assert typing.get_args(CreepLawName) == CREEP_LAWS


def test_contact_given_directly():
    from dvatool.corrugation.run import build_corrugation

    doc = read_toml(CONFIG)
    doc["contact"] = {"stiffness": 1.0e9, "half_width": 5e-3, "rolling_semi_axis": 6e-3}
    m = build_corrugation(parse_config(doc, "x"), "x")
    assert m.contact.stiffness == 1.0e9 and m.operating_point.half_width == 5e-3
    assert m.contact.approach == pytest.approx(1.5 * 5e4 / 1e9)
    doc["contact"] = {"stiffness": 1.0e9}
    with pytest.raises(ConfigError) as exc:
        build_corrugation(parse_config(doc, "x"), "x")
    assert "missing half_width, rolling_semi_axis" in str(exc.value)
