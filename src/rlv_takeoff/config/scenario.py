"""The scenario (TOML, pydantic): initial state, forces, uncertainty, wind, runway, control,
nominal, guidance, MPC, faults, decision, run, lateral and sensors. Every key has a default, so a
file says only what differs. Units are in the key names; angles are degrees here and radians
after packing."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    Field,
    create_model,
    field_validator,
    model_validator,
)

from rlv_takeoff.config.base import Multiplier, NonNeg, Ordered, Pos, Strict, Unit
from rlv_takeoff.config.user import LAW_FORMS, UserLaws
from rlv_takeoff.config.vehicle import VehicleSpec, vehicle_table
from rlv_takeoff.core.layout import SHOWN, Pitch, Sens
from rlv_takeoff.core.layout import Lateral as LateralCode

Angle180 = Annotated[float, Field(ge=-180.0, le=180.0)]
Angle90 = Annotated[float, Field(ge=-90.0, le=90.0)]


class Initial(Strict):
    """Initial state at brake release (or in the air when H_m > 0 or the gear is off)."""

    V_mps: NonNeg = 0.0
    H_m: NonNeg = 0.0
    X_m: float = 0.0
    Y_m: float = 0.0
    pitch_deg: Angle90 | None = None  # default: the three-wheel attitude
    yaw_deg: Angle180 = 0.0
    roll_deg: Angle180 = 0.0
    theta_deg: Angle90 = 0.0  # flight-path angle of the initial velocity
    psi_V_deg: Angle180 | None = None  # heading of the initial velocity; default: yaw
    omega_deg_s: tuple[float, float, float] = (0.0, 0.0, 0.0)  # omega_x, omega_y, omega_z
    throttle: Unit | None = None  # default: schedule at t = 0, or nominal.throttle


class MassOverride(Strict):
    """A scenario's mass and inertia, overriding the vehicle's."""

    m_kg: Pos | None = None
    J_kgm2: tuple[Pos, Pos, Pos] | None = None


class Forces(Strict):
    """Switches of the forces (for verification cases such as NESC check case 2)."""

    gravity: bool = True
    aero: bool = True
    thrust: bool = True
    gear: bool = True


class Uncertainty(Strict):
    """Truth-model multipliers the controllers do not know."""

    lift: Multiplier = 1.0
    drag: Multiplier = 1.0
    pitch_moment: Multiplier = 1.0
    mass: Annotated[float, Field(gt=0.0, le=3.0)] = 1.0
    thrust: Multiplier = 1.0


class GroundEffect(Strict):
    """Ground effect on the elevator's moment (40), corrected (docs/model.md §5)."""

    delta: Annotated[float, Field(ge=-0.9, le=2.0)] = 0.15
    H_ge_m: Pos = 20.0


class Gust(Strict):
    """A 1-cosine discrete gust (CS/FAR 25.341's shape) met at a point of the runway."""

    amplitude_mps: Annotated[float, Field(ge=-50.0, le=50.0)] = 0.0
    length_m: Annotated[float, Field(gt=0.0, le=1000.0)] = 30.0
    axis: Literal["head", "vertical", "cross"] = "cross"
    start_X_m: float = 1000.0


class Wind(Strict):
    """Steady wind by speed and direction, its shear, a discrete gust, the paper's crosswind
    (its speed and the height where it starts) and Dryden turbulence of a MIL-HDBK-1797
    intensity, drawn from its seed."""

    speed_mps: Annotated[float, Field(ge=0.0, le=50.0)] = 0.0
    from_deg: Annotated[float, Field(ge=-360.0, le=360.0)] = 0.0
    shear_z0_m: Annotated[float, Field(ge=0.0, le=1.0)] = 0.04572
    gust: Gust = Gust()
    crosswind_mps: Annotated[float, Field(ge=-50.0, le=50.0)] = 0.0
    crosswind_onset_H_m: NonNeg = 20.0
    turbulence: Literal["none", "light", "moderate", "severe"] = "none"
    turbulence_seed: Annotated[int, Field(ge=0, lt=2**63)] = 0


