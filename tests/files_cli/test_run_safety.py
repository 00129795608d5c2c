"""Runs that go wrong end with a reason; the core also runs uncompiled."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import load_scenario as rt_load
from rlv_takeoff import simulate

pytestmark = pytest.mark.compiled  # runs that end in failure, flown


def test_non_finite_state_stops_the_run_and_keeps_the_record():
    """A feather-light inertia makes the aerodynamic damping unstable for RK4 at 0.01 s."""
    sc = scenario(
        initial={"H_m": 300.0, "V_mps": 120.0, "omega_deg_s": [1.0, 1.0, 1.0]},
        mass={"J_kgm2": [1e-3, 1e-3, 1e-3]},
        run={"t_end_s": 10.0},
    )
    r = simulate(sc)
    assert r.status == "non_finite_state"
    assert r.metrics["failure_reason"] == "non-finite state" and not r.metrics["success"]
    assert 1 < r.data.shape[0] < 1000
    assert np.isfinite(r.data).all()
    json.dumps(r.metrics, allow_nan=False)  # metrics stay valid JSON


def test_tail_strike_ends_the_run_as_a_failure():
    base = simulate("open-loop-takeoff").scenario
    sc = scenario(
        base, control={"elevator": {"y": [0.0, 0.0, -25.0]}, "pitch_hold": {"enabled": False}}
    )
    r = simulate(sc)
    assert r.status == "tail_strike" and r.metrics["tail_strike"]
    assert r.metrics["max_pitch_deg"] == pytest.approx(
        r.vehicle.gear.pitch_tail_strike_deg, abs=1e-6
    )
    assert not r.metrics["success"] and r.metrics["failure_reason"] == "tail strike"


def test_runway_overrun_without_rotation():
    sc = scenario(control={"throttle": {"y": [0.4]}}, run={"t_end_s": 400.0})
    r = simulate(sc)
    assert r.status == "runway_overrun"
    assert r.column("X_m")[-1] == pytest.approx(5000.0, abs=1e-3)


SHORT_BRICK = """
import sys
sys.path.insert(0, {tests!r})
import rlv_takeoff as rt
from helpers import scenario
base, _ = rt.load_scenario("nesc-case-2")
print(repr(float(rt.simulate(scenario(base, run={{"t_end_s": 1.0}})).column("omega_x_deg_s")[100])))
"""


def test_core_runs_with_numba_disabled():
    tests = os.path.dirname(os.path.dirname(__file__))
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run(
        [sys.executable, "-c", SHORT_BRICK.format(tests=tests)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    jitted = simulate("nesc-case-2").column("omega_x_deg_s")[100]
    assert float(out.stdout) == pytest.approx(jitted, rel=1e-12)


def test_log_rate_thins_the_record_but_not_the_run():
    base, _ = rt_load("nominal")
    full = simulate(base)
    sparse = simulate(scenario(base, run={"log_every_steps": 10}))
    off = simulate(scenario(base, run={"log_every_steps": 0}))
    assert sparse.data.shape[0] < full.data.shape[0] / 9
    assert off.data.shape[0] <= 2 + len(off.events)  # first row, events, last row
    for r in (sparse, off):  # the same flight, whatever is recorded
        assert r.metrics["t_H_safe_s"] == full.metrics["t_H_safe_s"]
        np.testing.assert_array_equal(r.data[-1], full.data[-1])
    common = np.isin(full.column("t_s"), sparse.column("t_s"))
    np.testing.assert_array_equal(full.column("H_m")[common][:50], sparse.column("H_m")[:50])


@pytest.mark.slow
def test_benchmark_reports_every_key(tmp_path):
    """The benchmark measures and writes; it asserts nothing about speed (machines vary)."""
    import json

    from typer.testing import CliRunner

    from rlv_takeoff.cli.main import app

    out = tmp_path / "results.json"
    result = CliRunner().invoke(app, ["bench", "--out", str(out), "--runs", "5", "--no-cold"])
    assert result.exit_code == 0, result.output
    r = json.loads(out.read_text())
    for key in (
        "nominal_wall_s_median",
        "nominal_real_time_factor",
        "startup_s",
        "jsbsim_real_time_factor",
        "ratio_vs_jsbsim",
        "logging_overhead",
        "peak_memory_MiB",
        "scaling",
        "cmpc",
        "help_wall_s_median",
        "help_target_s",
        "run_command_wall_s_median",
        "run_command_target_s",
    ):
        assert key in r
    assert r["nominal_sim_time_s"] > 90.0 and r["nominal_steps"] > 9000
    assert "real-time factor" in result.output and "(target <= 1.5)" in result.output
