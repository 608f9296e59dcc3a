"""``dvatool place`` from the command line: JSON keys, options, bad input, files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

BENCH = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_bench.toml"


def invoke(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args])


def test_json_keys_and_the_bench_answer():
    """The issue's keys; on the bench A2 at the gear gives 22.9 / 17.6 dB with its designed
    inertia, at the wheel (same inertia, an eighth of the needed ratio) mode 2 only 11.5 dB."""
    r = invoke("place", BENCH, "-f", "json")
    assert r.exit_code == 0, r.output
    p = json.loads(r.stdout)
    a1, a2 = p["absorbers"]
    assert {"name", "best_station", "candidates"} <= set(a2)
    by_station = {c["station"]: c for c in a2["candidates"]}
    assert set(by_station["gear"]) >= {"station", "effective_inertia", "inertia", "attenuation_db"}
    assert by_station["gear"]["attenuation_db"] == pytest.approx({"1": 22.88, "2": 17.60}, abs=0.01)
    assert by_station["wheel_left"]["attenuation_db"]["2"] == pytest.approx(11.46, abs=0.01)
    assert a2["best_station"] == "gear"
    gear = {c["station"]: c for c in a1["candidates"]}["gear"]
    assert gear["feasible"] is False and "node of mode 1" in gear["reason"]
    assert p["inertia_rule"] == "designed"


def test_same_ratio_and_given_inertia():
    """--same-ratio keeps lambda (A2 at the wheel: 8 x heavier, detunes A1 by 2.2 dB);
    --inertia NAME=J fixes J for one absorber."""
    p = json.loads(invoke("place", BENCH, "-f", "json", "--same-ratio").stdout)
    a2 = {c["station"]: c for c in p["absorbers"][1]["candidates"]}
    assert a2["wheel_left"]["inertia_ratio"] == pytest.approx(0.027, rel=1e-12)
    assert a2["wheel_left"]["change_db"]["1"] == pytest.approx(-2.21, abs=0.01)
    p = json.loads(invoke("place", BENCH, "-f", "json", "--inertia", "A2=0.001").stdout)
    assert all(c["inertia"] == 0.001 for c in p["absorbers"][1]["candidates"])
    assert p["absorbers"][0]["candidates"][0]["inertia"] == pytest.approx(2.04722e-3, rel=1e-5)


def test_stations_option_and_files(tmp_path):
    r = invoke("place", BENCH, "--stations", "wheel_left,gear", "--out", tmp_path / "o")
    assert r.exit_code == 0, r.output
    assert "Candidate stations" in r.stdout and "Best combination" in r.stdout
    assert sorted(f.name for f in (tmp_path / "o").iterdir()) == [
        "placement.csv", "placement.json", "placement.png", "placement_best.csv"
    ]  # fmt: skip
    p = json.loads((tmp_path / "o" / "placement.json").read_text())
    assert [c["station"] for c in p["absorbers"][0]["candidates"]] == ["wheel_left", "gear"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--stations", "wheel_left,wheel_rite"], '--stations: unknown station "wheel_rite"'),
        (["--stations", ""], "--stations: expected a comma-separated list"),
        (["--stations", "gear,"], "--stations: expected a comma-separated list"),
        (["--inertia", "-1"], "--inertia: expected J [kg m^2] > 0"),
        (["--inertia", "A9=0.001"], '--inertia: no absorber named "A9"'),
        (["--inertia", "0.001", "--same-ratio"], "give one of them, not both"),
    ],
)
def test_bad_options_one_line_exit_2(args, message):
    r = invoke("place", BENCH, *args)
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], r.stderr
    assert r.stdout == "" and "Traceback" not in r.output


def test_optimised_candidates_say_whether_their_search_converged():
    """A JSON reader can tell which candidates stopped at a bound (the trial: neither
    converged nor evaluations was there); the configured station's count is design's."""
    optimised = BENCH.with_name("ltn_inrets_bench_optimised.toml")
    r = invoke("place", optimised, "-f", "json")
    a1 = json.loads(r.stdout)["absorbers"][0]
    here = {c["station"]: c for c in a1["candidates"]}["wheel_left"]
    assert here["converged"] is True and "convergence_message" not in here
    design = invoke("design", optimised, "-f", "json")
    assert here["evaluations"] == json.loads(design.stdout)["absorbers"][0]["evaluations"]