class Runway(Strict):
    """Runway geometry and friction."""

    length_m: Pos = 5000.0
    width_m: Pos = 45.0
    elevation_m: Annotated[float, Field(ge=-500.0, le=5000.0)] = 0.0
    mu: Annotated[float, Field(ge=0.0, le=1.0)] = 0.02
    condition: Literal["dry", "wet"] = "dry"


class Environment(Strict):
    """Gravity."""

    g_mps2: Pos = 9.8


class Schedule(Strict):
    """A piecewise-linear schedule; held constant beyond its first and last breakpoints."""

    x: tuple[float, ...]
    y: tuple[float, ...]

    @model_validator(mode="after")
    def _monotonic(self) -> Schedule:
        if len(self.x) == 0 or len(self.x) != len(self.y):
            raise ValueError(
                f"x and y need the same, non-zero length (got {len(self.x)} and {len(self.y)})"
            )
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
    kp: NonNeg = 3.0  # deg of elevator per deg of pitch error
    ki: NonNeg = 0.5  # deg/s per deg
    kd: NonNeg = 2.0  # deg per deg/s of pitch rate


# the laws by name: the core's codes in lower case (design.controllers registers each), the
# default first (the order an error lists them in)
PITCH_DEFAULT, LATERAL_DEFAULT = "impc", "mpc"


def _law_names(codes: type[Pitch] | type[LateralCode], default: str) -> tuple[str, ...]:
    names = [code.name.lower() for code in codes]
    return (default, *(name for name in names if name != default))


if TYPE_CHECKING:
    from typing import TypeAlias

    PitchLaw: TypeAlias = str
    LateralLaw: TypeAlias = str
else:
    PitchLaw = Literal[_law_names(Pitch, PITCH_DEFAULT)]
    LateralLaw = Literal[_law_names(LateralCode, LATERAL_DEFAULT)]


class Control(Strict):
    """How the vehicle is flown: open-loop schedules, the paper's closed loop, or the nominal
    program itself (what the nominal design flies: rotation at ``nominal.V_R_mps``)."""

    mode: Literal["open-loop", "closed-loop", "nominal-program"] = "open-loop"
    attitude: Literal["controlled", "ideal"] = "controlled"
    pitch: PitchLaw = PITCH_DEFAULT
    lateral: LateralLaw = LATERAL_DEFAULT
    period_s: Pos = 0.01
    throttle: ThrottleSchedule = ThrottleSchedule()
    elevator: ElevatorSchedule = ElevatorSchedule()
    pitch_hold: PitchHold = PitchHold()
    user: UserLaws = UserLaws()

    @model_validator(mode="after")
    def _user_law_named(self) -> Control:
        for plane in ("pitch", "lateral"):
            if getattr(self, plane) == "user" and getattr(self.user, plane) is None:
                raise ValueError(
                    f'{plane} = "user" needs control.user.{plane}, the law: {LAW_FORMS}'
                )
        return self


class NominalDesign(Strict):
    """The nominal trajectory (docs/model.md §6): roll at the ground attitude, rotate at V_R, climb
    at a constant pitch; designed with the controllers' model."""

    V_R_mps: Pos | None = None  # default: nose-lift authority speed times V_R_margin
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
    clock: Literal["events", "time"] = "events"
    tail_margin_m: NonNeg = 0.25
    late_alpha_rate_deg_s: Annotated[float, Field(gt=0.0, le=10.0)] = 1.0
    throttle_limits: Annotated[tuple[Unit, Unit], Ordered] = (0.0, 1.0)
    alpha_limits_deg: Annotated[tuple[Angle90, Angle90], Ordered] = (-5.0, 15.0)


class MPC(Strict):
    """Longitudinal MPC (25)-(29) and the IMPC estimator (30)-(31)."""

    horizon_steps: Annotated[int, Field(ge=1, le=1000)] = 100
    Q: Pos = 100.0
    K_F_tau_s: Pos = 0.2
    K_F_limits: Annotated[tuple[Pos, Pos], Ordered] = (0.2, 3.0)
    K_F_min_delta_e_deg: NonNeg = 0.5
    pitch_rate_max_deg_s: Annotated[float, Field(gt=0.0, le=30.0)] = 5.0


