"""The figure of docs/simulate.md "Why the spectrum peaks where it does": the linear model's
rotational velocity of the measured wheel per newton of shaker force, without and with the
absorber, for the torsion-only rig, the lateral DOF alone, the yaw DOF alone, lateral + yaw +
spin (the shipped config before [rig.bending]), the bending modes alone, the shipped config
(lateral + yaw + spin + bending) and the shipped config on a suspension 100 times stiffer (the
bench's adjusting devices holding the wheelset). Linear model only
(:func:`dvatool.simulate.model.linear_rig_response`, the operating point of each variant).

    python docs/scripts/simulate_coupling_figure.py docs/figures/simulate_coupling.png
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np

from dvatool.config import load_config, parse_config
from dvatool.simulate.model import linear_rig_response, linear_velocity_response
from dvatool.simulate.run import rig_setup, simulation

RIG = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_rig.toml"


def variants() -> list[tuple[str, dict]]:
    shipped = load_config(RIG).model_dump(exclude_none=True)
    torsion = copy.deepcopy(shipped)
    for key in ("suspension", "roller", "spin", "bending"):
        torsion["rig"].pop(key, None)
    sus, spin = shipped["rig"]["suspension"], shipped["rig"]["spin"]
    bend = shipped["rig"]["bending"]

    def with_sections(**sections) -> dict:
        raw = copy.deepcopy(torsion)
        raw["rig"].update(copy.deepcopy(sections))
        return raw

    stiff = {
        **sus,
        "longitudinal_stiffness": 100.0 * sus["longitudinal_stiffness"],
        "lateral_stiffness": 100.0 * sus["lateral_stiffness"],
    }
    return [
        ("torsion only", torsion),
        ("lateral DOF alone", with_sections(suspension={**sus, "yaw": False})),
        ("yaw DOF alone", with_sections(suspension={**sus, "lateral": False})),
        ("lateral + yaw + spin (no bending)", with_sections(suspension=sus, spin=spin)),
        ("bending alone", with_sections(bending=bend)),
        ("shipped: lateral + yaw + spin + bending", shipped),
        (
            "shipped, suspension x100 stiffer",
            with_sections(suspension=stiff, spin=spin, bending=bend),
        ),
    ]


def responses(freq: np.ndarray):
    """(label, |v| without, |v| with) per variant. [(rad/s)/N]"""
    out = []
    omega = 2.0 * np.pi * freq
    for label, raw in variants():
        setup = rig_setup(parse_config(raw), str(RIG))
        pair = []
        for with_abs in (False, True):
            sim = simulation(setup, with_absorbers=with_abs)
            if sim.rig.extended:
                v = linear_rig_response(sim.rig, sim.point, omega)
            else:
                absorbers = setup.absorbers if with_abs else []
                v = linear_velocity_response(
                    setup.model, absorbers, setup.contacts, sim.point, omega, speed=setup.speed
                )
            pair.append(np.abs(v[:, setup.measurement]))
        out.append((label, *pair))
    return out


def plot(freq, rows, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for (label, off, on), colour in zip(rows, colours, strict=False):
        ax.plot(freq, 20 * np.log10(off), ":", color=colour, lw=1.4)
        ax.plot(freq, 20 * np.log10(on), "-", color=colour, lw=1.4, label=label)
    ax.axvline(234.49, color="0.5", lw=0.8)
    ax.text(235.5, ax.get_ylim()[0] + 2, "first torsion 234.5 Hz\n(absorber tuning)", fontsize=8)
    ax.axvspan(170, 250, color="0.93", zorder=0)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("wheel_left rotational velocity / shaker force [dB re 1 (rad/s)/N]")
    ax.set_title(
        "Linear rig model: dotted without absorber, solid with absorber (sweep band shaded)"
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main() -> None:
    freq = np.linspace(80.0, 400.0, 3201)
    rows = responses(freq)
    for label, off, on in rows:
        band = (freq >= 170) & (freq <= 250)
        i = int(np.argmax(off[band]))
        print(
            f"{label}: peak without {off[band][i]:.3e} (rad/s)/N at {freq[band][i]:.1f} Hz, "
            f"band ratio {off[band].max() / on[band].max():.3f}"
        )
    plot(freq, rows, sys.argv[1] if len(sys.argv) > 1 else "simulate_coupling.png")


if __name__ == "__main__":
    main()
