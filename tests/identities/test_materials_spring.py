"""One material-constrained tuning for every material spring (dvatool.materials.spring).

The constant-loss-factor springs (hysteretic, Voigt) and a ring's g G*(f, T) go through the
same routine, :func:`dvatool.design.optimise.material_design`; these tests check the springs at
their tuning and that the cases that are the same physics give the same design.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.design.optimise import loss_factor_design, material_design
from dvatool.design.run import build_model, design_absorbers
from dvatool.materials.models import Material, material_library
from dvatool.materials.schema import MaterialSpec
from dvatool.materials.spring import hysteretic_spring, voigt_spring
from dvatool.model.wheelset import TWO_PI
from dvatool.ring.mounted import material_spring
from dvatool.ring.run import run_rings

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
J_A = 2.04722e-3  # kg m^2, bench A1 (physics.md §2)


@pytest.fixture(scope="module")
def bench():
    config = load_config(CONFIGS / "ltn_inrets_bench.toml")
    model = build_model(config)
    return model, design_absorbers(config, model)[0]


def constant_material(modulus: float, loss_factor: float) -> Material:
    spec = MaterialSpec(
        kind="elastomer", density=1100.0, shear_modulus=modulus, loss_factor=loss_factor
    )
    return Material("constant", spec)


def test_constant_loss_factor_springs_at_their_tuning():
    """Re k* = s for both: omega_a = sqrt(s / J_a); the hysteretic spring is (k_a, 0, eta)
    exactly, the Voigt one (k_a, eta sqrt(k_a J_a), 0) (physics.md §3: c_a = eta k_a / omega_a);
    scale_for inverts the real stiffness."""
    k, eta = 4140.5, 0.6
    hyst, voigt = hysteretic_spring(eta), voigt_spring(eta, J_A)
    for spring in (hyst, voigt):
        assert spring.tuned_omega(k, J_A) == pytest.approx(np.sqrt(k / J_A), rel=1e-10)
        assert spring.scale_for(k, 1234.0) == pytest.approx(k, rel=1e-15)
    assert hyst.absorber_parameters(k, J_A) == pytest.approx((k, 0.0, eta), rel=1e-10)
    assert voigt.absorber_parameters(k, J_A) == pytest.approx(
        (k, eta * np.sqrt(k * J_A), 0.0), rel=1e-10
    )


def test_ring_spring_tuning_and_voigt_equivalent():
    """For a ring, g G'(f_a) = J_a (2 pi f_a)^2 at the tuning, and the reported damping is the
    Kelvin-Voigt equivalent eta k_a / omega_a; scale_for(k_a, omega_a) gives g back."""
    butyl = material_library()["butyl-60"]
    spring = material_spring(butyl, 20.0)
    g = 1.27e-3  # m^3
    w = spring.tuned_omega(g, J_A)
    f = w / TWO_PI
    assert g * butyl.storage_modulus(f, 20.0) == pytest.approx(J_A * w**2, rel=1e-10)
    k, c, eta = spring.absorber_parameters(g, J_A)
    assert eta == 0.0
    assert c == pytest.approx(butyl.loss_factor(f, 20.0) * k / w, rel=1e-10)
    assert spring.scale_for(k, w) == pytest.approx(g, rel=1e-10)


def test_ring_of_a_constant_material_is_the_hysteretic_loss_factor_design(bench):
    """A layer of constant G (1 + j eta) has k* = g G (1 + j eta): the hysteretic spring with
    k_a = g G. Tuning the ring's g and the loss-factor method's k_a must give the same design
    (to the optimiser's tolerance) and the same comparison with the unconstrained optimum."""
    model, absorbers = bench
    a1, a2 = absorbers
    modulus, eta = 2.0e6, 0.4
    spring = material_spring(constant_material(modulus, eta), 20.0)
    ring = material_design(model, a1, "wheel_left", spring, others=[a2])
    hyst = loss_factor_design(model, a1, "wheel_left", eta, others=[a2])
    assert ring.stiffness == pytest.approx(hyst.stiffness, rel=1e-6)
    assert ring.equivalent_damping_ratio == pytest.approx(hyst.equivalent_damping_ratio, rel=1e-6)
    # the ring is reported by its Kelvin-Voigt equivalent, the hysteretic spring by its eta
    assert ring.loss_factor == 0.0 and hyst.damping == 0.0
    assert ring.optimisation.damping_model == "viscoelastic"
    assert hyst.optimisation.damping_model == "hysteretic"
    for key in (
        "attenuation_db",
        "attenuation_unconstrained_db",
        "attenuation_lost_db",
        "loss_factor_given",
        "loss_factor_needed",
    ):
        assert ring.optimisation.record()[key] == pytest.approx(
            hyst.optimisation.record()[key], abs=1e-5
        ), key


def test_installed_spring_is_the_absorber_it_describes(bench):
    """An installed absorber given by a frequency-dependent spring that is its own
    k_a (1 + j eta) changes nothing: the other absorber's material design and its comparison
    with the unconstrained optimum are the same as with the plain absorber; another spring
    does change them (the spring, not the absorber's k_a, is used)."""
    model, (a1, a2) = bench
    installed = replace(a1, damping=0.0, loss_factor=0.3)
    as_spring = hysteretic_spring(0.3).bound(a1.stiffness)
    plain = material_design(model, a2, "wheel_left", hysteretic_spring(0.2), others=[installed])
    sprung = material_design(
        model, a2, "wheel_left", hysteretic_spring(0.2), others=[installed], springs=[as_spring]
    )
    assert sprung.stiffness == pytest.approx(plain.stiffness, rel=1e-12)
    for key in ("attenuation_db", "attenuation_unconstrained_db", "loss_factor_needed"):
        assert sprung.optimisation.record()[key] == pytest.approx(
            plain.optimisation.record()[key], rel=1e-12
        ), key
    # and the spring is what counts: a stiffer one (A1 detuned x sqrt 2) moves A2's design
    stiffer = hysteretic_spring(0.3).bound(2.0 * a1.stiffness)
    moved = material_design(
        model, a2, "wheel_left", hysteretic_spring(0.2), others=[installed], springs=[stiffer]
    )
    # with A2 at the gear (mode 2's antinode) A1 at the wheel couples less to mode 2: the move
    # is 0.6 %, still 1e10 times the 1e-12 of the identity above
    assert abs(moved.stiffness / plain.stiffness - 1.0) > 1e-3


def test_ring_report_against_the_unconstrained_optimum():
    """dvatool ring on the bench: the unconstrained H-infinity optimum (same J_a, A2 installed)
    attenuates at least as much as the equal-peak ideal and needs less damping than butyl
    gives; the dB lost is that optimum's minus the ring's."""
    config = load_config(CONFIGS / "ltn_inrets_bench_ring.toml")
    result = run_rings(config, material_library(config))
    d = result.designs[0]
    assert d.attenuation_unconstrained_db >= result.modes[0].equal_peak_attenuation_db
    assert d.attenuation_lost_db == pytest.approx(
        d.attenuation_unconstrained_db - d.attenuation_db, abs=1e-6
    )
    assert 0.0 < d.loss_factor_needed < d.loss_factor
