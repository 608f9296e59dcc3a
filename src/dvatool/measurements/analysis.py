"""The measured curves of a config's ``[[measurements]]``, read once: the design's report and
files show the measured attenuation beside the model's (docs/measurements.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from dvatool.analysis import Analysis

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.evaluation import Evaluation
    from dvatool.measurements.data import Measurement


def _read(ev: Evaluation) -> list[Measurement]:
    from dvatool.measurements.data import load_measurements

    return load_measurements(ev.config, ev.file)


def _measured(config: Config) -> bool:
    return bool(config.measurements)


ANALYSES = (Analysis("measurements", "", _read, applies=_measured, needs_model=False),)
