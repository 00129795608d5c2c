"""The control laws of a run, called every control period by the loop: open-loop schedules,
the nominal-trajectory program (docs/model.md §6), or the paper's closed loop (TLC guidance every
guid_period, MPC/IMPC pitch control every control period) or its baseline laws in its place
(LQR or PID pitch, PID or LQR lateral: ``feedback``).

The run's own built-in pitch and lateral laws come in as functions (``gnc.laws``, in
``user[10]`` and ``user[11]``), the user's through their door (``gnc.user``)."""

import math
import warnings

from numba import types
from numba.core.errors import NumbaExperimentalFeatureWarning

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.gnc.allocation import allocate
from rlv_takeoff.core.gnc.guidance import (
    anchor_at_liftoff,
    lateral_pid_step,
    nominal_at,
    nominal_clocks,
    nominal_feedforward,
    program_time,
    start_rotation,
    tlc_commands,
    tlc_step,
)
from rlv_takeoff.core.gnc.laws import LATERAL, PITCH
from rlv_takeoff.core.gnc.mpc import elevator_for, modelled_moments, update_K_F
from rlv_takeoff.core.gnc.openloop import open_loop_commands
from rlv_takeoff.core.gnc.user import LAW, user_lateral, user_pitch
from rlv_takeoff.core.layout import (
    Aux,
    Cmd,
    Ctl,
    Decision,
    Disc,
    Lateral,
    Mode,
    Nom,
    Par,
    Phase,
    Pitch,
    State,
    Tel,
)
from rlv_takeoff.core.plant.ideal import ROTATION_TOL, active, elevator
from rlv_takeoff.core.plant.propulsion import engines

_F, _V = types.float64, types.float64[::1]
# the laws and their arrays as the loop hands them over (``sim.loop._parts``): the user's pitch
# and lateral law, their signals, references, commands out, memories and generator, the
# commands given in place of the laws' and whether any is, the run's built-in laws
_BUILTIN = (types.FunctionType(PITCH), types.FunctionType(LATERAL))
with warnings.catch_warnings():  # numba calls a tuple of function types "experimental"
    warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
    USER = types.Tuple(
        (LAW, LAW, _V, _V, _V, _V, _V, types.uint64[::1], _V, types.boolean, *_BUILTIN)
    )
# controller(t, tick, liftoff_now, x, aux, d, p, tab, c, tel, u, user): the loop calls it
# through a function argument of this signature, so it is compiled once
CONTROLLER = types.void(
    _F, types.int64, types.boolean, _V, _V, types.int64[::1], _V, _V, _V, _V, _V, USER
)


@njit
def _nominal_program(t, aux, p, c):
    """alpha_cmd of the nominal design: ground attitude until V_R, then the pitch rises at the
    rotation rate to the climb pitch and stays there (alpha = pitch - theta)."""
    start_rotation(t, aux[Aux.V_air], p, c)
    pitch = p[Par.pitch_ground]
    if c[Ctl.t_rotation] >= 0.0:
        pitch = min(p[Par.pitch_climb], pitch + p[Par.rotation_rate] * (t - c[Ctl.t_rotation]))
    return pitch - aux[Aux.theta]


@njit
def _known_thrust_moment(decision, throttle, t_fail, p):
    """The yaw moment of the thrust as the controllers know it: an engine failure is known once
    it is recognised (its ``decision`` taken), and its moment is then modelled (nominal
    thrust). Scalars but p: it runs every tick (``eom._fault``)."""
    if decision == Decision.NONE:
        return 0.0
    return engines(p, throttle, t_fail, 1.0)[1]


@njit
def _pitch_references(alpha_cmd, throttle_cmd, tau, tab, p):
    """(alpha_cmd, throttle_cmd, tau, alpha_nom, alpha_nom_rate, delta_e_nom) a user pitch law
    reads: the nominal's feed-forward at program time tau (``nominal_feedforward``)."""
    alpha_nom, alpha_rate, delta_e_nom = nominal_feedforward(tab, p, tau)
    return alpha_cmd, throttle_cmd, tau, alpha_nom, alpha_rate, delta_e_nom


