"""The batched peak finder (dvatool.model.fastpeak) against the core's dense-grid peak finder.

Reference: ``dvatool.model.peaks.find_resonance_peak`` on
``dvatool.model.receptance.rolling_receptance`` (an independent implementation of the same
receptance): a log grid spaced by half the smallest damping ratio present, then golden-section
refinement; the resonance peak, the highest maximum inside the band (a band edge only when
there is none), which is what the batched finder returns (physics.md §2). Tolerance 0.01 dB
(physics.md §2: "Peaks must be located to 0.01 dB").
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from dvatool.design.absorber import equal_peak_design
from dvatool.model.batch_receptance import receptance, receptance_derivatives
from dvatool.model.design_batch import DesignBatch, PeakSystem
from dvatool.model.fastpeak import band_peaks, pole_seeds
from dvatool.model.peaks import band_edges, find_resonance_peak
from dvatool.model.poles import coupled_poles
from dvatool.model.receptance import rolling_receptance
from dvatool.model.wheelset import modal_model

TOL_DB = 0.01


def _host(f1, ratio, zeta1, zeta2, phi_d):
    """Rigid body + two torsion modes; stations w (response) and d (absorbers)."""
    shapes = np.array([[1.0, 1.0, 0.4], [1.0, phi_d, -1.0]])
    return modal_model(
        ["w", "d"],
        [0.0, f1, f1 * ratio],
        [0.0, zeta1, zeta2],
        [0.08, 0.05, 0.03],
        shapes,
        rolling_radius=0.1,
    )


def _reference_db(model, ja, ka, ca, eta, lo, hi, zmin, stations=None):
    stations = [1] * len(ja) if stations is None else stations

    def mag(w, with_absorbers):
        if not with_absorbers:
            return np.abs(rolling_receptance(model, w, 0))
        return np.abs(rolling_receptance(model, w, 0, stations, ja, ka, ca, eta))

    # the resonance peak, as the batched finder's (the band maximum, edges included, is another
    # figure: a random example of this test had its band maximum at the band edge, 4.4 dB above
    # the one interior peak, which the batched finder gave, rightly)
    _, p0 = find_resonance_peak(lambda w: mag(w, False), lo, hi, min_damping=zmin / 2)
    _, p1 = find_resonance_peak(lambda w: mag(w, True), lo, hi, min_damping=zmin / 2)
    return p0, p1


def _batch(model, ja, ka, ca, eta):
    row = lambda a: np.asarray(a, dtype=float)[None, :]  # noqa: E731
    return DesignBatch(
        row(ja), row(ka), row(ca), row(eta), row(model.omega), row(model.damping_ratios)
    )


designs = st.fixed_dictionaries(
    {
        "zeta1": st.one_of(st.just(1e-4), st.floats(1e-4, 0.05)),
        "ratio": st.floats(1.6, 3.0),
        "phi_d": st.floats(0.3, 1.0),
        "lam": st.floats(1e-4, 0.1),
        "tuning": st.floats(0.85, 1.15),  # absorber frequency / equal-peak tuning
        "damping": st.one_of(st.just(1e-4), st.floats(1e-4, 3.0)),  # ratio to zeta_opt
        "second": st.one_of(st.none(), st.floats(-3e-3, 3e-3)),  # a near twin absorber
        "loss": st.one_of(st.just(0.0), st.floats(0.0, 0.3)),
        "twin_at_response": st.booleans(),  # the twin at station w instead of d
    }
)


def _design(d):
    model = _host(200.0, d["ratio"], d["zeta1"], 0.01, d["phi_d"])
    m_eff = model.effective_inertia(1, "d")
    ja, ka, ca = equal_peak_design(m_eff, 200.0, d["lam"])
    wa = np.sqrt(ka / ja) * d["tuning"]
    ka = ja * wa**2
    zeta_opt = ca / (2 * np.sqrt(ka / ja) * ja)
    ca = ca * d["damping"]
    js, ks, cs, es = [ja], [ka], [ca], [d["loss"]]
    if d["second"] is not None:  # two absorbers tuned a hair apart: nearly coincident peaks
        js.append(ja)
        ks.append(ka * (1 + d["second"]) ** 2)
        cs.append(ca)
        es.append(d["loss"])
    zmin = min(d["zeta1"], 0.01, zeta_opt * d["damping"] + d["loss"] / 2)
    stations = [1, 0 if d["twin_at_response"] else 1][: len(js)]
    return model, np.array(js), np.array(ks), np.array(cs), np.array(es), zmin, stations


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(designs)
@example(
    {
        "zeta1": 1e-4,
        "ratio": 2.0,
        "phi_d": 0.3125,
        "lam": 0.0625,
        "tuning": 0.875,
        "damping": 1e-4,
        "second": 0.0,
        "loss": 0.25,
        "twin_at_response": True,
    }
)  # the band maximum at the band's upper edge, 4.4 dB above the resonance peak
def test_peak_finder_matches_dense_grid(d):
    model, ja, ka, ca, eta, zmin, stations = _design(d)
    lo, hi = band_edges(model, 1)
    p0, p1 = _reference_db(model, ja, ka, ca, eta, lo, hi, zmin, stations)
    system = PeakSystem.from_model(model, 0, stations)
    batch = _batch(model, ja, ka, ca, eta)
    with_abs = band_peaks(system, batch, lo, hi)
    without = band_peaks(system, batch.without_absorbers(), lo, hi)
    assert 20 * np.log10(with_abs.magnitude[0] / p1) == pytest.approx(0.0, abs=TOL_DB)
    assert 20 * np.log10(without.magnitude[0] / p0) == pytest.approx(0.0, abs=TOL_DB)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(designs, st.floats(0.7, 1.3), st.floats(0.7, 1.3), st.floats(0.5, 2.0))
def test_tracked_poles_match_dense_grid(d, dj, dk, dc):
    """The fast path: poles tracked from a nominal design (Newton on 1/R), then refined."""
    model, ja, ka, ca, eta, zmin, stations = _design(d)
    lo, hi = band_edges(model, 1)
    system = PeakSystem.from_model(model, 0, stations)
    seeds = pole_seeds(system, _batch(model, ja, ka, ca, eta))
    ja2, ka2, ca2 = ja * dj, ka * dk, ca * dc
    _, p1 = _reference_db(model, ja2, ka2, ca2, eta, lo, hi, min(zmin, zmin * dc), stations)
    peak = band_peaks(system, _batch(model, ja2, ka2, ca2, eta), lo, hi, seeds=seeds)
    assert 20 * np.log10(peak.magnitude[0] / p1) == pytest.approx(0.0, abs=TOL_DB)


def test_light_damping_and_coincident_poles():
    """zeta = 1e-4 host, a tiny undamped-ish absorber tuned on the mode: two peaks 0.5 %
    apart, each 1e-4 wide."""
    model = _host(200.0, 2.3, 1e-4, 1e-4, 1.0)
    m_eff = model.effective_inertia(1, "d")
    j0, k0, _ = equal_peak_design(m_eff, 200.0, 2.5e-5)
    ja, ka, eta = np.array([j0]), np.array([k0]), np.zeros(1)
    ca = 1e-4 * 2 * np.sqrt(ka * ja)  # absorber damping ratio 1e-4
    lo, hi = band_edges(model, 1)
    _, p1 = _reference_db(model, ja, ka, ca, eta, lo, hi, 1e-4)
    system = PeakSystem.from_model(model, 0, [1])
    batch = _batch(model, ja, ka, ca, eta)
    poles = coupled_poles(system, batch)[0]
    near = np.sort(poles[(poles.real > lo) & (poles.real < hi)].real)
    assert near.size == 2 and np.diff(near)[0] / near[0] < 0.01
    peak = band_peaks(system, batch, lo, hi)
    assert 20 * np.log10(peak.magnitude[0] / p1) == pytest.approx(0.0, abs=TOL_DB)


def test_derivatives_match_finite_differences():
    model = _host(200.0, 2.0, 0.01, 0.01, 0.8)
    ja, ka, ca = equal_peak_design(model.effective_inertia(1, "d"), 200.0, 0.03)
    batch = _batch(model, [ja], [ka], [ca], [0.1])
    system = PeakSystem.from_model(model, 0, [1])
    w = np.array([1200.0])
    r, r1, r2 = receptance_derivatives(system, w, batch)
    ref = rolling_receptance(model, w, 0, [1], [ja], [ka], [ca], [0.1])
    h = 1e-2
    rp, rm = (receptance(system, w + s, batch) for s in (h, -h))
    assert r[0] == pytest.approx(ref[0], rel=1e-12)
    assert r1[0] == pytest.approx((rp - rm)[0] / (2 * h), rel=1e-6)
    assert r2[0] == pytest.approx((rp - 2 * r + rm)[0] / h**2, rel=1e-4)
