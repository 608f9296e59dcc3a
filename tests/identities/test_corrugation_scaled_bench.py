"""Seed Eq. 21 through the `scale` feature: the corrugation growth of the quarter-scale model
written by `dvatool scale` equals the full-scale growth at the scaled frequencies."""

from __future__ import annotations

import numpy as np

from dvatool.config import parse_config
from dvatool.corrugation.run import build_corrugation
from dvatool.io.toml import read_toml
from dvatool.model.wheelset import TWO_PI
from dvatool.scaling.scale import scale_config_document
from tests.conftest import CONFIGS

E = 0.25


def test_growth_of_scaled_metro_curve_equals_full_scale():
    """G^s(omega / e) = G(omega) (seed Eq. 21, physics.md §5), with and without absorbers, for
    the reference metro curve scaled by dvatool's own scaling table (named rail expanded)."""
    raw = read_toml(CONFIGS / "metro_curve.toml")
    full = build_corrugation(parse_config(raw))
    small = build_corrugation(parse_config(scale_config_document(raw, E)))
    omega = TWO_PI * np.linspace(20.0, 300.0, 400)
    for absorbers in ([], list(full.design.absorbers)):
        g_full = full.growth(omega, absorbers)[0]
        scaled_abs = list(small.design.absorbers) if absorbers else []
        g_small = small.growth(omega / E, scaled_abs)[0]
        np.testing.assert_allclose(g_small, g_full, rtol=1e-9)
