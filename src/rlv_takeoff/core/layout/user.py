"""The arrays a user's control law reads and writes (docs/open-loop.md): the signals it measures
(``Sig``), the references and context of the guidance (``Ref``), the commands it returns
(``Out``); and the flat state of a run between two calls of the loop (``Seg``, ``Run``)."""

from rlv_takeoff.core.layout.state import X_AUX, x_aux_index
from rlv_takeoff.core.layout.table import Table


class Sig(Table):
    """What a user law measures, each from its ``key`` in the controllers' copies of x and aux
    (declared ``name = key``; the unit and doc are those of the key's member): the sensors'
    measurement where a sensor measures it (``Sens``), the truth otherwise."""

    def __new__(cls, key: str) -> "Sig":
        array, name = key.split(".")
        source = X_AUX[array][name]
        return cls.member(source.unit, source.doc, key)  # type: ignore[return-value]

    V = "aux.V"
    V_air = "aux.V_air"
    H = "x.H"
    H_dot = "x.v_yg"
    Y = "x.Y"
    Y_dot = "x.v_zg"
    alpha = "aux.alpha"
    beta = "aux.beta"
    beta_dot = "aux.beta_dot"
    beta_g = "aux.beta_g"
    beta_g_dot = "aux.beta_g_dot"
    theta = "aux.theta"
    theta_dot = "aux.theta_dot"
    psi_V = "aux.psi_V"
    gamma_V = "aux.gamma_V"
    pitch = "aux.pitch"
    yaw = "aux.yaw"
    roll = "aux.roll"
    omega_x = "x.omega_x"
    omega_y = "x.omega_y"
    omega_z = "x.omega_z"
    delta_e = "x.delta_e"
    delta_r = "x.delta_r"
    delta_a = "x.delta_a"
    delta_nw = "x.delta_nw"
    throttle = "x.throttle"
    m = "x.m"
    q_bar = "aux.q_bar"


class Ref(Table):
    """References and context a user law reads, written just before the law of its channel
    (``pitch`` or ``lateral`` in the doc) is called; an entry of the other channel holds what
    it was when that channel's law last ran."""

    phase = "-", "contact phase: 3 three wheels, 2 two wheels, 1 airborne (both)"
    airborne = "-", "1 in the air, 0 on the runway (both)"
    alpha_cmd = "rad", "alpha command of the guidance (pitch)"
    throttle_cmd = "-", "throttle command of the guidance (pitch)"
    tau = "s", "nominal program time of the attitude (pitch)"
    alpha_nom = "rad", "nominal alpha at tau (pitch)"
    alpha_nom_rate = "rad/s", "nominal alpha rate at tau, over one control period (pitch)"
    delta_e_nom = "rad", "nominal (trim) elevator at tau (pitch)"
    M_F0 = "N m", "modelled pitch moment without the elevator (pitch)"
    M_E = "N m/rad", "modelled elevator pitch moment per deflection, aerodynamic (pitch)"
    M_G = "N m/rad", "modelled elevator pitch moment per deflection, gear (pitch)"
    K_F = "-", "IMPC ground-effect estimate (pitch)"
    V_ref = "m/s", "nominal speed of the guidance (both)"
    H_ref = "m", "nominal height of the guidance (both)"
    H_dot_ref = "m/s", "nominal climb rate of the guidance (both)"
    beta_cmd = "rad", "sideslip command of the lateral guidance (lateral)"
    y_lat = "rad", "yaw channel's angle: sideslip, ground sideslip or yaw (lateral)"
    y_lat_dot = "rad/s", "its rate (lateral)"
    y_lat_cmd = "rad", "its command (lateral)"
    gamma_V_dot = "rad/s", "velocity bank rate omega_x cos(alpha) - omega_y sin(alpha) (lateral)"
    M_y_thrust = "N m", "yaw moment of the thrust as the controllers know it (lateral)"


class Out(Table):
    """The commands a user law returns, each written by the law of its channel on every call;
    the core fills them with NaN before the call, so one left unwritten ends the run."""

    delta_e_cmd = "rad", "elevator command (pitch)"
    yaw_acc = "rad/s^2", "yaw angular acceleration demanded, into the allocation (lateral)"
    roll_acc = "rad/s^2", "roll angular acceleration demanded, into the allocation (lateral)"
    delta_r_cmd = "rad", "rudder command (lateral, surfaces)"
    delta_a_cmd = "rad", "aileron command (lateral, surfaces)"
    delta_nw_cmd = "rad", "nose-wheel command (lateral, surfaces)"


# the outputs of each way a lateral law may command: into the allocation, or the surfaces
LATERAL_ACC = (Out.yaw_acc, Out.roll_acc)
LATERAL_SURFACES = (Out.delta_r_cmd, Out.delta_a_cmd, Out.delta_nw_cmd)

# each signal's source: (0 for x or 1 for aux, index), a row per ``Sig`` member
SIG_FROM = x_aux_index(Sig)


class Seg(Table):
    """The parts of a run's float state between two calls of the loop, in this order; the
    sizes of the last five depend on the run (``sim.loop.segments``)."""

    x = "(State)", "state"
    u = "(Cmd)", "inputs held over the step"
    tel = "(Tel)", "the laws' telemetry"
    xdot = "(State)", "derivative at x"
    aux = "(Aux)", "auxiliary outputs at x"
    g = "(Ev)", "event functions at x"
    z = "(Turb)", "turbulence filters"
    stats = "(Stat)", "running statistics"
    y = "(Sens)", "measurements"
    xm = "(State)", "the controllers' copy of x (measured)"
    am = "(Aux)", "the controllers' copy of aux (measured)"
    sig = "(Sig)", "a user law's signals"
    ref = "(Ref)", "a user law's references"
    out = "(Out)", "a user law's commands"
    c = "(Ctl)", "the controllers' memory"
    sens = "(SensMem)", "the sensors' memory and latency buffer"
    mem_pitch = "-", "the user pitch law's memory"
    mem_lateral = "-", "the user lateral law's memory"
    rng = "-", "the user laws' random generator (xoshiro256**, 4 words as float64 bits)"


class Run(Table):
    """The integers of a run's state between two calls of the loop; the discrete state
    (``Disc``) follows them."""

    step = "-", "the next integration step"
    n_log = "-", "log rows kept"
    n_ev = "-", "events recorded"
    status = "-", "the run's status (``Status``): RUNNING while it goes on"


N_SIG, N_REF, N_OUT, N_SEG, N_RUN = len(Sig), len(Ref), len(Out), len(Seg), len(Run)
N_RNG = 4  # words of the user laws' random generator
