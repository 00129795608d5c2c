"""The multi-rate takeoff loop and its recorder: one compiled call from brake release to the end
of the run (safe altitude, failure, time limit or a non-finite state)."""

import math

import numpy as np

from .._jit import njit
from .control import ROTATION_TOL, controller
from .integrate import apply_event, event_values, locate_event, rk4_step
from .layout import (
    A_ALPHA,
    A_BETA,
    A_D,
    A_F_SIDE,
    A_GAMMA_V,
    A_K_GE,
    A_L,
    A_MX_AERO,
    A_MY_AERO,
    A_MZ_AERO,
    A_P_ML,
    A_P_MR,
    A_P_N,
    A_PITCH,
    A_PSI_V,
    A_Q_BAR,
    A_Q_FRICTION,
    A_ROLL,
    A_T,
    A_THETA,
    A_V,
    A_V_AIR,
    A_WIND_Z,
    A_YAW,
    A_Z,
    C_ALPHA_REF,
    C_COND_B,
    C_H_REF,
    C_HDOT_REF,
    C_K_A0,
    C_K_F,
    C_K_L,
    C_MXC,
    C_MYC,
    C_T_ROT,
    C_TLC_VIOLATION,
    C_V_REF,
    C_WN_H,
    C_WN_V,
    D_GEAR_DOWN,
    D_PHASE,
    E_LIFTOFF,
    E_NOSE_LIFT,
    L_ALPHA,
    L_ALPHA_CMD,
    L_ALPHA_REF,
    L_BETA,
    L_BETA_CMD,
    L_COND_B,
    L_DA,
    L_DA_CMD,
    L_DE,
    L_DE_CMD,
    L_DNW,
    L_DNW_CMD,
    L_DR,
    L_DR_CMD,
    L_DRAG,
    L_F_SIDE,
    L_GAMMA_V,
    L_GEAR_DOWN,
    L_H,
    L_H_REF,
    L_HDOT,
    L_HDOT_REF,
    L_K_ALPHA_INTV,
    L_K_F,
    L_K_GE,
    L_K_L,
    L_LIFT,
    L_M,
    L_MX,
    L_MXC,
    L_MY,
    L_MYC,
    L_MZ,
    L_P_ML,
    L_P_MR,
    L_P_N,
    L_PHASE,
    L_PITCH,
    L_PSI_V,
    L_Q_BAR,
    L_Q_FRIC,
    L_ROLL,
    L_SIDE,
    L_T,
    L_T_N,
    L_THETA,
    L_THR,
    L_THR_CMD,
    L_THRUST_CMD,
    L_TLC_VIOLATION,
    L_V,
    L_V_AIR,
    L_V_REF,
    L_WIND_Z,
    L_WN_H,
    L_WN_V,
    L_WX,
    L_WY,
    L_WZ,
    L_X,
    L_Y,
    L_YAW,
    L_ZETA_H,
    L_ZETA_V,
    N_A,
    N_C,
    N_E,
    N_U,
    N_X,
    P_CONTROL_PERIOD,
    P_DT,
    P_IDEAL,
    P_LOG_EVERY,
    P_PITCH_GROUND,
    P_T_END,
    P_T_MAX,
    P_ZETA_H,
    P_ZETA_V,
    PHASE_AIRBORNE,
    PHASE_THREE_WHEEL,
    PHASE_TWO_WHEEL,
    S_LOG_FULL,
    S_NONFINITE,
    S_RUNNING,
    S_TIME_LIMIT,
    U_ALPHA_CMD,
    U_BETA_CMD,
    U_DA,
    U_DE,
    U_DNW,
    U_DR,
    U_THR,
    X_DA,
    X_DE,
    X_DNW,
    X_DR,
    X_H,
    X_M,
    X_Q0,
    X_Q1,
    X_Q2,
    X_Q3,
    X_THR,
    X_VY,
    X_WX,
    X_WY,
    X_WZ,
    X_X,
    X_Y,
)

T_MIN_STEP = 1e-12  # a remainder of a step shorter than this is dropped


