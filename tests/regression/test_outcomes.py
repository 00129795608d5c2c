"""Honest outcomes: a takeoff that cannot be designed is a failed result, a run that is no
takeoff gets no takeoff verdict, a metric that was not measured is null, and every sentence of
the report is computed from the runs."""

from __future__ import annotations

import copy
import json

import pytest
from typer.testing import CliRunner

from helpers import scenario
from rlv_takeoff import load_scenario, simulate, write_results
from rlv_takeoff.cli.main import app
from rlv_takeoff.files.results import load_results
from rlv_takeoff.studies.paper import FINDINGS, finding, run_scenarios
from rlv_takeoff.studies.text import format_value
from rlv_takeoff.views.report import write_report

runner = CliRunner()

CANNOT_BE_DESIGNED = {
    "too heavy": ({"mass": {"m_kg": 300000.0}}, "nominal design: no lift-off"),
    "throttle too low": ({"nominal": {"throttle": 0.05}}, "nominal design: no lift-off"),
}


@pytest.mark.parametrize("case", sorted(CANNOT_BE_DESIGNED))
def test_a_nominal_that_cannot_be_designed_is_a_failed_takeoff(case, tmp_path):
    sections, reason = CANNOT_BE_DESIGNED[case]
    base, _ = load_scenario("nominal")
    r = simulate(scenario(base, **sections))
    m = r.metrics
    assert m["outcome"] == "failure" and m["success"] is False and m["takeoff"] is True
    assert m["failure_reason"].startswith(reason), m["failure_reason"]
    assert r.status == "nominal_design_failed" and r.data.shape[0] == 0 and r.nominal is None
    for key in ("t_liftoff_s", "H_rms_error_m", "max_pitch_deg", "fuel_used_kg", "t_end_s"):
        assert m[key] is None, key  # nothing was flown: nothing measured
    back = load_results(write_results(r, tmp_path / "out"))
    assert back.metrics["failure_reason"] == m["failure_reason"]
    assert len(back.timeseries) == 0 and "H_m" in back.timeseries.columns


def test_the_cli_writes_the_failed_design_and_exits_1(tmp_path):
    out = tmp_path / "heavy"
    result = runner.invoke(app, ["run", "nominal", "--out", str(out), "--set", "mass.m_kg=300000"])
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    assert "nominal design: no lift-off" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["failure_reason"].startswith("nominal design: no lift-off")


def test_a_short_runway_is_the_closed_loops_to_find():
    """The nominal is designed on a runway long enough: a runway shorter than the takeoff
    needs is an overrun of the flight itself, at the runway's end."""
    base, _ = load_scenario("nominal")
    r = simulate(scenario(base, runway={"length_m": 2000.0}))
    assert r.metrics["failure_reason"] == "runway overrun" and r.nominal is not None
    assert r.column("X_m")[-1] == pytest.approx(2000.0, abs=1e-3)


def test_a_verification_case_in_the_air_is_no_takeoff(tmp_path):
    m = simulate("nesc-case-2").metrics
    assert m["takeoff"] is False and m["outcome"] == "completed"
    assert m["success"] is None and m["failure_reason"] is None and m["lifted_off"] is None
    assert m["X_screen_m"] is None and m["V_screen_mps"] is None  # no lift-off: no screen
    result = runner.invoke(app, ["run", "nesc-case-2", "--out", str(tmp_path / "nesc")])
    assert result.exit_code == 0, result.output
    assert "FAILED" not in result.output and "completed" in result.output


def test_a_rotation_speed_below_the_nose_lift_authority_is_a_failed_design(tmp_path):
    base, _ = load_scenario("nominal")
    r = simulate(scenario(base, nominal={"V_R_mps": 10.0}))
    V_auth = simulate(base).metrics["V_nose_lift_authority_mps"]
    assert r.status == "nominal_design_failed" and r.metrics["outcome"] == "failure"
    assert r.metrics["failure_reason"] == (
        "nominal design: nominal.V_R_mps = 10 m/s is below the speed at which full elevator "
        f"lifts the nose wheel ({V_auth:.1f} m/s)"
    )
    result = runner.invoke(
        app, ["run", "nominal", "--out", str(tmp_path / "r"), "--set", "nominal.V_R_mps=10"]
    )
    assert result.exit_code == 1, result.output
    assert "nominal.V_R_mps = 10 m/s is below" in result.stderr


