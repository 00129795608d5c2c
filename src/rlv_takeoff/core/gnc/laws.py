"""The built-in pitch and lateral laws behind one signature per channel (``PITCH``,
``LATERAL``): the loop calls a run's own pitch and lateral law through a function argument, so
a run compiles the laws it flies and no other (the constrained MPC's QP only for ``cmpc``, the
baselines only for theirs), and a law is compiled once, not again inside every caller.

``PITCH_LAWS`` and ``LATERAL_LAWS`` map each ``Pitch`` and ``Lateral`` code to its function;
a code with no built-in law (``USER``: the user's law is called through its own door,
``gnc.user``) maps to ``no_pitch`` / ``no_lateral``, which command nothing."""

from typing import Any

from numba import types

from rlv_takeoff.core._jit import njit, njit_inline
from rlv_takeoff.core.gnc.feedback import lateral_lqr, lateral_pid, pitch_lqr, pitch_pid
from rlv_takeoff.core.gnc.mpc import (
    cmpc_elevator,
    elevator_for,
    lateral_mpc,
    mpc_acceleration,
    rate_limited,
)
from rlv_takeoff.core.layout import Aux, Ctl, Lateral, Par, Phase, Pitch, State

_F, _V, _I = types.float64, types.float64[::1], types.int64
# (alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau) -> elevator command [rad]
PITCH = _F(_F, _V, _V, _I, _F, _F, _F, _V, _V, _V, _V, _V, _F)
# (y_cmd, y, y_dot, x, aux, gamma_V_dot, airborne, tab, p, c) -> (yaw, roll) accelerations
LATERAL = types.UniTuple(_F, 2)(_F, _F, _F, _V, _V, _F, types.boolean, _V, _V, _V)


@njit_inline
def _mpc_move(K, alpha_cmd, x, aux, phase, M_F0, E, G, tab, p, tau):
    """The elevator of the unconstrained MPC (28)-(29) with moment gain K: the first move of
    the predicted acceleration, rate-limited once the nose is free (on three wheels the
    demand must grow: the nose holds the attitude)."""
    acc = mpc_acceleration(
        alpha_cmd, aux[Aux.alpha], x[State.omega_z], aux[Aux.theta_dot], tab, p, tau
    )
    if phase != Phase.THREE_WHEEL:
        acc = rate_limited(acc, x[State.omega_z], p)
    return elevator_for(acc, K, M_F0, E, G, p)


@njit
def pitch_mpc(alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau):
    """The paper's MPC (28)-(29) on the nominal moment model."""
    return _mpc_move(1.0, alpha_cmd, x, aux, phase, M_F0, E, G, tab, p, tau)


@njit
def pitch_impc(alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau):
    """The improved MPC: the MPC with the moment gain K_F estimated on line (30)-(31)."""
    return _mpc_move(c[Ctl.K_F], alpha_cmd, x, aux, phase, M_F0, E, G, tab, p, tau)


@njit
def pitch_cmpc(alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau):
    """The constrained MPC: the IMPC's prediction with the elevator's limits in a QP."""
    acc = mpc_acceleration(
        alpha_cmd, aux[Aux.alpha], x[State.omega_z], aux[Aux.theta_dot], tab, p, tau
    )
    free = phase != Phase.THREE_WHEEL
    return cmpc_elevator(
        acc, alpha_cmd, x, aux, M_F0, c[Ctl.K_F] * E + G, u, free, tab, p, c, tel, tau
    )


@njit
def pitch_lqr_law(alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau):
    """The baseline LQR pitch law (``feedback.pitch_lqr``)."""
    return pitch_lqr(alpha_cmd, x, aux, phase == Phase.AIRBORNE, tab, p, c, tau)


@njit
def pitch_pid_law(alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau):
    """The baseline PID pitch law (``feedback.pitch_pid``)."""
    return pitch_pid(alpha_cmd, x, aux, phase == Phase.AIRBORNE, tab, p, c, tau)


@njit
def no_pitch(alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau):
    """No built-in pitch law: the user's flies (or none, and ``known_laws`` ends the run)."""
    return 0.0


@njit
def lateral_mpc_law(y_cmd, y, y_dot, x, aux, gamma_V_dot, airborne, tab, p, c):
    """The paper's lateral MPC (``mpc.lateral_mpc``)."""
    return lateral_mpc(y_cmd, y, y_dot, aux[Aux.gamma_V], gamma_V_dot, aux[Aux.alpha], airborne, p)


@njit
def no_lateral(y_cmd, y, y_dot, x, aux, gamma_V_dot, airborne, tab, p, c):
    """No built-in lateral law: the user's flies (or none, and ``known_laws`` ends the run)."""
    return 0.0, 0.0


PITCH_LAWS: dict[int, Any] = {
    Pitch.MPC: pitch_mpc,
    Pitch.IMPC: pitch_impc,
    Pitch.CMPC: pitch_cmpc,
    Pitch.LQR: pitch_lqr_law,
    Pitch.PID: pitch_pid_law,
}
LATERAL_LAWS: dict[int, Any] = {
    Lateral.MPC: lateral_mpc_law,
    Lateral.PID: lateral_pid,
    Lateral.LQR: lateral_lqr,
}
# the codes a run may fly: a built-in law or the user's
_PITCH_CODES = (*PITCH_LAWS, Pitch.USER)
_LATERAL_CODES = (*LATERAL_LAWS, Lateral.USER)


@njit
def known_laws(p):
    """Whether the pitch and lateral codes of ``p`` are laws a run flies (``PITCH_LAWS``,
    ``LATERAL_LAWS`` or the user's): any other ends the run at its first row with status
    ``unknown_law`` (``loop.start``) rather than fly another law."""
    pitch, lateral = int(p[Par.pitch_ctrl]), int(p[Par.lat_ctrl])
    pitch_known = lateral_known = False
    for code in _PITCH_CODES:
        pitch_known = pitch_known or pitch == code
    for code in _LATERAL_CODES:
        lateral_known = lateral_known or lateral == code
    return pitch_known and lateral_known
