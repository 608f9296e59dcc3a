"""Hardening: mutated configs, bad paths and numerical edge cases never give a traceback,
NaN in the output or a partial file."""

from __future__ import annotations

import copy
import json
import math
import os
import string
import tomllib
from pathlib import Path
from typing import Any

import pytest
import tomli_w
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.io.problems import key_path

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BASES: dict[str, dict[str, Any]] = {
    p.stem: tomllib.loads(p.read_text()) for p in sorted(CONFIGS.glob("*.toml"))
}
BASES["ltn_inrets_bench"]["criteria"] = {"min_attenuation_db": {"1": 15.0}, "min_yield": 0.9}

# tables whose keys are the user's own names (stations, mode numbers): an added key is data
FREE_KEYS = ("shape", "min_attenuation_db", "min_worst_case_attenuation_db")
KINDS = ("wrong_type", "negative", "zero", "nan", "huge", "tiny", "missing", "unknown", "nesting")
# mutations after which the message must name the mutated key path
NAMES_THE_PATH = ("wrong_type", "nan", "unknown")


def value_paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += value_paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += value_paths(v, (*prefix, i))
    return out


def get(doc: Any, path: tuple) -> Any:
    for part in path:
        doc = doc[part]
    return doc


def wrong_types(value: Any) -> list[Any]:
    if isinstance(value, bool):
        return ["yes", 1.5, [True]]
    if isinstance(value, int | float):
        return ["two\nlines", True, [1.0], {"a": 1.0}]
    if isinstance(value, str):
        return [1.5, False, [value], {"a": value}]
    if isinstance(value, dict):
        return ["text", 1.0, [1.0]]
    return ["text", 1.0, {"a": 1.0}]


nested = st.recursive(
    st.floats(allow_nan=True, allow_infinity=False, width=32)
    | st.text("ab", max_size=2)
    | st.booleans(),
    lambda inner: (
        st.lists(inner, max_size=2)
        | st.dictionaries(
            st.text(string.ascii_lowercase, min_size=1, max_size=3), inner, max_size=2
        )
    ),
    max_leaves=4,
)


@st.composite
def mutated_configs(draw: Any) -> tuple[dict, tuple, str]:
    doc = copy.deepcopy(BASES[draw(st.sampled_from(sorted(BASES)))])
    path = draw(st.sampled_from(value_paths(doc)))
    kind = draw(st.sampled_from(KINDS))
    parent, last = get(doc, path[:-1]), path[-1]
    value = parent[last]
    numeric = isinstance(value, int | float) and not isinstance(value, bool)
    if kind == "wrong_type":
        parent[last] = draw(st.sampled_from(wrong_types(value)))
    elif kind in ("negative", "zero", "huge", "tiny"):
        assume(numeric)
        parent[last] = {
            "negative": -abs(value) if value else -1,
            "zero": type(value)(0),
            "huge": 1e300,
            "tiny": 1e-300,
        }[kind]
    elif kind == "nan":
        parent[last] = math.nan
    elif kind == "missing":
        del parent[last]
    elif kind == "unknown":
        assume(isinstance(value, dict))
        key = draw(st.text(string.ascii_lowercase + "_", min_size=3, max_size=10))
        assume(key not in value)
        value[key] = draw(nested)
        path = (*path, key)
    else:
        parent[last] = draw(nested)
    return doc, path, kind


def write_toml(tmp: Path, doc: dict) -> Path:
    try:
        text = tomli_w.dumps(doc)
    except (TypeError, ValueError):  # not representable in TOML (e.g. a list of mixed tables)
        assume(False)
    path = tmp / "mutated.toml"
    path.write_text(text)
    return path


def check_stderr_lines(stderr: str, file: Path, ok_prefixes: tuple[str, ...]) -> list[str]:
    lines = [line for line in stderr.splitlines() if line.strip()]
    for line in lines:
        assert line.startswith(ok_prefixes), line
    return lines


def assert_finite(node: Any) -> None:
    if isinstance(node, dict):
        for v in node.values():
            assert_finite(v)
    elif isinstance(node, list):
        for v in node:
            assert_finite(v)
    elif isinstance(node, float):
        assert math.isfinite(node)


PROPERTY = settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


