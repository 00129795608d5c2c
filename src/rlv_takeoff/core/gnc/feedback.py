"""The baseline laws beside the paper's (docs/controllers.md): LQR and PID pitch control and
PID and LQR lateral control, state feedback u = -K z with gains interpolated in the airspeed
from the tables the shell designs on the nominal (``rlv_takeoff.design.baseline_gains``).

They act on the references the MPC laws use, so the guidance is the same: the pitch laws on
alpha_c of the guidance, with the nominal elevator and the nominal alpha rate as
feed-forward; the lateral laws on the sideslip command of the lateral guidance, giving the
(yaw, roll) accelerations the allocation turns into nose wheel, rudder and aileron.
"""

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.gnc.guidance import nominal_feedforward
from rlv_takeoff.core.gnc.mpc import stability_to_body
from rlv_takeoff.core.gnc.tables import table_at as gain  # a gain of a gain table
from rlv_takeoff.core.layout import Aux, Ctl, Par, State

SATURATION_TOL = 1e-9  # rad: an actuator this close to its limit is saturated


@njit
def _pitch_terms(alpha_cmd, x, aux, airborne, tab, p, tau):
    """(k_1, k_2, k_3, delta_ff, delta_ff - k_1 e - k_2 e') of the baseline pitch laws at
    nominal program time ``tau``: e = alpha - alpha_c, e' = alpha' - alpha_nom'(tau) with
    alpha' = omega_z - theta' (the rate the MPC predicts with), delta_ff = delta_e,nom(tau).
    On two wheels theta' = 0 and e is the pitch error, the linearisation's state there."""
    if airborne:
        off, n = p[Par.sched_pa_off], p[Par.sched_pa_n]
    else:
        off, n = p[Par.sched_pg_off], p[Par.sched_pg_n]
    V = aux[Aux.V_air]
    k1, k2, k3 = gain(tab, off, n, 1, V), gain(tab, off, n, 2, V), gain(tab, off, n, 3, V)
    _, alpha_rate, de_ff = nominal_feedforward(tab, p, tau)
    e = aux[Aux.alpha] - alpha_cmd
    e_dot = x[State.omega_z] - aux[Aux.theta_dot] - alpha_rate
    return k1, k2, k3, de_ff, de_ff - k1 * e - k2 * e_dot, e


@njit
def pitch_lqr(alpha_cmd, x, aux, airborne, tab, p, c, tau):
    """Elevator command [rad] of the LQR pitch law (``_pitch_terms``): delta = delta_ff -
    k_1 e - k_2 e' - k_3 (delta_e - delta_ff), delta_e the elevator."""
    _, _, k3, de_ff, base, _ = _pitch_terms(alpha_cmd, x, aux, airborne, tab, p, tau)
    return base - k3 * (x[State.delta_e] - de_ff)


@njit
def pitch_pid(alpha_cmd, x, aux, airborne, tab, p, c, tau):
    """Elevator command [rad] of the PID pitch law (``_pitch_terms``): delta = delta_ff -
    k_1 e - k_2 e' + I, I' = -k_3 e, integrated only while it does not drive a command past
    the elevator's limit further out (conditional integration); I is the integral term
    itself, so a change of gains does not bump it."""
    _, _, k3, _, base, e = _pitch_terms(alpha_cmd, x, aux, airborne, tab, p, tau)
    step = -k3 * e * p[Par.control_period]
    lim = p[Par.de_max]
    de = base + c[Ctl.pitch_int] + step
    if not ((de > lim and step > 0.0) or (de < -lim and step < 0.0)):
        c[Ctl.pitch_int] += step
    return base + c[Ctl.pitch_int]


@njit
def _saturated(x, p):
    """Whether a yaw effector sits at its limit: the rudder, or the nose wheel."""
    return (
        abs(x[State.delta_r]) >= p[Par.dr_max] - SATURATION_TOL
        or abs(x[State.delta_nw]) >= p[Par.dnw_max] - SATURATION_TOL
    )


@njit
def _lateral_table(aux, airborne, p):
    """(offset, breakpoints, airspeed) of the baseline lateral law's gain table."""
    if airborne:
        return p[Par.sched_la_off], p[Par.sched_la_n], aux[Aux.V_air]
    return p[Par.sched_lg_off], p[Par.sched_lg_n], aux[Aux.V_air]


@njit
def lateral_pid(y_cmd, y, y_dot, x, aux, gamma_V_dot, airborne, tab, p, c):
    """(yaw, roll) angular accelerations [rad/s^2] of the PID lateral law, for the allocation;
    y is the yaw channel's measured angle (``control._lateral``: the sideslip, the ground
    sideslip or the heading), y_dot its rate. In the stability axes of the MPC (33):
    v1 = -k_p e - k_d y' + I with e = y - y_c and I' = -k_i e (frozen while the rudder or the
    nose wheel is at its limit), airborne the roll PD v2 = -k_pr (gamma_V + K_beta beta) -
    k_dr gamma_V'; rotated to body axes as the MPC's."""
    off, n, V = _lateral_table(aux, airborne, p)
    e = y - y_cmd
    kp, kd, ki = gain(tab, off, n, 1, V), gain(tab, off, n, 2, V), gain(tab, off, n, 3, V)
    if not _saturated(x, p):
        c[Ctl.lat_int] -= ki * e * p[Par.control_period]
    v1 = -kp * e - kd * y_dot + c[Ctl.lat_int]
    if not airborne:
        return v1, 0.0
    kpr, kdr = gain(tab, off, n, 4, V), gain(tab, off, n, 5, V)
    v2 = -kpr * (aux[Aux.gamma_V] + p[Par.K_beta] * aux[Aux.beta]) - kdr * gamma_V_dot
    return stability_to_body(v1, v2, aux[Aux.alpha])


@njit
def lateral_lqr(y_cmd, y, y_dot, x, aux, gamma_V_dot, airborne, tab, p, c):
    """(yaw, roll) angular accelerations [rad/s^2] of the LQR lateral law (arguments as
    ``lateral_pid``), in body axes: on the runway a_y = -k_1 e - k_2 omega_y, airborne
    [a_y, a_x] = -K [e, roll, omega_x, omega_y] (K 2 x 4, row-major in the table)."""
    off, n, V = _lateral_table(aux, airborne, p)
    e = y - y_cmd
    if not airborne:
        return -gain(tab, off, n, 1, V) * e - gain(tab, off, n, 2, V) * x[State.omega_y], 0.0
    z = (e, aux[Aux.roll], x[State.omega_x], x[State.omega_y])
    acc_yaw, acc_roll = 0.0, 0.0
    for j in range(4):
        acc_yaw -= gain(tab, off, n, 1 + j, V) * z[j]
        acc_roll -= gain(tab, off, n, 5 + j, V) * z[j]
    return acc_yaw, acc_roll
