"""Engine failure, asymmetric thrust, actuator and brake faults, braking and the rejected
takeoff (docs/field-length.md): signs, the braking distance against the closed form, the stop
that holds, the go/stop decision at V1."""

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from helpers import evaluate, scenario
from rlv_takeoff import simulate
from rlv_takeoff.cli.main import app
from rlv_takeoff.config import ConfigError, Scenario, load_scenario, load_vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.gear import brake_coefficient
from rlv_takeoff.design.pack import engine_positions, pack

NOMINAL, _ = load_scenario("nominal")
KT = 1852.0 / 3600.0  # m/s per knot, exactly


def _rolling(sc, V=60.0, **d_over):
    """(xdot, aux, packed) of ``sc`` rolling at V on three wheels, with discrete states set."""
    sc = scenario(sc, initial={"V_mps": V})
    packed = pack(sc, load_vehicle(sc.vehicle))
    d = packed.d0.copy()
    for name, value in d_over.items():
        d[lay.Disc[name]] = value
    return evaluate(sc, d=d)


def test_an_outboard_engine_out_takes_its_share_of_thrust_and_yaws_towards_it():
    sc = scenario(faults={"engine_out_V_mps": 50.0, "engine": 0}, initial={"throttle": 0.8})
    packed = pack(sc, load_vehicle(sc.vehicle))
    x = packed.x0.copy()
    _, aux0, _ = evaluate(sc, x=x)
    x[lay.State.t_fail] = 1e3  # long after the failure: its thrust has decayed away
    d = packed.d0.copy()
    d[lay.Disc.engine_failed] = 1
    d[lay.Disc.phase] = lay.Phase.AIRBORNE  # no gear to hold the yaw
    x[lay.State.H] = 100.0
    xdot, aux, p = evaluate(sc, x=x, d=d)
    z = engine_positions(load_vehicle(sc.vehicle))
    assert z[0] == pytest.approx(-3.6) and z.sum() == pytest.approx(0.0)
    assert aux[lay.Aux.T] == pytest.approx(0.75 * aux0[lay.Aux.T], rel=1e-12)
    # the left engine out: the right ones push the nose left, omega_y > 0 (yaw axis up)
    M_y = 0.25 * aux0[lay.Aux.T] * 3.6
    assert xdot[lay.State.omega_y] == pytest.approx(M_y / p.p[lay.Par.J_y], rel=1e-9)
    assert xdot[lay.State.m] == pytest.approx(-aux[lay.Aux.T] / (3000.0 * 9.8), rel=1e-12)


def test_the_failed_engine_decays_with_its_time_constant():
    sc = scenario(faults={"engine_out_V_mps": 50.0, "engine_decay_tau_s": 2.0})
    packed = pack(sc, load_vehicle(sc.vehicle))
    x = packed.x0.copy()
    x[lay.State.throttle] = 1.0
    T_all = evaluate(sc, x=x)[1][lay.Aux.T]
    x[lay.State.t_fail] = 2.0
    T = evaluate(sc, x=x)[1][lay.Aux.T]
    assert T == pytest.approx(T_all * (1.0 - 0.25 * (1.0 - math.exp(-1.0))), rel=1e-12)


