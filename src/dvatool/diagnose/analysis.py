"""``dvatool diagnose``'s analysis: the mechanism behind measured corrugation wavelengths.

A command-only analysis (no report section, not in ``dvatool batch``): it needs the measured
wavelengths and speeds (``run(ev, wavelengths=..., speeds=...)``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from dvatool.analysis import Analysis

if TYPE_CHECKING:
    from dvatool.diagnose.run import DiagnoseResult
    from dvatool.evaluation import Evaluation


def _run(
    ev: Evaluation,
    wavelengths: Any = (),
    speeds: Any = (),
    roughness: Any = None,
    roughness_speed: Any = None,
    prominence_db: Any = None,
) -> DiagnoseResult:
    """``wavelengths`` [m] and ``speeds`` [m/s], pairwise (as ``--wavelength`` and
    ``--speed`` after pairing); ``roughness``: a roughness file (``--roughness``) whose peaks
    are diagnosed at ``roughness_speed`` [m/s], found with ``prominence_db`` [dB]."""
    from dvatool.diagnose.run import run_diagnose
    from dvatool.io.problems import ConfigError, Problem

    if len(wavelengths) == 0 and roughness is None:
        raise ConfigError(
            ev.file, [Problem("diagnose", "no wavelength given (--wavelength or --roughness)")]
        )
    spectrum = None
    if roughness is not None:
        from dvatool.diagnose.roughness import PROMINENCE_DB, RoughnessFileError, roughness_spectrum

        try:
            spectrum = roughness_spectrum(
                roughness, prominence_db=PROMINENCE_DB if prominence_db is None else prominence_db
            )
        except RoughnessFileError as exc:
            raise ConfigError(str(roughness), [Problem("", p) for p in exc.problems]) from None
    return run_diagnose(
        ev.config,
        ev.file,
        list(wavelengths),
        list(speeds),
        design=ev.design,
        roughness=spectrum,
        roughness_speed=roughness_speed,
    )


def _report(result: DiagnoseResult, ev: Evaluation) -> Any:
    from dvatool.diagnose.report import DiagnoseReport

    return DiagnoseReport(result)


def _outputs(result: DiagnoseResult, options: Any, ev: Evaluation) -> dict[str, bytes]:
    """``diagnose.json``, one CSV per table; with ``--roughness`` also ``roughness_bands.csv``,
    ``roughness_psd.csv`` (a record) and, with plots, ``roughness.<fmt>``."""
    from dvatool.diagnose.report import DiagnoseReport
    from dvatool.io.render import report_files, tables_to_csv

    report = DiagnoseReport(result)
    files = report_files(report, "diagnose")
    if result.roughness is not None:
        for name, table in report.roughness_tables().items():
            files[f"{name}.csv"] = tables_to_csv([table]).encode()
        if getattr(options, "plots", False):
            from dvatool.diagnose.plots import plot_roughness
            from dvatool.io.files import figure_bytes

            fmt = options.plot_format
            files[f"roughness.{fmt}"] = figure_bytes(plot_roughness(result), fmt)
    return files


ANALYSES = (
    Analysis(
        "diagnose",
        "Which mechanism fixes a corrugation wavelength",
        _run,
        report=_report,
        outputs=_outputs,
    ),
)
