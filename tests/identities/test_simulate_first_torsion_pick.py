"""The first torsion's eigenvalue on the linearised rig (simulate.diagnostics.first_torsion_eigen)
picked by modal participation: exact on a decoupled torsion, under- and overdamped, and
continuous through critical damping (the pick of the largest mass-weighted share of q1's
velocity took a real eigenvalue once the torsion was overdamped: zeta = 1 at 665.7 Hz on the
torsion-only rig)."""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config, parse_config
from dvatool.simulate.diagnostics import first_torsion_eigen
from dvatool.simulate.integrate import prepare
from dvatool.simulate.model import assemble_rig, no_creep
from dvatool.simulate.run import rig_setup, simulation

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"
DROP = ("suspension", "roller", "spin", "bending")


def _setup():
    raw = load_config(RIG).model_dump(exclude_none=True)
    for key in DROP:
        raw["rig"].pop(key, None)
    return rig_setup(parse_config(copy.deepcopy(raw)), str(RIG))


@pytest.mark.parametrize("zeta1", [0.05, 0.7, 1.5, 4.0])
def test_a_decoupled_torsion_gives_its_own_frequency_and_damping(zeta1):
    """No creep (frictionless contacts), no absorber: the torsion is mode 1 alone, its
    eigenvalues -zeta w +- w sqrt(zeta^2 - 1); zeta > 1 is overdamped (two real ones)."""
    setup = _setup()
    rig = assemble_rig(setup.model, [], setup.contacts, speed=setup.speed)
    j = rig.dof_names.index("q1")
    damping = rig.damping.copy()
    damping[j, j] = 2.0 * zeta1 * np.sqrt(rig.stiffness[j, j] * rig.mass[j, j])
    rig = replace(rig, damping=damping)
    sim = prepare(rig, no_creep)
    f1, z1 = first_torsion_eigen(sim.rig, sim.point)
    assert f1 == pytest.approx(234.49, rel=1e-9)
    assert z1 == pytest.approx(zeta1, rel=1e-9)


def test_the_pick_is_continuous_through_critical_damping():
    """The torsion-only rig with its contacts' creep slopes scaled from 0.02 to 50 times the
    operating point's: zeta_1 grows smoothly through 1 and f_1 never jumps."""
    setup = _setup()
    sim = simulation(setup, with_absorbers=False)
    scales = np.geomspace(0.02, 50.0, 61)
    out = np.array(
        [first_torsion_eigen(sim.rig, replace(sim.point, beta=sim.point.beta * s)) for s in scales]
    )
    f1, z1 = out[:, 0], out[:, 1]
    assert z1[0] < 0.1 and z1[-1] > 1.0  # from light damping to overdamped
    assert np.all(np.abs(np.diff(np.log(f1))) < 0.1), f1
    assert np.all(np.abs(np.diff(z1)) < 0.25 * np.maximum(z1[1:], 0.05)), z1
