"""The ring's fast paths give the values of the plain ones: the elastomer's G*(f, T) in real
arithmetic (:func:`dvatool.ring.mounted.modulus_parts`) against
:meth:`dvatool.materials.models.Material.complex_modulus`, the tuning at many geometry factors
at once against one at a time, the zooming peak refinement against golden section, and the
worst case over temperature with every minimum refined together against one after the other."""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.materials.models import shipped_library
from dvatool.model.peaks import golden_section_max
from dvatool.model.wheelset import TWO_PI
from dvatool.ring import worstcase
from dvatool.ring.mounted import modulus_parts, tuned_frequencies_hz
from dvatool.ring.receptance import zoom_max
from dvatool.ring.records import WorstCase

ELASTOMERS = [n for n, m in shipped_library().materials.items() if m.kind == "elastomer"]


@pytest.mark.parametrize("name", ELASTOMERS)
def test_modulus_parts_are_the_complex_modulus(name):
    material = shipped_library()[name]
    rng = np.random.default_rng(1)
    omega = TWO_PI * 10.0 ** rng.uniform(0.0, 4.0, 500)  # 1 Hz - 10 kHz
    temperature = rng.uniform(-25.0, 50.0, 500)
    g = material.complex_modulus(omega / TWO_PI, temperature)
    storage, loss = modulus_parts(material, omega, temperature)
    np.testing.assert_allclose(storage, g.real, rtol=1e-13, atol=0.0)
    np.testing.assert_allclose(loss, g.imag, rtol=1e-13, atol=0.0)
    # broadcast: frequencies against one temperature, and one frequency against many
    s1, l1 = modulus_parts(material, omega[:, None], temperature[None, :5])
    np.testing.assert_allclose(s1[:, 3], modulus_parts(material, omega, temperature[3])[0])
    assert s1.shape == l1.shape == (500, 5)
    s0, _ = modulus_parts(material, float(omega[0]), temperature)
    np.testing.assert_allclose(s0, material.storage_modulus(omega[0] / TWO_PI, temperature))


def test_modulus_parts_take_the_complex_path_where_the_real_form_cannot_be_used():
    material = shipped_library()["natural-rubber-50"]
    omega = np.array([0.0, 100.0, -50.0])  # omega <= 0: complex_modulus' own values
    with np.errstate(all="ignore"):
        g = material.complex_modulus(omega / TWO_PI, 20.0)
        storage, loss = modulus_parts(material, omega, 20.0)
    np.testing.assert_array_equal(storage, g.real)
    np.testing.assert_array_equal(loss, g.imag)


def test_tunings_of_many_rings_at_once_are_each_rings_own():
    material = shipped_library()["butyl-60"]
    g = np.array([2e-4, 1.4e-3, 5e-3])
    temps = np.array([-20.0, 0.0, 20.0, 50.0])
    inertia = 0.002
    together = tuned_frequencies_hz(g[:, None], inertia, material, temps[None, :])
    for i, gi in enumerate(g):
        np.testing.assert_array_equal(
            together[i], tuned_frequencies_hz(gi, inertia, material, temps)
        )
    w = TWO_PI * together
    k = g[:, None] * material.storage_modulus(together, temps[None, :])
    np.testing.assert_allclose(k, inertia * w**2, rtol=1e-12)  # g G'(f_a, T) = J omega_a^2


def test_zoom_refinement_finds_golden_sections_maximum():
    """Resonance peaks |1 / (1 - x^2 + 2 j zeta x)| of many damping ratios, each bracketed by
    two points of a log grid: the zooming grids reach golden section's maximum (xtol 1e-11)."""
    zeta = np.array([0.004, 0.02, 0.1, 0.3])
    peak = np.sqrt(1.0 - 2.0 * zeta**2)  # where |H| is largest

    def magnitude(w, z):
        return np.abs(1.0 / (1.0 - w * w + 2j * z * w))

    lo, hi = np.log(peak) - 0.013, np.log(peak) + 0.007
    calls = []

    def zoomed(w):
        calls.append(w.size)
        return magnitude(w, np.repeat(zeta, w.size // zeta.size))

    x_zoom, v_zoom = zoom_max(zoomed, lo, hi)
    x_gold, v_gold = golden_section_max(lambda w: magnitude(w, zeta), lo, hi)
    np.testing.assert_allclose(v_zoom, v_gold, rtol=1e-14)
    np.testing.assert_allclose(np.exp(x_zoom), peak, rtol=1e-6)
    np.testing.assert_allclose(v_zoom, 1.0 / (2.0 * zeta * np.sqrt(1.0 - zeta**2)), rtol=1e-13)
    assert len(calls) <= 12  # golden section: about 40


def _one_after_the_other(sampled, bounds, samples, within_db=1.0):
    """continuous_worst as it was written first: each minimum zoomed in turn, each grid its
    own call."""
    lo, hi = bounds
    t = np.array(sorted({lo, hi, *map(float, samples)}))
    v, scales = sampled(t)
    best = int(np.argmin(v))
    worst = WorstCase(float(v[best]), float(t[best]), float(scales[best]))
    n = t.size
    padded = np.concatenate([[np.inf], v, [np.inf]])
    local = [i for i in range(n) if padded[i + 1] <= padded[i] and padded[i + 1] <= padded[i + 2]]
    for i in local:
        if v[i] > worst.attenuation_db + within_db:
            continue
        a, b = float(t[max(i - 1, 0)]), float(t[min(i + 1, n - 1)])
        while b - a > worstcase.WORST_XTOL:
            grid = np.linspace(a, b, worstcase.ZOOM_POINTS)
            gv, gs = sampled(grid)
            k = int(np.argmin(gv))
            if gv[k] < worst.attenuation_db:
                worst = WorstCase(float(gv[k]), float(grid[k]), float(gs[k]))
            a, b = float(grid[max(k - 1, 0)]), float(grid[min(k + 1, grid.size - 1)])
    return worst


@pytest.mark.parametrize(
    "curve",
    [
        # two minima, the lower between samples near the low end; a third 1.5 dB above
        lambda t: 5.0 + 0.01 * (t + 17.3) ** 2 * (t < 10) + 0.02 * (t - 41.7) ** 2 * (t >= 10),
        lambda t: 4.0 + np.cos(t / 6.0) + 0.002 * t,
        lambda t: 3.0 + 0.001 * (t - 50.0) ** 2,  # at the high end
    ],
)
def test_worst_case_with_every_minimum_refined_together(curve):
    def sampled(t):
        t = np.asarray(t, dtype=float)
        return curve(t), np.where(t > 0, 1.0, 0.95)

    samples = list(np.linspace(-20.0, 50.0, 7)) + [20.0]
    together = worstcase.continuous_worst(sampled, (-20.0, 50.0), samples)
    alone = _one_after_the_other(sampled, (-20.0, 50.0), samples)
    assert together.attenuation_db == alone.attenuation_db
    assert together.temperature == alone.temperature
    assert together.frequency_scale == alone.frequency_scale
