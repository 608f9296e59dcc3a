"""Start-up of the command line: ``main()`` registers only the command it runs (issue 18).

The command run alone must behave as in the whole application (same output, same exit code,
same help); everything that is not one command (``--help``, an unknown word, completion) gets
every command.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from dvatool.cli import COMMANDS, make_app, requested_command

BENCH = Path(__file__).resolve().parents[2] / "configs" / "ltn_inrets_bench.toml"


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["design", "x.toml"], "design"),
        (["batch", "configs", "--report"], "batch"),
        (["--help"], None),
        (["--version"], None),
        ([], None),
        (["desing", "x.toml"], None),  # a typo: the whole app, so that click suggests
        (["-f", "design"], None),
    ],
)
def test_requested_command(argv, expected):
    assert requested_command(argv) == expected


def test_requested_command_under_completion(monkeypatch):
    monkeypatch.setenv("_DVATOOL_COMPLETE", "complete_bash")
    assert requested_command(["design", "x"]) is None


def test_one_command_app_is_the_whole_app_for_that_command():
    runner = CliRunner()
    args = ["design", str(BENCH), "-f", "json"]
    alone = runner.invoke(make_app(["design"]), args)
    whole = runner.invoke(make_app(), args)
    assert alone.exit_code == whole.exit_code == 0
    assert alone.stdout == whole.stdout
    help_alone = runner.invoke(make_app(["design"]), ["design", "--help"])
    help_whole = runner.invoke(make_app(), ["design", "--help"])
    assert help_alone.stdout == help_whole.stdout


def test_every_command_is_registered_in_the_whole_app():
    res = CliRunner().invoke(make_app(), ["--help"])
    assert res.exit_code == 0
    for name in COMMANDS:
        assert name in res.stdout


def test_installed_command_imports_only_its_own_module():
    code = (
        "import sys; from dvatool.cli import main; "
        f"sys.argv = ['dvatool', 'design', {str(BENCH)!r}, '-f', 'json']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(sorted(m for m in sys.modules if m.startswith('dvatool.cli.')), file=sys.stderr)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = out.stderr.strip().splitlines()[-1]
    assert "dvatool.cli.design" in loaded
    for other in ("batch", "simulate", "report", "sensitivity"):
        assert f"dvatool.cli.{other}'" not in loaded


def test_version_registers_no_command():
    code = (
        "import sys; from dvatool.cli import main; sys.argv = ['dvatool', '--version']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(sorted(m for m in sys.modules if m.startswith('dvatool.cli.')), file=sys.stderr)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"dvatool {__import__('dvatool').__version__}"
    assert out.stderr.strip().splitlines()[-1] == "['dvatool.cli.common']"


@pytest.mark.parametrize("argv", [["--help"], []])
def test_root_help_lists_the_commands_as_the_whole_app_does(argv):
    """``dvatool --help`` and a bare ``dvatool`` list stand-ins of the commands (no parameter
    is built): the text and the exit code are those of the whole application."""
    run = (
        "import sys; sys.argv = ['dvatool', *sys.argv[1:]]\n"
        "try:\n    {}\nexcept SystemExit as exc:\n    print('exit', exc.code, file=sys.stderr)"
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith("_DVATOOL_COMPLETE")}
    env["COLUMNS"] = "100"
    got = [
        subprocess.run(
            [sys.executable, "-c", run.format(call), *argv],
            capture_output=True,
            text=True,
            env=env,
            check=False,
        )
        for call in (
            "from dvatool.cli import main; main()",
            "from dvatool.cli import make_app; make_app()(prog_name='dvatool')",
        )
    ]
    assert got[0].stdout == got[1].stdout
    assert got[0].stderr == got[1].stderr
    assert got[0].stderr.strip().splitlines()[-1] == ("exit 0" if argv else "exit 2")
    for name in COMMANDS:
        assert f"  {name} " in got[0].stdout + got[0].stderr


def test_start_up_objects_are_frozen_only_in_a_one_command_process(monkeypatch):
    """``lasting``: in ``dvatool``'s own process (main() says so) the start-up's objects are
    frozen and the collector runs again after; under a CliRunner nothing changes."""
    import gc

    from dvatool.cli import common

    before = gc.get_freeze_count()
    res = CliRunner().invoke(make_app(["design"]), ["design", str(BENCH), "-f", "json"])
    assert res.exit_code == 0 and gc.get_freeze_count() == before and gc.isenabled()
    monkeypatch.setattr(common, "_PROCESS", [True])
    try:
        with common.lasting():
            assert not gc.isenabled()
            made = [[i] for i in range(1000)]
        assert gc.isenabled() and gc.get_freeze_count() >= before + len(made)
    finally:
        gc.unfreeze()
    gc.disable()  # a collector switched off by the caller stays off
    try:
        with common.lasting():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()
