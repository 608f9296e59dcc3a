"""The seed's corrugation results on configs/metro_curve.toml (qualitative, physics.md §4).

Sources: seed §4.3 / Fig. 10 ("the contribution of the first torsional resonance ... divided
by more than two" by a DVA tuned to mode 1) and §4.4 / Fig. 11 ("an inertia ratio of 0.02 can
reduce the number of grindings by two"). The paper gives neither its track nor its operating
point, so only the ratios are tested: > 2 for the mode-1 peak; 'roughly doubles' read as a
factor 1.5 ... 3 for the grinding interval at lambda = 0.02 (the model gives 2.37).
"""

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.corrugation.run import run_corrugation
from dvatool.model.peaks import band_edges

CONFIG = "configs/metro_curve.toml"


@pytest.fixture(scope="module")
def result():
    config = load_config(CONFIG)
    return run_corrugation(config, CONFIG, inertia_ratios=np.array([0.0, 0.02]))


def test_absorber_divides_mode1_growth_peak_by_more_than_two(result):
    lo, hi = band_edges(result.model.design.model, 1)
    f = result.frequency_hz
    band = (f >= lo / (2 * np.pi)) & (f <= hi / (2 * np.pi))
    without = np.nanmax(result.without.growth[band])
    with_abs = np.nanmax(result.with_absorbers.growth[band])
    assert without > 0
    assert without / with_abs > 2.0, f"seed §4.3: ratio {without / with_abs:.2f}"


def test_inertia_ratio_002_roughly_doubles_months_between_grindings(result):
    months0, months002 = result.sweep_months
    assert months0 == pytest.approx(result.without.months, rel=1e-12)
    assert 1.5 < months002 / months0 < 3.0, f"seed §4.4: factor {months002 / months0:.2f}"


def test_calibrated_interval_is_nine_months(result):
    # the calibration stated in configs/metro_curve.toml (seed §4.4: about 9 months)
    assert result.without.months == pytest.approx(9.0, rel=0.01)