def test_an_aborted_run_in_the_air_is_a_failure_but_no_takeoff():
    sc = scenario(
        initial={"H_m": 300.0, "V_mps": 120.0, "omega_deg_s": [1.0, 1.0, 1.0]},
        mass={"J_kgm2": [1e-3, 1e-3, 1e-3]},
        run={"t_end_s": 10.0},
    )
    m = simulate(sc).metrics
    assert m["outcome"] == "failure" and m["success"] is None
    assert m["failure_reason"] == "non-finite state"


def test_metrics_a_run_did_not_measure_are_null():
    """Cut at 5 s the closed loop is still rolling: no lift-off, no height tracking, no pitch
    freedom, no TLC airborne gains; the speed tracking and the roll are measured."""
    base, _ = load_scenario("nominal")
    m = simulate(scenario(base, run={"t_end_s": 5.0})).metrics
    assert m["outcome"] == "failure" and m["failure_reason"].startswith("time limit")
    for key in (
        "t_liftoff_s",
        "H_rms_error_m",
        "max_abs_H_error_m",
        "alpha_rms_error_deg",
        "max_cond_B_a",
        "max_abs_alpha_correction_deg",
        "X_screen_m",
        "psi_liftoff_deg",
        "max_abs_beta_deg",
    ):  # V stays below 20 m/s in 5 s
        assert m[key] is None, key
    assert m["V_rms_error_mps"] is not None and m["max_abs_Y_ground_m"] < 1e-9
    assert format_value(None) == "–"


def test_column_lookup_names_the_close_columns():
    r = simulate(scenario(load_scenario("nesc-case-2")[0], run={"t_end_s": 0.1}))
    with pytest.raises(KeyError, match="H_m"):
        r.column("H")
    with pytest.raises(KeyError, match=r"did you mean H_m, "):  # the same but for case first
        r.column("h_m")


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    """The paper's scenarios cut at 5 s: every run fails (time limit), as after --t-end 5."""
    out = tmp_path_factory.mktemp("reduced")
    return out, run_scenarios(out, t_end_s=5.0)


def test_a_reduced_report_gets_a_banner_and_no_contradictions(reduced):
    out, runs = reduced
    figures = {number: out / "blank.png" for number in FINDINGS}
    (out / "blank.png").write_bytes(b"")
    text = write_report(runs, figures, out).read_text()
    assert "Reduced run" in text and "capped at 5 s" in text
    assert "<h1>rlv-takeoff: a reduced run of the paper" in text and "reproduced" not in text
    assert "12 of 12 runs did not succeed" in text
    for wrong in ("Both reach", "nan", "inf ", "float division", "lifts off at"):
        assert wrong not in text, wrong
    for number in FINDINGS:
        assert finding(number, runs).startswith("Not available:")


def test_findings_are_computed_from_the_configuration(tmp_path):
    """Change what the crosswind run was flown with (in its config.json) and the sentence
    follows: nothing in it is typed in."""
    runs = run_scenarios(tmp_path, names=("crosswind",))
    before = finding(15, runs)
    assert "between 20 and 60 m/s" in before
    edited = copy.deepcopy(runs["crosswind"])
    edited.config["scenario"]["lateral"].update(V1_mps=25.0, V2_mps=70.0)
    edited.config["scenario"]["initial"]["Y_m"] = 3.0
    after = finding(15, {"crosswind": edited})
    assert "between 25 and 70 m/s" in after and "The 3 m offset" in after
    roll = runs["crosswind"].timeseries
    on_ground = roll[roll["phase"] > 1.5]["roll_deg"].abs().max()
    assert f"{on_ground:.1g} deg" in finding(16, runs)
