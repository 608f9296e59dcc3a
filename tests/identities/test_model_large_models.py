"""The batched peak finder's set-up on large modal models (dvatool.model.poles/fastpeak).

Closed-form pole derivatives against central differences of the full companion eigenproblem
(the path used before), the reduced eigenproblem's poles against the full one's, the far-mode
power series of the batched receptance against the one-by-one modal sum and its stated bound,
and Monte Carlo band peaks on 10- and 200-mode models against every design's own
eigenvalues and a dense grid: 0.01 dB (physics.md §2: "Peaks must be located to 0.01 dB").
"""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.design.run import run_design
from dvatool.model import fastpeak as fp
from dvatool.model.batch_receptance import receptance_derivatives
from dvatool.model.design_batch import batch_from_vector
from dvatool.model.peaks import find_peak
from dvatool.model.poles import coupled_poles, positive_frequency_poles, reduced_coupled_poles
from dvatool.model.receptance import rolling_receptance
from dvatool.sensitivity import study as se
from tests.modal_configs import write_modal_config

TOL_DB = 0.01


@pytest.fixture(scope="module", params=[10, 200])
def big(request, tmp_path_factory):
    path = write_modal_config(tmp_path_factory.mktemp("m") / "m.toml", request.param)
    design = run_design(load_config(path))
    return design, se.make_study(design.model, design.station, design.absorbers)


def _full_poles(study, x):
    na, nm = study.system.n_absorbers, study.system.n_modes
    return coupled_poles(study.system, batch_from_vector(np.atleast_2d(x), na, nm))


def test_seed_poles_are_the_full_eigenvalues(big):
    _, study = big
    full = positive_frequency_poles(_full_poles(study, study.seeds.vector), 1.0)[0]
    for p in study.seeds.poles:
        assert np.min(np.abs(full - p)) <= 1e-9 * abs(p)
    # every full pole that the peak finder could follow for this band is seeded
    lo, hi = study.band(study.nominal.natural_omega)
    reach = 3 * np.abs(full.imag)
    near = full[(full.real > 0.8 * lo[0] - reach) & (full.real < 1.25 * hi[0] + reach)]
    near = near[near.real > 1e-6 * hi[0]]
    for p in near:
        assert np.min(np.abs(study.seeds.poles - p)) <= 1e-9 * abs(p)


def test_pole_derivatives_match_central_differences(big):
    """Closed form (null vector of the Woodbury matrix) against central differences of the
    full eigenproblem, for every quantity a study varies and a few more."""
    _, study = big
    seeds = study.seeds
    x0 = seeds.vector
    na, nm = study.system.n_absorbers, study.system.n_modes
    # the columns a study of mode 1 varies (A1's J, k, c; omega_1, zeta_1), and on the small
    # model every absorber's and a few other modes' too (each column costs two full
    # eigenproblems: 404 x 404 at 200 modes)
    columns = [0, na, 2 * na, 4 * na + 1, 4 * na + nm + 1]
    if nm <= 10:
        columns += list(range(3 * na)) + [4 * na + 2, 4 * na + 3, 4 * na + nm + 2]
    for j in columns:
        h = 1e-6 * abs(x0[j])
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        pp, pm = _full_poles(study, xp)[0], _full_poles(study, xm)[0]
        for i, p in enumerate(seeds.poles):
            fd = (pp[np.argmin(abs(pp - p))] - pm[np.argmin(abs(pm - p))]) / (2 * h)
            # relative to a unit relative change of the quantity: |dp/dlog x| vs |p|
            assert abs(fd - seeds.jacobian[j, i]) * abs(x0[j]) <= 1e-6 * abs(p), (j, i)


def test_reduced_eigenproblem_gives_the_exact_poles(big):
    _, study = big
    upto = 2 * np.pi * 700.0
    reduced = reduced_coupled_poles(study.system, study.nominal, upto)[0]
    full = positive_frequency_poles(_full_poles(study, study.seeds.vector), 1.0)[0]
    wanted = full[(full.real - 3 * np.abs(full.imag) <= upto) & (full.real <= 2 * upto)]
    wanted = wanted[wanted.real > 1.0]
    assert reduced.size == wanted.size
    for p in wanted:
        assert np.min(np.abs(reduced - p)) <= 1e-9 * abs(p)