@PROPERTY
@given(case=mutated_configs())
def test_design_on_a_mutated_config_runs_or_says_where(tmp_path, case):
    doc, path, kind = case
    file = write_toml(tmp_path, doc)
    res = CliRunner().invoke(app, ["design", str(file), "--format", "json"])
    event(f"{kind}: exit {res.exit_code}")
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert "Traceback" not in res.output
    if res.exit_code in (0, 1):
        payload = json.loads(res.stdout)
        for mode in payload["modes"]:
            # an undamped mode's peak without absorbers is unbounded: no attenuation, a note
            keys = (
                ("frequency_hz", "peak_with")
                if mode.get("attenuation_note")
                else (
                    "frequency_hz",
                    "peak_without",
                    "peak_with",
                    "attenuation_db",
                )
            )
            for key in keys:
                assert mode[key] is not None and math.isfinite(mode[key]), (key, mode)
        assert_finite(payload)
        check_stderr_lines(res.stderr, file, ("warning:", "criterion "))
        return
    assert res.exit_code == 2, res.output
    assert res.stdout == ""
    # an implausible value (a likely unit slip) is a warning line before the errors
    lines = check_stderr_lines(res.stderr, file, (f"error: {file}: ", f"warning: {file}: "))
    assert any(line.startswith("error: ") for line in lines)
    if kind in NAMES_THE_PATH and not any(k in path for k in FREE_KEYS):
        assert f" {key_path(path)}: " in res.stderr, (key_path(path), res.stderr)


@settings(PROPERTY, max_examples=15)
@given(case=mutated_configs())
def test_batch_on_a_mutated_config_leaves_complete_files_only(tmp_path, case):
    doc, _, _ = case
    file = write_toml(tmp_path, doc)
    out = tmp_path / "out"
    # tmp_path is shared by hypothesis' examples: start from an empty folder (a failed
    # example left its files, and the next one then failed on them)
    if out.exists():
        for p in sorted(out.rglob("*"), reverse=True):
            p.rmdir() if p.is_dir() else p.unlink()
    res = CliRunner().invoke(app, ["batch", str(file), "--out", str(out), "-j", "1", "-f", "json"])
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert "Traceback" not in res.output
    summary = json.loads((out / "summary.json").read_text())
    assert json.loads(res.stdout) == summary
    (record,) = summary["configs"]
    assert res.exit_code == {"pass": 0, "fail": 1, "error": 2}[record["status"]]
    entries = sorted(p.name for p in out.iterdir())
    if record["status"] == "error":
        assert entries == ["summary.csv", "summary.json"]
        assert record["errors"] and all("\n" not in e for e in record["errors"])
    else:
        assert entries == ["mutated", "summary.csv", "summary.json"]
        assert_finite(json.loads((out / "mutated" / "design.json").read_text()))
        # one receptance.csv, or receptance_<station>.csv per response station
        tables = sorted((out / "mutated").glob("receptance*.csv"))
        assert tables
        for table in tables:
            rows = table.read_text().splitlines()
            assert len(rows) > 2000 and all(r.count(",") == 4 for r in rows), table.name
    # reset for the next example (tmp_path is shared by hypothesis' examples)
    for p in sorted(out.rglob("*"), reverse=True):
        p.rmdir() if p.is_dir() else p.unlink()


# --------------------------------------------------------------------------------------------
# Paths that are not config files
# --------------------------------------------------------------------------------------------


def bad_paths(tmp: Path) -> dict[str, tuple[Path, str]]:
    (tmp / "folder.toml").mkdir()
    (tmp / "empty.toml").write_text("  \n")
    (tmp / "latin1.toml").write_bytes('name = "Kr\xf6ller"\n'.encode("latin-1"))
    (tmp / "notoml.toml").write_text("this is not TOML\n")
    (tmp / "locked.toml").write_text("name = 'x'\n")
    os.mkfifo(tmp / "fifo.toml")
    return {
        "fifo": (tmp / "fifo.toml", "is not a regular file"),
        "folder": (tmp / "folder.toml", "is a folder, not a TOML file"),
        "missing": (tmp / "missing.toml", "no such file"),
        "empty": (tmp / "empty.toml", "is empty"),
        "latin1": (tmp / "latin1.toml", "is not UTF-8 text (bad byte at offset 10)"),
        "notoml": (tmp / "notoml.toml", "line 1, column 6: invalid TOML"),
        "locked": (tmp / "locked.toml", "cannot be read (Permission denied)"),
    }


@pytest.fixture
def unreadable(monkeypatch):
    """Root reads any file, so simulate a permission error for files named locked.*."""
    original = Path.read_bytes

    def read_bytes(self: Path) -> bytes:
        if self.name.startswith("locked."):
            raise PermissionError(13, "Permission denied", str(self))
        return original(self)

    monkeypatch.setattr(Path, "read_bytes", read_bytes)


