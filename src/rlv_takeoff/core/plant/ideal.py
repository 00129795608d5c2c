"""The ideal-attitude mode in one place (guidance-only runs, the paper's Fig. 9-10 and 13):
the body sits at the commanded alpha and beta, its rotational states are not integrated, the
nose wheel leaves the runway when the command asks for more than the ground attitude, and the
elevator is algebraic (the trim the controller computes acts at once, within its limits)."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import Cmd, Disc, Par, Phase, State
from rlv_takeoff.core.plant.frames import dcm_bg, dcm_flying, dcm_from_euler, euler_from_dcm

ROTATION_TOL = 1e-6  # rad: an alpha command this far above the ground attitude rotates


@njit
def active(p):
    """Whether the run flies the ideal attitude."""
    return p[Par.ideal_attitude] != 0


@njit
def attitude(x, u, d, p, ax, ay, az, gx, gz):
    """C_bg: airborne, at (alpha_cmd, beta_cmd) to the air velocity (ax, ay, az) [m/s], wings
    level in the velocity frame; on the runway, wings level at max(ground attitude,
    alpha_cmd) with the nose beta_cmd to the left of the ground track (gx, gz) [m/s]."""
    Vh = math.sqrt(ax * ax + az * az)
    if d[Disc.phase] == Phase.AIRBORNE and Vh > 0.0:
        return dcm_flying(
            u[Cmd.alpha_cmd], u[Cmd.beta_cmd], math.atan2(ay, Vh), math.atan2(-az, ax)
        )
    if gx * gx + gz * gz > 0.0:
        psi = math.atan2(-gz, gx) + u[Cmd.beta_cmd]
    else:
        psi, _, _ = euler_from_dcm(dcm_bg(x[State.q0], x[State.q1], x[State.q2], x[State.q3]))
    pitch = p[Par.pitch_ground]
    if d[Disc.phase] != Phase.THREE_WHEEL:
        pitch = max(pitch, u[Cmd.alpha_cmd])
    return dcm_from_euler(psi, pitch, 0.0)


@njit
def elevator(x, u, p):
    """The elevator deflection acting [rad]: the actuator's, or in this mode the command
    clipped to the elevator's limit."""
    if p[Par.ideal_attitude] != 0:
        return min(p[Par.de_max], max(-p[Par.de_max], u[Cmd.delta_e_cmd]))
    return x[State.delta_e]


@njit
def freeze(xdot):
    """The rows of dx/dt this mode does not integrate: body rates, attitude, elevator."""
    xdot[State.omega_x], xdot[State.omega_y], xdot[State.omega_z] = 0.0, 0.0, 0.0
    xdot[State.q0], xdot[State.q1], xdot[State.q2], xdot[State.q3] = 0.0, 0.0, 0.0, 0.0
    xdot[State.delta_e] = 0.0


@njit
def nose_lifts(u, d, p):
    """Whether the nose wheel leaves the runway now: on three wheels, with an alpha command
    above the ground attitude (the attitude loop is assumed able to do it)."""
    return (
        p[Par.ideal_attitude] != 0
        and d[Disc.phase] == Phase.THREE_WHEEL
        and u[Cmd.alpha_cmd] > p[Par.pitch_ground] + ROTATION_TOL
    )
