"""The numpy generalised eigensolver of the shaft line (Cholesky reduction) against
``scipy.linalg.eigh(K, M)`` (LAPACK sygvd): same eigenvalues and M-orthonormal eigenvectors to
1e-10 (both are exact up to round-off for these well-conditioned matrices)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh

from dvatool.config import load_config
from dvatool.design.run import build_model
from dvatool.model.wheelset import generalised_eigh
from tests.conftest import CONFIGS


@pytest.mark.parametrize("elements", [None, 16])
def test_generalised_eigh_equals_scipy(elements):
    config = load_config(CONFIGS / "metro_wheelset.toml")
    model = build_model(config)
    k, m = model.fe_matrices["stiffness"], model.fe_matrices["mass"]
    if elements is not None:  # a finer random-ish line of the same kind
        rng = np.random.default_rng(3)
        n = 4 * elements
        d = np.diff(np.eye(n), axis=0)
        k = d.T @ np.diag(rng.uniform(1e6, 3e6, n - 1)) @ d
        m = np.diag(rng.uniform(0.5, 30.0, n)) + 0.01 * (d.T @ d)
    lam, v = generalised_eigh(k, m)
    ref_lam, ref_v = eigh(k, m)
    scale = np.max(np.abs(ref_lam))
    np.testing.assert_allclose(lam, ref_lam, rtol=1e-10, atol=1e-10 * scale)
    np.testing.assert_allclose(v.T @ m @ v, np.eye(len(lam)), atol=1e-10)
    # eigenvectors agree up to sign (the eigenvalues are simple)
    signs = np.sign(np.sum(v * ref_v, axis=0))
    np.testing.assert_allclose(v * signs, ref_v, atol=1e-10 * np.max(np.abs(ref_v)))


def test_modes_command_needs_no_scipy():
    import subprocess
    import sys

    code = (
        "import sys; from dvatool.cli import app; "
        "sys.argv = ['dvatool', 'modes', sys.argv[1], '-f', 'json'];\n"
        "try:\n    app()\nexcept SystemExit:\n    pass\n"
        "print('scipy' in sys.modules, file=sys.stderr)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(CONFIGS / "metro_wheelset.toml")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stderr.strip().splitlines()[-1] == "False"
    assert '"frequency_hz"' in out.stdout
