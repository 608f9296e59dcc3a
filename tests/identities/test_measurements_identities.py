"""Round trips of measurements: quantity conversions, UFF58 (pyuff) == CSV, identified config ->
design == the true model's design (within the propagated uncertainty)."""

from __future__ import annotations

import numpy as np
import pytest

from dvatool.measurements.quantities import QUANTITIES, from_receptance, to_receptance

F_HZ = np.geomspace(120.0, 700.0, 1500)


@pytest.mark.parametrize("quantity", sorted(QUANTITIES))
def test_quantity_round_trip_and_factors(quantity):
    rng = np.random.default_rng(0)
    w = 2 * np.pi * F_HZ
    h = rng.standard_normal(F_HZ.size) + 1j * rng.standard_normal(F_HZ.size)
    q = from_receptance(h, w, quantity, 0.115)
    np.testing.assert_allclose(to_receptance(q, w, quantity, 0.115), h, rtol=1e-14)
    info = QUANTITIES[quantity]
    expected = h * (1j * w) ** info.derivative * (0.115**2 if info.rolling else 1.0)
    np.testing.assert_allclose(q, expected, rtol=1e-14)


def test_accelerance_is_minus_omega_squared_receptance():
    w = 2 * np.pi * F_HZ
    h = np.full(F_HZ.size, 1e-6 - 2e-7j)
    np.testing.assert_allclose(from_receptance(h, w, "accelerance", 1.0), -(w**2) * h)
    np.testing.assert_allclose(from_receptance(h, w, "rolling-mobility", 0.5), 0.25j * w * h)


def _bench_files(tmp_path, fmt):
    """The bench model's receptance at wheel_left without and with the realised absorber (1 %
    noise, seeded) as CSV or as UFF58 written by pyuff, in tmp_path. Frequencies 120-700 Hz by
    0.4 Hz: exact in the 6 digits pyuff's ASCII writer gives an uneven abscissa."""
    import pyuff

    from dvatool import build_model, load_config
    from dvatool.design.absorber import Absorber, rolling_receptance_with
    from dvatool.measurements.readers import write_csv

    root = __import__("pathlib").Path(__file__).resolve().parents[2]
    model = build_model(load_config(root / "configs" / "ltn_inrets_bench.toml"))
    a1 = Absorber("A1", 1, "wheel_left", "given", 2.04722e-3, 3412.4, 1.748)
    f = 120.0 + 0.4 * np.arange(1451)
    rng = np.random.default_rng(5)
    names = []
    for stem, absorbers in (("bench_without", []), ("bench_with", [a1])):
        r = rolling_receptance_with(model, 2 * np.pi * f, "wheel_left", absorbers)
        r = r * (1 + 0.01 * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)))
        if fmt == "csv":
            (tmp_path / f"{stem}.csv").write_text(write_csv(f, r))
            names.append(f"{stem}.csv")
            continue
        dset = pyuff.prepare_58(
            func_type=4, rsp_node=1, rsp_dir=1, ref_node=1, ref_dir=1, data=r, x=f, id1=stem,
            abscissa_spacing=0, abscissa_spec_data_type=18, ordinate_spec_data_type=8,
            orddenom_spec_data_type=13, ordinate_axis_units_lab="m/N",
        )  # fmt: skip
        pyuff.UFF(str(tmp_path / f"{stem}.uff")).write_sets([dset], mode="overwrite")
        names.append(f"{stem}.uff")
    return names


CONFIG = """
name = "bench"
[wheelset]
rolling_radius = 0.115
[[measurements]]
name = "without"
file = "{0}"
station = "wheel_left"
[[measurements]]
name = "with"
file = "{1}"
station = "wheel_left"
absorbers = ["A1"]
[[absorbers]]
name = "A1"
mode = 1
station = "wheel_left"
inertia = 2.04722e-3
"""


def _identify(tmp_path, fmt):
    from dvatool.config import load_config
    from dvatool.identify.report import IdentifyReport
    from dvatool.identify.run import run_identify

    names = _bench_files(tmp_path, fmt)
    cfg = tmp_path / f"{fmt}.toml"
    cfg.write_text(CONFIG.format(*names))
    result = run_identify(load_config(cfg, need_model=False), str(cfg))
    return result, IdentifyReport(result).payload()


def test_uff58_written_by_pyuff_gives_the_same_as_the_csv(tmp_path):
    _, csv_payload = _identify(tmp_path, "csv")
    _, uff_payload = _identify(tmp_path, "uff")
    for a, b in zip(csv_payload["modes"], uff_payload["modes"], strict=True):
        for key in ("frequency_hz", "damping_ratio", "effective_inertia"):
            assert a[key] == pytest.approx(b[key], rel=1e-7)
    a, b = csv_payload["absorbers"][0], uff_payload["absorbers"][0]
    assert a["stiffness"] == pytest.approx(b["stiffness"], rel=1e-7)
    assert a["damping"] == pytest.approx(b["damping"], rel=1e-7)


def test_identified_config_designs_the_true_models_absorber(tmp_path):
    """--write-config, then design: the equal-peak absorber of the identified host equals the
    one of the true model (configs/ltn_inrets_bench.toml, A1 with the realised inertia ratio)
    within 4 uncertainties propagated from f_1 and m_1: k_a = J_a (2 pi f_1 / (1 + lambda))²,
    c_a = 2 zeta_opt(lambda) J_a 2 pi f_1 / (1 + lambda), J_a held, lambda = J_a / m_1."""
    from dvatool.config import load_config
    from dvatool.design.absorber import equal_peak_design
    from dvatool.design.run import run_design
    from dvatool.identify.config_out import identified_config_text

    result, payload = _identify(tmp_path, "csv")
    out = tmp_path / "identified.toml"
    out.write_text(identified_config_text(result, out))
    designed = run_design(load_config(out), str(out)).absorbers[0]
    m1 = payload["modes"][0]
    lam = designed.inertia / 0.0568672  # the realised inertia on the true effective inertia
    ja, ka, ca = equal_peak_design(0.0568672, 234.490, lam)
    assert designed.inertia == pytest.approx(ja, rel=1e-12)
    rel_f = m1["frequency_hz_uncertainty"] / m1["frequency_hz"]
    rel_m = m1["effective_inertia_uncertainty"] / m1["effective_inertia"]
    # lambda = J_a / m: d ln(1 + lambda) = -lambda/(1 + lambda) d ln m
    g = lam / (1 + lam)
    sigma_k = ka * np.hypot(2 * rel_f, 2 * g * rel_m)
    sigma_c = ca * np.hypot(rel_f, (g - 0.5 / (1 + lam)) * rel_m)  # zeta_opt(lambda) too
    assert abs(designed.stiffness - ka) < 4 * sigma_k, (designed.stiffness, ka, sigma_k)
    assert abs(designed.damping - ca) < 4 * sigma_c, (designed.damping, ca, sigma_c)
    assert designed.stiffness == pytest.approx(4140.5, rel=2e-3)  # seed Table 1
