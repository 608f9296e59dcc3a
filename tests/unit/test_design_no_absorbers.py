"""``dvatool design`` on a config without ``[[absorbers]]``: the torsion modes' resonance peaks
without absorbers in the table, JSON and CSV alike, one stderr line that nothing was designed,
exit 0; criteria on the attenuation are not evaluated, with that reason; ``batch`` and
``report`` run it too."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import matplotlib.pyplot as plt
import pytest
from typer.testing import CliRunner

from dvatool.cli import app

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BENCH = (CONFIGS / "ltn_inrets_bench.toml").read_text(encoding="utf-8")
NO_ABSORBERS = BENCH[: BENCH.index("[[absorbers]]")]  # the bench wheelset alone


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


@pytest.fixture
def bare(tmp_path) -> Path:
    path = tmp_path / "bare.toml"
    path.write_text(NO_ABSORBERS, encoding="utf-8")
    return path


def test_table_gives_the_peaks_and_one_line_on_stderr(bare):
    res = invoke("design", str(bare))
    assert res.exit_code == 0, res.output
    assert "Without absorbers: resonance peaks at wheel_left" in res.stdout
    assert "Absorbers" not in res.stdout.splitlines()[0]  # no empty absorber table
    assert "attenuation [dB]" not in res.stdout
    rows = [line for line in res.stdout.splitlines() if line.startswith("│")]
    assert [r.split("│")[1].strip() for r in rows] == ["1", "2"]  # the rigid body left out
    lines = res.stderr.strip().splitlines()
    assert lines == [
        f"warning: {bare}: no [[absorbers]]: nothing to design; the torsion modes' resonance "
        "peaks without absorbers are reported instead (add an [[absorbers]] entry per mode to "
        "treat: docs/input-format.md)"
    ]


def test_json_csv_and_files_agree(bare, tmp_path):
    payload = json.loads(invoke("design", str(bare), "-f", "json").stdout)
    assert payload["absorbers"] == [] and payload["modes"] == []
    peaks = payload["peaks_without"]
    assert [(p["index"], p["station"]) for p in peaks] == [(1, "wheel_left"), (2, "wheel_left")]
    assert payload["warnings"][0].startswith("no [[absorbers]]: nothing to design")
    printed = invoke("design", str(bare), "-f", "csv").stdout
    rows = list(csv.DictReader(io.StringIO(printed)))
    assert [float(r["peak [m/N]"]) for r in rows] == [p["peak_without"] for p in peaks]
    assert [float(r["f peak [Hz]"]) for r in rows] == [
        p["peak_frequency_without_hz"] for p in peaks
    ]
    out = tmp_path / "out"
    assert invoke("design", str(bare), "--out", str(out), "-f", "json").exit_code == 0
    assert (out / "peaks_without.csv").read_text(encoding="utf-8") == printed
    assert json.loads((out / "design.json").read_text(encoding="utf-8"))["peaks_without"] == peaks
    assert not (out / "absorbers.csv").exists() and not (out / "modes.csv").exists()
    assert (out / "receptance.png").stat().st_size > 0


def test_the_peaks_are_the_designs_peaks_without(bare):
    """The same wheelset with its absorbers: the same peak without absorbers per mode."""
    designed = json.loads(
        invoke("design", str(CONFIGS / "ltn_inrets_bench.toml"), "-f", "json").stdout
    )
    bare_peaks = json.loads(invoke("design", str(bare), "-f", "json").stdout)["peaks_without"]
    for mode, peak in zip(designed["modes"], bare_peaks, strict=True):
        assert peak["index"] == mode["index"]
        assert peak["peak_without"] == pytest.approx(mode["peak_without"], rel=1e-9)
        assert peak["peak_without_db"] == pytest.approx(
            20.0 * math.log10(mode["peak_without"]), rel=1e-12
        )


def test_several_stations_and_a_node(tmp_path):
    path = tmp_path / "two.toml"
    path.write_text(
        NO_ABSORBERS.replace(
            'response_station = "wheel_left"', 'response_station = ["wheel_left", "gear"]'
        ),
        encoding="utf-8",
    )
    res = invoke("design", str(path))
    assert res.exit_code == 0, res.output
    assert "at each response station" in res.stdout
    # the gear is a node of mode 1: its "peak" there is a band edge, said so
    assert "mode 1 at gear: the peak is a band edge" in " ".join(res.stdout.split())
    peaks = json.loads(invoke("design", str(path), "-f", "json").stdout)["peaks_without"]
    assert [(p["station"], p["peak_without_at_edge"]) for p in peaks] == [
        ("wheel_left", False),
        ("wheel_left", False),
        ("gear", True),
        ("gear", False),
    ]


def test_rigid_body_alone_writes_no_receptance(tmp_path):
    path = tmp_path / "rigid.toml"
    path.write_text(
        "[wheelset]\nrolling_radius = 0.115\n[[wheelset.modes]]\nfrequency = 0.0\n"
        "modal_inertia = 0.0766787\nshape = { wheel_left = 1.0, wheel_right = 1.0 }\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    res = invoke("design", str(path), "--out", str(out))
    assert res.exit_code == 0, res.output
    assert "the model has no torsion mode" in " ".join(res.stdout.split())
    assert sorted(p.name for p in out.iterdir()) == ["design.json", "peaks_without.csv"]


def test_plot_has_no_with_curve(bare):
    from dvatool.config import load_config
    from dvatool.design.plots import plot_receptance
    from dvatool.design.run import run_design

    fig = plot_receptance(run_design(load_config(bare, warn=False)))
    labels = {t.get_text() for legend in fig.legends for t in legend.get_texts()}
    lines = [line.get_label() for ax in fig.axes for line in ax.get_lines()]
    plt.close(fig)
    assert labels == {"without absorber", "peak without"}
    assert not any(label.startswith("with absorber") for label in lines)


def test_criteria_not_evaluated_with_the_reason(bare):
    crit = bare.with_name("crit.toml")
    crit.write_text(NO_ABSORBERS + "\n[criteria]\nmin_attenuation_db = 18.0\n")
    res = invoke("design", str(crit), "-f", "json")
    assert res.exit_code == 0, res.output
    for mode in (1, 2):
        assert (
            f"warning: {crit}: criterion min_attenuation_db[mode {mode}]: not evaluated: the "
            "config has no [[absorbers]]: nothing designed"
        ) in res.stderr
    assert "did not run here" not in res.stderr
    # a limit on a named mode is bad input already (which absorber would it judge?)
    crit.write_text(NO_ABSORBERS + "\n[criteria]\nmin_attenuation_db = { 1 = 18.0 }\n")
    res = invoke("design", str(crit))
    assert res.exit_code == 2 and "no absorber targets mode 1" in res.stderr


def test_batch_and_report_run_it(bare, tmp_path):
    out = tmp_path / "batch"
    res = invoke("batch", str(bare), "--out", str(out), "-j", "1", "-f", "json")
    assert res.exit_code == 0, res.output
    record = json.loads(res.stdout)["configs"][0]
    assert record["status"] == "pass"
    assert (
        record["figures"]["attenuation_db[1]"]
        == "the config has no [[absorbers]]: nothing designed"
    )
    assert (out / "bare" / "peaks_without.csv").is_file()
    report = tmp_path / "report"
    res = invoke("report", str(bare), "--out", str(report))
    assert res.exit_code == 0, res.output
    html = (report / "report.html").read_text(encoding="utf-8")
    assert "Absorbers and attenuation: no [[absorbers]]" in " ".join(html.split())
