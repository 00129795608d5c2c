"""The paper's longitudinal cases (Fig. 7-12, 17) in the closed loop."""

import numpy as np
import pytest

from helpers import LONGITUDINAL_CASES, scenario
from rlv_takeoff import load_scenario, simulate


@pytest.fixture(scope="module")
def runs():
    return {name: simulate(name) for name in LONGITUDINAL_CASES}


@pytest.mark.parametrize("name", LONGITUDINAL_CASES)
def test_every_longitudinal_case_reaches_the_safe_altitude(runs, name):
    m = runs[name].metrics
    assert m["success"], m["failure_reason"]
    assert m["tlc_stability_ok"]
    assert m["max_pitch_deg"] < runs[name].vehicle.gear.pitch_tail_strike_deg
    assert m["max_abs_H_error_m"] < 10.0 and m["max_abs_V_error_mps"] < 2.0


def test_nominal_follows_the_design(runs):
    """The design point (docs/model.md §6): rotation near 90 m/s, lift-off ~41 s / 116 m/s at
    ~2.7 km, 500 m at ~93 s at 13 deg pitch."""
    r = runs["nominal"]
    m = r.metrics
    assert 80.0 < m["V_rotation_mps"] < 95.0
    assert 38.0 < m["t_liftoff_s"] < 44.0 and 110.0 < m["V_liftoff_mps"] < 120.0
    assert 2400.0 < m["X_liftoff_m"] < 3000.0
    assert 88.0 < m["t_H_safe_s"] < 98.0
    airborne = r.column("phase") == 1
    np.testing.assert_allclose(r.column("pitch_deg")[airborne][-100:], 13.0, atol=0.1)
    assert m["V_rms_error_mps"] < 0.5 and m["H_rms_error_m"] < 2.0


@pytest.mark.parametrize("name", ["lift-10", "lift+10", "drag-10", "drag+10"])
def test_guidance_cases_also_fly_with_the_attitude_loop(name):
    base, _ = load_scenario(name)
    r = simulate(scenario(base, control={"attitude": "controlled"}))
    assert r.metrics["success"], r.metrics["failure_reason"]
    assert r.metrics["max_abs_H_error_m"] < 10.0


def test_ideal_attitude_flies_the_command_exactly(runs):
    r = runs["lift-10"]
    free = r.column("phase") < 2.5
    np.testing.assert_allclose(
        r.column("alpha_deg")[free], r.column("alpha_cmd_deg")[free], atol=1e-9
    )


def test_lift_errors_need_larger_alpha_corrections_than_drag_errors(runs):
    """Paper V.B.1: lift errors move the flight path and need a large alpha correction;
    drag errors are absorbed by the thrust, so they are tracked more tightly."""
    lift = min(runs[n].metrics["max_abs_alpha_correction_deg"] for n in ("lift-10", "lift+10"))
    drag = max(runs[n].metrics["max_abs_alpha_correction_deg"] for n in ("drag-10", "drag+10"))
    assert lift > 3.0 * drag
    lift_H = min(runs[n].metrics["H_rms_error_m"] for n in ("lift-10", "lift+10"))
    drag_H = max(runs[n].metrics["H_rms_error_m"] for n in ("drag-10", "drag+10"))
    assert lift_H > drag_H
    thrust = {n: runs[n].column("thrust_N").mean() for n in ("drag-10", "drag+10")}
    assert thrust["drag+10"] > thrust["drag-10"]


def test_pitch_moment_errors_keep_alpha_close(runs):
    for name in ("pitch-moment-20", "pitch-moment+20"):
        assert runs[name].metrics["alpha_rms_error_deg"] < 0.5


def test_impc_needs_less_elevator_than_mpc_in_ground_effect(runs):
    """Paper Fig. 17: with the estimate of the ground-effect factor, IMPC rotates with less
    elevator and tracks better than MPC."""
    mpc, impc = runs["ground-effect-mpc"].metrics, runs["ground-effect-impc"].metrics
    assert impc["max_abs_delta_e_deg"] < mpc["max_abs_delta_e_deg"]
    assert impc["H_rms_error_m"] < mpc["H_rms_error_m"]
    assert impc["alpha_rms_error_deg"] < mpc["alpha_rms_error_deg"]


def test_closed_loop_outputs(runs, tmp_path):
    from rlv_takeoff import write_results

    r = runs["nominal"]
    write_results(r, tmp_path / "nominal")
    header = (tmp_path / "nominal" / "timeseries.csv").read_text().split("\n", 1)[0]
    for column in (
        "H_ref_m",
        "V_ref_mps",
        "alpha_ref_deg",
        "alpha_cmd_deg",
        "thrust_cmd_N",
        "delta_e_cmd_deg",
        "K_F_hat",
        "k_ge_true",
    ):
        assert column in header.split(",")
    for key in (
        "H_rms_error_m",
        "V_rms_error_mps",
        "alpha_rms_error_deg",
        "max_abs_delta_e_deg",
        "max_abs_H_error_m",
    ):
        assert key in r.metrics
