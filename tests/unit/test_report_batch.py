"""``dvatool batch --report``: each config's report.html (the same bytes as ``dvatool report``
but for the recorded command), index.html with failed and errored configs first, deterministic
whatever --jobs; --report without --out."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import app
from tests.report_html import parse

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
BENCH = (CONFIGS / "ltn_inrets_bench.toml").read_text()


def run(*args: object):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture(scope="module")
def tree(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A pass (the ring config), a fail (bench with an 18 dB limit) and an error."""
    root = tmp_path_factory.mktemp("in")
    (root / "ring.toml").write_text((CONFIGS / "ltn_inrets_bench_ring.toml").read_text())
    (root / "short.toml").write_text(BENCH + "\n[criteria]\nmin_attenuation_db = 18.0\n")
    (root / "broken.toml").write_text(
        BENCH.replace("rolling_radius = 0.115", "rolling_radius = -1")
    )
    return root


def files(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


@pytest.fixture(scope="module")
def one_job(tree: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("b") / "out"
    res = run("batch", tree, "--out", out, "--report", "--jobs", 1)
    assert res.exit_code == 2, res.stderr  # the broken config
    return out


def test_reports_and_index_written(one_job: Path, tree: Path) -> None:
    assert (one_job / "index.html").is_file()
    assert (one_job / "ring" / "report.html").is_file()
    assert (one_job / "short" / "report.html").is_file()
    assert not (one_job / "broken").exists()
    index = parse((one_job / "index.html").read_text())
    rows = index.tables["index"].records()
    assert [r["verdict"] for r in rows] == ["error", "fail", "pass"]
    assert rows[0]["config"].startswith("broken") and "must be > 0" in rows[0]["reason"]
    assert "min_attenuation_db[mode 2]: 17.60 dB < 18.00 dB required" in rows[1]["reason"]
    links = [a["href"] for t, a in index.tags if t == "a"]
    assert links == ["short/report.html", "ring/report.html"]
    for link in links:  # every link resolves to a report
        assert (one_job / link).is_file()
    assert rows[2]["attenuation_db[1]"] == "22.88"  # the ring config designed, A2 at the gear


def test_batch_report_equals_dvatool_report(one_job: Path, tree: Path, tmp_path: Path) -> None:
    res = run("report", tree / "ring.toml", "--out", tmp_path)
    assert res.exit_code == 0, res.stderr
    alone = (tmp_path / "report.html").read_text()
    batch = (one_job / "ring" / "report.html").read_text()
    recorded = f"<code>dvatool batch {tree} --out {one_job} --report</code>"
    assert recorded in batch
    assert (
        alone.replace(
            f"<code>dvatool report {tree / 'ring.toml'} --out {tmp_path}</code>", recorded
        )
        == batch
    )


def test_deterministic_whatever_jobs(one_job: Path, tree: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    run("batch", tree, "--out", out, "--report", "--jobs", 2)
    two = files(out)
    first = files(one_job)
    assert two.keys() == first.keys()
    for name in two:  # the paths of --out differ; the rest is byte-identical
        assert two[name].replace(bytes(str(out), "utf-8"), b"OUT") == first[name].replace(
            bytes(str(one_job), "utf-8"), b"OUT"
        ), name


def test_report_needs_out(tree: Path) -> None:
    res = run("batch", tree, "--report")
    assert res.exit_code == 2
    assert res.stderr.strip().splitlines() == [
        "error: --report needs --out DIR (the reports and index.html go there)"
    ]


def test_scheduler_gives_the_same_reports(one_job: Path, tree: Path, tmp_path: Path) -> None:
    from distributed import LocalCluster

    out = tmp_path / "d"
    with LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        res = run("batch", tree, "--out", out, "--report", "--scheduler", cluster.scheduler_address)
    assert res.exit_code == 2, res.output
    for name in ("index.html", "ring/report.html", "short/report.html"):
        assert (out / name).read_bytes().replace(bytes(str(out), "utf-8"), b"OUT") == (
            one_job / name
        ).read_bytes().replace(bytes(str(one_job), "utf-8"), b"OUT"), name
