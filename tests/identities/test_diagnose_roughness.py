"""The roughness spectrum of ``dvatool diagnose --roughness``: identities and a generated family.

Identities: a pure sine's power (Parseval: A^2 / 2) comes back as the peak's amplitude and as
its one-third-octave level (20 log10(A / sqrt 2 / 1 um)); the chi^2 false-alarm rule finds no
peak in plain broadband roughness in (nearly) every record; the band-spectrum form finds a band
that stands out and its harmonic.

Family: records nobody tuned the finder on (wavelength 2-40 cm, amplitude 2-50 um, broadband
level, record length, sample spacing and wavelength wander all drawn at random): the corrugation
is found within its stated resolution (+1 %), its amplitude within 15 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.diagnose.roughness import (
    BANDS_M,
    R0,
    band_spectrum,
    record_spectrum,
    unsearched_warning,
    welch_dof,
)


def broadband(rng, n, dx, rms):
    """Rail roughness with a PSD falling as 1 / nu^2 above 1 / m (the usual slope), RMS rms."""
    nu = np.fft.rfftfreq(n, dx)
    h = np.zeros_like(nu)
    h[1:] = 1.0 / np.maximum(nu[1:], 1.0)
    b = np.fft.irfft(np.fft.rfft(rng.standard_normal(n)) * h, n)
    return b * (rms / b.std())


def test_a_pure_sine_comes_back_with_its_wavelength_amplitude_and_band_level():
    dx, amp, lam = 1e-3, 10e-6, 0.1
    x = np.arange(0, 20.0, dx)
    r = amp * np.sin(2 * np.pi * x / lam) + 1e-9 * np.random.default_rng(0).standard_normal(x.size)
    s = record_spectrum(x, r)
    p = s.peaks[0]
    assert abs(p.wavelength_m / lam - 1) < p.resolution
    assert p.amplitude_m == pytest.approx(amp, rel=0.03)  # Parseval over the peak's bins
    band = int(np.argmin(abs(BANDS_M - lam)))
    assert s.band_levels_db[band] == pytest.approx(20 * np.log10(amp / np.sqrt(2) / R0), abs=0.2)
    assert p.level_db == pytest.approx(20 * np.log10(amp / np.sqrt(2) / R0), abs=0.3)


def test_broadband_roughness_alone_has_no_peak_in_nearly_every_record():
    rng = np.random.default_rng(42)
    false = 0
    for _ in range(20):
        n = int(rng.integers(8_000, 40_000))
        x = np.arange(n) * 1e-3
        s = record_spectrum(x, broadband(rng, n, 1e-3, 5e-6))
        false += len(s.peaks)
    assert false <= 1  # the rule's design: a false peak in under 1 % of records


def test_welch_dof_grows_with_the_segments():
    assert welch_dof(1) == pytest.approx(2.0)
    assert 1.8 * 10 < welch_dof(10) < 2 * 10


def test_a_harmonic_is_marked_as_the_stronger_peaks_waveform():
    rng = np.random.default_rng(3)
    x = np.arange(0, 40.0, 1e-3)
    r = broadband(rng, x.size, 1e-3, 2e-6)
    r += 20e-6 * np.sin(2 * np.pi * x / 0.12) + 5e-6 * np.sin(4 * np.pi * x / 0.12 + 0.4)
    peaks = record_spectrum(x, r).peaks
    assert len(peaks) == 2
    assert peaks[0].harmonic is None and peaks[1].harmonic == 2
    assert peaks[1].harmonic_of == pytest.approx(peaks[0].wavelength_m)


def test_a_band_spectrum_finds_the_band_that_stands_out():
    lam = BANDS_M[::-1][:22]  # 3.2 mm ... 0.4 m, increasing
    level = -10 - 15 * np.log10(0.1 / lam)  # a sloping background
    k = int(np.argmin(abs(lam - 0.063)))
    level[k] += 18.0
    s = band_spectrum(lam, level)
    assert len(s.peaks) == 1
    assert abs(s.peaks[0].wavelength_m / 0.063 - 1) < s.peaks[0].resolution
    assert s.peaks[0].amplitude_m is None
    assert any("band spectrum fixes" in w for w in s.warnings)


@pytest.mark.parametrize("seed", range(12))
def test_generated_family_finds_the_corrugation_within_its_resolution(seed):
    rng = np.random.default_rng(1000 + seed)
    dx = float(rng.uniform(0.5e-3, 2e-3))
    lam = float(np.exp(rng.uniform(np.log(0.02), np.log(0.4))))
    length = float(rng.uniform(60.0, 120.0)) * lam + 5.0
    amp = float(np.exp(rng.uniform(np.log(2e-6), np.log(50e-6))))
    x = np.arange(0, length, dx)
    wander = np.cumsum(rng.standard_normal(x.size)) * float(rng.uniform(0, 0.002))
    r = broadband(rng, x.size, dx, amp * float(rng.uniform(0.05, 0.3)))
    r += amp * np.sin(2 * np.pi * x / lam + wander)
    s = record_spectrum(x, r)
    assert s.peaks, f"no peak for lambda={lam:.4g} m, A={amp:.3g} m, L={length:.3g} m"
    p = s.peaks[0]
    assert abs(p.wavelength_m / lam - 1) <= p.resolution + 0.01, (p.wavelength_m, lam)
    assert p.amplitude_m == pytest.approx(amp, rel=0.15)


def test_a_short_record_finds_the_rutting_near_its_longest_searched_wavelength():
    """8 m of record (the first trial lost 0.1675 m and the stronger of two lines here)."""
    rng = np.random.default_rng(17)
    x = np.arange(0, 8.0, 1e-3)
    r = broadband(rng, x.size, 1e-3, 3e-6) + 20e-6 * np.sin(2 * np.pi * x / 0.1675)
    s = record_spectrum(x, r)
    assert s.wavelength_range_m[1] > 0.3
    assert abs(s.peaks[0].wavelength_m / 0.1675 - 1) < s.peaks[0].resolution
    assert s.peaks[0].amplitude_m == pytest.approx(20e-6, rel=0.05)
    # up to 0.5 m (where no mechanism sets the limit) needs 12 m; up to 0.3 m, 8 m does
    assert "a record of 12 m or longer searches up to 0.5 m" in unsearched_warning(s, 0.5)
    assert unsearched_warning(s, 0.3) is None


def test_two_lines_8_percent_apart_are_two_peaks_with_their_own_power():
    rng = np.random.default_rng(15)
    x = np.arange(0, 30.0, 1e-3)
    r = broadband(rng, x.size, 1e-3, 3e-6)
    r += 10e-6 * np.sin(2 * np.pi * x / 0.120) + 10e-6 * np.sin(2 * np.pi * x / 0.110 + 1.0)
    peaks = sorted(record_spectrum(x, r).peaks, key=lambda p: p.wavelength_m)
    assert [round(p.wavelength_m, 3) for p in peaks] == [0.110, 0.120]
    assert [p.amplitude_m for p in peaks] == pytest.approx([10e-6, 10e-6], rel=0.05)


def test_a_long_wave_undulation_is_not_a_unit_slip_and_encoder_noise_passes():
    rng = np.random.default_rng(18)
    x = np.arange(0, 30.0, 1e-3)
    r = broadband(rng, x.size, 1e-3, 3e-6) + 15e-6 * np.sin(2 * np.pi * x / 0.12)
    r += 1.5e-3 * np.sin(2 * np.pi * x / 10.0)  # a 10 m undulation, 1.5 mm: not roughness
    jittered = x + 2e-6 * rng.standard_normal(x.size)
    s = record_spectrum(jittered, r)
    assert s.slips == []
    assert s.rms_m < 1e-4
    assert s.peaks[0].amplitude_m == pytest.approx(15e-6, rel=0.05)
