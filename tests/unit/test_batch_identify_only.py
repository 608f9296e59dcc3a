"""dvatool batch on an identify-only config (``[[measurements]]``, no wheelset description):
it runs the identification, writes what ``dvatool identify --out`` writes (byte for byte), says
why a design criterion is not evaluated, and writes no report.html (with a warning)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.config import identify_only, parse_config
from dvatool.evaluation import NO_MODEL, Evaluation
from dvatool.io.toml import read_toml

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "measured"
runner = CliRunner()


def _copy(tmp_path: Path, criteria: str = "") -> Path:
    for csv in EXAMPLE.glob("bench_*.csv"):
        shutil.copy(csv, tmp_path / csv.name)
    path = tmp_path / "ident.toml"
    path.write_text((EXAMPLE / "bench_identify.toml").read_text() + criteria)
    return path


def test_identify_only_documents_are_recognised():
    doc = read_toml(EXAMPLE / "bench_identify.toml")
    assert identify_only(doc)
    assert not identify_only(read_toml(ROOT / "configs" / "ltn_inrets_bench.toml"))
    ev = Evaluation(parse_config(doc, "x.toml", need_model=False), "x.toml")
    assert [a.name for a in ev.applicable(batch=True)] == ["identify"]
    assert ev.absent()["design"] == NO_MODEL


def test_batch_runs_the_identification_and_writes_what_identify_writes(tmp_path):
    path = _copy(tmp_path)
    res = runner.invoke(app, ["identify", str(path), "--out", str(tmp_path / "i"), "-f", "json"])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["batch", str(path), "--plots", "--out", str(tmp_path / "b")])
    assert res.exit_code == 0, res.output
    made = {p.name: p.read_bytes() for p in (tmp_path / "i").iterdir()}
    batch = {p.name: p.read_bytes() for p in (tmp_path / "b" / "ident").iterdir()}
    assert sorted(batch) == sorted(made)
    for name, data in made.items():
        assert batch[name] == data, name


def test_a_design_criterion_is_not_evaluated_and_says_why(tmp_path):
    path = _copy(tmp_path, "\n[criteria]\nmin_attenuation_db = 15.0\n")
    res = runner.invoke(app, ["batch", str(path), "--out", str(tmp_path / "b"), "--report"])
    assert res.exit_code == 0, res.output
    record = json.loads((tmp_path / "b" / "summary.json").read_text())["configs"][0]
    verdict = record["criteria"][0]
    assert verdict["status"] == "not_evaluated"
    assert "no wheelset description" in verdict["reason"]
    assert not (tmp_path / "b" / "ident" / "report.html").exists()
    assert "no report.html: the design report needs a wheelset description" in res.stderr
