"""The files of ``dvatool simulate --out``: results, tables, time histories and figures."""

from __future__ import annotations

from typing import Literal

from dvatool.io.files import OutputOptions, figure_bytes
from dvatool.io.render import report_files
from dvatool.simulate.report import SimulateReport, history_csv, history_npz
from dvatool.simulate.run import first_torsion_frequency


def outputs(
    report: SimulateReport,
    options: OutputOptions,
    *,
    history: Literal["npz", "csv", "none"] = "npz",
) -> dict[str, bytes]:
    """``simulate.json``, ``simulate_<table>.csv``, the time history of each run
    (``history_without``/``history_with``, npz or csv, docs/simulate.md; none: no file) and,
    with plots, the Figure 15 analogues (creepage spectrogram, phase plane, velocity
    spectrum)."""
    files = report_files(report, "simulate", lambda table: f"simulate_{table.name}")
    for c in report.cases:
        stem = "history_with" if c.label == "with absorber" else "history_without"
        if history == "npz":
            files[f"{stem}.npz"] = history_npz(c)
        elif history == "csv":
            files[f"{stem}.csv"] = history_csv(c).encode()
    if options.plots:
        from dvatool.simulate.plots import (
            plot_creepage_spectrogram,
            plot_phase_plane,
            plot_velocity_spectrum,
        )

        setup, cases, fmt = report.setup, report.cases, options.plot_format
        f1 = first_torsion_frequency(setup.model)
        files[f"creepage_spectrogram.{fmt}"] = figure_bytes(
            plot_creepage_spectrogram(cases[0], setup), fmt
        )
        files[f"phase_plane.{fmt}"] = figure_bytes(plot_phase_plane(cases, setup, f1), fmt)
        files[f"velocity_spectrum.{fmt}"] = figure_bytes(plot_velocity_spectrum(cases, setup), fmt)
    return files
