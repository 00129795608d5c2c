"""The baseline laws (docs/controllers.md): LQR gains are python-control's lqr on the nominal's
linearisation, the PID poles are where the rule places them, the pitch integrator does not
wind up, a step of the command moves the angle its way, and every law flies the nominal."""

import math

import control as ct
import numpy as np
import pytest

import rlv_takeoff as rt
from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.gnc.feedback import lateral_pid, pitch_pid
from rlv_takeoff.design import baseline_gains as bl
from rlv_takeoff.design import schedules as sch
from rlv_takeoff.design.nominal import cached_design
from rlv_takeoff.design.pack import pack

RAD = math.pi / 180.0


@pytest.fixture(scope="module")
def design():
    """(scenario, vehicle, nominal, its run) of the nominal, flown with the LQR laws."""
    sc, vehicle = load_scenario("nominal")
    sc = override(sc, control={"pitch": "lqr", "lateral": "lqr"})
    nominal = cached_design(sc, vehicle)
    return sc, vehicle, nominal, sch.nominal_run(sc, vehicle, nominal, rt.simulate)


@pytest.mark.parametrize("airborne", [False, True])
def test_the_pitch_lqr_table_is_lqr_of_the_linearisation(design, airborne):
    sc, vehicle, nominal, run = design
    schedules = sch.cached_schedules(sc, vehicle, nominal, rt.simulate)
    table = schedules.pitch_air if airborne else schedules.pitch_ground
    k = 3
    G = rt.linearize(
        run, sch.points(run, airborne)[k], overrides={"control.attitude": "controlled"}
    )
    s = G.state_labels
    idx = [s.index("alpha" if airborne else "pitch"), s.index("omega_z"), s.index("delta_e")]
    Q = np.diag([1 / (2 * RAD) ** 2, 1 / (5 * RAD) ** 2, 1 / (30 * RAD) ** 2])
    K, _, poles = ct.lqr(G.A[np.ix_(idx, idx)], G.B[idx, :], Q, 1 / (30 * RAD) ** 2)
    assert np.allclose(table[1:, k], K[0], rtol=1e-9)
    assert table[0, k] == pytest.approx(G.point.aux0[lay.Aux.V_air])
    assert np.all(poles.real < 0.0)
    # the schedule is smooth in the speed: neighbours within 10 %, the angle and rate gains
    # monotone in it (the dynamic pressure grows)
    assert np.all(np.diff(table[0]) > 0.0)
    assert np.all(np.abs(np.diff(table[1:], axis=1)) <= 0.1 * np.abs(table[1:, 1:]))
    assert np.all(np.diff(table[1]) > 0.0) and np.all(np.diff(table[3]) > 0.0)


def test_the_lateral_lqr_table_is_lqr_of_the_allocated_plane(design):
    sc, vehicle, nominal, run = design
    schedules = sch.cached_schedules(sc, vehicle, nominal, rt.simulate)
    t = sch.points(run, True, sc.lateral.V_on_mps)[2]
    G = rt.linearize(run, t, plane="lateral", overrides={"control.attitude": "controlled"})
    A, B, a_max = bl.lateral_model(G, vehicle)
    Q = np.diag(1.0 / np.square(bl.LATERAL_MAX))
    K = ct.lqr(A, B, Q, np.diag(1.0 / np.square(a_max)))[0]
    assert np.allclose(schedules.lateral_air[1:, 2], K.ravel(), rtol=1e-9)
    # the allocation meets the demands: the rate rows are the inputs, nothing else
    assert np.array_equal(B, [[0, 0], [0, 0], [0, 1], [1, 0]]) and not A[2:].any()
    assert np.all(np.diff(schedules.lateral_ground[0]) > 0.0)


def test_the_pid_rule_places_its_poles(design):
    _, _, _, run = design
    for airborne in (False, True):
        G = rt.linearize(
            run, sch.points(run, airborne)[0], overrides={"control.attitude": "controlled"}
        )
        A, B = bl.pitch_pid_model(G)
        poles = np.linalg.eigvals(A - B @ bl.pitch_pid(G)[None, :])
        assert np.allclose(np.sort_complex(poles), np.sort_complex(bl.pid_poles()), atol=1e-9)
    ground, air = bl.lateral_pid()
    kp, kd, ki = ground
    assert np.allclose(np.sort_complex(np.roots([1, kd, kp, ki])), np.sort_complex(bl.pid_poles()))
    assert np.allclose(np.roots([1, air[4], air[3]]), bl.pid_poles()[:2])


def _pid_law(design):
    """A tick of the pitch PID at 5 s past the nominal lift-off: (command, memory) of alpha."""
    sc, vehicle, nominal, _ = design
    sc = override(sc, control={"pitch": "pid"})
    packed = pack(sc, vehicle, nominal, sch.cached_schedules(sc, vehicle, nominal, rt.simulate))
    x, aux, c = packed.x0.copy(), np.zeros(lay.N_A), np.zeros(lay.N_C)
    tau = nominal.t_liftoff + 5.0
    aux[lay.Aux.V_air] = nominal.column("V")[int(tau / nominal.dt)]
    alpha_c = nominal.column("alpha")[int(tau / nominal.dt)]

    def tick(alpha: float) -> float:
        aux[lay.Aux.alpha] = alpha
        return pitch_pid(alpha_c, x, aux, True, packed.tab, packed.p, c, tau)

    return tick, c, alpha_c, packed.p[lay.Par.de_max]


