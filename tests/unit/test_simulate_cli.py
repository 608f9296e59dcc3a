"""`dvatool simulate` from the command line, its config checks and small numerical helpers."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.simulate.integrate import creep_table
from dvatool.simulate.model import SineSweep
from dvatool.simulate.run import loop_area

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"


def _short(tmp_path: Path, extra: str = "", *, duration: float = 0.3) -> Path:
    text = RIG.read_text(encoding="utf-8")
    text = re.sub(r"duration = 20\.0 .*", f"duration = {duration}", text)
    text = re.sub(r"start_frequency_hz = 170\.0.*", "start_frequency_hz = 225.0", text)
    text = re.sub(r"stop_frequency_hz = 250\.0.*", "stop_frequency_hz = 245.0", text)
    path = tmp_path / "rig.toml"
    path.write_text(text + extra, encoding="utf-8")
    return path


def test_json_has_the_issue_keys(tmp_path):
    result = CliRunner().invoke(app, ["simulate", str(_short(tmp_path)), "--format", "json"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    for key in (
        "peak_without",
        "peak_with",
        "peak_ratio",
        "limit_cycle_area_ratio",
        "creepage_peak_frequency_hz",
    ):
        assert key in payload
    assert payload["peak_ratio"] == pytest.approx(payload["peak_without"] / payload["peak_with"])
    assert 225.0 <= payload["creepage_peak_frequency_hz"] <= 245.0
    assert payload["linear_peak_ratio"] > 0.0


def test_out_writes_histories_and_figures(tmp_path):
    out = tmp_path / "out"
    args = ["simulate", str(_short(tmp_path)), "--out", str(out), "--history", "csv"]
    result = CliRunner().invoke(app, args + ["--absorbers", "off"])
    assert result.exit_code == 0, result.output
    names = {p.name for p in out.iterdir()}
    assert {"simulate.json", "history_without.csv", "velocity_spectrum.png"} <= names
    assert "history_with.csv" not in names
    header = (out / "history_without.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["time_s", "shaker_force_n"]
    assert "creepage_wheel_right" in header


def test_npz_history(tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["simulate", str(_short(tmp_path)), "--out", str(out)])
    assert result.exit_code == 0, result.output
    data = np.load(out / "history_with.npz")
    assert data["time_s"][-1] == pytest.approx(0.3)
    assert data["creepage_wheel_right"].shape == data["time_s"].shape


@pytest.mark.parametrize(
    ("extra_rig", "needle"),
    [
        ('shaker_station = "gear"', "rig.shaker_station"),
        ("lateral_offset = 0.001", "give only one of lateral_offset"),
        ("wheel_loads = [3125.0, 250.0]", "rig.excitation.amplitude"),  # 250 - 214.7 N
        ("wheel_loads = [3125.0, 200.0]", "lifts a wheel"),  # the load transfer
    ],
)
def test_bad_rig_input_exits_2(tmp_path, extra_rig, needle):
    text = RIG.read_text(encoding="utf-8")
    text = re.sub(r'shaker_station = "wheel_right".*', "", text) if "shaker" in extra_rig else text
    text = text.replace("[rig]\n", f"[rig]\n{extra_rig}\n", 1)
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["simulate", str(path), "--out", str(out)])
    assert result.exit_code == 2
    assert needle in result.output
    assert "Traceback" not in result.output
    assert not out.exists()


@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        ("half_gauge = 0.1875", "", "rig.half_gauge: missing"),
        ("combined = true", "", "rig.lateral_creep_coefficient: only used with"),
        ("lateral_force = 700.0", "lateral_force = 2500.0", "exceeds the lateral adhesion"),
    ],
)
def test_bad_transfer_and_combined_input_exits_2(tmp_path, old, new, needle):
    text = RIG.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    result = CliRunner().invoke(app, ["simulate", str(path), "--format", "json"])
    assert result.exit_code == 2, result.output
    assert needle in result.output
    assert "Traceback" not in result.output


def test_missing_rig_table(tmp_path):
    path = tmp_path / "bench.toml"
    path.write_text((RIG.parents[0] / "ltn_inrets_bench.toml").read_text(), encoding="utf-8")
    result = CliRunner().invoke(app, ["simulate", str(path)])
    assert result.exit_code == 2
    assert "rig: missing" in result.output


def test_series_excitation_from_csv(tmp_path):
    t = np.linspace(0.0, 0.2, 2001)
    rows = "\n".join(f"{a},{40.0 * np.sin(2 * np.pi * 234.49 * a)}" for a in t)
    (tmp_path / "load.csv").write_text("time_s,force_n\n" + rows + "\n")
    text = RIG.read_text(encoding="utf-8")
    text = text.replace('kind = "sweep"', 'kind = "series"\nfile = "load.csv"')
    path = tmp_path / "series.toml"
    path.write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, ["simulate", str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["peak_ratio"] > 0.0


def test_sweep_frequency_and_phase_agree():
    """The sweep's period between upward zero crossings is 1 / f(t) (linear and log)."""
    for spacing in ("linear", "log"):
        s = SineSweep(1.0, 170.0, 250.0, 20.0, spacing)
        t = np.linspace(0.0, 20.0, 4_000_001)
        x = s.force(t)
        up = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))
        tc = t[up] - x[up] * (t[1] - t[0]) / (x[up + 1] - x[up])
        mid = 0.5 * (tc[1:] + tc[:-1])
        np.testing.assert_allclose(1.0 / np.diff(tc), s.frequency_hz(mid), rtol=1e-4)
        assert s.frequency_hz(np.array([0.0, 20.0])) == pytest.approx([170.0, 250.0])
        f7 = float(s.frequency_hz(np.array([7.0]))[0])
        assert s.time_at_frequency(f7) == pytest.approx(7.0)


