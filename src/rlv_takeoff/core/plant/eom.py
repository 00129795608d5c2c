"""derivatives(): the vehicle's equations of motion (the paper's (1), docs/model.md §2) in the
non-singular integrated state of ``layout``.

Order of the models, fixed: attitude -> wind and air data -> atmosphere -> aerodynamics ->
propulsion -> gravity -> gyroscopic terms -> landing gear (constraint forces of the phase) ->
translational and rotational dynamics -> quaternion kinematics -> mass flow -> actuators.
The translational dynamics are Newton's law for the earth-frame ground velocity; rotational
ones are (1)'s Euler equations with diagonal inertia. Aerodynamic angles and dynamic pressure
use the air-relative velocity, kinematics the ground velocity.

In the ideal-attitude mode (``ideal.py``) the attitude and the elevator follow the commands
and the rotational states are not integrated.
"""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import (
    ACTUATORS,
    AILERON,
    ELEVATOR,
    FAULT_EFFECT,
    FAULT_MODE,
    FAULT_PARS,
    FAULT_TO,
    NOSE_WHEEL,
    RUDDER,
    Aux,
    Cmd,
    Decision,
    Disc,
    Fault,
    Par,
    Phase,
    State,
)
from rlv_takeoff.core.plant.actuators import actuator_rate
from rlv_takeoff.core.plant.aero import forces_moments, ground_effect
from rlv_takeoff.core.plant.atmosphere import isa
from rlv_takeoff.core.plant.frames import (
    aero_angles,
    dcm_bg,
    euler_from_dcm,
    path_angles,
    quat_rate,
    to_body,
    to_earth,
    velocity_bank,
    wind_axes,
)
from rlv_takeoff.core.plant.gear import gear_loads
from rlv_takeoff.core.plant.ideal import active, attitude, elevator, freeze
from rlv_takeoff.core.plant.propulsion import thrust
from rlv_takeoff.core.plant.wind import wind_earth


@njit
def sideslip_and_rate(u, v, w, ax, ay, az, wx, wy, wz):
    """(beta, beta') of a body-axis velocity (u, v, w) whose earth-frame derivative has body
    components (ax, ay, az): d(v_b)/dt = (ax, ay, az) - omega x v_b. Zero at rest."""
    V = math.sqrt(u * u + v * v + w * w)
    if V <= 0.0:
        return 0.0, 0.0
    ud = ax - (wy * w - wz * v)
    vd = ay - (wz * u - wx * w)
    wd = az - (wx * v - wy * u)
    Vd = (u * ud + v * vd + w * wd) / V
    beta = math.asin(min(1.0, max(-1.0, w / V)))
    return beta, (wd * V - w * Vd) / (V * V * math.cos(beta))


@njit
def _fault(faults_on, mode, k):
    """The fault of actuator k (``ACTUATORS``) if it is acting, else ``Fault.NONE``:
    ``faults_on`` the bits of ``Disc.faults_on``, ``mode`` the actuator's configured fault.
    Scalars only: a helper of the derivatives that took the arrays would pay their atomic
    reference counts on every call (docs/performance.md)."""
    return int(mode) if faults_on & (1 << k) else Fault.NONE


@njit
def effect(faults_on, p, k):
    """The share of its effect actuator k keeps: a reduced fault's effectiveness, else 1."""
    if _fault(faults_on, p[FAULT_PARS[k, FAULT_MODE]], k) == Fault.REDUCED:
        return p[FAULT_PARS[k, FAULT_EFFECT]]
    return 1.0


@njit
def actuator_derivatives(x, u, d, p, xdot):
    """The actuator and engine rows of dx/dt: the only ones the commands enter directly. A
    stuck actuator stays, a runaway drives to its runaway position; a rejected takeoff sets
    the engines to idle from the moment it is decided (the first action, FAR 25.109(a))."""
    faults_on = d[Disc.faults_on]
    k = 0
    for state, command, limit, rate, tau in ACTUATORS:
        fault = _fault(faults_on, p[FAULT_PARS[k, FAULT_MODE]], k)
        if fault == Fault.STUCK:
            xdot[state] = 0.0
        else:
            target = p[FAULT_PARS[k, FAULT_TO]] if fault == Fault.RUNAWAY else u[command]
            xdot[state] = actuator_rate(x[state], target, -p[limit], p[limit], p[rate], p[tau])
        k += 1
    throttle = u[Cmd.throttle_cmd]
    if d[Disc.decision] == Decision.STOP:
        throttle = p[Par.throttle_idle]
    xdot[State.throttle] = actuator_rate(
        x[State.throttle], throttle, 0.0, 1.0, p[Par.throttle_rate], p[Par.throttle_tau]
    )
    xdot[State.t_fail] = float(d[Disc.engine_failed])


