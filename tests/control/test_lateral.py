"""Lateral-heading guidance and control (24), (32)-(39): allocation, roll balance, symmetry,
the coupled MPC, the paper's lateral cases (Fig. 13-16) and the crosswind law of
docs/model.md §9 (crab feedforward, the sideslip band on q_bar, ailerons on the runway)."""

import math

import numpy as np
import pytest

from helpers import evaluate, scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.gnc.allocation import allocate, nose_wheel_share
from rlv_takeoff.core.gnc.guidance import sideslip_band
from rlv_takeoff.core.gnc.mpc import lateral_mpc
from rlv_takeoff.core.plant.aero import forces_moments
from rlv_takeoff.core.plant.gear import yaw_moment_at_loads
from rlv_takeoff.design.gains import mpc_prediction_matrix

LATERAL = ["lateral-offset-1m", "lateral-offset-2m", "crosswind"]


@pytest.fixture(scope="module")
def runs():
    return {name: simulate(name) for name in LATERAL}


def _p():
    _, _, packed = evaluate(scenario())
    return packed.p


def test_nose_wheel_share_is_continuous_and_saturates():
    p = _p()
    V = np.linspace(0.0, 100.0, 100001)
    k = np.array([nose_wheel_share(v, p) for v in V])
    assert np.all(k[V <= 20.0] == 1.0) and np.all(k[V >= 60.0] == 0.0)
    assert np.abs(np.diff(k)).max() < 1e-4  # no jump anywhere
    assert nose_wheel_share(40.0, p) == pytest.approx(0.5)


def _ground_state(V):
    sc = scenario(initial={"V_mps": V})
    _, aux, packed = evaluate(sc)
    return packed, aux


@pytest.mark.parametrize(
    ("V", "nose", "rudder"), [(10.0, True, False), (40.0, True, True), (80.0, False, True)]
)
def test_yaw_moment_goes_to_nose_wheel_and_rudder_by_speed(V, nose, rudder):
    packed, aux = _ground_state(V)
    d_nw, d_r, d_a, k_l, M_yc, _ = allocate(0.01, 0.0, packed.x0, aux, packed.p, False, 0.0)
    assert (d_nw != 0.0) == nose and (d_r != 0.0) == rudder
    assert abs(d_a) < 1e-9  # the main legs carry equal loads: nothing for the ailerons
    assert k_l == nose_wheel_share(V, packed.p)
    assert M_yc == pytest.approx(packed.p[lay.Par.J_y] * 0.01, rel=1e-6)  # nothing else acts
    assert d_nw < 0.0 if nose else True  # nose-left demand: steer the nose wheel left
    assert d_r < 0.0 if rudder else True


def test_no_nose_wheel_authority_without_nose_load(runs):
    r = runs["crosswind"]
    two = r.column("phase") == 2
    assert two.sum() > 100
    assert np.all(r.column("delta_nw_cmd_deg")[two] == 0.0)
    assert np.all(r.column("k_l")[two] == 0.0)


def test_allocation_in_a_run(runs):
    r = runs["lateral-offset-2m"]
    V, ground = r.column("V_mps"), r.column("phase") == 3
    slow, fast = ground & (V < 19.5), ground & (V > 60.5)  # commands lag a control period
    assert np.abs(r.column("delta_nw_cmd_deg")[slow]).max() > 0.1
    assert np.all(r.column("delta_r_cmd_deg")[slow] == 0.0)
    assert np.all(r.column("delta_nw_cmd_deg")[fast] == 0.0)


def test_roll_is_balanced_by_the_main_gear_on_the_runway(runs):
    """In a steady crosswind from brake release, at every logged step on the runway the wings
    stay level and the roll moments balance:
    M_x,aero + (P_ml - P_mr) b_w/2 - h F_side + (J_y - J_z) w_y w_z = J_x w_x'."""
    base, _ = load_scenario("crosswind")
    r = simulate(scenario(base, wind={"crosswind_onset_H_m": 0.0}))  # wind on the runway too
    assert r.metrics["success"]
    t, ground = r.column("t_s"), r.column("phase") > 1.5
    # wings level means both main wheels on the runway: a roll of phi lifts one by
    # b_w/2 sin(phi); allow a micrometre, far below any tyre deflection
    gear = r.vehicle.gear
    level_deg = np.degrees(1e-6 / (0.5 * gear.b_w_m))
    np.testing.assert_allclose(r.column("roll_deg")[ground], 0.0, atol=level_deg)
    J = r.vehicle.mass.J_kgm2
    w = {a: np.radians(r.column(f"omega_{a}_deg_s")) for a in "xyz"}
    gear = (r.column("P_ml_N") - r.column("P_mr_N")) * 0.5 * gear.b_w_m - gear.h_2_m * r.column(
        "F_side_N"
    )
    total = r.column("M_x_aero_Nm") + gear + (J[1] - J[2]) * w["y"] * w["z"]
    inner = (
        ground[1:-1] & ground[:-2] & ground[2:] & (np.diff(t)[1:] > 1e-6) & (np.diff(t)[:-1] > 1e-6)
    )
    wx_dot = (w["x"][2:] - w["x"][:-2]) / (t[2:] - t[:-2])
    scale = np.abs(gear).max()
    assert scale > 1e4
    np.testing.assert_allclose(
        total[1:-1][inner], J[0] * wx_dot[inner], rtol=0, atol=5e-3 * scale
    )  # finite differences across command steps


