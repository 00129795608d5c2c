"""The command line and the configuration errors a user can make."""

import json
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from typer.testing import CliRunner

from helpers import packed_bytes
from rlv_takeoff import simulate
from rlv_takeoff.cli.main import app
from rlv_takeoff.config import ConfigError, builtin_names, load_scenario
from rlv_takeoff.design.nominal import design_nominal, nose_lift_authority_speed

pytestmark = pytest.mark.compiled  # the configuration is checked by what it flies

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
    for column in (
        "t_s",
        "X_m",
        "Y_m",
        "H_m",
        "V_mps",
        "theta_deg",
        "psi_V_deg",
        "alpha_deg",
        "beta_deg",
        "gamma_V_deg",
        "pitch_deg",
        "yaw_deg",
        "roll_deg",
        "omega_x_deg_s",
        "omega_y_deg_s",
        "omega_z_deg_s",
        "mass_kg",
        "thrust_N",
        "delta_e_deg",
        "delta_r_deg",
        "delta_a_deg",
        "delta_nw_deg",
        "P_n_N",
        "P_ml_N",
        "P_mr_N",
        "phase",
    ):
        assert column in header
    for key in (
        "success",
        "failure_reason",
        "lifted_off",
        "t_liftoff_s",
        "V_liftoff_mps",
        "X_liftoff_m",
        "V_rotation_mps",
        "t_H_safe_s",
        "max_pitch_deg",
        "tail_strike",
        "max_abs_Y_ground_m",
        "Y_liftoff_m",
    ):
        assert key in metrics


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


def _show_config(args, path):
    """``rlv-takeoff show-config ARGS > path``."""
    result = runner.invoke(app, ["show-config", *args])
    assert result.exit_code == 0, result.output
    path.write_text(result.stdout)
    return path


@pytest.mark.parametrize("name", builtin_names())
def test_show_config_output_packs_the_same_from_another_folder(name, tmp_path, monkeypatch):
    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    monkeypatch.chdir(tmp_path / "a")
    _show_config([name], Path("shown.toml"))
    monkeypatch.chdir(tmp_path / "b")
    assert packed_bytes(*load_scenario("../a/shown.toml")) == packed_bytes(*load_scenario(name))


def test_show_config_fills_every_default_and_shows_derived_values_as_comments():
    text = runner.invoke(app, ["show-config", "crosswind"]).stdout
    shown = tomllib.loads(text)
    sc, vehicle = load_scenario("crosswind")
    assert shown["wind"]["crosswind_mps"] == 5.0 and shown["guidance"]["period_s"] == 0.1
    assert shown["vehicle"] == {"base": "default", **vehicle.model_dump(mode="json")}
    # one source: what the run derives from the inputs is a comment, never a key that would
    # override an edited input (issue 20, item 1)
    assert shown["mass"] == {} and "V_R_mps" not in shown["nominal"]
    for key in ("pitch_deg", "psi_V_deg", "throttle"):
        assert key not in shown["initial"], key
    V_R = nose_lift_authority_speed(sc, vehicle) * sc.nominal.V_R_margin
    assert V_R == design_nominal(sc, vehicle).V_R
    for comment in (
        f"# V_R_mps = {V_R!r}  (derived: nominal.V_R_margin = 1.6 x the nose-lift",
        "# m_kg = 188769.0  (derived: vehicle.mass.m_kg",
        "# pitch_deg = 3.0  (derived: the three-wheel attitude",
        f"# throttle = {sc.nominal.throttle!r}  (derived: nominal.throttle",
    ):
        assert comment in text, comment
    open_loop = runner.invoke(app, ["show-config", "open-loop-takeoff"]).stdout
    assert "# throttle = 0.8  (derived: control.throttle.y[0]" in open_loop
    assert "V_R_mps" not in open_loop
    alone = runner.invoke(app, ["show-config", "crosswind", "--vehicle"])
    assert tomllib.loads(alone.stdout)["mass"]["m_kg"] == 188769.0


