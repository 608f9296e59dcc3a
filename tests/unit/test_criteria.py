"""[criteria]: schema, evaluation registry, and `dvatool design` exit codes."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import parse_config
from dvatool.criteria import CRITERIA, CriteriaSpec, evaluate_criteria, overall
from dvatool.io.problems import ConfigError

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BENCH = CONFIGS / "ltn_inrets_bench.toml"


def bench(**criteria: object) -> dict:
    data = tomllib.loads(BENCH.read_text())
    data["criteria"] = criteria
    return data


def problems(data: dict) -> list[str]:
    with pytest.raises(ConfigError) as info:
        parse_config(data, "f.toml")
    return info.value.lines()


def test_scalar_and_per_mode_limits_parse():
    assert parse_config(bench(min_attenuation_db=15), "f").criteria.min_attenuation_db == 15.0
    table = parse_config(bench(min_attenuation_db={"2": 15, "1": 18.5}), "f").criteria
    assert table.min_attenuation_db == {1: 18.5, 2: 15.0}


@pytest.mark.parametrize(
    ("criteria", "expected"),
    [
        ({"min_attenuation_db": {"x": 1.0}}, 'criteria.min_attenuation_db: "x" is not a mode'),
        ({"min_attenuation_db": {"0": 1.0}}, "is the rigid-body mode"),
        ({"min_attenuation_db": {"1": True}}, "mode 1: expected a number (got true)"),
        ({"min_attenuation_db": {"1": float("nan")}}, "mode 1: must be a finite number"),
        ({"min_attenuation_db": {}}, "criteria.min_attenuation_db: an empty table"),
        ({"min_attenuation_db": [15.0]}, "expected a number or a table of mode = value"),
        ({"min_attenuation_db": {"3": 15.0}}, "criteria.min_attenuation_db.3: no absorber"),
        ({"min_yield": 1.5}, "criteria.min_yield: must be a fraction in [0, 1] (got 1.5)"),
        ({"max_ring_outer_radius": 0}, "criteria.max_ring_outer_radius: must be > 0"),
        ({"min_yeld": 0.9}, "criteria.min_yeld: unknown key (did you mean 'min_yield'?)"),
        ({"min_worst_case_attenuation_db": "12"}, 'expected a number (got "12")'),
    ],
)
def test_bad_criteria_name_the_key(criteria, expected):
    lines = problems(bench(**criteria))
    assert len(lines) == 1 and expected in lines[0], lines


def test_every_schema_key_has_a_registered_criterion():
    from dvatool.registry import ANALYSES

    brought = {c.key for a in ANALYSES.values() for c in a.criteria}  # analyses' own keys
    assert set(CriteriaSpec.model_fields) - {"registered"} == set(CRITERIA) - brought


def test_verdicts_pass_fail_and_not_evaluated():
    spec = parse_config(
        bench(min_attenuation_db={"1": 18.0, "2": 18.0}, min_yield=0.9), "f"
    ).criteria
    verdicts = evaluate_criteria(spec, {"attenuation_db[1]": 20.66, "attenuation_db[2]": 17.8})
    assert [(v.name, v.status) for v in verdicts] == [
        ("min_attenuation_db[mode 1]", "pass"),
        ("min_attenuation_db[mode 2]", "fail"),
        ("min_yield", "not_evaluated"),
    ]
    assert verdicts[1].margin == pytest.approx(-0.2)
    assert "short by 0.20 dB" in verdicts[1].message()
    assert "not evaluated" in verdicts[2].message() and "sensitivity" in verdicts[2].message()
    assert overall(verdicts) == "fail"
    assert overall([verdicts[0], verdicts[2]]) == "pass"
    assert overall([verdicts[0], verdicts[2]], strict=True) == "fail"


def test_scalar_limit_covers_every_figure_of_its_kind_and_max_sense():
    spec = CriteriaSpec(min_attenuation_db=15.0, max_ring_outer_radius=0.06)
    figures = {
        "attenuation_db[10]": 16.0,
        "attenuation_db[2]": 14.0,
        "ring_outer_radius[A1]": 0.065,
    }
    verdicts = evaluate_criteria(spec, figures)
    assert [(v.figure, v.status) for v in verdicts] == [
        ("attenuation_db[2]", "fail"),
        ("attenuation_db[10]", "pass"),
        ("ring_outer_radius[A1]", "fail"),
    ]
    assert verdicts[2].name == "max_ring_outer_radius[absorber A1]"
    assert "over by 0.005 m" in verdicts[2].message()
    assert evaluate_criteria(None, figures) == []


def test_a_targeted_mode_whose_figure_is_a_reason_is_not_evaluated_with_that_reason():
    # a scalar limit on every targeted mode: mode 2's figure is the reason why it has no value
    spec = CriteriaSpec(min_worst_case_attenuation_db=10.0)
    why = "the Monte Carlo studies mode 1 only"
    verdicts = evaluate_criteria(
        spec, {"worst_case_attenuation_db[1]": 9.9, "worst_case_attenuation_db[2]": why}
    )
    assert [(v.name, v.status) for v in verdicts] == [
        ("min_worst_case_attenuation_db[mode 1]", "fail"),
        ("min_worst_case_attenuation_db[mode 2]", "not_evaluated"),
    ]
    assert verdicts[1].message() == f"min_worst_case_attenuation_db[mode 2]: not evaluated: {why}"
    assert verdicts[1].record()["reason"] == why


def test_merged_figures_value_beats_reason_and_two_reasons_are_both_kept():
    from dvatool.criteria import merged_figures

    name = "worst_case_attenuation_db[2]"
    ring, mc = {name: "no ring on mode 2"}, {name: "Monte Carlo of mode 1 only"}
    assert merged_figures(ring, {name: 3.0}) == {name: 3.0}
    assert merged_figures({name: 3.0}, mc) == {name: 3.0}
    assert merged_figures(ring, mc) == {name: "no ring on mode 2; Monte Carlo of mode 1 only"}
    assert merged_figures(ring, ring) == ring
    # a worst case two analyses give: the lower (the safe side of a min limit)
    assert merged_figures({name: 3.0}, {name: 2.5}) == {name: 2.5}


def test_design_figures_from_the_bench():
    from dvatool.evaluation import Evaluation

    figures = Evaluation(parse_config(bench(), "f"), "f").figures(["design"])
    assert sorted(figures) == ["attenuation_db[1]", "attenuation_db[2]"]
    # core's current value: A2 at the gear since Table 1's arrangement (was 20.66 at the wheel)
    assert figures["attenuation_db[1]"] == pytest.approx(22.88, abs=0.01)


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bench.toml"
    path.write_text(BENCH.read_text() + "\n[criteria]\n" + text + "\n")
    return path


def test_design_exits_1_on_a_failed_criterion_and_keeps_stdout(tmp_path):
    path = write(tmp_path, "min_attenuation_db = { 1 = 18.0, 2 = 18.0 }\nmin_yield = 0.9")
    result = CliRunner().invoke(app, ["design", str(path), "--format", "json"])
    assert result.exit_code == 1, result.output
    assert json.loads(result.stdout)["modes"][1]["index"] == 2
    assert "criterion failed" in result.stderr
    # mode 2: 17.60 dB, its resonance peaks with A2 at the gear (physics.md §2)
    assert "min_attenuation_db[mode 2]: 17.60 dB < 18.00 dB required (short by 0.40 dB)" in (
        result.stderr
    )
    assert "min_yield: not evaluated" in result.stderr


def test_design_exits_0_when_all_criteria_hold(tmp_path):
    path = write(tmp_path, "min_attenuation_db = 15.0")
    result = CliRunner().invoke(app, ["design", str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    assert result.stderr.count("criterion passed") == 2


def test_design_exits_2_on_a_bad_criterion(tmp_path):
    path = write(tmp_path, "min_attenuation_db = { 4 = 18.0 }")
    result = CliRunner().invoke(app, ["design", str(path)])
    assert result.exit_code == 2
    assert result.stdout == ""
    assert f"error: {path}: criteria.min_attenuation_db.4: no absorber targets mode 4" in (
        " ".join(result.stderr.split())
    )


@pytest.mark.parametrize(
    ("command", "limit"),
    [("design", "min_attenuation_db = 25.0"), ("ring", "max_ring_outer_radius = 0.04")],
)
def test_installed_command_judges_criteria_without_out(tmp_path, command, limit):
    """A fresh `dvatool design|ring FILE -f json` (no --out, so no outputs module imported by
    anyone) still computes its figures and exits 1 on a failed limit."""
    import subprocess
    import sys

    source = BENCH if command == "design" else BENCH.with_name("ltn_inrets_bench_ring.toml")
    text = source.read_text().split("\n[criteria]")[0]
    path = tmp_path / "c.toml"
    path.write_text(text + "\n[criteria]\n" + limit + "\n")
    run = subprocess.run(
        [sys.executable, "-m", "dvatool", command, str(path), "-f", "json"],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 1, run.stderr
    assert "criterion failed" in run.stderr and "not evaluated" not in run.stderr
