"""``dvatool sensitivity`` through typer's CliRunner: contracts, files, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import parse_config
from dvatool.io.problems import ConfigError
from dvatool.io.toml import read_toml

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BENCH = str(CONFIGS / "ltn_inrets_bench.toml")


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def test_sweep_json_contract():
    r = invoke("sensitivity", BENCH, "--parameter", "inertia", "--points", "11", "-f", "json")
    assert r.exit_code == 0, r.stderr
    p = json.loads(r.stdout)
    assert p["parameter"] == "inertia" and p["mode"] == 1
    assert len(p["factors"]) == 11 == len(p["peak_attenuation_db"])
    assert len(p["resonance_attenuation_db"]) == 11
    assert p["factors"][5] == 1.0
    assert p["peak_attenuation_db"][5] == pytest.approx(22.8777, abs=1e-3)  # A2 at the gear
    assert p["threshold_db"] == 15.0 and p["absorbers"] == ["A1"]


def test_sweep_table_and_files(tmp_path):
    out = tmp_path / "out"
    r = invoke(
        "sensitivity", BENCH, "-p", "stiffness", "-r", "0.8:1.2", "-n", "5", "--out", str(out)
    )
    assert r.exit_code == 0, r.stderr
    assert "band-peak attenuation [dB]" in r.stdout
    assert sorted(f.name for f in out.iterdir()) == [
        "sensitivity.json", "sensitivity_sweep.csv", "sweep.png"
    ]  # fmt: skip
    assert (out / "sensitivity_sweep.csv").read_text().count("\n") == 6  # header + 5 points


def test_map_json_and_files(tmp_path):
    out = tmp_path / "map"
    r = invoke(
        "sensitivity", BENCH, "-p", "inertia", "-p", "stiffness", "-n", "5",
        "-r", "0.8:1.2", "-r", "0.9:1.1", "-f", "json", "--out", str(out),
    )  # fmt: skip
    assert r.exit_code == 0, r.stderr
    p = json.loads(r.stdout)
    assert p["parameters"] == ["inertia", "stiffness"]
    assert len(p["peak_attenuation_db"]) == 5 and len(p["peak_attenuation_db"][0]) == 5
    assert p["peak_attenuation_db"][2][2] == pytest.approx(22.8777, abs=1e-3)  # A2 at the gear
    assert {f.name for f in out.iterdir()} == {
        "sensitivity.json", "sensitivity_summary.csv", "sensitivity_map.csv", "map.png"
    }  # fmt: skip


def test_monte_carlo_json_contract_and_seed():
    args = ("sensitivity", BENCH, "--monte-carlo", "2000", "--seed", "3", "-f", "json", "-j", "1")
    a = json.loads(invoke(*args).stdout)
    b = json.loads(invoke(*args).stdout)
    assert a == b
    assert a["samples"] == 2000 and a["threshold_db"] == 15.0 and a["seed"] == 3
    assert 0.0 <= a["yield"] <= 1.0
    assert set(a["percentiles_db"]) >= {"5", "50", "95"}
    assert a["scatter"]["frequency"] == {"normal": 0.02}


def test_monte_carlo_files(tmp_path):
    out = tmp_path / "mc"
    r = invoke("sensitivity", BENCH, "--monte-carlo", "500", "--threshold", "18", "--out", str(out))
    assert r.exit_code == 0, r.stderr
    assert "yield >= 18 dB" in r.stdout
    assert {f.name for f in out.iterdir()} == {
        "sensitivity.json", "sensitivity_summary.csv", "sensitivity_histogram.csv", "histogram.png"
    }  # fmt: skip


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("-p", "inertai"), 'unknown parameter "inertai"'),
        (("-p", "inertia", "-r", "1.5:0.5"), "LOW < HIGH"),
        (("-p", "inertia", "-r", "abc"), "expected LOW:HIGH"),
        (("-p", "inertia", "-r", "0:1.5"), "factors must be > 0"),
        (("-p", "inertia", "-p", "stiffness", "-p", "damping"), "at most two"),
        (("-p", "inertia", "-p", "inertia"), "two different parameters"),
        (("-p", "temperature"), "temperature needs a ring material"),
        (("-p", "frequency", "-r", "0.5:2.5"), "above mode 2"),
        (("-p", "inertia", "--mode", "3"), "no torsional mode 3"),
        (("-p", "inertia", "--absorber", "A9"), 'no absorber "A9"'),
        (("--monte-carlo", "10", "-p", "inertia"), "takes its parameters"),
        ((), "give --parameter"),
    ],
)
def test_bad_usage_exits_2(args, message):
    r = invoke("sensitivity", BENCH, *args)
    assert r.exit_code == 2, r.stdout
    assert message in r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""


def test_monte_carlo_without_scatter_exits_2():
    r = invoke("sensitivity", str(CONFIGS / "ltn_inrets_bench_realised.toml"), "--monte-carlo", "9")
    assert r.exit_code == 2
    assert "no scatter given" in r.stderr


def _with_sensitivity(text: str, tmp_path) -> str:
    path = tmp_path / "bench.toml"
    base = Path(BENCH).read_text().split("[sensitivity]")[0]
    path.write_text(base + text)
    return str(path)


@pytest.mark.parametrize(
    ("section", "message"),
    [
        ("[sensitivity.scatter]\nstifness = { uniform = 0.1 }\n",
         "sensitivity.scatter.stifness: unknown key (did you mean 'stiffness'?)"),
        ("[sensitivity.scatter]\nstiffness = { uniform = 0.1, normal = 0.1 }\n",
         "sensitivity.scatter.stiffness: give exactly one of"),
        ("[sensitivity.scatter]\nstiffness = { normal = 0.5 }\n",
         "sensitivity.scatter.stiffness.normal: must be <= 0.25"),
        ("[sensitivity.scatter]\nstiffness = { uniform = 1.5 }\n",
         "sensitivity.scatter.stiffness.uniform: must be < 1"),
        ("[sensitivity.scatter]\nstiffness = { uniform = [1.2, 0.9] }\n",
         "sensitivity.scatter.stiffness.uniform: low must be <= high"),
        ("[sensitivity.scatter]\nstiffness = { uniform = [0.9, 1.0, 1.1] }\n",
         "expected a number or a pair"),
        ("[sensitivity.scatter]\ntemperature = { normal = 5.0 }\n",
         "temperature is absolute"),
        ("[sensitivity]\nthreshold_db = true\n", "sensitivity.threshold_db: expected a number"),
    ],
)  # fmt: skip
def test_bad_scatter_config(section, message, tmp_path):
    path = _with_sensitivity(section, tmp_path)
    with pytest.raises(ConfigError) as info:
        parse_config(read_toml(path), path)
    assert any(message in line for line in info.value.lines()), info.value.lines()
    r = invoke("sensitivity", path, "--monte-carlo", "10")
    assert r.exit_code == 2 and message in r.stderr


def test_temperature_scatter_needs_a_ring(tmp_path):
    path = _with_sensitivity("[sensitivity.scatter]\ntemperature = { uniform = [-20, 40] }\n",
                             tmp_path)  # fmt: skip
    r = invoke("sensitivity", path, "--monte-carlo", "10")
    assert r.exit_code == 2
    assert "temperature needs a ring material" in r.stderr


def test_no_progress_bar_when_not_interactive():
    r = invoke("sensitivity", BENCH, "--monte-carlo", "3000", "-f", "json")
    assert r.exit_code == 0
    assert "━" not in r.stderr and "designs in" in r.stderr


def test_ring_config_studies_the_realised_ring(tmp_path):
    ring = str(CONFIGS / "ltn_inrets_bench_ring.toml")
    r = invoke("sensitivity", ring, "-p", "temperature", "-r", "-20:50", "-n", "8", "-f", "json")
    assert r.exit_code == 0, r.stderr
    assert "realised ring" in r.stderr and "design temperature 20" in r.stderr
    p = json.loads(r.stdout)
    assert p["parameter"] == "temperature" and "realised ring" in p["studied"]
    assert 20.0 in p["values"]  # the design temperature is always a point
    path = tmp_path / "ring.toml"
    path.write_text(
        Path(ring).read_text() + "\n[sensitivity.scatter]\ntemperature = { uniform = [-20, 40] }\n"
    )
    r = invoke("sensitivity", str(path), "--monte-carlo", "200", "-f", "json")
    assert r.exit_code in (0, 1), r.stderr
    p = json.loads(r.stdout)
    assert p["samples"] == 200 and 0.0 < p["yield"] < 1.0