@pytest.mark.parametrize(
    "case", ["folder", "missing", "empty", "latin1", "notoml", "locked", "fifo"]
)
def test_design_reports_a_bad_path_on_one_line(tmp_path, unreadable, case):
    path, expected = bad_paths(tmp_path)[case]
    res = CliRunner().invoke(app, ["design", str(path), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr.splitlines() == [f"error: {path}: {expected}"] or (
        case == "notoml" and res.stderr.startswith(f"error: {path}: {expected}")
    ), res.stderr
    assert not (tmp_path / "out").exists()


def test_batch_reports_every_bad_path_and_goes_on(tmp_path, unreadable):
    cases = bad_paths(tmp_path)
    good = tmp_path / "good.toml"
    good.write_text((CONFIGS / "ltn_inrets_bench.toml").read_text())
    args = [str(p) for p, _ in cases.values()] + [str(good)]
    res = CliRunner().invoke(app, ["batch", *args, "-j", "1", "-f", "json"])
    assert res.exit_code == 2 and "Traceback" not in res.output
    records = {r["config"]: r for r in json.loads(res.stdout)["configs"]}
    assert records["good"]["status"] == "pass"
    cases["folder"] = (cases["folder"][0], "folder contains no .toml file")  # batch: a folder
    for path, expected in cases.values():
        rec = records[path.stem]
        assert rec["status"] == "error" and rec["errors"][0].startswith(f"{path}: {expected}")


# --------------------------------------------------------------------------------------------
# Numerical edge cases: a warning or a clear error, never NaN
# --------------------------------------------------------------------------------------------

BENCH = (CONFIGS / "ltn_inrets_bench.toml").read_text()
RIGID_ONLY = """
[wheelset]
rolling_radius = 0.115
[[wheelset.modes]]
frequency = 0.0
modal_inertia = 0.0766787
shape = { wheel_left = 1.0, wheel_right = 1.0 }
"""
EDGE_CASES = {
    "near_node": (
        BENCH.replace("gear = 0.0, wheel_right = -1.0", "gear = 0.05, wheel_right = -1.0").replace(
            'station = "wheel_left"             # seed §3.3: as close', 'station = "gear" #', 1
        ),
        0,
        'warning: {f}: absorbers[0].station: "gear" is near a node of mode 1 (amplitude 0.05',
    ),
    "zero_damping": (  # designs (Den Hartog's textbook case); the attenuation is not given
        BENCH.replace("damping_ratio = 0.005", "damping_ratio = 0.0", 1),
        0,
        "warning: {f}: mode 1 is undamped: the host is undamped: its peak is unbounded",
    ),
    "coincident_modes": (
        BENCH.replace("frequency = 462.960", "frequency = 234.4901"),
        0,
        "warning: {f}: modes 1 and 2 (234.49 Hz, 234.49 Hz) are closer than their half-power",
    ),
    "rigid_only": (RIGID_ONLY, 0, "warning: {f}: no [[absorbers]]: nothing to design"),
    "rigid_only_absorber": (
        RIGID_ONLY + '[[absorbers]]\nmode = 1\nstation = "wheel_left"\ninertia_ratio = 0.03\n',
        2,
        "error: {f}: absorbers[0].mode: the model has no torsional mode 1 (only a rigid-body",
    ),
    "underflow": (
        BENCH.replace("rolling_radius = 0.115", "rolling_radius = 1e-200"),
        2,
        "error: {f}: numerical problem: mode 1: the receptance peak is 0 m/N",
    ),
    "overflow": (
        BENCH.replace("inertia_ratio = 0.036", "inertia_ratio = 1e300"),
        2,
        "error: {f}: numerical problem: ",
    ),
}


@pytest.mark.parametrize("case", sorted(EDGE_CASES))
def test_numerical_edge_cases_warn_or_fail_clearly(tmp_path, case):
    text, code, expected = EDGE_CASES[case]
    f = tmp_path / f"{case}.toml"
    f.write_text(text)
    res = CliRunner().invoke(app, ["design", str(f), "--format", "json"])
    assert res.exit_code == code, res.output
    assert expected.format(f=f) in res.stderr, res.stderr
    assert "Traceback" not in res.output and "RuntimeWarning" not in res.output
    if code == 0:
        assert_finite(json.loads(res.stdout))
        if case != "zero_damping":
            assert "null" not in res.stdout
            return
        # the undamped mode: null exactly where the issue asks for it (unbounded peak without)
        modes = json.loads(res.stdout)["modes"]
        nulls = sorted(k for k, v in modes[0].items() if v is None)
        assert nulls == sorted(
            ["peak_without", "attenuation_db", "band_max_without", "band_max_attenuation_db"]
        )
        assert modes[0]["attenuation_note"] == "the host is undamped: its peak is unbounded"
        assert modes[0]["peak_with"] > 0 and None not in modes[1].values()
