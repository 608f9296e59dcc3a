"""Criteria computed by the ring and Monte Carlo analyses: dvatool batch, ring and sensitivity
evaluate them (not "not evaluated") and exit 1 when one fails."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from dvatool.cli import app

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def write(
    tmp_path: Path, name: str, source: str, criteria: str, threshold_db: float = 15.0
) -> Path:
    text = (CONFIGS / source).read_text()
    # the bench's yield at 15 dB is 1.0 (A2 at the gear): a failing yield needs a higher threshold
    text = text.replace("threshold_db = 15.0", f"threshold_db = {threshold_db}")
    text = text.split("\n[criteria]")[0].split("# Acceptance criteria")[0]
    path = tmp_path / name
    path.write_text(text + "\n[criteria]\n" + criteria + "\n")
    return path


def test_batch_evaluates_yield_and_ring_figures(tmp_path):
    good = write(tmp_path, "good.toml", "ltn_inrets_bench.toml", "min_yield = 0.95")
    bad = write(tmp_path, "bad.toml", "ltn_inrets_bench.toml", "min_yield = 0.999", 21.0)
    ring = write(
        tmp_path,
        "ring.toml",
        "ltn_inrets_bench_ring.toml",
        "max_ring_outer_radius = 0.04\nmin_worst_case_attenuation_db = 2.0",
    )
    out = tmp_path / "out"
    res = CliRunner().invoke(
        app, ["batch", str(good), str(bad), str(ring), "--out", str(out), "-j", "1"]
    )
    assert res.exit_code == 1, res.output
    records = {r["config"]: r for r in json.loads((out / "summary.json").read_text())["configs"]}
    assert records["good"]["status"] == "pass"
    assert records["good"]["figures"]["yield"] > 0.99
    assert records["bad"]["status"] == "fail"
    ring_rec = records["ring"]
    assert ring_rec["status"] == "fail"
    by_name = {c["figure"]: c["status"] for c in ring_rec["criteria"]}
    assert by_name["ring_outer_radius[A1]"] == "fail"  # R = 45.7 mm > 40 mm
    assert by_name["worst_case_attenuation_db[1]"] == "pass"  # 2.19 dB at -20 degC >= 2 dB
    # A2 (mode 2) has no ring: its worst case is reported as not evaluated, with why
    worst2 = next(c for c in ring_rec["criteria"] if c["figure"] == "worst_case_attenuation_db[2]")
    assert worst2["status"] == "not_evaluated"
    assert "no absorber on mode 2 has an [absorbers.ring]" in worst2["reason"]
    assert (out / "ring" / "ring.json").exists() and (out / "good" / "sensitivity.json").exists()


def test_ring_and_sensitivity_commands_exit_1_on_failed_criteria(tmp_path):
    ring = write(
        tmp_path, "ring.toml", "ltn_inrets_bench_ring.toml", "max_ring_outer_radius = 0.04"
    )
    res = CliRunner().invoke(app, ["ring", str(ring), "-f", "json"])
    assert res.exit_code == 1, res.output
    assert "criterion failed" in res.stderr and "max_ring_outer_radius[absorber A1]" in res.stderr
    json.loads(res.stdout)  # the result is still on stdout
    bad = write(tmp_path, "bad.toml", "ltn_inrets_bench.toml", "min_yield = 0.999", 21.0)
    res = CliRunner().invoke(app, ["sensitivity", str(bad), "--monte-carlo", "2000", "-f", "json"])
    assert res.exit_code == 1, res.output
    assert "criterion failed" in res.stderr and "yield" in res.stderr
