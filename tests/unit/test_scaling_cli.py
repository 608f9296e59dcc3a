"""``dvatool scale`` on the command line: outputs, overwrite rules and one-line errors."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import load_config, parse_config
from dvatool.design.report import DesignReport
from dvatool.design.run import run_design
from dvatool.scaling.scale import numeric_leaves

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
METRO = CONFIGS / "metro_wheelset.toml"
BENCH = CONFIGS / "ltn_inrets_bench.toml"


def run(*args: str):
    return CliRunner().invoke(app, ["scale", *args])


def test_scaled_toml_on_stdout_with_header_and_valid():
    r = run("--factor", "0.25", str(METRO))
    assert r.exit_code == 0, r.stderr
    assert r.stdout.startswith(f"# Scaled by dvatool scale from {METRO}, length factor e = 0.25.")
    data = tomllib.loads(r.stdout)
    config = parse_config(data)
    assert config.wheelset.rolling_radius == 0.115
    assert config.wheelset.shafts[0].length == 0.1875
    assert r.stderr == ""


def test_out_file_force_and_atomic(tmp_path):
    out = tmp_path / "bench.toml"
    r = run("-e", "1/4", str(METRO), "-o", str(out))
    assert r.exit_code == 0, r.stderr
    assert "wrote" in r.stderr and r.stdout == ""
    first = out.read_text()
    assert load_config(out).wheelset.stations[0].inertia == pytest.approx(29.04416 / 4**5)
    r = run("-e", "4", str(METRO), "-o", str(out))
    assert r.exit_code == 2
    assert r.stderr.strip() == f"error: {out}: exists; use --force to overwrite it"
    assert out.read_text() == first
    r = run("-e", "4", str(METRO), "-o", str(out), "--force")
    assert r.exit_code == 0, r.stderr
    assert load_config(out).wheelset.rolling_radius == pytest.approx(1.84)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench.toml"]  # no temporary left


def test_there_and_back_through_files(tmp_path):
    bench, back = tmp_path / "bench.toml", tmp_path / "metro.toml"
    assert run("-e", "0.25", str(METRO), "-o", str(bench)).exit_code == 0
    assert run("-e", "4", str(bench), "-o", str(back)).exit_code == 0
    a = dict(numeric_leaves(tomllib.loads(METRO.read_text())))
    b = dict(numeric_leaves(tomllib.loads(back.read_text())))
    assert a.keys() == b.keys()
    for key, value in a.items():
        assert b[key] == pytest.approx(value, rel=1e-12), key


@pytest.mark.parametrize("factor", ["0", "-1", "-0.25", "abc", "", "nan", "inf", "1/0", "1e400"])
def test_bad_factor_is_one_line_exit_2(factor):
    r = run(f"--factor={factor}", str(METRO))
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: --factor: expected a length factor > 0")
    assert r.stdout == ""


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-e", "2"], "error: missing FILE to scale (or --explain for the table)"),
        ([str(METRO)], "error: --factor: missing: give the length factor e, e.g. --factor 0.25"),
        (["-e", "2", "missing.toml"], "error: missing.toml: no such file"),
        (["--explain", str(METRO)], "error: --explain prints the whole table and takes no FILE"),
    ],
)
def test_usage_errors(args, message):
    r = run(*args)
    assert r.exit_code == 2
    assert r.stderr.strip() == message


def test_unknown_file_type(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("a: 1\n")
    r = run("-e", "2", str(path))
    assert r.exit_code == 2
    assert r.stderr.startswith(f'error: {path}: unknown file type ".yaml"')


def test_invalid_input_config_is_reported_before_scaling(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(METRO.read_text().replace("rolling_radius = 0.46", "rolling_radius = -0.46"))
    out = tmp_path / "out.toml"
    r = run("-e", "0.25", str(bad), "-o", str(out))
    assert r.exit_code == 2
    assert r.stderr.strip() == f"error: {bad}: wheelset.rolling_radius: must be > 0 (got -0.46)"
    assert not out.exists()


def test_factor_that_underflows_fails_validation_of_the_output(tmp_path):
    out = tmp_path / "out.toml"
    r = run("-e", "1e-70", str(METRO), "-o", str(out))
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert lines[0] == (
        f"error: {METRO}: wheelset.stations[0].inertia: 29.04416 x e^5 is out of "
        "floating-point range (got 0.0)"
    )
    assert len(lines) == 3  # the three station inertias
    assert not out.exists()


def test_design_json_scaled(tmp_path):
    payload = DesignReport(run_design(load_config(METRO))).payload()
    src = tmp_path / "design.json"
    src.write_text(json.dumps(payload))
    r = run("--factor", "0.25", str(src))
    assert r.exit_code == 0, r.stderr
    scaled = json.loads(r.stdout)
    assert scaled["scaling"] == {"source": str(src), "length_factor": 0.25}
    a, s = payload["absorbers"][0], scaled["absorbers"][0]
    assert s["inertia"] == pytest.approx(a["inertia"] * 0.25**5, rel=1e-14)
    assert s["stiffness"] == pytest.approx(a["stiffness"] * 0.25**3, rel=1e-14)
    assert s["damping"] == pytest.approx(a["damping"] * 0.25**4, rel=1e-14)
    assert s["tuned_frequency_hz"] == pytest.approx(a["tuned_frequency_hz"] * 4, rel=1e-14)
    assert s["inertia_ratio"] == a["inertia_ratio"] and s["name"] == a["name"]
    m, ms = payload["modes"][0], scaled["modes"][0]
    assert ms["peak_with"] == pytest.approx(m["peak_with"] * 4, rel=1e-14)
    assert ms["band_hz"] == pytest.approx([f * 4 for f in m["band_hz"]], rel=1e-14)
    assert ms["attenuation_db"] == m["attenuation_db"]


def test_json_with_unknown_numeric_key_is_refused(tmp_path):
    src = tmp_path / "design.json"
    src.write_text(json.dumps({"absorbers": [{"name": "A1", "ring_radius": 0.1}], "note": "x"}))
    r = run("-e", "0.25", str(src))
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        f"error: {src}: absorbers[0].ring_radius: no scaling exponent for this key "
        "(dvatool scale --explain)"
    )


def test_bad_json(tmp_path):
    src = tmp_path / "design.json"
    src.write_text('{"modes": [1, }')
    r = run("-e", "0.25", str(src))
    assert r.exit_code == 2
    assert r.stderr.startswith(f"error: {src}: line 1, column ")
    assert len(r.stderr.strip().splitlines()) == 1


def test_receptance_csv_scaled(tmp_path):
    report = DesignReport(run_design(load_config(BENCH)))
    from dvatool.io.render import tables_to_csv

    src = tmp_path / "receptance.csv"
    src.write_text(tables_to_csv([report.receptance_table(points=20)]))
    r = run("-e", "4", str(src))
    assert r.exit_code == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == f"# scaled by dvatool scale from {src}, length factor e = 4"
    original = src.read_text().splitlines()
    assert lines[1] == original[0]
    for a, b in zip(original[1:], lines[2:], strict=True):
        fa, ma, pa, *_ = (float(x) for x in a.split(","))
        fb, mb, pb, *_ = (float(x) for x in b.split(","))
        assert fb == pytest.approx(fa / 4, rel=1e-14)
        assert mb == pytest.approx(ma / 4, rel=1e-14)
        assert pb == pa


def test_csv_other_than_receptance_is_refused(tmp_path):
    src = tmp_path / "absorbers.csv"
    src.write_text("absorber,f_k [Hz]\nA1,234.49\n")
    r = run("-e", "4", str(src))
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(
        f"error: {src}: not a receptance table or a roughness file (columns frequency_hz, "
    )


def test_csv_unknown_numeric_column_is_refused_text_column_kept(tmp_path):
    src = tmp_path / "receptance.csv"
    src.write_text("frequency_hz,label,gain\n10.0,a,1.0\n")
    r = run("-e", "4", str(src))
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        f"error: {src}: column 'gain': no scaling exponent for this column "
        "(dvatool scale --explain)"
    )
    src.write_text("frequency_hz,label\n10.0,a\n")
    r = run("-e", "4", str(src))
    assert r.exit_code == 0, r.stderr
    assert r.stdout.splitlines()[1:] == ["frequency_hz,label", "2.5,a"]


@pytest.mark.parametrize("fmt", ["table", "json", "csv"])
def test_explain_formats(fmt):
    r = run("--explain", "--factor", "0.25", "--format", fmt)
    assert r.exit_code == 0, r.stderr
    if fmt == "json":
        data = json.loads(r.stdout)
        assert data["length_factor"] == 0.25
        row = next(k for k in data["keys"] if k["key"] == "absorbers[].stiffness")
        assert row == {
            "file": "toml",
            "key": "absorbers[].stiffness",
            "dimension": "torsional stiffness",
            "unit": "N m/rad",
            "exponent": 3,
            "factor": 0.25**3,
            "shift_db": None,
        }
        row = next(k for k in data["keys"] if k["key"] == "level_db")
        assert row["factor"] is None
        assert row["shift_db"] == pytest.approx(20 * math.log10(0.25), rel=1e-15)
    elif fmt == "csv":
        assert "wheelset.modes[].modal_inertia,polar inertia,kg m²,5,0.0009765625" in r.stdout
    else:
        assert "wheelset.modes[].frequency" in r.stdout and "power of e" in r.stdout


def test_explain_without_factor_has_no_factor_column():
    r = run("--explain", "--format", "json")
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    assert data["length_factor"] is None
    assert all(k["factor"] is None and k["shift_db"] is None for k in data["keys"])


def test_out_under_a_file_is_exit_2_and_one_line(tmp_path):
    (tmp_path / "a_file").write_text("x")
    r = run("--factor", "0.25", str(METRO), "-o", str(tmp_path / "a_file" / "bench.toml"))
    assert r.exit_code == 2, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "is a file, not a folder" in lines[0]
    assert (tmp_path / "a_file").read_text() == "x"


ROUGHNESS = Path(__file__).resolve().parents[2] / "examples" / "roughness"


@pytest.mark.parametrize(
    ("name", "header", "shift"),
    [
        ("metro_low_rail.csv", "distance_m,roughness_m", False),
        ("metro_low_rail_bands.csv", "wavelength_m,level_db", True),
    ],
)
def test_roughness_files_scaled(tmp_path, name, header, shift):
    """A roughness record: both columns are lengths (x e); a band spectrum: wavelengths x e,
    levels re 1 um + 20 log10 e (physics.md §5: the roughness is a length)."""
    src = ROUGHNESS / name
    r = run("-e", "1/4", str(src))
    assert r.exit_code == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == f"# scaled by dvatool scale from {src}, length factor e = 0.25"
    assert lines[1] == header
    data = [line for line in src.read_text().splitlines() if line and not line.startswith("#")]
    assert len(data) - 1 == len(lines) - 2
    for a, b in zip(data[1:], lines[2:], strict=True):
        (xa, ya), (xb, yb) = ([float(v) for v in row.split(",")] for row in (a, b))
        assert xb == pytest.approx(xa / 4, rel=1e-14)
        if shift:
            assert yb == pytest.approx(ya + 20 * math.log10(0.25), abs=1e-12)
        else:
            assert yb == pytest.approx(ya / 4, rel=1e-14)


def test_roughness_column_names_matched_as_the_reader_does(tmp_path):
    src = tmp_path / "r.csv"
    src.write_text(" Distance_m , Roughness_m\n0.0,1e-6\n0.002,2e-6\n")
    r = run("-e", "4", str(src))
    assert r.exit_code == 0, r.stderr
    assert r.stdout.splitlines()[2:] == ["0.0,4e-06", "0.008,8e-06"]


def test_the_shipped_quarter_scale_curve_is_scale_of_metro_curve():
    """configs/metro_curve_quarter_scale.toml is `dvatool scale configs/metro_curve.toml -e 1/4`
    (its header and name apart): it lacked the bending keys, so diagnose found no bending mode
    on it where the scaled file had them."""
    r = run("-e", "1/4", str(CONFIGS / "metro_curve.toml"))
    assert r.exit_code == 0, r.stderr
    scaled = tomllib.loads(r.stdout)
    shipped = tomllib.loads((CONFIGS / "metro_curve_quarter_scale.toml").read_text())
    scaled.pop("name"), shipped.pop("name")
    a, b = dict(numeric_leaves(scaled)), dict(numeric_leaves(shipped))
    assert a.keys() == b.keys()
    for key, value in a.items():
        assert b[key] == pytest.approx(value, rel=1e-12), key


def test_a_semicolon_roughness_file_is_said_so(tmp_path):
    src = tmp_path / "r.csv"
    src.write_text("# comment\ndistance_m;roughness_m\n0,0;1e-6\n")
    r = run("-e", "4", str(src))
    assert r.exit_code == 2
    assert r.stderr.strip().splitlines() == [
        f"error: {src}: the file is ';'-delimited with decimal commas (line 3: '0,0;1e-6'): "
        "dvatool reads comma-separated values with a decimal point; export it so, or replace "
        "the decimal commas by points, then the semicolons by commas"
    ]


def test_format_is_for_explain_only():
    r = run("-e", "4", "--format", "json", str(METRO))
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        "error: --format json: --format is for --explain; a scaled file keeps its own format "
        "(TOML, JSON or CSV, as FILE)"
    )
