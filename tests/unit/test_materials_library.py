"""The shipped materials library and the materials schema: loading, ranges, errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from dvatool.io.problems import ConfigError
from dvatool.materials.models import material_library, shipped_library
from dvatool.materials.schema import load_materials_file

LIBRARY = shipped_library()
ELASTOMERS = [n for n, m in LIBRARY.materials.items() if m.kind == "elastomer"]


def test_library_has_five_elastomers_and_steel():
    assert len(ELASTOMERS) >= 5
    assert LIBRARY["steel"].kind == "metal"
    assert {"constant", "fractional-zener", "prony", "table"} <= {
        m.model for m in LIBRARY.materials.values()
    }


@pytest.mark.parametrize("name", LIBRARY.names())
def test_every_material_is_positive_over_its_stated_range(name):
    m = LIBRARY[name]
    fr = m.frequency_range_hz or (10.0, 2000.0)
    tr = m.temperature_range or (-20.0, 50.0)
    f = np.geomspace(*fr, 25)[:, None]
    t = np.linspace(*tr, 15)[None, :]
    g = m.storage_modulus(f, t)
    eta = m.loss_factor(f, t)
    assert g.shape == (25, 15)
    assert np.all(np.isfinite(g)) and np.all(g > 0)
    assert m.density > 0
    if m.kind == "elastomer":
        assert np.all(eta > 0) and np.all(eta < 2.0)
        assert 1e4 < g.min() and g.max() < 1e10
        # stiffer when colder or faster: time-temperature superposition
        assert np.all(np.diff(g, axis=1) <= 1e-9 * g[:, 1:])
        assert np.all(np.diff(g, axis=0) >= -1e-9 * g[1:, :])
    else:
        assert np.all(eta == 0)


@pytest.mark.parametrize("name", LIBRARY.names())
def test_every_material_names_its_sources(name):
    m = LIBRARY[name]
    assert m.sources, f"{name} has no sources"
    assert "density" in m.sources
    text = " ".join(m.sources.values()).lower()
    assert "estimate" in text or "literature" in text or "datasheet" in text
    if m.kind == "elastomer":  # model parameters fitted by us must say so
        assert "estimate" in text


def _write(tmp_path, text):
    path = tmp_path / "mats.toml"
    path.write_text(text)
    return path


def _problems(path):
    with pytest.raises(ConfigError) as exc:
        load_materials_file(path)
    return exc.value.lines()


def test_user_constant_elastomer_needs_no_more_than_the_issue_shows(tmp_path):
    path = _write(
        tmp_path,
        '[materials.my-elastomer]\nkind = "elastomer"\ndensity = 1100.0\n'
        "shear_modulus = 1.5e6\nloss_factor = 0.3\n",
    )
    lib = material_library(None, [path])
    m = lib["my-elastomer"]
    assert m.model == "constant"
    assert complex(m.complex_modulus(200.0, 20.0)) == pytest.approx(1.5e6 * (1 + 0.3j))
    assert m.origin == str(path)


def test_negative_modulus_is_one_line(tmp_path):
    path = _write(
        tmp_path,
        '[materials.bad]\nkind = "elastomer"\ndensity = 1100.0\n'
        "shear_modulus = -1.5e6\nloss_factor = 0.3\n",
    )
    lines = _problems(path)
    assert lines == [f"{path}: materials.bad.shear_modulus: must be > 0 (got -1500000.0)"]


def test_empty_table_and_mismatched_rows(tmp_path):
    path = _write(
        tmp_path,
        '[materials.t]\nkind = "elastomer"\ndensity = 1000.0\n'
        "[materials.t.table]\nfrequency_hz = []\nstorage_modulus = []\nloss_factor = []\n"
        '[materials.u]\nkind = "elastomer"\ndensity = 1000.0\n'
        "[materials.u.table]\nfrequency_hz = [1.0, 10.0]\nstorage_modulus = [1e6]\n"
        "loss_factor = [0.1, 0.2]\n",
    )
    lines = _problems(path)
    assert f"{path}: materials.t.table.frequency_hz: the table needs at least 2 rows (got 0)" in (
        lines
    )
    assert any("materials.u.table.storage_modulus: must have as many entries" in x for x in lines)


def test_file_without_materials_and_unknown_keys(tmp_path):
    assert _problems(_write(tmp_path, "[materials]\n")) == [
        f"{tmp_path / 'mats.toml'}: materials: no [materials.NAME] table in the file"
    ]
    lines = _problems(
        _write(
            tmp_path,
            '[materials.x]\nkind = "elastomer"\ndensity = 1000.0\nshear_modulu = 1e6\n',
        )
    )
    assert any(
        "materials.x.shear_modulu: unknown key (did you mean 'shear_modulus'?)" in x for x in lines
    )
    assert len(lines) == 1  # schema errors first; the cross-key rules run on a valid schema


def test_model_rules(tmp_path):
    path = _write(
        tmp_path,
        '[materials.a]\nkind = "elastomer"\ndensity = 1000.0\nshear_modulus = 1e6\n'
        'loss_factor = 0.2\n[materials.a.shift]\nkind = "wlf"\nreference_temperature = 20.0\n'
        "c1 = 8.0\nc2 = 100.0\n"
        '[materials.b]\nkind = "elastomer"\ndensity = 1000.0\n'
        "[materials.b.fractional_zener]\nrelaxed_modulus = 2e6\nunrelaxed_modulus = 1e6\n"
        "relaxation_time = 1e-6\norder = 1.5\n"
        '[materials.c]\nkind = "elastomer"\ndensity = 1000.0\ntemperature_range = [-200.0, 20.0]\n'
        "[materials.c.prony]\nlong_term_modulus = 1e6\nmoduli = [1e5]\ntimes = [1e-3]\n"
        '[materials.c.shift]\nkind = "wlf"\nreference_temperature = 20.0\nc1 = 8.0\nc2 = 100.0\n',
    )
    text = "\n".join(_problems(path))
    assert "materials.a.shift: a constant modulus does not depend on frequency" in text
    assert "materials.b.fractional_zener.unrelaxed_modulus: must be > relaxed_modulus" in text
    assert "materials.b.fractional_zener.order: must be in (0, 1] (got 1.5)" in text
    assert "materials.c.temperature_range: the WLF shift diverges at" in text


@settings(max_examples=40, deadline=None)
@given(
    modulus=st.floats(-1e9, 1e9, allow_nan=False),
    eta=st.floats(-1.0, 3.0, allow_nan=False),
    density=st.floats(1.0, 2e4),
)
def test_constant_material_schema_property(modulus, eta, density):
    """A constant elastomer loads iff G > 0 and eta >= 0; otherwise one line per bad key."""
    from dvatool.io.problems import problems_from_validation
    from dvatool.materials.schema import MaterialsFile, material_problems

    data = {
        "materials": {
            "m": {
                "kind": "elastomer",
                "density": density,
                "shear_modulus": modulus,
                "loss_factor": eta,
            }
        }
    }
    try:
        parsed = MaterialsFile.model_validate(data)
        problems = material_problems(parsed.materials, "materials")
    except ValidationError as exc:
        problems = problems_from_validation(exc, MaterialsFile)
    bad = {"materials.m.shear_modulus"} if modulus <= 0 else set()
    bad |= {"materials.m.loss_factor"} if eta < 0 else set()
    assert {p.path for p in problems} == bad
    assert len(problems) == len(bad)
    if not bad:
        g = parsed.materials["m"]
        assert g.shear_modulus == modulus and g.loss_factor == eta
