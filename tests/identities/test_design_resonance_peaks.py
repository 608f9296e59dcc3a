"""The attenuation of the resonance peak (physics.md §2) against independent searches, and its
limits: a mode far from its neighbours, several response stations on a symmetric wheelset."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from dvatool.config import parse_config
from dvatool.design.absorber import rolling_receptance_with
from dvatool.design.run import run_design
from dvatool.io.toml import read_toml
from dvatool.model.peaks import band_edges

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def bench(a2_station: str | None = "gear", **wheelset):
    data = read_toml(CONFIGS / "ltn_inrets_bench.toml")
    if a2_station is None:
        data["absorbers"] = data["absorbers"][:1]
    else:
        data["absorbers"][1]["station"] = a2_station
    data["wheelset"].update(wheelset)
    return parse_config(data, "bench")


def dense_local_maxima_peak(magnitude, lo, hi):
    """Highest interior local maximum of ``magnitude`` on [lo, hi] (an edge if none): a
    200,000-point log grid, each local maximum polished by scipy's bounded Brent search.
    Independent of dvatool's peak finder (grid spacing, refinement)."""
    w = np.geomspace(lo, hi, 200_001)
    m = magnitude(w)
    idx = np.flatnonzero((m[1:-1] > m[:-2]) & (m[1:-1] >= m[2:])) + 1
    if idx.size == 0:
        return max(m[0], m[-1])
    best = 0.0
    for i in idx:
        res = minimize_scalar(
            lambda x: -magnitude(np.array([x]))[0],
            bounds=(w[i - 1], w[i + 1]),
            method="bounded",
            options={"xatol": 1e-10 * w[i]},
        )
        best = max(best, -res.fun, m[i])
    return best


@pytest.mark.parametrize("a2_station", ["wheel_left", "gear"])
def test_attenuation_is_the_dense_grid_local_maximum_ratio(a2_station):
    """Bench with A2 at the wheel and at the gear: each mode's attenuation equals the ratio of
    the highest interior local maxima found independently, to 0.01 dB (physics.md §2)."""
    result = run_design(bench(a2_station))
    model = result.model
    for mode in result.modes:
        lo, hi = band_edges(model, mode.mode)

        def without(w):
            return np.abs(rolling_receptance_with(model, w, "wheel_left", ()))

        def with_absorbers(w):
            return np.abs(rolling_receptance_with(model, w, "wheel_left", result.absorbers))

        expected = 20 * np.log10(
            dense_local_maxima_peak(without, lo, hi)
            / dense_local_maxima_peak(with_absorbers, lo, hi)
        )
        assert mode.attenuation_db == pytest.approx(expected, abs=0.01), (a2_station, mode.mode)


def test_mode_two_band_edge_is_not_the_peak():
    """The issue's case: A2 at the gear, mode 2's band maximum with absorbers is the 329.5 Hz
    band edge (14.07 dB), its resonance peaks give 17.6 dB."""
    m2 = run_design(bench("gear")).modes[1]
    assert m2.band_max_frequency_with_hz == pytest.approx(m2.band_hz[0], rel=1e-9)
    assert m2.band_max_attenuation_db == pytest.approx(14.07, abs=0.01)
    assert m2.attenuation_db == pytest.approx(17.60, abs=0.01)
    assert m2.band_hz[0] < m2.peak_frequency_with_hz < m2.band_hz[1]
    assert not m2.peak_with_at_edge


def test_far_from_neighbours_new_and_old_agree():
    """A1 alone on mode 1 (the band maximum is the resonance peak): both figures agree."""
    m1 = run_design(bench(None)).modes[0]
    assert m1.attenuation_db == pytest.approx(m1.band_max_attenuation_db, abs=1e-12)
    assert m1.peak_with == m1.band_max_with


def test_both_wheels_of_a_symmetric_wheelset_give_equal_figures():
    """Symmetric bench (shape +-1 at the wheels), symmetric absorbers (one per wheel on mode 1,
    A2 at the gear on the symmetry axis), response at both wheels: each wheel's figures are the
    same (mode 1 is antisymmetric, |R| at the two wheels identical), so the worst is either."""
    data = read_toml(CONFIGS / "ltn_inrets_bench.toml")
    a1 = dict(data["absorbers"][0])
    a1r = {**a1, "name": "A1R", "station": "wheel_right"}
    data["absorbers"] = [a1, a1r, data["absorbers"][1]]
    data["wheelset"]["response_station"] = ["wheel_left", "wheel_right"]
    result = run_design(parse_config(data, "sym"))
    left, right = result.by_station["wheel_left"], result.by_station["wheel_right"]
    for a, b in zip(left, right, strict=True):
        assert a.attenuation_db == pytest.approx(b.attenuation_db, abs=1e-9)
        assert a.peak_with == pytest.approx(b.peak_with, rel=1e-9)
        assert a.band_max_attenuation_db == pytest.approx(b.band_max_attenuation_db, abs=1e-9)
    assert [m.attenuation_db for m in result.modes] == pytest.approx(
        [m.attenuation_db for m in left], abs=1e-9
    )


def test_several_stations_worst_is_the_minimum_and_single_station_unchanged():
    """Asymmetric arrangement (A1 at the left wheel only): the right wheel sees a different
    mode 1; ``modes`` holds the smaller attenuation per mode, and a one-element list gives
    exactly the string's result."""
    both = run_design(bench("gear", response_station=["wheel_left", "wheel_right"]))
    one = run_design(bench("gear", response_station="wheel_left"))
    listed = run_design(bench("gear", response_station=["wheel_left"]))
    for k, m in enumerate(both.modes):
        values = [both.by_station[s][k].attenuation_db for s in ("wheel_left", "wheel_right")]
        assert m.attenuation_db == min(values)
    assert [m.attenuation_db for m in listed.modes] == [m.attenuation_db for m in one.modes]
    assert both.station == "wheel_left" and both.response_stations == ("wheel_left", "wheel_right")


def test_h_infinity_minimises_the_worst_station():
    """Optimised for both wheels, the worst station's resonance peak is no higher than that of
    the design optimised for the left wheel alone, evaluated at both wheels."""

    def design(stations):
        data = read_toml(CONFIGS / "ltn_inrets_bench.toml")
        data["absorbers"] = data["absorbers"][:1]
        data["absorbers"][0]["method"] = "h-infinity"
        data["absorbers"][0]["station"] = "wheel_left"
        data["wheelset"]["response_station"] = stations
        return parse_config(data, "h")

    both = run_design(design(["wheel_left", "wheel_right"]))
    left = run_design(design("wheel_left"))
    from dvatool.design.run import evaluate

    left_at_both = evaluate(left.model, left.absorbers, ["wheel_left", "wheel_right"])
    assert both.modes[0].attenuation_db >= left_at_both.modes[0].attenuation_db - 1e-6
    assert both.absorbers[0].optimisation.attenuation_db == pytest.approx(
        both.modes[0].attenuation_db, abs=1e-9
    )