@njit
def derivatives(x, u, d, p, xdot, aux, full=True):
    """The equations of motion (1) with the gear's constraint forces of the phase.

    Parameters
    ----------
    x : float64 array (len(State),)
        State, SI and radians.
    u : float64 array (len(Cmd),)
        Commands held over the step [rad, -].
    d : int64 array (len(Disc),)
        Discrete state: phase, gear down, wind on.
    p : float64 array (len(Par),)
        Parameters, SI and radians.
    xdot : float64 array (len(State),)
        Filled with dx/dt.
    aux : float64 array (len(Aux),)
        Filled with air data, angles [rad], forces [N], support loads [N] and rates when
        ``full`` (events, control and the log need them; RK4's inner stages do not).
    full : bool
        Whether to fill ``aux``.
    """
    phase = d[Disc.phase]
    ideal = active(p)
    vx, vy, vz = x[State.v_xg], x[State.v_yg], x[State.v_zg]
    gx, gy, gz = wind_earth(p, u, x[State.H], x[State.X], d[Disc.wind_on])
    if ideal:
        C = attitude(x, u, d, p, vx - gx, vy - gy, vz - gz, vx, vz)
    else:
        C = dcm_bg(x[State.q0], x[State.q1], x[State.q2], x[State.q3])
    # attitude trigonometry straight from C_bg (rows: x_b = (c.p c.psi, s.p, -c.p s.psi), ...)
    s_pitch = C[1]
    c_pitch = math.sqrt(max(0.0, 1.0 - s_pitch * s_pitch))
    c_psi, s_psi, c_roll, s_roll = 1.0, 0.0, 1.0, 0.0
    if c_pitch > 0.0:
        c_psi, s_psi = C[0] / c_pitch, -C[2] / c_pitch
        c_roll, s_roll = C[4] / c_pitch, -C[7] / c_pitch
    wx, wy, wz = x[State.omega_x], x[State.omega_y], x[State.omega_z]
    m, H = x[State.m], x[State.H]
    Jx, Jy, Jz = p[Par.J_x], p[Par.J_y], p[Par.J_z]

    # air data: air-relative velocity in body axes
    ua, va, wa = to_body(C, vx - gx, vy - gy, vz - gz)
    V_a, alpha, beta = aero_angles(ua, va, wa)
    rho, _ = isa(p[Par.runway_elevation] + H)
    k_ge = ground_effect(p, H)
    stopping = d[Disc.decision] == Decision.STOP
    de, dr, da, dnw = elevator(x, u, p), x[State.delta_r], x[State.delta_a], x[State.delta_nw]
    nose_side = 1.0
    faults_on = d[Disc.faults_on]
    if faults_on != 0:  # a reduced actuator keeps part of its effect, a free wheel castors
        de *= effect(faults_on, p, ELEVATOR)
        dr *= effect(faults_on, p, RUDDER)
        da *= effect(faults_on, p, AILERON)
        dnw *= effect(faults_on, p, NOSE_WHEEL)
        if _fault(faults_on, p[FAULT_PARS[NOSE_WHEEL, FAULT_MODE]], NOSE_WHEEL) == Fault.FREE:
            nose_side = 0.0
    L, D, Z, Mx, My, Mz = forces_moments(
        p,
        rho,
        V_a,
        alpha,
        beta,
        wx - u[Cmd.p_g],  # the air's rotation: the turbulence rates (docs/disturbances.md)
        wy + u[Cmd.r_g],
        wz - u[Cmd.q_g],
        de,
        dr,
        da,
        d[Disc.gear_down],
        k_ge,
        p[Par.spoilers] if stopping else 0.0,
    )
    on = p[Par.on_aero]
    L, D, Z, Mx, My, Mz = on * L, on * D, on * Z, on * Mx, on * My, on * Mz
    T, mdot, My_T = thrust(p, x[State.throttle], x[State.t_fail])

    # body force of aerodynamics and thrust, in the earth frame, plus gravity
    xa, ya, za = wind_axes(alpha, beta)
    Fx, Fy, Fz = to_earth(
        C,
        -D * xa[0] + L * ya[0] + Z * za[0] + T,
        -D * xa[1] + L * ya[1] + Z * za[1],
        -D * xa[2] + L * ya[2] + Z * za[2],
    )
    Fy -= p[Par.on_gravity] * m * p[Par.g]
    Mx_o = Mx + (Jy - Jz) * wy * wz
    My_o = My + My_T + (Jz - Jx) * wx * wz
    Mz_o = Mz + (Jx - Jy) * wx * wy

    # landing gear: constraint forces of the phase
    ub, vb, wb = to_body(C, vx, vy, vz)
    pitch_rate = wy * s_roll + wz * c_roll
    P_n, P_ml, P_mr, F_long, F_side, Mgx, Mgy, Mgz = gear_loads(
        p,
        phase,
        ub,
        vb,
        wb,
        wx,
        wy,
        wz,
        dnw,
        stopping and p[Par.brake_l] != 0.0,
        stopping and p[Par.brake_r] != 0.0,
        nose_side,
        s_pitch,
        c_pitch,
        pitch_rate,
        Fy,
        Mx_o,
        My_o,
        Mz_o,
    )
    Fx += F_long * c_psi + F_side * s_psi
    Fy += P_n + P_ml + P_mr
    Fz += -F_long * s_psi + F_side * c_psi

    xdot[State.X], xdot[State.H], xdot[State.Y] = vx, vy, vz
    xdot[State.v_xg], xdot[State.v_yg], xdot[State.v_zg] = Fx / m, Fy / m, Fz / m
    xdot[State.omega_x] = (Mx_o + Mgx) / Jx
    xdot[State.omega_y] = (My_o + Mgy) / Jy
    xdot[State.omega_z] = (Mz_o + Mgz) / Jz
    if phase != Phase.AIRBORNE:  # the constraints hold exactly, not to rounding
        xdot[State.v_yg] = 0.0
        if phase == Phase.THREE_WHEEL:
            xdot[State.omega_z] = 0.0
    (xdot[State.q0], xdot[State.q1], xdot[State.q2], xdot[State.q3]) = quat_rate(
        x[State.q0], x[State.q1], x[State.q2], x[State.q3], wx, wy, wz
    )
    xdot[State.m] = mdot
    actuator_derivatives(x, u, d, p, xdot)
    if ideal:
        freeze(xdot)
    if not full:
        return

    psi, pitch, roll = euler_from_dcm(C)
    if V_a <= 0.0:  # no airflow: report the angles of the body against the ground heading
        _, alpha, beta = aero_angles(*to_body(C, c_psi, 0.0, -s_psi))
    V, theta, psi_V = path_angles(vx, vy, vz, psi)
    aux[Aux.V], aux[Aux.theta], aux[Aux.psi_V] = V, theta, psi_V
    aux[Aux.alpha], aux[Aux.beta], aux[Aux.V_air] = alpha, beta, V_a
    aux[Aux.gamma_V] = velocity_bank(C, alpha, beta, theta, psi_V)
    aux[Aux.q_bar] = 0.5 * rho * V_a * V_a
    aux[Aux.pitch], aux[Aux.yaw], aux[Aux.roll] = pitch, psi, roll
    aux[Aux.L], aux[Aux.D], aux[Aux.Z], aux[Aux.T] = L, D, Z, T
    aux[Aux.P_n], aux[Aux.P_ml], aux[Aux.P_mr] = P_n, P_ml, P_mr
    aux[Aux.Q_friction], aux[Aux.F_side] = -F_long, F_side
    aux[Aux.k_ge], aux[Aux.wind_x], aux[Aux.wind_y], aux[Aux.wind_z] = k_ge, gx, gy, gz
    aux[Aux.M_x_aero], aux[Aux.M_y_aero], aux[Aux.M_z_aero] = Mx, My, Mz
    aux[Aux.rho] = rho
    # the tail point (-tail_arm, -tail_height, 0) in body axes, its earth height via C_bg^T
    aux[Aux.tail_clearance] = (
        p[Par.cg_height] + H - p[Par.tail_arm] * C[1] - p[Par.tail_height] * C[4]
    )
    # sideslip and its rate against the air (steady wind) and against the ground
    ax, ay, az = to_body(C, xdot[State.v_xg], xdot[State.v_yg], xdot[State.v_zg])
    _, aux[Aux.beta_dot] = sideslip_and_rate(ua, va, wa, ax, ay, az, wx, wy, wz)
    aux[Aux.beta_g], aux[Aux.beta_g_dot] = sideslip_and_rate(ub, vb, wb, ax, ay, az, wx, wy, wz)
    aux[Aux.theta_dot] = 0.0
    if V > 0.0 and abs(theta) < 0.5 * math.pi:
        Vdot = (vx * xdot[State.v_xg] + vy * xdot[State.v_yg] + vz * xdot[State.v_zg]) / V
        aux[Aux.theta_dot] = (xdot[State.v_yg] * V - vy * Vdot) / (V * V * math.cos(theta))
