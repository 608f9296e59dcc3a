"""Pinned numbers of dvatool corrugation on configs/metro_curve.toml (golden values of this
implementation, not published ones; update only with a reason in the commit message)."""

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.corrugation.run import run_corrugation

CONFIG = "configs/metro_curve.toml"


@pytest.fixture(scope="module")
def result():
    return run_corrugation(load_config(CONFIG), CONFIG, inertia_ratios=np.array([0.0, 0.02, 0.05]))


def test_operating_point(result):
    m = result.model
    assert m.contact.stiffness == pytest.approx(1.143452593e9, rel=1e-8)
    assert m.contact.semi_axis_lateral == pytest.approx(4.275801416e-3, rel=1e-8)
    assert m.c11 == pytest.approx(4.656088839, rel=1e-8)
    assert m.operating_point.beta == pytest.approx(5902.99747, rel=1e-6)
    assert m.operating_point.alpha == pytest.approx(0.2854259208, rel=1e-8)


def test_growth_peaks_and_months(result):
    w, a = result.without, result.with_absorbers
    assert w.peak_frequency_hz == pytest.approx(59.706, abs=2e-3)
    assert w.peak_growth == pytest.approx(1.30116e-5, rel=1e-4)
    assert a.peak_frequency_hz == pytest.approx(116.823, abs=2e-3)
    assert a.peak_growth == pytest.approx(4.94179e-6, rel=1e-4)
    assert w.months == pytest.approx(9.0, rel=1e-3)
    assert a.months == pytest.approx(23.69, rel=1e-3)
    np.testing.assert_allclose(result.sweep_months, [9.0, 21.33, 25.38], rtol=2e-3)


def test_quarter_scale_file_grows_like_full_scale(result):
    # seed Eq. 21 on the shipped file configs/metro_curve_quarter_scale.toml (e = 1/4)
    bench = "configs/metro_curve_quarter_scale.toml"
    f = result.frequency_hz[::10]
    small = run_corrugation(load_config(bench), bench, frequency_hz=4.0 * f)
    np.testing.assert_allclose(small.without.growth, result.without.growth[::10], rtol=1e-8)
    np.testing.assert_allclose(
        small.with_absorbers.growth, result.with_absorbers.growth[::10], rtol=1e-8
    )
    assert small.without.months == pytest.approx(result.without.months / 4.0, rel=1e-3)
