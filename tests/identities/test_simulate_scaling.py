"""`dvatool scale` then `dvatool simulate`: the full-scale image of the rig gives the rig's
results as the similitude laws say (physics.md §5, seed §5.1; docs/simulate.md). Short run."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"


def test_scaled_rig_results_follow_the_scaling_laws(tmp_path):
    text = RIG.read_text(encoding="utf-8")
    text = re.sub(r"duration = 20\.0 .*", "duration = 0.3", text)
    text = re.sub(r"start_frequency_hz = 170\.0.*", "start_frequency_hz = 225.0", text)
    text = re.sub(r"stop_frequency_hz = 250\.0.*", "stop_frequency_hz = 245.0", text)
    bench = tmp_path / "bench.toml"
    bench.write_text(text, encoding="utf-8")
    full = tmp_path / "full.toml"
    e = 4.0
    runner = CliRunner()
    scaled = runner.invoke(app, ["scale", str(bench), "--factor", "4", "--out", str(full)])
    assert scaled.exit_code == 0, scaled.output
    results = []
    for path in (bench, full):
        run = runner.invoke(app, ["simulate", str(path), "--format", "json"])
        assert run.exit_code == 0, run.output
        results.append(json.loads(run.stdout))
    b, f = results
    # dimensionless or e^0: velocity spectrum |FFT| [(rad/s)/Hz = rad], ratios
    for key in ("peak_without", "peak_with", "peak_ratio", "limit_cycle_area_ratio"):
        assert f[key] == pytest.approx(b[key], rel=1e-6), key
    # creepage x creep force: e^2; frequency: 1/e
    assert f["limit_cycle_area_without"] == pytest.approx(b["limit_cycle_area_without"] * e**2)
    assert f["creepage_peak_frequency_hz"] == pytest.approx(b["creepage_peak_frequency_hz"] / e)
    assert f["first_torsion_frequency_hz"] == pytest.approx(234.49 / e)
    # every numeric key by its rule (scaling/rules.py): the scaled bench JSON is the full run's
    from dvatool.scaling.rules import TABLE
    from dvatool.scaling.scale import numeric_leaves, scale_tree

    image, problems = scale_tree(b, e, TABLE.scope("json"))
    assert not problems, problems
    got = dict(numeric_leaves(f))
    checked = 0
    for loc, value in numeric_leaves(image):
        if loc == ("wall_time_s",):
            continue
        assert got[loc] == pytest.approx(value, rel=1e-6, abs=1e-12 * max(1.0, abs(value))), loc
        checked += 1
    assert checked > 60
    for key in ("peak_ratio_cap", "linear_peak_ratio", "contact_damping_ratio"):
        assert b[key] is not None
