"""A scenario against its vehicle: the defaults it takes from the vehicle or its mode
(``filled``), the phase it starts in (with what the gear cannot hold), and the engine a fault
names."""

from __future__ import annotations

from rlv_takeoff.config.errors import ConfigError
from rlv_takeoff.config.scenario import Scenario
from rlv_takeoff.config.vehicle import Vehicle
from rlv_takeoff.core import layout as lay


def filled(s: Scenario, v: Vehicle) -> Scenario:
    """``s`` with the defaults that depend on the vehicle or the mode written out, as they are
    packed: the mass and inertia (the vehicle's), the initial pitch (the ground attitude), the
    velocity heading (the yaw) and the throttle (open loop the first value of the throttle
    schedule, closed loop ``nominal.throttle``)."""
    ini, mass = s.initial, s.mass
    throttle = s.control.throttle.y[0] if s.control.mode == "open-loop" else s.nominal.throttle
    initial = ini.model_copy(
        update={
            "pitch_deg": v.gear.pitch_ground_deg if ini.pitch_deg is None else ini.pitch_deg,
            "psi_V_deg": ini.yaw_deg if ini.psi_V_deg is None else ini.psi_V_deg,
            "throttle": throttle if ini.throttle is None else ini.throttle,
        }
    )
    mass = mass.model_copy(
        update={"m_kg": mass.m_kg or v.mass.m_kg, "J_kgm2": mass.J_kgm2 or v.mass.J_kgm2}
    )
    return s.model_copy(update={"initial": initial, "mass": mass})


def check_faults(s: Scenario, v: Vehicle) -> None:
    """A ConfigError for a failed engine the vehicle does not have."""
    if s.faults.engine >= v.propulsion.engines:
        raise ConfigError(
            f"faults.engine = {s.faults.engine}: the vehicle has {v.propulsion.engines} "
            f"engines, numbered 0 to {v.propulsion.engines - 1} from the left"
        )


def initial_phase(s: Scenario, v: Vehicle) -> float:
    """The phase the run starts in. A ConfigError: a closed loop without the gear (it takes off
    from the runway); the gear off at H_m = 0 with gravity on (nothing holds the vehicle up); a
    start on the runway that the gear cannot hold (rolled, climbing, rotating, pitched outside
    [ground attitude, tail strike))."""
    ini, g = filled(s, v).initial, v.gear
    if not s.forces.gear and s.control.mode == "closed-loop":
        raise ConfigError(
            'forces.gear = false: the closed loop (control.mode = "closed-loop") '
            "takes off from the runway and needs the gear"
        )
    if not s.forces.gear and ini.H_m == 0.0 and s.forces.gravity:
        raise ConfigError(
            "forces.gear = false with initial.H_m = 0: nothing holds the vehicle "
            "up on the runway; start above it (initial.H_m > 0) or turn gravity "
            "off (forces.gravity = false)"
        )
    if not (s.forces.gear and ini.H_m == 0.0):
        return lay.Phase.AIRBORNE
    pitch = g.pitch_ground_deg if ini.pitch_deg is None else ini.pitch_deg
    if pitch < g.pitch_ground_deg - 1e-9 or pitch >= g.pitch_tail_strike_deg:
        raise ConfigError(
            f"initial.pitch_deg = {pitch}: on the runway (H_m = 0) the pitch must lie in "
            f"[{g.pitch_ground_deg}, {g.pitch_tail_strike_deg}) deg"
        )
    margin = 0.5 * (s.runway.width_m - g.b_w_m)
    if abs(ini.Y_m) >= margin:
        raise ConfigError(
            f"initial.Y_m = {ini.Y_m}: on the runway |Y_m| must be below "
            f"{margin} m (half the width less half the track)"
        )
    for key, value in (("roll_deg", ini.roll_deg), ("theta_deg", ini.theta_deg)):
        if value != 0.0:
            raise ConfigError(f"initial.{key} = {value}: must be 0 on the runway (H_m = 0)")
    if any(w != 0.0 for w in ini.omega_deg_s):
        raise ConfigError(
            f"initial.omega_deg_s = {list(ini.omega_deg_s)}: must be zero on the runway (H_m = 0)"
        )
    if abs(pitch - g.pitch_ground_deg) < 1e-9:
        return lay.Phase.THREE_WHEEL
    return lay.Phase.TWO_WHEEL
