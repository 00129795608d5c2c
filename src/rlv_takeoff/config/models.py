"""Validated, frozen configuration: the vehicle and the scenario (TOML files, pydantic models).

Every key has a default, so a file says only what differs; unknown keys, wrong types, NaN and
out-of-range values are rejected (``ConfigError`` names the key, the value and the range).
Units are in the key names; angles are degrees here and radians after packing.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

Pos = Annotated[float, Field(gt=0.0)]
NonNeg = Annotated[float, Field(ge=0.0)]
Unit = Annotated[float, Field(ge=0.0, le=1.0)]
Multiplier = Annotated[float, Field(gt=0.0, le=10.0)]


class Strict(BaseModel):
    """Base: no unknown keys, no NaN or infinity, immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# ------------------------------------------------------------------------------ vehicle ----
class MassProps(Strict):
    m_kg: Pos
    J_kgm2: tuple[Pos, Pos, Pos]


class Geometry(Strict):
    S_m2: Pos
    b_m: Pos
    c_A_m: Pos


class Aero(Strict):
    CL_0: float
    CL_alpha: float
    CL_delta_e: float
    CD_0_gear_down: NonNeg
    CD_0_gear_up: NonNeg
    CD_K: NonNeg
    Cm_0: float
    Cm_alpha: float
    Cm_delta_e: float
    Cm_omega_z: float
    CZ_beta: float
    CZ_delta_r: float
    Cmx_beta: float
    Cmx_delta_a: float
    Cmx_delta_r: float
    Cmx_omega_x: float
    Cmx_omega_y: float
    Cmy_beta: float
    Cmy_delta_r: float
    Cmy_delta_a: float
    Cmy_omega_x: float
    Cmy_omega_y: float


class Propulsion(Strict):
    T_max_N: NonNeg
    Isp_s: Pos
    throttle_rate_per_s: Pos
    throttle_tau_s: Pos


class Gear(Strict):
    a_n_m: Pos
    a_m_m: Pos
    h_1_m: Pos
    h_2_m: Pos
    b_w_m: Pos
    C_s_per_deg: NonNeg
    side_max: NonNeg
    v_eps_friction_mps: Pos
    v_slip_ref_mps: Pos
    pitch_ground_deg: Annotated[float, Field(ge=-10.0, le=20.0)]
    pitch_tail_strike_deg: Annotated[float, Field(gt=0.0, le=45.0)]
    H_retract_m: NonNeg
    H_recontact_tol_m: NonNeg

    @model_validator(mode="after")
    def _strike_above_ground(self) -> Gear:
        if self.pitch_tail_strike_deg <= self.pitch_ground_deg:
            raise ValueError(
                f"pitch_tail_strike_deg = {self.pitch_tail_strike_deg} must exceed "
                f"pitch_ground_deg = {self.pitch_ground_deg}")
        return self


class Actuator(Strict):
    max_deg: Annotated[float, Field(gt=0.0, le=90.0)]
    rate_deg_s: Pos
    tau_s: Pos


class Actuators(Strict):
    elevator: Actuator
    rudder: Actuator
    aileron: Actuator
    nose_wheel: Actuator


class Vehicle(Strict):
    """A vehicle. The numbers and their sources live in defaults/vehicle.toml; a user's vehicle
    file is laid over that default, so it names only what differs."""

    name: str
    mass: MassProps
    geometry: Geometry
    aero: Aero
    propulsion: Propulsion
    gear: Gear
    actuators: Actuators


# ----------------------------------------------------------------------------- scenario ----
Angle180 = Annotated[float, Field(ge=-180.0, le=180.0)]
Angle90 = Annotated[float, Field(ge=-90.0, le=90.0)]


class Initial(Strict):
    """Initial state at brake release (or in the air when H_m > 0 or the gear is off)."""

    V_mps: NonNeg = 0.0
    H_m: NonNeg = 0.0
    X_m: float = 0.0
    Y_m: float = 0.0
    pitch_deg: Angle90 | None = None      # default: the three-wheel attitude
    yaw_deg: Angle180 = 0.0
    roll_deg: Angle180 = 0.0
    theta_deg: Angle90 = 0.0              # flight-path angle of the initial velocity
    psi_V_deg: Angle180 | None = None     # heading of the initial velocity; default: yaw
    omega_deg_s: tuple[float, float, float] = (0.0, 0.0, 0.0)  # omega_x, omega_y, omega_z
    throttle: Unit | None = None          # default: schedule at t = 0, or nominal.throttle


