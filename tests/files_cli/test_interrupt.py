"""Ctrl-C during a compiled call: numba hands the result back with the interrupt pending and
CPython turns it into a SystemError; the command line makes it one line and exit code 130,
the Python API a KeyboardInterrupt again, in every command that flies."""

import signal
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import rlv_takeoff.cli.main as cli
from helpers import as_a_shell_starts_it
from rlv_takeoff.core import entry as kernel
from rlv_takeoff.studies.campaign import runner

pytestmark = pytest.mark.compiled  # Ctrl-C while the core flies, in a child process

# the loop announces itself on stderr when it is called (after a compilation, if the cache is
# cold), so that the signal comes while it flies: about 0.8 s at dt = 1 ms
MARKED = """
import sys
import rlv_takeoff.core.entry as kernel
kernels = kernel.kernels
def marked():
    start, advance = kernels()
    def flying(*args):
        print("flying", file=sys.stderr, flush=True)
        return advance(*args)
    return start, flying
kernel.kernels = marked
"""
CLI = MARKED + "from rlv_takeoff._entry import main\nsys.argv[0] = 'rlv-takeoff'\nmain()\n"
API = (
    MARKED
    + """
import rlv_takeoff as rt
sc, vehicle = rt.load_scenario("nominal", {"run.dt_s": 1e-3})
try:
    rt.simulate(sc, vehicle)
except KeyboardInterrupt:
    print("KeyboardInterrupt caught")
"""
)


def interrupted_while_flying(code: str, *args: str, cwd: Path) -> tuple[int, str, list[str]]:
    """(exit code, stdout, the stderr lines after the loop started) of ``code`` run with
    ``args``, sent SIGINT shortly after the loop was called."""
    process = subprocess.Popen(
        [sys.executable, "-c", code, *args],
        cwd=cwd,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=as_a_shell_starts_it,
    )
    assert process.stderr is not None
    for line in process.stderr:
        if line == "flying\n":
            break
    else:
        pytest.fail(f"the loop was never called: {process.communicate()}")
    try:
        process.wait(timeout=0.1)  # still flying: it has not returned yet
    except subprocess.TimeoutExpired:
        pass
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    return process.returncode, stdout, stderr.splitlines()


def test_ctrl_c_while_run_flies_is_one_line_and_exit_130(tmp_path):
    out = tmp_path / "r"
    code, _, lines = interrupted_while_flying(
        CLI, "run", "nominal", "--set", "run.dt_s=1e-3", "--out", str(out), cwd=tmp_path
    )
    assert code == 130 and lines == [f"interrupted: nothing written; {out} is unchanged"], lines
    assert list(tmp_path.iterdir()) == []  # no results, no staging folder


def test_ctrl_c_while_simulate_flies_is_a_keyboard_interrupt(tmp_path):
    code, stdout, lines = interrupted_while_flying(API, cwd=tmp_path)
    assert code == 0 and stdout == "KeyboardInterrupt caught\n" and lines == [], lines


def fly_interrupted(*args):
    """What numba's dispatcher raises when a Ctrl-C came while the loop flew."""
    try:
        raise KeyboardInterrupt
    except KeyboardInterrupt as exc:
        raise SystemError(
            "CPUDispatcher(<function advance>) returned a result with an exception set"
        ) from exc


KERNELS = kernel.kernels


def flying(advance):
    """``entry.kernels`` whose loop is ``advance`` (the run set up as ever)."""
    return lambda: (KERNELS()[0], advance)


def test_the_api_raises_keyboard_interrupt(monkeypatch):
    monkeypatch.setattr(kernel, "kernels", flying(fly_interrupted))
    from rlv_takeoff import simulate

    with pytest.raises(KeyboardInterrupt):
        simulate("nominal")
    other = flying(lambda *a: (_ for _ in ()).throw(SystemError("other")))
    monkeypatch.setattr(kernel, "kernels", other)
    with pytest.raises(SystemError, match="other"):  # a SystemError of its own stays one
        simulate("nominal")


def fly_nominal(*args, **kwargs):
    """A campaign's flight in this process (its kept cases, a rerun)."""
    from rlv_takeoff import simulate

    return simulate("nominal")


COMMANDS = {
    "run": ["run", "nominal"],
    "reproduce": ["reproduce"],
    "envelope": ["envelope", "--points", "3"],
    "field-length": ["field-length", "nominal"],
    "baselines": ["baselines", "--dispersion-runs", "0"],
    "analyse": ["analyse", "nominal"],
    "campaign run": ["campaign", "run", "paper-dispersion"],
    "campaign rerun": ["campaign", "rerun", "somewhere", "--case", "0"],
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_ctrl_c_in_every_command_that_flies_is_one_line_and_exit_130(
    command, tmp_path, monkeypatch
):
    monkeypatch.setattr(kernel, "kernels", flying(fly_interrupted))
    monkeypatch.setattr(runner, "run_campaign", fly_nominal)
    monkeypatch.setattr(runner, "rerun_case", fly_nominal)
    result = CliRunner().invoke(cli.app, [*COMMANDS[command], "--out", str(tmp_path / "out")])
    lines = result.stderr.strip().splitlines()
    assert result.exit_code == 130, result.output
    # the last line below a progress bar, if the command has one
    assert lines[-1].startswith("interrupted") and len(lines) <= 2, result.output
    assert "Error" not in result.output and "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


def test_ctrl_c_in_a_short_compiled_call_of_a_command_is_one_line(tmp_path, monkeypatch):
    """The shell calls compiled kernels outside the loop too (the design's and the
    linearisation's derivatives): the commands translate those as well."""
    monkeypatch.setattr("rlv_takeoff.simulation.flight.simulate", fly_interrupted)
    out = tmp_path / "out"
    for args in (["run", "nominal", "--out", str(out)], ["list"]):
        if args[0] == "list":
            monkeypatch.setattr("rlv_takeoff.cli.show.builtin_names", fly_interrupted)
        result = CliRunner().invoke(cli.app, args)
        assert result.exit_code == 130, result.output
        assert len(result.stderr.strip().splitlines()) == 1, result.output
    assert not out.exists()
