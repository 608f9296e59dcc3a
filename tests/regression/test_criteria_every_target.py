"""A scalar per-mode limit judges every mode an absorber targets (trial3's two configs).

``data/trial3_tram_shaft.toml``: absorbers on modes 1 and 2 and a Monte Carlo scatter, which
studies mode 1 (the first absorber's); ``data/trial3_tram_ring.toml``: the same shaft line with
a ring on A1 only. Before the fix, ``min_worst_case_attenuation_db`` and
``min_realised_attenuation_db`` were judged on mode 1 and mode 2 vanished from every verdict.
Mode 2 must be reported as not evaluated, with why; mode 1's figures are pinned (golden numbers
of this version, not published values: the Monte Carlo at its seed 3, 2000 samples).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    out = tmp_path_factory.mktemp("batch")
    files = [str(DATA / "trial3_tram_shaft.toml"), str(DATA / "trial3_tram_ring.toml")]
    res = CliRunner().invoke(app, ["batch", *files, "--out", str(out), "-j", "1"])
    assert res.exit_code == 1, res.output  # both fail a criterion
    summary = json.loads((out / "summary.json").read_text())
    return {r["config"]: r for r in summary["configs"]}


def verdicts(record: dict) -> dict[str, dict]:
    return {c["name"]: c for c in record["criteria"]}


def test_monte_carlo_worst_case_judges_mode_1_and_reports_mode_2_not_evaluated(records):
    v = verdicts(records["trial3_tram_shaft"])
    assert v["min_worst_case_attenuation_db[mode 1]"]["status"] == "fail"
    assert v["min_worst_case_attenuation_db[mode 1]"]["value"] == pytest.approx(9.927, abs=0.01)
    mode2 = v["min_worst_case_attenuation_db[mode 2]"]
    assert mode2["status"] == "not_evaluated"
    assert "studies mode 1 only" in mode2["reason"] and "--mode 2" in mode2["reason"]
    assert v["min_yield"]["value"] == pytest.approx(0.865, abs=1e-3)
    assert v["min_attenuation_db[mode 2]"]["status"] == "fail"  # 6.20 dB < 8 dB


def test_ring_on_a1_only_reports_mode_2_not_evaluated(records):
    v = verdicts(records["trial3_tram_ring"])
    assert v["min_realised_attenuation_db[mode 1]"]["value"] == pytest.approx(2.193, abs=0.01)
    assert v["min_worst_case_attenuation_db[mode 1]"]["value"] == pytest.approx(1.398, abs=0.01)
    for key in ("min_realised_attenuation_db", "min_worst_case_attenuation_db"):
        mode2 = v[f"{key}[mode 2]"]
        assert mode2["status"] == "not_evaluated"
        assert "no absorber on mode 2 has an [absorbers.ring] (A2" in mode2["reason"]
    assert v["max_ring_outer_radius[absorber A1]"]["status"] == "fail"
    assert records["trial3_tram_ring"]["figures"]["worst_case_attenuation_db[2]"].startswith(
        "no absorber on mode 2"
    )