@njit
def record(log, n, t, x, u, d, aux, c, p):
    """Write log row n (SI and radians; the shell converts units)."""
    r = log[n]
    r[L_T], r[L_X], r[L_Y], r[L_H], r[L_HDOT] = t, x[X_X], x[X_Y], x[X_H], x[X_VY]
    r[L_V], r[L_THETA], r[L_PSI_V] = aux[A_V], aux[A_THETA], aux[A_PSI_V]
    r[L_ALPHA], r[L_BETA], r[L_GAMMA_V] = aux[A_ALPHA], aux[A_BETA], aux[A_GAMMA_V]
    r[L_PITCH], r[L_YAW], r[L_ROLL] = aux[A_PITCH], aux[A_YAW], aux[A_ROLL]
    r[L_WX], r[L_WY], r[L_WZ] = x[X_WX], x[X_WY], x[X_WZ]
    r[L_M], r[L_T_N], r[L_THR], r[L_THR_CMD] = x[X_M], aux[A_T], x[X_THR], u[U_THR]
    r[L_DE], r[L_DR], r[L_DA], r[L_DNW] = x[X_DE], x[X_DR], x[X_DA], x[X_DNW]
    r[L_DE_CMD], r[L_DR_CMD], r[L_DA_CMD], r[L_DNW_CMD] = u[U_DE], u[U_DR], u[U_DA], u[U_DNW]
    r[L_P_N], r[L_P_ML], r[L_P_MR] = aux[A_P_N], aux[A_P_ML], aux[A_P_MR]
    r[L_Q_FRIC], r[L_F_SIDE] = aux[A_Q_FRICTION], aux[A_F_SIDE]
    r[L_V_AIR], r[L_Q_BAR] = aux[A_V_AIR], aux[A_Q_BAR]
    r[L_LIFT], r[L_DRAG], r[L_SIDE] = aux[A_L], aux[A_D], aux[A_Z]
    r[L_MX], r[L_MY], r[L_MZ] = aux[A_MX_AERO], aux[A_MY_AERO], aux[A_MZ_AERO]
    r[L_K_GE], r[L_WIND_Z] = aux[A_K_GE], aux[A_WIND_Z]
    r[L_GEAR_DOWN], r[L_PHASE] = d[D_GEAR_DOWN], d[D_PHASE]
    r[L_H_REF], r[L_V_REF], r[L_HDOT_REF] = c[C_H_REF], c[C_V_REF], c[C_HDOT_REF]
    r[L_ALPHA_REF], r[L_ALPHA_CMD] = c[C_ALPHA_REF], u[U_ALPHA_CMD]
    r[L_THRUST_CMD], r[L_K_F] = u[U_THR] * p[P_T_MAX], c[C_K_F]
    r[L_WN_V], r[L_WN_H], r[L_COND_B] = c[C_WN_V], c[C_WN_H], c[C_COND_B]
    r[L_TLC_VIOLATION] = c[C_TLC_VIOLATION]
    r[L_BETA_CMD], r[L_MYC], r[L_MXC], r[L_K_L] = u[U_BETA_CMD], c[C_MYC], c[C_MXC], c[C_K_L]
    for j in range(8):  # the eight gains are consecutive in both arrays
        r[L_K_ALPHA_INTV + j] = c[C_K_A0 + j]
    r[L_ZETA_V], r[L_ZETA_H] = p[P_ZETA_V], p[P_ZETA_H]


@njit
def _log_event(events, n_ev, j, t, x, aux):
    if n_ev < events.shape[0]:
        e = events[n_ev]
        e[0], e[1], e[2], e[3] = j, t, aux[A_V], x[X_X]
        e[4], e[5], e[6] = x[X_Y], x[X_H], aux[A_PITCH]
        return n_ev + 1
    return n_ev


@njit
def _ideal_rotation(t, x, u, d, p, aux, events, n_ev):
    """In the ideal-attitude mode the nose wheel leaves the runway when the command asks for
    more than the ground attitude (the attitude loop is assumed able to do it)."""
    if (p[P_IDEAL] > 0.5 and d[D_PHASE] == PHASE_THREE_WHEEL
            and u[U_ALPHA_CMD] > p[P_PITCH_GROUND] + ROTATION_TOL):
        n_ev = _log_event(events, n_ev, E_NOSE_LIFT, t, x, aux)
        d[D_PHASE] = PHASE_TWO_WHEEL
    return n_ev


@njit
def _finite(x):
    for v in x:
        if not math.isfinite(v):
            return False
    return True


