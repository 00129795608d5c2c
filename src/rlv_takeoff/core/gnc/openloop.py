"""Open-loop control: piecewise-linear schedules for throttle (vs time) and elevator (vs time or
speed), and a pitch-hold PID that takes over the elevator once the pitch reaches its engage
angle. Enough for a takeoff without the paper's guidance and control."""

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.gnc.tables import table_at
from rlv_takeoff.core.layout import Aux, Cmd, Ctl, Par, State


@njit
def open_loop_commands(t, x, aux, p, tab, c, u):
    """Fill the command vector u at time t; c is the pitch-hold memory (engaged, integral)."""
    u[Cmd.throttle_cmd] = table_at(tab, p[Par.thr_off], p[Par.thr_n], 1, t)
    s = aux[Aux.V] if p[Par.elev_by_speed] != 0 else t
    de = table_at(tab, p[Par.elev_off], p[Par.elev_n], 1, s)
    if p[Par.hold_on] != 0:
        e = aux[Aux.pitch] - p[Par.hold_target]
        kp, kd = p[Par.hold_kp], p[Par.hold_kd]
        if c[Ctl.hold_engaged] == 0 and aux[Aux.pitch] >= p[Par.hold_engage]:
            c[Ctl.hold_engaged] = 1.0
            c[Ctl.hold_integral] = de - kp * e - kd * x[State.omega_z]  # bumpless transfer
        if c[Ctl.hold_engaged] != 0:
            lim = p[Par.de_max]
            c[Ctl.hold_integral] = min(
                lim, max(-lim, c[Ctl.hold_integral] + p[Par.hold_ki] * e * p[Par.control_period])
            )
            # a negative delta_e pitches the nose up: pitch below target -> more negative
            de = c[Ctl.hold_integral] + kp * e + kd * x[State.omega_z]
    u[Cmd.delta_e_cmd] = de
    u[Cmd.delta_r_cmd] = 0.0
    u[Cmd.delta_a_cmd] = 0.0
    u[Cmd.delta_nw_cmd] = 0.0
