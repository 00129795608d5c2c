"""The log columns of a run (``Log``: name and scale from the SI/radian value) and the running
statistics folded from every log row (``Stat``), declared as a small key language."""

import math
from enum import IntEnum

import numpy as np

from rlv_takeoff.core.layout.params import Par
from rlv_takeoff.core.layout.state import SHOWN, Aux, Cmd, Ctl, Disc, Sens, State, Tel, x_aux_index
from rlv_takeoff.core.layout.table import Table

# --- log channels: (column name, scale from the SI/radian value in the log) -----------------
_DEG = 180.0 / math.pi


def _measured_columns() -> list[tuple[str, tuple[str, str, str]]]:
    """(name, (unit, doc, key)) of the log column of each sensed channel's measurement."""
    return [
        (
            f"{s.name}_meas_{SHOWN[s.unit][1]}",
            (SHOWN[s.unit][0], f"measured {s.doc.split(' (')[0]}", f"meas.{s.name}"),
        )
        for s in Sens
    ]


class Log(Table):
    """Log columns, each named with its unit and recorded from ``key``: ``array.member`` of
    the loop's arrays (``x``, ``u``, ``d``, ``aux``, ``c``, ``tel``, ``p``), the time ``t``,
    the ``elevator`` acting (``ideal.elevator``) or the thrust command. The log holds SI and
    radians; the shell multiplies a column in deg or deg/s by ``LOG_SCALE``."""

    t_s = "s", "time", "t"
    X_m = "m", "downrange position", "x.X"
    Y_m = "m", "lateral offset, positive right", "x.Y"
    H_m = "m", "height of the CG above its rest height", "x.H"
    H_dot_mps = "m/s", "climb rate", "x.v_yg"
    V_mps = "m/s", "ground speed", "aux.V"
    theta_deg = "deg", "flight-path angle", "aux.theta"
    psi_V_deg = "deg", "heading of the ground velocity, positive left", "aux.psi_V"
    alpha_deg = "deg", "angle of attack", "aux.alpha"
    beta_deg = "deg", "sideslip", "aux.beta"
    gamma_V_deg = "deg", "velocity bank", "aux.gamma_V"
    pitch_deg = "deg", "pitch", "aux.pitch"
    yaw_deg = "deg", "yaw, positive left", "aux.yaw"
    roll_deg = "deg", "roll, positive right wing down", "aux.roll"
    omega_x_deg_s = "deg/s", "body roll rate", "x.omega_x"
    omega_y_deg_s = "deg/s", "body yaw rate", "x.omega_y"
    omega_z_deg_s = "deg/s", "body pitch rate", "x.omega_z"
    mass_kg = "kg", "mass", "x.m"
    thrust_N = "N", "thrust", "aux.T"
    throttle = "-", "engine setting", "x.throttle"
    throttle_cmd = "-", "throttle command", "u.throttle_cmd"
    delta_e_deg = "deg", "elevator", "elevator"
    delta_r_deg = "deg", "rudder", "x.delta_r"
    delta_a_deg = "deg", "aileron", "x.delta_a"
    delta_nw_deg = "deg", "nose-wheel steering", "x.delta_nw"
    delta_e_cmd_deg = "deg", "elevator command", "u.delta_e_cmd"
    delta_r_cmd_deg = "deg", "rudder command", "u.delta_r_cmd"
    delta_a_cmd_deg = "deg", "aileron command", "u.delta_a_cmd"
    delta_nw_cmd_deg = "deg", "nose-wheel command", "u.delta_nw_cmd"
    P_n_N = "N", "nose-gear load", "aux.P_n"
    P_ml_N = "N", "left main-gear load", "aux.P_ml"
    P_mr_N = "N", "right main-gear load", "aux.P_mr"
    Q_friction_N = "N", "rolling friction", "aux.Q_friction"
    F_side_N = "N", "tyre side force", "aux.F_side"
    V_air_mps = "m/s", "airspeed", "aux.V_air"
    q_bar_Pa = "Pa", "dynamic pressure", "aux.q_bar"
    L_N = "N", "lift", "aux.L"
    D_N = "N", "drag", "aux.D"
    Z_N = "N", "side force", "aux.Z"
    M_x_aero_Nm = "N m", "aerodynamic roll moment", "aux.M_x_aero"
    M_y_aero_Nm = "N m", "aerodynamic yaw moment", "aux.M_y_aero"
    M_z_aero_Nm = "N m", "aerodynamic pitch moment", "aux.M_z_aero"
    k_ge_true = "-", "true ground-effect factor", "aux.k_ge"
    tail_clearance_m = "m", "height of the tail point above the runway", "aux.tail_clearance"
    wind_x_mps = "m/s", "wind along the runway acting (negative: headwind)", "aux.wind_x"
    wind_y_mps = "m/s", "vertical wind acting (positive up)", "aux.wind_y"
    wind_z_mps = "m/s", "crosswind acting (positive blowing to the right)", "aux.wind_z"
    u_g_mps = "m/s", "turbulence along the runway (positive downrange)", "u.u_g"
    v_g_mps = "m/s", "turbulence across it (positive blowing to the right)", "u.v_g"
    w_g_mps = "m/s", "vertical turbulence (positive up)", "u.w_g"
    p_g_deg_s = "deg/s", "turbulence roll rate (right wing down)", "u.p_g"
    q_g_deg_s = "deg/s", "turbulence pitch rate (nose up)", "u.q_g"
    r_g_deg_s = "deg/s", "turbulence yaw rate (nose right)", "u.r_g"
    gear_down = "-", "1 while the gear is down", "d.gear_down"
    phase = "-", "contact phase: 3 three wheels, 2 two wheels, 1 airborne", "d.phase"
    decision = "-", "after an engine failure: 0 not yet decided, 1 go, 2 stop", "d.decision"
    faults_on = (
        "-",
        "actuator faults acting: bit 0 elevator, 1 rudder, 2 aileron, 3 nose wheel",
        "d.faults_on",
    )
    H_ref_m = "m", "nominal height", "tel.H_ref"
    V_ref_mps = "m/s", "nominal speed", "tel.V_ref"
    H_dot_ref_mps = "m/s", "nominal climb rate", "tel.H_dot_ref"
    alpha_ref_deg = "deg", "nominal alpha", "tel.alpha_ref"
    alpha_cmd_deg = "deg", "alpha command", "u.alpha_cmd"
    thrust_cmd_N = "N", "thrust command", "throttle_cmd T_max"
    K_F_hat = "-", "IMPC estimate of the ground-effect factor", "c.K_F"
    qp_active_rows = "-", "constrained MPC rows active at its optimum", "tel.qp_active"
    qp_fallbacks = "-", "constrained MPC steps clipped without an optimum (count)", "c.qp_fallbacks"
    omega_n_V_rad_s = "rad/s", "speed-channel natural frequency", "tel.omega_n_V"
    omega_n_H_rad_s = "rad/s", "height-channel natural frequency", "tel.omega_n_H"
    cond_B_a = "-", "cond(B_a) of TLC", "tel.cond_B"
    tlc_violation = "-", "1 once (22)-(23) failed", "c.tlc_violation"
    beta_cmd_deg = "deg", "sideslip command", "u.beta_cmd"
    beta_cmd_min_deg = "deg", "lower limit of the sideslip command", "tel.beta_lo"
    beta_cmd_max_deg = "deg", "upper limit of the sideslip command", "tel.beta_hi"
    M_yc_Nm = "N m", "yaw moment demanded", "tel.M_yc"
    M_xc_Nm = "N m", "roll moment demanded", "tel.M_xc"
    k_l = "-", "nose-wheel share of the yaw demand", "tel.k_l"
    K_alpha_intV = "rad/m", "TLC gain (13): alpha per integral of dV", "tel.K_a0"
    K_alpha_V = "rad s/m", "TLC gain: alpha per dV", "tel.K_a1"
    K_alpha_H = "rad/m", "TLC gain: alpha per dH", "tel.K_a2"
    K_alpha_Hdot = "rad s/m", "TLC gain: alpha per dH'", "tel.K_a3"
    K_thr_intV = "1/m", "TLC gain: throttle per integral of dV", "tel.K_t0"
    K_thr_V = "s/m", "TLC gain: throttle per dV", "tel.K_t1"
    K_thr_H = "1/m", "TLC gain: throttle per dH", "tel.K_t2"
    K_thr_Hdot = "s/m", "TLC gain: throttle per dH'", "tel.K_t3"
    zeta_V = "-", "damping of the speed channel", "p.zeta_V"
    zeta_H = "-", "damping of the height channel", "p.zeta_H"
    Y_dot_mps = "m/s", "lateral velocity", "x.v_zg"
    # what the controllers read, a column per sensed channel (the truth is the column of the
    # same key); generated from ``Sens``, so a channel is declared once
    _ignore_ = "_name _column"
    for _name, _column in _measured_columns():
        locals()[_name] = _column