def test_loop_area_of_an_ellipse():
    th = np.linspace(0.0, 2 * np.pi, 2001)[:-1]
    assert loop_area(3.0 * np.cos(th), 0.5 * np.sin(th)) == pytest.approx(np.pi * 1.5, rel=1e-5)


def test_creep_table_reproduces_the_law():
    from dvatool.simulate.model import creep_function
    from dvatool.wheelrail.creep import CreepLaw

    law = creep_function(
        CreepLaw("polach", creep_coefficient=4.6e5, reference_load=3125.0, friction=0.3)
    )
    table = creep_table(law, (-0.06, 0.06), (3000.0, 3200.0))
    nu = np.linspace(-0.03, 0.03, 301)
    load = np.full_like(nu, 3111.0)
    exact = law(nu, load)[0]
    # cubic Hermite in nu, linear in load (9 nodes over 200 N): < 1e-5 of mu N
    np.testing.assert_allclose(table.evaluate(nu, load), exact, rtol=0, atol=1e-5 * 940.0)


@pytest.mark.parametrize("kernel", ["numba", "python"])
def test_every_kernel_gives_the_command_the_same_figures(tmp_path, monkeypatch, kernel):
    """With the C loop not built (or numba missing too), `dvatool simulate` runs the fallback
    loop, says so when it is the slow one, and prints the same figures (round-off)."""
    import dvatool.simulate.kernel as K

    if kernel == "numba" and not K.HAVE_NUMBA:
        pytest.skip("numba is not installed")
    config = str(_short(tmp_path, duration=0.1))
    reference = CliRunner().invoke(app, ["simulate", config, "--format", "json"])
    assert reference.exit_code == 0, reference.output
    monkeypatch.setattr(K, "KERNEL", kernel)
    result = CliRunner().invoke(app, ["simulate", config, "--format", "json"])
    assert result.exit_code == 0, result.output
    slow = "the C kernel is not built and numba is not importable"
    assert (slow in result.stderr) == (kernel == "python")
    a, b = json.loads(reference.stdout), json.loads(result.stdout)
    for key in ("peak_without", "peak_with", "limit_cycle_area_without", "limit_cycle_area_with"):
        assert b[key] == pytest.approx(a[key], rel=1e-9), key


@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        ("wheelset_mass = 19.0", "wheelset_mass = -19.0", "rig.suspension.wheelset_mass"),
        ("yaw_inertia = 0.7", "yaw_inertia_kg = 0.7", "rig.suspension.yaw_inertia_kg"),
        ("combined = true", "", "the lateral DOF needs [creep] combined = true"),
        ("relaxation_length = 0.0", "relaxation_length = 0.001", "must be 0 with [rig.suspension]"),
        (
            "roller_crown_radius = 0.075",
            "roller_crown_radius = 0.075\ncontact_angle = 17.0",
            "rig.spin.contact_angle: must be < 1 rad",
        ),
        ("roller_radius = 0.3 ", "poisson_ratio = 0.7\nroller_radius = 0.3 ", "poisson_ratio"),
        (
            "shape = { wheel_left = 0.15756,",
            "shape = { wheel_lft = 0.15756,",
            "rig.bending.modes[0].shape.wheel_lft: not a contact station (did you mean "
            "'wheel_left'?)",
        ),
        ("roll_inertia = 0.632508", "", "rig.bending.roll_inertia: missing"),
        ("frequency = 548.803", "frequency = -548.803", "rig.bending.modes[1].frequency"),
        ('plane = "lateral"', 'plane = "horizontal"', "rig.bending.modes[2].plane"),
    ],
)
def test_bad_multibody_input_exits_2(tmp_path, old, new, needle):
    text = RIG.read_text(encoding="utf-8")
    assert old in text
    text = text.replace(old, new)
    if old == "combined = true":  # the lateral creep coefficient then is refused too
        text = text.replace("lateral_creep_coefficient", "# lateral_creep_coefficient")
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, ["simulate", str(path), "--format", "json"])
    assert result.exit_code == 2, result.output
    assert needle in result.output
    assert "Traceback" not in result.output
