"""``dvatool ring`` worst-case tuning, material selection and multi-ring inputs (docs/ring.md):
the JSON contract, bad input (one line each, exit 2) and the realised-inertia feasibility rule."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import load_config
from dvatool.ring.schema import ring_material_problems

ROOT = Path(__file__).resolve().parents[2]
RING = ROOT / "configs" / "ltn_inrets_bench_ring.toml"
BASE = (
    'ring_material = "steel"\naxle_radius = 0.02\nmax_outer_radius = 0.06\n'
    "layer_thickness = [0.0005, 0.006]\n"
)


def run(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def _config_with(tmp_path, ring_lines: str) -> Path:
    text = RING.read_text()
    start = text.index("[absorbers.ring]")
    end = text.index("[[absorbers]]", start)
    path = tmp_path / "c.toml"
    path.write_text(text[:start] + "[absorbers.ring]\n" + ring_lines + "\n" + text[end:])
    return path


def test_ring_json_gains_tuning_records_and_keeps_its_keys():
    res = run("ring", RING, "--format", "json")
    assert res.exit_code == 0, res.output
    ring = json.loads(res.stdout)["absorbers"][0]["ring"]
    for key in ("attenuation_db", "worst_case_attenuation_db", "worst_case_temperature",
                "feasible", "limits", "message", "equal_peak", "temperature_range"):  # fmt: skip
        assert key in ring, key
    assert ring["tuning"] == "worst-case"
    dt = ring["design_temperature_tuning"]
    assert dt["tuning"] == "material-optimum"
    assert ring["worst_case_attenuation_db"] >= dt["worst_case_attenuation_db"]
    assert ring["candidates"] == [] and ring["parts"] == []
    assert -20.0 <= ring["worst_case_temperature"] <= 50.0


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("count = 0", "absorbers[0].ring.count: must be"),
        ("count = 5", "absorbers[0].ring.count: must be 1-4 rings side by side (got 5)"),
        (
            'tuning = "material-optimum"\ncount = 2',
            "absorbers[0].ring.count: several rings are tuned jointly by the worst-case tuning",
        ),
        (
            'tuning = "equal-peak"\nrobust = { frequency_scatter = 0.05 }',
            "absorbers[0].ring.robust: the host scatter is part of the worst-case tuning",
        ),
    ],
)
def test_bad_count_and_robust_are_one_line_errors(tmp_path, line, message):
    path = _config_with(tmp_path, 'material = "butyl-60"\nmax_width = 0.04\n' + BASE + line)
    res = run("ring", path)
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], res.stderr
    assert "Traceback" not in res.output


def test_unknown_material_in_a_list(tmp_path):
    path = _config_with(
        tmp_path, 'material = ["butyl-60", "natral-rubber-50"]\nmax_width = 0.04\n' + BASE
    )
    res = run("ring", path)
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "absorbers[0].ring.material[1]: unknown material" in lines[0]
    assert "did you mean 'natural-rubber-50'?" in lines[0]


def test_auto_without_an_elastomer_is_a_problem():
    config = load_config(RING)
    raw = config.model_dump(exclude_none=True)
    raw["absorbers"][0]["ring"]["material"] = "auto"
    from dvatool.config import parse_config

    problems = ring_material_problems(parse_config(raw), {"steel": "metal"})
    assert len(problems) == 1
    assert problems[0].path == "absorbers[0].ring.material"
    assert "has none" in problems[0].message


@pytest.mark.parametrize("tuning", ["material-optimum", "worst-case"])
def test_a_ring_short_of_its_inertia_is_not_feasible(tmp_path, tuning):
    """The held-out tram case in small: max_width holds about 95 % of the designed J_a."""
    path = _config_with(
        tmp_path,
        f'material = "butyl-60"\ntuning = "{tuning}"\nmax_width = 0.0123\n'
        "temperature_range = [-20.0, 50.0]\n" + BASE,
    )
    res = run("ring", path, "--format", "json")
    assert res.exit_code == 0, res.output
    a1 = json.loads(res.stdout)["absorbers"][0]
    ring = a1["ring"]
    assert ring["inertia"] < 0.995 * ring["equal_peak"]["inertia"]
    assert ring["feasible"] is False
    assert "max_width" in ring["limits"]
    assert "% short of the designed" in ring["message"]
    assert "no ring meets the targets" in res.stderr
