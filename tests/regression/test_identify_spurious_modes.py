"""Pinned draws of identify's validation family (tests/validation/identify_family.py, case "no
rigid body, linear spacing": modes at 180 and 390 Hz in a 100-600 Hz band, one at 900 Hz above
it) that used to be identified with a third in-band mode, unwarned, so that an absorber on "mode
1" would have targeted a mode that is not there:

- seeds 98 and 139: a noise bump near the lower edge fitted as a "mode" (108 / 106 Hz,
  effective inertia 6,086 +- 3,951 and 14,936 +- 18,315 kg m^2 against 0.08: a modal compliance
  within its own uncertainty of zero) - now rejected as not significant;
- seed 82: the 900 Hz mode's tail fitted as a heavily damped mode at 588 Hz (zeta 0.157, its
  half-power band 496-680 Hz crossing the band's edge) - now a mode of the model, not numbered
  with the band's modes.
"""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.identify.fit import fit_host, insignificant_modes, resolved_in_band
from tests.validation.identify_family import CASES

CASE = next(c for c in CASES if c.name == "no rigid body, linear spacing")


@pytest.mark.parametrize("seed", [82, 98, 139])
def test_the_two_modes_and_nothing_else(seed):
    f, data = CASE.draw(seed)
    host = fit_host(f, data[0])
    assert host.n_band == 2
    k = host.band_index
    np.testing.assert_allclose(host.frequency_hz[k], [180.0, 390.0], rtol=2e-4)
    np.testing.assert_allclose(host.effective_inertia[k], [0.08, 0.15], rtol=0.02)


def test_resolved_in_band_is_the_half_power_band_inside():
    band = (100.0, 600.0)
    inside = resolved_in_band(
        np.array([180.0, 588.0, 599.0, 594.0, 101.0, 110.0]),
        np.array([0.01, 0.157, 0.005, 0.01, 0.005, 0.05]),
        band,
    )
    assert inside.tolist() == [True, False, False, True, True, True]


def test_insignificant_is_a_compliance_within_two_sigma_of_zero():
    # two modes (ln omega, ln zeta, ln m) and the residual terms; sd(ln m) 0.49 and 0.51
    first = [np.log(2 * np.pi * 180), np.log(0.01), np.log(0.08)]
    second = [np.log(2 * np.pi * 300), np.log(0.01), np.log(50.0)]
    p = np.array(first + second + [0.0, 0.0, 0.0])
    cov = np.diag([1e-6, 1e-4, 0.49**2, 1e-6, 1e-4, 0.51**2, 1.0, 1.0, 1.0])
    assert insignificant_modes(p, cov, (100.0, 600.0)) == pytest.approx([300.0])
    cov[5, 5] = 0.49**2
    assert insignificant_modes(p, cov, (100.0, 600.0)) == []


def test_a_mode_at_the_edge_is_said_and_not_numbered(tmp_path):
    """Seed 82 through ``dvatool identify``: two modes identified, the edge mode a warning."""
    import json

    from typer.testing import CliRunner

    from dvatool.cli import app

    f, data = CASE.draw(82)
    rows = "".join(
        f"{a:.17g},{h.real:.17g},{h.imag:.17g}\n" for a, h in zip(f, data[0], strict=True)
    )
    (tmp_path / "without.csv").write_text("frequency_hz,real,imag\n" + rows)
    (tmp_path / "case.toml").write_text(
        'name = "edge"\n[wheelset]\nrolling_radius = 0.1\n[[measurements]]\nname = "without"\n'
        'file = "without.csv"\nstation = "wheel"\nquantity = "receptance"\n'
    )
    r = CliRunner().invoke(app, ["identify", str(tmp_path / "case.toml"), "-f", "json"])
    assert r.exit_code == 0, r.stderr
    out = json.loads(r.stdout)
    assert [round(m["frequency_hz"]) for m in out["modes"]] == [180, 390]
    assert "the model's mode at 588 Hz (zeta 0.157) has its half-power band 495.7-680.4 Hz" in (
        r.stderr.replace("\n", " ")
    )