@njit
def _lateral(t, guidance_now, x, aux, d, p, tab, c, tel, u, airborne, user):
    """Lateral guidance every guidance period, the lateral law (MPC, PID, LQR or the user's)
    and the allocation every control tick (a user law may command the surfaces itself); a
    failed engine's moment is known to the allocation once ``Disc.decision`` is taken."""
    if guidance_now:
        lateral_pid_step(x[State.Y], x[State.v_zg], aux, p, c, tel, airborne)
    u[Cmd.beta_cmd] = c[Ctl.beta_cmd]
    if active(p):
        return
    alpha = aux[Aux.alpha]
    gamma_V_dot = x[State.omega_x] * math.cos(alpha) - x[State.omega_y] * math.sin(alpha)
    # on the runway the tyres steer by the sideslip against the ground track, in the air the
    # aerodynamic sideslip is what the side force and the weathervane act on; until the
    # lateral guidance starts the yaw channel holds the runway heading (the ground sideslip of
    # a vehicle barely rolling means nothing)
    if airborne:
        y, y_dot, y_cmd = aux[Aux.beta], aux[Aux.beta_dot], c[Ctl.beta_cmd]
    elif c[Ctl.lat_on] != 0:
        y, y_dot, y_cmd = aux[Aux.beta_g], aux[Aux.beta_g_dot], c[Ctl.beta_cmd]
    else:
        y, y_dot, y_cmd = aux[Aux.yaw], x[State.omega_y] / math.cos(aux[Aux.pitch]), 0.0
    known = _known_thrust_moment(d[Disc.decision], x[State.throttle], x[State.t_fail], p)
    law = int(p[Par.lat_ctrl])
    if law == Lateral.USER:
        channel = (y, y_dot, y_cmd, gamma_V_dot)
        phase = d[Disc.phase]
        surfaces, a, b, nw = user_lateral(t, x, aux, phase, channel, known, tab, p, c, tel, user)
        if surfaces:
            u[Cmd.delta_r_cmd], u[Cmd.delta_a_cmd], u[Cmd.delta_nw_cmd] = a, b, nw
            return
        acc_yaw, acc_roll = a, b
    else:
        acc_yaw, acc_roll = user[11](y_cmd, y, y_dot, x, aux, gamma_V_dot, airborne, tab, p, c)
    (
        u[Cmd.delta_nw_cmd],
        u[Cmd.delta_r_cmd],
        u[Cmd.delta_a_cmd],
        tel[Tel.k_l],
        tel[Tel.M_yc],
        tel[Tel.M_xc],
    ) = allocate(acc_yaw, acc_roll, x, aux, p, airborne, known)


@njit
def _guidance_tick(tick, p):
    """Whether control tick ``tick`` is a guidance tick (every guid_period)."""
    return tick % max(1, int(p[Par.guid_period] / p[Par.control_period] + 0.5)) == 0


@njit
def _rejected(t, tick, x, aux, d, p, tab, c, tel, u, mode, user):
    """A rejected takeoff (FAR 25.109): engines to idle, the attitude held on the nose wheel
    (alpha commanded to the ground attitude, the elevator left where it was), and the lateral
    laws keep the vehicle on the centreline while it brakes, down to the speed where they
    started (below it the wheel is held straight: a steered tyre at walking pace only turns
    the vehicle on the spot)."""
    u[Cmd.throttle_cmd] = p[Par.throttle_idle]
    u[Cmd.alpha_cmd] = p[Par.pitch_ground] - aux[Aux.theta]
    if mode == Mode.CLOSED_LOOP and aux[Aux.V] >= p[Par.lat_V_on]:
        _lateral(t, _guidance_tick(tick, p), x, aux, d, p, tab, c, tel, u, False, user)
    else:
        u[Cmd.delta_nw_cmd], u[Cmd.delta_r_cmd], u[Cmd.delta_a_cmd] = 0.0, 0.0, 0.0


