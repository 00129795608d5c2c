"""The command line and the configuration errors a user can make."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rlv_takeoff.cli import app
from rlv_takeoff.config import ConfigError, builtin_names, load_scenario

runner = CliRunner()


def test_builtin_scenarios_are_listed():
    assert {"open-loop-takeoff", "nesc-case-2"} <= set(builtin_names())
    result = runner.invoke(app, ["list"])
    assert result.exit_code == 0
    assert "open-loop-takeoff" in result.output and "nesc-case-2" in result.output


def test_open_loop_takeoff_lifts_off_and_reaches_500_m(tmp_path):
    out = tmp_path / "ol"
    result = runner.invoke(app, ["run", "open-loop-takeoff", "--out", str(out)])
    assert result.exit_code == 0, result.output
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["success"] and metrics["lifted_off"] and not metrics["tail_strike"]
    assert metrics["t_H_safe_s"] > metrics["t_liftoff_s"] > metrics["t_rotation_s"] > 0
    assert metrics["V_liftoff_mps"] > metrics["V_rotation_mps"] > 80.0
    events = json.loads((out / "events.json").read_text())
    assert events[-1]["event"] == "safe_altitude"
    assert events[-1]["H_m"] == pytest.approx(500.0, abs=1e-3)
    header = (out / "timeseries.csv").read_text().split("\n", 1)[0].split(",")
    for column in ("t_s", "X_m", "Y_m", "H_m", "V_mps", "theta_deg", "psi_V_deg", "alpha_deg",
                   "beta_deg", "gamma_V_deg", "pitch_deg", "yaw_deg", "roll_deg",
                   "omega_x_deg_s", "omega_y_deg_s", "omega_z_deg_s", "mass_kg", "thrust_N",
                   "delta_e_deg", "delta_r_deg", "delta_a_deg", "delta_nw_deg", "P_n_N",
                   "P_ml_N", "P_mr_N", "phase"):
        assert column in header
    for key in ("success", "failure_reason", "lifted_off", "t_liftoff_s", "V_liftoff_mps",
                "X_liftoff_m", "V_rotation_mps", "t_H_safe_s", "max_pitch_deg", "tail_strike",
                "max_abs_Y_ground_m", "Y_liftoff_m"):
        assert key in metrics


BAD = {
    "unknown key": ("[mass]\nm_kgg = 5.0\n", "mass.m_kgg"),
    "negative mass": ("[mass]\nm_kg = -5.0\n", "mass.m_kg"),
    "NaN": ("[initial]\nV_mps = nan\n", "initial.V_mps"),
    "negative inertia": ("[mass]\nJ_kgm2 = [1.0, -2.0, 3.0]\n", "mass.J_kgm2"),
    "negative friction": ("[runway]\nmu = -0.1\n", "runway.mu"),
    "pitch out of range": ("[initial]\npitch_deg = 120.0\n", "initial.pitch_deg"),
    "wrong type": ("[run]\ndt_s = \"fast\"\n", "run.dt_s"),
    "bad TOML": ("[run\n", "line 1"),
    "unknown section": ("[engine]\nthrust = 1\n", "engine"),
    "ground roll on the runway": ("[initial]\nroll_deg = 5.0\n", "initial.roll_deg"),
    "schedule lengths": ("[control.throttle]\nx = [0.0, 1.0]\ny = [0.5]\n", "control.throttle"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_scenario_exits_2_with_one_line_naming_the_key(tmp_path, case):
    text, key = BAD[case]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(path), "--out", str(out)])
    assert result.exit_code == 2
    message = result.stderr.strip()
    assert key in message and "bad.toml" in message
    assert len(message.splitlines()) == 1, message
    assert not out.exists()


def test_unknown_scenario_name_suggests_close_names(tmp_path):
    result = runner.invoke(app, ["run", "open-loop-takeof", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "open-loop-takeoff" in result.stderr


def test_missing_file(tmp_path):
    result = runner.invoke(app, ["run", str(tmp_path / "nope.toml"), "--out", str(tmp_path)])
    assert result.exit_code == 2 and "no such file" in result.stderr


def test_vehicle_file_overrides_only_what_it_names(tmp_path):
    (tmp_path / "heavy.toml").write_text("[mass]\nm_kg = 200000.0\n")
    (tmp_path / "sc.toml").write_text('vehicle = "heavy.toml"\n')
    _, vehicle = load_scenario(tmp_path / "sc.toml")
    assert vehicle.mass.m_kg == 200000.0 and vehicle.geometry.S_m2 == 464.0
    (tmp_path / "bad_vehicle.toml").write_text("[gear]\nmu = 0.3\n")
    (tmp_path / "sc2.toml").write_text('vehicle = "bad_vehicle.toml"\n')
    with pytest.raises(ConfigError, match=r"gear\.mu"):
        load_scenario(tmp_path / "sc2.toml")


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and "rlv-takeoff" in result.output


def test_show_config_is_complete_valid_toml(tmp_path):
    import tomllib

    from rlv_takeoff.config import Scenario
    result = runner.invoke(app, ["show-config", "crosswind"])
    assert result.exit_code == 0, result.output
    data = tomllib.loads(result.stdout)
    assert data["wind"]["crosswind_mps"] == 5.0 and data["guidance"]["period_s"] == 0.1
    sc, _ = load_scenario("crosswind")
    assert Scenario.model_validate(data) == sc            # the printed file is the scenario
    (tmp_path / "resolved.toml").write_text(result.stdout)
    assert load_scenario(tmp_path / "resolved.toml")[0] == sc
    vehicle = runner.invoke(app, ["show-config", "crosswind", "--vehicle"])
    assert tomllib.loads(vehicle.stdout)["mass"]["m_kg"] == 188769.0


def test_set_overrides_a_key_and_is_validated(tmp_path):
    out = tmp_path / "o"
    result = runner.invoke(app, ["run", "nesc-case-2", "--out", str(out),
                                 "--set", "run.t_end_s=2.0", "--set", "control.period_s=0.02"])
    assert result.exit_code == 1, result.output            # a time-limited brick: no takeoff
    config = json.loads((out / "config.json").read_text())["scenario"]
    assert config["run"]["t_end_s"] == 2.0 and config["control"]["period_s"] == 0.02
    shown = runner.invoke(app, ["show-config", "nominal", "--set", "control.pitch=mpc"])
    assert 'pitch = "mpc"' in shown.stdout
    for bad, key in (("run.t_end_s=-1", "run.t_end_s"), ("nope.key=1", "nope"),
                     ("justtext", "KEY=VALUE")):
        result = runner.invoke(app, ["show-config", "nominal", "--set", bad])
        assert result.exit_code == 2 and key in result.stderr, bad
        assert len(result.stderr.strip().splitlines()) == 1


def test_a_failed_takeoff_exits_1_with_its_reason(tmp_path):
    out = tmp_path / "strike"
    result = runner.invoke(app, ["run", "open-loop-takeoff", "--out", str(out),
                                 "--set", "control.elevator.y=[0.0, 0.0, -25.0]",
                                 "--set", "control.pitch_hold.enabled=false"])
    assert result.exit_code == 1
    assert "tail strike" in result.output
    assert json.loads((out / "metrics.json").read_text())["failure_reason"] == "tail strike"


@pytest.mark.parametrize("command", ["run", "reproduce", "list", "show-config", "plot"])
def test_every_command_has_help(command):
    result = runner.invoke(app, [command, "--help"])
    assert result.exit_code == 0
    assert "Usage" in result.output and len(result.output.splitlines()) > 4


def test_load_results_reads_back_what_run_wrote(tmp_path):
    import pandas as pd

    from rlv_takeoff import load_results, simulate, write_results
    r = simulate("lateral-offset-1m")
    write_results(r, tmp_path / "r")
    back = load_results(tmp_path / "r")
    assert isinstance(back.timeseries, pd.DataFrame)
    assert list(back.timeseries.columns) == list(r.columns)
    np.testing.assert_array_equal(back.timeseries.to_numpy(), r.data)   # Parquet is exact
    assert back.metrics == json.loads(json.dumps(r.metrics))
    assert back.events == r.events and back.nominal is not None
    assert back.config["scenario"]["name"] == "lateral-offset-1m"


def test_a_failed_write_leaves_no_folder(tmp_path, monkeypatch):
    import pandas as pd

    from rlv_takeoff import simulate, write_results
    r = simulate("nesc-case-2")

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(pd.DataFrame, "to_parquet", broken)
    with pytest.raises(OSError):
        write_results(r, tmp_path / "out")
    assert list(tmp_path.iterdir()) == []
