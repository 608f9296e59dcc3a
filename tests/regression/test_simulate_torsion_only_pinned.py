"""The torsion-only rig (no [rig.suspension], [rig.roller], [rig.spin]) pinned to the values
of the code before the multibody extension (main at 59c4fbc, C kernel).

configs/ltn_inrets_rig.toml without the three new sections (combined creep, load transfer),
a 0.02 s dwell of 40 N at 234.49 Hz without/with the absorber: operating point and final state.
The operating point is now solved by Newton instead of nested Brent solves (issue 29): the
reference speed moves by 2e-16 of itself, the final state by 8e-13 of its peak.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config, parse_config
from dvatool.simulate.model import Dwell
from dvatool.simulate.run import rig_setup, simulation

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"

PINNED = {
    False: {
        "omega": 43.26894550315656,
        "nu": [0.00557029349335858, -0.015198800348156793],
        "f": [832.8640774796304, -850.4288734897347],
        "beta": [48688.31835827042, 2961.339251143235],
        "alpha": [0.2436283466327111, -0.29169498600462174],
        "final": [
            2.2425121218413382e-05,
            -1.3456479588779158e-05,
            -5.011771799930429e-06,
            0.0033778101650510264,
            0.006217235930207468,
            -0.0005320841946507497,
        ],
        "vmax": 0.047173194620622305,
    },
    True: {
        "omega": 43.26894550315656,
        "nu": [0.00557029349335858, -0.015198800348156793],
        "f": [832.8640774796304, -850.4288734897347],
        "beta": [48688.31835827042, 2961.339251143235],
        "alpha": [0.2436283466327111, -0.29169498600462174],
        "final": [
            2.2265688090885175e-05,
            -1.351015167584159e-05,
            -5.02117007408231e-06,
            -1.4327039068332719e-06,
            0.0033448969270351465,
            0.005945122039942504,
            -0.0005666107927346543,
            0.001736268719741533,
        ],
        "vmax": 0.047460003840686084,
    },
}


@pytest.mark.parametrize("with_absorbers", [False, True])
def test_torsion_only_rig_is_unchanged(with_absorbers):
    raw = load_config(RIG).model_dump(exclude_none=True)
    for key in ("suspension", "roller", "spin", "bending"):
        raw["rig"].pop(key, None)
    setup = rig_setup(parse_config(raw), str(RIG))
    sim = simulation(setup, with_absorbers=with_absorbers)
    assert not sim.rig.extended
    pin = PINNED[with_absorbers]
    p = sim.point
    assert p.reference_speed == pytest.approx(pin["omega"], rel=1e-14)
    for key, value in (("nu", p.creepage), ("f", p.force), ("beta", p.beta), ("alpha", p.alpha)):
        np.testing.assert_allclose(value, pin[key], rtol=1e-12, err_msg=key)
    h = sim.run(Dwell(40.0, 234.49, 0.02))
    final = np.array(pin["final"])
    assert np.abs(h.state[-1] - final).max() <= 2e-12 * np.abs(final).max()
    assert float(np.abs(h.wheel_velocity).max()) == pytest.approx(pin["vmax"], rel=1e-12)
