"""The start of a process: ``import rlv_takeoff`` is light, its public names still work, the
console script imports only what a command uses (issue 23: the modules, not a wall time, as
the machine is shared), and a Ctrl-C while the command line is being imported is one line and
exit code 130."""

import importlib
import inspect
import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import typer

import rlv_takeoff as rt
from helpers import as_a_shell_starts_it
from rlv_takeoff.cli import common, listing

SCRIPT = Path(sys.executable).parent / "rlv-takeoff"
HEAVY = ("numpy", "numba", "pandas", "pydantic", "typer", "matplotlib")
# what `--help` and `--version` never import: the compiled core, the configuration's models
# and arrays, the tables, the figures, the studies' statistics, a cluster
NOT_TO_START = (
    "numba",
    "llvmlite",
    "numpy",
    "pandas",
    "pydantic",
    "matplotlib",
    "scipy",
    "pyarrow",
    "dask",
    "SALib",
    "control",
)
# what `run` has no use for: figures, the studies' statistics, a cluster, loop analysis
NOT_TO_RUN = ("matplotlib", "dask", "distributed", "SALib", "control")
# the console script's own main, in a new Python; the names of the modules loaded by the end
# go to the file named first, with the exit code
PROBE = """
import json, sys
modules, sys.argv = sys.argv[1], ["rlv-takeoff", *sys.argv[2:]]
code = 0
from rlv_takeoff._entry import main
try:
    main()
except SystemExit as exc:
    code = exc.code
with open(modules, "w") as file:
    json.dump({"code": code, "modules": sorted(sys.modules)}, file)
"""


def imported(tmp_path: Path, *args: str, code: str = PROBE) -> set[str]:
    """The modules a new process of ``rlv-takeoff ARGS`` (run in ``tmp_path``) has loaded when
    it exits, which it does with 0."""
    found = tmp_path / "modules.json"
    done = subprocess.run(
        [sys.executable, "-c", code, str(found), *args],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    )
    probe = json.loads(found.read_text())
    assert probe["code"] in (0, None), done.stderr
    return set(probe["modules"])


def packages(modules: set[str]) -> set[str]:
    return {m.partition(".")[0] for m in modules}


@pytest.mark.parametrize("args", [["--help"], ["--version"]])
def test_help_and_version_import_none_of_the_heavy_modules(tmp_path, args):
    assert packages(imported(tmp_path, *args)) & set(NOT_TO_START) == set()


@pytest.mark.parametrize("command", [["run"], ["reproduce"], ["campaign", "run"]])
def test_the_help_of_a_command_imports_none_of_them_but_typers_pydantic(tmp_path, command):
    # typer checks a command's option values with pydantic's TypeAdapter: it imports pydantic
    # to build them, not the configuration (nor numpy)
    found = packages(imported(tmp_path, *command, "--help"))
    assert found & set(NOT_TO_START) <= {"pydantic"}


# the compiled core alone, its kernels loaded: what numba imports of scipy for the core's
# linear algebra (scipy.linalg's BLAS and LAPACK)
CORE_ONLY = PROBE.replace(
    "from rlv_takeoff._entry import main",
    "from rlv_takeoff.core import entry\nentry.kernels()\nmain = lambda: None",
)


@pytest.mark.compiled
def test_run_imports_no_module_it_does_not_use(tmp_path):
    """``run nominal --no-csv``: no figures, studies' statistics, cluster or loop analysis, and
    of scipy no more than the compiled core loads; it writes no figure either."""
    ran = imported(tmp_path, "run", "nominal", "--out", "r", "--no-csv")
    assert "rlv_takeoff.core.entry" in ran  # it flew
    assert packages(ran) & set(NOT_TO_RUN) == set()
    scipy = {m for m in ran if packages({m}) == {"scipy"}}
    assert scipy <= imported(tmp_path, code=CORE_ONLY)
    manifest = json.loads((tmp_path / "r" / "manifest.json").read_text())
    written = sorted(p.name for p in (tmp_path / "r").iterdir())
    assert written == sorted([*manifest["files"], "manifest.json"])
    assert not [name for name in written if name.endswith((".png", ".html", ".csv"))]


def test_force_lists_the_other_commands_that_write_a_folder_of_a_kind():
    """The commands that ``--force`` names, read from the source, write the kinds of folders
    that the studies' registry declares, each its own (the help imports no study)."""
    from rlv_takeoff.studies import kinds

    kind_of = {}
    for name in listing.replaceable():
        module = importlib.import_module(f"rlv_takeoff.cli.{listing.declared()[name][0]}")
        command = typer.main.get_group(module.commands).commands[name]
        source = inspect.getsource(command.callback)
        kind_of[name] = re.search(r'writing\(out_dir, "([^"]+)"', source).group(1)
    commands = ("run", "reproduce", "envelope", "field-length", "baselines", "analyse")
    assert tuple(kind_of) == commands
    assert set(kind_of.values()) == set(kinds())
    assert "(`run`, `reproduce`, `envelope`, `field-length`, `baselines`)." in common.force_help(
        "analyse"
    )


def test_import_rlv_takeoff_imports_nothing_heavy():
    code = f"import sys, rlv_takeoff; print([m for m in {HEAVY!r} if m in sys.modules])"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_the_public_names_are_there_when_asked_for():
    import rlv_takeoff.simulation.flight  # noqa: F401 - the submodule does not hide the function

    assert callable(rt.simulate) and rt.simulate.__module__ == "rlv_takeoff.simulation.flight"
    for name in rt.__all__:
        assert getattr(rt, name) is not None and name in dir(rt)
    assert (
        rt.Result.__name__ == "Result"
        and rt.write_results.__module__ == "rlv_takeoff.files.results"
    )


def test_ctrl_c_while_importing_is_one_line_and_exit_130(tmp_path):
    """SIGINT shortly after the start, while the command line is still being imported (about
    0.5 s); a shorter delay is tried if a longer one came after the imports."""
    for command in (["reproduce", "--out", "X"], ["run", "nominal", "--out", "X"]):
        lines = []
        for delay in (0.2, 0.1, 0.05):
            process = subprocess.Popen(
                [str(SCRIPT), *command],
                cwd=tmp_path,
                text=True,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                preexec_fn=as_a_shell_starts_it,
            )
            time.sleep(delay)
            process.send_signal(signal.SIGINT)
            _, stderr = process.communicate(timeout=120)
            assert process.returncode == 130 and "Traceback" not in stderr, stderr
            lines = stderr.splitlines()
            if lines == ["interrupted"]:
                break
        assert lines == ["interrupted"], f"never interrupted while importing: {lines}"
        assert not (tmp_path / "X").exists()
