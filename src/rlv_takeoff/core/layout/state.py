"""The arrays the loop carries, but the parameters and the log: the integrated state x, the inputs
u, the turbulence filters, the discrete state, the nominal table, the auxiliary outputs, the
controller memory and telemetry, the sensors, and the events with the run statuses."""

from enum import IntEnum

import numpy as np

from rlv_takeoff.core.layout.table import Table


# --- integrated state x -------------------------------------------------------------------
class State(Table):
    """Earth-frame position and ground velocity, attitude quaternion (earth -> body, Hamilton),
    body rates, mass, actuator and engine states: non-singular at V = 0 and any attitude."""

    X = "m", "x_g, downrange position"
    H = "m", "y_g, height of the CG above its rest height"
    Y = "m", "z_g, lateral offset, positive right"
    v_xg = "m/s", "ground velocity along x_g"
    v_yg = "m/s", "ground velocity along y_g (dH/dt)"
    v_zg = "m/s", "ground velocity along z_g (dY/dt)"
    q0 = "-", "attitude quaternion, scalar part"
    q1 = "-", "attitude quaternion"
    q2 = "-", "attitude quaternion"
    q3 = "-", "attitude quaternion"
    omega_x = "rad/s", "body roll rate"
    omega_y = "rad/s", "body yaw rate"
    omega_z = "rad/s", "body pitch rate"
    m = "kg", "mass"
    delta_e = "rad", "elevator deflection"
    delta_r = "rad", "rudder deflection"
    delta_a = "rad", "aileron deflection"
    delta_nw = "rad", "nose-wheel steering angle"
    throttle = "-", "engine setting"
    t_fail = "s", "time since an engine failed (0 before)"


# --- inputs u (held over a step) -------------------------------------------------------------
class Cmd(Table):
    """Inputs held over a step: the commands of a control period (the ideal-attitude mode flies
    alpha_cmd, beta_cmd) and the turbulence of an integration step (docs/disturbances.md)."""

    delta_e_cmd = "rad", "elevator command"
    delta_r_cmd = "rad", "rudder command"
    delta_a_cmd = "rad", "aileron command"
    delta_nw_cmd = "rad", "nose-wheel command"
    throttle_cmd = "-", "throttle command"
    alpha_cmd = "rad", "angle-of-attack command of the guidance"
    beta_cmd = "rad", "sideslip command of the lateral guidance"
    u_g = "m/s", "turbulence along x_g (positive downrange)"
    v_g = "m/s", "turbulence along z_g (positive blowing to the right)"
    w_g = "m/s", "vertical turbulence (positive up)"
    p_g = "rad/s", "turbulence roll rate (as omega_x: right wing down)"
    q_g = "rad/s", "turbulence pitch rate (as omega_z: nose up)"
    r_g = "rad/s", "turbulence yaw rate (MIL-F-8785C's: nose right, as -omega_y)"


# --- turbulence filters ------------------------------------------------------------------------
class Turb(Table):
    """Unit-variance states of the Dryden forming filters (``core.turbulence``); a row of the
    turbulence table holds one standard normal per state, for the step it drives."""

    z_u = "-", "u_g: first-order filter"
    z_v1 = "-", "v_g: second-order filter, first state"
    z_v2 = "-", "v_g: second-order filter, second state"
    z_r = "-", "r_g: lag of the filtered derivative of v_g"
    z_w1 = "-", "w_g: second-order filter, first state"
    z_w2 = "-", "w_g: second-order filter, second state"
    z_q = "-", "q_g: lag of the filtered derivative of w_g"
    z_p = "-", "p_g: first-order filter"


# --- discrete state d (integers) -----------------------------------------------------------
class Disc(Table):
    """The discrete state of a run, an integer array."""

    phase = "-", "contact phase (``Phase``)"
    gear_down = "-", "1 while the landing gear is down"
    wind_on = "-", "1 once the crosswind blows"
    engine_failed = "-", "1 once an engine has failed"
    past_V1 = "-", "1 once the airspeed has reached the decision speed V1"
    decision = "-", "what follows a recognised engine failure (``Decision``)"
    at_rest = "-", "1 once a rejected takeoff has stopped"
    faults_on = "-", "the surface faults acting, one bit per ``ACTUATORS`` entry"


