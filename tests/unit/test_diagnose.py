"""dvatool diagnose: attribution on the shipped metro curve, the CLI contract and bad input.

configs/metro_curve.toml: the seed's rutting wavelength (the growth peak of dvatool
corrugation, 0.168 m at 10 m/s: the first torsion mode) is attributed to torsion mode 1 with
the absorber's effect; a wavelength on the second bending mode is attributed to it and no
torsional absorber is said to address it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import load_config
from dvatool.corrugation.run import run_corrugation
from dvatool.diagnose.run import pinned_pinned_frequency_hz, run_diagnose
from dvatool.model.bending import bending_modes, shaft_line_of

CONFIG = "configs/metro_curve.toml"
runner = CliRunner()


@pytest.fixture(scope="module")
def metro():
    return load_config(CONFIG)


def test_seed_rutting_wavelength_is_torsion_mode_1_with_the_absorber(metro):
    peak = run_corrugation(metro, CONFIG, frequency_hz=np.linspace(40, 90, 501)).without
    v = metro.operation.speed
    wavelength = v / peak.peak_frequency_hz
    d = run_diagnose(metro, CONFIG, [wavelength], [v]).diagnoses[0]
    top = d.candidates[0]
    assert (top.kind, top.mode) == ("torsion", 1)
    assert top.in_band and top.in_growth_model
    assert top.absorber_growth_ratio < 0.5  # the DVA more than halves mode 1's growth (Fig. 10)
    assert top.receptance_change_db > 15.0
    assert "addresses this corrugation" in d.verdict and "torsion mode 1" in d.verdict


def test_wavelength_on_a_bending_mode_is_attributed_to_it(metro):
    stations, shafts = shaft_line_of(metro.wheelset)
    bm = bending_modes(stations, shafts, count=4)
    k = int(np.flatnonzero((bm.numbers == 2) & (np.asarray(bm.planes) == "vertical"))[0])
    f2 = bm.frequencies_hz[k]
    v = metro.operation.speed
    d = run_diagnose(metro, CONFIG, [v / f2], [v]).diagnoses[0]
    top = d.candidates[0]
    assert top.kind == f"bending-{bm.symmetry[k]}" == "bending-antisymmetric"
    assert top.mode == 2
    assert "does not address" in d.verdict


def test_pinned_pinned_closed_form():
    """Euler-Bernoulli rail: omega = (pi / d)^2 sqrt(EI / m); Timoshenko lower."""
    from dvatool.corrugation.track import rail_section

    eb = rail_section("UIC60", timoshenko=False)
    ti = rail_section("UIC60", timoshenko=True)
    f_eb = pinned_pinned_frequency_hz(eb, 0.6)
    assert f_eb == pytest.approx(
        (np.pi / 0.6) ** 2 * np.sqrt(eb.bending_stiffness / eb.mass) / (2 * np.pi)
    )
    assert 700.0 < pinned_pinned_frequency_hz(ti, 0.6) < f_eb


def run(*args):
    return runner.invoke(app, ["diagnose", *args])


def test_json_contract():
    res = run(CONFIG, "--wavelength", "0.168,0.0665", "--format", "json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert [w["wavelength_m"] for w in data["wavelengths"]] == [0.168, 0.0665]
    w = data["wavelengths"][0]
    assert w["speed"] == 10.0 and w["frequency_hz"] == pytest.approx(10.0 / 0.168)
    first = w["candidates"][0]
    assert {"kind", "mode", "frequency_hz", "growth_peak", "receptance_change_db"} <= set(first)
    assert (first["kind"], first["mode"]) == ("torsion", 1)
    kinds = {c["kind"] for w in data["wavelengths"] for c in w["candidates"]}
    assert {"torsion", "p2", "bending-antisymmetric"} <= kinds


def test_wheelset_alone_ranks_by_nearness():
    res = run("configs/metro_wheelset.toml", "-l", "0.17", "-v", "10")
    assert res.exit_code == 0, res.output
    assert "torsion" in res.stdout and "ranked by nearness" in res.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-l", "abc"], "--wavelength"),
        (["-l", "-0.1"], "--wavelength"),
        (["-l", "0.1,0.2,0.3", "-v", "5,6"], "--speed"),
        (["-l", "0.1", "-v", "0"], "--speed"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, message):
    res = run(CONFIG, *args)
    assert res.exit_code == 2
    assert message in res.stderr and "Traceback" not in res.output


def test_no_speed_without_operation():
    res = run("configs/metro_wheelset.toml", "-l", "0.1")
    assert res.exit_code == 2 and "--speed" in res.stderr


# --------------------------------------------------------------------------------------------
# --roughness: a measured roughness (docs/diagnose.md "From a measured roughness")
# --------------------------------------------------------------------------------------------

RECORD = "examples/roughness/metro_low_rail.csv"
BANDS = "examples/roughness/metro_low_rail_bands.csv"


def _diagnose(*args):
    return runner.invoke(app, ["diagnose", CONFIG, *args])


def test_roughness_record_peaks_are_found_and_attributed():
    r = _diagnose("--roughness", RECORD, "--speed", "10", "--format", "json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    peaks = d["roughness"]["peaks"]
    # the synthetic record: 0.1676 m (20 um), 0.0665 m (5 um), the first's harmonic (4 um)
    for p, lam, amp in zip(peaks, (0.1676, 0.0665, 0.0838), (20e-6, 5e-6, 4e-6), strict=True):
        assert p["wavelength_m"] == pytest.approx(lam, rel=p["wavelength_resolution"] + 0.005)
        assert p["amplitude_m"] == pytest.approx(amp, rel=0.05)
    assert peaks[2]["harmonic"] == 2 and peaks[0]["harmonic"] is None
    found = [w for w in d["wavelengths"] if w["source"] == "roughness"]
    assert [(w["candidates"][0]["kind"], w["candidates"][0]["mode"]) for w in found[:2]] == [
        ("torsion", 1),
        ("bending-antisymmetric", 2),
    ]
    assert "a torsional absorber addresses this corrugation" in found[0]["verdict"]
    assert found[2]["verdict"].startswith("Harmonic 2 of the 0.1677 m corrugation")


def test_roughness_with_given_wavelengths_and_out_files(tmp_path):
    r = _diagnose(
        "--roughness", RECORD, "--wavelength", "0.1", "--speed", "10", "--out", str(tmp_path)
    )
    assert r.exit_code == 0, r.output
    names = {p.name for p in tmp_path.iterdir()}
    assert {
        "diagnose.json",
        "roughness_peaks.csv",
        "roughness_bands.csv",
        "roughness_psd.csv",
        "roughness.png",
    } <= names
    d = json.loads((tmp_path / "diagnose.json").read_text())
    assert [w["source"] for w in d["wavelengths"]] == [
        "given",
        "roughness",
        "roughness",
        "roughness",
    ]


def test_roughness_band_spectrum_warns_of_its_resolution():
    r = _diagnose("--roughness", BANDS, "--speed", "10", "--format", "json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["roughness"]["form"] == "spectrum"
    first = d["wavelengths"][0]
    # 62.6 Hz +-12 %: torsion 1's growth peak (59.7 Hz, +4.8 %) and bending 1's backward whirl
    # at 10 m/s (65.5 Hz, -4.5 %) are both within the band's resolution: said, not hidden
    near = {(c["kind"], c["mode"]) for c in first["candidates"] if abs(c["offset"]) < 0.12}
    assert {("torsion", 1), ("bending-symmetric", 1)} <= near
    assert first["verdict"].startswith("Attribution uncertain: within this peak's ±12.2 % ")
    assert "torsion mode 1 (+4.8 %)" in first["verdict"]
    assert "band spectrum fixes a wavelength to ±12 %" in r.stderr


def _write(tmp_path, text, name="r.csv"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def _record(x, r):
    return "distance_m,roughness_m\n" + "".join(
        f"{a:.6f},{b:.6e}\n" for a, b in zip(x, r, strict=True)
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("distance,roughness\n0,1\n", "expected the columns distance_m, roughness_m or"),
        ("distance_m,roughness_m\n" + "0,1e-6\n" * 3, "3 points: a record needs at least 256"),
        (
            _record(np.arange(300) * 1e-3, np.zeros(300)).replace("0.005000,", "0.005000x,"),
            "line 7: not a number: '0.005000x'",
        ),
        (
            _record(np.r_[np.arange(150), np.arange(151, 301)] * 1e-3, np.zeros(300)),
            "distance_m: not uniformly sampled",
        ),
        (
            _record(np.arange(300) * 1e-3, np.zeros(300)).replace(
                "0.010000,0.000000e+00", "0.010000,nan"
            ),
            "roughness_m is not finite",
        ),
        ("distance_m;roughness_m\n0,0;1\n", "';'-delimited"),
    ],
)
def test_a_bad_roughness_file_is_one_line_naming_it(tmp_path, text, expected):
    path = _write(tmp_path, text)
    r = _diagnose("--roughness", path, "--speed", "10")
    assert r.exit_code == 2
    assert expected in r.stderr and path in r.stderr
    assert "Traceback" not in r.output


def test_roughness_usage_errors():
    r = _diagnose("--speed", "10")
    assert r.exit_code == 2 and "give --wavelength" in r.stderr
    r = _diagnose("--roughness", "nope.csv", "--speed", "10")
    assert r.exit_code == 2 and "nope.csv: no such file" in r.stderr
    r = _diagnose("--roughness", RECORD, "--speed", "10,12")
    assert r.exit_code == 2 and "at one speed" in r.stderr


def test_roughness_in_microns_is_a_warning_and_strict_an_error(tmp_path):
    x = np.arange(2000) * 1e-3
    path = _write(tmp_path, _record(x, 20.0 * np.sin(2 * np.pi * x / 0.1)))
    r = _diagnose("--roughness", path, "--speed", "10")
    assert r.exit_code == 0 and "is it in um (x 1e-6)?" in r.stderr
    r = _diagnose("--roughness", path, "--speed", "10", "--strict")
    assert r.exit_code == 2 and "is it in um (x 1e-6)? (--strict)" in r.stderr


def test_flat_roughness_has_nothing_to_attribute(tmp_path):
    rng = np.random.default_rng(7)
    x = np.arange(20000) * 1e-3
    path = _write(tmp_path, _record(x, 1e-6 * rng.standard_normal(x.size)))
    r = _diagnose("--roughness", path, "--speed", "10", "--format", "json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["wavelengths"] == []
    assert "no corrugation to attribute" in r.stderr


def test_a_header_alone_is_one_line_and_nothing_else(tmp_path):
    for header, need in (("distance_m,roughness_m", "256"), ("wavelength_m,level_db", "7")):
        path = _write(tmp_path, header + "\n")
        r = _diagnose("--roughness", path, "--speed", "10")
        assert r.exit_code == 2
        assert r.stderr.strip().splitlines() == [f"error: {path}: 0 points: a " + (
            "record" if need == "256" else "spectrum") + f" needs at least {need}"]  # fmt: skip


def test_a_record_in_mm_still_writes_its_figure(tmp_path):
    """distance_m in mm (2 m spacing): a warning, and --out writes every file (the figure had no
    EN 15610 band to draw and raised IndexError)."""
    x = np.arange(3000) * 2.0
    path = _write(tmp_path, _record(x, 10e-6 * np.sin(2 * np.pi * x / 167.6)))
    out = tmp_path / "out"
    r = _diagnose("--roughness", path, "--speed", "10", "--out", str(out))
    assert r.exit_code == 0, r.output
    assert "is distance_m in mm (x 1e-3)?" in r.stderr
    assert (out / "roughness.png").stat().st_size > 10_000


def test_roll_slip_is_said_not_ranked_through():
    """0.32 m at 20 m/s (62.5 Hz) on the metro curve: without absorbers the creep loop is
    unstable at every frequency (roll-slip, Re G undefined); the verdict said "a torsional
    absorber does not address this corrugation" from a bending mode winning by nearness."""
    r = _diagnose("--wavelength", "0.32", "--speed", "20", "--format", "json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    w = d["wavelengths"][0]
    assert w["growth"] is None and w["growth_with"] > 0
    assert w["verdict"].startswith(
        "Roll-slip at every frequency from 50.7 to 173.8 Hz without absorbers"
    )
    assert "torsion mode 1 (58.62 Hz, +6.6 %) is the nearest" in w["verdict"]
    assert w["verdict"].endswith("a torsional absorber addresses this corrugation.")
    assert any(
        "roll-slip without absorbers at every frequency from 50.7" in x for x in d["warnings"]
    )


def test_candidates_sharing_a_growth_peak_are_said_uncertain():
    """A flexible tram wheelset written by a new-user trial: at 239.4 Hz torsion 2 and bending 2
    find the same growth peak (their bands overlap), at 93.3 Hz torsion 1, bending 1 and P2;
    the verdict named the first in list order as if the growth had told them apart."""
    config = str(Path(__file__).resolve().parents[1] / "data" / "trial_tram_track.toml")
    r = CliRunner().invoke(
        app, ["diagnose", config, "--wavelength", "0.03341,0.08574", "--format", "json"]
    )
    assert r.exit_code == 0, r.output
    first, second = (w["verdict"] for w in json.loads(r.stdout)["wavelengths"])
    assert first.startswith(
        "Attribution uncertain: torsion mode 2 and the antisymmetric bending mode 2 share the "
        "growth peak at 239.4 Hz"
    )
    assert second.startswith(
        "Attribution uncertain: torsion mode 1 and the symmetric bending mode 1 and the P2 "
        "resonance share the growth peak at 93.3 Hz"
    )


def test_a_wavelength_in_mm_is_warned():
    r = _diagnose("--wavelength", "167.6", "--speed", "10")
    assert r.exit_code == 0, r.output
    assert "--wavelength 167.6 m: rail corrugation is shorter than 3 m" in r.stderr
    assert "is it in mm (x 1e-3)?" in r.stderr
