"""A config is validated by the model of the keys it gives (``dvatool.config._model_of``):
the same config, the same dump and the same problem lines as the whole :class:`Config`
(issue 29: pydantic builds the validators of the sections present only)."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import pytest
from pydantic import ValidationError

from dvatool.config import Config, _model_of, _sections, parse_config
from dvatool.io.problems import ConfigError, problems_from_validation
from dvatool.io.toml import read_toml
from dvatool.plausibility import plausibility_warnings

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted((ROOT / "configs").glob("*.toml"))


def _whole_problems(data: dict) -> list[str]:
    """The problem lines of validating ``data`` with the whole ``Config``, as parse_config
    renders them (schema problems only)."""
    try:
        Config.model_validate(data)
    except ValidationError as exc:
        return ConfigError("f.toml", problems_from_validation(exc, Config)).lines()
    return []


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_a_shipped_config_is_the_same_config(path):
    data = read_toml(path)
    partial = parse_config(data, str(path))
    whole = Config.model_validate(data)
    assert isinstance(partial, Config)
    assert list(type(partial).model_fields) == list(Config.model_fields)  # the same key order
    assert partial.model_dump() == whole.model_dump()
    assert partial.model_dump_json() == whole.model_dump_json()
    assert partial.model_dump(mode="json", exclude_none=True) == whole.model_dump(
        mode="json", exclude_none=True
    )
    assert plausibility_warnings(partial) == plausibility_warnings(whole)


def test_a_partial_model_leaves_out_only_what_the_file_leaves_out():
    data = read_toml(ROOT / "configs" / "ltn_inrets_bench.toml")
    model = _model_of(_sections(data))
    assert model is not Config and issubclass(model, Config) and model.__name__ == "Config"
    assert model.model_fields["wheelset"].annotation is Config.model_fields["wheelset"].annotation
    assert model.model_fields["absorbers"].annotation is Config.model_fields["absorbers"].annotation
    assert model.model_fields["rig"].annotation is not Config.model_fields["rig"].annotation
    config = parse_config(data)
    assert config.rig is None and config.materials == {} and config.measurements == []
    assert config.design == Config.model_fields["design"].default
    assert _model_of(frozenset(Config.model_fields)) is Config  # every key given: Config


def test_a_partial_config_pickles_and_copies():
    config = parse_config(read_toml(ROOT / "configs" / "ltn_inrets_bench.toml"))
    again = pickle.loads(pickle.dumps(config))
    assert type(again) is type(config) and again == config
    assert copy.deepcopy(config) == config
    moved = config.model_copy(update={"rig": None})
    assert moved.model_dump() == config.model_dump()


BAD = [
    {"wheelset": {"rolling_radus": 0.1}},  # typo'd key, missing key
    {"wheelset": {"rolling_radius": "big"}, "trak": {}},  # wrong type, unknown section
    {"wheelset": {"rolling_radius": -1.0}, "rig": {"speed": "fast"}},  # a present section
    {"wheelset": {"rolling_radius": 0.1}, "absorbers": [{"mode": "x", "bogus": 1}]},
    {"wheelset": {"rolling_radius": 0.1}, "sensitivity": {"threshold_dB": 1}},
    {"wheelset": 5, "design": {"method": 5}, "criteria": {"min_atenuation_db": 3}},
    {"wheelset": {"rolling_radius": 0.1}, "operation": {"speed": "fast"}, "service": 1},
    {"wheelset": {"rolling_radius": 0.1}, "materials": {"m": {"kind": "nope"}}},
    {"wheelset": {"rolling_radius": 0.1}, "measurements": [{}], "track": []},
    {"name": 3},
]


@pytest.mark.parametrize("data", BAD)
def test_a_bad_document_has_the_problem_lines_of_the_whole_config(data):
    whole = _whole_problems(copy.deepcopy(data))
    assert whole  # every document above is bad
    with pytest.raises(ConfigError) as exc:
        parse_config(copy.deepcopy(data), "f.toml")
    assert exc.value.lines() == whole
