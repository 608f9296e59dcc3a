"""The scaling table covers every numeric key of the schema and of the results (docs/scaling.md).

The schema is walked generically (every field of every nested section, array and free-keyed
table of :class:`dvatool.config.Config`), so a numeric key added to the schema later without a
line in ``dvatool.scaling.rules.SCALING_TABLE`` fails here instead of being left unscaled. The
input lines are derived from the Quantity each field declares (tests/unit/test_field_metadata.py);
this walk is written independently of that derivation, so the two check each other.
"""

from __future__ import annotations

import enum
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal

import pytest
from pydantic import BaseModel

from dvatool import units
from dvatool.config import Config, load_config, parse_config
from dvatool.design.report import DesignReport
from dvatool.design.run import build_model, run_design
from dvatool.io.fields import NotInFile
from dvatool.model.report import ModesReport
from dvatool.scaling import rules as scaling
from dvatool.scaling.rules import ANY, ITEM, TABLE, pattern_segments, pattern_text
from dvatool.scaling.scale import numeric_leaves, scale_tree, with_dimensional_defaults

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _numeric_type(annotation: Any) -> bool:
    if isinstance(annotation, type):
        if issubclass(annotation, bool | enum.Enum):
            return False
        return issubclass(annotation, int | float)
    if typing.get_origin(annotation) is Literal:
        return any(
            isinstance(a, int | float) and not isinstance(a, bool)
            for a in typing.get_args(annotation)
        )
    return False


