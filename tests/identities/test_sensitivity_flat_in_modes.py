"""The Monte Carlo path whose cost does not grow with the mode count against the full one.

The fast path (issue 29): a study's batch holds the host's modal data as read-only views of the
nominal row, a host parameter builds only the array it scatters, and the modes every design
shares, far from the frequencies of a call, are summed as one power series around the centre
of those frequencies (``dvatool.model.batch_receptance._FarModes``). The full path: the same
designs with every host array a plain (n, n_modes) copy (its varying columns unknown) and every
mode summed one by one (the series off). Both must give the same receptance, its derivatives
and the same Monte Carlo figures, on a family of generated hosts: several mode counts, extra
modes far above the band or crowded just above it, the host scattered or not, and a ring on a
21-mode shaft line. Tolerances: R to 1e-11 relative (the series is exact to 1e-13 of the far
modes' static residual), the attenuations to 1e-4 dB (seen: 3e-12 dB; the peak finder stops
within ~1e-5 of log|R|^2 of a maximum; physics.md §2 asks for 0.01 dB). And, with Hypothesis,
the series against the plain modal sum within the truncation bound its docstring states.
"""

from __future__ import annotations

import functools
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dvatool.config import load_config, parse_config
from dvatool.design.run import run_design
from dvatool.materials.models import shipped_library
from dvatool.model import batch_receptance as br
from dvatool.model.design_batch import DesignBatch, PeakSystem
from dvatool.model.wheelset import TWO_PI
from dvatool.ring.mounted import RingSpring
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se
from tests.modal_configs import BENCH_MODES, TAIL

METRO = Path(__file__).resolve().parents[2] / "configs" / "metro_wheelset_ring.toml"
N = 600  # designs per case
TOL_DB = 1e-4

SCATTERS = {
    "host frequency": {"frequency": {"normal": 0.02}, "stiffness": {"uniform": 0.1}},
    "host damping": {"host_damping": {"uniform": 0.3}, "damping": {"uniform": 0.2}},
    "absorbers only": {"inertia": {"normal": 0.02}, "stiffness": {"uniform": 0.1}},
}


def _host(extra_hz: list[float]) -> dict:
    """The bench host (tests/modal_configs.py) with extra torsion modes at ``extra_hz``."""
    modes = [
        {
            "frequency": f,
            "damping_ratio": z,
            "modal_inertia": mu,
            "shape": dict(zip(("wheel_left", "gear", "wheel_right"), shape, strict=True)),
        }
        for f, z, mu, shape in BENCH_MODES
    ]
    for i, f in enumerate(extra_hz):
        s = (-1.0) ** i
        modes.append(
            {
                "frequency": f,
                "damping_ratio": 0.005 + 0.002 * (i % 3),
                "modal_inertia": 20.0 / f,
                "shape": {
                    "wheel_left": s * 0.6,
                    "gear": -s * 0.3 * ((i % 5) / 4.0 - 0.5),
                    "wheel_right": s * 0.5 * (1 if i % 2 else -1),
                },
            }
        )
    return modes


HOSTS = {
    "4 modes": [1000.0],
    "8 modes": [1000.0 * 1.03**i for i in range(5)],
    "9 modes": [1000.0 * 1.03**i for i in range(6)],
    "30 modes": [1000.0 * 1.03**i for i in range(27)],
    "30 modes, crowded above the band": [480.0 * 1.02**i for i in range(27)],
}


@functools.cache
def _modal_study_of(host: str):
    """The study of a generated modal config (the host :data:`HOSTS` ``[host]`` with the
    absorbers A1, A2 of tests/modal_configs.py), set up once per host."""
    tail = tomllib.loads(TAIL)
    raw = {
        "name": "generated",
        "wheelset": {
            "rolling_radius": 0.115,
            "response_station": "wheel_left",
            "modes": _host(HOSTS[host]),
        },
        "absorbers": tail["absorbers"],
    }
    design = run_design(parse_config(raw))
    return se.make_study(design.model, design.station, design.absorbers)


def _modal_study(host: str, scatter: dict):
    """The study of :func:`_modal_study_of` and the distributions of ``scatter`` (the entries
    of a ``[sensitivity.scatter]`` table)."""
    distributions = [
        se.distribution(se.PARAMETERS[name], **entry) for name, entry in scatter.items()
    ]
    return _modal_study_of(host), distributions


def _ring_study():
    """metro_wheelset_ring.toml (21-mode shaft line) with A1 a natural-rubber-50 ring tuned
    where A1 is (as tests/identities/test_ring_fastpeak.py)."""
    result = run_design(load_config(METRO))
    a1, a2 = result.absorbers
    material = shipped_library()["natural-rubber-50"]
    w_a = TWO_PI * a1.tuned_frequency_hz
    g = complex(material.complex_modulus(a1.tuned_frequency_hz, 20.0))
    k = a1.inertia * w_a**2
    ring = a1.with_parameters(stiffness=k, damping=k * g.imag / g.real / w_a, loss_factor=0.0)
    springs = [RingSpring(material, w_a, g.real, g.imag), None]
    study = se.make_study(
        result.model, result.station, [ring, a2], mode=1, springs=springs, temperature=20.0
    )
    scatter = [
        se.distribution(se.PARAMETERS["temperature"], uniform=(-25.0, 45.0)),
        se.distribution(se.PARAMETERS["stiffness"], uniform=0.1),
        se.distribution(se.PARAMETERS["frequency"], normal=0.02),
    ]
    return study, scatter