class MassOverride(Strict):
    m_kg: Pos | None = None
    J_kgm2: tuple[Pos, Pos, Pos] | None = None


class Forces(Strict):
    gravity: bool = True
    aero: bool = True
    thrust: bool = True
    gear: bool = True


class Uncertainty(Strict):
    lift: Multiplier = 1.0
    drag: Multiplier = 1.0
    pitch_moment: Multiplier = 1.0


class GroundEffect(Strict):
    delta: Annotated[float, Field(ge=-0.9, le=2.0)] = 0.15
    H_ge_m: Pos = 20.0


class Wind(Strict):
    crosswind_mps: Annotated[float, Field(ge=-50.0, le=50.0)] = 0.0
    crosswind_onset_H_m: NonNeg = 20.0


class Runway(Strict):
    length_m: Pos = 5000.0
    width_m: Pos = 45.0
    elevation_m: Annotated[float, Field(ge=-500.0, le=5000.0)] = 0.0
    mu: Annotated[float, Field(ge=0.0, le=1.0)] = 0.02


class Environment(Strict):
    g_mps2: Pos = 9.8


class Schedule(Strict):
    """A piecewise-linear schedule; held constant beyond its first and last breakpoints."""

    x: tuple[float, ...]
    y: tuple[float, ...]

    @model_validator(mode="after")
    def _monotonic(self) -> Schedule:
        if len(self.x) == 0 or len(self.x) != len(self.y):
            raise ValueError(f"x and y need the same, non-zero length (got {len(self.x)} and "
                             f"{len(self.y)})")
        if any(b <= a for a, b in zip(self.x[:-1], self.x[1:], strict=True)):
            raise ValueError(f"x must increase strictly (got {list(self.x)})")
        return self


class ThrottleSchedule(Schedule):
    """Throttle [0, 1] against time t_s."""

    x: tuple[NonNeg, ...] = (0.0,)
    y: tuple[Unit, ...] = (0.8,)


class ElevatorSchedule(Schedule):
    """Elevator [deg] against ``by``: speed V_mps or time t_s."""

    by: Literal["V_mps", "t_s"] = "V_mps"
    x: tuple[float, ...] = (0.0,)
    y: tuple[Angle90, ...] = (0.0,)


class PitchHold(Strict):
    """PID on pitch that takes over the elevator once the pitch first reaches engage_deg."""

    enabled: bool = False
    target_deg: Angle90 = 13.0
    engage_deg: Angle90 = 12.0
    kp: NonNeg = 3.0   # deg of elevator per deg of pitch error
    ki: NonNeg = 0.5   # deg/s per deg
    kd: NonNeg = 2.0   # deg per deg/s of pitch rate


class Control(Strict):
    """How the vehicle is flown: open-loop schedules, or the paper's closed loop."""

    mode: Literal["open-loop", "closed-loop"] = "open-loop"
    attitude: Literal["controlled", "ideal"] = "controlled"
    pitch: Literal["impc", "mpc"] = "impc"
    period_s: Pos = 0.01
    throttle: ThrottleSchedule = ThrottleSchedule()
    elevator: ElevatorSchedule = ElevatorSchedule()
    pitch_hold: PitchHold = PitchHold()


class NominalDesign(Strict):
    """The nominal trajectory (MODEL.md §6): roll at the ground attitude, rotate at V_R, climb
    at a constant pitch; designed with the controllers' model."""

    V_R_mps: Pos | None = None       # default: nose-lift authority speed times V_R_margin
    V_R_margin: Annotated[float, Field(ge=1.0, le=3.0)] = 1.6
    rotation_rate_deg_s: Annotated[float, Field(gt=0.0, le=10.0)] = 3.0
    pitch_climb_deg: Annotated[float, Field(gt=0.0, le=30.0)] = 13.0
    throttle: Annotated[float, Field(gt=0.0, le=1.0)] = 0.7