def test_the_pid_integrator_does_not_wind_up(design):
    tick, c, alpha_c, limit = _pid_law(design)
    commands = [tick(alpha_c + 10 * RAD) for _ in range(3000)]  # 30 s nose high
    step = commands[1] - commands[0]
    # the integral drove the command to the limit and stopped there, within a step of it;
    # without the anti-windup it would hold 30 s of integration
    assert limit - step <= commands[-1] <= limit
    assert c[lay.Ctl.pitch_int] < 0.25 * 3000 * step
    # a small error the other way leaves the limit at once, by the proportional term
    assert tick(alpha_c - 0.5 * RAD) < limit - 0.05


def test_the_lateral_pid_integrator_holds_while_a_yaw_effector_is_at_its_limit(design):
    """The lateral PID integrates the sideslip error while the rudder and the nose wheel move
    freely, and freezes its integral while either sits at its limit (docs/controllers.md)."""
    sc, vehicle, nominal, _ = design
    sc = override(sc, control={"lateral": "pid"})
    packed = pack(sc, vehicle, nominal, sch.cached_schedules(sc, vehicle, nominal, rt.simulate))
    p, tab = packed.p, packed.tab
    x, aux, c = packed.x0.copy(), np.zeros(lay.N_A), np.zeros(lay.N_C)
    aux[lay.Aux.V_air] = 60.0

    def ticks(n: int) -> float:
        for _ in range(n):  # beta 2 deg above a zero command, on the runway
            acc_yaw, _ = lateral_pid(0.0, 2 * RAD, 0.0, x, aux, 0.0, False, tab, p, c)
        return acc_yaw

    free = ticks(100)
    assert c[lay.Ctl.lat_int] < 0.0 and free < 0.0  # the integral adds to the correction
    held = c[lay.Ctl.lat_int]
    for state, limit in (
        (lay.State.delta_r, lay.Par.dr_max),
        (lay.State.delta_nw, lay.Par.dnw_max),
    ):
        x[state] = -p[limit]
        assert ticks(100) == pytest.approx(free) and c[lay.Ctl.lat_int] == held
        x[state] = 0.0
    ticks(1)
    assert c[lay.Ctl.lat_int] < held  # free again: it integrates on


def test_a_step_of_the_command_moves_the_angle_its_way(design):
    tick, _, alpha_c, _ = _pid_law(design)
    assert tick(alpha_c - RAD) < tick(alpha_c)  # alpha below alpha_c: nose-up elevator (< 0)
    _, _, _, run = design
    G = rt.linearize(run, sch.points(run, True)[3], overrides={"control.attitude": "controlled"})
    A, B = bl.pitch_model(G)
    K = bl.pitch_lqr(G)
    # alpha_c enters as the reference of the first state: u = -K (z - [alpha_c, 0, 0])
    lqr = ct.ss(A - B @ K[None, :], B * K[0], [[1, 0, 0]], 0)
    A3, B3 = bl.pitch_pid_model(G)
    k = bl.pitch_pid(G)
    pid = ct.ss(A3 - B3 @ k[None, :], B3 * k[0] + np.array([[0], [0], [-1]]), [[1, 0, 0]], 0)
    for loop in (lqr, pid):
        alpha = ct.step_response(loop, np.linspace(0.0, 5.0, 501)).outputs
        assert alpha[50] > 0.0 and alpha[-1] > 0.5  # a step of alpha_c raises alpha
    assert ct.dcgain(pid) == pytest.approx(1.0)  # the integral takes the error out


def test_a_step_of_the_sideslip_command_moves_the_sideslip_its_way(design):
    _, vehicle, _, run = design
    times = np.linspace(0.0, 5.0, 501)
    for airborne in (False, True):
        t = sch.points(run, airborne, 10.0)[3]
        G = rt.linearize(run, t, plane="lateral", overrides={"control.attitude": "controlled"})
        A, B, _ = bl.lateral_model(G, vehicle)
        K = bl.lateral_lqr(G, vehicle).reshape(B.shape[1], -1)
        C = np.eye(A.shape[0])[:1]  # beta, with beta_c the reference of the first state
        beta = ct.step_response(ct.ss(A - B @ K, B @ K[:, :1], C, 0), times).outputs
        assert beta[50] > 0.0 and beta[-1] > 0.5
    # the PID's yaw channel on the allocated double integrator: y'' = -k_p e - k_d y' + I
    kp, kd, ki = bl.lateral_pid()[0]
    loop = ct.tf([kp, ki], [1, kd, kp, ki])
    y = ct.step_response(loop, times).outputs
    assert y[50] > 0.0 and ct.dcgain(loop) == pytest.approx(1.0)
    assert np.all(ct.poles(loop).real < 0.0)


def test_the_design_is_made_once_and_a_baseline_run_linearises(design):
    sc, vehicle, nominal, _ = design
    first = sch.cached_schedules(sc, vehicle, nominal, rt.simulate)
    # what the controllers do not know (the truth's uncertainty) shares the design
    other = override(sc, uncertainty={"lift": 0.9})
    assert sch.cached_schedules(other, vehicle, cached_design(other, vehicle), rt.simulate) is first
    result = rt.simulate(other, vehicle)
    assert result.schedules is first
    G = rt.linearize(result, result.metrics["t_liftoff_s"] + 5.0)
    assert G.point.phase == lay.Phase.AIRBORNE


@pytest.mark.parametrize(
    ("pitch", "lateral"), [("lqr", "mpc"), ("pid", "mpc"), ("impc", "pid"), ("impc", "lqr")]
)
def test_every_baseline_law_flies_the_nominal(pitch, lateral):
    sc, vehicle = load_scenario("nominal")
    result = rt.simulate(override(sc, control={"pitch": pitch, "lateral": lateral}), vehicle)
    assert result.status == "safe_altitude" and result.metrics["success"]
    assert np.abs(result.column("Y_m")).max() < 0.5