@njit
def simulate(x0, d0, p, tab, log, events):
    """Run one takeoff. Fills ``log`` (rows of layout.LOG_COLUMNS) and ``events`` (rows of
    layout.EVENT_COLUMNS); returns (rows logged, events logged, status code)."""
    x = x0.copy()
    d = d0.copy()
    u = np.zeros(N_U)
    c = np.zeros(N_C)
    c[C_K_F] = 1.0
    c[C_T_ROT] = -1.0
    work = np.empty((5, N_X))
    x_new = np.empty(N_X)
    x_try = np.empty(N_X)
    xdot = np.empty(N_X)
    aux = np.empty(N_A)
    g0 = np.empty(N_E)
    g1 = np.empty(N_E)
    g_try = np.empty(N_E)
    s_ev = np.empty(N_E)
    dt = p[P_DT]
    n_steps = int(p[P_T_END] / dt + 0.5)
    n_ctrl = max(1, int(p[P_CONTROL_PERIOD] / dt + 0.5))
    n_log, n_ev = 0, 0
    t = 0.0
    ideal = p[P_IDEAL] > 0.5
    log_every = int(p[P_LOG_EVERY])  # 0: the first row, the events and the last row only

    event_values(x, u, d, p, g0, xdot, aux)
    controller(t, 0, False, x, aux, d, p, tab, c, u)
    n_ev = _ideal_rotation(t, x, u, d, p, aux, events, n_ev)
    event_values(x, u, d, p, g0, xdot, aux)
    record(log, n_log, t, x, u, d, aux, c, p)
    n_log += 1
    for i in range(n_steps):
        t = i * dt
        if i % n_ctrl == 0 and i > 0:
            controller(t, i // n_ctrl, False, x, aux, d, p, tab, c, u)
            if ideal:  # the attitude, hence every event function, follows the commands
                n_ev = _ideal_rotation(t, x, u, d, p, aux, events, n_ev)
                event_values(x, u, d, p, g0, xdot, aux)
        h = dt
        while True:
            # xdot holds the derivative at x (from its event evaluation) unless the attitude
            # itself follows the commands (ideal mode)
            rk4_step(x, u, d, p, h, x_new, work, aux, xdot, not ideal)
            event_values(x_new, u, d, p, g1, xdot, aux)
            s_min = 2.0
            for j in range(N_E):
                s_ev[j] = 2.0
                if g0[j] >= 0.0 and g1[j] < 0.0:
                    s_ev[j] = locate_event(j, x, u, d, p, h, g0[j], g1[j], x_try, work,
                                           g_try, xdot, aux)
                    s_min = min(s_min, s_ev[j])
            if s_min > 1.0:
                x[:] = x_new
                g0[:] = g1
                break
            # advance to the earliest event and carry out every event that has fired by then
            rk4_step(x, u, d, p, s_min * h, x_new, work, aux, xdot, False)
            event_values(x_new, u, d, p, g1, xdot, aux)
            x[:] = x_new
            t += s_min * h
            h -= s_min * h
            status = S_RUNNING
            for j in range(N_E):
                if s_ev[j] <= 1.0 and g1[j] < 0.0:
                    n_ev = _log_event(events, n_ev, j, t, x, aux)
                    s = apply_event(j, x, d, p)
                    if s != S_RUNNING:
                        status = s
            event_values(x, u, d, p, g0, xdot, aux)
            if d[D_PHASE] == PHASE_AIRBORNE and s_ev[E_LIFTOFF] <= 1.0 and status == S_RUNNING:
                controller(t, -1, True, x, aux, d, p, tab, c, u)
                event_values(x, u, d, p, g0, xdot, aux)
            if n_log >= log.shape[0]:
                return n_log, n_ev, S_LOG_FULL
            record(log, n_log, t, x, u, d, aux, c, p)
            n_log += 1
            if status != S_RUNNING:
                return n_log, n_ev, status
            if h <= T_MIN_STEP:
                break
        nq = 1.0 / math.sqrt(x[X_Q0] ** 2 + x[X_Q1] ** 2 + x[X_Q2] ** 2 + x[X_Q3] ** 2)
        x[X_Q0] *= nq
        x[X_Q1] *= nq
        x[X_Q2] *= nq
        x[X_Q3] *= nq
        if not _finite(x):
            return n_log, n_ev, S_NONFINITE
        if (log_every > 0 and (i + 1) % log_every == 0) or i == n_steps - 1:
            if n_log >= log.shape[0]:
                return n_log, n_ev, S_LOG_FULL
            record(log, n_log, (i + 1) * dt, x, u, d, aux, c, p)
            n_log += 1
    return n_log, n_ev, S_TIME_LIMIT