def test_braking_distance_equals_the_closed_form_of_the_point_mass_within_half_a_percent():
    """No lift and no aerodynamic moment, constant drag coefficient, no thrust: the main
    wheels brake with mu_b and the nose wheel rolls with mu_r at loads that the three-wheel
    balance of docs/model.md §4 fixes, so m dV/dt = -(A + B V^2) with constant A, B and the
    distance from V0 is ln(1 + B V0^2 / A) / (2 B)."""
    V0 = 70.0
    aero = {
        "CL_0": 0.0,
        "CL_alpha": 0.0,
        "CL_delta_e": 0.0,
        "Cm_0": 0.0,
        "Cm_alpha": 0.0,
        "Cm_delta_e": 0.0,
    }
    sc = scenario(
        initial={"V_mps": V0, "throttle": 0.0},
        vehicle={"aero": aero},
        forces={"thrust": False},
        ground_effect={"delta": 0.0},
        faults={"engine_out_V_mps": 1.0},  # already passed: fails at brake release
        decision={"V1_mps": 90.0, "recognition_s": 0.0},
        run={"dt_s": 0.005},
        control={"period_s": 0.005},
    )
    r = simulate(sc)
    assert r.metrics["outcome"] == "stopped"
    v = load_vehicle(sc.vehicle)
    m, W = v.mass.m_kg, v.mass.m_kg * 9.8
    mu_r, mu_b, gear = sc.runway.mu, v.gear.brake_mu, v.gear
    # pitch moments per unit load about the CG: nose a_n - h_1 mu_r, mains -a_m - h_2 mu_b
    arm_n, arm_m = gear.a_n_m - gear.h_1_m * mu_r, gear.a_m_m + gear.h_2_m * mu_b
    P_n = W * arm_m / (arm_n + arm_m)
    P_m = W - P_n
    A = (mu_r * P_n + mu_b * P_m) / m
    B = 1.225 * v.geometry.S_m2 * v.aero.CD_0_gear_down / (2.0 * m)
    expected = math.log(1.0 + B * V0**2 / A) / (2.0 * B)
    # the issue asks for 0.5 %; it holds to about 1e-6 (the friction fades below 0.05 m/s)
    assert r.metrics["X_stop_m"] == pytest.approx(expected, rel=1e-4)


def test_a_stopped_vehicle_stays_stopped_in_a_headwind():
    sc = scenario(
        NOMINAL,
        faults={"engine_out_V_mps": 50.0},
        wind={"speed_mps": 10.0},
        run={"end_at_rest": False, "t_end_s": 70.0},
    )
    r = simulate(sc)
    stop = next(e for e in r.events if e["event"] == "stopped")
    col = {n: r.data[:, i] for i, n in enumerate(r.columns)}
    after = col["t_s"] >= stop["t_s"] + 1.0
    assert col["t_s"][-1] > stop["t_s"] + 20.0
    assert np.ptp(col["X_m"][after]) < 0.01 and np.abs(col["V_mps"][after]).max() < 0.01
    assert r.metrics["outcome"] == "failure" and r.status == "time_limit"  # it went on


def test_a_failure_recognised_before_v1_stops_and_one_after_goes_on():
    before, after = simulate("engine-out-before-v1"), simulate("engine-out-after-v1")
    b, a = before.metrics, after.metrics
    assert b["outcome"] == "stopped" and b["decision"] == "stop" and b["success"]
    assert b["X_stop_m"] < 5000.0 and b["max_abs_Y_ground_m"] < 5.0
    assert a["outcome"] == "success" and a["decision"] == "go"
    # the decision is taken one recognition time after the failure
    ev = {e["event"]: e for e in before.events}
    assert ev["recognition"]["t_s"] - ev["engine_failure"]["t_s"] == pytest.approx(1.0, abs=1e-8)
    assert ev["engine_failure"]["V_air_mps"] == pytest.approx(60.0, abs=1e-6)
    # the engines go to idle and the brakes on at the decision: the speed only falls after it
    col = {n: before.data[:, i] for i, n in enumerate(before.columns)}
    later = col["t_s"] > ev["recognition"]["t_s"] + 1.0
    assert np.all(np.diff(col["V_mps"][later]) <= 1e-9)


def test_v1_decides_at_the_same_failure_speed():
    go = simulate(scenario(NOMINAL, faults={"engine_out_V_mps": 60.0}, decision={"V1_mps": 61.0}))
    stop = simulate(scenario(NOMINAL, faults={"engine_out_V_mps": 60.0}, decision={"V1_mps": 64.0}))
    assert go.metrics["decision"] == "go" and go.metrics["outcome"] == "success"
    assert stop.metrics["decision"] == "stop" and stop.metrics["outcome"] == "stopped"


