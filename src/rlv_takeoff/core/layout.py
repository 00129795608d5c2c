"""The one table of names: every flat array of the core, declared once as a ``Table`` whose
members are its indices (numba folds them into constants), each with its unit and a line of
doc; the shell derives names, sizes, log columns and the docs tables from them.

Axes (docs/model.md §1): x_g downrange, y_g up, z_g right; body x forward, y up, z right.
"""

import math
from enum import IntEnum

import numpy as np


class Table(IntEnum):
    """Named indices of one array: the value is the position, ``unit`` and ``doc`` describe it
    and ``key`` names the configuration key it comes from, if any (a member is declared as
    ``name = unit, doc`` or ``name = unit, doc, key``)."""

    unit: str
    doc: str
    key: str | None

    def __new__(cls, unit: str, doc: str = "", key: str | None = None) -> "Table":
        value = len(cls.__members__)
        member = int.__new__(cls, value)
        member._value_ = value
        member.unit = unit
        member.doc = doc
        member.key = key
        return member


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


# --- parameters p ----------------------------------------------------------------------------
class Par(Table):
    """Parameters of a run (SI and radians; switches 1.0 / 0.0, modes and table offsets as
    whole numbers). A member with a key is that scenario key (``vehicle.`` for the vehicle's)
    converted to SI and radians by ``config.pack``; the others are computed there."""

    J_x = "kg m^2", "roll inertia", "mass.J_kgm2[0]"
    J_y = "kg m^2", "yaw inertia", "mass.J_kgm2[1]"
    J_z = "kg m^2", "pitch inertia", "mass.J_kgm2[2]"
    S = "m^2", "reference area", "vehicle.geometry.S_m2"
    b = "m", "span", "vehicle.geometry.b_m"
    c_A = "m", "mean aerodynamic chord", "vehicle.geometry.c_A_m"
    CL_0 = "-", "lift at zero alpha", "vehicle.aero.CL_0"
    CL_alpha = "1/rad", "lift slope", "vehicle.aero.CL_alpha"
    CL_delta_e = "1/rad", "lift per elevator", "vehicle.aero.CL_delta_e"
    CD_0_gear_down = "-", "zero-lift drag, gear down", "vehicle.aero.CD_0_gear_down"
    CD_0_gear_up = "-", "zero-lift drag, gear up", "vehicle.aero.CD_0_gear_up"
    CD_K = "-", "induced drag factor", "vehicle.aero.CD_K"
    Cm_0 = "-", "pitch moment at zero alpha", "vehicle.aero.Cm_0"
    Cm_alpha = "1/rad", "pitch stiffness", "vehicle.aero.Cm_alpha"
    Cm_delta_e = "1/rad", "elevator pitch effectiveness", "vehicle.aero.Cm_delta_e"
    Cm_omega_z = "-", "pitch damping", "vehicle.aero.Cm_omega_z"
    CZ_beta = "1/rad", "side force per sideslip", "vehicle.aero.CZ_beta"
    CZ_delta_r = "1/rad", "side force per rudder", "vehicle.aero.CZ_delta_r"
    Cmx_beta = "1/rad", "roll moment per sideslip (dihedral)", "vehicle.aero.Cmx_beta"
    Cmx_delta_a = "1/rad", "roll moment per aileron", "vehicle.aero.Cmx_delta_a"
    Cmx_delta_r = "1/rad", "roll moment per rudder", "vehicle.aero.Cmx_delta_r"
    Cmx_omega_x = "-", "roll damping", "vehicle.aero.Cmx_omega_x"
    Cmx_omega_y = "-", "roll moment per yaw rate", "vehicle.aero.Cmx_omega_y"
    Cmy_beta = "1/rad", "yaw moment per sideslip (weathervane)", "vehicle.aero.Cmy_beta"
    Cmy_delta_r = "1/rad", "yaw moment per rudder", "vehicle.aero.Cmy_delta_r"
    Cmy_delta_a = "1/rad", "yaw moment per aileron", "vehicle.aero.Cmy_delta_a"
    Cmy_omega_x = "-", "yaw moment per roll rate", "vehicle.aero.Cmy_omega_x"
    Cmy_omega_y = "-", "yaw damping", "vehicle.aero.Cmy_omega_y"
    CL_spoiler = "-", "lift increment of the deployed spoilers", "vehicle.aero.CL_spoiler"
    CD_spoiler = "-", "drag increment of the deployed spoilers", "vehicle.aero.CD_spoiler"
    k_L = "-", "lift multiplier", "uncertainty.lift"
    k_D = "-", "drag multiplier", "uncertainty.drag"
    k_M = "-", "pitching-moment multiplier", "uncertainty.pitch_moment"
    k_T = "-", "thrust multiplier", "uncertainty.thrust"
    ge_delta = "-", "ground-effect increment at H = 0", "ground_effect.delta"
    ge_H = "m", "height where the ground effect ends", "ground_effect.H_ge_m"
    T_max = "N", "maximum thrust", "vehicle.propulsion.T_max_N"
    Isp = "s", "specific impulse", "vehicle.propulsion.Isp_s"
    throttle_rate = "1/s", "throttle rate limit", "vehicle.propulsion.throttle_rate_per_s"
    throttle_tau = "s", "engine lag", "vehicle.propulsion.throttle_tau_s"
    throttle_idle = "-", "engine setting of a rejected takeoff", "vehicle.propulsion.throttle_idle"
    engines = "-", "number of engines", "vehicle.propulsion.engines"
    engine_sum_z = "m", "sum of the engines' lateral positions"
    fail_V = "m/s", "airspeed at which an engine fails (-1: none)"
    fail_t = "s", "time at which an engine fails (-1: none)"
    fail_z = "m", "lateral position of the engine that fails"
    timed_faults = "-", "1: a fault starts at a time (checked at every step)"
    fail_left = "-", "share of its thrust the failed engine keeps", "faults.engine_thrust_left"
    fail_tau = "s", "decay time constant of the failed engine's thrust", "faults.engine_decay_tau_s"
    V1 = "m/s", "decision speed V1 (airspeed)"
    t_recognition = "s", "time to recognise an engine failure", "decision.recognition_s"
    V_at_rest = "m/s", "ground speed at which a rejected takeoff has stopped", "decision.V_stop_mps"
    spoilers = "-", "1: a rejected takeoff deploys the spoilers", "decision.spoilers"
    end_at_rest = "-", "1: a rejected takeoff that stops ends the run", "run.end_at_rest"
    g = "m/s^2", "gravity", "environment.g_mps2"
    runway_elevation = "m", "altitude of the runway", "runway.elevation_m"
    runway_length = "m", "runway length", "runway.length_m"
    runway_width = "m", "runway width", "runway.width_m"
    wind_speed = "m/s", "steady wind at the reference height", "wind.speed_mps"
    wind_from = "rad", "direction the wind blows from (0 head, pi/2 right)", "wind.from_deg"
    wind_z0 = "m", "roughness length of the shear profile (0: none)", "wind.shear_z0_m"
    gust_amplitude = "m/s", "1-cosine gust amplitude", "wind.gust.amplitude_mps"
    gust_length = "m", "1-cosine gust gradient distance", "wind.gust.length_m"
    gust_start = "m", "distance along the runway where the gust starts", "wind.gust.start_X_m"
    gust_axis = "-", "gust axis (``GustAxis``)"
    crosswind = "m/s", "crosswind, positive blowing to the right", "wind.crosswind_mps"
    crosswind_onset_H = "m", "height where the crosswind starts", "wind.crosswind_onset_H_m"
    turb_W20 = "m/s", "wind at 20 ft of the turbulence intensity (0: no turbulence)"
    turb_off = "-", "offset of the turbulence normals (one row of len(Turb) per step)"
    turb_n = "-", "rows of turbulence normals"
    a_n = "m", "nose-gear lever arm", "vehicle.gear.a_n_m"
    a_m = "m", "main-gear lever arm", "vehicle.gear.a_m_m"
    h_1 = "m", "CG height above the nose contact", "vehicle.gear.h_1_m"
    h_2 = "m", "CG height above the main contact", "vehicle.gear.h_2_m"
    b_w = "m", "main-gear track", "vehicle.gear.b_w_m"
    mu = "-", "rolling friction coefficient", "runway.mu"
    brake_mu = "-", "dry braking coefficient of the main wheels", "vehicle.gear.brake_mu"
    wet = "-", "1: a wet runway (FAR 25.109(c) braking)"
    wet_c0 = "-", "wet braking coefficient at the tyre pressure: constant term"
    wet_c1 = "-", "wet braking coefficient: per (V / 100 kt)"
    wet_c2 = "-", "wet braking coefficient: per (V / 100 kt)^2"
    wet_c3 = "-", "wet braking coefficient: per (V / 100 kt)^3"
    antiskid = "-", "anti-skid efficiency on a wet runway (FAR 25.109(c)(2))"
    brake_l = "-", "1: the left main brake works"
    brake_r = "-", "1: the right main brake works"
    C_s = "1/rad", "tyre cornering stiffness per unit load", "vehicle.gear.C_s_per_deg"
    side_max = "-", "tyre side force limit per unit load", "vehicle.gear.side_max"
    v_eps_friction = (
        "m/s",
        "wheel speed below which friction fades",
        "vehicle.gear.v_eps_friction_mps",
    )
    v_slip_ref = "m/s", "slip regularisation speed", "vehicle.gear.v_slip_ref_mps"
    pitch_ground = "rad", "three-wheel attitude", "vehicle.gear.pitch_ground_deg"
    pitch_tail_strike = "rad", "tail-strike pitch", "vehicle.gear.pitch_tail_strike_deg"
    tail_arm = "m", "distance of the tail point behind the CG", "vehicle.gear.tail_arm_m"
    tail_height = "m", "height of the tail point below the CG (from the strike pitch)"
    cg_height = "m", "height of the CG above the runway at H = 0"
    H_retract = "m", "gear retraction height", "vehicle.gear.H_retract_m"
    H_recontact_tol = (
        "m",
        "sink below the runway that is a touchdown",
        "vehicle.gear.H_recontact_tol_m",
    )
    sink_limit = (
        "m/s",
        "sink rate the gear absorbs at a touchdown",
        "vehicle.gear.sink_rate_limit_mps",
    )
    de_max = "rad", "elevator limit", "vehicle.actuators.elevator.max_deg"
    de_rate = "rad/s", "elevator rate limit", "vehicle.actuators.elevator.rate_deg_s"
    de_tau = "s", "elevator lag", "vehicle.actuators.elevator.tau_s"
    dr_max = "rad", "rudder limit", "vehicle.actuators.rudder.max_deg"
    dr_rate = "rad/s", "rudder rate limit", "vehicle.actuators.rudder.rate_deg_s"
    dr_tau = "s", "rudder lag", "vehicle.actuators.rudder.tau_s"
    da_max = "rad", "aileron limit", "vehicle.actuators.aileron.max_deg"
    da_rate = "rad/s", "aileron rate limit", "vehicle.actuators.aileron.rate_deg_s"
    da_tau = "s", "aileron lag", "vehicle.actuators.aileron.tau_s"
    dnw_max = "rad", "nose-wheel limit", "vehicle.actuators.nose_wheel.max_deg"
    dnw_rate = "rad/s", "nose-wheel rate limit", "vehicle.actuators.nose_wheel.rate_deg_s"
    dnw_tau = "s", "nose-wheel lag", "vehicle.actuators.nose_wheel.tau_s"
    de_fault = "-", "elevator fault (``Fault``)"
    de_fault_t = "s", "time the elevator fault starts (-1: with the engine failure)"
    de_fault_eff = (
        "-",
        "elevator effectiveness left by a reduced fault",
        "faults.elevator.effectiveness",
    )
    de_fault_to = "rad", "position the elevator runs away to"
    dr_fault = "-", "rudder fault (``Fault``)"
    dr_fault_t = "s", "time the rudder fault starts (-1: with the engine failure)"
    dr_fault_eff = (
        "-",
        "rudder effectiveness left by a reduced fault",
        "faults.rudder.effectiveness",
    )
    dr_fault_to = "rad", "position the rudder runs away to"
    da_fault = "-", "aileron fault (``Fault``)"
    da_fault_t = "s", "time the aileron fault starts (-1: with the engine failure)"
    da_fault_eff = (
        "-",
        "aileron effectiveness left by a reduced fault",
        "faults.aileron.effectiveness",
    )
    da_fault_to = "rad", "position the aileron runs away to"
    dnw_fault = "-", "nose-wheel fault (``Fault``)"
    dnw_fault_t = "s", "time the nose-wheel fault starts (-1: with the engine failure)"
    dnw_fault_eff = (
        "-",
        "nose-wheel effectiveness left by a reduced fault",
        "faults.nose_wheel.effectiveness",
    )
    dnw_fault_to = "rad", "position the nose wheel runs away to"
    on_gravity = "-", "1: gravity acts", "forces.gravity"
    on_aero = "-", "1: aerodynamic forces act", "forces.aero"
    on_thrust = "-", "1: thrust acts", "forces.thrust"
    on_gear = "-", "1: the landing gear acts", "forces.gear"
    dt = "s", "integration step", "run.dt_s"
    t_end = "s", "end of the run", "run.t_end_s"
    H_stop = "m", "safe altitude that ends the run", "run.stop_at_H_m"
    control_period = "s", "control period", "control.period_s"
    log_every = "-", "log every this many steps (0: events and ends only)", "run.log_every_steps"
    thr_off = "-", "offset of the throttle schedule in the table array"
    thr_n = "-", "breakpoints of the throttle schedule"
    elev_off = "-", "offset of the elevator schedule"
    elev_n = "-", "breakpoints of the elevator schedule"
    elev_by_speed = "-", "1: the elevator schedule is against speed, 0: time"
    hold_on = "-", "1: the pitch hold is enabled", "control.pitch_hold.enabled"
    hold_target = "rad", "pitch hold target", "control.pitch_hold.target_deg"
    hold_engage = "rad", "pitch at which the hold engages", "control.pitch_hold.engage_deg"
    hold_kp = "-", "pitch hold proportional gain", "control.pitch_hold.kp"
    hold_ki = "1/s", "pitch hold integral gain", "control.pitch_hold.ki"
    hold_kd = "s", "pitch hold derivative gain", "control.pitch_hold.kd"
    mode = "-", "control mode (``Mode``)"
    ideal_attitude = "-", "1: the attitude follows the commands exactly"
    pitch_ctrl = "-", "pitch controller (``Pitch``)"
    lat_ctrl = "-", "lateral controller (``Lateral``)"
    sched_pg_off = "-", "offset of the pitch gains on two wheels (``baseline.SCHEDULES``)"
    sched_pg_n = "-", "their speed breakpoints"
    sched_pa_off = "-", "offset of the pitch gains airborne"
    sched_pa_n = "-", "their speed breakpoints"
    sched_lg_off = "-", "offset of the lateral gains on the runway"
    sched_lg_n = "-", "their speed breakpoints"
    sched_la_off = "-", "offset of the lateral gains airborne"
    sched_la_n = "-", "their speed breakpoints"
    nom_off = "-", "offset of the nominal table"
    nom_n = "-", "samples per nominal column"
    nom_dt = "s", "sampling period of the nominal"
    nom_t_rotation = "s", "rotation time of the nominal (its speed reaches V_R)"
    nom_t_liftoff = "s", "lift-off time of the nominal"
    V_R = "m/s", "rotation speed of the nominal program"
    pitch_climb = "rad", "climb pitch of the nominal program", "nominal.pitch_climb_deg"
    rotation_rate = "rad/s", "pitch rate of the rotation", "nominal.rotation_rate_deg_s"
    nom_throttle = "-", "throttle of the nominal program", "nominal.throttle"
    guid_period = "s", "guidance period", "guidance.period_s"
    zeta_V = "-", "damping of the speed channel"
    zeta_H = "-", "damping of the height channel"
    wnV_off = "-", "offset of the speed-channel omega_n schedule"
    wnV_n = "-", "breakpoints of the speed-channel schedule"
    wnH_off = "-", "offset of the height-channel omega_n schedule"
    wnH_n = "-", "breakpoints of the height-channel schedule"
    clock_events = "-", "1: the nominal's clocks follow the rotation and the lift-off"
    late_alpha_rate = (
        "rad/s",
        "rise of alpha on the runway once the lift-off is late",
        "guidance.late_alpha_rate_deg_s",
    )
    pitch_runway_max = "rad", "pitch on the main gear that leaves the tail margin"
    thr_min = "-", "throttle command limits", "guidance.throttle_limits[0]"
    thr_max = "-", "throttle command limits", "guidance.throttle_limits[1]"
    alpha_min = "rad", "alpha command limits", "guidance.alpha_limits_deg[0]"
    alpha_max = "rad", "alpha command limits", "guidance.alpha_limits_deg[1]"
    mpc_n = "-", "MPC horizon in control periods", "mpc.horizon_steps"
    mpc_Q = "-", "MPC weight Q on the predicted alpha error (27)", "mpc.Q"
    mpc_preview_off = "-", "offset of the tabulated MPC reference preview"
    mpc_sum_g = "-", "sum of the MPC first row"
    mpc_sum_gk = "-", "first moment of the MPC first row"
    mpc_qp_off = "-", "offset of the constrained MPC's P^-1, K 1 and K (k + 1) (cmpc only)"
    mpc_bounds_off = "-", "offset of the constrained MPC's preview bounds (cmpc only)"
    pitch_rate_max = "rad/s", "pitch-rate limit of the pitch MPC", "mpc.pitch_rate_max_deg_s"
    kf_tau = "s", "IMPC estimate filter time constant", "mpc.K_F_tau_s"
    kf_min = "-", "IMPC estimate limits", "mpc.K_F_limits[0]"
    kf_max = "-", "IMPC estimate limits", "mpc.K_F_limits[1]"
    kf_u_min = "rad", "least elevator for an IMPC sample", "mpc.K_F_min_delta_e_deg"
    lat_V_on = "m/s", "speed where the lateral guidance starts", "lateral.V_on_mps"
    lat_k1 = "rad/m", "lateral guidance gain on Y", "lateral.k1_deg_per_m"
    lat_k2 = "rad s/m", "lateral guidance gain on dY/dt", "lateral.k2_deg_per_mps"
    lat_k3 = "rad/(m s)", "lateral guidance gain on the integral of Y", "lateral.k3_deg_per_m_s"
    beta_max = "rad", "the paper's sideslip command limit, always allowed", "lateral.beta_max_deg"
    rudder_margin = "-", "rudder moment share the sideslip limit uses", "lateral.rudder_margin"
    latmpc_sum_g = "-", "sum of the lateral MPC first row"
    latmpc_sum_gk = "-", "first moment of the lateral MPC first row"
    K_beta = "-", "sideslip feedback into the roll channel", "lateral.K_beta"
    alloc_V1 = "m/s", "speed up to which the nose wheel takes all the yaw demand", "lateral.V1_mps"
    alloc_V2 = "m/s", "speed from which the rudder takes all of it", "lateral.V2_mps"
    sens_on = "-", "1: a sensor is not perfect, so the controllers read measurements"
    sens_off = "-", "offset of the sensor coefficients (a ``SensCoef`` row per ``Sens``)"
    sens_lag_max = "-", "longest sensor latency in control periods"
    rand_off = "-", "offset of the sensors' standard normals (a row per control tick)"
    rand_n = "-", "rows of the sensors' standard normals"


