"""Worst-case ring tuning over temperature (docs/ring.md): identities and limits.

The reported worst case must be the minimum over the continuous range (checked on a dense
grid), never below the design-temperature ring's, equal to the material optimum for a material
without temperature dependence, and N rings of one material must do at least as well as one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config, parse_config
from dvatool.io.toml import read_toml
from dvatool.materials.models import material_library
from dvatool.ring.geometry import RingConstraints, half_rings_inertia, layer_compliance_factor
from dvatool.ring.run import run_rings
from dvatool.ring.sizing import (
    fitting_scale_range,
    largest_inertia,
    smallest_width,
)

ROOT = Path(__file__).resolve().parents[2]
RING = ROOT / "configs" / "ltn_inrets_bench_ring.toml"
CONS = RingConstraints(0.02, 0.06, 0.04, 0.0005, 0.006)


@pytest.fixture(scope="module")
def bench():
    config = load_config(RING)
    return run_rings(config, material_library(config), str(RING))


def _dense_minimum(result, design, points=201):
    lo, hi = design.spec.temperature_range
    temps = np.linspace(lo, hi, points)
    from dvatool.ring.receptance import band_peaks

    mode = design.absorber.mode
    p0 = band_peaks(result.model, result.station, mode, (), [design.spec.temperature])[1][0]
    p1 = band_peaks(result.model, result.station, mode, result.mounted, temps)[1]
    att = 20 * np.log10(p0 / p1)
    return float(att.min()), float(temps[np.argmin(att)])


def test_reported_worst_case_is_the_dense_grid_minimum(bench):
    d = bench.designs[0]
    assert d.tuning == "worst-case"  # the default with a temperature_range
    dense, _ = _dense_minimum(bench, d)
    assert d.worst_case.attenuation_db == pytest.approx(dense, abs=0.05)
    assert d.worst_case.attenuation_db <= dense + 1e-9  # continuous: never above a sample


def test_worst_case_beats_the_design_temperature_ring(bench):
    d = bench.designs[0]
    dt = d.design_temperature_tuning
    assert dt is not None and dt.tuning == "material-optimum"
    assert d.worst_case.attenuation_db >= dt.worst.attenuation_db
    # and costs at the design temperature, where the material optimum is best
    assert dt.attenuation_db >= d.attenuation_db


def _constant_material_bench(tuning, count=1, temperature_range=(-20.0, 50.0)):
    data = read_toml(RING)
    data["materials"] = {
        "flat": {"kind": "elastomer", "density": 1100.0, "shear_modulus": 2.0e6,
                 "loss_factor": 0.3}
    }  # fmt: skip
    ring = data["absorbers"][0]["ring"]
    ring.update(material="flat", tuning=tuning, count=count)
    if temperature_range is None:
        ring.pop("temperature_range")
    else:
        ring["temperature_range"] = list(temperature_range)
    config = parse_config(data, "flat")
    return run_rings(config, material_library(config), "flat")


def test_constant_material_worst_case_equals_material_optimum():
    wc = _constant_material_bench("worst-case").designs[0]
    mo = _constant_material_bench("material-optimum").designs[0]
    assert wc.worst_case.attenuation_db == pytest.approx(mo.attenuation_db, abs=1e-6)
    assert wc.attenuation_db == pytest.approx(mo.attenuation_db, abs=1e-6)


def test_two_rings_do_at_least_as_well_as_one():
    one = _constant_material_bench("worst-case", 1, None).designs[0]
    two = _constant_material_bench("worst-case", 2, None).designs[0]
    assert len(two.parts) == 2
    assert two.worst_case.attenuation_db >= one.worst_case.attenuation_db - 1e-6
    assert two.single_ring_worst_db == pytest.approx(one.worst_case.attenuation_db, abs=1e-6)
    assert sum(p.ring.geometry.width for p in two.parts) <= 0.04 * (1 + 1e-9)
    assert sum(p.ring.inertia for p in two.parts) == pytest.approx(one.ring.inertia, rel=1e-6)


def test_largest_inertia_is_the_widest_thinnest_ring_and_grows_with_g():
    g_max = 4 * np.pi * 0.04 / layer_compliance_factor(0.02, 0.0005)
    g = np.geomspace(1e-3 * g_max, g_max, 50)
    j = largest_inertia(g, 7850.0, CONS)
    assert np.all(np.diff(j) >= -1e-15)
    assert largest_inertia(g_max * 1.01, 7850.0, CONS) == 0.0  # beyond it nothing fits
    j_max = half_rings_inertia(7850.0, 0.04, 0.0205, 0.06)
    assert largest_inertia(g_max, 7850.0, CONS) == pytest.approx(j_max, rel=1e-9)


def test_fitting_range_and_smallest_width_agree():
    lo, hi = fitting_scale_range(2.0e-3, 7850.0, CONS)
    assert largest_inertia(lo, 7850.0, CONS) >= 2.0e-3
    assert largest_inertia(lo * (1 - 1e-3), 7850.0, CONS) < 2.0e-3
    assert smallest_width(2.0e-3, lo, 7850.0, CONS) <= 0.04 * (1 + 1e-6)
    assert smallest_width(2.0e-3, hi, 7850.0, CONS) == pytest.approx(0.04, rel=1e-9)
    assert fitting_scale_range(1.0, 7850.0, CONS) is None  # a 1 kg m^2 ring does not fit


def test_a_ring_split_in_two_halves_is_the_same_absorber(bench):
    """The start (and the fallback) of the N-ring search from the best N - 1 rings: one ring
    split into two of half its inertia and geometry factor has the same attenuation at every
    temperature and the same total width, so N rings are never worse than N - 1."""
    from dvatool.ring.records import RingPart
    from dvatool.ring.worstcase import WorstCaseProblem, split_ring

    d = bench.designs[0]
    a = d.ideal
    others = [m for m in bench.mounted if m.absorber.name != a.name]
    problem = WorstCaseProblem(
        bench.model, bench.station, a, others, d.spec.temperature_range, d.spec.temperature
    )
    one = (RingPart(d.ring.material, d.ring.inertia, d.ring.geometry.geometry_factor),)
    two = split_ring(one)
    three = split_ring(two)
    assert len(two) == 2 and len(three) == 3
    temps = [-20.0, 5.0, 50.0]
    att1 = problem.attenuations_with(problem.mounted(one), temps)[0]
    for parts in (two, three):
        att = problem.attenuations_with(problem.mounted(parts), temps)[0]
        assert np.max(np.abs(att - att1)) < 1e-9
        widths = smallest_width(
            np.array([p.inertia for p in parts]),
            np.array([p.geometry_factor for p in parts]),
            7850.0,
            CONS,
        )
        assert np.sum(widths) == pytest.approx(
            smallest_width(d.ring.inertia, d.ring.geometry.geometry_factor, 7850.0, CONS),
            rel=1e-9,
        )


def test_two_stations_worst_case_is_the_worst_of_both():
    """With response_station = [wheel_right, wheel_left] (A1's ring at the left wheel, so the
    stations see it differently) the worst-case search, its reported worst case and the
    temperature sweep all take the worst of both stations: the worst case is the 201-point
    dense minimum over both (0.05 dB) and never above the sweep's smallest value (it was
    0.27 dB above it when the search looked at the first station only)."""
    from dvatool.ring.receptance import band_peaks

    raw = read_toml(RING)
    raw["wheelset"]["response_station"] = ["wheel_right", "wheel_left"]
    config = parse_config(raw)
    result = run_rings(config, material_library(config), "two-stations")
    d = result.designs[0]
    lo, hi = d.spec.temperature_range
    temps = np.linspace(lo, hi, 201)
    per_station = {}
    for s in ("wheel_right", "wheel_left"):
        p0 = band_peaks(result.model, s, 1, (), [d.spec.temperature])[1][0]
        p1 = band_peaks(result.model, s, 1, result.mounted, temps)[1]
        per_station[s] = 20 * np.log10(p0 / p1)
    # the stations differ (by more than 0.3 dB at the design temperature)
    at_20 = [float(np.interp(d.spec.temperature, temps, a)) for a in per_station.values()]
    assert abs(at_20[0] - at_20[1]) > 0.3
    dense = min(float(a.min()) for a in per_station.values())
    worst = d.worst_case.attenuation_db
    assert worst <= dense + 1e-9
    assert worst >= dense - 0.05
    assert worst <= min(p.attenuation_db for p in d.sweep) + 1e-9
