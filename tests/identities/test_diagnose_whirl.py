"""``dvatool diagnose`` at speed judges a bending mode at its whirl: the same whirl as
``dvatool modes --bending --speed`` (one model, two commands), the at-rest mode at vanishing
speed, and a wavelength put exactly on a whirl found there with zero offset."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

CONFIG = str(Path(__file__).resolve().parents[2] / "configs" / "metro_curve.toml")


def run(*args: str) -> dict:
    r = CliRunner().invoke(app, [*args, "-f", "json"])
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)


def bending(diagnosis: dict) -> dict[int, dict]:
    return {c["mode"]: c for c in diagnosis["candidates"] if c["kind"].startswith("bending")}


def test_the_whirl_is_that_of_modes_at_the_same_speed():
    modes = run("modes", CONFIG, "--bending", "--speed", "10")["whirl"]["modes"]
    d = run("diagnose", CONFIG, "--wavelength", "0.0665", "--speed", "10")["wavelengths"][0]
    found = bending(d)
    assert found, "no bending candidate near 150 Hz"
    for n, c in found.items():
        m = modes[n - 1]
        assert m["index"] == n
        assert c["frequency_hz"] == pytest.approx(m["rest_hz"], rel=1e-9)
        assert c["whirl_backward_hz"] == pytest.approx(m["backward_hz"][0], rel=1e-12)
        assert c["whirl_forward_hz"] == pytest.approx(m["forward_hz"][0], rel=1e-12)


def test_vanishing_speed_gives_the_modes_at_rest():
    v = 1e-5  # m/s: a spin of 22 urad/s (the split grows linearly, 0.14 Hz per rad/s)
    d = run("diagnose", CONFIG, "--wavelength", str(v / 150.0), "--speed", str(v))
    c = bending(d["wavelengths"][0])[2]
    assert c["whirl_backward_hz"] == pytest.approx(c["frequency_hz"], rel=1e-6)
    assert c["whirl_forward_hz"] == pytest.approx(c["frequency_hz"], rel=1e-6)
    assert c["offset"] == pytest.approx(150.0 / c["frequency_hz"] - 1.0, abs=1e-6)


@pytest.mark.parametrize("which", ["backward", "forward"])
def test_a_wavelength_on_a_whirl_is_that_whirl_with_no_offset(which):
    speed = 10.0
    first = bending(
        run("diagnose", CONFIG, "--wavelength", "0.0665", "--speed", "10")["wavelengths"][0]
    )
    f = first[2][f"whirl_{which}_hz"]
    d = run("diagnose", CONFIG, "--wavelength", repr(speed / f), "--speed", "10")["wavelengths"][0]
    top = d["candidates"][0]
    assert (top["kind"], top["mode"], top["whirl"]) == ("bending-antisymmetric", 2, which)
    assert top["offset"] == pytest.approx(0.0, abs=1e-12)
    assert top["reference_frequency_hz"] == pytest.approx(f, rel=1e-12)
    assert f"its {which} whirl at this speed" in d["verdict"]
