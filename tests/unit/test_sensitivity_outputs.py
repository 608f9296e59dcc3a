"""dvatool.sensitivity.outputs: the files of a run, the same for ``--out`` and ``dvatool batch``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from dvatool.cli import app
from dvatool.design.run import run_design
from dvatool.io.files import OutputOptions
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se
from dvatool.sensitivity.outputs import outputs

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def test_monte_carlo_outputs_are_the_batch_files(bench_config, tmp_path):
    """The config's Monte Carlo as ``dvatool batch`` runs it: without plots exactly the bytes
    batch writes, with plots histogram.png as well."""
    out = tmp_path / "batch"
    config = str(CONFIGS / "ltn_inrets_bench.toml")
    r = CliRunner().invoke(app, ["batch", config, "--out", str(out), "--plots", "-j", "1"])
    assert r.exit_code in (0, 1), r.output
    design = run_design(bench_config)
    study = se.make_study(design.model, design.station, design.absorbers)
    spec = bench_config.sensitivity
    mc = sr.monte_carlo(
        study,
        se.scatter_distributions(spec.scatter),
        spec.samples,
        seed=spec.seed,
        threshold_db=spec.threshold_db,
    )
    files = outputs(mc, OutputOptions(plots=False))
    assert list(files) == [
        "sensitivity.json",
        "sensitivity_summary.csv",
        "sensitivity_histogram.csv",
    ]
    folder = out / "ltn_inrets_bench"
    for name, data in files.items():
        assert (folder / name).read_bytes() == data, name
    with_plot = outputs(mc, OutputOptions(plots=True))
    assert list(with_plot) == [*files, "histogram.png"]
    assert with_plot["histogram.png"] == (folder / "histogram.png").read_bytes()


def test_sweep_and_map_file_names(bench_config):
    design = run_design(bench_config)
    study = se.make_study(design.model, design.station, design.absorbers)
    inertia, stiffness = se.parameter("inertia"), se.parameter("stiffness")
    sweep = sr.sweep(study, [inertia], [np.linspace(0.8, 1.2, 5)])
    assert list(outputs(sweep, OutputOptions(plot_format="svg"))) == [
        "sensitivity.json", "sensitivity_sweep.csv", "sweep.svg"
    ]  # fmt: skip
    grid = np.linspace(0.9, 1.1, 3)
    a_map = sr.sweep(study, [inertia, stiffness], [grid, grid])
    assert list(outputs(a_map, OutputOptions(plots=False))) == [
        "sensitivity.json", "sensitivity_summary.csv", "sensitivity_map.csv"
    ]  # fmt: skip
