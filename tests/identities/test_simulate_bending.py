"""The wheelset's bending modes on the rig ([rig.bending], simulate/multibody.py) against the
rig without them.

Identities: (1) a bending mode that does not touch the contacts (zero shapes) leaves every
contact quantity of the run as without [rig.bending] to 1e-12; (2) a lateral-plane "mode"
with the rigid yaw's shape (fore-aft deflection s_i b0 at the contacts, s_b d_b at the axle
boxes, wheel rotation 1, modal mass I_z, frequency ~0) on the axle boxes' springs is the
suspension's yaw DOF; (3) contacts and modes far stiffer than the band, the shaker above its
contact, no roll lever: the vertical plane is quasi-static and the shaker's force goes to its
contact as on the rigid-wheelset rig; (4) the C and plain-Python kernels agree on the bending rig
(state-dependent loads, the shaker's own input column).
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
from dvatool.simulate.model import Dwell, linear_load_response, linear_rig_response
from dvatool.simulate.run import rig_setup, simulation

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"
OMEGA = TWO_PI * np.linspace(170.0, 250.0, 41)


def _raw() -> dict:
    return load_config(RIG).model_dump(exclude_none=True)


def _setup(raw: dict):
    return rig_setup(parse_config(copy.deepcopy(raw)), str(RIG))


def test_a_mode_off_the_contacts_changes_nothing():
    full = _raw()
    off = copy.deepcopy(full)
    zero = {"wheel_left": 0.0, "wheel_right": 0.0}
    off["rig"]["bending"]["modes"] = [
        {"plane": "lateral", "frequency": 300.0, "damping_ratio": 0.01, "modal_mass": 5.0,
         "shape": zero, "rotation": zero, "axle_box_shape": zero}
    ]  # fmt: skip
    without = copy.deepcopy(full)
    without["rig"].pop("bending")
    a, b = _setup(off), _setup(without)
    ex = Dwell(40.0, 234.49, 0.02)
    for with_abs in (False, True):
        s_a, s_b = simulation(a, with_absorbers=with_abs), simulation(b, with_absorbers=with_abs)
        assert s_a.rig.dof_names == s_b.rig.dof_names + ("bend_l1",)
        h_a, h_b = s_a.run(ex), s_b.run(ex)
        for key in ("wheel_velocity", "creepage", "creep_force", "normal_force"):
            x, y = getattr(h_a, key), getattr(h_b, key)
            scale = np.abs(y - y.mean(axis=0)).max()
            assert np.abs(x - y).max() <= 1e-12 * scale, key
        n = s_b.rig.n_dof
        scale = np.abs(h_b.state).max()
        kept = np.r_[0:n, n + 1 : 2 * n + 1]  # the new DOF is the last of x and of x'
        assert np.abs(h_a.state[:, kept] - h_b.state).max() <= 1e-12 * scale


def test_a_lateral_mode_with_the_yaws_shape_is_the_yaw_dof():
    full = _raw()
    full["rig"].pop("spin")
    sus = full["rig"]["suspension"]
    b0, db = full["rig"]["half_gauge"], sus["axle_box_half_spacing"]
    as_mode = copy.deepcopy(full)
    as_mode["rig"]["suspension"]["yaw"] = False
    as_mode["rig"]["bending"]["modes"] = [
        {"plane": "lateral", "frequency": 1e-6, "modal_mass": sus["yaw_inertia"],
         "shape": {"wheel_left": b0, "wheel_right": -b0},
         "rotation": {"wheel_left": 1.0, "wheel_right": 1.0},
         "axle_box_shape": {"wheel_left": db, "wheel_right": -db}}
    ]  # fmt: skip
    as_dof = copy.deepcopy(full)
    as_dof["rig"].pop("bending")
    a, b = _setup(as_mode), _setup(as_dof)
    for with_abs in (False, True):
        s_a, s_b = simulation(a, with_absorbers=with_abs), simulation(b, with_absorbers=with_abs)
        assert "yaw" not in s_a.rig.dof_names and "bend_l1" in s_a.rig.dof_names
        v_a = linear_rig_response(s_a.rig, s_a.point, OMEGA)
        v_b = linear_rig_response(s_b.rig, s_b.point, OMEGA)
        assert np.abs(v_a - v_b).max() < 1e-9 * np.abs(v_b).max()


def test_stiff_contacts_and_modes_give_the_rigid_wheelsets_load_path():
    full = _raw()
    bend = full["rig"]["bending"]
    bend.pop("shaker_arm")  # the shaker above its contact
    bend["modes"] = [m for m in bend["modes"] if m["plane"] == "vertical"]
    for m in bend["modes"]:
        m["frequency"] *= 1e3
        m["axle_box_shape"] = dict(m["shape"])
    stiff = _setup(full)
    bend = stiff.extension.bending
    # theta_x = 0: the contacts at axle height, so that the lateral creep forces' deviations
    # put no roll moment r dF_y on the wheelset (its dynamic load transfer, which the rigid
    # wheelset's rig lacks: with it the loads differ by ~20 % of the shaker's)
    bend = replace(bend, normal_stiffness=bend.normal_stiffness * 1e6, theta_x=0.0 * bend.theta_x)
    stiff = replace(stiff, extension=replace(stiff.extension, bending=bend))
    rigid = copy.deepcopy(_raw())
    rigid["rig"].pop("bending")
    rigid = _setup(rigid)
    for with_abs in (False, True):
        s_a = simulation(stiff, with_absorbers=with_abs)
        s_b = simulation(rigid, with_absorbers=with_abs)
        v_a = linear_rig_response(s_a.rig, s_a.point, OMEGA)
        v_b = linear_rig_response(s_b.rig, s_b.point, OMEGA)
        err = np.abs(v_a - v_b).max() / np.abs(v_b).max()
        assert err < 1e-6, f"stiff vertical plane vs the rigid wheelset: {err:.2e}"
        gain = linear_load_response(s_a.rig, s_a.point, OMEGA)
        np.testing.assert_allclose(gain, np.broadcast_to([0.0, 1.0], gain.shape), atol=1e-6)


@pytest.mark.skipif(K._ckernel is None, reason="the C kernel is not built here")
def test_kernels_agree_on_the_bending_rig():
    sim = simulation(_setup(_raw()), with_absorbers=True)
    assert sim.space.shaker_column and sim.space.load_map is not None
    ex = Dwell(40.0, 234.49, 0.02)
    c, py = sim.run(ex, kernel="c"), sim.run(ex, kernel="python")
    scale = np.abs(py.state).max(axis=0)
    err = (np.abs(c.state - py.state).max(axis=0) / np.where(scale > 0, scale, 1.0)).max()
    assert err < 1e-13, f"C vs plain Python on the bending rig: {err:.2e}"
    np.testing.assert_allclose(c.normal_force, py.normal_force, rtol=1e-13)


@pytest.mark.parametrize("drop", [("suspension", "roller", "spin", "bending"), ()])
def test_a_run_without_its_state_keeps_the_same_contact_histories(drop):
    """``keep_state=False`` stores only the contact projections of the state (memory): the
    same wheel velocities, creepages, creep and normal forces (torsion-only and bending rig)."""
    raw = _raw()
    for key in drop:
        raw["rig"].pop(key, None)
    sim = simulation(_setup(raw), with_absorbers=True)
    ex = Dwell(40.0, 234.49, 0.02)
    full, lean = sim.run(ex, output_stride=2), sim.run(ex, output_stride=2, keep_state=False)
    assert lean.state is None
    for key in ("wheel_velocity", "creepage", "creep_force", "normal_force"):
        x, y = getattr(lean, key), getattr(full, key)
        scale = np.abs(y - y.mean(axis=0)).max()
        assert np.abs(x - y).max() <= 1e-13 * scale, key


def test_undamped_bending_rig_keeps_its_energy():
    """Creep, modal and suspension damping off: the bending rig's kinetic + strain energy
    (contacts' Hertz springs and the axle boxes' springs included) is constant over 0.2 s of
    free vibration from a deflected first vertical mode."""
    from dvatool.simulate.integrate import prepare
    from dvatool.simulate.model import assemble_rig, mechanical_energy, no_creep

    raw = _raw()
    sus = raw["rig"]["suspension"]
    for key in ("longitudinal_damping", "lateral_damping", "vertical_damping"):
        sus[key] = 0.0
    sus["lateral"] = False  # frictionless contacts carry no lateral force: no F_y channel
    for m in raw["rig"]["bending"]["modes"]:
        m["damping_ratio"] = 0.0
    setup = _setup(raw)
    rig = assemble_rig(
        setup.model,
        [replace(a, damping=0.0, loss_factor=0.0) for a in setup.absorbers],
        setup.contacts,
        speed=setup.speed,
        modal_damping=False,
        extension=setup.extension,
    )
    assert np.allclose(rig.stiffness, rig.stiffness.T) and not np.any(rig.damping)
    sim = prepare(rig, no_creep)
    z0 = np.zeros(sim.space.a.shape[0])
    z0[rig.dof_names.index("bend_v1")] = 1e-6  # m
    z0[rig.n_dof + rig.dof_names.index("bend_l1")] = 1e-3  # m/s
    hist = sim.run(Dwell(0.0, 100.0, 0.2), initial_state=z0, output_stride=10)
    energy = mechanical_energy(rig, hist.state)
    assert energy[0] > 0.0
    np.testing.assert_allclose(energy, energy[0], rtol=1e-9)
    assert np.ptp(hist.normal_force[:, 0]) > 1.0  # the contacts' loads do vibrate
