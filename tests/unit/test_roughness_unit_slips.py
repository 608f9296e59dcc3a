"""A roughness file in mm or um instead of m: ``dvatool scale`` and ``dvatool diagnose
--roughness`` warn on stderr, naming the file, the column, the typical value and what was
expected (SI metres, 1e-7 to 1e-3 m), and the likelier unit; a record in metres gets no
warning. ``diagnose --strict`` makes a roughness too large for metres an error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.diagnose.roughness import detrended_rms, roughness_unit_slip

ROOT = Path(__file__).resolve().parents[2]
CONFIG = str(ROOT / "configs" / "metro_curve.toml")
EXAMPLES = ROOT / "examples" / "roughness"
EXPECTED = "rail roughness is 1e-7 to 1e-3 m (SI metres: microns to a fraction of a millimetre)"


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def record(tmp_path: Path, amplitude: float, *, spacing: float = 0.002, name="r.csv") -> Path:
    """6 m of a 0.1 m corrugation of ``amplitude`` over broadband roughness a tenth of it."""
    x = np.arange(3000) * spacing
    rng = np.random.default_rng(3)
    r = amplitude * (np.sin(2 * np.pi * x / (50 * spacing)) + 0.1 * rng.standard_normal(x.size))
    path = tmp_path / name
    path.write_text(
        "distance_m,roughness_m\n"
        + "".join(f"{a:.6f},{b:.6e}\n" for a, b in zip(x, r, strict=True))
    )
    return path


@pytest.mark.parametrize(
    ("amplitude", "guess"),
    [
        (0.05, "is it in mm (x 1e-3)?"),  # 50 um written in mm
        (50.0, "is it in um (x 1e-6)?"),  # 50 um written in um
        (0.5, "is it in um (x 1e-6) or mm (x 1e-3)?"),  # either; 0.35 um nearer the middle
    ],
)
def test_scale_warns_of_a_roughness_in_mm_or_um(tmp_path, amplitude, guess):
    path = record(tmp_path, amplitude)
    res = invoke("scale", str(path), "-e", "0.25")
    assert res.exit_code == 0, res.output
    assert res.stdout.startswith("# scaled by dvatool scale")  # the file still scales
    rms = detrended_rms(*np.loadtxt(path, delimiter=",", skiprows=1).T)
    assert rms == pytest.approx(amplitude * np.sqrt(0.5 + 0.01), rel=0.05)
    assert res.stderr.strip().splitlines() == [
        f"warning: {path}: roughness_m: RMS (straight line removed) {rms:.3g} m; {EXPECTED}: "
        + guess
    ]


def test_scale_says_nothing_of_a_record_in_metres(tmp_path):
    for path in (record(tmp_path, 20e-6), EXAMPLES / "metro_low_rail.csv"):
        res = invoke("scale", str(path), "-e", "0.25")
        assert res.exit_code == 0 and res.stderr == "", res.stderr
    # an offset and a slope of the reference are not roughness
    x = np.arange(3000) * 0.002
    tilted = tmp_path / "tilted.csv"
    tilted.write_text(
        "distance_m,roughness_m\n"
        + "".join(f"{a:.6f},{0.2 + 0.01 * a + 20e-6 * np.sin(40 * a):.9e}\n" for a in x)
    )
    assert invoke("scale", str(tilted), "-e", "4").stderr == ""


def test_scale_warns_of_distance_in_mm_and_of_a_spectrum_in_mm(tmp_path):
    path = record(tmp_path, 20e-6, spacing=2.0)
    res = invoke("scale", str(path), "-e", "0.25")
    assert res.exit_code == 0
    assert res.stderr.strip().splitlines() == [
        f"warning: {path}: distance_m: sample spacing 2 m; a roughness record is sampled every "
        "few mm: is distance_m in mm (x 1e-3)?"
    ]
    bands = (EXAMPLES / "metro_low_rail_bands.csv").read_text().splitlines()
    head = [i for i, line in enumerate(bands) if line.startswith("wavelength_m")][0]
    rows = [f"{1000 * float(w)},{v}" for w, v in (line.split(",") for line in bands[head + 1 :])]
    spectrum = tmp_path / "bands_mm.csv"
    spectrum.write_text("\n".join([bands[head], *rows]) + "\n")
    res = invoke("scale", str(spectrum), "-e", "0.25")
    assert res.exit_code == 0
    assert f"warning: {spectrum}: wavelength_m: up to 794.3 m" in res.stderr
    assert "is it in mm (x 1e-3)?" in res.stderr


def test_scale_of_a_receptance_has_no_roughness_check(tmp_path):
    path = tmp_path / "receptance.csv"
    path.write_text("frequency_hz,magnitude_without_m_per_n\n100.0,5.0\n200.0,7.0\n")
    res = invoke("scale", str(path), "-e", "0.25")
    assert res.exit_code == 0 and res.stderr == ""


def test_diagnose_warns_alike_and_strict_refuses(tmp_path):
    path = record(tmp_path, 0.05)
    res = invoke("diagnose", CONFIG, "--roughness", str(path), "--speed", "10")
    assert res.exit_code == 0, res.output
    line = next(w for w in res.stderr.splitlines() if "roughness_m" in w)
    assert line.startswith(f"warning: {CONFIG}: --roughness {path}: roughness_m: RMS at the ")
    assert line.endswith(f"; {EXPECTED}: is it in mm (x 1e-3)?")
    res = invoke("diagnose", CONFIG, "--roughness", str(path), "--speed", "10", "--strict")
    assert res.exit_code == 2 and "is it in mm (x 1e-3)? (--strict)" in res.stderr


def test_too_smooth_is_said_without_a_guess_and_is_no_slip():
    line = roughness_unit_slip("f.csv", 1e-11, "RMS")
    assert line == f"f.csv: roughness_m: RMS 1e-11 m; {EXPECTED}"
    assert roughness_unit_slip("f.csv", 3e-6, "RMS") is None
    assert roughness_unit_slip("f.csv", 0.0, "RMS") == f"f.csv: roughness_m: RMS 0 m; {EXPECTED}"