class Decision(IntEnum):
    """The decision of an engine failure, taken once it is recognised (``Disc.decision``)."""

    NONE = 0
    GO = 1
    STOP = 2


class Phase(IntEnum):
    """Contact phases; the values are what the log's ``phase`` column holds."""

    AIRBORNE = 1
    TWO_WHEEL = 2
    THREE_WHEEL = 3


class Nom(Table):
    """Columns of the nominal table, each nom_n long, sampled every nom_dt from t = 0."""

    V = "m/s", "speed"
    theta = "rad", "flight-path angle"
    H = "m", "height"
    H_dot = "m/s", "climb rate"
    alpha = "rad", "angle of attack"
    pitch = "rad", "pitch"
    delta_e = "rad", "trim elevator"
    throttle = "-", "throttle"
    m = "kg", "mass"


# --- auxiliary outputs of the derivative function ------------------------------------------
class Aux(Table):
    """What ``derivatives`` computes beside dx/dt, for events, control and the log."""

    V = "m/s", "ground speed"
    theta = "rad", "flight-path angle"
    psi_V = "rad", "heading of the ground velocity, positive left"
    alpha = "rad", "angle of attack"
    beta = "rad", "sideslip"
    gamma_V = "rad", "velocity bank"
    V_air = "m/s", "airspeed"
    q_bar = "Pa", "dynamic pressure"
    pitch = "rad", "pitch angle"
    yaw = "rad", "yaw angle, positive left"
    roll = "rad", "roll angle, positive right wing down"
    L = "N", "lift"
    D = "N", "drag"
    Z = "N", "side force"
    T = "N", "thrust"
    P_n = "N", "nose-gear load"
    P_ml = "N", "left main-gear load"
    P_mr = "N", "right main-gear load"
    Q_friction = "N", "rolling friction"
    F_side = "N", "tyre side force"
    k_ge = "-", "true ground-effect factor"
    wind_x = "m/s", "wind along the runway acting (x_g: negative is a headwind)"
    wind_y = "m/s", "vertical wind acting (y_g: positive up)"
    wind_z = "m/s", "crosswind acting (z_g: positive blowing to the right)"
    M_x_aero = "N m", "aerodynamic roll moment"
    M_y_aero = "N m", "aerodynamic yaw moment"
    M_z_aero = "N m", "aerodynamic pitch moment"
    theta_dot = "rad/s", "flight-path angle rate"
    rho = "kg/m^3", "air density"
    beta_dot = "rad/s", "sideslip rate"
    beta_g = "rad", "sideslip against the ground track"
    beta_g_dot = "rad/s", "its rate"
    tail_clearance = "m", "height of the tail point above the runway"


# --- controller memory -------------------------------------------------------------------------
class Ctl(Table):
    """What the control laws keep from one tick to the next (integrators, held corrections,
    estimates, latches): the controllers' persistent state. The array can be longer: the
    constrained MPC keeps its buffers and working set after these (``mpc.controller_memory``)."""

    hold_engaged = "-", "1 once the pitch hold has engaged"
    hold_integral = "rad s", "pitch hold integral"
    int_dV = "m", "integral of the speed error"
    tau_H_shift = "s", "shift of the height clock: actual minus nominal lift-off time"
    tau_V_shift = "s", "shift of the speed clock: the nominal's speed equals ours at lift-off"
    alpha_late = "rad", "alpha above the program reached on the runway by a late lift-off"
    d_alpha = "rad", "TLC alpha correction"
    d_thr = "-", "TLC throttle correction"
    tlc_violation = "-", "1 once (22)-(23) failed"
    K_F = "-", "IMPC ground-effect estimate"
    prev_ok = "-", "1: the previous tick can give a K_F sample"
    prev_omega_z = "rad/s", "pitch rate at the previous tick"
    prev_MF = "N m", "modelled non-elevator moment at the previous tick"
    prev_uT = "N m", "modelled elevator moment at the previous tick"
    prev_phase = "-", "phase at the previous tick"
    qp_fallbacks = "-", "constrained MPC steps without an optimum, clipped instead (a count)"
    t_rotation = "s", "time the airspeed reached V_R: the rotation starts (-1: not yet)"
    int_dY = "m s", "integral of the lateral offset"
    lat_on = "-", "1 once the lateral guidance runs"
    beta_cmd = "rad", "sideslip command"
    pitch_int = "rad", "pitch PID: its integral term, as elevator"
    lat_int = "rad/s^2", "lateral PID: its integral term, as yaw acceleration"
    user_fail = "-", "a user law's failure: the ``Status`` it ends the run with (0: none)"


