"""Found by the batch hardening work: on a fine mesh the first torsion of a soft line was taken
for a second rigid-body mode (a threshold relative to the largest FE eigenvalue)."""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.model.wheelset import Shaft, polar_moment, shaft_line_model, two_inertia_frequency_hz


@pytest.mark.parametrize("elements", [10, 50, 400])
def test_one_rigid_mode_and_the_two_inertia_frequency_on_any_mesh(elements):
    """Two 1e4 kg m^2 discs on a light 1 m, 50 mm shaft: f1 = sqrt(k (J1 + J2) / (J1 J2)) / 2 pi
    (0.50 Hz), the shaft's own inertia (4.8e-3 kg m^2) shifting it by < 1e-6 relative.

    Tolerance: 1e-6 plus the round-off of a dense symmetric eigensolver, |d lambda| <~ eps
    lambda_max (Weyl), relative to lambda_1: fine meshes of a soft line lose digits on its
    first mode (1.6e-4 at 400 elements here), which is why `elements` is capped."""
    shaft = Shaft("a", "b", 1.0, 0.05, 8.1e10, 7850.0, elements=elements)
    model = shaft_line_model(["a", "b"], [1e4, 1e4], [shaft], rolling_radius=0.4)
    assert np.count_nonzero(model.mode_numbers == 0) == 1
    assert list(model.mode_numbers[:3]) == [0, 1, 2]
    k = 8.1e10 * float(polar_moment(0.05)) / 1.0
    expected = two_inertia_frequency_hz(1e4, 1e4, k)
    roundoff = np.finfo(float).eps * model.omega.max() ** 2 / model.omega[1] ** 2
    assert model.frequencies_hz[1] == pytest.approx(expected, rel=1e-6 + roundoff)
