"""Pinned results of the reference configs (golden values from dvatool 0.1.0; a change here
must be explained in the commit)."""

from __future__ import annotations

import pytest

from dvatool.design.run import run_design

PINNED = {
    # config fixture: {mode: attenuation dB}
    # bench and metro re-pinned: A2 moved to the gear (Table 1's arrangement; at the wheel its
    # inertia detuned A1 by 2.2 dB) and the attenuation is the resonance-peak ratio (mode 2's
    # band maximum is the 329.5 Hz band edge: 14.07 dB, kept as band_max_attenuation_db)
    "bench_config": {1: 22.8777, 2: 17.5973},
    "realised_config": {1: 16.0200},
    "metro_config": {1: 22.8777, 2: 17.5973},
}


@pytest.mark.parametrize("fixture", sorted(PINNED))
def test_pinned_attenuations(fixture, request):
    result = run_design(request.getfixturevalue(fixture))
    got = {m.mode: m.attenuation_db for m in result.modes}
    assert set(got) == set(PINNED[fixture])
    for mode, value in PINNED[fixture].items():
        assert got[mode] == pytest.approx(value, abs=0.005), (fixture, mode, got[mode])


def test_pinned_metro_modes(metro_config):
    from dvatool.design.run import build_model

    model = build_model(metro_config)
    assert model.frequencies_hz[1] == pytest.approx(58.6225, abs=1e-3)
    assert model.frequencies_hz[2] == pytest.approx(115.740, abs=1e-2)
    assert model.effective_inertia(1, "wheel_left") == pytest.approx(58.232, rel=1e-4)
