"""Landing gear: the quasi-static support forces (2)-(3), friction (4)-(6), phase constraints."""

import numpy as np
import pytest

from helpers import evaluate, scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.core import layout as lay

REST = scenario(control={"throttle": {"x": [0.0], "y": [0.0]}})  # engine off


def test_at_rest_on_the_gear(vehicle):
    xdot, aux, packed = evaluate(REST)
    p = packed.p
    mg = vehicle.mass.m_kg * p[lay.Par.g]
    a_n, a_m = p[lay.Par.a_n], p[lay.Par.a_m]
    P_n, P_ml, P_mr = aux[lay.Aux.P_n], aux[lay.Aux.P_ml], aux[lay.Aux.P_mr]
    assert P_n + P_ml + P_mr == pytest.approx(mg, rel=1e-12)
    assert P_n == pytest.approx(mg * a_m / (a_n + a_m), rel=1e-12)
    assert P_ml == pytest.approx(P_mr, rel=1e-12)
    assert aux[lay.Aux.Q_friction] == 0.0 and aux[lay.Aux.F_side] == 0.0
    np.testing.assert_allclose(xdot, 0.0, atol=1e-12)


def test_at_rest_stays_at_rest():
    r = simulate(scenario(REST, run={"t_end_s": 5.0}))
    for name in ("X_m", "Y_m", "H_m", "V_mps", "pitch_deg", "yaw_deg", "roll_deg"):
        col = r.column(name)
        np.testing.assert_allclose(col, col[0], atol=1e-10, err_msg=name)


def test_three_wheel_roll_holds_the_constraints():
    """During the ground roll under thrust: H, pitch and roll stay put; loads balance weight
    and the vertical components of lift and thrust."""
    r = simulate(scenario(run={"t_end_s": 20.0}))
    ground = r.column("phase") == 3
    assert ground.sum() > 1000
    assert np.all(r.column("H_m")[ground] == 0.0)
    pitch0 = r.vehicle.gear.pitch_ground_deg
    np.testing.assert_allclose(r.column("pitch_deg")[ground], pitch0, atol=1e-10)
    np.testing.assert_allclose(r.column("roll_deg")[ground], 0.0, atol=1e-10)
    np.testing.assert_allclose(r.column("omega_z_deg_s")[ground], 0.0, atol=1e-12)
    m, g = r.column("mass_kg"), r.scenario.environment.g_mps2
    pitch = np.radians(3.0)
    # on level ground alpha = pitch: lift is vertical, drag horizontal, thrust along the body
    up = r.column("L_N") + r.column("thrust_N") * np.sin(pitch)
    loads = r.column("P_n_N") + r.column("P_ml_N") + r.column("P_mr_N")
    np.testing.assert_allclose((loads + up)[ground], (m * g)[ground], rtol=1e-9)
    # friction (4): Q = mu * sum(P) once the wheels roll faster than the smoothing speed
    rolling = ground & (r.column("V_mps") > 5.0)
    np.testing.assert_allclose(r.column("Q_friction_N")[rolling], 0.02 * loads[rolling], rtol=1e-4)


def test_rotation_pivots_on_the_main_gear():
    """Two-wheel phase: no nose load, pitch free, still no height change; the roll constraint
    shares the load equally in a symmetric run."""
    r = simulate("open-loop-takeoff")
    two = r.column("phase") == 2
    assert two.sum() > 100
    assert np.all(r.column("P_n_N")[two] == 0.0)
    assert np.all(r.column("H_m")[two] == 0.0)
    assert np.ptp(r.column("pitch_deg")[two]) > 5.0
    np.testing.assert_allclose(r.column("P_ml_N")[two], r.column("P_mr_N")[two], rtol=1e-9)


def test_phase_sequence_and_liftoff_point():
    r = simulate("open-loop-takeoff")
    names = [e["event"] for e in r.events]
    assert names[:3] == ["nose_wheel_liftoff", "liftoff", "gear_retracted"]
    assert names[-1] == "safe_altitude"
    phase = r.column("phase")
    assert np.all(np.diff(phase) <= 0)  # 3 -> 2 -> 1, never back
    lof = r.events[1]
    i = np.searchsorted(r.column("t_s"), lof["t_s"])
    assert r.column("P_ml_N")[i - 1] + r.column("P_mr_N")[i - 1] < 2e4  # load nearly gone


def test_events_are_located_inside_the_step():
    """The same takeoff at two step sizes (same control period): event times agree far more
    closely than the step, which they would not if taken at step ends."""
    times = []
    for dt in (0.01, 0.004):
        sc = scenario(
            base=simulate("open-loop-takeoff").scenario,
            run={"dt_s": dt},
            control={"period_s": 0.02},
        )
        times.append({e["event"]: e["t_s"] for e in simulate(sc).events})
    for name in ("nose_wheel_liftoff", "liftoff", "gear_retracted", "safe_altitude"):
        assert abs(times[0][name] - times[1][name]) < 1e-5, name


