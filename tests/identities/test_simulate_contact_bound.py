"""The contact-damping bound and the longitudinal limit of the combined rig model.

- For two identical concave constant-friction contacts with no driving torque, the contact
  with the larger radius has ``beta >= |F_x|`` (docs/simulate.md derives ``beta_1 >=
  (r_1 / r_2) |F_x,1| = |F_x,2|``), so its torsional damping ``r^2 beta / V >= c_min``.
- With no lateral force and no load transfer, ``[creep] combined = true`` gives the
  longitudinal model's operating point and sweep to 1e-12.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config, parse_config
from dvatool.simulate.diagnostics import contact_damping
from dvatool.simulate.integrate import prepare
from dvatool.simulate.model import Contact, SineSweep, assemble_rig, operating_point, rolling_radii
from dvatool.simulate.report import SimulateReport
from dvatool.simulate.run import rig_setup, run_cases
from dvatool.wheelrail.creep import CombinedCreepLaw, CreepLaw

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"


@pytest.fixture(scope="module")
def model():
    return rig_setup(load_config(RIG), str(RIG)).model


@pytest.mark.parametrize(
    ("name", "reduction"),
    [
        ("polach", 1.0),
        ("polach", 0.3),
        ("shen-hedrick-elkins", 1.0),
        ("exponential", 1.0),
        ("kalker-linear", 1.0),
    ],
)
def test_bound_contact_damping_holds_over_loads_friction_and_creepage(model, name, reduction):
    v = 5.0
    checked = 0
    for load in (800.0, 3125.0, 6000.0):
        for mu in (0.15, 0.3, 0.45):
            law = CreepLaw(
                name,
                creep_coefficient=4.6e5 * (load / 3125.0) ** (2.0 / 3.0),
                reference_load=load,
                friction=mu,
                speed=v,
                adhesion_reduction=reduction,
                slip_reduction=reduction,
            )
            creep = lambda nu, n, law=law: (  # noqa: E731
                (p := law.evaluate(nu, n)).force,
                p.beta,
                p.alpha,
            )
            for gamma_y in (1e-6, 1e-5, 1e-4, 6e-4, 1.2e-3, 5e-3, 2e-2):
                r1, r2 = rolling_radii(0.115, 1.0, gamma_y)
                contacts = [
                    Contact("wheel_left", r1, load),
                    Contact("wheel_right", r2, load, shaker=True),
                ]
                rig = assemble_rig(model, [], contacts, speed=v)
                point = operating_point(rig, creep)
                d = contact_damping(model, contacts, point, law, speed=v)
                assert d.bound_contact == 0  # the larger radius
                f1, f2 = abs(point.force[0]), abs(point.force[1])
                assert point.beta[0] >= f2 * (1.0 - 1e-9), (load, mu, gamma_y)
                assert point.beta[0] >= f1 * (1.0 - 1e-9)
                assert d.contact_damping[0] >= d.minimum_contact_damping * (1.0 - 1e-9)
                assert d.adhesion_imbalance == pytest.approx(1.0 - r2 / r1, rel=1e-12)
                checked += 1
    assert checked == 63


def test_combined_without_lateral_force_or_transfer_is_the_longitudinal_model():
    raw = load_config(RIG).model_dump(exclude_none=True)
    for key in ("suspension", "roller", "spin", "bending"):  # the torsion-only rig
        raw["rig"].pop(key) if key in raw["rig"] else None
    setup = rig_setup(parse_config(raw), str(RIG))
    radii = [c.rolling_radius for c in setup.contacts]
    for key in ("lateral_force", "lateral_stiffness", "lateral_force_height", "half_gauge"):
        raw["rig"].pop(key, None)
    raw["rig"]["rolling_radii"] = radii
    summaries = []
    points = []
    for combined in (False, True):
        raw["creep"]["combined"] = combined
        if not combined:
            raw["rig"].pop("lateral_creep_coefficient", None)
        s = rig_setup(parse_config(raw), str(RIG))
        assert (s.combined is not None) == combined and s.load_transfer == 0.0
        s = replace(s, excitation=SineSweep(40.0, 225.0, 245.0, 0.2))
        cases = run_cases(s, "both")
        points.append(cases[0].simulation.point)
        summaries.append(SimulateReport("", s, cases).summary())
    off, on = points
    assert on.lateral_creepage[0] == 0.0
    assert on.reference_speed == pytest.approx(off.reference_speed, rel=1e-12)
    for key in ("creepage", "force", "beta", "alpha"):
        np.testing.assert_allclose(getattr(on, key), getattr(off, key), rtol=1e-12, atol=1e-15)
    for key, value in summaries[0].items():
        if isinstance(value, float):
            assert summaries[1][key] == pytest.approx(value, rel=1e-12), key


def test_combined_operating_point_carries_the_lateral_force(model):
    law = CreepLaw(
        "polach", creep_coefficient=4.6e5, reference_load=3125.0, friction=0.3, speed=5.0
    )
    combined = CombinedCreepLaw(law, lateral_coefficient=4.1e5)
    r1, r2 = rolling_radii(0.115, 0.3, 4e-3)
    contacts = [Contact("wheel_left", r1, 3339.7), Contact("wheel_right", r2, 2910.3, True)]
    rig = assemble_rig(model, [], contacts, speed=5.0)
    for lateral in (-700.0, 0.0, 300.0, 700.0, 1500.0):
        sim = prepare(rig, None, combined=combined, lateral_force=lateral)
        p = sim.point
        assert np.sum(p.lateral_force) == pytest.approx(lateral, abs=1e-6)
        assert np.sum(r1 * p.force[0] + r2 * p.force[1]) == pytest.approx(0.0, abs=1e-6)
        # the slopes of the linearisation are the Jacobian's xx entries
        np.testing.assert_allclose(p.beta, p.creep_jacobian[:, 0, 0], rtol=1e-12)
    with pytest.raises(ValueError, match="lateral adhesion"):
        prepare(rig, None, combined=combined, lateral_force=2000.0)
