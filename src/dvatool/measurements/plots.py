"""Measured curves on the design's Figure 7 analogue (drawn from the records)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from dvatool.io.plotting import db
from dvatool.measurements.data import Measurement


def draw_measurements(
    axes: Sequence[Any],
    bands_hz: Sequence[tuple[float, float]],
    measurements: Sequence[Measurement],
) -> None:
    """Each measurement solid, |R_xx| in dB re 1 m/N: on ``axes[0]`` over its whole range and on
    ``axes[1 + i]`` within ``bands_hz[i]`` (the zooms of the targeted modes)."""
    grey, colours = "0.45", ["tab:orange", "tab:green", "tab:purple", "tab:brown"]
    k = 0
    for m in measurements:
        if m.absorbers:
            colour = colours[k % len(colours)]
            k += 1
            label = f"measured with {', '.join(m.absorbers)} ({m.name}, {m.station})"
        else:
            colour, label = grey, f"measured without absorber ({m.name}, {m.station})"
        r = db(np.abs(m.rolling_receptance))
        axes[0].semilogx(m.frequency_hz, r, "-", color=colour, lw=1.0, label=label)
        for ax, (lo, hi) in zip(axes[1:], bands_hz, strict=False):
            sel = (m.frequency_hz >= lo) & (m.frequency_hz <= hi)
            ax.semilogx(m.frequency_hz[sel], r[sel], "-", color=colour, lw=1.0, label=label)