# the surfaces and the nose wheel: (state, command, limit, rate limit, lag)
ACTUATORS = (
    (State.delta_e, Cmd.delta_e_cmd, Par.de_max, Par.de_rate, Par.de_tau),
    (State.delta_r, Cmd.delta_r_cmd, Par.dr_max, Par.dr_rate, Par.dr_tau),
    (State.delta_a, Cmd.delta_a_cmd, Par.da_max, Par.da_rate, Par.da_tau),
    (State.delta_nw, Cmd.delta_nw_cmd, Par.dnw_max, Par.dnw_rate, Par.dnw_tau),
)
# their faults, row k for ACTUATORS[k] (``Disc.faults_on`` has bit k): the fault, its start,
# the effectiveness it leaves, the runaway position; an integer array, which the core indexes
# at run time as cheaply as a constant
FAULTS = (
    (Par.de_fault, Par.de_fault_t, Par.de_fault_eff, Par.de_fault_to),
    (Par.dr_fault, Par.dr_fault_t, Par.dr_fault_eff, Par.dr_fault_to),
    (Par.da_fault, Par.da_fault_t, Par.da_fault_eff, Par.da_fault_to),
    (Par.dnw_fault, Par.dnw_fault_t, Par.dnw_fault_eff, Par.dnw_fault_to),
)
FAULT_PARS = np.array(FAULTS, dtype=np.int64)
FAULT_MODE, FAULT_START, FAULT_EFFECT, FAULT_TO = range(4)  # the columns of FAULT_PARS
ELEVATOR, RUDDER, AILERON, NOSE_WHEEL = range(4)  # positions in ACTUATORS (fault bits)


