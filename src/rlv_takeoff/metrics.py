"""Takeoff metrics from a recorded run (FAR/CS-25 vocabulary where it applies)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

SCREEN_HEIGHT_M = 10.7  # 35 ft
BETA_MIN_AIRSPEED_MPS = 20.0  # below this the sideslip of a slow vehicle means little
FAILURES = {"tail_strike": "tail strike", "runway_excursion": "runway excursion",
            "runway_overrun": "runway overrun",
            "ground_contact_after_liftoff": "ground contact after lift-off",
            "time_limit": "time limit before the safe altitude",
            "non_finite_state": "non-finite state", "log_full": "recorder full"}


def _at_event(col: dict[str, np.ndarray], event: dict[str, Any] | None, name: str) -> float | None:
    if event is None:
        return None
    i = int(np.searchsorted(col["t_s"], event["t_s"]))
    return float(col[name][min(i, col[name].size - 1)])


def _first(events: list[dict[str, Any]], name: str) -> dict[str, Any] | None:
    return next((e for e in events if e["event"] == name), None)


def _value(e: dict[str, Any] | None, key: str) -> float | None:
    return None if e is None else e[key]


def takeoff_metrics(columns: tuple[str, ...], data: np.ndarray, events: list[dict[str, Any]],
                    status: str, *, closed_loop: bool = False,
                    tlc_violation: bool = False) -> dict[str, Any]:
    """success, failure_reason, lift-off and rotation points, screen height, extremes; and
    for the closed loop the tracking errors and the TLC stability check (22)-(23)."""
    col = {n: data[:, i] for i, n in enumerate(columns)}
    lof, rot = _first(events, "liftoff"), _first(events, "nose_wheel_liftoff")
    safe = _first(events, "safe_altitude")
    ground = col["phase"] > 1.5
    tail = status == "tail_strike"
    lifted = lof is not None
    success = status == "safe_altitude" and lifted
    reason = None if success else FAILURES.get(status, status)
    if status == "safe_altitude" and not lifted:
        reason = "reached the safe altitude without a lift-off from the runway"
    screen = np.nonzero((col["H_m"] >= SCREEN_HEIGHT_M) & ~ground)[0]
    i_s = int(screen[0]) if screen.size else None
    fuel = float(col["mass_kg"][0] - col["mass_kg"][-1])
    mains = np.minimum(col["P_ml_N"], col["P_mr_N"])[ground]
    flowing = col["V_air_mps"] > BETA_MIN_AIRSPEED_MPS
    m: dict[str, Any] = {
        "success": success,
        "failure_reason": reason,
        "status": status,
        "lifted_off": lifted,
        "t_liftoff_s": _value(lof, "t_s"),
        "V_liftoff_mps": _value(lof, "V_mps"),
        "X_liftoff_m": _value(lof, "X_m"),
        "Y_liftoff_m": _value(lof, "Y_m"),
        "t_rotation_s": _value(rot, "t_s"),
        "V_rotation_mps": _value(rot, "V_mps"),
        "X_rotation_m": _value(rot, "X_m"),
        "t_H_safe_s": _value(safe, "t_s"),
        "V_H_safe_mps": _value(safe, "V_mps"),
        "X_screen_m": None if i_s is None else float(col["X_m"][i_s]),
        "V_screen_mps": None if i_s is None else float(col["V_mps"][i_s]),
        "max_pitch_deg": float(col["pitch_deg"].max()),
        "max_alpha_deg": float(col["alpha_deg"].max()),
        "tail_strike": tail,
        "max_abs_Y_ground_m": float(np.abs(col["Y_m"][ground]).max()) if ground.any() else 0.0,
        "psi_liftoff_deg": _at_event(col, lof, "yaw_deg"),
        "max_abs_beta_deg": float(np.abs(col["beta_deg"][flowing]).max()) if flowing.any()
        else 0.0,
        "max_abs_roll_deg": float(np.abs(col["roll_deg"]).max()),
        "Y_final_m": float(col["Y_m"][-1]),
        "min_main_leg_load_N": float(mains.min()) if mains.size else None,
        "fuel_used_kg": fuel,
        "t_end_s": float(col["t_s"][-1]),
    }
    if closed_loop:
        m["tlc_stability_ok"] = not tlc_violation
    if closed_loop:
        m.update(tracking_metrics(col))
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in m.items()}


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x))) if x.size else 0.0


def tracking_metrics(col: dict[str, np.ndarray]) -> dict[str, Any]:
    """Errors against the nominal (H, V over the whole run) and of alpha against its command
    while the pitch is free (two-wheel and airborne)."""
    dH = col["H_m"] - col["H_ref_m"]
    dV = col["V_mps"] - col["V_ref_mps"]
    free = col["phase"] < 2.5
    d_alpha = (col["alpha_deg"] - col["alpha_cmd_deg"])[free]
    return {
        "H_rms_error_m": _rms(dH),
        "max_abs_H_error_m": float(np.abs(dH).max()),
        "V_rms_error_mps": _rms(dV),
        "max_abs_V_error_mps": float(np.abs(dV).max()),
        "alpha_rms_error_deg": _rms(d_alpha),
        "max_abs_alpha_correction_deg": float(np.abs(col["alpha_cmd_deg"]
                                                     - col["alpha_ref_deg"]).max()),
        "max_abs_delta_e_deg": float(np.abs(col["delta_e_deg"]).max()),
        "max_cond_B_a": float(col["cond_B_a"].max()),
    }