N_L = len(Log)
_ARRAYS = {
    "x": State,
    "u": Cmd,
    "d": Disc,
    "aux": Aux,
    "c": Ctl,
    "tel": Tel,
    "p": Par,
    "meas": Sens,
}


def _recorded_from(array: str) -> np.ndarray:
    """(log column, index) pairs of the columns recorded from ``array``, for the recorder."""
    pairs = [
        (column, _ARRAYS[array][str(column.key).split(".")[1]])
        for column in Log
        if str(column.key).split(".")[0] == array
    ]
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


(
    LOG_FROM_X,
    LOG_FROM_U,
    LOG_FROM_D,
    LOG_FROM_AUX,
    LOG_FROM_C,
    LOG_FROM_TEL,
    LOG_FROM_P,
    LOG_FROM_MEAS,
) = (_recorded_from(array) for array in _ARRAYS)
# the truth of each sensed channel: (0 for x or 1 for aux, index), a row per ``Sens`` member
SENS_TRUTH = x_aux_index(Sens)
LOG_SCALE = tuple(_DEG if c.unit in ("deg", "deg/s") else 1.0 for c in Log)
LOG_COLUMNS = tuple((c.name, s) for c, s in zip(Log, LOG_SCALE, strict=True))
# the log channel each nominal column is sampled from (and written back out as)
NOMINAL_LOG_COLUMNS = (
    Log.V_mps,
    Log.theta_deg,
    Log.H_m,
    Log.H_dot_mps,
    Log.alpha_deg,
    Log.pitch_deg,
    Log.delta_e_deg,
    Log.throttle,
    Log.mass_kg,
)


