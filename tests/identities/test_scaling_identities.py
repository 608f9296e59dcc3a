"""Similitude identities of ``dvatool scale`` (seed §5.1, Eq. 19; physics.md §5; docs/scaling.md).

Scaling by e then by 1/e is the identity; the scaled model's modes are the originals x 1/e with
the same shapes and modal inertias x e^5; the rolling-direction receptance obeys
R^s(omega / e) = R(omega) / e at every frequency (seed Eq. 19); designing the scaled wheelset
gives the scaled design (J_a e^5, k_a e^3, c_a e^4, f_a / e) and the scaled design JSON.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dvatool.config import parse_config
from dvatool.design.report import DesignReport
from dvatool.design.run import build_model, run_design
from dvatool.io.toml import read_toml
from dvatool.scaling.rules import TABLE
from dvatool.scaling.scale import mismatches, numeric_leaves, scale_config_document
from dvatool.scaling.scale import scale_result_document as scale_json

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
NAMES = ["metro_wheelset.toml", "ltn_inrets_bench.toml", "ltn_inrets_bench_realised.toml"]
FACTORS = [0.25, 4.0, 0.3, 1.7]


def raw(name: str) -> dict:
    return read_toml(CONFIGS / name)


@settings(max_examples=25, deadline=None)
@given(
    name=st.sampled_from(NAMES),
    factor=st.floats(min_value=1e-2, max_value=1e2, allow_nan=False, allow_infinity=False),
)
def test_round_trip_restores_every_value(name, factor):
    original = raw(name)
    back = scale_config_document(scale_config_document(original, factor), 1.0 / factor)
    assert not mismatches(original, back, rtol=1e-12)
    assert back.keys() == original.keys()


def test_scaling_changes_exactly_the_dimensional_values():
    original = raw("metro_wheelset.toml")
    scaled = scale_config_document(original, 0.25)
    table = TABLE.scope("toml")
    before, after = dict(numeric_leaves(original)), dict(numeric_leaves(scaled))
    assert before.keys() == after.keys()
    for loc, value in before.items():
        n = table.lookup(loc).dimension.exponent
        assert after[loc] == pytest.approx(value * 0.25**n, rel=1e-15), loc
    assert after[("wheelset", "rolling_radius")] == 0.115
    assert after[("wheelset", "shafts", 0, "shear_modulus")] == 8.1e10
    assert after[("wheelset", "shafts", 0, "elements")] == 10


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("factor", FACTORS)
def test_modes_scale_as_one_over_e(name, factor):
    model = build_model(parse_config(raw(name)))
    scaled = build_model(parse_config(scale_config_document(raw(name), factor)))
    np.testing.assert_allclose(scaled.frequencies_hz, model.frequencies_hz / factor, rtol=1e-9)
    np.testing.assert_allclose(scaled.modal_inertias, model.modal_inertias * factor**5, rtol=1e-9)
    np.testing.assert_allclose(scaled.shapes, model.shapes, rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(scaled.damping_ratios, model.damping_ratios)
    assert scaled.rolling_radius == pytest.approx(model.rolling_radius * factor, rel=1e-15)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("factor", FACTORS)
def test_rolling_receptance_obeys_eq_19(name, factor):
    """R^s(omega / e) = R(omega) / e, with and without absorbers, on a grid over every band."""
    full = run_design(parse_config(raw(name)))
    small = run_design(parse_config(scale_config_document(raw(name), factor)))
    f = full.frequency_grid_hz(points=400)
    for with_absorbers in (False, True):
        r = full.receptance(f, with_absorbers=with_absorbers)
        rs = small.receptance(f / factor, with_absorbers=with_absorbers)
        np.testing.assert_allclose(rs, r / factor, rtol=1e-8, atol=0.0)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("factor", [0.25, 4.0, 0.3])
def test_design_of_scaled_wheelset_is_the_scaled_design(name, factor):
    full = run_design(parse_config(raw(name)))
    small = run_design(parse_config(scale_config_document(raw(name), factor)))
    for a, s in zip(full.absorbers, small.absorbers, strict=True):
        assert s.inertia == pytest.approx(a.inertia * factor**5, rel=1e-9)
        assert s.stiffness == pytest.approx(a.stiffness * factor**3, rel=1e-9)
        assert s.damping == pytest.approx(a.damping * factor**4, rel=1e-9)
        assert s.tuned_frequency_hz == pytest.approx(a.tuned_frequency_hz / factor, rel=1e-9)
        assert s.damping_ratio == pytest.approx(a.damping_ratio, rel=1e-9)
    for m, ms in zip(full.modes, small.modes, strict=True):
        assert ms.attenuation_db == pytest.approx(m.attenuation_db, abs=1e-6)


@pytest.mark.parametrize("name", NAMES)
def test_scaled_design_json_is_the_design_of_the_scaled_config(name):
    full = DesignReport(run_design(parse_config(raw(name)))).payload()
    small = DesignReport(run_design(parse_config(scale_config_document(raw(name), 0.25))))
    scaled = scale_json(full, 0.25)
    assert scaled.pop("scaling") == {"source": "<results>", "length_factor": 0.25}
    # peaks are located by Brent iteration to 1e-10 in log(omega): allow that much
    assert not mismatches(small.payload(), scaled, rtol=1e-8)
    back = scale_json(scaled, 4.0)
    back.pop("scaling")
    assert not mismatches(full, back, rtol=1e-12)