def schema_keys(annotation: Any, prefix: tuple[str, ...] = ()) -> set[tuple[str, ...]]:
    """Key patterns of every numeric leaf reachable from a type annotation."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        return schema_keys(typing.get_args(annotation)[0], prefix)
    if origin in (typing.Union, types.UnionType):
        out: set[tuple[str, ...]] = set()
        for arg in typing.get_args(annotation):
            if arg is not type(None):
                out |= schema_keys(arg, prefix)
        return out
    if origin in (list, tuple, set, frozenset):
        out = set()
        for arg in typing.get_args(annotation):
            if arg is not Ellipsis:
                out |= schema_keys(arg, (*prefix, ITEM))
        return out
    if origin is dict:
        return schema_keys(typing.get_args(annotation)[1], (*prefix, ANY))
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        out = set()
        for name, field in annotation.model_fields.items():
            if any(isinstance(m, NotInFile) for m in field.metadata):
                continue  # no key of the file (criteria.registered: filled from other keys)
            out |= schema_keys(field.annotation, (*prefix, field.alias or name))
        return out
    if _numeric_type(annotation):
        return {prefix}
    if annotation in (str, bool, type(None)) or typing.get_origin(annotation) is Literal:
        return set()
    if isinstance(annotation, type) and issubclass(annotation, enum.Enum | Path):
        return set()  # choices by name, file paths
    raise AssertionError(f"schema walk: unknown annotation {annotation!r} at {prefix}")


SCHEMA_KEYS = {pattern_text(k) for k in schema_keys(Config)}
TOML_KEYS = {r.key for r in TABLE.scope("toml").rules}


def test_schema_walk_finds_the_known_keys():
    # the walk itself must work, or the coverage test below could pass vacuously
    for key in (
        "wheelset.rolling_radius",
        "wheelset.modes[].shape.*",
        "wheelset.shafts[].elements",
        "wheelset.damping.ratios[]",
        "absorbers[].stiffness",
    ):
        assert key in SCHEMA_KEYS
    assert "wheelset.shafts[].between[]" not in SCHEMA_KEYS  # station names, not numbers
    assert "absorbers[].method" not in SCHEMA_KEYS


def test_schema_walk_sees_a_new_numeric_key():
    from dvatool.io.fields import Positive, Section

    class Ring(Section):
        outer_radius: Positive
        label: str = ""

    class Extended(Config):
        rings: list[Ring] = []

    keys = {pattern_text(k) for k in schema_keys(Extended)}
    assert keys - SCHEMA_KEYS == {"rings[].outer_radius"}


def test_every_numeric_schema_key_has_an_exponent():
    missing = sorted(SCHEMA_KEYS - TOML_KEYS)
    assert not missing, (
        f"numeric config keys without a scaling exponent: {missing}; declare a Quantity on "
        "each field (docs/architecture.md 'Field metadata'; physics.md §5 gives the dimensions)"
    )


def test_no_stale_input_rules():
    from dvatool.criteria import CRITERIA, CriteriaSpec

    # a registered analysis' [criteria] keys are keys of the file, not fields of the schema
    registered = {
        f"criteria.{k}{tail}"
        for k in CRITERIA
        if k not in CriteriaSpec.model_fields
        for tail in ("", ".*")
    }
    stale = sorted(TOML_KEYS - SCHEMA_KEYS - registered)
    assert not stale, f"SCALING_TABLE lists config keys the schema does not have: {stale}"


def test_exponents_are_those_of_physics_md_section_5():
    expected = {
        units.LENGTH: 1,
        units.MASS: 3,
        units.INERTIA: 5,
        units.TORSIONAL_STIFFNESS: 3,
        units.TORSIONAL_DAMPING: 4,
        units.LINEAR_STIFFNESS: 1,
        units.LINEAR_DAMPING: 2,
        units.FORCE: 2,
        units.TORQUE: 3,
        units.FREQUENCY: -1,
        units.ANGULAR_SPEED: -1,
        units.TIME: 1,
        units.SPEED: 0,
        units.MODULUS: 0,
        units.DENSITY: 0,
        units.LINEAR_RECEPTANCE: -1,
        units.ROTATIONAL_RECEPTANCE: -3,
        units.RATIO: 0,
        units.COUNT: 0,
    }
    got = {d: d.exponent for d in expected}
    assert got == expected


def test_counts_are_not_scaled():
    counts = {r.key for r in scaling.SCALING_TABLE if r.dimension.count}
    assert {"wheelset.shafts[].elements", "absorbers[].mode", "modes[].index"} <= counts
    assert all(r.dimension.exponent == 0 for r in scaling.SCALING_TABLE if r.dimension.count)


def test_pattern_segments_round_trip():
    for rule in scaling.SCALING_TABLE:
        assert pattern_text(pattern_segments(rule.key)) == rule.key
    assert pattern_segments("wheelset.modes[].shape.*") == (
        "wheelset",
        "modes",
        ITEM,
        "shape",
        ANY,
    )


def test_lookup_by_location():
    table = TABLE.scope("toml")
    assert table.lookup(("wheelset", "modes", 2, "frequency")).dimension is units.FREQUENCY
    assert table.lookup(("wheelset", "modes", 0, "shape", "gear")).dimension is units.SHAPE
    assert table.lookup(("wheelset", "damping", "ratios", 3)).dimension is units.DAMPING_RATIO
    assert table.lookup(("wheelset", "modes", "x", "frequency")) is None  # not an index
    assert table.lookup(("wheelset", "nonsense")) is None


def test_duplicate_rule_is_refused():
    rule = scaling.Rule("toml", "wheelset.rolling_radius", units.LENGTH)
    with pytest.raises(ValueError, match="twice"):
        scaling.ScalingTable((rule, rule))


def _payloads() -> list[dict]:
    out = []
    for name in (
        "ltn_inrets_bench.toml",
        "ltn_inrets_bench_realised.toml",
        "metro_wheelset.toml",
        "ltn_inrets_bench_optimised.toml",  # h-infinity, joint
        "ltn_inrets_bench_elastomer.toml",  # loss-factor, robust
    ):
        config = load_config(CONFIGS / name)
        out.append(DesignReport(run_design(config)).payload())
        out.append(ModesReport(build_model(config)).payload())
    # a hysteretic absorber: the design JSON then has loss_factor
    raw = load_config(CONFIGS / "ltn_inrets_bench_realised.toml").model_dump(exclude_none=True)
    raw["absorbers"][0]["loss_factor"] = 0.2
    out.append(DesignReport(run_design(parse_config(raw))).payload())
    # an h2 design: its objective has its own dimension
    raw = load_config(CONFIGS / "ltn_inrets_bench.toml").model_dump(exclude_none=True)
    raw["absorbers"] = raw["absorbers"][:1]
    raw["absorbers"][0]["method"] = "h2"
    out.append(DesignReport(run_design(parse_config(raw))).payload())
    out.append(_simulate_payload())
    # several response stations: the per-station records
    raw = load_config(CONFIGS / "ltn_inrets_bench.toml").model_dump(exclude_none=True)
    raw["wheelset"]["response_station"] = ["wheel_left", "wheel_right"]
    out.append(DesignReport(run_design(parse_config(raw))).payload())
    # dvatool place
    from dvatool.placement.report import PlacementReport
    from dvatool.placement.study import run_placement

    for name in ("ltn_inrets_bench.toml", "ltn_inrets_bench_optimised.toml"):  # + searches
        out.append(PlacementReport(run_placement(load_config(CONFIGS / name))).payload())
    out += _measured_payloads()
    out.append(_bending_payload())
    return out


def _bending_payload() -> dict:
    """dvatool modes --bending on the Stockholm-like wheelset."""
    from dvatool.model.bending import bending_modes, shaft_line_of
    from dvatool.model.bending_report import BendingModesReport
    from dvatool.model.build import build_model
    from dvatool.model.report import ModesReport

    config = load_config(CONFIGS / "stockholm_metro_curve.toml")
    stations, shafts = shaft_line_of(config.wheelset)
    modes = bending_modes(stations, shafts, count=3)
    return BendingModesReport(ModesReport(build_model(config), count=3), modes).payload()


def _simulate_payload() -> dict:
    """dvatool simulate on the rig config (combined creep, load transfer), a 0.05 s dwell."""
    from dataclasses import replace

    from dvatool.simulate.model import Dwell
    from dvatool.simulate.report import SimulateReport
    from dvatool.simulate.run import rig_setup, run_cases

    setup = rig_setup(load_config(CONFIGS / "ltn_inrets_rig.toml"))
    setup = replace(setup, excitation=Dwell(40.0, 234.0, 0.05))
    return SimulateReport("rig", setup, run_cases(setup)).payload()


def _measured_payloads() -> list[dict]:
    """dvatool identify on the example, and dvatool design with its measurements."""
    from dvatool.identify.report import IdentifyReport
    from dvatool.identify.run import run_identify
    from dvatool.measurements.attenuation import MeasuredDesignReport

    example = CONFIGS.parent / "examples" / "measured" / "bench_identify.toml"
    result = run_identify(load_config(example, need_model=False), str(example))
    design = run_design(load_config(CONFIGS / "ltn_inrets_bench_realised.toml"))
    measured = [result.without, *result.with_absorbers]
    return [
        IdentifyReport(result).payload(),
        MeasuredDesignReport(DesignReport(design), measured).payload(),
    ]


def test_every_numeric_result_key_has_an_exponent_and_no_json_rule_is_stale():
    table = TABLE.scope("json")
    used: set[str] = set()
    missing: set[str] = set()
    for payload in _payloads():
        for loc, _ in numeric_leaves(payload):
            rule = table.lookup(loc)
            if rule is None:
                missing.add(str(loc))
            else:
                used.add(rule.key)
    assert not missing, f"result keys without a scaling exponent: {sorted(missing)}"
    assert not ({r.key for r in table.rules} - used), "JSON rules no result uses"


def test_csv_columns_have_exponents():
    """The CSV scope is the receptance table's columns and the roughness files' (both forms
    that ``dvatool diagnose --roughness`` reads), nothing else."""
    from dvatool.diagnose.roughness import FORMS

    report = DesignReport(run_design(load_config(CONFIGS / "ltn_inrets_bench.toml")))
    headers = {c.header for c in report.receptance_table(points=5).columns}
    roughness = {c for cols in FORMS.values() for c in cols}
    assert headers | roughness == {r.key for r in TABLE.scope("csv").rules}


def test_defaults_that_scale_are_written_out():
    """A default that scales must appear in the scaled file, else it would come back unscaled."""
    rules = (
        scaling.Rule("toml", "a.x", units.LENGTH),
        scaling.Rule("toml", "a.length", units.LENGTH),
        scaling.Rule("toml", "a.bore", units.LENGTH),
        scaling.Rule("toml", "a.ratio", units.RATIO),
        scaling.Rule("toml", "b[].force", units.FORCE),
        scaling.Rule("toml", "c.count", units.COUNT),
    )
    table = scaling.ScalingTable(rules)
    raw = {"a": {"x": 1.0}, "b": [{}, {"force": 2.0}]}
    full = {
        "a": {"x": 1.0, "length": 2.0, "bore": 0.0, "ratio": 0.5},
        "b": [{"force": 40.0}, {"force": 2.0}],
        "c": {"count": 10},
        "name": "text",
    }
    got = with_dimensional_defaults(raw, full, table)
    assert got == {"a": {"x": 1.0, "length": 2.0}, "b": [{"force": 40.0}, {"force": 2.0}]}
    scaled, problems = scale_tree(got, 0.5, table)
    assert not problems
    assert scaled == {"a": {"x": 0.5, "length": 1.0}, "b": [{"force": 10.0}, {"force": 0.5}]}


def test_scale_tree_reports_keys_without_rule_and_keeps_types():
    table = TABLE.scope("toml")
    doc = {"wheelset": {"rolling_radius": 1, "shafts": [{"elements": 10, "spin": 3.0}]}}
    scaled, problems = scale_tree(doc, 0.5, table)
    assert [p.render("f.toml") for p in problems] == [
        "f.toml: wheelset.shafts[0].spin: no scaling exponent for this key "
        "(dvatool scale --explain)"
    ]
    assert scaled["wheelset"]["rolling_radius"] == 0.5
    assert type(scaled["wheelset"]["shafts"][0]["elements"]) is int