class ActuatorFault(Strict):
    """A fault of one actuator: stuck where it is, a runaway to a position, a reduced
    effectiveness or (the nose wheel) castoring free; from ``t_s`` or with the engine failure."""

    mode: Literal["none", "stuck", "runaway", "reduced", "free"] = "none"
    t_s: NonNeg | None = None
    with_engine_failure: bool = False
    effectiveness: Unit = 0.5
    runaway_to_deg: Angle90 | None = None

    @model_validator(mode="after")
    def _when(self) -> ActuatorFault:
        if self.mode == "none":
            return self
        if (self.t_s is None) == (not self.with_engine_failure):
            raise ValueError(
                f'mode = "{self.mode}" needs exactly one of t_s and with_engine_failure = true'
            )
        if self.mode == "runaway" and self.runaway_to_deg is None:
            raise ValueError('mode = "runaway" needs runaway_to_deg, the position it drives to')
        return self


def _castors(fault: ActuatorFault) -> ActuatorFault:
    if fault.mode == "free":
        raise ValueError('mode = "free" (castoring) is a fault of the nose wheel only')
    return fault


SurfaceFault = Annotated[ActuatorFault, AfterValidator(_castors)]


class Faults(Strict):
    """Failures: an engine (at an airspeed or a time), the actuators, the main brakes."""

    engine_out_V_mps: Pos | None = None
    engine_out_t_s: NonNeg | None = None
    engine: Annotated[int, Field(ge=0, le=15)] = 0
    engine_thrust_left: Unit = 0.0
    engine_decay_tau_s: Annotated[float, Field(gt=0.0, le=60.0)] = 1.0
    brake: Literal["none", "left", "right", "both"] = "none"
    elevator: SurfaceFault = ActuatorFault()
    rudder: SurfaceFault = ActuatorFault()
    aileron: SurfaceFault = ActuatorFault()
    nose_wheel: ActuatorFault = ActuatorFault()

    @model_validator(mode="after")
    def _one_engine_trigger(self) -> Faults:
        if self.engine_out_V_mps is not None and self.engine_out_t_s is not None:
            raise ValueError("give engine_out_V_mps or engine_out_t_s, not both")
        waiting = [
            name
            for name in ("elevator", "rudder", "aileron", "nose_wheel")
            if getattr(self, name).with_engine_failure
        ]
        if waiting and self.engine_out_V_mps is None and self.engine_out_t_s is None:
            raise ValueError(
                f"{', '.join(waiting)}: with_engine_failure = true needs an engine failure "
                "(engine_out_V_mps or engine_out_t_s)"
            )
        return self


class Decision(Strict):
    """The go/stop decision of an engine failure (FAR 25.107, 25.109): the decision speed V1
    (airspeed; absent: V_R), the time to recognise the failure, when a stop is complete, and
    whether a rejected takeoff deploys the spoilers."""

    V1_mps: NonNeg | None = None
    recognition_s: Annotated[float, Field(ge=0.0, le=10.0)] = 1.0
    V_stop_mps: Annotated[float, Field(gt=0.0, le=5.0)] = 0.1
    spoilers: bool = True


class Run(Strict):
    """Integration step, end of the run, safe altitude and log rate; whether a rejected
    takeoff ends when it has stopped."""

    t_end_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 200.0
    dt_s: Annotated[float, Field(gt=0.0, le=0.1)] = 0.01
    stop_at_H_m: Pos = 500.0
    log_every_steps: Annotated[int, Field(ge=0, le=100000)] = 1
    end_at_rest: bool = True

    @model_validator(mode="after")
    def _enough_steps(self) -> Run:
        if self.t_end_s / self.dt_s > 5.0e6:
            raise ValueError(
                f"t_end_s / dt_s = {self.t_end_s / self.dt_s:.3g} steps is over the 5e6 limit"
            )
        return self


class Lateral(Strict):
    """Lateral guidance (24), coupled lateral MPC (33)-(38) and allocation (32), (39)."""

    V_on_mps: NonNeg = 10.0
    k1_deg_per_m: NonNeg = 0.4
    k2_deg_per_mps: NonNeg = 1.5
    k3_deg_per_m_s: NonNeg = 0.02
    beta_max_deg: Annotated[float, Field(gt=0.0, le=30.0)] = 3.0
    rudder_margin: Annotated[float, Field(gt=0.0, le=1.0)] = 0.5
    Q: Pos = 100.0
    K_beta: float = 0.3
    V1_mps: NonNeg = 20.0
    V2_mps: Pos = 60.0

    @model_validator(mode="after")
    def _band(self) -> Lateral:
        if self.V2_mps <= self.V1_mps:
            raise ValueError(f"V2_mps = {self.V2_mps} must exceed V1_mps = {self.V1_mps}")
        return self


