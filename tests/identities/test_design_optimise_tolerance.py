"""The optimiser's tolerances (xatol 1e-5, fatol = 100 xatol^2 = 1e-8) give the figures of the
earlier, tighter search (xatol 1e-6, fatol 1e-10: dvatool 0.1) to within 0.01 dB.

Identity within a stated tolerance: both searches end on the same optimum, the looser one
nearer its tolerance. Checked on the shipped configs with an optimised absorber and on a
family of other wheelsets (the bench with lighter and heavier modal damping, close modes, one
to three absorbers, a robust goal, H2, loss factor, two response stations). The figures: each
optimised absorber's attenuation, its criterion (objective_db), the robust worst case and the
material comparison.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from dvatool.config import load_config, parse_config
from dvatool.design.optimise import Goal, optimise_absorbers
from dvatool.design.run import (
    OPTIMISING_METHODS,
    build_model,
    design_absorbers,
    design_goals,
    response_stations,
)
from dvatool.io.toml import read_toml

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TOLERANCE_DB = 0.01  # the bound for a faster method's figures
OLD = {"xatol": 1e-6}  # dvatool 0.1's search (fatol 100 xatol^2 = 1e-10)


def bench(**changes):
    """ltn_inrets_bench.toml (equal peak) as a dict, modes changed by ``changes``: mode
    index -> {key: value}; "absorbers": the absorber list."""
    data = read_toml(CONFIGS / "ltn_inrets_bench.toml")
    data = copy.deepcopy(data)
    for k, update in changes.items():
        if k == "absorbers":
            data["absorbers"] = update
        elif k == "response_station":
            data["wheelset"]["response_station"] = update
        else:
            data["wheelset"]["modes"][int(k[1:])].update(update)
    return data


A1 = {"name": "A1", "mode": 1, "station": "wheel_left", "inertia_ratio": 0.036}
A2 = {"name": "A2", "mode": 2, "station": "gear", "inertia_ratio": 0.027}
A3 = {"name": "A3", "mode": 1, "station": "wheel_right", "inertia_ratio": 0.02}
HINF, H2 = Goal("h-infinity"), Goal("h2")
ROBUST = Goal("h-infinity", frequency_scatter=0.05)
ELASTOMER = Goal("loss-factor", loss_factor=0.6, damping_model="voigt")

CASES = {
    "bench, both joint": (bench(), [HINF, HINF], True),
    "light damping 0.2 %": (
        bench(m1={"damping_ratio": 0.002}, m2={"damping_ratio": 0.002}),
        [HINF, HINF],
        True,
    ),
    "heavy damping 2 %": (
        bench(m1={"damping_ratio": 0.02}, m2={"damping_ratio": 0.02}),
        [HINF, HINF],
        True,
    ),
    "close modes 234 / 300 Hz": (bench(m2={"frequency": 300.0}), [HINF, HINF], True),
    "one absorber": (bench(absorbers=[A1]), [HINF], True),
    "three absorbers": (bench(absorbers=[A1, A2, A3]), [HINF, HINF, HINF], True),
    "robust A1, joint": (bench(), [ROBUST, HINF], True),
    "h2, joint": (bench(), [H2, H2], True),
    "loss factor A1, h-infinity A2": (bench(), [ELASTOMER, HINF], True),
    "two stations, one by one": (
        bench(response_station=["wheel_left", "wheel_right"]),
        [HINF, HINF],
        False,
    ),
}


def figures(designs) -> dict[str, float]:
    out = {}
    for a in designs:
        o = a.optimisation
        if o is None:
            continue
        out[f"{a.name} attenuation"] = o.attenuation_db
        out[f"{a.name} objective"] = o.objective_db
        if o.robust is not None:
            out[f"{a.name} robust worst"] = o.robust.attenuation_worst_db
        if o.comparison is not None:
            out[f"{a.name} free"] = o.comparison.attenuation_unconstrained_db
    return out


def both(model, start, station, goals, joint):
    new = optimise_absorbers(model, start, station, goals, joint=joint)
    old = optimise_absorbers(model, start, station, goals, joint=joint, **OLD)
    return figures(new), figures(old)


@pytest.mark.parametrize("name", list(CASES))
def test_generated_wheelsets_within_0_01_db_of_the_tight_search(name):
    data, goals, joint = CASES[name]
    for spec in data["absorbers"]:
        spec["method"] = "den-hartog"
    config = parse_config(data, name)
    model = build_model(config)
    start, _ = design_absorbers(config, model)
    station = config.wheelset.response_station
    new, old = both(model, start, station, goals, joint)
    assert new.keys() == old.keys() and new
    for key in new:
        assert new[key] == pytest.approx(old[key], abs=TOLERANCE_DB), key


@pytest.mark.parametrize(
    "file", ["ltn_inrets_bench_optimised.toml", "ltn_inrets_bench_elastomer.toml"]
)
def test_shipped_configs_within_0_01_db_of_the_tight_search(file):
    config = load_config(CONFIGS / file)
    model = build_model(config)
    new = figures(design_absorbers(config, model)[0])
    data = read_toml(CONFIGS / file)
    for spec in data["absorbers"]:  # the equal-peak starts of the optimised absorbers
        if spec.get("method") in OPTIMISING_METHODS:
            spec["method"] = "den-hartog"
            for key in ("loss_factor", "damping_model", "robust"):
                spec.pop(key, None)
    start, _ = design_absorbers(parse_config(data, file), model)
    goals = design_goals(config)
    stations = response_stations(config)
    old = figures(
        optimise_absorbers(model, start, stations, goals, joint=config.design.joint, **OLD)
    )
    assert new.keys() == old.keys() and new
    for key in new:
        assert new[key] == pytest.approx(old[key], abs=TOLERANCE_DB), key
