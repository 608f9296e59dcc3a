"""Ring studies on a shaft line: the poles of the rings frozen at their own tuning tracked from
the nominal design's (Newton on the full receptance, constant springs) give the same band
peaks as the reduced eigenproblem of every design, and the ring spring g G*(f, T) is only
evaluated at real frequencies (:func:`dvatool.model.fastpeak.band_peaks`)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from dvatool.config import load_config
from dvatool.design.run import run_design
from dvatool.materials.models import shipped_library
from dvatool.model import fastpeak
from dvatool.model.wheelset import TWO_PI
from dvatool.ring.mounted import RingSpring
from dvatool.sensitivity import study as se

METRO = Path(__file__).resolve().parents[2] / "configs" / "metro_wheelset_ring.toml"


def _ring_study():
    """metro_wheelset_ring.toml (21-mode shaft line) with A1's spring a natural-rubber-50
    layer tuned where A1 is (k_a = J_a omega_a^2, c_a from the material's eta there)."""
    result = run_design(load_config(METRO))
    a1, a2 = result.absorbers
    material = shipped_library()["natural-rubber-50"]
    w_a = TWO_PI * a1.tuned_frequency_hz
    g = complex(material.complex_modulus(a1.tuned_frequency_hz, 20.0))
    k = a1.inertia * w_a**2
    ring = a1.with_parameters(stiffness=k, damping=k * g.imag / g.real / w_a, loss_factor=0.0)
    springs = [RingSpring(material, w_a, g.real, g.imag), None]
    return se.make_study(
        result.model, result.station, [ring, a2], mode=1, springs=springs, temperature=20.0
    )


def test_tracked_ring_poles_give_the_reduced_eigenproblem_peaks():
    study = _ring_study()
    assert study.model.n_modes > 20
    rng = np.random.default_rng(7)
    n = 400
    batch = se.parameter("temperature").apply(study, study.batch(n), rng.uniform(-25, 45, n))
    batch = se.parameter("stiffness").apply(study, batch, rng.uniform(0.9, 1.1, (n, 1)))
    batch = se.parameter("frequency").apply(study, batch, rng.uniform(0.97, 1.03, n))
    lo, hi = study.band(batch.natural_omega)
    tracked = fastpeak.band_peaks(study.system, batch, lo, hi, seeds=study.seeds)
    every = fastpeak.band_peaks(study.system, batch, lo, hi)  # no seeds: eigenproblem per design
    assert every.exact_poles == n
    assert tracked.exact_poles < n // 4  # most designs never reach an eigenproblem
    diff_db = 20.0 * np.log10(tracked.magnitude / every.magnitude)
    assert np.max(np.abs(diff_db)) < 1e-6
    assert np.allclose(tracked.omega, every.omega, rtol=1e-6)


def test_ring_springs_are_never_evaluated_at_complex_frequencies():
    """The ring's spring raises at a complex frequency: a study runs without it doing so."""
    study = _ring_study()

    class RealOnly(RingSpring):
        def parts(self, omega, temperature):
            assert not np.iscomplexobj(omega), "ring spring at a complex frequency"
            return super().parts(omega, temperature)

    sp = study.system.springs[0]
    system = replace(study.system, springs=(RealOnly(*vars(sp).values()), None))
    n = 64
    rng = np.random.default_rng(3)
    batch = se.parameter("temperature").apply(study, study.batch(n), rng.uniform(-25, 45, n))
    lo, hi = study.band(batch.natural_omega)
    peak = fastpeak.band_peaks(system, batch, lo, hi, seeds=study.seeds)
    assert np.all(np.isfinite(peak.magnitude))


def test_seeds_over_temperature_give_the_eigenproblem_peaks():
    """The poles predicted from the nominal design's at the nearest of T_0 + 10 k degC
    (:class:`dvatool.sensitivity.ringseeds.RingSeeds`): the same band peaks as the
    eigenproblem of every design, and no design needs the eigenproblem more often than with
    the design temperature's seeds alone."""
    study = _ring_study()
    rng = np.random.default_rng(11)
    n = 400
    batch = se.parameter("temperature").apply(study, study.batch(n), rng.uniform(-25, 45, n))
    batch = se.parameter("stiffness").apply(study, batch, rng.uniform(0.9, 1.1, (n, 1)))
    batch = se.parameter("frequency").apply(study, batch, rng.uniform(0.97, 1.03, n))
    lo, hi = study.band(batch.natural_omega)
    seeds = study.seeds_for(batch)
    assert seeds is not study.seeds
    over_t = fastpeak.band_peaks(study.system, batch, lo, hi, seeds=seeds)
    at_t0 = fastpeak.band_peaks(study.system, batch, lo, hi, seeds=study.seeds)
    every = fastpeak.band_peaks(study.system, batch, lo, hi)
    assert over_t.exact_poles <= at_t0.exact_poles
    diff_db = 20.0 * np.log10(over_t.magnitude / every.magnitude)
    assert np.max(np.abs(diff_db)) < 1e-6
    # a flat maximum's location is known to about the square root of its value's tolerance
    # (the design temperature's seeds alone: 2.4e-6 on these designs)
    assert np.allclose(over_t.omega, every.omega, rtol=1e-5)


def test_seeds_over_temperature_are_exact_at_their_temperatures():
    """At a known temperature the prediction of the nominal design frozen there is its exact
    poles (the reduced eigenproblem's, converged on the full receptance)."""
    from dvatool.model.poles import own_tuning_batch, reduced_coupled_poles
    from dvatool.sensitivity.ringseeds import TEMPERATURE_STEP

    study = _ring_study()
    known = study.temperature + np.array([-TEMPERATURE_STEP, TEMPERATURE_STEP])
    batch = se.parameter("temperature").apply(study, study.batch(2), known)
    frozen = own_tuning_batch(study.system, batch)
    predicted = study.seeds_for(batch).predict(frozen)
    plain = replace(study.system, springs=())
    exact = reduced_coupled_poles(plain, frozen, 2.0 * float(study.model.omega.max()))
    for i in range(2):
        for p in predicted[i]:
            nearest = exact[i][np.nanargmin(np.abs(exact[i] - p))]
            assert abs(p - nearest) <= 1e-8 * abs(nearest)


def test_a_ring_study_pickles_with_its_seeds_over_temperature():
    """A study (inside a Monte Carlo result) can go to another process: its seeds over
    temperature pickle, and predict the same poles there."""
    import pickle

    from dvatool.model.poles import own_tuning_batch

    study = _ring_study()
    batch = se.parameter("temperature").apply(study, study.batch(3), np.array([-20.0, 5, 40]))
    frozen = own_tuning_batch(study.system, batch)
    before = study.seeds_for(batch).predict(frozen)
    assert not np.allclose(before, study.seeds.predict(frozen))  # not the T_0 prediction
    again = pickle.loads(pickle.dumps(study))
    np.testing.assert_array_equal(again.seeds_for(batch).predict(frozen), before)
