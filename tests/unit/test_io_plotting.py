"""Figure titles that carry a config's name fit their figure, whatever the name's length."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import pytest

from dvatool.io.plotting import wrap_title

BENCH = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_bench_ring.toml"
LONG = "Metro line 4, motor bogie B2, wheelset type WS-880 with monobloc wheels " * 3


def _inside(fig, text) -> bool:
    fig.canvas.draw()
    box = text.get_window_extent(fig.canvas.get_renderer())
    return box.x0 >= 0 and box.x1 <= fig.bbox.x1


@pytest.mark.parametrize("fontsize", [8.0, 10.0, 12.0])
def test_wrapped_axes_title_fits(fontsize):
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    title = ax.set_title(wrap_title(ax, LONG, fontsize), fontsize=fontsize)
    assert "\n" in title.get_text()
    assert _inside(fig, title)
    plt.close(fig)


def test_wrapped_suptitle_fits_and_keeps_short_titles():
    fig, _ = plt.subplots(1, 2, figsize=(8.0, 4.0), layout="constrained")
    title = fig.suptitle(wrap_title(fig, LONG), fontsize=10)
    assert _inside(fig, title)
    assert wrap_title(fig, "short title") == "short title"
    assert wrap_title(fig, "two\nlines") == "two\nlines"
    plt.close(fig)


def test_design_figure_title_with_a_long_name_fits():
    from dvatool.config import load_config
    from dvatool.design.plots import plot_receptance
    from dvatool.design.run import run_design

    result = replace(run_design(load_config(BENCH), str(BENCH)), name=LONG)
    fig = plot_receptance(result)
    assert _inside(fig, fig.axes[0].title)
    plt.close(fig)