def test_gear_drag_changes_at_retraction(vehicle):
    r = simulate("open-loop-takeoff")
    aero = vehicle.aero
    t_up = next(e["t_s"] for e in r.events if e["event"] == "gear_retracted")
    t = r.column("t_s")
    i = np.searchsorted(t, t_up)
    assert r.column("gear_down")[i - 1] == 1.0 and r.column("gear_down")[i + 1] == 0.0
    qS = r.column("q_bar_Pa")[[i - 1, i + 1]] * vehicle.geometry.S_m2
    cd = r.column("D_N")[[i - 1, i + 1]] / qS
    cl = r.column("L_N")[[i - 1, i + 1]] / qS
    assert cd[0] - aero.CD_K * cl[0] ** 2 == pytest.approx(aero.CD_0_gear_down, abs=1e-9)
    assert cd[1] - aero.CD_K * cl[1] ** 2 == pytest.approx(aero.CD_0_gear_up, abs=1e-9)


def test_tail_clearance_is_the_geometry_of_the_tail_point(vehicle):
    """At rest the tail point sits cg_height - l_t sin(pitch0) - h_t cos(pitch0) above the
    runway; on the runway it touches at the strike pitch, which fixes its height h_t."""
    g = vehicle.gear
    _, aux, packed = evaluate(REST)
    p = packed.p
    pitch0, strike = np.radians(g.pitch_ground_deg), np.radians(g.pitch_tail_strike_deg)
    cg = g.a_m_m * np.sin(pitch0) + g.h_2_m * np.cos(pitch0)
    h_t = p[lay.Par.tail_height]
    assert cg - g.tail_arm_m * np.sin(strike) - h_t * np.cos(strike) == pytest.approx(
        0.0, abs=1e-12
    )
    expected = cg - g.tail_arm_m * np.sin(pitch0) - h_t * np.cos(pitch0)
    assert aux[lay.Aux.tail_clearance] == pytest.approx(expected, rel=1e-12)
    assert aux[lay.Aux.tail_clearance] > 1.0


def test_an_over_rotation_just_after_lift_off_is_a_tail_strike():
    """With a quarter of the pitching moment, and the controller as it was before the
    pitch-rate limit and the wider K_F range, the vehicle over-rotates just above the runway:
    the tail point, armed in every phase, strikes (this used to be called a success)."""
    base, _ = load_scenario("nominal")
    r = simulate(
        scenario(
            base,
            uncertainty={"pitch_moment": 0.26},
            mpc={"pitch_rate_max_deg_s": 30.0, "K_F_limits": (0.5, 2.0)},
        )
    )
    assert r.metrics["failure_reason"] == "tail strike" and r.metrics["lifted_off"]
    assert abs(r.metrics["min_tail_clearance_m"]) < 1e-6
    fine = simulate(base).metrics
    assert fine["success"] and 0.1 < fine["min_tail_clearance_m"] < 3.0
    assert simulate("nesc-case-2").metrics["min_tail_clearance_m"] is None


def _descending(sink_mps, **gear):
    """A glide 5 cm above the runway at 100 m/s, engine off, sinking at ``sink_mps`` (a start
    in the air: no takeoff verdict, the run's status says how it ended)."""
    return scenario(
        initial={
            "H_m": 0.05,
            "V_mps": 100.0,
            "theta_deg": -np.degrees(np.arcsin(sink_mps / 100)),
            "pitch_deg": 5.0,
        },
        control={"throttle": {"y": [0.0]}},
        vehicle={"gear": gear} if gear else {},
        run={"t_end_s": 3.0},
    )


def test_a_gentle_touchdown_puts_the_load_back_on_the_main_gear():
    r = simulate(_descending(0.5))
    touchdown = next(e for e in r.events if e["event"] == "ground_contact_after_liftoff")
    after = r.column("t_s") > touchdown["t_s"] + 0.05
    assert r.status == "time_limit"  # the roll goes on
    assert np.all(r.column("phase")[after] >= 2) and np.all(r.column("H_m")[after] == 0.0)
    assert np.all(r.column("P_ml_N")[after] + r.column("P_mr_N")[after] > 0.0)


def test_a_hard_touchdown_or_one_with_the_gear_up_is_a_failure(vehicle):
    hard = simulate(_descending(1.2 * vehicle.gear.sink_rate_limit_mps))
    assert hard.status == "ground_contact_after_liftoff"
    gear_up = simulate(_descending(0.5, H_retract_m=0.01))  # retracted from the start
    assert gear_up.status == "ground_contact_after_liftoff"


def test_a_touchdown_with_more_lift_than_weight_is_a_skip_not_a_negative_load():
    """Re-contact at high speed and pitch: the main gear would have to pull the vehicle down,
    so the lift-off fires at the same instant and no row on the gear carries a negative
    support load (the runway never holds the vehicle down)."""
    sc = scenario(_descending(0.5), initial={"V_mps": 125.0, "pitch_deg": 12.0, "H_m": 0.001})
    r = simulate(sc)
    names = [e["event"] for e in r.events]
    k = names.index("ground_contact_after_liftoff")
    assert names[k + 1] == "liftoff" and r.events[k + 1]["t_s"] == r.events[k]["t_s"]
    on_gear = r.column("phase") >= 2
    assert np.all(r.column("P_ml_N")[on_gear] + r.column("P_mr_N")[on_gear] >= 0.0)
    assert r.status == "time_limit"  # it skips, settles back gently and rolls on
