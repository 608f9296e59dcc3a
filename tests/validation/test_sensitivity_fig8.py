"""Seed §3.5 and Figure 8 (Collette, Horodinca & Preumont 2009): "an attenuation of 15 dB is
maintained for a wide range of variation in the moment of inertia" - the attenuation of the
rolling-direction receptance at the first torsional resonance, the absorber's inertia changed
from its optimum. The figure's axes are not digitised in the seed text, so the claim is tested
as stated on our bench (the model of physics.md §2, A2 at the gear as in Table 1): what comes
out is >= 15 dB at resonance from -40 % to beyond +50 % of the inertia (11.9 dB at -50 %)."""

from __future__ import annotations

import numpy as np

from dvatool.design.run import run_design
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se


def test_fig8_attenuation_at_resonance_stays_above_15_db(bench_config):
    result = run_design(bench_config)
    study = se.make_study(result.model, result.station, result.absorbers)
    factors = np.linspace(0.5, 1.5, 41)
    sw = sr.sweep(study, [se.parameter("inertia")], [factors])
    wide = factors >= 0.6
    assert np.all(sw.metrics.resonance_attenuation_db[wide] >= 15.0), (
        "seed §3.5 / Fig. 8: >= 15 dB at resonance for a wide range of inertia"
    )
    lo, hi = sr.threshold_interval(factors, sw.metrics.resonance_attenuation_db, 15.0, 1.0)
    assert 0.55 < lo < 0.6 and hi is None
    # the stricter band-peak metric keeps 15 dB only from about -20 % to +40 %
    lo, hi = sr.threshold_interval(factors, sw.metrics.peak_attenuation_db, 15.0, 1.0)
    assert 0.75 < lo < 0.8 and hi is not None and 1.4 < hi < 1.45