# --- running statistics of the log rows ----------------------------------------------------
SCREEN_HEIGHT_M = 10.7  # the 35 ft screen of FAR 25.113
BETA_MIN_AIRSPEED_MPS = 20.0  # below this the sideslip of a slow vehicle means little


class Reduce(IntEnum):
    """How a ``Stat`` folds the rows it sees (an rms is a ``SUM_SQ`` over a ``COUNT``)."""

    MAX = 0
    MIN = 1
    MAX_ABS = 2
    SUM_SQ = 3
    COUNT = 4
    FIRST = 5
    LAST = 6
    SCREEN = 7  # the first row airborne at or above the screen height since the last lift-off


class Where(IntEnum):
    """The rows a ``Stat`` sees: all, on the runway, airborne, pitch free (two wheels or
    airborne), with airflow (airspeed above ``BETA_MIN_AIRSPEED_MPS``)."""

    ALL = 0
    GROUND = 1
    AIR = 2
    FREE = 3
    FLOWING = 4


class Stat(Table):
    """What the loop keeps of every row it produces, logged or not (``statistics.accumulate``):
    the metrics' extremes, sums and crossings are exact at any log rate. A member's key is
    ``"reduce column [- column] [where]"`` of ``Reduce``, ``Log`` and ``Where`` (lower case)."""

    rows = "-", "rows seen", "count t_s"
    pitch_max = "rad", "largest pitch", "max pitch_deg"
    alpha_max = "rad", "largest angle of attack", "max alpha_deg"
    tail_clearance_min = "m", "least tail clearance", "min tail_clearance_m"
    Y_ground_max = "m", "largest |Y| on the runway", "max_abs Y_m ground"
    beta_max = "rad", "largest |sideslip| with airflow", "max_abs beta_deg flowing"
    roll_max = "rad", "largest |roll|", "max_abs roll_deg"
    P_ml_min = "N", "least left main-gear load on the runway", "min P_ml_N ground"
    P_mr_min = "N", "least right main-gear load on the runway", "min P_mr_N ground"
    Y_last = "m", "lateral offset at the end", "last Y_m"
    t_last = "s", "time at the end", "last t_s"
    decision_last = "-", "decision at the end", "last decision"
    mass_first = "kg", "mass at the start", "first mass_kg"
    mass_last = "kg", "mass at the end", "last mass_kg"
    phase_last = "-", "phase of the last row (a lift-off is a change to airborne)", "last phase"
    screen_X = "m", "distance at the screen after the last lift-off", "screen X_m"
    screen_V = "m/s", "speed at the screen after the last lift-off", "screen V_mps"
    air_rows = "-", "rows airborne", "count t_s air"
    H_ref_max = "m", "largest nominal height", "max H_ref_m"
    dH_sq = "m^2", "sum of squared height errors", "sum_sq H_m - H_ref_m"
    dH_max = "m", "largest |height error|", "max_abs H_m - H_ref_m"
    dV_sq = "m^2/s^2", "sum of squared speed errors", "sum_sq V_mps - V_ref_mps"
    dV_max = "m/s", "largest |speed error|", "max_abs V_mps - V_ref_mps"
    free_rows = "-", "rows with the pitch free", "count t_s free"
    d_alpha_sq = (
        "rad^2",
        "sum of squared alpha errors, pitch free",
        "sum_sq alpha_deg - alpha_cmd_deg free",
    )
    alpha_correction_max = (
        "rad",
        "largest |TLC alpha correction| airborne",
        "max_abs alpha_cmd_deg - alpha_ref_deg air",
    )
    delta_e_max = "rad", "largest |elevator|", "max_abs delta_e_deg"
    delta_r_max = "rad", "largest |rudder|", "max_abs delta_r_deg"
    cond_B_a_max = "-", "largest cond(B_a) airborne", "max cond_B_a air"
    tlc_violation_max = "-", "1 if (22)-(23) ever failed", "max tlc_violation"


