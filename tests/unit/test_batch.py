"""`dvatool batch`: paths, verdicts, exit codes, summaries, JUnit, determinism, interrupts."""

from __future__ import annotations

import json
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool import registry
from dvatool.analysis import Analysis
from dvatool.batch import run as batch
from dvatool.batch.jobs import config_ids, expand_paths, make_jobs
from dvatool.batch.run import run_batch
from dvatool.cli import app
from dvatool.config import load_config

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BENCH = (CONFIGS / "ltn_inrets_bench.toml").read_text()


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """configs/ (3 reference configs), broken/ (3 bad files), failing/ (1 fail, 1 pass)."""
    root = tmp_path / "in"
    (root / "configs").mkdir(parents=True)
    for p in CONFIGS.glob("*.toml"):
        (root / "configs" / p.name).write_text(p.read_text())
    broken = root / "broken"
    broken.mkdir()
    (broken / "syntax.toml").write_text("wheelset = [\n")
    (broken / "negative.toml").write_text(
        BENCH.replace("rolling_radius = 0.115", "rolling_radius = -1")
    )
    (broken / "ltn_inrets_bench.toml").write_bytes(b"\xff\xfe\x00")  # same stem as a good one
    failing = root / "failing"
    failing.mkdir()
    (failing / "short.toml").write_text(BENCH + "\n[criteria]\nmin_attenuation_db = 18.0\n")
    (failing / "ok.toml").write_text(BENCH + "\n[criteria]\nmin_attenuation_db = { 1 = 20.0 }\n")
    return root


def invoke(*args: str):
    return CliRunner().invoke(app, ["batch", *args])


def test_expand_paths_folders_globs_missing_and_duplicates(tree):
    cfg = str(tree / "configs")
    found = expand_paths(
        [
            cfg,
            str(tree / "configs" / "metro_wheelset.toml"),
            str(tree / "fail*" / "*.toml"),
            str(tree / "nope.toml"),
            str(tree / "*.none"),
            str(tree / "broken" / "x*"),
        ]
    )
    names = [(Path(p).name, problem) for p, problem in found]
    assert names.count(("metro_wheelset.toml", "")) == 1
    assert ("ok.toml", "") in names and ("short.toml", "") in names
    assert ("nope.toml", "no such file or folder") in names
    assert ("*.none", "pattern matches no file") in names
    assert ("x*", "pattern matches no file") in names


def test_config_ids_are_unique_and_readable():
    ids = config_ids(["configs/bench.toml", "broken/bench.toml", "a/b c.toml", "x.toml"])
    assert ids == ["configs-bench", "broken-bench", "b_c", "x"]
    assert config_ids(["bench.toml", "./bench.toml"]) == ["bench", "bench-2"]
    assert config_ids(["summary.json.toml"]) == ["summary.json-config"]


def test_an_unwritable_config_folder_is_that_configs_error(tree, tmp_path, monkeypatch):
    publish = batch.publish

    def disk_full(out, config_id, files):
        if config_id == "ok":
            publish(out, ".dvatool-staging-ok-half", files)  # as if cut short while writing
            raise OSError(28, "No space left on device")
        publish(out, config_id, files)

    monkeypatch.setattr(batch, "publish", disk_full)
    out = tmp_path / "out"
    res = invoke(str(tree / "failing"), "--out", str(out), "-j", "1", "-f", "json")
    assert res.exit_code == 2 and "Traceback" not in res.output
    records = {r["config"]: r for r in json.loads(res.stdout)["configs"]}
    assert records["ok"]["status"] == "error"
    assert records["ok"]["errors"][0].startswith(f"{tree / 'failing' / 'ok.toml'}: cannot write")
    assert records["short"]["status"] == "fail"
    assert "No space left on device" in records["ok"]["errors"][0]
    assert sorted(p.name for p in out.iterdir()) == ["short", "summary.csv", "summary.json"]