@njit
def controller(t, tick, liftoff_now, x, aux, d, p, tab, c, tel, u, user):
    """The control laws of one tick: open-loop schedules, the nominal program, or TLC guidance
    with MPC/IMPC (or LQR, PID) pitch and lateral MPC (or PID, LQR) control.

    Parameters
    ----------
    t : float
        Time [s].
    tick : int
        Control tick number (guidance runs every guid_period / control_period ticks).
    liftoff_now : bool
        A tick off the grid at the lift-off event: forces a guidance update (docs/model.md
        §7) and skips the K_F sample across it.
    x, aux, d, p, tab : arrays
        State, the auxiliary outputs at ``x``, discrete state, parameters, tables.
    c : float64 array (len(Ctl),)
        The controllers' state, updated.
    tel : float64 array (len(Tel),)
        Their telemetry, updated.
    u : float64 array (len(Cmd),)
        Filled with the commands of the tick.
    user : tuple
        The user laws and their arrays (``sim.loop``): (pitch law, lateral law, signals,
        references, commands out, pitch memory, lateral memory, generator, ...).
    """
    mode = int(p[Par.mode])
    if mode == Mode.OPEN_LOOP:
        open_loop_commands(t, x, aux, p, tab, c, u)
        return
    u[Cmd.delta_r_cmd], u[Cmd.delta_a_cmd], u[Cmd.delta_nw_cmd], u[Cmd.beta_cmd] = (
        0.0,
        0.0,
        0.0,
        0.0,
    )
    phase = d[Disc.phase]
    airborne = phase == Phase.AIRBORNE
    if d[Disc.decision] == Decision.STOP:
        _rejected(t, tick, x, aux, d, p, tab, c, tel, u, mode, user)
        return
    if mode == Mode.NOMINAL_PROGRAM:
        alpha_cmd = _nominal_program(t, aux, p, c)
        u[Cmd.throttle_cmd] = p[Par.nom_throttle]
        tau_att = t
    else:
        start_rotation(t, aux[Aux.V_air], p, c)
        if liftoff_now:
            anchor_at_liftoff(t, aux[Aux.V], tab, c, p)
        guidance_now = _guidance_tick(tick, p) or liftoff_now
        _lateral(t, guidance_now, x, aux, d, p, tab, c, tel, u, airborne, user)
        if guidance_now:
            tlc_step(t, x, aux[Aux.V], d, p, tab, c, tel)
        alpha_cmd, u[Cmd.throttle_cmd] = tlc_commands(t, d, p, tab, c, tel)
        _, _, tau_att = nominal_clocks(t, c, p, airborne)
    u[Cmd.alpha_cmd] = alpha_cmd
    if liftoff_now:  # off the control grid: no K_F sample across it
        M_F0, E, G = modelled_moments(x, aux, d, p)
        c[Ctl.prev_ok] = 0.0
    else:
        M_F0, E, G = update_K_F(x, aux, d, p, c, elevator(x, u, p))
    # on the runway the pitch loop starts with the rotation; before it the nose wheel holds
    # the attitude and the elevator stays at its nominal setting
    rotating = phase != Phase.THREE_WHEEL or alpha_cmd > p[Par.pitch_ground] + ROTATION_TOL
    if not rotating:
        de = 0.0 if mode == Mode.NOMINAL_PROGRAM else nominal_at(tab, p, Nom.delta_e, tau_att)
    elif active(p):
        de = elevator_for(0.0, 1.0, M_F0, E, G, p)  # trim: the attitude is given
    else:
        tau = program_time(tau_att, airborne, p)  # no preview of the late rise
        law = int(p[Par.pitch_ctrl])
        if law == Pitch.USER:
            refs = _pitch_references(alpha_cmd, u[Cmd.throttle_cmd], tau, tab, p)
            de = user_pitch(t, x, aux, phase, refs, (M_F0, E, G), tab, p, c, tel, user)
        else:
            de = user[10](alpha_cmd, x, aux, phase, M_F0, E, G, u, tab, p, c, tel, tau)
    u[Cmd.delta_e_cmd] = de