def sensor_keys(unit: str) -> tuple[str, str, str, str]:
    """The keys of the table ``[sensors.NAME]`` of a channel in ``unit`` (SI, ``Sens.unit``),
    named with the unit shown: white-noise density, Gauss-Markov bias sigma and correlation
    time, latency."""
    shown = SHOWN[unit][1]
    return f"noise_{shown}_per_rtHz", f"bias_{shown}", "bias_tau_s", "latency_s"


def _sensor(unit: str) -> type[Strict]:
    """The table of a sensed channel in ``unit`` (all errors zero: a perfect sensor); made
    once per unit, under a module-level name, so that it pickles."""
    name = f"Sensor_{SHOWN[unit][1]}"
    if name not in globals():
        noise, bias, tau, latency = sensor_keys(unit)
        fields: dict[str, Any] = {
            noise: (NonNeg, 0.0),
            bias: (NonNeg, 0.0),
            tau: (Annotated[float, Field(gt=0.0, le=1.0e6)], 100.0),
            latency: (Annotated[float, Field(ge=0.0, le=10.0)], 0.0),
        }
        globals()[name] = create_model(
            name,
            __base__=Strict,
            __module__=__name__,
            __doc__=f"Errors of a sensor in {SHOWN[unit][0]} (docs/disturbances.md, Sensors).",
            **fields,
        )
    return globals()[name]


def sensors_markdown() -> str:
    """The tables of ``[sensors]``, one row per sensed channel, as Markdown (docs/scenario.md)."""
    rows = []
    for c in Sens:
        unit = SHOWN[c.unit][0]
        noise, bias, tau, latency = sensor_keys(c.unit)
        rows.append(
            f"| `[sensors.{c.name}]` | {c.doc} | `{noise}` ({unit}/√Hz) | `{bias}` ({unit}) "
            f"| `{tau}` | `{latency}` |"
        )
    head = "| table | measures | white-noise density N | bias σ_b | bias τ | latency |"
    return "\n".join([head, "|---|---|---|---|---|---|", *rows])


class _SensorsBase(Strict):
    """The seed of the sensors' random numbers; a table per channel of ``layout.Sens``."""

    seed: Annotated[int, Field(ge=0)] = 0


if TYPE_CHECKING:  # made at import time from layout.Sens; to a type checker, its base

    class Sensors(_SensorsBase):
        """What the controllers measure: the seed and a table per sensed channel."""

else:
    Sensors = create_model(
        "Sensors",
        __base__=_SensorsBase,
        __module__=__name__,
        __doc__="What the controllers measure: the seed and a table per sensed channel.",
        **{c.name: (_sensor(c.unit), _sensor(c.unit)()) for c in Sens},
    )


class Scenario(Strict):
    """A scenario file: the vehicle, where it starts, what acts on it, how it is flown."""

    name: str = "scenario"
    description: str = ""
    vehicle: VehicleSpec = VehicleSpec()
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
    faults: Faults = Faults()
    decision: Decision = Decision()
    run: Run = Run()
    sensors: Sensors = Sensors()

    @field_validator("vehicle", mode="before")
    @classmethod
    def _vehicle_table(cls, value: Any) -> Any:
        if not isinstance(value, str | dict | VehicleSpec):
            raise ValueError('expects "default", a vehicle file path or a [vehicle] table')
        return vehicle_table(value)

    @model_validator(mode="after")
    def _periods(self) -> Scenario:
        for name, fine, coarse in (
            ("control.period_s", self.run.dt_s, self.control.period_s),
            ("guidance.period_s", self.control.period_s, self.guidance.period_s),
        ):
            ratio = coarse / fine
            if not math.isfinite(ratio) or ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
                raise ValueError(f"{name} = {coarse} must be a whole multiple of {fine}")
        return self
