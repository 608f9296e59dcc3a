"""``optimisation.png``: the legend says "with absorbers" when several absorbers are installed,
as Figure 7 (``receptance.png``) does; one absorber: "with absorber"."""

from __future__ import annotations

from pathlib import Path

import pytest

from dvatool.config import load_config
from dvatool.design.plots import plot_optimisation
from dvatool.design.run import run_design

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.mark.parametrize(
    "name, label",
    [
        ("ltn_inrets_bench_optimised.toml", "with absorbers"),
        ("ltn_inrets_bench_elastomer.toml", "with absorber"),
    ],
)
def test_optimisation_legend_counts_the_absorbers(name, label):
    fig = plot_optimisation(run_design(load_config(CONFIGS / name)))
    labels = {line.get_label() for ax in fig.axes for line in ax.get_lines()}
    assert f"{label} (equal peak)" in labels
    assert f"{label} (optimised)" in labels


def test_several_response_stations_each_band_at_its_worst_station(tmp_path):
    """The trial: the panel's figure was the worst station's (wheel_right) while its curves
    were the first station's. Each panel now draws and names the station of its figure."""
    import numpy as np

    text = (CONFIGS / "ltn_inrets_bench_optimised.toml").read_text()
    text = text.replace(
        'response_station = "wheel_left"', 'response_station = ["wheel_left", "wheel_right"]'
    ).replace('station = "gear" ', 'station = "wheel_right" ')
    cfg = tmp_path / "two.toml"
    cfg.write_text(text)
    result = run_design(load_config(cfg))
    fig = plot_optimisation(result)
    for ax, mode in zip(fig.axes, result.modes, strict=False):
        assert f" at {mode.station}: " in ax.get_title()
        line = next(ln for ln in ax.get_lines() if ln.get_label().endswith("(optimised)"))
        f = np.asarray(line.get_xdata())
        expected = 20 * np.log10(np.abs(result.receptance(f, station=mode.station)))
        np.testing.assert_allclose(line.get_ydata(), expected, rtol=1e-12)
    assert "each mode's worst response station" in fig._suptitle.get_text()
