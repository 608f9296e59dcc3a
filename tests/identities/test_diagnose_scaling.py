"""``dvatool diagnose`` is the same diagnosis at full scale and on its scaled rig (physics.md §5).

Scaling a config and its measured roughness by the length factor e (``dvatool scale``) and
diagnosing at the same speed must give the same peaks and verdicts: wavelengths and
amplitudes x e, levels re 1 um + 20 log10 e, excess over the background unchanged, each
candidate mechanism's frequency x 1/e, and its growth figures the same (every peak refined
between its grid's points: 1e-6), the same kinds in the same order. Before the P2 search
followed the scale, a quarter-scale rig had no P2 candidate at all (it was searched between 20
and 250 Hz; the rig's is at 270 Hz); before the peaks were refined, the growth figures differed
by up to 0.8 % between the scales.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.scaling.scale import scaled_text

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "metro_curve.toml"
RECORD = ROOT / "examples" / "roughness" / "metro_low_rail.csv"
E = 0.25


def diagnose(config: Path, roughness: Path) -> dict:
    r = CliRunner().invoke(
        app, ["diagnose", str(config), "--roughness", str(roughness), "--speed", "10", "-f", "json"]
    )
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)


# the metro curve (rigid wheelset in the growth model) and the Stockholm-like wheelset (two
# contacts, its flexible wheelset in the growth model), which the refinement was not built on
CONFIGS = [CONFIG, ROOT / "configs" / "stockholm_metro_curve.toml"]


@pytest.fixture(scope="module", params=CONFIGS, ids=lambda p: p.stem)
def pair(request, tmp_path_factory):
    config = request.param
    tmp = tmp_path_factory.mktemp("scaled")
    rig, record = tmp / "rig.toml", tmp / "record.csv"
    rig.write_text(scaled_text(config, E)[0])
    record.write_text(scaled_text(RECORD, E)[0])
    return diagnose(config, RECORD), diagnose(rig, record)


def test_peaks_scale_as_lengths(pair):
    full, rig = (d["roughness"] for d in pair)
    assert len(full["peaks"]) == len(rig["peaks"]) == 3
    for a, b in zip(full["peaks"], rig["peaks"], strict=True):
        assert b["wavelength_m"] == pytest.approx(E * a["wavelength_m"], rel=1e-12)
        assert b["amplitude_m"] == pytest.approx(E * a["amplitude_m"], rel=1e-12)
        assert b["level_db"] == pytest.approx(a["level_db"] + 20 * math.log10(E), abs=1e-9)
        assert b["excess_db"] == pytest.approx(a["excess_db"], abs=1e-9)
        assert b["harmonic"] == a["harmonic"]


def test_the_same_mechanisms_at_frequencies_over_e(pair):
    full, rig = pair
    for a, b in zip(full["wavelengths"], rig["wavelengths"], strict=True):
        kinds = [(c["kind"], c["mode"]) for c in a["candidates"]]
        assert [(c["kind"], c["mode"]) for c in b["candidates"]] == kinds
        assert ("p2", None) in kinds
        for ca, cb in zip(a["candidates"], b["candidates"], strict=True):
            assert cb["frequency_hz"] == pytest.approx(ca["frequency_hz"] / E, rel=1e-6)
            ref = cb["reference_frequency_hz"]
            assert ref == pytest.approx(ca["reference_frequency_hz"] / E, rel=1e-6)
            for key in ("growth_peak", "growth_band_max", "growth_peak_with"):
                if ca[key] is None:
                    assert cb[key] is None
                else:
                    assert cb[key] == pytest.approx(ca[key], rel=1e-5), key


def _searched(warnings: list[str]) -> list[str]:
    return [w for w in warnings if "are not searched" in w]


def test_a_long_enough_record_is_long_enough_at_both_scales(pair):
    """The shipped 24 m record searches up to 1 m, its 6 m rig image up to 0.25 m: both beyond
    the slowest mechanism's band at 10 m/s (0.19 m, 0.047 m). The search used to need 0.5 m at
    every scale: the rig's record got a warning the full-scale one did not."""
    full, rig = pair
    assert rig["roughness"]["wavelength_range_m"][1] == pytest.approx(
        E * full["roughness"]["wavelength_range_m"][1], rel=1e-12
    )
    assert _searched(full["warnings"]) == _searched(rig["warnings"]) == []


def test_a_short_record_is_short_at_both_scales_by_the_same_rule(tmp_path):
    """3 m at full scale (searched to 0.125 m) and its 0.75 m rig image: the same warning, every
    length x e, the mechanism's frequency x 1/e."""
    lines = RECORD.read_text().splitlines(keepends=True)
    short = tmp_path / "short.csv"
    short.write_text("".join(lines[:1503]))  # 2 comments, the header, 1,500 samples of 2 mm
    rig, record = tmp_path / "rig.toml", tmp_path / "short_rig.csv"
    rig.write_text(scaled_text(CONFIG, E)[0])
    record.write_text(scaled_text(short, E)[0])
    (a,) = _searched(diagnose(CONFIG, short)["warnings"])
    (b,) = _searched(diagnose(rig, record)["warnings"])
    assert a.endswith(
        "wavelengths above 0.125 m are not searched (a 3 m record: Welch segments of 1 m, 8 bins "
        "at least); a record of 4.5 m or longer searches up to 0.188 m (the band of the slowest "
        "mechanism, wheelset torsion mode 1 at 58.62 Hz: 1.1 V / f at 10 m/s)"
    )
    assert b.endswith(
        "wavelengths above 0.0312 m are not searched (a 0.75 m record: Welch segments of 0.25 m, "
        "8 bins at least); a record of 1.13 m or longer searches up to 0.0469 m (the band of the "
        "slowest mechanism, wheelset torsion mode 1 at 234.5 Hz: 1.1 V / f at 10 m/s)"
    )
