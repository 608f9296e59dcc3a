"""The design and modes commands, through typer's CliRunner and one real subprocess."""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BENCH = str(CONFIGS / "ltn_inrets_bench.toml")


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def test_design_json_contract():
    result = invoke("design", BENCH, "--format", "json")
    assert result.exit_code == 0, result.stderr
    payload = json.loads(result.stdout)  # stdout carries the payload alone
    mode = payload["modes"][0]
    for key in (
        "index",
        "frequency_hz",
        "damping_ratio",
        "peak_without",
        "peak_with",
        "attenuation_db",
    ):
        assert key in mode
    a1 = payload["absorbers"][0]
    for key in (
        "name",
        "mode",
        "station",
        "method",
        "effective_inertia",
        "inertia_ratio",
        "inertia",
        "tuned_frequency_hz",
        "stiffness",
        "damping",
        "damping_ratio",
    ):
        assert key in a1
    assert a1["stiffness"] == pytest.approx(4140.5, abs=0.05)
    assert a1["tuned_frequency_hz"] == pytest.approx(226.342, abs=1e-3)


def test_design_table_and_csv():
    table = invoke("design", BENCH)
    assert table.exit_code == 0
    assert "k_a [N m/rad]" in table.stdout and "attenuation [dB]" in table.stdout
    out = invoke("design", BENCH, "--format", "csv")
    assert out.exit_code == 0
    sections = out.stdout.split("\n\n")
    assert sections[0].startswith("# Absorbers")
    rows = list(csv.reader(io.StringIO(sections[0].split("\n", 1)[1])))
    assert rows[0][0] == "absorber" and len(rows) == 3


def test_design_out_writes_files(tmp_path):
    out = tmp_path / "res"
    result = invoke("design", BENCH, "--out", str(out), "--plot-format", "svg")
    assert result.exit_code == 0, result.stderr
    for name in ("design.json", "absorbers.csv", "modes.csv", "receptance.csv", "receptance.svg"):
        assert (out / name).stat().st_size > 0
    with open(out / "receptance.csv") as fh:
        header = next(csv.reader(fh))
    assert header == [
        "frequency_hz",
        "magnitude_without_m_per_n",
        "phase_without_deg",
        "magnitude_with_m_per_n",
        "phase_with_deg",
    ]
    assert not list(out.glob(".*.tmp"))  # no temporary file left behind
    assert json.loads((out / "design.json").read_text())["modes"][0]["index"] == 1


def test_modes_json_contract():
    result = invoke("modes", BENCH, "--format", "json")
    assert result.exit_code == 0
    modes = json.loads(result.stdout)["modes"]
    assert [m["index"] for m in modes] == [0, 1, 2]
    assert modes[0]["frequency_hz"] == 0.0
    assert modes[1]["effective_inertia"]["wheel_left"] == pytest.approx(0.0568672)
    assert modes[1]["effective_inertia"]["gear"] is None  # node
    assert set(modes[1]["shape"]) == {"wheel_left", "gear", "wheel_right"}


def test_modes_of_shaft_line_count():
    result = invoke("modes", str(CONFIGS / "metro_wheelset.toml"), "-n", "0", "-f", "json")
    assert result.exit_code == 0
    assert len(json.loads(result.stdout)["modes"]) == 21  # 3 stations + 2 x 9 interior nodes


def test_usage_errors_exit_2():
    assert invoke("design").exit_code == 2
    assert invoke("design", BENCH, "--format", "xml").exit_code == 2
    assert invoke("frobnicate").exit_code == 2


def test_version_and_help():
    assert invoke("--version").stdout.startswith("dvatool ")
    assert invoke("--help").exit_code == 0


def installed_exe() -> str | None:
    beside = Path(sys.executable).parent / "dvatool"
    return str(beside) if beside.exists() else shutil.which("dvatool")


@pytest.mark.skipif(
    installed_exe() is None and not os.environ.get("CI"),
    reason="dvatool console script not installed",
)
def test_installed_command_subprocess(tmp_path):
    """One real run of the installed console script, as a user would (required in CI)."""
    exe = installed_exe()
    assert exe is not None, "dvatool console script missing: the install step is broken"
    proc = subprocess.run(
        [exe, "design", BENCH, "--format", "json"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["absorbers"][0]["name"] == "A1"
    bad = tmp_path / "bad.toml"
    bad.write_text("[wheelset]\nrolling_radius = -1\n")
    proc = subprocess.run(
        [exe, "design", str(bad)], capture_output=True, text=True, timeout=120, check=False
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert f"error: {bad}: wheelset.rolling_radius: must be > 0 (got -1.0)" in proc.stderr
    proc = subprocess.run(
        [sys.executable, "-m", "dvatool", "--help"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0 and "design" in proc.stdout


def test_public_api_names_resolve():
    """Every name of dvatool.__all__ imports lazily (the notebook API of the README)."""
    import dvatool

    for name in dvatool.__all__:
        assert getattr(dvatool, name) is not None, name


def test_a_response_station_at_a_node_of_a_targeted_mode_is_an_error(tmp_path):
    """The mode does not show in the receptance at a node: its attenuation is not defined
    (the trial's brake at mode 1's node gave '15.43 dB' and a search run to its bounds)."""
    text = (
        Path(BENCH)
        .read_text()
        .replace('response_station = "wheel_left"', 'response_station = ["wheel_left", "gear"]')
    )
    cfg = tmp_path / "node.toml"
    cfg.write_text(text)
    res = invoke("design", str(cfg))
    assert res.exit_code == 2
    assert 'wheelset.response_station: "gear" is at a node of mode 1' in res.stderr
    assert "Traceback" not in res.output
