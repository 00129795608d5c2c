"""The vehicle (TOML, pydantic): mass, geometry, aerodynamics, propulsion, gear, actuators; and
the vehicle table of a scenario (a base vehicle with keys laid over it). Units are in the key
names; angles are degrees here and radians after packing."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import (
    Field,
    field_validator,
    model_validator,
)

from rlv_takeoff.config.base import NonNeg, Partial, Pos, Strict, Unit, _partial


class MassProps(Strict):
    """Mass and inertia of the vehicle."""

    m_kg: Pos
    J_kgm2: tuple[Pos, Pos, Pos]


class Geometry(Strict):
    """Reference geometry of the aerodynamic coefficients."""

    S_m2: Pos
    b_m: Pos
    c_A_m: Pos


class Aero(Strict):
    """Aerodynamic coefficients, per radian, rates non-dimensional (docs/model.md §3)."""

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
    CL_spoiler: Annotated[float, Field(ge=-2.0, le=0.0)]
    CD_spoiler: Annotated[float, Field(ge=0.0, le=2.0)]


class Propulsion(Strict):
    """Thrust, specific impulse, the engines' rate limit, lag and idle setting, and how many
    engines share the thrust, side by side ``engine_spacing_m`` apart about the centreline."""

    T_max_N: NonNeg
    Isp_s: Pos
    throttle_rate_per_s: Pos
    throttle_tau_s: Pos
    throttle_idle: Unit
    engines: Annotated[int, Field(ge=1, le=16)]
    engine_spacing_m: NonNeg


class Gear(Strict):
    """Landing-gear geometry, tyres, attitude limits and retraction (docs/model.md §4)."""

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
    tail_arm_m: Pos
    H_retract_m: NonNeg
    H_recontact_tol_m: NonNeg
    sink_rate_limit_mps: Pos
    brake_mu: Annotated[float, Field(ge=0.0, le=1.5)]
    tyre_pressure_psi: Annotated[float, Field(ge=50.0, le=300.0)]
    antiskid: Literal["on-off", "quasi-modulating", "fully-modulating"]

    @model_validator(mode="after")
    def _strike_above_ground(self) -> Gear:
        if self.pitch_tail_strike_deg <= self.pitch_ground_deg:
            raise ValueError(
                f"pitch_tail_strike_deg = {self.pitch_tail_strike_deg} must exceed "
                f"pitch_ground_deg = {self.pitch_ground_deg}"
            )
        return self


class Actuator(Strict):
    """One actuator: position limit, rate limit, first-order lag."""

    max_deg: Annotated[float, Field(gt=0.0, le=90.0)]
    rate_deg_s: Pos
    tau_s: Pos


class Actuators(Strict):
    """The four actuators."""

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


class _VehicleBase(Partial):
    """The vehicle of a scenario: ``base`` ("default" or a vehicle file, laid over the default
    vehicle), then any vehicle keys laid over that, e.g. ``[vehicle.propulsion] T_max_N``."""

    base: Annotated[str, Field(min_length=1)] = "default"

    @field_validator("base")
    @classmethod
    def _absolute(cls, base: str) -> str:
        """A file path is kept absolute (a relative one is taken from the current folder; a
        scenario file's own from its folder), so the scenario works from any folder."""
        return base if base == "default" else str(Path(base).resolve())


if TYPE_CHECKING:  # made at import time from Vehicle; to a type checker, its base

    class VehicleSpec(_VehicleBase):
        """The vehicle table of a scenario: ``base`` and any vehicle keys over it."""

else:
    VehicleSpec = _partial(Vehicle, _VehicleBase, "VehicleSpec")


def vehicle_table(value: Any) -> Any:
    """A vehicle given as a name or a path is the table ``{base = value}``."""
    return {"base": value} if isinstance(value, str) else value