def test_wet_braking_follows_far_25_109_c():
    sc = scenario(runway={"condition": "wet"})
    p = pack(sc, load_vehicle(sc.vehicle)).p
    for V_kt in (100.0, 150.0):
        r = V_kt / 100.0
        mu_200psi = -0.0331 * r**3 + 0.252 * r**2 - 0.658 * r + 0.692
        assert brake_coefficient(p, V_kt * KT) == pytest.approx(0.8 * mu_200psi, rel=1e-12)
    assert brake_coefficient(p, 0.0) == 0.4  # 0.8 x 0.692 would exceed the dry coefficient
    sc150 = scenario(sc, vehicle={"gear": {"tyre_pressure_psi": 150.0}})
    p150 = pack(sc150, load_vehicle(sc150.vehicle)).p
    mu_100psi, mu_200psi = -0.0437 + 0.320 - 0.805 + 0.804, -0.0331 + 0.252 - 0.658 + 0.692
    assert brake_coefficient(p150, 100.0 * KT) == pytest.approx(
        0.8 * 0.5 * (mu_100psi + mu_200psi), rel=1e-12
    )
    dry = pack(Scenario(), load_vehicle(NOMINAL.vehicle)).p
    assert brake_coefficient(dry, 80.0) == 0.4


def test_a_wet_runway_stops_longer_than_a_dry_one():
    dry = simulate(scenario(load_scenario("wet-runway-rto")[0], runway={"condition": "dry"}))
    wet = simulate("wet-runway-rto")
    assert wet.metrics["outcome"] == dry.metrics["outcome"] == "stopped"
    assert wet.metrics["X_stop_m"] > dry.metrics["X_stop_m"] + 300.0


def test_a_failed_left_brake_yaws_the_braking_vehicle_right():
    both = _rolling(scenario(faults={"engine_out_V_mps": 50.0}), decision=lay.Decision.STOP)
    left_out = _rolling(
        scenario(faults={"engine_out_V_mps": 50.0, "brake": "left"}),
        decision=lay.Decision.STOP,
    )
    assert abs(both[0][lay.State.omega_y]) < 1e-9
    assert left_out[0][lay.State.omega_y] < -1e-3  # yaw axis up: negative is nose right
    assert left_out[1][lay.Aux.Q_friction] < both[1][lay.Aux.Q_friction]


@pytest.mark.parametrize("name", ["elevator", "rudder", "nose_wheel"])
def test_a_stuck_actuator_does_not_move_and_a_runaway_drives_to_its_position(name):
    state = {"elevator": "delta_e", "rudder": "delta_r", "nose_wheel": "delta_nw"}[name]
    command = lay.Cmd[f"{state}_cmd"]
    u = np.zeros(lay.N_U)
    u[command] = 0.2
    k = [a[0] for a in lay.ACTUATORS].index(lay.State[state])
    for mode, extra in (("stuck", {}), ("runaway", {"runaway_to_deg": -10.0})):
        sc = scenario(faults={name: {"mode": mode, "t_s": 0.0, **extra}})
        packed = pack(sc, load_vehicle(sc.vehicle))
        d = packed.d0.copy()
        d[lay.Disc.faults_on] = 1 << k
        xdot = evaluate(sc, u=u, d=d)[0]
        if mode == "stuck":
            assert xdot[lay.State[state]] == 0.0
        else:  # towards -10 deg against a +0.2 rad command, at the rate limit
            assert xdot[lay.State[state]] == pytest.approx(-packed.p[lay.ACTUATORS[k][3]])
        d[lay.Disc.faults_on] = 0
        assert evaluate(sc, u=u, d=d)[0][lay.State[state]] > 0.0  # not yet failed


