"""The table of docs/simulate.md "How the ratio moves": dvatool's linear rig model.

For variants of configs/ltn_inrets_rig.toml (load balance, friction, creep law, combined creep
and load transfer on/off): the adhesion imbalance Delta, beta/|F_x| at the bound contact, the
contact damping ratio zeta_c of the first torsion, the linear model's peak ratio without/with
the absorber and its cap (contact damping at c_min). Linear model only (no time integration):
the operating point of each variant, then :func:`dvatool.simulate.diagnostics.linear_peak`
over the sweep band. Prints a Markdown table.

    python docs/scripts/simulate_ratio_table.py              # torsion-only variants
    python docs/scripts/simulate_ratio_table.py --multibody  # lateral, yaw, roller, spin
    python docs/scripts/simulate_ratio_table.py --bending    # the wheelset's bending modes
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from dvatool.config import load_config, parse_config
from dvatool.simulate.diagnostics import (
    bound_point,
    contact_damping,
    first_torsion_eigen,
    linear_peak,
)
from dvatool.simulate.model import linear_rig_response
from dvatool.simulate.run import first_torsion_frequency, peak_band, rig_setup, simulation

RIG = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_rig.toml"


MULTIBODY = ("suspension", "roller", "spin", "bending")
ROLLER = {"inertia": 10.0, "radius": 0.3, "drive_stiffness": 1.0e5}  # assumption (docs)


def wide_band(raw: dict, lo: float = 100.0, hi: float = 400.0) -> tuple[float, float]:
    """Where the linear model's response of the measured wheel (without absorber) peaks over
    ``lo``-``hi`` Hz, and the ratio of its maxima there without/with the absorber. [Hz], [-]"""
    setup = rig_setup(parse_config(raw), str(RIG))
    freq = np.linspace(lo, hi, 3001)
    omega = 2.0 * np.pi * freq
    peaks = []
    for with_abs in (False, True):
        sim = simulation(setup, with_absorbers=with_abs)
        if sim.rig.extended:
            v = np.abs(linear_rig_response(sim.rig, sim.point, omega)[:, setup.measurement])
        else:
            from dvatool.simulate.model import linear_velocity_response

            absorbers = setup.absorbers if with_abs else []
            v = np.abs(
                linear_velocity_response(
                    setup.model, absorbers, setup.contacts, sim.point, omega, speed=setup.speed
                )[:, setup.measurement]
            )
        peaks.append(v)
    return float(freq[np.argmax(peaks[0])]), float(peaks[0].max() / peaks[1].max())


def row(raw: dict) -> tuple[float, ...]:
    setup = rig_setup(parse_config(raw), str(RIG))
    band = peak_band(setup.excitation, first_torsion_frequency(setup.model))
    freq = np.linspace(band[0], band[1], 4001)
    omega = 2.0 * np.pi * freq
    peaks, caps = [], []
    for with_abs in (False, True):
        sim = simulation(setup, with_absorbers=with_abs)
        absorbers = setup.absorbers if with_abs else []
        d = contact_damping(setup.model, setup.contacts, sim.point, setup.law, speed=setup.speed)
        if not with_abs:
            f1, zeta1 = first_torsion_eigen(sim.rig, sim.point)
        for out, point in ((peaks, sim.point), (caps, bound_point(sim.point, d))):
            if sim.rig.extended:
                v = np.abs(linear_rig_response(sim.rig, point, omega)[:, setup.measurement])
                out.append(float(v.max()))
                if out is peaks and not with_abs:
                    f_peak = float(freq[np.argmax(v)])
                continue
            if out is peaks and not with_abs:
                from dvatool.simulate.model import linear_velocity_response

                v = linear_velocity_response(
                    setup.model, [], setup.contacts, point, omega, speed=setup.speed
                )
                f_peak = float(freq[np.argmax(np.abs(v[:, setup.measurement]))])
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
        zeta1,
        f1,
        f_peak,
        peaks[0] / peaks[1],
        caps[0] / caps[1],
    )


def multibody_variants() -> list[tuple[str, dict]]:
    """The multibody extension: each effect alone and all together, and its assumptions."""
    shipped = load_config(RIG).model_dump(exclude_none=True)
    torsion = copy.deepcopy(shipped)
    for key in MULTIBODY:
        torsion["rig"].pop(key, None)
    sus, spin = shipped["rig"]["suspension"], shipped["rig"]["spin"]
    out = [("torsion only (no suspension, roller, spin; before this change)", torsion)]

    def variant(label: str, **sections) -> dict:
        raw = copy.deepcopy(torsion)
        raw["rig"].update(copy.deepcopy(sections))
        out.append((label, raw))
        return raw

    variant("lateral DOF alone", suspension={**sus, "yaw": False})
    variant("yaw DOF alone", suspension={**sus, "lateral": False})
    variant("roller inertia and drive compliance alone", roller=ROLLER)
    variant("spin alone", spin=spin)
    variant("lateral + yaw (suspension)", suspension=sus)
    variant("shipped config: lateral + yaw + spin", suspension=sus, spin=spin)
    variant("all together (+ roller)", suspension=sus, spin=spin, roller=ROLLER)
    for factor in (0.5, 2.0, 10.0, 100.0):
        k = sus["longitudinal_stiffness"] * factor
        variant(
            f"shipped, longitudinal (yaw) stiffness x{factor:g} = {k:.3g} N/m",
            suspension={**sus, "longitudinal_stiffness": k},
            spin=spin,
        )
    for label, keys in (
        ("lateral", ("lateral_stiffness",)),
        ("longitudinal and lateral", ("longitudinal_stiffness", "lateral_stiffness")),
    ):
        stiff = {**sus, **{k: 100.0 * sus[k] for k in keys}}
        variant(f"shipped, {label} stiffness x100", suspension=stiff, spin=spin)
    for inertia in (0.4, 1.0):
        variant(
            f"shipped, yaw inertia {inertia} kg m²",
            suspension={**sus, "yaw_inertia": inertia},
            spin=spin,
        )
    for mass in (15.0, 30.0):
        variant(
            f"shipped, wheelset mass {mass:g} kg",
            suspension={**sus, "wheelset_mass": mass},
            spin=spin,
        )
    for k in (5e5, 2e6):
        variant(
            f"shipped, lateral stiffness {k:.3g} N/m",
            suspension={**sus, "lateral_stiffness": k},
            spin=spin,
        )
    for mu in (0.2, 0.4):
        raw = variant(f"shipped, friction μ = {mu}", suspension=sus, spin=spin)
        raw["creep"]["friction"] = mu
    return out


def bending_variants() -> list[tuple[str, dict]]:
    """[rig.bending]: each plane alone on the torsion-only rig and on the multibody rig, all
    together, and the assumptions' ranges (frequency, damping, the shaker's point)."""
    shipped = load_config(RIG).model_dump(exclude_none=True)
    torsion = copy.deepcopy(shipped)
    for key in MULTIBODY:
        torsion["rig"].pop(key, None)
    sus, spin, bend = (shipped["rig"][k] for k in ("suspension", "spin", "bending"))

    def plane(name: str) -> dict:
        return {**bend, "modes": [m for m in bend["modes"] if m["plane"] == name]}

    def scaled(factor: float = 1.0, zeta: float | None = None) -> dict:
        modes = [
            {**m, "frequency": m["frequency"] * factor,
             "damping_ratio": m["damping_ratio"] if zeta is None else zeta}
            for m in bend["modes"]
        ]  # fmt: skip
        return {**bend, "modes": modes}

    out = [("torsion only (no suspension, roller, spin, bending)", torsion)]

    def variant(label: str, **sections) -> dict:
        raw = copy.deepcopy(torsion)
        raw["rig"].update(copy.deepcopy(sections))
        out.append((label, raw))
        return raw

    variant("vertical bending alone", bending=plane("vertical"))
    variant("lateral bending alone", bending=plane("lateral"))
    variant("bending alone (both planes)", bending=bend)
    variant("lateral + yaw + spin (shipped before bending)", suspension=sus, spin=spin)
    variant("lateral + yaw + spin + vertical bending", suspension=sus, spin=spin,
            bending=plane("vertical"))  # fmt: skip
    variant("lateral + yaw + spin + lateral bending", suspension=sus, spin=spin,
            bending=plane("lateral"))  # fmt: skip
    variant("shipped: lateral + yaw + spin + bending", suspension=sus, spin=spin, bending=bend)
    variant("all together (+ roller)", suspension=sus, spin=spin, bending=bend, roller=ROLLER)
    for factor in (200.0 / 233.577, 260.0 / 233.577, 330.0 / 233.577):
        variant(
            f"shipped, bending frequencies x{factor:.3f} (first {233.577 * factor:.0f} Hz)",
            suspension=sus,
            spin=spin,
            bending=scaled(factor),
        )
    for zeta in (0.005, 0.03):
        variant(f"shipped, bending damping ratio {zeta}", suspension=sus, spin=spin,
                bending=scaled(zeta=zeta))  # fmt: skip
    above = {**bend}
    above.pop("shaker_arm")
    variant("shipped, the shaker above its contact (arm = b0)", suspension=sus, spin=spin,
            bending={**above, "modes": [
                {**m, "axle_box_shape": m["shape"]} if m["plane"] == "vertical" else m
                for m in bend["modes"]]})  # fmt: skip
    return out


def variants() -> list[tuple[str, dict]]:
    base = load_config(RIG).model_dump(exclude_none=True)
    for key in MULTIBODY:
        base["rig"].pop(key, None)
    out = [("torsion only, combined creep, load transfer 214.7 N", base)]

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
    import sys

    which = multibody_variants if "--multibody" in sys.argv else variants
    if "--bending" in sys.argv:
        which = bending_variants
    wide = which is bending_variants
    extra = " peak 100–400 Hz at [Hz] | ratio 100–400 Hz |" if wide else ""
    print(
        "| variant | Δ [-] | β/\\|F_x\\| [-] | ζ_c [-] | ζ₁ [-] | f₁ [Hz] | linear peak at [Hz] "
        "| linear ratio | cap |" + extra
    )
    print("|---|---|---|---|---|---|---|---|---|" + ("---|---|" if wide else ""))
    for label, raw in which():
        delta, b_f, zeta, zeta1, f1, f_pk, ratio, cap = row(raw)
        more = ""
        if wide:
            f_wide, r_wide = wide_band(raw)
            more = f" {f_wide:.1f} | {r_wide:.3f} |"
        print(
            f"| {label} | {delta:.4f} | {b_f:.3g} | {zeta:.3f} | {zeta1:.3f} | {f1:.1f} "
            f"| {f_pk:.1f} | {ratio:.3f} | {cap:.3f} |" + more
        )


if __name__ == "__main__":
    main()
