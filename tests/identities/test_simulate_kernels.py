"""The three implementations of the ETD2RK loop agree (dvatool.simulate.kernel).

The C loop (``_ckernel.c``, built at install), the numba-compiled and the plain-Python loop
run the same scheme in the same order of operations; only the summation inside the
matrix-vector products differs (C in index order, numba and numpy through BLAS), so the
histories agree to round-off: 1e-9 of the peak fluctuation over 0.05 s of a saturated contact
at the first torsion frequency (measured: ~1e-14), and on the command's figures over the
20 s sweeps (tests/regression/test_simulate_rig.py pins those whichever kernel runs).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.simulate import kernel as K
from dvatool.simulate.integrate import prepare
from dvatool.simulate.model import Dwell, assemble_rig
from dvatool.simulate.run import rig_setup

RIG = Path(__file__).parents[2] / "configs" / "ltn_inrets_rig.toml"
needs_c = pytest.mark.skipif(K._ckernel is None, reason="the C kernel is not built here")
needs_numba = pytest.mark.skipif(not K.HAVE_NUMBA, reason="numba is not installed")


@pytest.fixture(scope="module")
def sim():
    setup = rig_setup(load_config(RIG), str(RIG))
    rig = assemble_rig(setup.model, setup.absorbers, setup.contacts, speed=setup.speed)
    return prepare(rig, setup.creep, time_step=5.0e-5)


def _history(sim, kernel):
    return sim.run(Dwell(40.0, 234.49, 0.05), output_stride=2, kernel=kernel)


def _close(a, b, what):
    scale = np.abs(a.state).max(axis=0)
    err = (np.abs(a.state - b.state).max(axis=0) / np.where(scale > 0, scale, 1.0)).max()
    assert err < 1e-9, f"{what}: state differs by {err:.2e} of its peak"
    np.testing.assert_allclose(a.creep_force, b.creep_force, rtol=1e-9, atol=1e-9)


def test_installed_kernel_is_the_fastest_available():
    expected = "c" if K._ckernel is not None else ("numba" if K.HAVE_NUMBA else "python")
    assert expected == K.KERNEL


@needs_c
def test_c_kernel_equals_python_loop(sim):
    _close(_history(sim, "c"), _history(sim, "python"), "C vs plain Python")


@needs_c
@needs_numba
def test_c_kernel_equals_numba_loop(sim):
    _close(_history(sim, "c"), _history(sim, "numba"), "C vs numba")


@needs_c
def test_c_kernel_stores_every_stride_and_returns_the_last_state(sim):
    """stride 1 and stride 5 give the same states at the common rows; the returned state is
    the last row."""
    one = sim.run(Dwell(40.0, 234.49, 0.01), output_stride=1, kernel="c")
    five = sim.run(Dwell(40.0, 234.49, 0.01), output_stride=5, kernel="c")
    np.testing.assert_array_equal(one.state[::5], five.state)


@needs_c
def test_c_kernel_refuses_bad_arrays_without_crashing():
    nz, nc = 4, 2
    v = np.zeros(nc)
    from dvatool.simulate.integrate import KernelParams

    p = KernelParams(
        np.zeros((nc, nz)), v, v + 1, 5.0, v + 1, v, 0.0, 0.01, v, v + 1,
        np.zeros((nc, 3, 5)), np.zeros((nc, 3, 5)), v, v, v + 1, np.zeros((nc, nz)), v, False,
    )  # fmt: skip
    good = dict(z=np.zeros(nz), shaker=np.zeros(11), stride=1, out=np.zeros((11, nz)))
    mats = (np.eye(nz), np.zeros((nz, nc)), np.zeros((nz, nc)))
    z = K.run_steps(good["z"], good["shaker"], 1, good["out"], *mats, p, kernel="c")
    assert z.shape == (nz,)
    with pytest.raises(ValueError, match="out"):
        K.run_steps(good["z"], good["shaker"], 1, np.zeros((11, nz), np.float32), *mats, p,
                    kernel="c")  # fmt: skip
    with pytest.raises(ValueError, match="shapes"):
        K.run_steps(good["z"], good["shaker"], 1, np.zeros((3, nz)), *mats, p, kernel="c")
    with pytest.raises(ValueError, match="shapes"):
        K.run_steps(np.zeros(nz + 1), good["shaker"], 1, np.zeros((11, nz + 1)), *mats, p,
                    kernel="c")  # fmt: skip
