"""The metro wheelset scaled by e = 1/4 is the LTN-INRETS quarter-scale bench (seed §5.1).

Published values: seed Table 1's optimum absorber for the bench, k_a = 4.1405 kN m/rad and
c_a = 0.6647 N m s/rad with lambda = 0.036, and physics.md §2's exact inversion of it: first
torsion f_1 = 234.490 Hz, effective inertia at the wheel m = 5.68672e-2 kg m^2, absorber inertia
J_a = 2.04722e-3 kg m^2, tuning f_a = 226.342 Hz. configs/metro_wheelset.toml was fitted (6
significant digits in wheel inertia and axle diameter) to be the full-scale image of those
figures, so its quarter scale must give them back to the digits Table 1 prints: 5 significant
figures, tolerance 1e-4 relative (Table 1's rounding is 1.2e-5 for k_a, 7.5e-5 for c_a).
The bench config's modes 0 and 2 were written from the metro model's quarter scale with 6
digits: they agree to 1e-5.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from dvatool.config import parse_config
from dvatool.design.run import build_model, run_design
from dvatool.io.toml import read_toml
from dvatool.scaling.scale import scale_config_document

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
SOURCE = "seed Table 1 via physics.md §2 (metro x 1/4 = LTN-INRETS bench)"


@pytest.fixture(scope="module")
def bench_from_metro():
    scaled = scale_config_document(read_toml(CONFIGS / "metro_wheelset.toml"), 0.25)
    return run_design(parse_config(scaled))


def test_first_torsion_and_effective_inertia_Table1(bench_from_metro):
    model = bench_from_metro.model
    k = model.mode_position(1)
    assert model.frequencies_hz[k] == pytest.approx(234.490, rel=1e-5), SOURCE
    assert model.effective_inertia(1, "wheel_left") == pytest.approx(5.68672e-2, rel=1e-5), SOURCE


def test_optimum_absorber_Table1(bench_from_metro):
    a1 = next(a for a in bench_from_metro.absorbers if a.mode == 1)
    assert a1.stiffness == pytest.approx(4140.5, rel=1e-4), SOURCE
    assert a1.damping == pytest.approx(0.6647, rel=1e-4), SOURCE
    assert a1.inertia == pytest.approx(2.04722e-3, rel=1e-5), SOURCE
    assert a1.tuned_frequency_hz == pytest.approx(226.342, rel=1e-5), SOURCE


def test_same_modes_as_the_bench_config(bench_from_metro):
    bench = build_model(parse_config(read_toml(CONFIGS / "ltn_inrets_bench.toml")))
    scaled = bench_from_metro.model
    for number in (0, 1, 2):
        k, kb = scaled.mode_position(number), bench.mode_position(number)
        assert scaled.frequencies_hz[k] == pytest.approx(bench.frequencies_hz[kb], rel=1e-5)
        for station in ("wheel_left", "gear", "wheel_right"):
            i, ib = scaled.station_index(station), bench.station_index(station)
            # effective inertia mu / phi^2 (independent of the shape's normalisation)
            amp, amp_b = scaled.shapes[i, k], bench.shapes[ib, kb]
            if abs(amp_b) < 1e-9:  # node of mode 1 at the gear
                assert abs(amp) < 1e-9
                continue
            m = scaled.modal_inertias[k] / amp**2
            mb = bench.modal_inertias[kb] / amp_b**2
            assert m == pytest.approx(mb, rel=1e-5), (number, station)


def test_same_attenuations_as_the_bench_config(bench_from_metro):
    bench = run_design(parse_config(read_toml(CONFIGS / "ltn_inrets_bench.toml")))
    for ms, mb in zip(bench_from_metro.modes, bench.modes, strict=True):
        assert ms.attenuation_db == pytest.approx(mb.attenuation_db, abs=0.01)
