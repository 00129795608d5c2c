"""A user law in a file outside the repository, named in a scenario, flies from the command line
and from Python; a law that cannot fly is one line and exit 2, one that fails in flight a run
that ends with its named status (docs/open-loop.md)."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import rlv_takeoff as rt

pytestmark = pytest.mark.compiled  # they fly

CLI = str(Path(sys.executable).parent / "rlv-takeoff")
LAWS = textwrap.dedent(
    """
    import math

    from rlv_takeoff.laws import Out, Ref, Sig, law, names

    P = names(k_p=-2.0, k_d=-0.4)
    M = names(e=0.0)


    @law(params=P, memory=M)
    def pd(t, sig, ref, prm, mem, rng, out):
        e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
        e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
        out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] - prm[P.k_p] * e - prm[P.k_d] * e_dot
        mem[M.e] = e
        return 0


    @law
    def nan_late(t, sig, ref, prm, mem, rng, out):
        out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] if t < 30.0 else math.nan
        return 0


    def six(t, sig, ref, prm, mem, out):
        return 0
    """
)
SCENARIO = textwrap.dedent(
    """
    base = "nominal"

    [control]
    pitch = "user"

    [control.user]
    pitch = "laws/mine.py:pd"
    params = { k_d = -0.3 }

    [run]
    t_end_s = 60.0
    """
)


@pytest.fixture
def folder(tmp_path):
    """A scenario and its law file (in a folder beside it) outside the repository; the
    commands run from another folder."""
    (tmp_path / "case" / "laws").mkdir(parents=True)
    (tmp_path / "case" / "laws" / "mine.py").write_text(LAWS)
    (tmp_path / "case" / "my.toml").write_text(SCENARIO)
    (tmp_path / "elsewhere").mkdir()
    return tmp_path


def _run(folder, *args):
    return subprocess.run(
        [CLI, "run", str(folder / "case" / "my.toml"), "--out", str(folder / "out"), *args],
        cwd=folder / "elsewhere",
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "COLUMNS": "200"},
    )


def test_a_law_in_a_file_named_in_a_scenario_flies_from_python(folder, monkeypatch):
    monkeypatch.chdir(folder / "elsewhere")  # the file is found from the scenario's folder
    result = rt.simulate(folder / "case" / "my.toml")
    law_file = (folder / "case" / "laws" / "mine.py").resolve()
    assert result.scenario.control.user.pitch == f"{law_file}:pd"
    assert result.status == "time_limit" and result.metrics["t_liftoff_s"] is not None
    assert "user_e" in result.columns and "user_delta_e_cmd_deg" in result.columns


def test_a_law_in_a_file_named_in_a_scenario_flies_from_the_command_line(folder):
    done = _run(folder)
    assert done.returncode == 1, done.stderr  # the run ends at t_end_s: not a takeoff yet
    assert "Traceback" not in done.stderr
    assert done.stdout.startswith(f"my: closed loop, TLC guidance, pitch user {folder}")
    metrics = json.loads((folder / "out" / "metrics.json").read_text())
    assert metrics["status"] == "time_limit" and metrics["t_liftoff_s"] is not None
    config = json.loads((folder / "out" / "config.json").read_text())["scenario"]
    assert config["control"]["user"]["params"] == {"k_d": -0.3}
    import pandas as pd

    columns = pd.read_parquet(folder / "out" / "timeseries.parquet").columns
    assert "user_e" in columns and "user_delta_e_cmd_deg" in columns


@pytest.mark.parametrize(
    ("law", "says"),
    [
        ("laws/mine.py:six", "takes (t, sig, ref, prm, mem, out); a law takes 7 arguments"),
        ("laws/mine.py:pdd", "has no 'pdd'; did you mean 'pd'?"),
        ("laws/none.py:pd", "no such file"),
        ("laws/broken.py:pd", "cannot import broken.py: SyntaxError"),
    ],
    ids=["wrong-signature", "missing-function", "missing-file", "import-error"],
)
def test_a_law_that_cannot_fly_is_one_line_and_exit_2(folder, law, says):
    (folder / "case" / "laws" / "broken.py").write_text("def pd(:\n")
    text = SCENARIO.replace('"laws/mine.py:pd"', f'"{law}"').replace("params = { k_d = -0.3 }", "")
    (folder / "case" / "my.toml").write_text(text)
    done = _run(folder)
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: control.user.pitch = "), lines
    assert says in lines[0], lines[0]
    assert not (folder / "out").exists()


def test_a_law_that_fails_in_flight_is_a_failed_run(folder):
    (folder / "case" / "my.toml").write_text(SCENARIO.replace("params = { k_d = -0.3 }", ""))
    # a law file named by --set is taken from the current folder
    done = _run(folder, "--set", "control.user.pitch=../case/laws/mine.py:nan_late")
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert "error: takeoff failed: the user law gave a command that is not finite" in done.stderr
    metrics = json.loads((folder / "out" / "metrics.json").read_text())
    assert metrics["status"] == "user_law_non_finite" and "nan_late" in metrics["failure_reason"]