def _designs(study, distributions, n: int, seed: int):
    """n scattered designs as the Monte Carlo draws them (the fast path's batch)."""
    rng = np.random.default_rng(seed)
    batch = study.batch(n)
    for d in distributions:
        per_absorber = d.parameter.name in ("inertia", "stiffness", "damping")
        shape = (n, len(study.perturbed)) if per_absorber else (n,)
        batch = d.parameter.apply(study, batch, d.sample(rng, shape))
    return batch


def _full(batch):
    """The same designs with every host array a plain copy (its varying columns unknown)."""
    return replace(
        batch,
        natural_omega=np.array(batch.natural_omega),
        damping_ratio=np.array(batch.damping_ratio),
    )


def _compare(study, distributions, monkeypatch, *, series_expected: bool):
    batch = _designs(study, distributions, N, seed=11)
    # the receptance and its derivatives at real and complex frequencies in the band
    lo, hi = study.band(batch.natural_omega)
    rng = np.random.default_rng(3)
    w = rng.uniform(lo, hi)
    fast_kernel = br.ReceptanceKernel(study.system, batch)
    used = fast_kernel.series is not None and (
        fast_kernel.series.add({p: [0.0] * 3 for p in fast_kernel.pairs}, w, 2) is not None
    )
    assert used == series_expected
    full_kernel = br.ReceptanceKernel(study.system, _full(batch))
    full_kernel.series = None
    for x in (w, w * (1.0 + 0.01j)):
        if study.system.has_rings and np.iscomplexobj(x):
            continue  # a ring spring is known on the real axis only
        for i, (a, b) in enumerate(
            zip(fast_kernel.evaluate(x, 2), full_kernel.evaluate(x, 2), strict=True)
        ):
            rtol = (1e-11, 1e-9, 1e-7)[i]
            scale = np.max(np.abs(b))
            np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * 1e-3 * scale)
    # the Monte Carlo figures design by design
    fast = sr.evaluate(study, batch)
    with monkeypatch.context() as m:
        m.setattr(br._FarModes, "of", classmethod(lambda cls, *args: None))
        full = sr.evaluate(study, _full(batch))
    for name in ("peak_attenuation_db", "resonance_attenuation_db"):
        diff = np.abs(getattr(fast, name) - getattr(full, name))
        assert np.max(diff) < TOL_DB, (name, float(np.max(diff)))
    np.testing.assert_allclose(fast.peak_frequency_hz, full.peak_frequency_hz, rtol=1e-5)
    np.testing.assert_allclose(fast.resonance_frequency_hz, full.resonance_frequency_hz, rtol=1e-9)


@pytest.mark.parametrize("host", list(HOSTS))
@pytest.mark.parametrize("scatter", list(SCATTERS))
def test_generated_hosts_give_the_full_paths_figures(host, scatter, monkeypatch):
    study, distributions = _modal_study(host, SCATTERS[scatter])
    # the far modes: up to 5 are summed one by one, 6 or more as a series (SERIES_MIN_MODES)
    _compare(study, distributions, monkeypatch, series_expected=len(HOSTS[host]) >= 6)


def test_ring_on_a_shaft_line_gives_the_full_paths_figures(monkeypatch):
    study, distributions = _ring_study()
    assert study.model.n_modes > 20
    _compare(study, distributions, monkeypatch, series_expected=True)


def test_the_series_leaves_the_modes_near_the_band_alone():
    """On the crowded host only the modes far enough from the call's frequencies enter: those
    just above the band are summed one by one, whatever the model size."""
    study, distributions = _modal_study("30 modes, crowded above the band", {})
    batch = study.batch(50)
    lo, hi = study.band(batch.natural_omega)
    kernel = br.ReceptanceKernel(study.system, batch)
    w = np.linspace(lo[0], hi[0], 50)
    left = kernel.series.add({p: [0.0] * 3 for p in kernel.pairs}, w, 0)
    c, r = 0.5 * (w[0] + w[-1]), 0.5 * (w[-1] - w[0])
    wk = study.model.omega
    alone = set(int(k) for k in left)
    far = [k for k in range(wk.size) if 3.0 * r < abs(wk[k] - c) and wk[k] < 1.8 * abs(wk[k] - c)]
    near = [k for k in range(wk.size) if abs(wk[k] - c) < 2.5 * r]
    assert len(far) >= 15 and len(near) >= 3  # mode 2, the 480 Hz mode, the rigid body
    assert not alone & set(far)  # far: in the series
    assert set(near) <= alone  # near: one by one