class Fault(IntEnum):
    """What a failed actuator does (``Par.*_fault``; ``faults.<actuator>.mode`` by name)."""

    NONE = 0
    STUCK = 1  # stays where it is when it fails
    RUNAWAY = 2  # drives at its rate limit to the runaway position
    REDUCED = 3  # moves as commanded, with part of its effect
    FREE = 4  # the nose wheel castors: its tyre carries no side force


class Mode(IntEnum):
    """How the vehicle is flown (``Par.mode``)."""

    OPEN_LOOP = 0
    CLOSED_LOOP = 1
    NOMINAL_PROGRAM = 2


class Pitch(IntEnum):
    """The pitch controller (``Par.pitch_ctrl``)."""

    MPC = 0
    IMPC = 1
    LQR = 2
    PID = 3
    CMPC = 4


class Lateral(IntEnum):
    """The lateral controller (``Par.lat_ctrl``): the moment demands that feed the allocation."""

    MPC = 0
    PID = 1
    LQR = 2


class GustAxis(IntEnum):
    """The axis of the discrete gust (``Par.gust_axis``; ``wind.gust.axis`` by name)."""

    HEAD = 0
    VERTICAL = 1
    CROSS = 2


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


N_X, N_U, N_TURB, N_D, N_P, N_NOM, N_A, N_C, N_T, N_E, N_EV_COL = (
    len(State),
    len(Cmd),
    len(Turb),
    len(Disc),
    len(Par),
    len(Nom),
    len(Aux),
    len(Ctl),
    len(Tel),
    len(Ev),
    len(EvCol),
)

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
SENS_TRUTH = np.array(
    [
        (("x", "aux").index(array), _ARRAYS[array][member])
        for array, member in (str(s.key).split(".") for s in Sens)
    ],
    dtype=np.int64,
)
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


def markdown_table(table: type[Table]) -> str:
    """The members of ``table`` as a Markdown table (name, unit, meaning), for the docs."""
    rows = [f"| `{m.name}` | {m.unit} | {m.doc} |" for m in table]
    return "\n".join(["| column | unit | meaning |", "|---|---|---|", *rows])