@pytest.mark.parametrize("seed", range(4))
def test_lateral_mpc_equals_numerical_minimisation_of_36(seed):
    """Joint minimisation of J1 + J2 (36) over the yaw and roll moves with the coupled
    prediction (33)-(34) (Q on the tracking error, as (37)) against our first moves."""
    rng = np.random.default_rng(seed)
    p = _p()
    n, h, Q, Kb = int(p[lay.Par.mpc_n]), p[lay.Par.control_period], 100.0, p[lay.Par.K_beta]
    alpha, beta, bdot, gV, gVdot, bc = (
        rng.uniform(0.0, 0.3),
        *rng.normal(size=4) * 0.02,
        rng.normal() * 0.03,
    )
    b = mpc_prediction_matrix(n, h)
    k = h * np.arange(1, n + 1)
    ca, sa = math.cos(alpha), math.sin(alpha)
    # unknowns [u_yaw (n), u_roll (n)]: beta = beta + k bdot + b (ca u_y + sa u_x),
    # gamma_V = gamma_V + K_beta beta + k gVdot + b (ca u_x - sa u_y)
    A = np.block(
        [
            [np.sqrt(Q) * ca * b, np.sqrt(Q) * sa * b],
            [-np.sqrt(Q) * sa * b, np.sqrt(Q) * ca * b],
            [np.eye(2 * n)],
        ]
    )
    rhs = np.concatenate(
        [
            np.sqrt(Q) * (bc - beta - k * bdot),
            np.sqrt(Q) * (0.0 - gV - Kb * beta - k * gVdot),
            np.zeros(2 * n),
        ]
    )
    u = np.linalg.lstsq(A, rhs, rcond=None)[0]
    ours = lateral_mpc(bc, beta, bdot, gV, gVdot, alpha, True, p)
    np.testing.assert_allclose(ours, (u[0], u[n]), rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize("seed", range(10))
def test_sideslip_rate_follows_the_lateral_kinematics(seed):
    """The basis of the prediction (33): beta' = omega_x sin a + omega_y cos a
    + F.z_a/(m V), checked against the full model at random airborne states."""
    rng = np.random.default_rng(seed)
    sc = scenario(
        initial={
            "H_m": 200.0,
            "V_mps": rng.uniform(80, 160),
            "pitch_deg": rng.uniform(0, 15),
            "yaw_deg": rng.uniform(-3, 3),
            "roll_deg": rng.uniform(-20, 20),
            "omega_deg_s": list(rng.uniform(-5, 5, 3)),
        }
    )
    xdot, aux, packed = evaluate(sc)
    x = packed.x0
    a, bt, V = aux[lay.Aux.alpha], aux[lay.Aux.beta], aux[lay.Aux.V_air]
    za = np.array([-math.cos(a) * math.sin(bt), math.sin(a) * math.sin(bt), math.cos(bt)])
    from rlv_takeoff.core.plant.frames import dcm_bg, to_body

    C = dcm_bg(*x[lay.State.q0 : lay.State.q3 + 1])
    F = x[lay.State.m] * np.array(to_body(C, *xdot[lay.State.v_xg : lay.State.v_zg + 1]))
    kin = x[lay.State.omega_x] * math.sin(a) + x[lay.State.omega_y] * math.cos(a)
    assert aux[lay.Aux.beta_dot] == pytest.approx(
        kin + F @ za / (x[lay.State.m] * V), rel=1e-9, abs=1e-12
    )


@pytest.mark.parametrize("name", LATERAL)
def test_lateral_cases_succeed_and_the_offset_decays(runs, name):
    r = runs[name]
    m = r.metrics
    assert m["success"], m["failure_reason"]
    Y0 = r.scenario.initial.Y_m
    Y, X = r.column("Y_m"), r.column("X_m")
    assert m["max_abs_Y_ground_m"] <= Y0 + 1e-9  # no overshoot past the start
    ground = r.column("phase") > 1.5
    assert np.abs(Y[(X > 1500.0) & ground]).max() < 0.15 * Y0  # settled before rotation
    assert abs(m["Y_final_m"]) < 0.05 * Y0


def test_crosswind_gust_is_rejected(runs):
    r = runs["crosswind"]
    t, onset = r.column("t_s"), next(e["t_s"] for e in r.events if e["event"] == "crosswind_onset")
    after = t > onset
    beta = np.abs(r.column("beta_deg"))
    assert beta[after].max() > 1.0  # the gust did disturb it
    assert beta[t > onset + 5.0].max() < 0.5  # and it is rejected
    assert np.abs(r.column("Y_m")[after]).max() < 1.0  # Y stays bounded
    assert r.metrics["max_abs_roll_deg"] < 2.0
    # the vehicle crabs into the wind: nose to the left of the track for wind to the right
    assert r.column("yaw_deg")[-1] == pytest.approx(
        math.degrees(math.atan2(5.0, r.column("V_mps")[-1])), abs=0.3
    )


def test_lateral_outputs(runs):
    r = runs["crosswind"]
    for column in ("beta_cmd_deg", "M_yc_Nm", "M_xc_Nm", "k_l", "wind_z_mps"):
        assert column in r.columns
    for key in (
        "max_abs_Y_ground_m",
        "Y_liftoff_m",
        "psi_liftoff_deg",
        "max_abs_beta_deg",
        "max_abs_roll_deg",
        "Y_final_m",
    ):
        assert r.metrics[key] is not None


def test_leaving_the_runway_fails_the_run():
    sc = scenario(
        initial={"Y_m": 15.0},
        wind={"crosswind_mps": -15.0, "crosswind_onset_H_m": 0.0},
        control={"throttle": {"y": [0.3]}},
        run={"t_end_s": 200.0},
    )
    r = simulate(sc)
    assert r.status == "runway_excursion"
    assert not r.metrics["success"] and r.metrics["failure_reason"] == "runway excursion"
    assert abs(r.column("Y_m")[-1]) == pytest.approx(18.3, abs=1e-6)


# a steady crosswind from brake release, either sign: the paper's law (24) with its fixed
# 3 deg limit leaves the runway from 9.3 m/s (docs/model.md §9)
STEADY_MPS = 15.0


@pytest.fixture(scope="module")
def steady():
    base, _ = load_scenario("nominal")
    return {
        sign: simulate(
            scenario(base, wind={"crosswind_mps": sign * STEADY_MPS, "crosswind_onset_H_m": 0.0})
        )
        for sign in (1.0, -1.0)
    }


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_steady_crosswind_from_brake_release_stays_near_the_centreline(steady, sign):
    """The crab feedforward holds the side force as the tyres unload: the ground track stays
    within the 2 m the paper's largest lateral case starts from, a ninth of the 18.3 m the
    runway leaves (45 m less the 8.4 m track), and the wings within the 2 deg of the
    re-contact rule."""
    r = steady[sign]
    m = r.metrics
    assert m["success"], m["failure_reason"]
    assert m["max_abs_Y_ground_m"] < 2.0
    assert m["max_abs_roll_deg"] < 2.0
    # neither main leg is asked for a tension beyond 0.1 % of the weight (docs/model.md §4)
    assert m["min_main_leg_load_N"] > -1e-3 * r.vehicle.mass.m_kg * 9.8


def test_ailerons_put_the_upwind_wing_down_and_the_runs_mirror(steady):
    """Wind blowing to the right comes from the left: on the runway, wherever the ailerons
    have a share (V > V1), their roll moment pushes the left wing down (negative roll), and
    the mirrored wind gives the mirrored run."""
    V1 = steady[1.0].scenario.lateral.V1_mps
    Cmx_da = steady[1.0].vehicle.aero.Cmx_delta_a
    for sign, r in steady.items():
        acting = (r.column("phase") > 1.5) & (r.column("V_mps") > V1 + 0.5)
        assert acting.sum() > 1000
        moment = Cmx_da * r.column("delta_a_deg")[acting]
        assert np.all(np.sign(moment) == -sign)
        assert np.abs(r.column("delta_a_deg")[acting]).max() > 5.0
    right, left = steady[1.0], steady[-1.0]
    assert right.data.shape == left.data.shape
    for name in ("Y_m", "roll_deg", "yaw_deg", "delta_a_deg", "delta_r_deg", "beta_cmd_deg"):
        scale = max(1.0, np.abs(right.column(name)).max())
        np.testing.assert_allclose(
            left.column(name), -right.column(name), rtol=0, atol=1e-6 * scale, err_msg=name
        )
    np.testing.assert_allclose(
        left.column("P_ml_N"), right.column("P_mr_N"), rtol=0, atol=1e-6 * 2e6
    )


def test_surfaces_keep_to_their_limits_and_the_command_to_its_band(steady):
    """The command stays in the logged band, the rudder within the share of its authority the
    band may ask for (rudder_margin), aileron and nose wheel within their limits."""
    for r in steady.values():
        beta = r.column("beta_cmd_deg")
        assert np.all(beta >= r.column("beta_cmd_min_deg") - 1e-12)
        assert np.all(beta <= r.column("beta_cmd_max_deg") + 1e-12)
        assert np.abs(beta).max() > r.scenario.lateral.beta_max_deg + 1.0  # the band is used
        act = r.vehicle.actuators
        margin = r.scenario.lateral.rudder_margin
        assert np.abs(r.column("delta_r_deg")).max() < margin * act.rudder.max_deg
        assert np.abs(r.column("delta_a_deg")).max() <= act.aileron.max_deg + 1e-9
        assert np.abs(r.column("delta_nw_deg")).max() <= act.nose_wheel.max_deg + 1e-9


def _yaw_moment_to_hold(p, q_bar, beta_w, P_main, crab):
    """Aerodynamic (no surfaces) plus main-tyre yaw moment at a crab against the ground track
    on two wheels, from the full models, and the rudder's moment at full deflection."""
    rho = 1.225
    V = math.sqrt(2.0 * q_bar / rho)
    beta = crab + beta_w
    aero = forces_moments(p, rho, V, 0.05, beta, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0)[4]
    full = forces_moments(
        p, rho, V, 0.05, beta, 0.0, 0.0, 0.0, 0.0, p[lay.Par.dr_max], 0.0, 1.0, 1.0, 0.0
    )[4]
    ub, wb = V * math.cos(crab), V * math.sin(crab)
    tyres = yaw_moment_at_loads(p, 0.0, 0.5 * P_main, 0.5 * P_main, ub, 0.0, wb, 0.0, 0.0, 0.0)[0]
    return aero + tyres, abs(full - aero)


@pytest.mark.parametrize("beta_w_deg", [-8.0, 0.0, 8.0])
@pytest.mark.parametrize("P_main", [3e5, 1.5e6])
def test_sideslip_band_widens_with_q_bar_within_what_the_rudder_holds(beta_w_deg, P_main):
    """At given loads and wind, the band widens with q_bar, and wherever it reaches beyond the
    paper's +-beta_max its edges ask the rudder for at most rudder_margin of its moment."""
    p = _p()
    beta_w = math.radians(beta_w_deg)
    margin, floor = p[lay.Par.rudder_margin], p[lay.Par.beta_max]
    q = np.linspace(500.0, 12000.0, 24)
    bands = np.array([sideslip_band(qb, beta_w, 0.0, P_main, False, p)[1:] for qb in q])
    width = bands[:, 1] - bands[:, 0]
    assert np.all(np.diff(width) >= -1e-12)
    assert width[-1] > width[0] + math.radians(1.0)
    for qb, (lo, hi) in zip(q, bands, strict=True):
        for edge in (lo, hi):
            if abs(edge) > floor + 1e-9 and abs(edge) < p[lay.Par.side_max] / p[lay.Par.C_s]:
                needed, rudder = _yaw_moment_to_hold(p, qb, beta_w, P_main, edge)
                assert abs(needed) <= 1.01 * margin * rudder < rudder


def test_sideslip_band_in_the_air_is_what_the_rudder_holds_against_the_weathervane():
    p = _p()
    ratio = abs(p[lay.Par.Cmy_delta_r] / p[lay.Par.Cmy_beta])
    for qb in (2e3, 8e3, 2e4):
        beta_eq, lo, hi = sideslip_band(qb, 0.0, 0.0, 0.0, True, p)
        assert beta_eq == 0.0
        assert hi == pytest.approx(p[lay.Par.rudder_margin] * ratio * p[lay.Par.dr_max])
        assert lo == -hi


@pytest.mark.parametrize("P", [3e5, 1.5e6])
def test_crab_feedforward_balances_the_side_force_with_the_tyres(P):
    """At beta_eq the tyres' side force (the model's, all wheels at that slip) cancels the
    aerodynamic side force at the air sideslip beta_eq + beta_w; with no load it is the whole
    wind angle, so the air sideslip is zero at lift-off."""
    p = _p()
    qS = 6000.0 * p[lay.Par.S]
    beta_w = math.radians(-8.0)
    beta_eq = sideslip_band(6000.0, beta_w, 0.2 * P, 0.8 * P, False, p)[0]
    assert beta_eq > 0.0  # wind from the left (negative beta_w): nose left, into the wind
    tyres = -p[lay.Par.C_s] * beta_eq * P
    aero = qS * p[lay.Par.CZ_beta] * (beta_eq + beta_w)
    assert tyres + aero == pytest.approx(0.0, abs=1e-6 * abs(aero))
    assert sideslip_band(6000.0, beta_w, 0.0, 0.0, False, p)[0] == pytest.approx(-beta_w)
