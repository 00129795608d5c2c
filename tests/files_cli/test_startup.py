"""The start of a process: ``import rlv_takeoff`` is light, its public names still work, and a
Ctrl-C while the command line is being imported is one line and exit code 130."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import rlv_takeoff as rt
from helpers import as_a_shell_starts_it

SCRIPT = Path(sys.executable).parent / "rlv-takeoff"
HEAVY = ("numpy", "numba", "pandas", "pydantic", "typer", "matplotlib")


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
