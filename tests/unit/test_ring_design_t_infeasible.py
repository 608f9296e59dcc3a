"""``dvatool ring``: a design-temperature ring that is infeasible is never shown as an option.

trial3's tram ring (``tests/regression/data/trial3_tram_ring.toml``, natural-rubber-50 over
-20..40 degC): the worst-case ring gives 2.19 dB at 20 degC, 1.40 dB worst; the
design-temperature (material-optimum) ring beside it holds J_a 41.5 % short of the design
(``feasible: false``). Text, table, CSV and plot legend say so; a feasible one (the shipped
bench ring) keeps the "against the design-temperature ring" comparison.
"""

from __future__ import annotations

import csv
from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import load_config
from dvatool.materials.models import material_library
from dvatool.ring.plots import plot_attenuation_vs_temperature
from dvatool.ring.report import RingReport
from dvatool.ring.run import run_rings

ROOT = Path(__file__).resolve().parents[2]
TRAM = ROOT / "tests" / "regression" / "data" / "trial3_tram_ring.toml"
BENCH = ROOT / "configs" / "ltn_inrets_bench_ring.toml"


def rings(path: Path):
    config = load_config(path)
    return run_rings(config, material_library(config), str(path))


@pytest.fixture(scope="module")
def tram():
    return rings(TRAM)


def test_the_infeasible_design_temperature_ring_is_no_option_in_the_text(tram):
    dt = tram.designs[0].design_temperature_tuning
    assert dt is not None and not dt.feasible and not dt.eligible
    text = "\n".join(RingReport(tram).notes())
    assert "against the design-temperature ring" not in text
    assert "is not an option, it is infeasible: the inertia does not fit" in text
    assert "41.5 % short of the designed" in text
    # it holds 58.5 % of J_a and beats the chosen ring in the worst case (3.54 against 1.40 dB):
    # the text says a lighter design may realise more (inertia_ratio 0.0175 instead of 0.03
    # gives a feasible worst-case ring of 4.83 dB worst, 8.07 dB at 20 degC)
    assert dt.inertia / tram.designs[0].ideal.inertia == pytest.approx(0.585, abs=1e-3)
    assert "that lighter ring (58.5 % of the designed J_a) does better in the worst case" in text
    assert "inertia_ratio x 0.585" in text


def test_the_tuning_table_says_it_does_not_fit_and_why(tram):
    report = RingReport(tram)
    rows = report.tuning_rows()
    assert [(r["tuning"], r["feasible"]) for r in rows] == [
        ("worst-case", "yes"),
        ("material-optimum (design T), no option", "no"),
    ]
    (note,) = report.tuning_notes()
    assert note.startswith("A1: the design-temperature ring is no option: the inertia does not")


def test_the_plot_legend_says_infeasible(tram):
    fig = plot_attenuation_vs_temperature(tram)
    labels = [line.get_label() for ax in fig.axes for line in ax.get_lines()]
    (label,) = [s for s in labels if s.startswith("design-temperature ring")]
    assert "no option, infeasible: the inertia does not fit" in label


def test_ring_out_writes_the_fits_column(tmp_path):
    res = CliRunner().invoke(app, ["ring", str(TRAM), "--out", str(tmp_path)])
    assert res.exit_code == 1, res.output  # the config's own criteria fail (2.19 dB < 10 dB)
    with (tmp_path / "ring_tuning.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["fits"] for r in rows] == ["yes", "no"]
    assert "is not an option, it is infeasible" in res.stdout


def test_a_feasible_design_temperature_ring_keeps_the_comparison():
    result = rings(BENCH)
    dt = result.designs[0].design_temperature_tuning
    assert dt is not None and dt.eligible and dt.why_not_eligible == ""
    text = "\n".join(RingReport(result).notes())
    assert "against the design-temperature ring (material-optimum)" in text
    assert "lighter ring" not in text
    assert RingReport(result).tuning_notes() == []
    # the same ring, made infeasible: the comparison is replaced
    d = result.designs[0]
    bad = replace(dt, feasible=False, message="the stiffness does not fit: g too small")
    result.designs[0] = replace(d, design_temperature_tuning=bad)
    text = "\n".join(RingReport(result).notes())
    assert "against the design-temperature ring" not in text
    assert "infeasible: the stiffness does not fit: g too small" in text
    assert bad.short_why_not_eligible == "infeasible: the stiffness does not fit" + (
        f" ({', '.join(bad.limits)} bind)" if bad.limits else ""
    )
