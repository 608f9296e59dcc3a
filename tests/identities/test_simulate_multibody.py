"""The rig's multibody extension (lateral/yaw DOFs, roller, spin) against the torsion-only rig.

Identities: (1) the extension's general linearisation (simulate/multibody.py, the extended
state space, the kernel's channels, the rig's own frequency response) with no new DOF and zero
spin reproduces the torsion-only rig (Woodbury receptance model, today's state space) to 1e-12;
(2) each new DOF switched off in the config gives the results without its section to 1e-12;
(3) a suspension far stiffer than the contacts freezes the lateral and yaw motion, so the
linear model tends to the torsion-only one; (4) the three kernels agree on the extended rig.
"""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config, parse_config
from dvatool.model.wheelset import TWO_PI
from dvatool.simulate import kernel as K
from dvatool.simulate.integrate import prepare
from dvatool.simulate.model import (
    Dwell,
    assemble_rig,
    linear_rig_response,
    linear_velocity_response,
    state_space,
)
from dvatool.simulate.multibody import Extension
from dvatool.simulate.run import rig_setup, simulation
from dvatool.wheelrail.creep import SpinCoupling

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"


def _raw(drop=("suspension", "roller", "spin", "bending")) -> dict:
    raw = load_config(RIG).model_dump(exclude_none=True)
    for key in drop:
        raw["rig"].pop(key, None)
    return raw


def _setup(raw: dict):
    return rig_setup(parse_config(copy.deepcopy(raw)), str(RIG))


def _zero_spin_rig(setup, absorbers):
    """The torsion-only rig sent through the extension's code: no DOF, spin phi = 0."""
    ext = Extension(
        spin=np.zeros(2), spin_coupling=SpinCoupling(5e-4, setup.contacts[0].static_load)
    )
    return assemble_rig(setup.model, absorbers, setup.contacts, speed=setup.speed, extension=ext)


@pytest.fixture(scope="module")
def base():
    return _setup(_raw())


@pytest.mark.parametrize("with_absorbers", [False, True])
def test_general_linearisation_without_new_dofs_is_the_torsion_rig(base, with_absorbers):
    absorbers = base.absorbers if with_absorbers else []
    plain = assemble_rig(base.model, absorbers, base.contacts, speed=base.speed)
    general = _zero_spin_rig(base, absorbers)
    assert general.extended and not plain.extended
    kw = {"combined": base.combined, "lateral_force": base.lateral_force}
    s_plain, s_gen = prepare(plain, base.creep, **kw), prepare(general, base.creep, **kw)
    assert s_gen.table_points == 10001
    s_gen = replace(s_gen, table_points=s_plain.table_points)  # the same tables
    np.testing.assert_allclose(s_gen.point.creepage, s_plain.point.creepage, rtol=1e-12)
    np.testing.assert_allclose(s_gen.point.beta, s_plain.point.beta, rtol=1e-12)
    np.testing.assert_allclose(s_gen.point.alpha, s_plain.point.alpha, rtol=1e-12)
    a_plain, a_gen = state_space(plain, s_plain.point).a, s_gen.space.a
    np.testing.assert_allclose(a_gen, a_plain, rtol=1e-12, atol=1e-12 * np.abs(a_plain).max())
    omega = TWO_PI * np.linspace(170.0, 250.0, 81)
    lin = linear_velocity_response(
        base.model, absorbers, base.contacts, s_plain.point, omega, speed=base.speed
    )
    own = linear_rig_response(general, s_gen.point, omega)
    np.testing.assert_allclose(own, lin, rtol=1e-10, atol=1e-12 * np.abs(lin).max())
    ex = Dwell(40.0, 234.49, 0.02)
    h_plain, h_gen = s_plain.run(ex), s_gen.run(ex)
    scale = np.abs(h_plain.state).max()
    assert np.abs(h_gen.state - h_plain.state).max() < 1e-12 * scale
    np.testing.assert_allclose(h_gen.creep_force, h_plain.creep_force, rtol=1e-12)