def test_batch_mixed_tree_exit_2_summary_and_junit(tree, tmp_path):
    out, junit = tmp_path / "out", tmp_path / "report.xml"
    result = invoke(str(tree), "--out", str(out), "--junit", str(junit), "--jobs", "1")
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    summary = json.loads((out / "summary.json").read_text())
    status = {r["config"]: r["status"] for r in summary["configs"]}
    shipped = {p.stem: "pass" for p in CONFIGS.glob("*.toml")}  # every reference config
    shipped["configs-ltn_inrets_bench"] = shipped.pop("ltn_inrets_bench")  # id clash: prefixed
    assert status == {
        **shipped,
        "broken-ltn_inrets_bench": "error",
        "negative": "error",
        "ok": "pass",
        "short": "fail",
        "syntax": "error",
    }
    n_pass = len(shipped) + 1
    assert summary["counts"] == {
        "pass": n_pass,
        "fail": 1,
        "error": 3,
        "not_run": 0,
        "total": n_pass + 4,
    }
    short = next(r for r in summary["configs"] if r["config"] == "short")
    assert [c["status"] for c in short["criteria"]] == ["pass", "fail"]
    # mode 2's resonance peaks with A2 at the gear (physics.md §2; the band edge gave 14.07)
    assert short["figures"]["attenuation_db[2]"] == pytest.approx(17.60, abs=0.01)
    negative = next(r for r in summary["configs"] if r["config"] == "negative")
    assert negative["errors"] == [
        f"{tree / 'broken' / 'negative.toml'}: wheelset.rolling_radius: must be > 0 (got -1.0)"
    ]
    # each config's outputs in DIR/<config>/, nothing for the broken ones
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == sorted(
        k for k, v in status.items() if v != "error"
    )
    assert json.loads((out / "short" / "design.json").read_text())["modes"][0]["index"] == 1
    assert (
        (out / "summary.csv")
        .read_text()
        .splitlines()[0]
        .startswith("config,file,status,failed,not_evaluated,attenuation_db[1],attenuation_db[2],")
    )
    # JUnit: a suite per config, a testcase "run" plus one per criterion
    root = ET.fromstring(junit.read_text())
    assert root.tag == "testsuites"
    # a "run" case per config, plus one per criterion verdict
    n_cases = len(summary["configs"]) + sum(len(r["criteria"]) for r in summary["configs"])
    assert (root.get("tests"), root.get("failures"), root.get("errors")) == (str(n_cases), "1", "3")
    case = root.find("testsuite[@name='short']/testcase[@name='min_attenuation_db[mode 2]']")
    assert "short by 0.40 dB" in case.find("failure").get("message")
    assert root.find("testsuite[@name='syntax']/testcase[@name='run']/error") is not None


def test_exit_codes_fail_beats_pass_and_all_pass(tree, tmp_path):
    assert invoke(str(tree / "failing"), "--jobs", "1").exit_code == 1
    res = invoke(str(tree / "failing" / "ok.toml"), str(tree / "configs"), "-j", "1", "-f", "json")
    assert res.exit_code == 0
    assert json.loads(res.stdout)["status"] == "pass"


def test_outputs_are_byte_identical_between_runs_and_pool_sizes(tree, tmp_path):
    runs = []
    for jobs in ("1", "2", "2"):
        out = tmp_path / f"out{len(runs)}"
        junit = out / "junit.xml"
        res = invoke(str(tree), "--out", str(out), "--junit", str(junit), "--jobs", jobs)
        assert res.exit_code == 2
        runs.append(
            {p.relative_to(out): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}
        )
    assert runs[0] == runs[1] == runs[2]
    assert "summary.json" in {str(p) for p in runs[0]}
    text = runs[0][Path("summary.json")].decode()
    assert "time" not in text and "date" not in text


def test_no_out_prints_summary_only(tree):
    res = invoke(str(tree / "failing"), "-j", "1", "--format", "csv")
    assert res.exit_code == 1
    assert res.stdout.splitlines()[0].startswith("config,file,status")
    assert "[1/2]" in res.stderr and "batch: 1 pass, 1 fail, 0 error (exit 1)" in res.stderr


def _slow(ev):
    time.sleep(30)


def test_timeout_is_an_error_and_the_batch_goes_on(tree, tmp_path, monkeypatch):
    monkeypatch.setitem(
        registry.ANALYSES,
        "slow",
        Analysis("slow", "Slow", _slow, applies=lambda c: c.name == "slow", batch=True),
    )
    (tree / "failing" / "slow.toml").write_text(BENCH.replace("name = ", 'name = "slow"\n#', 1))
    t0 = time.perf_counter()
    # 3 s: the other configs finish well within it even on a loaded machine
    res = invoke(str(tree / "failing"), "--timeout", "3", "-j", "1", "-f", "json")
    assert time.perf_counter() - t0 < 25  # not the 30 s of the slow analysis
    assert res.exit_code == 2
    records = {r["config"]: r for r in json.loads(res.stdout)["configs"]}
    assert records["slow"]["errors"] == [
        f"{tree / 'failing' / 'slow.toml'}: timed out after 3 s (--timeout)"
    ]
    assert records["ok"]["status"] == "pass"


def test_timeout_in_a_worker_thread(tree):
    """Where no timer signal is possible (a Dask worker's thread) the wait still ends."""
    import threading

    job = make_jobs([str(tree / "failing" / "ok.toml")], timeout=1e-4)[0]
    box = []
    t = threading.Thread(target=lambda: box.append(batch.run_config(job)))
    t.start()
    t.join(10)
    record, files = box[0]
    assert record["status"] == "error" and "timed out" in record["errors"][0] and files == {}


def _interrupt(ev):
    raise KeyboardInterrupt


