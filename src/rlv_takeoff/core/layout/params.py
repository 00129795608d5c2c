"""The parameters p of a run (``Par``), what the actuators and their faults read of them, and
the enumerations that some of them hold (mode, laws, faults, gust axis)."""

from enum import IntEnum

import numpy as np

from rlv_takeoff.core.layout.state import Cmd, State
from rlv_takeoff.core.layout.table import Table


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
    user_pitch_prm_off = "-", "offset of the user pitch law's parameters"
    user_pitch_prm_n = "-", "their number"
    user_pitch_mem_off = "-", "offset of the user pitch law's initial memory"
    user_pitch_mem_n = "-", "its length"
    user_lat_prm_off = "-", "offset of the user lateral law's parameters"
    user_lat_prm_n = "-", "their number"
    user_lat_mem_off = "-", "offset of the user lateral law's initial memory"
    user_lat_mem_n = "-", "its length"
    user_lat_surfaces = "-", "1: the user lateral law commands the surfaces, 0: accelerations"
    user_seed = "-", "seed of the user laws' random generator"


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
    """The pitch controller (``Par.pitch_ctrl``; ``control.pitch`` by its name in lower case).
    Each member is a law of ``gnc.laws.PITCH_LAWS`` (or the user's) and an entry of the shell's
    registry (``design.controllers``)."""

    MPC = 0
    IMPC = 1
    LQR = 2
    PID = 3
    CMPC = 4
    USER = 5  # a user's law through the ABI (gnc.user)


class Lateral(IntEnum):
    """The lateral controller (``Par.lat_ctrl``; ``control.lateral`` by its name in lower case):
    the moment demands that feed the allocation. As ``Pitch``: dispatched and registered."""

    MPC = 0
    PID = 1
    LQR = 2
    USER = 3  # a user's law through the ABI (gnc.user)


class GustAxis(IntEnum):
    """The axis of the discrete gust (``Par.gust_axis``; ``wind.gust.axis`` by name)."""

    HEAD = 0
    VERTICAL = 1
    CROSS = 2


N_P = len(Par)