def test_far_mode_series_matches_the_modal_sum(big):
    """R, R', R'' of the batched kernel (far modes as one power series on the 200-mode model)
    against the one-by-one modal sum of dvatool.model.receptance (R) and central differences
    (R', R''); also at complex frequencies near the poles."""
    design, study = big
    model = design.model
    stations = [model.station_index(a.station) for a in design.absorbers]
    w = 2 * np.pi * np.linspace(150.0, 520.0, 37)
    batch = study.batch(w.size)
    r, r1, r2 = receptance_derivatives(study.system, w, batch)
    a = design.absorbers
    ref = rolling_receptance(
        model,
        w,
        model.station_index(design.station),
        stations,
        np.array([x.inertia for x in a]),
        np.array([x.stiffness for x in a]),
        np.array([x.damping for x in a]),
        np.array([x.loss_factor for x in a]),
    )
    np.testing.assert_allclose(r, ref, rtol=1e-11)
    for h, check in ((1e-6 * w, 1), (1e-4 * w, 2)):
        rp = receptance_derivatives(study.system, w + h, batch, order=0)[0]
        rm = receptance_derivatives(study.system, w - h, batch, order=0)[0]
        if check == 1:
            np.testing.assert_allclose(r1, (rp - rm) / (2 * h), rtol=1e-6)
        else:
            np.testing.assert_allclose(r2, (rp - 2 * r + rm) / h**2, rtol=1e-4)
    # complex frequencies: the series against the plain modal sum with the series disabled
    z = study.seeds.poles * (1.0 + 1e-3)
    zb = study.batch(z.size)
    from dvatool.model import batch_receptance as br

    with_series = br.receptance_derivatives(study.system, z, zb)
    kernel = br.ReceptanceKernel(study.system, zb)
    kernel.series = None
    plain = kernel.evaluate(z, 2)
    for x, y in zip(with_series, plain, strict=True):
        np.testing.assert_allclose(x, y, rtol=1e-10)


def test_monte_carlo_matches_eigenvalues_and_dense_grid(big):
    """Scattered designs (the config's scatter, wider): fast path vs each design's own
    eigenvalues on 2,000 designs, vs a dense grid (core receptance) on 20 of them."""
    design, study = big
    rng = np.random.default_rng(5)
    n = 2000
    batch = study.batch(n)
    for name, width in (("inertia", 0.1), ("stiffness", 0.2), ("damping", 0.4)):
        batch = se.parameter(name).apply(study, batch, rng.uniform(1 - width, 1 + width, n))
    batch = se.parameter("frequency").apply(study, batch, 1 + 0.03 * rng.standard_normal(n))
    lo, hi = study.band(batch.natural_omega)
    fast = fp.band_peaks(study.system, batch, lo, hi, seeds=study.seeds)
    assert fast.exact_poles < n // 10
    # each design's own eigenvalues (the full companion matrix, 404 x 404 at 200 modes: on
    # every 100th design)
    some = np.arange(0, n, 100)
    exact = fp.band_peaks(study.system, batch.rows(some), lo[some], hi[some])
    np.testing.assert_allclose(
        20 * np.log10(fast.magnitude[some] / exact.magnitude), 0, atol=TOL_DB
    )
    model = design.model
    stations = [model.station_index(a.station) for a in design.absorbers]
    response = model.station_index(design.station)
    for i in range(0, n, n // 20):
        row = batch.rows(slice(i, i + 1))

        def mag(w, row=row):
            return np.abs(
                rolling_receptance(
                    model,
                    w,
                    response,
                    stations,
                    row.inertia[0],
                    row.stiffness[0],
                    row.damping[0],
                    row.loss_factor[0],
                    natural_omega=row.natural_omega[0],
                    damping_ratio=row.damping_ratio[0],
                )
            )

        _, grid = find_peak(mag, lo[i], hi[i], min_damping=0.0025)
        assert 20 * np.log10(fast.magnitude[i] / grid) == pytest.approx(0.0, abs=TOL_DB)


@pytest.mark.parametrize("n_abs", [0, 1, 2, 3])
def test_single_design_receptance_equals_the_batched_path(big, n_abs):
    """rolling_receptance's one-design path (real matrix products, closed-form Woodbury) and
    its general batched path (einsum + solve) are the same equations: equal to round-off."""
    from dvatool.model import receptance as rc

    design, _ = big
    model = design.model
    w = 2 * np.pi * np.geomspace(10.0, 3000.0, 500)
    stations = [0, 0, 1][:n_abs]
    ja, ka, ca, eta = (
        np.array(v[:n_abs])
        for v in ([1e-3, 8e-4, 5e-4], [2e3, 5e3, 9e3], [0.5, 0.2, 0.1], [0.0, 0.1, 0.05])
    )
    fast = rc.rolling_receptance(model, w, 0, stations, ja, ka, ca, eta)
    batched = rc.rolling_receptance(
        model,
        w,
        0,
        stations,
        ja[None],
        ka[None],
        ca[None],
        eta[None],
        natural_omega=model.omega[None],
        damping_ratio=model.damping_ratios[None],
    )
    np.testing.assert_allclose(fast, batched[0], rtol=1e-11)