class Tel(Table):
    """What the control laws report for the log (and use within the tick that computes it):
    references, designed gains, moments demanded. No law reads it on a later tick; a value
    stays until its law next reports it."""

    V_ref = "m/s", "nominal speed"
    H_ref = "m", "nominal height"
    H_dot_ref = "m/s", "nominal climb rate"
    alpha_ref = "rad", "nominal alpha"
    omega_n_V = "rad/s", "speed-channel natural frequency"
    omega_n_H = "rad/s", "height-channel natural frequency"
    cond_B = "-", "cond(B_a)"
    M_yc = "N m", "yaw moment demanded"
    M_xc = "N m", "roll moment demanded"
    k_l = "-", "nose-wheel share of the yaw demand"
    beta_lo = "rad", "lower limit of the sideslip command"
    beta_hi = "rad", "upper limit of the sideslip command"
    K_a0 = "rad/m", "TLC gain, alpha per integral of dV"
    K_a1 = "rad s/m", "TLC gain, alpha per dV"
    K_a2 = "rad/m", "TLC gain, alpha per dH"
    K_a3 = "rad s/m", "TLC gain, alpha per dH'"
    K_t0 = "1/m", "TLC gain, throttle per integral of dV"
    K_t1 = "s/m", "TLC gain, throttle per dV"
    K_t2 = "1/m", "TLC gain, throttle per dH"
    K_t3 = "s/m", "TLC gain, throttle per dH'"
    qp_active = "-", "rows of the constrained MPC active at its optimum"


# --- sensors ----------------------------------------------------------------------------------
class Sens(Table):
    """The quantities the controllers measure (docs/disturbances.md, Sensors), each from its
    truth ``key`` (``x.member`` or ``aux.member``), SI and radians. The one list: the scenario's
    ``[sensors.NAME]`` tables, the packed coefficients and the log's ``NAME_meas_*`` columns
    are derived from it."""

    V = "m/s", "ground speed (inertial navigation)", "aux.V"
    V_air = "m/s", "airspeed (air data)", "aux.V_air"
    H = "m", "height", "x.H"
    H_dot = "m/s", "climb rate", "x.v_yg"
    Y = "m", "lateral offset", "x.Y"
    Y_dot = "m/s", "lateral velocity", "x.v_zg"
    alpha = "rad", "angle of attack (air data)", "aux.alpha"
    beta = "rad", "sideslip (air data)", "aux.beta"
    omega_x = "rad/s", "roll rate (gyro)", "x.omega_x"
    omega_y = "rad/s", "yaw rate (gyro)", "x.omega_y"
    omega_z = "rad/s", "pitch rate (gyro)", "x.omega_z"
    yaw = "rad", "yaw angle, positive left", "aux.yaw"


# the unit a channel is shown in (log, configuration) and its name suffix, by its SI unit
SHOWN = {"m": ("m", "m"), "m/s": ("m/s", "mps"), "rad": ("deg", "deg"), "rad/s": ("deg/s", "deg_s")}