def _leaves(table, prefix):
    """(dotted key, value) of every value in a nested table."""
    for key, value in table.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _moved(value):
    """Two other values near ``value`` of its type (the first valid one is used)."""
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, int):
        return [value + 1, value - 1]
    if isinstance(value, float):
        return [value * 1.01 if value else 0.01, value * 0.99 if value else -0.01]
    if isinstance(value, list):
        return [[v * 1.01 for v in value], [v * 0.99 for v in value]]
    return {"on-off": ["fully-modulating"]}.get(value, ["quasi-modulating"])


def _edited(text, key, value, path):
    """The show-config ``text`` with ``key`` set to ``value``, as a user edits the file."""
    data = tomllib.loads(text)
    *tables, name = key.split(".")
    table = data
    for part in tables:
        table = table.setdefault(part, {})
    table[name] = value
    path.write_text(tomli_w.dumps(data))
    return path


SCENARIO_EDITS = {
    "nominal.V_R_margin": 2.0,
    "nominal.throttle": 0.8,
    "nominal.pitch_climb_deg": 12.0,
    "initial.Y_m": 1.0,
    "initial.throttle": 0.9,
    "initial.pitch_deg": 4.0,
    "mass.m_kg": 200000.0,
    "uncertainty.lift": 0.95,
    "control.pitch": "mpc",
    "runway.length_m": 4000.0,
    "guidance.clock": "time",
    "wind.crosswind_mps": 3.0,
    "decision.V1_mps": 60.0,
}


def test_every_vehicle_key_and_scenario_keys_edited_in_show_config_equal_set(tmp_path):
    """Issue 20, item 1: editing the saved show-config output gives exactly the --set run (the
    packed arrays, bit for bit), and each edit changes the run (the test cannot pass by a key
    that does nothing)."""
    text = runner.invoke(app, ["show-config", "nominal"]).stdout
    base = packed_bytes(*load_scenario("nominal"))
    vehicle = load_scenario("nominal")[1].model_dump(mode="json")
    edits = []
    for key, value in _leaves(vehicle, "vehicle."):
        if key == "vehicle.name":
            continue
        for moved in _moved(value):
            try:
                load_scenario("nominal", {key: moved})
            except ConfigError:
                continue
            edits.append((key, moved))
            break
        else:
            raise AssertionError(f"no valid value near {key} = {value}")
    edits += list(SCENARIO_EDITS.items())
    assert len(edits) > 70
    unchanged = []
    for key, value in edits:
        by_set = packed_bytes(*load_scenario("nominal", {key: value}))
        by_file = packed_bytes(*load_scenario(_edited(text, key, value, tmp_path / "edited.toml")))
        assert by_file == by_set, key
        if by_set == base:
            unchanged.append(key)
    assert unchanged == [], f"these keys change nothing packed: {unchanged}"


def test_show_config_embeds_a_relative_vehicle_file(tmp_path, monkeypatch):
    for sub in "abc":
        (tmp_path / sub).mkdir()
    (tmp_path / "a" / "heavy.toml").write_text("[mass]\nm_kg = 195000.0\n")
    (tmp_path / "a" / "sc.toml").write_text('vehicle = "heavy.toml"\n[initial]\nY_m = 1.0\n')
    monkeypatch.chdir(tmp_path / "a")
    thrust = {"vehicle.propulsion.T_max_N": 1.05e6}
    _show_config(
        ["sc.toml", "--set", "vehicle.propulsion.T_max_N=1.05e6"], tmp_path / "b" / "shown.toml"
    )
    monkeypatch.chdir(tmp_path / "c")
    sc, vehicle = load_scenario("../b/shown.toml")
    assert vehicle.mass.m_kg == 195000.0 and vehicle.propulsion.T_max_N == 1.05e6
    assert packed_bytes(sc, vehicle) == packed_bytes(*load_scenario("../a/sc.toml", thrust))


@pytest.mark.parametrize("name", ["nominal", "crosswind", "open-loop-takeoff"])
def test_show_config_output_simulates_the_same(name, tmp_path):
    saved = _show_config([name], tmp_path / "shown.toml")
    again, first = simulate(saved).metrics, simulate(name).metrics
    assert json.dumps(again, sort_keys=True) == json.dumps(first, sort_keys=True)


