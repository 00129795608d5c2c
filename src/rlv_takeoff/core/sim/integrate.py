"""Fixed-step RK4 and the events of a takeoff: the phase changes three-wheel -> two-wheel ->
airborne (and back to three-wheel), tail strike, runway excursion and overrun, ground contact
after lift-off, gear retraction, crosswind onset, the safe altitude, and those of an engine
failure: the failure at its speed, V1, the recognition (go or stop) and the stop.

Each event is a function g(x) >= 0 on its normal side; one that turns negative inside a step is
located by the Illinois (modified regula falsi) method on the step fraction, re-integrating
from the start of the step, to 1e-9 s.
"""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import (
    FAULT_MODE,
    FAULT_PARS,
    FAULT_START,
    N_E,
    N_X,
    Aux,
    Decision,
    Disc,
    Ev,
    Par,
    Phase,
    State,
    Status,
)
from rlv_takeoff.core.plant.eom import actuator_derivatives, derivatives
from rlv_takeoff.core.plant.frames import dcm_bg, euler_from_dcm, quat_from_euler
from rlv_takeoff.core.plant.ideal import active

T_EVENT_TOL_S = 1e-9


@njit
def rk4_step(x, u, d, p, h, x_out, work, aux, xdot0, have_xdot0):
    """Classical RK4 over h with commands and discrete state held; ``work`` is (5, N_X).
    With ``have_xdot0`` the derivative at x from the last event evaluation is reused as the
    first stage, with only the actuator rows refreshed for the current commands."""
    k1, k2, k3, k4, xt = work[0], work[1], work[2], work[3], work[4]
    if have_xdot0:
        k1[:] = xdot0
        actuator_derivatives(x, u, d, p, k1)
    else:
        derivatives(x, u, d, p, k1, aux, False)
    for i in range(N_X):
        xt[i] = x[i] + 0.5 * h * k1[i]
    derivatives(xt, u, d, p, k2, aux, False)
    for i in range(N_X):
        xt[i] = x[i] + 0.5 * h * k2[i]
    derivatives(xt, u, d, p, k3, aux, False)
    for i in range(N_X):
        xt[i] = x[i] + h * k3[i]
    derivatives(xt, u, d, p, k4, aux, False)
    for i in range(N_X):
        x_out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])


@njit
def event_values(x, u, d, p, g, xdot, aux):
    """g[e] for every event active in the current discrete state (+inf for the others); also
    leaves ``aux`` evaluated at x."""
    derivatives(x, u, d, p, xdot, aux)
    for j in range(N_E):
        g[j] = math.inf
    phase = d[Disc.phase]
    H = x[State.H]
    if phase == Phase.THREE_WHEEL and not active(p):  # ideal: the command lifts the nose
        g[Ev.nose_wheel_liftoff] = aux[Aux.P_n]
    elif phase == Phase.TWO_WHEEL:
        g[Ev.liftoff] = aux[Aux.P_ml] + aux[Aux.P_mr]
        g[Ev.nose_wheel_touchdown] = aux[Aux.pitch] - p[Par.pitch_ground]
    if p[Par.on_gear] != 0:  # in every phase: an over-rotation just after lift-off strikes too
        g[Ev.tail_strike] = aux[Aux.tail_clearance]
    if phase != Phase.AIRBORNE:
        g[Ev.runway_excursion] = 0.5 * (p[Par.runway_width] - p[Par.b_w]) - abs(x[State.Y])
        g[Ev.runway_overrun] = p[Par.runway_length] - x[State.X]
    else:
        if p[Par.on_gear] != 0:
            g[Ev.ground_contact_after_liftoff] = H + p[Par.H_recontact_tol]
        if d[Disc.gear_down] != 0:
            g[Ev.gear_retracted] = p[Par.H_retract] - H
    g[Ev.safe_altitude] = p[Par.H_stop] - H
    if d[Disc.wind_on] == 0:
        g[Ev.crosswind_onset] = p[Par.crosswind_onset_H] - H
    if d[Disc.engine_failed] == 0 and p[Par.fail_V] >= 0.0:
        g[Ev.engine_failure] = p[Par.fail_V] - aux[Aux.V_air]
    failing = p[Par.fail_V] >= 0.0 or p[Par.fail_t] >= 0.0  # V1 matters only then
    if failing and d[Disc.past_V1] == 0 and d[Disc.decision] == Decision.NONE:
        g[Ev.V1] = p[Par.V1] - aux[Aux.V_air]
    if d[Disc.engine_failed] != 0 and d[Disc.decision] == Decision.NONE:
        g[Ev.recognition] = p[Par.t_recognition] - x[State.t_fail]
    if d[Disc.decision] == Decision.STOP and d[Disc.at_rest] == 0:
        g[Ev.stopped] = aux[Aux.V] - p[Par.V_at_rest]


