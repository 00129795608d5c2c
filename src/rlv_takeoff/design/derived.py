"""The values a run derives from its inputs where a key is not given (``show-config`` prints
them as comments): the initial attitude, heading and throttle and the mass as packed
(``config.consistency.filled``), and V_R and V1 of the nominal program."""

from __future__ import annotations

from typing import Any

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.config.consistency import filled
from rlv_takeoff.design.nominal import rotation_speed


def derived_values(sc: Scenario, veh: Vehicle) -> dict[str, tuple[Any, str]]:
    """Dotted key -> (the value a run of ``sc`` with ``veh`` takes for it, where it comes
    from), for each derived key ``sc`` leaves unset; ``DesignError`` if V_R, the nose-lift
    authority speed times its margin, cannot be found."""
    full = filled(sc, veh)
    given = {
        "initial.pitch_deg": (
            sc.initial.pitch_deg,
            full.initial.pitch_deg,
            "the three-wheel attitude, vehicle.gear.pitch_ground_deg",
        ),
        "initial.psi_V_deg": (sc.initial.psi_V_deg, full.initial.psi_V_deg, "initial.yaw_deg"),
        "initial.throttle": (
            sc.initial.throttle,
            full.initial.throttle,
            "control.throttle.y[0]" if sc.control.mode == "open-loop" else "nominal.throttle",
        ),
        "mass.m_kg": (sc.mass.m_kg, full.mass.m_kg, "vehicle.mass.m_kg"),
        "mass.J_kgm2": (sc.mass.J_kgm2, full.mass.J_kgm2, "vehicle.mass.J_kgm2"),
    }
    if sc.control.mode == "closed-loop" and sc.nominal.V_R_mps is None:
        V_R = rotation_speed(sc, veh)
        given["nominal.V_R_mps"] = (
            None,
            V_R,
            f"nominal.V_R_margin = {sc.nominal.V_R_margin} x the nose-lift authority speed",
        )
        if sc.decision.V1_mps is None:
            given["decision.V1_mps"] = (None, V_R, "V_R")
    return {key: (value, why) for key, (own, value, why) in given.items() if own is None}