def _stat_spec(stat: Stat) -> tuple[int, int, int, int]:
    """(reduce, column, column subtracted or -1, where) of a ``Stat`` from its key."""
    words = str(stat.key).split()
    reduce, column, rest = Reduce[words[0].upper()], Log[words[1]], words[2:]
    minus = Log[rest[1]] if rest[:1] == ["-"] else -1
    where = Where[rest[-1].upper()] if rest and rest[-1] not in Log.__members__ else Where.ALL
    return reduce, column, minus, where


STAT_SPEC = np.array([_stat_spec(s) for s in Stat], dtype=np.int64)
STAT_REDUCE, STAT_COLUMN, STAT_MINUS, STAT_WHERE = range(4)  # the columns of STAT_SPEC
N_STAT = len(Stat)
# before the first row: extremes at their identity (+-inf: none seen), sums and counts 0, a
# first or last value and the screen not yet (NaN)
_IDENTITY = {Reduce.MAX: -math.inf, Reduce.MAX_ABS: -math.inf, Reduce.MIN: math.inf}
STAT_INITIAL = np.array(
    [
        _IDENTITY.get(r, 0.0 if r in (Reduce.SUM_SQ, Reduce.COUNT) else math.nan)
        for r in STAT_SPEC[:, STAT_REDUCE]
    ]
)