def test_ctrl_c_leaves_complete_files_and_says_what_was_not_run(tree, tmp_path, monkeypatch):
    monkeypatch.setitem(
        registry.ANALYSES,
        "stop",
        Analysis("stop", "Stop", _interrupt, applies=lambda c: c.name == "stop", batch=True),
    )
    (tree / "failing" / "p_stop.toml").write_text(BENCH.replace("name = ", 'name = "stop"\n#', 1))
    out = tmp_path / "out"
    res = invoke(str(tree / "failing"), "--out", str(out), "--junit", str(out / "j.xml"), "-j", "1")
    assert res.exit_code == 130
    assert "interrupted: 2 config(s) not run: p_stop, short" in " ".join(res.stderr.split())
    summary = json.loads((out / "summary.json").read_text())
    assert [r["config"] for r in summary["configs"]] == ["ok"]
    assert [r["config"] for r in summary["not_run"]] == ["p_stop", "short"]
    assert sorted(p.name for p in out.iterdir()) == ["j.xml", "ok", "summary.csv", "summary.json"]
    assert ET.fromstring((out / "j.xml").read_text()).get("skipped") == "2"


def test_publish_replaces_a_previous_run_whole(tmp_path):
    batch.publish(tmp_path, "c", {"a.txt": b"1", "sub/b.txt": b"2"})
    batch.publish(tmp_path, "c", {"a.txt": b"3"})
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*")) == ["c", "c/a.txt"]


def test_strict_fails_not_evaluated_criteria(tree, tmp_path):
    (tree / "failing" / "short.toml").unlink()
    # no [sensitivity.scatter]: no Monte Carlo runs, so the yield is not evaluated
    metro = (CONFIGS / "metro_wheelset.toml").read_text()
    (tree / "failing" / "y.toml").write_text(metro + "\n[criteria]\nmin_yield = 0.95\n")
    assert invoke(str(tree / "failing"), "-j", "1").exit_code == 0
    strict = invoke(str(tree / "failing"), "-j", "1", "--strict")
    assert strict.exit_code == 1
    # the summary table says which criterion failed the config, not an empty column
    assert "min_yield: not evaluated" in " ".join(strict.stdout.split())


def test_bad_options_exit_2(tree, tmp_path):
    (tmp_path / "file").write_text("")
    assert invoke(str(tree), "--out", str(tmp_path / "file")).exit_code == 2
    assert invoke(str(tree), "--jobs", "0").exit_code == 2


def test_run_batch_api_on_reference_configs():
    jobs = make_jobs([str(CONFIGS)])
    result = run_batch(jobs)
    assert result.status == "pass" and result.exit_code == 0
    assert [r["config"] for r in result.records] == sorted(p.stem for p in CONFIGS.glob("*.toml"))


def test_scheduler_without_dask_installed_is_a_clean_error(tree, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails as if not installed
    res = invoke(str(tree / "configs"), "--scheduler", "tcp://127.0.0.1:8786")
    assert res.exit_code == 2
    assert "pip install 'dvatool[dask]'" in res.stderr and "Traceback" not in res.output


def test_a_real_ctrl_c_stops_a_process_pool_promptly(tree, tmp_path):
    """SIGINT to the process group of the installed command, while a slow config runs."""
    import os
    import shutil
    import signal
    import subprocess
    import sys

    sibling = Path(sys.executable).with_name("dvatool")  # the venv running these tests
    exe = str(sibling) if sibling.exists() else shutil.which("dvatool")
    if exe is None:
        pytest.skip("the dvatool command is not installed")
    slow = tree / "failing" / "a_slow.toml"  # ~13 s: the schema's most elements per shaft
    slow.write_text(
        (CONFIGS / "metro_wheelset.toml").read_text().replace("elements = 10", "elements = 1000")
    )
    load_config(slow)  # a valid config, so that it runs (3000 elements failed at once)
    out, err = tmp_path / "out", tmp_path / "stderr.txt"
    with err.open("w") as stderr:
        proc = subprocess.Popen(
            [exe, "batch", str(tree), "--out", str(out), "-j", "2", "--timeout", "120"],
            stdout=subprocess.DEVNULL,
            stderr=stderr,
            start_new_session=True,
            # Ctrl-C as a terminal delivers it: a test run started in the background by a
            # non-interactive shell has SIGINT ignored, which the child would inherit
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        )
        deadline = time.monotonic() + 60
        while "[2/" not in err.read_text() and time.monotonic() < deadline:
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGINT)
        t0 = time.monotonic()
        try:
            code = proc.wait(timeout=30)
        finally:
            if proc.poll() is None:  # hung: do not leave it behind
                os.killpg(proc.pid, signal.SIGKILL)
    assert code == 130
    assert time.monotonic() - t0 < 10  # did not wait for the slow config
    text = err.read_text()
    assert "Traceback" not in text and "interrupted:" in text
    summary = json.loads((out / "summary.json").read_text())
    assert "a_slow" in [r["config"] for r in summary["not_run"]]
    assert not [p for p in out.iterdir() if p.name.startswith(".")]
    for record in summary["configs"]:  # whatever completed is complete
        if record["status"] != "error":
            json.loads((out / record["config"] / "design.json").read_text())
