"""The table of docs/simulate.md "How the ratio moves": dvatool's linear rig model.

For variants of configs/ltn_inrets_rig.toml (load balance, friction, creep law, combined creep
and load transfer on/off): the adhesion imbalance Delta, beta/|F_x| at the bound contact, the
contact damping ratio zeta_c of the first torsion, the linear model's peak ratio without/with
the absorber and its cap (contact damping at c_min). Linear model only (no time integration):
the operating point of each variant, then :func:`dvatool.simulate.diagnostics.linear_peak`
over the sweep band. Prints a Markdown table.

    python docs/scripts/simulate_ratio_table.py
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from dvatool.config import load_config, parse_config
from dvatool.simulate.diagnostics import bound_point, contact_damping, linear_peak
from dvatool.simulate.run import first_torsion_frequency, peak_band, rig_setup, simulation

RIG = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_rig.toml"


def row(raw: dict) -> tuple[float, float, float, float, float]:
    setup = rig_setup(parse_config(raw), str(RIG))
    band = peak_band(setup.excitation, first_torsion_frequency(setup.model))
    omega = 2.0 * np.pi * np.linspace(band[0], band[1], 4001)
    peaks, caps = [], []
    for with_abs in (False, True):
        sim = simulation(setup, with_absorbers=with_abs)
        absorbers = setup.absorbers if with_abs else []
        d = contact_damping(setup.model, setup.contacts, sim.point, setup.law, speed=setup.speed)
        for out, point in ((peaks, sim.point), (caps, bound_point(sim.point, d))):
            out.append(
                linear_peak(
                    setup.model,
                    absorbers,
                    setup.contacts,
                    point,
                    omega,
                    setup.measurement,
                    speed=setup.speed,
                )
            )
    k = d.bound_contact
    return (
        d.adhesion_imbalance,
        float(d.creep_slope_over_force[k]),
        d.contact_damping_ratio,
        peaks[0] / peaks[1],
        caps[0] / caps[1],
    )


def variants() -> list[tuple[str, dict]]:
    base = load_config(RIG).model_dump(exclude_none=True)
    out = [("shipped config (combined creep, load transfer 214.7 N)", base)]

    def variant(label: str, edit) -> None:
        raw = copy.deepcopy(base)
        edit(raw)
        out.append((label, raw))

    def longitudinal(raw: dict) -> None:
        raw["creep"]["combined"] = False
        raw["rig"].pop("lateral_creep_coefficient", None)

    def no_transfer(raw: dict) -> None:
        raw["rig"].pop("lateral_force_height", None)
        raw["rig"].pop("half_gauge", None)

    variant("combined creep, no load transfer", no_transfer)
    variant("longitudinal creep, load transfer", longitudinal)
    variant(
        "longitudinal creep, no load transfer (before this change)",
        lambda r: (longitudinal(r), no_transfer(r)),
    )
    for dn in (100.0, 33.0, 10.0, 0.0, -10.0, -40.0):

        def loads(raw: dict, dn: float = dn) -> None:
            longitudinal(raw)
            no_transfer(raw)
            raw["rig"]["wheel_loads"] = [3125.0 - dn, 3125.0 + dn]

        variant(f"longitudinal, no transfer, {dn:+.0f} N moved onto the smaller wheel", loads)
    for mu in (0.2, 0.4, 0.5):
        variant(f"friction μ = {mu}", lambda r, mu=mu: r["creep"].update(friction=mu))
        variant(
            f"friction μ = {mu}, longitudinal, no transfer",
            lambda r, mu=mu: (r["creep"].update(friction=mu), longitudinal(r), no_transfer(r)),
        )
    for law in ("exponential", "shen-hedrick-elkins"):
        variant(f"law {law}", lambda r, law=law: r["creep"].update(law=law))
        variant(
            f"law {law}, longitudinal, no transfer",
            lambda r, law=law: (r["creep"].update(law=law), longitudinal(r), no_transfer(r)),
        )
    variant(
        "Polach k_A = k_S = 0.3",
        lambda r: r["creep"].update(adhesion_reduction=0.3, slip_reduction=0.3),
    )
    return out


def main() -> None:
    print("| variant | Δ [-] | β/\\|F_x\\| [-] | ζ_c [-] | linear ratio | cap |")
    print("|---|---|---|---|---|---|")
    for label, raw in variants():
        delta, b_f, zeta, ratio, cap = row(raw)
        print(f"| {label} | {delta:.4f} | {b_f:.3g} | {zeta:.3f} | {ratio:.3f} | {cap:.3f} |")


if __name__ == "__main__":
    main()
