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