class ChannelSpec(Strict):
    """Desired second-order response of one TLC channel, (19)-(20): the rise time scheduled on
    the speed, and the overshoot, which fix omega_n and zeta."""

    V_mps: tuple[NonNeg, ...]
    rise_time_s: tuple[Pos, ...]
    overshoot_pct: Annotated[float, Field(gt=0.0, lt=100.0)] = 0.15

    @model_validator(mode="after")
    def _same_length(self) -> ChannelSpec:
        if len(self.V_mps) == 0 or len(self.V_mps) != len(self.rise_time_s):
            raise ValueError("V_mps and rise_time_s need the same, non-zero length")
        if any(b <= a for a, b in zip(self.V_mps[:-1], self.V_mps[1:], strict=True)):
            raise ValueError(f"V_mps must increase strictly (got {list(self.V_mps)})")
        return self


class Guidance(Strict):
    """TLC longitudinal guidance (9)-(23)."""

    period_s: Pos = 0.1
    speed: ChannelSpec = ChannelSpec(V_mps=(0.0, 120.0), rise_time_s=(20.6, 12.3))
    height: ChannelSpec = ChannelSpec(V_mps=(80.0, 160.0), rise_time_s=(20.6, 12.3))
    reanchor_at_liftoff: bool = False
    throttle_limits: tuple[Unit, Unit] = (0.0, 1.0)
    alpha_limits_deg: tuple[Angle90, Angle90] = (-5.0, 15.0)


class MPC(Strict):
    """Longitudinal MPC (25)-(29) and the IMPC estimator (30)-(31)."""

    horizon_steps: Annotated[int, Field(ge=1, le=1000)] = 100
    Q: Pos = 100.0
    K_F_tau_s: Pos = 0.2
    K_F_limits: tuple[Pos, Pos] = (0.5, 2.0)
    K_F_min_delta_e_deg: NonNeg = 0.5


class Run(Strict):
    t_end_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 200.0
    dt_s: Annotated[float, Field(gt=0.0, le=0.1)] = 0.01
    stop_at_H_m: Pos = 500.0
    log_every_steps: Annotated[int, Field(ge=0, le=100000)] = 1

    @model_validator(mode="after")
    def _enough_steps(self) -> Run:
        if self.t_end_s / self.dt_s > 5.0e6:
            raise ValueError(f"t_end_s / dt_s = {self.t_end_s / self.dt_s:.3g} steps is over "
                             "the 5e6 limit")
        return self


class Lateral(Strict):
    """Lateral guidance (24), coupled lateral MPC (33)-(38) and allocation (32), (39)."""

    V_on_mps: NonNeg = 10.0
    k1_deg_per_m: NonNeg = 0.4
    k2_deg_per_mps: NonNeg = 1.5
    k3_deg_per_m_s: NonNeg = 0.02
    beta_max_deg: Annotated[float, Field(gt=0.0, le=30.0)] = 3.0
    Q: Pos = 100.0
    K_beta: float = 0.3
    V1_mps: NonNeg = 20.0
    V2_mps: Pos = 60.0

    @model_validator(mode="after")
    def _band(self) -> Lateral:
        if self.V2_mps <= self.V1_mps:
            raise ValueError(f"V2_mps = {self.V2_mps} must exceed V1_mps = {self.V1_mps}")
        return self


class Scenario(Strict):
    """A scenario file: the vehicle, where it starts, what acts on it, how it is flown."""

    name: str = "scenario"
    description: str = ""
    vehicle: str = "default"
    initial: Initial = Initial()
    mass: MassOverride = MassOverride()
    forces: Forces = Forces()
    uncertainty: Uncertainty = Uncertainty()
    ground_effect: GroundEffect = GroundEffect()
    wind: Wind = Wind()
    runway: Runway = Runway()
    environment: Environment = Environment()
    control: Control = Control()
    nominal: NominalDesign = NominalDesign()
    guidance: Guidance = Guidance()
    mpc: MPC = MPC()
    lateral: Lateral = Lateral()
    run: Run = Run()

    @model_validator(mode="after")
    def _periods(self) -> Scenario:
        for name, fine, coarse in (("control.period_s", self.run.dt_s, self.control.period_s),
                                   ("guidance.period_s", self.control.period_s,
                                    self.guidance.period_s)):
            ratio = coarse / fine
            if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
                raise ValueError(f"{name} = {coarse} must be a whole multiple of {fine}")
        return self