def test_a_study_batch_holds_no_host_array_per_design():
    """study.batch(n): the host's modal data are zero-stride views; a frequency scatter builds
    the natural frequencies only (the damping ratios stay a view)."""
    study, distributions = _modal_study("30 modes", SCATTERS["host frequency"])
    batch = study.batch(1000)
    for values in (batch.natural_omega, batch.damping_ratio):
        assert values.shape == (1000, study.model.n_modes)
        assert values.strides[0] == 0 and not values.flags.writeable
    scattered = _designs(study, distributions, 1000, seed=1)
    assert scattered.natural_omega.strides[0] != 0
    assert scattered.damping_ratio.strides[0] == 0
    k = study.mode_position
    assert np.all(
        np.delete(scattered.natural_omega, k, axis=1) == study.model.omega[np.arange(30) != k]
    )


def _modal_terms(w, wk, zk, mu, phi2):
    """phi_k^2 q_k and its first two omega-derivatives, mode by mode (n, m), in closed form:
    ``q = 1 / D``, ``D = mu (omega_k^2 - omega^2 + 2 j zeta omega_k omega)`` (physics.md §1),
    ``q' = -D' / D^2``, ``q'' = (2 D'^2 - D D'') / D^3``."""
    w = np.asarray(w)[:, None]
    d = mu * (wk**2 - w**2 + 2j * zk * wk * w)
    d1 = mu * (-2.0 * w + 2j * zk * wk)
    d2 = -2.0 * mu
    return [phi2 / d, -phi2 * d1 / d**2, phi2 * (2.0 * d1**2 - d * d2) / d**3]


@settings(max_examples=40, deadline=None)
@given(
    n_far=st.integers(6, 40),
    seed=st.integers(0, 2**31 - 1),
    zeta_max=st.sampled_from([0.0, 0.01, 0.2, 0.5]),
    width=st.floats(0.0, 0.3),
    imag=st.sampled_from([0.0, 0.05]),
    below=st.booleans(),
)
def test_far_mode_series_is_within_its_stated_bound(n_far, seed, zeta_max, width, imag, below):
    """The series of the modes that enter it against their one-by-one sum: R, R', R'' off by at
    most 1e-13 of the entering modes' static residual sum |phi^2| / (mu omega_k^(2+i)) (its
    docstring's bound), plus the round-off of the plain sum; undamped to zeta = 0.5 modes,
    far above and (``below``) far below the frequencies, real and complex frequencies."""
    rng = np.random.default_rng(seed)
    centre = 2 * np.pi * 300.0
    radius = width * centre
    near = np.array([0.5, 1.2]) * centre  # near the frequencies: one by one or not
    far_hi = centre * np.exp(rng.uniform(np.log(2.2), np.log(40.0), n_far))
    far_lo = centre * rng.uniform(0.02, 0.2, n_far // 3) if below else np.zeros(0)
    wk = np.concatenate([[0.0], near, far_hi, far_lo])
    m = wk.size
    zk = np.where(wk > 0, rng.uniform(0.0, zeta_max, m), 0.0)
    mu = rng.uniform(0.01, 1.0, m)
    phi = rng.uniform(-1.0, 1.0, (m, 1))
    phi[0] = 1.0
    system = PeakSystem(shapes=phi, modal_inertias=mu, rolling_radius=1.0)
    n = 64
    w = centre + rng.uniform(-radius, radius, n) + 1j * imag * centre * rng.uniform(0, 1, n)
    if imag == 0.0:
        w = w.real
    empty = np.zeros((n, 0))
    batch = DesignBatch(empty, empty, empty, empty, np.tile(wk, (n, 1)), np.tile(zk, (n, 1)))
    kernel = br.ReceptanceKernel(system, batch)
    assert kernel.series is not None
    left = kernel.series.add({(0, 0): [0.0] * 3}, w, 2)
    assert left is not None  # the far modes are far enough to enter
    entered = np.setdiff1d(np.arange(m), left)
    assert np.all(wk[entered] > 0) and np.isin(np.arange(3, 3 + n_far), entered).all()
    got = kernel.host(w, 2)[(0, 0)]
    terms = _modal_terms(w, wk[1:], zk[1:], mu[1:], phi[1:, 0] ** 2)
    rigid = [-1.0 / (mu[0] * w**2), 2.0 / (mu[0] * w**3), -6.0 / (mu[0] * w**4)]
    # round-off of the plain sum: each term to its denominator's condition (an undamped mode
    # close to a frequency cancels in omega_k^2 - omega^2)
    v = w[:, None]
    den = np.abs(wk[1:] ** 2 - v**2 + 2j * zk[1:] * wk[1:] * v)
    cond = 3.0 * (wk[1:] ** 2 + np.abs(v) ** 2) / den
    for i in range(3):
        want = terms[i].sum(axis=1) + rigid[i]
        static = np.sum(phi[entered, 0] ** 2 / (mu[entered] * wk[entered] ** (2 + i)))
        roundoff = 1e-13 * ((np.abs(terms[i]) * cond).sum(axis=1) + np.abs(rigid[i]))
        assert np.all(np.abs(got[i] - want) <= 1e-13 * static + roundoff), i
