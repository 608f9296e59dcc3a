"""``absorbers[i].ring``: a ring with no room for its thinnest layer blames the key at fault.

trial3's ``layer_thickness = [2.0, 20.0]`` (mm written as m) used to give only
"max_outer_radius: must exceed axle_radius + the thinnest layer (2.07 m; got 0.2)", and the
plausibility warning that asks "is this in mm?" was never seen (the file is rejected before the
warnings). Now the implausible key is the error, with its value and the likely unit; a plausible
layer still blames max_outer_radius, naming layer_thickness[0].
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import load_config
from dvatool.io.problems import ConfigError
from dvatool.materials.models import material_library
from dvatool.ring.run import run_rings

RING = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_bench_ring.toml"


def with_ring(tmp_path: Path, **keys: str) -> Path:
    """The bench ring config with ``keys`` of ``[absorbers.ring]`` replaced (TOML text)."""
    lines = []
    for line in RING.read_text().splitlines():
        key = line.split("=")[0].strip()
        lines.append(f"{key} = {keys[key]}" if key in keys else line)
    path = tmp_path / "ring.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def errors(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_config(path)
    return info.value.lines()


@pytest.mark.parametrize(
    ("keys", "key", "expected"),
    [
        (
            {"layer_thickness": "[0.5, 6.0]"},  # mm written as m
            "absorbers[0].ring.layer_thickness",
            "got [0.5, 6] m; a layer thickness is 0.0001–0.05 m: is this in mm ([0.0005, 0.006] m)?"
            " (axle_radius + the thinnest layer is then 0.52 m, not inside max_outer_radius = "
            "0.06 m)",
        ),
        (
            {"axle_radius": "20.0"},
            "absorbers[0].ring.axle_radius",
            "got 20 m; an axle radius is 0.01–0.15 m: is this in mm (0.02 m)?",
        ),
        (
            {"max_outer_radius": "0.02"},  # plausible values: the radius is at fault
            "absorbers[0].ring.max_outer_radius",
            "must exceed axle_radius + the thinnest layer, layer_thickness[0] "
            "(0.02 + 0.0005 = 0.0205 m; got 0.02)",
        ),
    ],
)
def test_no_room_for_the_layer_names_the_key_at_fault(tmp_path, keys, key, expected):
    (line,) = errors(with_ring(tmp_path, **keys))
    assert line.startswith(f"{tmp_path / 'ring.toml'}: {key}: "), line
    assert expected in line


def test_the_cli_says_it_in_one_line_and_exits_2(tmp_path):
    path = with_ring(tmp_path, layer_thickness="[0.5, 6.0]")
    res = CliRunner().invoke(app, ["ring", str(path)])
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "layer_thickness: got [0.5, 6] m" in lines[0]
    assert "is this in mm" in lines[0] and "Traceback" not in res.output


def test_a_thick_layer_that_leaves_no_room_is_not_a_numerical_error(tmp_path):
    # the thinnest layer fits (0.02 + 0.0005 < 0.0215) but 6 mm does not: the ring is the
    # closest one that fits, reported infeasible (was: "invalid value encountered in sqrt")
    config = load_config(with_ring(tmp_path, max_outer_radius="0.0215"))
    with np.errstate(all="raise"):
        result = run_rings(config, material_library(config), "ring.toml")
    d = result.designs[0]
    assert not d.sizing.feasible
    g = d.ring.geometry
    assert g.axle_radius + g.layer_thickness < g.outer_radius <= 0.0215