@njit
def locate_event(j, x, u, d, p, h, g_lo, g_hi, x_try, work, g_try, xdot, aux):
    """Step fraction s in (0, 1] just past the zero of g_j between x (g_lo >= 0) and the end of
    the step (g_hi < 0): the returned s is on the g < 0 side, within T_EVENT_TOL_S."""
    lo, hi, side = 0.0, 1.0, 0
    for _ in range(100):
        if (hi - lo) * h <= T_EVENT_TOL_S:
            break
        s = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        if not (lo < s < hi):
            s = 0.5 * (lo + hi)
        rk4_step(x, u, d, p, s * h, x_try, work, aux, xdot, False)
        event_values(x_try, u, d, p, g_try, xdot, aux)
        gs = g_try[j]
        if gs < 0.0:
            hi, g_hi = s, gs
            if side == -1:
                g_lo *= 0.5
            side = -1
        else:
            lo, g_lo = s, gs
            if side == 1:
                g_hi *= 0.5
            side = 1
    return hi


RECONTACT_ROLL_MAX = math.radians(2.0)  # a wing this low meets the runway before the gear


@njit
def _touchdown(x, d, p):
    """Back on the runway after lift-off: with the gear down, wings nearly level and a sink
    rate the gear absorbs (FAR 25.473's limit), the main gear takes the load again (two
    wheels, the sink rate and the roll taken out) and the run goes on; else the contact is a
    failure."""
    psi, pitch, roll = euler_from_dcm(dcm_bg(x[State.q0], x[State.q1], x[State.q2], x[State.q3]))
    if (
        d[Disc.gear_down] == 0
        or -x[State.v_yg] > p[Par.sink_limit]
        or abs(roll) > RECONTACT_ROLL_MAX
    ):
        return Status.ground_contact_after_liftoff
    d[Disc.phase] = Phase.TWO_WHEEL
    q = quat_from_euler(psi, pitch, 0.0)
    x[State.q0], x[State.q1], x[State.q2], x[State.q3] = q[0], q[1], q[2], q[3]
    x[State.H], x[State.v_yg] = 0.0, 0.0
    x[State.omega_x] = math.tan(pitch) * x[State.omega_y]  # wings level: roll rate follows yaw
    return Status.RUNNING


@njit
def fail_engine(d, p):
    """The engine fails, and with it every actuator whose fault waits for the failure."""
    d[Disc.engine_failed] = 1
    for k in range(FAULT_PARS.shape[0]):
        if p[FAULT_PARS[k, FAULT_MODE]] != 0.0 and p[FAULT_PARS[k, FAULT_START]] < 0.0:
            d[Disc.faults_on] |= 1 << k


@njit
def start_faults(t, d, p):
    """The faults whose time has come by t: an engine failing at its time, each actuator at
    its own. Returns (the engine failed now, anything changed)."""
    engine = d[Disc.engine_failed] == 0 and 0.0 <= p[Par.fail_t] <= t
    if engine:
        fail_engine(d, p)
    changed = engine
    for k in range(FAULT_PARS.shape[0]):
        bit = 1 << k
        due = 0.0 <= p[FAULT_PARS[k, FAULT_START]] <= t
        if p[FAULT_PARS[k, FAULT_MODE]] != 0.0 and due and not d[Disc.faults_on] & bit:
            d[Disc.faults_on] |= bit
            changed = True
    return engine, changed


@njit
def apply_event(j, x, d, p):
    """Carry out event j on the state; returns the run status: ``Status.RUNNING``, or the
    status of a terminal event."""
    if j == Ev.nose_wheel_liftoff:
        d[Disc.phase] = Phase.TWO_WHEEL
    elif j == Ev.liftoff:
        d[Disc.phase] = Phase.AIRBORNE
    elif j == Ev.nose_wheel_touchdown:
        # the nose wheel takes the pitch rate out: back on the three-wheel attitude, wings level
        d[Disc.phase] = Phase.THREE_WHEEL
        pitch0 = p[Par.pitch_ground]
        psi, _, _ = euler_from_dcm(dcm_bg(x[State.q0], x[State.q1], x[State.q2], x[State.q3]))
        q = quat_from_euler(psi, pitch0, 0.0)
        x[State.q0], x[State.q1], x[State.q2], x[State.q3] = q[0], q[1], q[2], q[3]
        x[State.omega_z] = 0.0
        x[State.omega_x] = math.tan(pitch0) * x[State.omega_y]
    elif j == Ev.gear_retracted:
        d[Disc.gear_down] = 0
    elif j == Ev.crosswind_onset:
        d[Disc.wind_on] = 1
    elif j == Ev.tail_strike:
        return Status.tail_strike
    elif j == Ev.runway_excursion:
        return Status.runway_excursion
    elif j == Ev.runway_overrun:
        return Status.runway_overrun
    elif j == Ev.ground_contact_after_liftoff:
        return _touchdown(x, d, p)
    elif j == Ev.safe_altitude:
        return Status.safe_altitude
    elif j == Ev.engine_failure:
        fail_engine(d, p)
    elif j == Ev.V1:
        d[Disc.past_V1] = 1
    elif j == Ev.recognition:
        # FAR 25.109(a): a failure recognised before V1 is rejected, at or after V1 continued
        d[Disc.decision] = Decision.GO if d[Disc.past_V1] != 0 else Decision.STOP
    elif j == Ev.stopped:
        d[Disc.at_rest] = 1
        if p[Par.end_at_rest] != 0.0:
            return Status.stopped
    return Status.RUNNING