def test_reduced_effectiveness_scales_the_rudder_moment_and_a_free_nose_wheel_castors():
    air = {"V_mps": 80.0, "H_m": 50.0}
    sc = scenario(initial=air, forces={"gear": False})
    packed = pack(sc, load_vehicle(sc.vehicle))
    x = packed.x0.copy()
    x[lay.State.delta_r] = 0.1
    k = [a[0] for a in lay.ACTUATORS].index(lay.State.delta_r)
    d = packed.d0.copy()
    M0 = evaluate(sc, x=x, d=d)[1][lay.Aux.M_y_aero]
    reduced = scenario(sc, faults={"rudder": {"mode": "reduced", "t_s": 0.0, "effectiveness": 0.3}})
    d[lay.Disc.faults_on] = 1 << k
    x0 = x.copy()
    x0[lay.State.delta_r] = 0.0
    M_base = evaluate(sc, x=x0)[1][lay.Aux.M_y_aero]
    M_red = evaluate(reduced, x=x, d=d)[1][lay.Aux.M_y_aero]
    assert M_red - M_base == pytest.approx(0.3 * (M0 - M_base), rel=1e-9)
    # a steered nose wheel rolling on the runway: castoring, its tyre carries no side force
    rolling = scenario(initial={"V_mps": 30.0})
    packed = pack(rolling, load_vehicle(rolling.vehicle))
    x = packed.x0.copy()
    x[lay.State.delta_nw] = 0.1
    steered = evaluate(rolling, x=x)[1][lay.Aux.F_side]
    free = scenario(rolling, faults={"nose_wheel": {"mode": "free", "t_s": 0.0}})
    d = packed.d0.copy()
    d[lay.Disc.faults_on] = 1 << [a[0] for a in lay.ACTUATORS].index(lay.State.delta_nw)
    assert abs(steered) > 1e3 and abs(evaluate(free, x=x, d=d)[1][lay.Aux.F_side]) < 1e-6


def test_timed_faults_start_at_their_time():
    sc = scenario(
        NOMINAL,
        faults={"engine_out_t_s": 10.0, "rudder": {"mode": "stuck", "with_engine_failure": True}},
    )
    r = simulate(sc)
    ev = next(e for e in r.events if e["event"] == "engine_failure")
    assert ev["t_s"] == pytest.approx(10.0, abs=0.011)
    col = {n: r.data[:, i] for i, n in enumerate(r.columns)}
    after = col["t_s"] > ev["t_s"]
    assert np.all(col["faults_on"][after] == 2) and np.all(col["faults_on"][~after] == 0)
    assert np.ptp(col["delta_r_deg"][after]) == 0.0


@pytest.mark.parametrize(
    ("sections", "message"),
    [
        ({"decision": {"V1_mps": 95.0}}, r"FAR 25\.107\(a\)\(2\)"),
        ({"faults": {"engine_out_V_mps": 50.0, "engine": 4}}, "the vehicle has 4 engines"),
        ({"faults": {"rudder": {"mode": "runaway", "t_s": 1.0}}}, "runaway_to_deg"),
        ({"faults": {"rudder": {"mode": "free", "t_s": 1.0}}}, "nose wheel only"),
        ({"faults": {"rudder": {"mode": "stuck"}}}, "exactly one of t_s"),
        ({"faults": {"rudder": {"mode": "stuck", "with_engine_failure": True}}}, "needs an engine"),
        ({"faults": {"engine_out_V_mps": 50.0, "engine_out_t_s": 3.0}}, "not both"),
    ],
)
def test_bad_fault_and_decision_settings_are_one_line_errors(sections, message):
    with pytest.raises(ConfigError, match=message) as info:
        simulate(scenario(NOMINAL, **sections))
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("setting", ["decision.V1_mps=200", "faults.engine=7"])
def test_the_command_line_says_so_in_one_line_and_writes_nothing(setting, tmp_path):
    out = tmp_path / "run"
    args = ["run", "nominal", "--out", str(out), "--set", setting]
    res = CliRunner().invoke(app, [*args, "--set", "faults.engine_out_V_mps=60"])
    assert res.exit_code == 2 and "Traceback" not in res.output
    assert res.output.count("\n") == 1 and not out.exists()
