"""Small-shaker dwell steady state vs the core's linear frequency-domain receptance model.

Source: the acceptance rule of docs/simulate.md "Accuracy" ("with a small shaker force and
creep far from saturation, the simulated steady-state response at a dwell frequency matches
the linear frequency-domain receptance model of the core to 2 %"). The linear model closes the
linearised creep law
(alpha, beta at the operating point) around the core's coupled rotational receptance
(dvatool.model.receptance.coupled_receptance, Woodbury form, physics.md §2).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.model.wheelset import TWO_PI
from dvatool.simulate.integrate import prepare
from dvatool.simulate.model import (
    Contact,
    Dwell,
    assemble_rig,
    linear_velocity_response,
    rolling_radii,
)
from dvatool.simulate.run import rig_setup

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"


def _fit(t, x, f):
    """Complex amplitude of the component at f (least squares on cos, sin, offset)."""
    w = TWO_PI * f
    a = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    c, s, _ = np.linalg.lstsq(a, x, rcond=None)[0]
    return c - 1j * s  # x = Re(X e^{j w t}), with shaker = Im(e^{j w t}) -> compare below


@pytest.mark.parametrize(
    ("gamma_y", "with_absorbers", "frequency", "relaxation"),
    [
        (5.0e-5, True, 234.49, 0.0),  # nearly sticking: nu ~ 4e-4, far from saturation
        (5.0e-5, False, 200.0, 0.0),
        (1.2e-3, True, 234.49, 0.0),  # the rig's saturated operating point, linearised
        (1.2e-3, False, 234.49, 0.0),
        (5.0e-5, True, 234.49, 1.5e-3),  # first-order creep relaxation, L = 1.5 mm
        (1.2e-3, False, 234.49, 1.5e-3),
    ],
)
def test_dwell_steady_state_matches_linear_receptance(
    gamma_y, with_absorbers, frequency, relaxation
):
    setup = rig_setup(load_config(RIG), str(RIG))
    r_l, r_r = rolling_radii(setup.model.rolling_radius, 1.0, gamma_y)
    contacts = [
        Contact("wheel_left", r_l, 3125.0, shaker=False),
        Contact("wheel_right", r_r, 3125.0, shaker=True),
    ]
    absorbers = setup.absorbers if with_absorbers else []
    rig = assemble_rig(
        setup.model, absorbers, contacts, speed=setup.speed, relaxation_length=relaxation
    )
    sim = prepare(rig, setup.creep)
    amplitude = 0.5  # N, small: linear
    hist = sim.run(Dwell(amplitude, frequency, 0.6), output_stride=2)
    tail = hist.time > 0.45
    t = hist.time[tail]
    sim_amp = np.array([_fit(t, hist.wheel_velocity[tail, i], frequency) for i in range(2)])
    # the shaker is A sin(w t) = Re(-j A e^{j w t}): response X = H * (-j A)
    lin = linear_velocity_response(
        setup.model,
        absorbers,
        contacts,
        sim.point,
        np.array([TWO_PI * frequency]),
        speed=setup.speed,
        relaxation_length=relaxation,
    )[0] * (-1j * amplitude)
    err = np.abs(sim_amp - lin) / np.abs(lin)
    assert np.all(err < 0.02), f"simulation {sim_amp} vs linear receptance {lin}: {err}"


@pytest.mark.parametrize("with_absorbers", [True, False])
def test_dwell_with_combined_creep_and_load_transfer_matches_linear(with_absorbers):
    """The shipped rig (combined creep, lateral force 700 N, load transfer) at 0.5 N."""
    setup = rig_setup(load_config(RIG), str(RIG))
    assert setup.combined is not None and setup.load_transfer > 0.0
    absorbers = setup.absorbers if with_absorbers else []
    rig = assemble_rig(setup.model, absorbers, setup.contacts, speed=setup.speed)
    sim = prepare(rig, setup.creep, combined=setup.combined, lateral_force=setup.lateral_force)
    frequency, amplitude = 234.49, 0.5
    hist = sim.run(Dwell(amplitude, frequency, 0.6), output_stride=2)
    tail = hist.time > 0.45
    t = hist.time[tail]
    sim_amp = np.array([_fit(t, hist.wheel_velocity[tail, i], frequency) for i in range(2)])
    lin = linear_velocity_response(
        setup.model,
        absorbers,
        setup.contacts,
        sim.point,
        np.array([TWO_PI * frequency]),
        speed=setup.speed,
    )[0] * (-1j * amplitude)
    err = np.abs(sim_amp - lin) / np.abs(lin)
    assert np.all(err < 0.02), f"simulation {sim_amp} vs linear receptance {lin}: {err}"


@pytest.mark.parametrize(
    ("with_absorbers", "frequency"),
    [(False, 190.0), (True, 190.0), (False, 234.49), (True, 234.49)],
)
def test_dwell_with_lateral_yaw_and_spin_matches_the_rigs_linear_model(with_absorbers, frequency):
    """The shipped rig with [rig.suspension], [rig.spin] and [rig.bending] (lateral and yaw
    DOFs, spin, the bending modes on the contacts' Hertz springs with state-dependent loads) at
    0.5 N: the dwell's steady state vs the rig's own linearised matrices
    (simulate.model.linear_rig_response), near the coupled first torsion (190 Hz) and at the
    free torsion frequency."""
    from dvatool.simulate.model import linear_rig_response
    from dvatool.simulate.run import simulation

    setup = rig_setup(load_config(RIG), str(RIG))
    sim = simulation(setup, with_absorbers=with_absorbers)
    assert {"lateral", "yaw"} <= set(sim.rig.dof_names) and sim.point.spin is not None
    assert {"bounce", "roll", "bend_v1", "bend_l1"} <= set(sim.rig.dof_names)
    amplitude = 0.5
    hist = sim.run(Dwell(amplitude, frequency, 0.6), output_stride=2)
    tail = hist.time > 0.45
    t = hist.time[tail]
    sim_amp = np.array([_fit(t, hist.wheel_velocity[tail, i], frequency) for i in range(2)])
    lin = linear_rig_response(sim.rig, sim.point, np.array([TWO_PI * frequency]))[0] * (
        -1j * amplitude
    )
    err = np.abs(sim_amp - lin) / np.abs(lin)
    assert np.all(err < 0.02), f"simulation {sim_amp} vs linear rig model {lin}: {err}"