def test_set_overrides_a_key_and_is_validated(tmp_path):
    out = tmp_path / "o"
    result = runner.invoke(
        app,
        [
            "run",
            "nesc-case-2",
            "--out",
            str(out),
            "--set",
            "run.t_end_s=2.0",
            "--set",
            "control.period_s=0.02",
        ],
    )
    assert result.exit_code == 0, result.output  # a brick: completed, no takeoff
    config = json.loads((out / "config.json").read_text())["scenario"]
    assert config["run"]["t_end_s"] == 2.0 and config["control"]["period_s"] == 0.02
    shown = runner.invoke(app, ["show-config", "nominal", "--set", "control.pitch=mpc"])
    assert 'pitch = "mpc"' in shown.stdout
    for bad, key in (
        ("run.t_end_s=-1", "run.t_end_s"),
        ("nope.key=1", "nope"),
        ("justtext", "KEY=VALUE"),
    ):
        result = runner.invoke(app, ["show-config", "nominal", "--set", bad])
        assert result.exit_code == 2 and key in result.stderr, bad
        assert len(result.stderr.strip().splitlines()) == 1


def test_a_failed_takeoff_exits_1_with_its_reason(tmp_path):
    out = tmp_path / "strike"
    result = runner.invoke(
        app,
        [
            "run",
            "open-loop-takeoff",
            "--out",
            str(out),
            "--set",
            "control.elevator.y=[0.0, 0.0, -25.0]",
            "--set",
            "control.pitch_hold.enabled=false",
        ],
    )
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
    np.testing.assert_array_equal(back.timeseries.to_numpy(), r.data)  # Parquet is exact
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


def _help(command: str, option: str) -> str:
    import typer

    group = typer.main.get_command(app)
    (param,) = [p for p in group.get_command(None, command).params if p.name == option]
    return param.help


@pytest.mark.parametrize(
    "command", ["run", "reproduce", "envelope", "field-length", "baselines", "analyse"]
)
def test_the_help_of_force_names_the_other_commands_of_each(command):
    text = _help(command, "force")
    others = {"run", "reproduce", "envelope", "field-length", "baselines", "analyse"} - {command}
    listed = text[text.index("(") + 1 : text.index(")")]
    assert {name.strip(" `") for name in listed.split(",")} == others, text
    assert "anything this tool did not write is never replaced" in text


def test_the_help_of_bench_cold_gives_the_time_of_the_announced_compilation():
    """The time the notice states is the first result with an empty cache that `make bench`
    measured (benchmarks/results.json), to the nearest 5 s."""
    from rlv_takeoff.core.entry import COMPILE_TIME

    assert COMPILE_TIME in _help("bench", "cold")
    results = Path(__file__).parents[2] / "benchmarks" / "results.json"
    measured = json.loads(results.read_text())["first_compilation_s"]
    stated = re.fullmatch(r"about (\d+) s on 2 cores", COMPILE_TIME)
    assert stated and int(stated[1]) == 5 * round(measured / 5), (COMPILE_TIME, measured)


@pytest.mark.parametrize("X_stop_m", [None, 2950.0])
def test_the_table_of_run_shows_the_metrics_measured(X_stop_m, tmp_path, monkeypatch):
    from fake_run import fake_result

    result = fake_result(outcome="stopped")
    result.metrics.update(t_liftoff_s=None, X_stop_m=X_stop_m, t_H_safe_s=None)
    monkeypatch.setattr("rlv_takeoff.simulation.flight.simulate", lambda *a: result)
    done = runner.invoke(app, ["run", "nominal", "--out", str(tmp_path / "r")])
    assert done.exit_code == 0, done.output
    assert "t_liftoff_s" in done.stdout and "–" in done.stdout  # the lift-off's, always
    assert ("X_stop_m" in done.stdout) == (X_stop_m is not None)
    assert "2950" in done.stdout or X_stop_m is None
    assert "t_H_safe_s" not in done.stdout
