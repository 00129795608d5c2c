"""The package and the console script before any command runs: ``dir(rlv_takeoff)`` lists the
public names, importing the package imports next to nothing (so the console script catches a
Ctrl-C almost from its start), and a Ctrl-C before a command takes over is the documented one
line, "interrupted", and exit code 130."""

import subprocess
import sys

import pytest
from typer.testing import CliRunner

import rlv_takeoff as rt
import rlv_takeoff.cli.main as cli
from rlv_takeoff import _entry


def test_dir_lists_the_public_names_only():
    names = dir(rt)
    assert set(rt.__all__) <= set(names)
    assert {n for n in names if not n.startswith("__")} == set(rt.__all__) - {"__version__"}
    for name in ("Any", "TYPE_CHECKING", "importlib", "sys", "types", "_EXPORTS"):
        assert name not in names


def test_importing_the_package_imports_nothing_but_itself():
    code = (
        "import sys; before = set(sys.modules); import rlv_takeoff; "
        "print(sorted(set(sys.modules) - before))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert eval(done.stdout) in (["rlv_takeoff"], ["__future__", "rlv_takeoff"])


def interrupt(*args, **kwargs):
    raise KeyboardInterrupt


def test_ctrl_c_before_a_command_runs_is_one_line_and_exit_130(monkeypatch, capsys):
    monkeypatch.setattr(cli, "main", interrupt)  # typer building the command line, say
    with pytest.raises(SystemExit) as exit_:
        _entry.main()
    assert exit_.value.code == 130 and capsys.readouterr().err == "interrupted\n"


def test_ctrl_c_while_the_options_are_read_is_one_line_and_exit_130(monkeypatch):
    monkeypatch.setattr(cli.out, "print", interrupt)  # in the callback of --version
    result = CliRunner().invoke(cli.app, ["--version"])
    assert result.exit_code == 130 and result.stderr == "interrupted\n", result.output
