"""Shared fixtures: the reference configs and small hand-built models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dvatool.config import load_config
from dvatool.model.wheelset import modal_model

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"


@pytest.fixture(scope="session")
def bench_config():
    return load_config(CONFIGS / "ltn_inrets_bench.toml")


@pytest.fixture(scope="session")
def realised_config():
    return load_config(CONFIGS / "ltn_inrets_bench_realised.toml")


@pytest.fixture(scope="session")
def metro_config():
    return load_config(CONFIGS / "metro_wheelset.toml")


def single_mode(frequency_hz=100.0, damping_ratio=0.0, modal_inertia=1.0, radius=1.0):
    """A one-mode host: one station "w" with unit shape."""
    return modal_model(
        ["w"],
        [frequency_hz],
        [damping_ratio],
        [modal_inertia],
        np.array([[1.0]]),
        rolling_radius=radius,
    )


# Tests that take many seconds each (whole documentation pages run as written, process pools
# and Dask clusters, 200-mode references): marked ``slow``, left out of the README's
# ``pytest -q`` (under 5 minutes on two cores) and run by .ci/run right after it
# (``pytest -m slow``). Each entry is a test's node id, or its start (every case of it).
SLOW = (
    "tests/unit/test_docs_commands.py::test_shell_blocks_run_as_written",
    "tests/unit/test_batch.py::test_outputs_are_byte_identical_between_runs_and_pool_sizes",
    "tests/unit/test_batch.py::test_batch_mixed_tree_exit_2_summary_and_junit",
    "tests/unit/test_batch.py::test_run_batch_api_on_reference_configs",
    "tests/unit/test_batch.py::test_exit_codes_fail_beats_pass_and_all_pass",
    "tests/unit/test_batch_dask.py::",
    "tests/unit/test_report_batch.py::test_scheduler_gives_the_same_reports",
    "tests/unit/test_report_browser.py::",
    "tests/identities/test_simulate_integrator.py::test_etd_matches_radau_on_short_window",
    "tests/identities/test_model_large_models.py::",
    "tests/unit/test_bad_input_toml.py::test_deep_nesting_is_one_error_line",
    "tests/unit/test_batch_hardening.py::test_design_on_a_mutated_config_runs_or_says_where",
    "tests/unit/test_io_outputs.py::test_batch_writes_what_the_commands_write",
    "tests/unit/test_bad_input_out.py::test_out_through_a_file",
    "tests/identities/test_placement_batched.py::",
    "tests/identities/test_design_optimise_tolerance.py::test_generated_wheelsets",
    "tests/validation/test_identify_synthetic.py::test_reported_uncertainty_matches_the_scatter",
    "tests/unit/test_report_batch.py::",
    "tests/unit/test_report_cli.py::test_provenance_and_byte_identical",
    "tests/unit/test_report_cli.py::test_self_contained_no_script_no_external_url",
    "tests/unit/test_docs_commands.py::test_python_blocks_run_as_written",
    "tests/unit/test_docs_commands.py::test_quoted_figure_is_what_the_command_prints",
    "tests/identities/test_sensitivity_temperature.py::test_ring_study_of_a_shaft_line_is_dvatool_ring",
    "tests/identities/test_simulate_kernels.py::test_c_kernel_equals_numba_loop",
    "tests/regression/test_durability_regression.py::",
    "tests/identities/test_ring_worstcase.py::test_two_rings_do_at_least_as_well_as_one",
    "tests/unit/test_bad_input_names.py::test_design_out_with_megabyte_names",
    "tests/unit/test_report_cli.py::",
    "tests/unit/test_sensitivity_cli.py::test_ring_config_studies_the_realised_ring",
    "tests/unit/test_io_outputs.py::test_batch_writes_what_design_writes_for_a_measured_config",
    "tests/unit/test_corrugation_cli.py::test_out_writes_figures_and_tables",
    "tests/unit/test_criteria.py::test_installed_command_judges_criteria_without_out",
    "tests/identities/test_ring_worstcase.py::test_constant_material_worst_case_equals_material",
    "tests/unit/test_bad_input_toml.py::test_byte_order_mark_in_the_report",
    "tests/unit/test_durability_cli.py::",
    "tests/unit/test_identify_cli.py::test_json_out_and_write_config_then_design",
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.nodeid.startswith(SLOW):
            item.add_marker(pytest.mark.slow)