@pytest.mark.parametrize("keep", ["spin", "roller", "spin and roller"])
def test_suspension_switched_off_gives_the_results_without_it(keep):
    """``lateral = false, yaw = false`` vs no [rig.suspension], with the other effects on."""
    full = _raw(drop=("bending",))
    if "roller" in keep:
        full["rig"]["roller"] = {"inertia": 10.0, "radius": 0.3, "drive_stiffness": 1e5}
    if "spin" not in keep:
        full["rig"].pop("spin")
    off = copy.deepcopy(full)
    off["rig"]["suspension"].update(lateral=False, yaw=False)
    without = copy.deepcopy(full)
    without["rig"].pop("suspension")
    a, b = _setup(off), _setup(without)
    ex = Dwell(40.0, 234.49, 0.02)
    for with_abs in (False, True):
        s_a, s_b = simulation(a, with_absorbers=with_abs), simulation(b, with_absorbers=with_abs)
        assert s_a.rig.dof_names == s_b.rig.dof_names
        assert "lateral" not in s_a.rig.dof_names and "yaw" not in s_a.rig.dof_names
        h_a, h_b = s_a.run(ex), s_b.run(ex)
        assert np.abs(h_a.state - h_b.state).max() <= 1e-12 * np.abs(h_b.state).max()


def test_switching_every_new_section_off_gives_the_torsion_rig(base):
    """No [rig.suspension], [rig.roller], [rig.spin]: not extended, the torsion-only code."""
    for with_abs in (False, True):
        assert not simulation(base, with_absorbers=with_abs).rig.extended


def test_stiff_suspension_freezes_lateral_and_yaw(base):
    raw = _raw(drop=("spin", "bending"))
    sus = raw["rig"]["suspension"]
    sus.update(longitudinal_stiffness=1e13, lateral_stiffness=1e13)
    stiff = _setup(raw)
    omega = TWO_PI * np.linspace(170.0, 250.0, 41)
    for with_abs in (False, True):
        s_plain = simulation(base, with_absorbers=with_abs)
        s_stiff = simulation(stiff, with_absorbers=with_abs)
        lin = linear_velocity_response(
            base.model,
            base.absorbers if with_abs else [],
            base.contacts,
            s_plain.point,
            omega,
            speed=base.speed,
        )
        own = linear_rig_response(s_stiff.rig, s_stiff.point, omega)
        err = np.abs(own - lin).max() / np.abs(lin).max()
        assert err < 1e-4, f"stiff suspension vs torsion-only: {err:.2e}"


@pytest.mark.skipif(K._ckernel is None, reason="the C kernel is not built here")
def test_kernels_agree_on_the_extended_rig():
    setup = _setup(_raw(drop=("bending",)))
    sim = simulation(setup, with_absorbers=True)
    assert "lateral" in sim.rig.dof_names and len(sim.space.channels) == 4
    ex = Dwell(40.0, 190.0, 0.03)
    c, py = sim.run(ex, kernel="c"), sim.run(ex, kernel="python")
    scale = np.abs(py.state).max(axis=0)
    err = (np.abs(c.state - py.state).max(axis=0) / np.where(scale > 0, scale, 1.0)).max()
    assert err < 1e-14, f"C vs plain Python on the extended rig: {err:.2e}"


def test_zero_spin_coupling_has_no_lateral_offset(base):
    """SpinCoupling.equivalent_lateral_creepage: lever(N) phi, lever ∝ N^(1/3)."""
    sc = SpinCoupling(5e-4, 3125.0)
    assert sc.equivalent_lateral_creepage(2.0, 3125.0) == pytest.approx(1e-3, rel=1e-15)
    assert sc.lever_at(3125.0 * 8.0) == pytest.approx(1e-3, rel=1e-14)
    assert replace(sc, lever=0.0).equivalent_lateral_creepage(3.0, 100.0) == 0.0


def test_extended_rigs_tables_reproduce_the_combined_law():
    """The F_x and F_y channel tables of the shipped (extended) rig, 10 001 creepage points:
    within 1e-5 of mu N of the combined law with spin (as the torsion rig's 40 001)."""
    setup = _setup(_raw(drop=("bending",)))
    sim = simulation(setup, with_absorbers=False)
    loads = sim.rig.loads[None, :] + sim.rig.shaker_gain[None, :] * np.array([[-40.0], [40.0]])
    tables, _, _ = sim._table(sim.point, loads, nu_points=sim.table_points)
    for k, (i, which) in enumerate(sim.space.channels):
        nu = sim.point.creepage[i] + np.linspace(-0.01, 0.01, 201)
        load = np.full_like(nu, sim.rig.loads[i] + 13.0 * sim.rig.shaker_gain[i])
        creep = (sim.lateral_creeps if which else sim.contact_creeps)[i]
        np.testing.assert_allclose(
            tables[k].evaluate(nu, load), creep(nu, load)[0], rtol=0, atol=1e-5 * 0.3 * 3125.0
        )
