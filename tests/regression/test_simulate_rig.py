"""Pinned results of a short rig sweep (configs/ltn_inrets_rig.toml, 40 N, 220 -> 250 Hz in
1 s), computed with this code on 2026-12-13 (numba and plain Python agree to all digits).
A change here means the model, the integrator or the analysis changed: say why in the commit.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from dvatool.config import load_config, parse_config
from dvatool.simulate.model import SineSweep
from dvatool.simulate.report import SimulateReport
from dvatool.simulate.run import rig_setup, run_cases

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"

PINNED = {
    "peak_without": 0.006207920303650336,
    "peak_with": 0.005371633662370515,
    "peak_ratio": 1.155685717575678,
    "limit_cycle_area_without": 0.031198809604608323,
    "limit_cycle_area_with": 0.03339045820225564,
    "limit_cycle_area_ratio": 0.9343630271746536,
    "creepage_peak_frequency_hz": 232.54,
}


def longitudinal_only(raw: dict) -> dict:
    """The rig config as before combined creep and load transfer: ``[creep] combined = false``,
    no ``lateral_force_height``, ``half_gauge``, ``lateral_creep_coefficient`` and none of the
    multibody extension (``[rig.suspension]``, ``[rig.roller]``, ``[rig.spin]``,
    ``[rig.bending]``)."""
    raw["creep"]["combined"] = False
    for key in ("lateral_force_height", "half_gauge", "lateral_creep_coefficient"):
        raw["rig"].pop(key, None)
    for key in ("suspension", "roller", "spin", "bending"):
        raw["rig"].pop(key, None)
    return raw


def test_short_rig_sweep_is_unchanged():
    """``[creep] combined = false`` without load transfer: the longitudinal model's results."""
    raw = longitudinal_only(load_config(RIG).model_dump(exclude_none=True))
    setup = rig_setup(parse_config(raw), str(RIG))
    setup = replace(setup, excitation=SineSweep(40.0, 220.0, 250.0, 1.0))
    summary = SimulateReport("", setup, run_cases(setup, "both")).summary()
    for key, value in PINNED.items():
        assert summary[key] == pytest.approx(value, rel=1e-6), key
