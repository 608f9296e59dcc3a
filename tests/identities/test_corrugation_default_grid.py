"""The corrugation's default frequency grid follows the model (physics.md §5): the quarter-scale
image of the metro curve needs grinding 4 x as often as full scale (time scales as e), with and
without absorbers, on the default grids of both. Before, the default grid stopped at 300 Hz and
missed the rig's second torsion (463 Hz), which governs with absorbers: 6.31 months instead of
5.92 (= 23.70 / 4), no warning. And the speed envelope's months at the configured speed are the
main table's (both refine the grid peak)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.corrugation.run import build_corrugation, default_frequency_hz, run_corrugation

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.fixture(scope="module")
def pair():
    full = run_corrugation(load_config(CONFIGS / "metro_curve.toml"))
    rig = run_corrugation(load_config(CONFIGS / "metro_curve_quarter_scale.toml"))
    return full, rig


def test_months_scale_as_time(pair):
    full, rig = pair
    for case in ("without", "with_absorbers"):
        a, b = getattr(full, case), getattr(rig, case)
        assert b.months == pytest.approx(a.months / 4.0, rel=1e-6)
        assert b.peak_frequency_hz == pytest.approx(4.0 * a.peak_frequency_hz, rel=1e-5)


def test_default_grid_reaches_past_the_second_torsion_and_keeps_full_scale():
    for name, top in (("metro_curve.toml", 300.0), ("metro_curve_quarter_scale.toml", 610.0)):
        config = load_config(CONFIGS / name)
        f = default_frequency_hz(build_corrugation(config))
        assert f[0] == 10.0 and f[-1] == top
        assert np.allclose(np.diff(f), 0.1)


def test_envelope_at_the_configured_speed_is_the_main_table():
    config = load_config(CONFIGS / "metro_curve.toml")
    r = run_corrugation(config, speeds=np.array([config.operation.speed, 15.0]))
    e = r.envelope
    assert e.months[0, 0] == pytest.approx(r.without.months, rel=1e-9)
    assert e.months[1, 0] == pytest.approx(r.with_absorbers.months, rel=1e-9)
    assert e.peak_frequency_hz[1, 0] == pytest.approx(r.with_absorbers.peak_frequency_hz, rel=1e-6)
