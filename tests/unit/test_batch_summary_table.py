"""``dvatool batch``'s terminal summary stays narrow and readable however many configs and
figures the batch has: one row per config (status, criteria counts, attenuation per mode),
the failed criteria and errors as lines below it, which the terminal wraps; the CSV and JSON
summaries keep every figure."""

from __future__ import annotations

import csv
import io
import json

import pytest
from rich.console import Console

from dvatool.batch.summary import BatchResult, summary_csv, summary_json, summary_table
from dvatool.io.render import print_tables

LONG = (
    "min_attenuation_db[mode 2]: 17.60 dB < 30.00 dB required (short by 12.40 dB); and a "
    "message long enough to be wider than any terminal on its own, as a config error can be"
)


SKIPPED = (
    "min_yield: not evaluated: the figure yield was not computed (it comes from the "
    "sensitivity (Monte Carlo) analysis, which did not run here)"
)


def record(i: int, *, fail: bool = False, error: bool = False, skip: bool = False) -> dict:
    figures: dict[str, float | str] = {
        "attenuation_db[1]": 22.8776702 - i,
        "attenuation_db[2]": 17.59731173,
        "realised_attenuation_db[1]": 12.3780278,
        "realised_attenuation_db[2]": "no absorber on mode 2 has an [absorbers.ring]",
        "ring_outer_radius[A1]": 0.04586978993,
        "worst_case_attenuation_db[1]": 3.488961181,
        "max_layer_temperature": 30.00970385,
        "max_shear_strain": 0.001422385281,
        "min_fatigue_life_hours": 6.397504555e20,
        "yield": 1.0,
    }
    criteria = [
        {"name": "max_ring_outer_radius[absorber A1]", "status": "pass", "message": "ok"},
        {
            "name": "min_attenuation_db[mode 2]",
            "status": "fail" if fail else "pass",
            "message": LONG,
        },
    ]
    if skip:
        criteria.append({"name": "min_yield", "status": "not_evaluated", "message": SKIPPED})
    return {
        "config": f"a_rather_long_config_name_{i:02d}",
        "file": f"configs/a_rather_long_config_name_{i:02d}.toml",
        "status": "error" if error else "fail" if fail else "pass",
        "criteria": [] if error else criteria,
        "figures": {} if error else figures,
        "errors": [f"configs/x_{i}.toml: wheelset.rolling_radius: must be > 0 (got -115.0)"]
        if error
        else [],
        "warnings": [],
        "analyses": ["design", "ring", "durability"],
        "outputs": [],
        "name": "",
    }


@pytest.fixture
def batch() -> BatchResult:
    records = [record(i, fail=i % 3 == 1, error=i == 5, skip=i in (4, 6)) for i in range(12)]
    return BatchResult(records=records, not_run=[])


@pytest.mark.parametrize("width", [80, 120, 200])
def test_the_table_fits_the_terminal(batch, width):
    buf = io.StringIO()
    print_tables([summary_table(batch)], Console(file=buf, width=width, soft_wrap=False))
    text = buf.getvalue()
    assert max(len(line) for line in text.splitlines()) <= width
    assert "(1 of 12)" not in text  # a table, not one block per config
    rows = [line for line in text.splitlines() if line.startswith("│")]
    assert len(rows) == 12
    assert "│ a_rather_long_config_name_00 │ pass " in text
    assert "1: 22.88, 2: 17.60" in text  # the key figure, per mode [dB]
    flat = " ".join(text.split())
    assert "Batch summary: 12 config(s), 7 pass, 4 fail, 1 error" in flat
    for r in batch.records:  # every failed criterion and error, whole, after its config
        for c in r["criteria"]:
            if c["status"] == "fail":
                assert " ".join(f"{r['config']}: {c['message']}".split()) in flat
        for e in r["errors"]:
            assert f"{r['config']}: {e}" in flat
    assert "│ a_rather_long_config_name_04 │ fail   │ 1 of 3 " in text
    assert f"Criteria not evaluated: a_rather_long_config_name_04: {SKIPPED}" in flat
    assert f"a_rather_long_config_name_06: {SKIPPED}" in flat


def test_no_problem_said_so(batch):
    good = BatchResult(records=[r for r in batch.records if r["status"] == "pass"], not_run=[])
    table = summary_table(good)
    assert table.notes[0] == "No failed criterion, no error."
    assert [row["criteria"] for row in table.rows] == [
        f"2 of {len(r['criteria'])}" for r in good.records
    ]
    assert table.notes[1] == "Criteria not evaluated:"  # record 6: its min_yield


def test_csv_and_json_keep_every_figure(batch):
    header = next(csv.reader(io.StringIO(summary_csv(batch))))
    figures = sorted(record(0)["figures"])
    assert header == ["config", "file", "status", "failed", "not_evaluated", *figures, "message"]
    payload = json.loads(summary_json(batch))
    assert payload["configs"][0]["figures"]["min_fatigue_life_hours"] == 6.397504555e20


@pytest.mark.parametrize("width", [72, 80])
def test_a_long_config_name_folds_instead_of_breaking_the_table(batch, width):
    """The trial's 42-character config name at 80 columns: the name folds in its cell, the
    table stays a table (it was printed as one block per config)."""
    name = "metro_line_4_motor_wheelset_variant_b_2026"
    records = [dict(batch.records[0], config=name), *batch.records[1:3]]
    buf = io.StringIO()
    print_tables(
        [summary_table(BatchResult(records=records, not_run=[]))],
        Console(file=buf, width=width, soft_wrap=False),
    )
    text = buf.getvalue()
    assert max(len(line) for line in text.splitlines()) <= width
    assert "(1 of 3)" not in text
    cells = "".join(
        line.split("│")[1].strip() for line in text.splitlines() if line.startswith("│")
    )
    assert name in cells  # every character of the name, folded over its cell's lines
