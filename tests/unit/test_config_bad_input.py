"""Every bad-input class of the core issue: one line per problem naming file, key path, value
and expectation; exit code 2; no traceback; nothing written."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app

BENCH = (Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_bench.toml").read_text()

SHAFT_LINE = """
[wheelset]
rolling_radius = 0.46
[[wheelset.stations]]
name = "wheel_left"
inertia = 29.0
[[wheelset.stations]]
name = "disc"
inertia = 5.0
[[wheelset.stations]]
name = "wheel_right"
inertia = 29.0
[[wheelset.shafts]]
between = ["wheel_left", "disc"]
length = 0.75
diameter = 0.16
shear_modulus = 8.1e10
density = 7850.0
[[wheelset.shafts]]
between = ["disc", "wheel_right"]
length = 0.75
diameter = 0.16
shear_modulus = 8.1e10
density = 7850.0
[[absorbers]]
mode = 1
station = "wheel_left"
inertia_ratio = 0.036
"""


def run(tmp_path: Path, text: str, *args: str):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["design", str(path), "--out", str(out), *args])
    return result, out


def errors_of(result) -> list[str]:
    return [line for line in result.stderr.splitlines() if line.startswith("error:")]


CASES = [
    # (name, text, expected fragments of one error line)
    (
        "toml syntax",
        SHAFT_LINE.replace("inertia = 5.0", "inertia = = 5.0"),
        ["line 9, column", "invalid TOML"],
    ),
    (
        "unknown key",
        SHAFT_LINE.replace("rolling_radius", "roling_radius = 0.46\nrolling_radius"),
        ["wheelset.roling_radius: unknown key (did you mean 'rolling_radius'?)"],
    ),
    (
        "missing key",
        SHAFT_LINE.replace("rolling_radius = 0.46", ""),
        ["wheelset.rolling_radius: missing required key"],
    ),
    (
        "bool for number",
        SHAFT_LINE.replace("length = 0.75", "length = true", 1),
        ["wheelset.shafts[0].length: expected a number (got true)"],
    ),
    (
        "string for number",
        SHAFT_LINE.replace("inertia = 5.0", 'inertia = "5"'),
        ['wheelset.stations[1].inertia: expected a number (got "5")'],
    ),
    (
        "nan",
        SHAFT_LINE.replace("diameter = 0.16", "diameter = nan", 1),
        ["wheelset.shafts[0].diameter: must be a finite number (got nan)"],
    ),
    (
        "inf",
        SHAFT_LINE.replace("shear_modulus = 8.1e10", "shear_modulus = inf", 1),
        ["wheelset.shafts[0].shear_modulus: must be a finite number (got inf)"],
    ),
    (
        "negative diameter",
        SHAFT_LINE.replace("diameter = 0.16", "diameter = -0.04", 2),
        ["wheelset.shafts[1].diameter: must be > 0 (got -0.04)"],
    ),
    (
        "negative inertia",
        SHAFT_LINE.replace("inertia = 5.0", "inertia = -5.0"),
        ["wheelset.stations[1].inertia: must be >= 0 (got -5.0)"],
    ),
    (
        "zero length",
        SHAFT_LINE.replace("length = 0.75", "length = 0", 1),
        ["wheelset.shafts[0].length: must be > 0 (got 0.0)"],
    ),
    (
        "zero modulus",
        SHAFT_LINE.replace("shear_modulus = 8.1e10", "shear_modulus = 0.0", 1),
        ["wheelset.shafts[0].shear_modulus: must be > 0 (got 0.0)"],
    ),
    (
        "negative frequency",
        BENCH.replace("frequency = 234.490", "frequency = -234.49"),
        ["wheelset.modes[1].frequency: must be >= 0 (got -234.49)"],
    ),
    (
        "zero modal inertia",
        BENCH.replace("modal_inertia = 0.0568672", "modal_inertia = 0.0"),
        ["wheelset.modes[1].modal_inertia: must be > 0 (got 0.0)"],
    ),
    (
        "damping >= 1",
        BENCH.replace("damping_ratio = 0.005", "damping_ratio = 1.0", 1),
        ["wheelset.modes[1].damping_ratio: must be a damping ratio in [0, 1) (got 1.0)"],
    ),
    (
        "negative damping",
        SHAFT_LINE + "[wheelset.damping]\nratio = -0.01\n",
        ["wheelset.damping.ratio: must be a damping ratio in [0, 1) (got -0.01)"],
    ),
    (
        "bore >= diameter",
        SHAFT_LINE.replace("diameter = 0.16", "diameter = 0.16\nbore = 0.16", 1),
        ["wheelset.shafts[0].bore: must be < diameter 0.16 (got 0.16)"],
    ),
    (
        "unknown station",
        SHAFT_LINE.replace(
            'between = ["disc", "wheel_right"]', 'between = ["disc", "wheel_rigth"]'
        ),
        [
            'wheelset.shafts[1].between[1]: unknown station "wheel_rigth" '
            "(did you mean 'wheel_right'?)"
        ],
    ),
    (
        "duplicate station",
        SHAFT_LINE.replace('name = "disc"', 'name = "wheel_left"'),
        ['wheelset.stations[1].name: duplicate station name "wheel_left"'],
    ),
    (
        "disconnected",
        SHAFT_LINE.replace('between = ["disc", "wheel_right"]', 'between = ["disc", "wheel_left"]'),
        ["wheelset.shafts: the shaft line is disconnected"],
    ),
    (
        "both descriptions",
        BENCH.replace(
            "[[absorbers]]",
            SHAFT_LINE.split("[[absorbers]]")[0].replace("[wheelset]\nrolling_radius = 0.46\n", "")
            + "[[absorbers]]",
            1,
        ),
        ["wheelset: give either [[wheelset.modes]] or [[wheelset.stations]], never both"],
    ),
    (
        "neither description",
        "[wheelset]\nrolling_radius = 0.4\n",
        ["wheelset: missing a description"],
    ),
    (
        "absorber mode missing",
        BENCH.replace("mode = 2\n", "mode = 5\n"),
        ["absorbers[1].mode: the model has no torsional mode 5 (it has modes 1..2)"],
    ),
    (
        "absorber at node",
        BENCH.replace(
            'station = "wheel_left"             # seed §3.3: as',
            'station = "gear"             # seed §3.3: as',
        ),
        ['absorbers[0].station: "gear" is at a node of mode 1', 'put it at "wheel_left"'],
    ),
    (
        "unknown method",
        BENCH.replace('method = "den-hartog"', 'method = "den-hartig"', 1),
        [
            "absorbers[0].method: expected one of 'den-hartog', 'given', 'h-infinity', 'h2' "
            "or 'loss-factor' (got \"den-hartig\")"
        ],
    ),
    (
        "given without stiffness",
        BENCH.replace('method = "den-hartog"', 'method = "given"\ndamping = 0.6', 1),
        ['absorbers[0].stiffness: missing required key for method "given"'],
    ),
    (
        "wrong table type",
        SHAFT_LINE.replace("[[absorbers]]", "absorbers = 3\n[[absorbers_]]"),
        ["unknown key"],
    ),
    (
        "absorber station unknown",
        BENCH.replace(
            'station = "wheel_left"             # seed §3.3: as', 'station = "whel_left"  # as'
        ),
        ["absorbers[0].station: unknown station \"whel_left\" (did you mean 'wheel_left'?)"],
    ),
    (
        "mode shape missing station",
        BENCH.replace("gear = 0.0, ", ""),
        ["wheelset.modes[1].shape: missing station(s) gear"],
    ),
    (
        "response station list naming an unknown station",
        BENCH.replace(
            'response_station = "wheel_left"', 'response_station = ["wheel_left", "wheel_rite"]'
        ),
        [
            'wheelset.response_station[1]: unknown station "wheel_rite" '
            "(did you mean 'wheel_right'?)"
        ],
    ),
    (
        "empty response station list",
        BENCH.replace('response_station = "wheel_left"', "response_station = []"),
        ["wheelset.response_station: an empty list: give at least one station"],
    ),
]


@pytest.mark.parametrize(("name", "text", "fragments"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_class(tmp_path, name, text, fragments):
    result, out = run(tmp_path, text)
    assert result.exit_code == 2, (name, result.stdout, result.stderr)
    lines = errors_of(result)
    assert lines, result.stderr
    assert "Traceback" not in result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit)
    for fragment in fragments:
        assert any(fragment in line for line in lines), (fragment, lines)
    for line in lines:
        assert line.startswith(f"error: {tmp_path / 'bad.toml'}: ")
    assert result.stdout == ""
    assert not out.exists()


def test_all_problems_of_a_file_at_once(tmp_path):
    text = (
        SHAFT_LINE.replace("diameter = 0.16", "diameter = -0.04", 1)
        .replace("inertia = 5.0", "inertia = true")
        .replace("rolling_radius = 0.46", "rolling_radius = 0.46\ncolour = 1")
    )
    result, _ = run(tmp_path, text)
    assert result.exit_code == 2
    lines = errors_of(result)
    assert len(lines) == 3, lines
    paths = sorted(line.split(": ")[2] for line in lines)
    assert paths == [
        "wheelset.colour",
        "wheelset.shafts[0].diameter",
        "wheelset.stations[1].inertia",
    ]


@pytest.mark.parametrize(
    ("setup", "message"),
    [
        (lambda p: p.mkdir(), "is a folder, not a TOML file"),
        (lambda p: None, "no such file"),
        (lambda p: p.write_bytes(b""), "is empty"),
        (lambda p: p.write_bytes(b"\xff\xfe name = 1"), "is not UTF-8 text"),
    ],
)
def test_bad_paths(tmp_path, setup, message):
    path = tmp_path / "x.toml"
    setup(path)
    result = CliRunner().invoke(app, ["design", str(path)])
    assert result.exit_code == 2
    lines = errors_of(result)
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}: {message}"), lines


def test_near_node_is_a_warning_not_an_error(tmp_path):
    text = SHAFT_LINE.replace("mode = 1", "mode = 2")  # wheels move little in mode 2
    path = tmp_path / "x.toml"
    path.write_text(text)
    result = CliRunner().invoke(app, ["design", str(path), "--format", "json"])
    assert result.exit_code == 0, result.stderr
    assert "warning:" in result.stderr and "near a node of mode 2" in result.stderr
