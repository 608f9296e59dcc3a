"""Identities of the roller-rig integrator (docs/simulate.md "Accuracy").

- ETD2RK against scipy's Radau at tight tolerances on a 0.2 s window: 1 % (docs/simulate.md);
- undamped free vibration without creep keeps its energy (round-off);
- the quarter-scale run and its full-scale image (physics.md §5: time x e, forces x e^2, ...)
  give the same creepage history.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.model.wheelset import TorsionModel
from dvatool.simulate.integrate import prepare
from dvatool.simulate.model import (
    Contact,
    Dwell,
    SineSweep,
    assemble_rig,
    creep_function,
    mechanical_energy,
    no_creep,
)
from dvatool.simulate.run import rig_setup
from dvatool.wheelrail.creep import CreepLaw

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"


@pytest.fixture(scope="module")
def setup():
    return rig_setup(load_config(RIG), str(RIG))


def test_etd_matches_radau_on_short_window(setup):
    """0.2 s at the first torsion frequency (40 N shaker, saturated contact, absorber on):
    wheel velocities and creep forces within 1 % of the peak fluctuation of scipy's Radau
    (rtol 1e-7, analytic Jacobian). Measured: 0.08 %, second order in the step."""
    with_absorbers = True

    rig = assemble_rig(
        setup.model,
        setup.absorbers if with_absorbers else [],
        setup.contacts,
        speed=setup.speed,
    )
    sim = prepare(rig, setup.creep, time_step=5.0e-5)
    ex = Dwell(40.0, 234.49, 0.2)
    hist = sim.run(ex, output_stride=4)
    ref_y = sim.radau_reference(ex, hist.time)
    n = rig.n_dof
    vel_ref = ref_y[n : 2 * n].T @ rig.contact_map.T
    err = np.abs(hist.wheel_velocity - vel_ref).max(axis=0) / np.abs(vel_ref).max(axis=0)
    assert np.all(err < 0.01), f"ETD2RK vs Radau, wheel velocity error {err}"
    nu_ref = sim.point.creepage + rig.radii * vel_ref / rig.speed
    f_ref = np.asarray(sim.creep(nu_ref, hist.normal_force)[0])
    df = hist.creep_force - sim.point.force
    err_f = np.abs(hist.creep_force - f_ref).max(axis=0) / np.abs(df).max(axis=0)
    assert np.all(err_f < 0.01), f"ETD2RK vs Radau, creep force error {err_f}"


def test_undamped_free_vibration_keeps_its_energy(setup):
    """Damping and creep off: kinetic + strain energy constant to round-off over 0.5 s."""
    rig = assemble_rig(
        setup.model,
        [replace(a, damping=0.0, loss_factor=0.0) for a in setup.absorbers],
        setup.contacts,
        speed=setup.speed,
        modal_damping=False,
    )
    sim = prepare(rig, no_creep, time_step=5.0e-5)
    z0 = np.zeros(sim.space.a.shape[0])
    z0[rig.n_dof : 2 * rig.n_dof] = [0.0, 0.3, -0.2, 0.5][: rig.n_dof]  # rad/s
    z0[1] = 1e-4  # rad
    hist = sim.run(Dwell(0.0, 100.0, 0.5), initial_state=z0, output_stride=10)
    energy = mechanical_energy(rig, hist.state)
    assert energy[0] > 0.0
    np.testing.assert_allclose(energy, energy[0], rtol=1e-9)
    assert np.ptp(hist.wheel_velocity) > 0.1  # it does vibrate


def _scaled_model(model: TorsionModel, e: float) -> TorsionModel:
    return replace(
        model,
        frequencies_hz=model.frequencies_hz / e,
        modal_inertias=model.modal_inertias * e**5,
        rolling_radius=model.rolling_radius * e,
    )


def test_full_scale_image_has_the_same_creepage(setup):
    """physics.md §5 with e = 4 (bench -> full scale): inertia e^5, torsional stiffness e^3 and
    damping e^4, radius e, forces and creep coefficient e^2, time e, frequency 1/e, V and mu
    unchanged. The creepage history (at t e) is the same and the creep force is e^2 larger.
    Scaling done by hand on the model objects (test_simulate_scaling.py goes through the
    `dvatool scale` command on the TOML file)."""
    e = 4.0
    f1 = 234.49
    law = CreepLaw(
        "polach", creep_coefficient=4.6e5, reference_load=3125.0, friction=0.3, speed=5.0
    )
    law_s = replace(law, creep_coefficient=4.6e5 * e**2, reference_load=3125.0 * e**2)
    runs = []
    for scale, creep in ((1.0, law), (e, law_s)):
        model = _scaled_model(setup.model, scale)
        absorbers = [
            replace(
                a,
                inertia=a.inertia * scale**5,
                stiffness=a.stiffness * scale**3,
                damping=a.damping * scale**4,
            )
            for a in setup.absorbers
        ]
        contacts = [
            Contact(c.station, c.rolling_radius * scale, c.static_load * scale**2, c.shaker)
            for c in setup.contacts
        ]
        rig = assemble_rig(model, absorbers, contacts, speed=setup.speed)
        sim = prepare(rig, creep_function(creep), time_step=5.0e-5 * scale)
        ex = SineSweep(40.0 * scale**2, 200.0 / scale, 240.0 / scale, 0.1 * scale)
        runs.append(sim.run(ex, output_stride=2))
    bench, full = runs
    np.testing.assert_allclose(full.time, bench.time * e, rtol=1e-12)
    dnu = np.abs(bench.creepage - bench.creepage[0]).max()
    np.testing.assert_allclose(full.creepage, bench.creepage, rtol=0, atol=1e-6 * dnu)
    np.testing.assert_allclose(full.creep_force, bench.creep_force * e**2, rtol=1e-7)
    np.testing.assert_allclose(
        full.wheel_velocity,
        bench.wheel_velocity / e,
        atol=1e-6 * np.abs(bench.wheel_velocity).max(),
    )
    assert f1 / e == pytest.approx(58.6225)


@pytest.mark.slow  # Radau with the creep law in Python: ~5 min per case on a loaded machine
@pytest.mark.parametrize("sections", [("suspension", "spin"), ("suspension", "spin", "bending")])
def test_etd_matches_radau_on_the_multibody_rig(sections):
    """The extended rig (lateral, yaw, spin; with and without the bending modes) 0.1 s at the
    first torsion frequency, 40 N, absorber on: wheel velocities, creepages and normal loads
    within 1 % of the peak fluctuation of scipy's Radau on the same model with the exact creep
    law (Simulation.rhs: A z + P u with u from the creep functions, not the tables)."""
    from dvatool.config import parse_config
    from dvatool.simulate.run import simulation

    raw = load_config(RIG).model_dump(exclude_none=True)
    for key in ("suspension", "roller", "spin", "bending"):
        if key not in sections:
            raw["rig"].pop(key, None)
    sim = simulation(rig_setup(parse_config(raw), str(RIG)), with_absorbers=True)
    assert sim.rig.extended
    ex = Dwell(40.0, 234.49, 0.1)
    hist = sim.run(ex, output_stride=4)
    ref = sim.radau_reference(ex, hist.time).T
    space = sim.space
    n_c = len(sim.rig.contacts)
    checks = {
        "wheel velocity": (hist.wheel_velocity, ref @ space.velocity_map.T),
        "creepage": (
            hist.creepage,
            sim.point.creepage + sim.rig.radii * (ref @ space.creepage_map[:n_c].T) / sim.rig.speed,
        ),
    }
    if space.load_map is not None:
        checks["normal load"] = (hist.normal_force, sim.rig.loads + ref @ space.load_map[:n_c].T)
    for what, (got, want) in checks.items():
        fluct = np.abs(want - want.mean(axis=0)).max(axis=0)
        err = np.abs(got - want).max(axis=0) / fluct
        assert np.all(err < 0.01), f"ETD2RK vs Radau, {what}: {err}"
