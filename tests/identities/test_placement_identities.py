"""``dvatool place``: every figure is what ``dvatool design`` gives with the absorber at that
station and ``inertia_ratio = inertia / effective_inertia`` there (docs/placement.md)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.io.toml import read_toml, toml_text

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def invoke(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args])


def design_at(tmp_path: Path, config: Path, index: int, candidate: dict) -> dict:
    """``dvatool design -f json`` of the config with absorber ``index`` moved, as a user
    would write it."""
    data = read_toml(config)
    spec = data["absorbers"][index]
    spec["station"] = candidate["station"]
    spec["inertia_ratio"] = candidate["inertia"] / candidate["effective_inertia"]
    path = tmp_path / f"moved_{index}_{candidate['station']}.toml"
    path.write_text(toml_text(data))
    r = invoke("design", path, "-f", "json")
    assert r.exit_code == 0, r.output
    return json.loads(r.stdout)


@pytest.mark.parametrize(
    ("config", "options"),
    [
        ("ltn_inrets_bench.toml", []),
        ("ltn_inrets_bench.toml", ["--same-ratio"]),
        ("ltn_inrets_bench.toml", ["--inertia", "A2=0.002"]),
        ("metro_wheelset.toml", []),
    ],
)
def test_every_candidate_equals_a_design_run(tmp_path, config, options):
    path = CONFIGS / config
    r = invoke("place", path, "-f", "json", *options)
    assert r.exit_code == 0, r.output
    payload = json.loads(r.stdout)
    for i, absorber in enumerate(payload["absorbers"]):
        for c in absorber["candidates"]:
            if not c["feasible"]:
                assert "node" in c["reason"]
                continue
            d = design_at(tmp_path, path, i, c)
            a = d["absorbers"][i]
            assert a["station"] == c["station"]
            assert a["effective_inertia"] == pytest.approx(c["effective_inertia"], rel=1e-12)
            assert a["inertia"] == pytest.approx(c["inertia"], rel=1e-12)
            assert a["stiffness"] == pytest.approx(c["stiffness"], rel=1e-12)
            assert a["damping"] == pytest.approx(c["damping"], rel=1e-12)
            got = {str(m["index"]): m["attenuation_db"] for m in d["modes"]}
            assert got == pytest.approx(c["attenuation_db"], abs=1e-9)


def test_best_combination_equals_a_design_run(tmp_path):
    path = CONFIGS / "ltn_inrets_bench.toml"
    payload = json.loads(invoke("place", path, "-f", "json").stdout)
    best = payload["best_combination"]
    assert (
        best["search"] == "exhaustive" and best["combinations"] == 6
    )  # A1: 2 (gear a node), A2: 3
    data = read_toml(path)
    for spec in data["absorbers"]:
        spec["station"] = best["stations"][spec["name"]]
    moved = tmp_path / "best.toml"
    moved.write_text(toml_text(data))
    d = json.loads(invoke("design", moved, "-f", "json").stdout)
    got = {str(m["index"]): m["attenuation_db"] for m in d["modes"]}
    assert got == pytest.approx(best["attenuation_db"], abs=1e-9)
    assert best["worst_attenuation_db"] == pytest.approx(min(got.values()), abs=1e-12)
    # every other combination is no better (exhaustive)
    for a in payload["absorbers"]:
        for c in a["candidates"]:
            if c["feasible"]:
                assert c["worst_attenuation_db"] <= best["worst_attenuation_db"] + 1e-12