class SensCoef(Table):
    """Columns of a sensed channel's packed coefficients (a row per ``Sens`` member, in its
    unit), discretised at the control period T_s by ``config.pack``."""

    noise_sd = "(channel)", "white noise of a sample, N / sqrt(T_s)"
    bias_sd = "(channel)", "Gauss-Markov bias standard deviation sigma_b"
    bias_phi = "-", "bias decay over a sample, exp(-T_s / tau)"
    bias_drive = "(channel)", "bias driving noise, sigma_b sqrt(1 - exp(-2 T_s / tau))"
    lag = "-", "latency in control periods (rounded to the nearest)"


class SensMem(Table):
    """Rows of the sensors' memory, a column per ``Sens`` channel; the latency buffer of past
    truth at the ticks follows them (``sens_lag_max`` + 1 rows, used as a ring)."""

    bias = "(channel)", "Gauss-Markov bias at the last tick"
    error = "(channel)", "bias plus white noise at the last tick"
    delayed = "(channel)", "truth of a latency before the last tick"


N_S, N_SC, N_SM = len(Sens), len(SensCoef), len(SensMem)
X_AUX = {"x": State, "aux": Aux}  # the arrays a key ``x.member`` or ``aux.member`` names


def x_aux_index(table: type[Table]) -> np.ndarray:
    """Where the loop reads each member of ``table`` by its key ``x.member`` or
    ``aux.member``: (0 for x or 1 for aux, index), a row per member."""
    rows = []
    for member in table:
        array, name = str(member.key).split(".")
        rows.append((tuple(X_AUX).index(array), X_AUX[array][name]))
    return np.array(rows, dtype=np.int64)


# --- events and run statuses -----------------------------------------------------------------
class Ev(IntEnum):
    """Events: g >= 0 is the normal side; an event fires when g crosses to < 0 in a step."""

    nose_wheel_liftoff = 0
    liftoff = 1
    nose_wheel_touchdown = 2
    tail_strike = 3
    runway_excursion = 4
    runway_overrun = 5
    ground_contact_after_liftoff = 6
    safe_altitude = 7
    gear_retracted = 8
    crosswind_onset = 9
    engine_failure = 10
    V1 = 11
    recognition = 12
    stopped = 13


class Status(IntEnum):
    """How a run ended (``RUNNING`` while it goes on); the terminal events end it."""

    RUNNING = 0
    tail_strike = 1
    runway_excursion = 2
    runway_overrun = 3
    ground_contact_after_liftoff = 4
    safe_altitude = 5
    time_limit = 6
    non_finite_state = 7
    log_full = 8
    stopped = 9
    unknown_law = 10  # a pitch or lateral law code the core does not fly (gnc.control)
    user_law_failed = 11  # a user law returned a non-zero status (gnc.user)
    user_law_non_finite = 12  # a user law left a command unwritten or not finite
    user_law_error = 13  # a user law raised an exception (the shell's: the call ends)


# what a failed run's metrics say of its status (``failure_reason``), by the status's name;
# the nominal design's failures say the same
FAILURES = {
    "tail_strike": "tail strike",
    "runway_excursion": "runway excursion",
    "runway_overrun": "runway overrun",
    "ground_contact_after_liftoff": "hard ground contact after lift-off",
    "time_limit": "time limit before the safe altitude",
    "non_finite_state": "non-finite state",
    "log_full": "recorder full",
    "unknown_law": "a control law code the core does not fly (control.pitch or control.lateral)",
    "user_law_failed": "the user law returned a failure",
    "user_law_non_finite": "the user law gave a command that is not finite (or none)",
    "user_law_error": "the user law raised an exception",
}


class EvCol(Table):
    """Columns of an event record."""

    code = "-", "the event (``Ev``)"
    t = "s", "time"
    V = "m/s", "ground speed"
    V_air = "m/s", "airspeed"
    X = "m", "downrange position"
    Y = "m", "lateral offset"
    H = "m", "height"
    pitch = "rad", "pitch"
    yaw = "rad", "yaw, positive left"


N_X, N_U, N_TURB, N_D, N_NOM, N_A, N_C, N_T, N_E, N_EV_COL = (
    len(State),
    len(Cmd),
    len(Turb),
    len(Disc),
    len(Nom),
    len(Aux),
    len(Ctl),
    len(Tel),
    len(Ev),
    len(EvCol),
)
