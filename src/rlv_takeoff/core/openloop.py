"""Open-loop control: piecewise-linear schedules for throttle (vs time) and elevator (vs time or
speed), and a pitch-hold PID that takes over the elevator once the pitch reaches its engage
angle. Enough for a takeoff without the paper's guidance and control."""

import numpy as np

from .._jit import njit
from .layout import (
    A_PITCH,
    A_V,
    C_HOLD_ENGAGED,
    C_HOLD_INTEGRAL,
    P_CONTROL_PERIOD,
    P_DE_MAX,
    P_ELEV_BY_SPEED,
    P_ELEV_N,
    P_ELEV_OFF,
    P_HOLD_ENGAGE,
    P_HOLD_KD,
    P_HOLD_KI,
    P_HOLD_KP,
    P_HOLD_ON,
    P_HOLD_TARGET,
    P_THR_N,
    P_THR_OFF,
    U_DA,
    U_DE,
    U_DNW,
    U_DR,
    U_THR,
    X_WZ,
)


@njit
def schedule(tab, off, n, s):
    """Piecewise-linear table stored as tab[off:off+n] (breakpoints), tab[off+n:off+2n]
    (values); held constant beyond its ends."""
    o, k = int(off), int(n)
    return np.interp(s, tab[o:o + k], tab[o + k:o + 2 * k])


@njit
def open_loop_commands(t, x, aux, p, tab, c, u):
    """Fill the command vector u at time t; c is the pitch-hold memory (engaged, integral)."""
    u[U_THR] = schedule(tab, p[P_THR_OFF], p[P_THR_N], t)
    s = aux[A_V] if p[P_ELEV_BY_SPEED] > 0.5 else t
    de = schedule(tab, p[P_ELEV_OFF], p[P_ELEV_N], s)
    if p[P_HOLD_ON] > 0.5:
        e = aux[A_PITCH] - p[P_HOLD_TARGET]
        kp, kd = p[P_HOLD_KP], p[P_HOLD_KD]
        if c[C_HOLD_ENGAGED] < 0.5 and aux[A_PITCH] >= p[P_HOLD_ENGAGE]:
            c[C_HOLD_ENGAGED] = 1.0
            c[C_HOLD_INTEGRAL] = de - kp * e - kd * x[X_WZ]  # bumpless transfer
        if c[C_HOLD_ENGAGED] > 0.5:
            lim = p[P_DE_MAX]
            c[C_HOLD_INTEGRAL] = min(lim, max(-lim, c[C_HOLD_INTEGRAL]
                                              + p[P_HOLD_KI] * e * p[P_CONTROL_PERIOD]))
            # a negative delta_e pitches the nose up: pitch below target -> more negative
            de = c[C_HOLD_INTEGRAL] + kp * e + kd * x[X_WZ]
    u[U_DE] = de
    u[U_DR] = 0.0
    u[U_DA] = 0.0
    u[U_DNW] = 0.0
