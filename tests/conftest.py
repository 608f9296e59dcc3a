"""Shared fixtures: the reference configs and small hand-built models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.model.wheelset import modal_model

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"


@pytest.fixture(scope="session")
def bench_config():
    return load_config(CONFIGS / "ltn_inrets_bench.toml")


@pytest.fixture(scope="session")
def realised_config():
    return load_config(CONFIGS / "ltn_inrets_bench_realised.toml")


@pytest.fixture(scope="session")
def metro_config():
    return load_config(CONFIGS / "metro_wheelset.toml")


def single_mode(frequency_hz=100.0, damping_ratio=0.0, modal_inertia=1.0, radius=1.0):
    """A one-mode host: one station "w" with unit shape."""
    return modal_model(
        ["w"],
        [frequency_hz],
        [damping_ratio],
        [modal_inertia],
        np.array([[1.0]]),
        rolling_radius=radius,
    )
