"""Schema of the optimisation keys and the design command with optimised absorbers."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import parse_config
from dvatool.io.problems import ConfigError
from dvatool.io.toml import read_toml

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BASE = read_toml(CONFIGS / "ltn_inrets_bench.toml")


def problems(change) -> list[str]:
    data = copy.deepcopy(BASE)
    change(data)
    with pytest.raises(ConfigError) as info:
        parse_config(data, "b.toml")
    return info.value.lines()


def a1(**keys):
    return lambda d: d["absorbers"][0].update(keys)


@pytest.mark.parametrize(
    ("change", "line"),
    [
        (
            a1(method="h-inf"),
            "b.toml: absorbers[0].method: expected one of 'den-hartog', 'given', 'h-infinity', "
            "'h2' or 'loss-factor' (got \"h-inf\")",
        ),
        (
            a1(method="loss-factor"),
            'b.toml: absorbers[0].loss_factor: missing required key for method "loss-factor"',
        ),
        (a1(method="loss-factor", loss_factor=0.0), "absorbers[0].loss_factor: must be > 0"),
        (a1(method="loss-factor", loss_factor=-0.2), "absorbers[0].loss_factor: must be >= 0"),
        (a1(method="loss-factor", loss_factor=True), "expected a number (got true)"),
        (a1(method="h2", loss_factor=0.3), 'not used by method "h2"'),
        (a1(damping_model="voigt"), 'absorbers[0].damping_model: only for method "loss-factor"'),
        (
            a1(method="loss-factor", loss_factor=0.6, damping_model="maxwell"),
            "expected one of 'hysteretic' or 'voigt' (got \"maxwell\")",
        ),
        (
            a1(robust={"frequency_scatter": 0.05}),
            "absorbers[0].robust: needs an optimising method (h-infinity, h2, loss-factor), not "
            '"den-hartog"',
        ),
        (
            a1(method="h-infinity", robust={"frequency_scatter": 0.7}),
            "absorbers[0].robust.frequency_scatter: must be <= 0.5",
        ),
        (
            a1(method="h-infinity", robust={"frequency_scatter": float("nan")}),
            "absorbers[0].robust.frequency_scatter: must be a finite number (got nan)",
        ),
        (a1(method="h-infinity", robust={"scatter": 0.1}), "absorbers[0].robust.scatter: unknown"),
        (a1(method="h-infinity", stiffness=3000.0), 'not used by method "h-infinity"'),
        (a1(method="h2", inertia_ratio=None), None),
        (lambda d: d.update(design={"joint": 1}), "design.joint: expected true or false (got 1)"),
        (
            lambda d: d.update(design={"jiont": True}),
            "design.jiont: unknown key (did you mean 'joint'?)",
        ),
    ],
)
def test_bad_optimisation_keys(change, line):
    if line is None:  # inertia_ratio removed: required for the optimising methods too

        def change_and_drop(d):
            change(d)
            d["absorbers"][0].pop("inertia_ratio")

        lines = problems(change_and_drop)
        assert any('inertia_ratio: missing required key for method "h2"' in x for x in lines)
        return
    lines = problems(change)
    assert any(line in x for x in lines), lines


def test_defaults_documented():
    config = parse_config(copy.deepcopy(BASE), "b.toml")
    assert config.design.joint is True
    spec = config.absorbers[0]
    assert spec.robust is None and spec.damping_model is None and spec.loss_factor is None


def write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "bench.toml"
    path.write_bytes(tomli_w.dumps(data).encode())
    return path


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def test_design_h_infinity_json(tmp_path):
    data = copy.deepcopy(BASE)
    data["absorbers"] = data["absorbers"][:1]
    data["absorbers"][0]["method"] = "h-infinity"
    result = invoke("design", write(tmp_path, data), "--format", "json")
    assert result.exit_code == 0, result.stderr
    a = json.loads(result.stdout)["absorbers"][0]
    assert a["method"] == "h-infinity" and a["converged"] is True
    assert a["attenuation_gain_db"] > 0.3
    for key in ("objective_peak", "objective_db", "attenuation_equal_peak_db", "evaluations"):
        assert key in a


def test_design_loss_factor_tables_and_files(tmp_path):
    data = copy.deepcopy(BASE)
    data["absorbers"] = data["absorbers"][:1]
    data["absorbers"][0].update(
        method="loss-factor", loss_factor=0.6, robust={"frequency_scatter": 0.05}
    )
    out = tmp_path / "out"
    result = invoke("design", write(tmp_path, data), "--out", out)
    assert result.exit_code == 0, result.stderr
    assert "Material-constrained design (loss-factor)" in result.stdout
    assert "Robust design (host frequency scatter)" in result.stdout
    for name in ("optimisation.csv", "loss_factor.csv", "robust.csv", "optimisation.png"):
        assert (out / name).is_file()
    a = json.loads((out / "design.json").read_text())["absorbers"][0]
    assert a["loss_factor_given"] == 0.6 and a["damping_model"] == "hysteretic"
    assert a["loss_factor_needed"] < 0.6
    assert a["attenuation_worst_db"] <= a["attenuation_nominal_db"]


def test_non_convergence_is_a_warning_and_false_in_json(tmp_path, monkeypatch):
    """A search that cannot reach its optimum (here: bounds squeezed to +-0.1 % of the
    equal-peak tuning) says so on stderr and in the JSON, and still exits 0."""
    import dvatool.design.optimise.search as optimise

    monkeypatch.setattr(optimise, "TUNING_RANGE", 1.001)
    data = copy.deepcopy(BASE)
    data["absorbers"] = data["absorbers"][:1]
    data["absorbers"][0]["method"] = "h-infinity"
    result = invoke("design", write(tmp_path, data), "--format", "json")
    assert result.exit_code == 0
    assert "warning:" in result.stderr and "did not converge" in result.stderr
    a = json.loads(result.stdout)["absorbers"][0]
    assert a["converged"] is False
    assert "bound" in a["convergence_message"]


def test_bad_optimisation_input_exits_2_without_traceback(tmp_path):
    data = copy.deepcopy(BASE)
    data["absorbers"][0].update(method="loss-factor")
    result = invoke("design", write(tmp_path, data))
    assert result.exit_code == 2
    assert "absorbers[0].loss_factor: missing required key" in result.stderr
    assert "Traceback" not in result.stderr


def test_installed_command_on_the_elastomer_config():
    """The installed ``dvatool`` on configs/ltn_inrets_bench_elastomer.toml (one real process)."""
    import shutil
    import subprocess
    import sys

    exe = shutil.which("dvatool", path=str(Path(sys.executable).parent))
    assert exe is not None
    cfg = CONFIGS / "ltn_inrets_bench_elastomer.toml"
    proc = subprocess.run(
        [exe, "design", str(cfg), "--format", "json"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    a = json.loads(proc.stdout)["absorbers"][0]
    assert a["method"] == "loss-factor" and a["damping_model"] == "voigt"
    assert a["attenuation_lost_db"] > 3.0


@settings(max_examples=40, deadline=None)
@given(st.floats(allow_nan=True, allow_infinity=True, width=64))
def test_frequency_scatter_accepted_exactly_in_its_range(value):
    """robust.frequency_scatter: accepted iff finite and in (0, 0.5]; otherwise one problem
    naming the key."""
    data = copy.deepcopy(BASE)
    data["absorbers"][0].update(method="h-infinity", robust={"frequency_scatter": value})
    ok = np.isfinite(value) and 0.0 < value <= 0.5
    if ok:
        assert parse_config(data, "b.toml").absorbers[0].robust.frequency_scatter == value
        return
    with pytest.raises(ConfigError) as info:
        parse_config(data, "b.toml")
    lines = info.value.lines()
    assert len(lines) == 1 and "absorbers[0].robust.frequency_scatter" in lines[0]


def test_robust_joint_design_of_two_absorbers_on_one_mode_is_warned(tmp_path):
    """Such a search can end on a ridge that follows round-off (docs/optimisation.md): the
    user is told to compare with a second run; one robust absorber per mode is not warned."""
    data = copy.deepcopy(BASE)
    for spec in data["absorbers"]:
        spec.update(method="h-infinity", robust={"frequency_scatter": 0.05})
    single = tmp_path / "one_per_mode.toml"
    single.write_text(tomli_w.dumps(data))
    data["absorbers"][1].update(mode=1, station="wheel_right", inertia_ratio=0.02)
    double = tmp_path / "two_on_mode_1.toml"
    double.write_text(tomli_w.dumps(data))
    runner = CliRunner()
    quiet = runner.invoke(app, ["design", str(single), "-f", "json"])
    warned = runner.invoke(app, ["design", str(double), "-f", "json"])
    assert quiet.exit_code == 0 and "ridge" not in quiet.stderr
    assert warned.exit_code == 0
    assert "A1, A2: a robust joint design of several absorbers on mode 1" in warned.stderr
