"""Fixed-step RK4 and the events of a takeoff: the phase changes three-wheel -> two-wheel ->
airborne (and back to three-wheel), tail strike, runway excursion and overrun, ground contact
after lift-off, gear retraction, crosswind onset and the safe altitude.

Each event is a function g(x) >= 0 on its normal side; one that turns negative inside a step is
located by the Illinois (modified regula falsi) method on the step fraction, re-integrating
from the start of the step, to 1e-9 s.
"""

import math

from .._jit import njit
from .eom import actuator_derivatives, derivatives
from .frames import dcm_bg, euler_from_dcm, quat_from_euler
from .layout import (
    A_P_ML,
    A_P_MR,
    A_P_N,
    A_PITCH,
    D_GEAR_DOWN,
    D_PHASE,
    D_WIND_ON,
    E_EXCURSION,
    E_GEAR_UP,
    E_LIFTOFF,
    E_NOSE_DOWN,
    E_NOSE_LIFT,
    E_OVERRUN,
    E_RECONTACT,
    E_SAFE_H,
    E_TAIL_STRIKE,
    E_WIND_ON,
    N_E,
    N_X,
    P_B_W,
    P_CROSSWIND_ONSET_H,
    P_H_RECONTACT_TOL,
    P_H_RETRACT,
    P_H_STOP,
    P_IDEAL,
    P_ON_GEAR,
    P_PITCH_GROUND,
    P_PITCH_TAIL,
    P_RWY_LENGTH,
    P_RWY_WIDTH,
    PHASE_AIRBORNE,
    PHASE_THREE_WHEEL,
    PHASE_TWO_WHEEL,
    S_RUNNING,
    X_H,
    X_Q0,
    X_Q1,
    X_Q2,
    X_Q3,
    X_WX,
    X_WY,
    X_WZ,
    X_X,
    X_Y,
)

T_EVENT_TOL_S = 1e-9
TERMINAL_EVENTS = (E_TAIL_STRIKE, E_EXCURSION, E_OVERRUN, E_RECONTACT, E_SAFE_H)


@njit
def rk4_step(x, u, d, p, h, x_out, work, aux, xdot0, have_xdot0):
    """Classical RK4 over h with commands and discrete state held; ``work`` is (5, N_X).
    With ``have_xdot0`` the derivative at x from the last event evaluation is reused as the
    first stage, with only the actuator rows refreshed for the current commands."""
    k1, k2, k3, k4, xt = work[0], work[1], work[2], work[3], work[4]
    if have_xdot0:
        k1[:] = xdot0
        actuator_derivatives(x, u, p, k1)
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
    phase = d[D_PHASE]
    H = x[X_H]
    if phase == PHASE_THREE_WHEEL and p[P_IDEAL] < 0.5:  # ideal: the command lifts the nose
        g[E_NOSE_LIFT] = aux[A_P_N]
    elif phase == PHASE_TWO_WHEEL:
        g[E_LIFTOFF] = aux[A_P_ML] + aux[A_P_MR]
        g[E_NOSE_DOWN] = aux[A_PITCH] - p[P_PITCH_GROUND]
        g[E_TAIL_STRIKE] = p[P_PITCH_TAIL] - aux[A_PITCH]
    if phase != PHASE_AIRBORNE:
        g[E_EXCURSION] = 0.5 * (p[P_RWY_WIDTH] - p[P_B_W]) - abs(x[X_Y])
        g[E_OVERRUN] = p[P_RWY_LENGTH] - x[X_X]
    else:
        if p[P_ON_GEAR] > 0.5:
            g[E_RECONTACT] = H + p[P_H_RECONTACT_TOL]
        if d[D_GEAR_DOWN] > 0.5:
            g[E_GEAR_UP] = p[P_H_RETRACT] - H
    g[E_SAFE_H] = p[P_H_STOP] - H
    if d[D_WIND_ON] < 0.5:
        g[E_WIND_ON] = p[P_CROSSWIND_ONSET_H] - H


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


@njit
def apply_event(j, x, d, p):
    """Carry out event j on the state; returns the run status (S_RUNNING or the event)."""
    if j == E_NOSE_LIFT:
        d[D_PHASE] = PHASE_TWO_WHEEL
    elif j == E_LIFTOFF:
        d[D_PHASE] = PHASE_AIRBORNE
    elif j == E_NOSE_DOWN:
        # the nose wheel takes the pitch rate out: back on the three-wheel attitude, wings level
        d[D_PHASE] = PHASE_THREE_WHEEL
        pitch0 = p[P_PITCH_GROUND]
        psi, _, _ = euler_from_dcm(dcm_bg(x[X_Q0], x[X_Q1], x[X_Q2], x[X_Q3]))
        q = quat_from_euler(psi, pitch0, 0.0)
        x[X_Q0], x[X_Q1], x[X_Q2], x[X_Q3] = q[0], q[1], q[2], q[3]
        x[X_WZ] = 0.0
        x[X_WX] = math.tan(pitch0) * x[X_WY]
    elif j == E_GEAR_UP:
        d[D_GEAR_DOWN] = 0.0
    elif j == E_WIND_ON:
        d[D_WIND_ON] = 1.0
    for k in TERMINAL_EVENTS:
        if j == k:
            return j
    return S_RUNNING

