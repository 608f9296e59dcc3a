"""configs/ltn_inrets_rig.toml's [rig.bending] is what dvatool's bending model gives for the
shaft line its header names: the quarter-scale image (physics.md §5, e = 1/4: length e, mass
e^3, diametral inertia e^5; E, G, rho unchanged) of configs/metro_curve.toml's wheelset
(wheels, gear, torsion-equivalent axle) with 0.25 m journals of 130 mm and 70 kg axle boxes
(0.5 kg m^2) outboard of the wheels, as configs/stockholm_metro_curve.toml. The config holds
six significant digits.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from dvatool.config import load_config
from dvatool.model.bending import BendingShaft, BendingStation
from dvatool.simulate.multibody import bending_modal_list

CONFIGS = Path(__file__).parents[2] / "configs"
E = 0.25


def scaled_line():
    metro = load_config(CONFIGS / "metro_curve.toml").wheelset
    st = {s.name: s for s in metro.stations}
    box = BendingStation("box", 70.0 * E**3, 0.5 * E**5)
    stations = [
        BendingStation("box_left", box.mass, box.diametral_inertia),
        *(BendingStation(n, st[n].mass * E**3, st[n].diametral_inertia * E**5)
          for n in ("wheel_left", "gear", "wheel_right")),
        BendingStation("box_right", box.mass, box.diametral_inertia),
    ]  # fmt: skip
    axle = metro.shafts[0]
    steel = dict(youngs_modulus=axle.youngs_modulus, shear_modulus=axle.shear_modulus,
                 density=axle.density, elements=10)  # fmt: skip
    shafts = [
        BendingShaft("box_left", "wheel_left", 0.25 * E, 0.13 * E, **steel),
        *(BendingShaft(*s.between, s.length * E, s.diameter * E, **steel) for s in metro.shafts),
        BendingShaft("wheel_right", "box_right", 0.25 * E, 0.13 * E, **steel),
    ]
    return stations, shafts


def test_the_rigs_bending_modes_are_the_scaled_shaft_lines():
    rig = load_config(CONFIGS / "ltn_inrets_rig.toml").rig
    stations, shafts = scaled_line()
    want = bending_modal_list(
        stations, shafts, tuple(rig.contact_stations), ("box_left", "box_right"), 1, count=2
    )
    got = rig.bending
    assert got.wheelset_mass == pytest.approx(want["wheelset_mass"], rel=1e-5)
    assert got.roll_inertia == pytest.approx(want["roll_inertia"], rel=1e-5)
    assert got.shaker_arm == pytest.approx(want["shaker_arm"], rel=1e-12)
    assert got.shaker_arm == rig.suspension.axle_box_half_spacing
    assert len(got.modes) == len(want["modes"]) == 4  # seed §5.3: four bending modes
    for g, w in zip(got.modes, want["modes"], strict=True):
        assert g.plane == w["plane"]
        assert g.frequency == pytest.approx(w["frequency"], rel=1e-5)
        assert g.modal_mass == pytest.approx(w["modal_mass"], rel=1e-5)
        for key in ("shape", "rotation", "axle_box_shape"):
            for name, value in w[key].items():
                assert getattr(g, key)[name] == pytest.approx(value, rel=1e-5, abs=1e-9), key
