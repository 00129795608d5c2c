"""Takeoff metrics from a recorded run (FAR/CS-25 vocabulary where it applies).

A metric that the run did not measure is None (null in metrics.json, "–" in tables): the
lift-off point of a run that never lifted off, the height error of a run whose nominal and
vehicle never left the runway, the sideslip of a run that never had airflow. The metrics of
the rows come from the running statistics the compiled loop keeps of every row it makes
(``layout.Stat``), so they are the same at any log rate.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Any, Literal, NamedTuple

import numpy as np

from rlv_takeoff.core.layout import (
    BETA_MIN_AIRSPEED_MPS,
    LOG_SCALE,
    SCREEN_HEIGHT_M,
    STAT_COLUMN,
    STAT_INITIAL,
    STAT_REDUCE,
    STAT_SPEC,
    Decision,
    Reduce,
    Stat,
    Status,
)
from rlv_takeoff.core.layout.state import FAILURES

# statuses that cut a run short: what a run that is not a takeoff can fail by
# a user law ended it (docs/open-loop.md): it failed, gave a command not finite, or raised
USER_LAW_FAILURES = ("user_law_failed", "user_law_non_finite", "user_law_error")
ABORTED = ("non_finite_state", "log_full", "unknown_law", *USER_LAW_FAILURES)
DESIGN_FAILED = "nominal_design_failed"
RUNNING = Status.RUNNING.name  # a run not ended yet
# the log's decision column: a core/layout.py Decision, by name (none before a failure)
DECISIONS = {d.value: d.name.lower() for d in Decision if d != Decision.NONE}


class Metric(NamedTuple):
    """A metric's declaration: its unit, what it is, and its type: a number (``float``, None
    when not measured), a count (``int``), a yes/no (``bool``) or words (``str``), as in
    metrics.json and the columns of a campaign's table."""

    unit: str
    doc: str
    type: Literal["float", "int", "bool", "str"] = "float"


# every metric, computed by ``takeoff_metrics``; metrics.json holds them in this order,
# docs/metrics.md lists them (a test checks both)
METRICS: dict[str, Metric] = {
    "outcome": Metric(
        "-",
        "success, failure or stopped (a rejected takeoff stopped on the runway); "
        "completed for a run that is no takeoff; running for one not ended yet (a Simulator's)",
        "str",
    ),
    "takeoff": Metric(
        "-", "the run starts on the runway (else it gets no takeoff verdict)", "bool"
    ),
    "success": Metric(
        "-", "a safe outcome: the safe altitude after a lift-off, or stopped", "bool"
    ),
    "failure_reason": Metric("-", "why it failed, in words (null on success)", "str"),
    "status": Metric("-", "how the run ended (core/layout.py Status)", "str"),
    "lifted_off": Metric("-", "it left the runway", "bool"),
    "t_liftoff_s": Metric("s", "the lift-off: the last one, after which it stays airborne"),
    "V_liftoff_mps": Metric("m/s", "ground speed at the last lift-off"),
    "X_liftoff_m": Metric("m", "distance from brake release to the last lift-off"),
    "Y_liftoff_m": Metric("m", "lateral offset at the last lift-off"),
    "t_first_liftoff_s": Metric("s", "the first lift-off (earlier than the last after a skip)"),
    "V_first_liftoff_mps": Metric("m/s", "ground speed at the first lift-off"),
    "X_first_liftoff_m": Metric("m", "distance to the first lift-off"),
    "recontacts": Metric(
        "-", "touch-downs of the main gear after a lift-off (0: a clean takeoff)", "int"
    ),
    "t_rotation_s": Metric("s", "the nose wheel leaves the runway (the first time)"),
    "V_rotation_mps": Metric("m/s", "ground speed at the rotation"),
    "X_rotation_m": Metric("m", "distance at the rotation"),
    "t_H_safe_s": Metric("s", "the safe altitude (run.stop_at_H_m) is reached"),
    "t_engine_failure_s": Metric("s", "an engine fails"),
    "V_EF_mps": Metric("m/s", "airspeed at the engine failure"),
    "V_recognition_mps": Metric("m/s", "airspeed when the failure is recognised"),
    "X_recognition_m": Metric("m", "distance when the failure is recognised"),
    "decision": Metric(
        "-", "go or stop after a recognised engine failure (null before one)", "str"
    ),
    "X_stop_m": Metric("m", "where a rejected takeoff stopped"),
    "V_H_safe_mps": Metric("m/s", "ground speed at the safe altitude"),
    "X_screen_m": Metric(
        "m",
        f"distance at the {SCREEN_HEIGHT_M} m (35 ft) screen height of the CG, "
        "the first step airborne at or above it after the last lift-off",
    ),
    "V_screen_mps": Metric("m/s", "ground speed at the screen height"),
    "max_pitch_deg": Metric("deg", "largest pitch"),
    "max_alpha_deg": Metric("deg", "largest angle of attack"),
    "tail_strike": Metric("-", "the run ended in a tail strike", "bool"),
    "min_tail_clearance_m": Metric("m", "least height of the tail point above the runway"),
    "max_abs_Y_ground_m": Metric("m", "largest lateral offset on the runway"),
    "psi_liftoff_deg": Metric("deg", "yaw at the last lift-off"),
    "max_abs_beta_deg": Metric(
        "deg", f"largest sideslip above {BETA_MIN_AIRSPEED_MPS} m/s airspeed"
    ),
    "max_abs_roll_deg": Metric("deg", "largest roll"),
    "Y_final_m": Metric("m", "lateral offset at the end"),
    "min_main_leg_load_N": Metric("N", "least load of a main leg on the runway"),
    "fuel_used_kg": Metric("kg", "propellant burnt"),
    "t_end_s": Metric("s", "time at the end of the run"),
}
# the closed loop's: the TLC check (22)-(23) and the errors against the nominal
TRACKING: dict[str, Metric] = {
    "tlc_stability_ok": Metric("-", "(22)-(23) held at every guidance tick", "bool"),
    "H_rms_error_m": Metric(
        "m",
        "rms height error, once the nominal or the vehicle has left the runway (else null)",
    ),
    "max_abs_H_error_m": Metric("m", "largest height error (as H_rms_error_m)"),
    "V_rms_error_mps": Metric("m/s", "rms speed error over the run"),
    "max_abs_V_error_mps": Metric("m/s", "largest speed error"),
    "alpha_rms_error_deg": Metric(
        "deg",
        "rms alpha error against its command, the pitch free (two wheels or airborne)",
    ),
    "max_abs_alpha_correction_deg": Metric("deg", "largest TLC alpha correction, airborne"),
    "max_abs_delta_e_deg": Metric("deg", "largest elevator"),
    "max_abs_delta_r_deg": Metric("deg", "largest rudder"),
    "max_cond_B_a": Metric("-", "largest cond(B_a) of TLC, airborne"),
}
# what a closed-loop run's metrics say of its nominal (``flight.nominal_metrics``)
NOMINAL: dict[str, Metric] = {
    "V_R_nominal_mps": Metric("m/s", "rotation speed the nominal was flown with"),
    "t_liftoff_nominal_s": Metric("s", "lift-off of the nominal"),
    "V_nose_lift_authority_mps": Metric(
        "m/s", "lowest speed at which full nose-up elevator unloads the nose wheel"
    ),
}
# every metric a run may carry, by name: the columns of a campaign's table (campaign/store.py)
SCHEMA: dict[str, Metric] = {**METRICS, **TRACKING, **NOMINAL}


def _first(events: list[dict[str, Any]], name: str) -> dict[str, Any] | None:
    return next((e for e in events if e["event"] == name), None)


def _last(events: list[dict[str, Any]], name: str) -> dict[str, Any] | None:
    return next((e for e in reversed(events) if e["event"] == name), None)


def _value(e: dict[str, Any] | None, key: str) -> float | None:
    return None if e is None else e[key]


def _stat(stats: np.ndarray, which: Stat) -> float | None:
    """A running statistic in the log's output units (degrees for a column in degrees); None
    if no row counted (an extreme at its identity, a first or last value not yet)."""
    scale = LOG_SCALE[STAT_SPEC[which, STAT_COLUMN]]
    if STAT_SPEC[which, STAT_REDUCE] == Reduce.SUM_SQ:
        scale *= scale
    value = float(stats[which]) * scale
    return value if math.isfinite(value) else None


def _rms(stats: np.ndarray, sum_sq: Stat, count: Stat) -> float | None:
    n, total = stats[count], _stat(stats, sum_sq)
    return None if n == 0 or total is None else math.sqrt(total / n)


def no_rows() -> np.ndarray:
    """The running statistics of a run that made no row (nothing was flown)."""
    return STAT_INITIAL.copy()


# what sets an event off, for a run whose events filled the record
_CHATTER_HINTS = {
    "nose_wheel_liftoff": "the pitch command near the ground attitude: guidance.alpha_limits_deg "
    "(degrees), the elevator schedule, control.pitch_hold",
    "liftoff": "the lift near the weight on the runway: uncertainty.lift, nominal.V_R_mps, "
    "vehicle.gear.H_recontact_tol_m",
}
_CHATTER_HINTS["nose_wheel_touchdown"] = _CHATTER_HINTS["nose_wheel_liftoff"]
_CHATTER_HINTS["ground_contact_after_liftoff"] = _CHATTER_HINTS["liftoff"]


def chattered(events: list[dict[str, Any]]) -> str:
    """The failure reason of a run whose events filled the record: which event fired most,
    how often, and what to check."""
    counts = Counter(e["event"] for e in events)
    if not counts:
        return FAILURES["log_full"]
    name, n = counts.most_common(1)[0]
    hint = _CHATTER_HINTS.get(name, "the keys that drive it")
    return f"recorder full: {len(events)} events, {name} {n} times: it chatters; check {hint}"


def outcome(takeoff: bool, success: bool, status: str) -> str:
    """ "success" or "failure" of a takeoff, "stopped" for a rejected takeoff that stopped on
    the runway (a safe outcome); a run that does not start on the runway (a verification case
    in the air) is no takeoff: "completed" if it ran to its end; "running" before the end of a
    run flown step by step (``Simulator.result``)."""
    if status == RUNNING:
        return "running"
    if takeoff:
        if status == "stopped":
            return "stopped"
        return "success" if success else "failure"
    return "failure" if status in ABORTED else "completed"


def takeoff_metrics(
    stats: np.ndarray,
    events: list[dict[str, Any]],
    status: str,
    *,
    takeoff: bool = True,
    closed_loop: bool = False,
) -> dict[str, Any]:
    """The metrics of ``METRICS`` (and ``TRACKING`` for the closed loop) from the running
    statistics of every row (``layout.Stat``, so they hold at any log rate) and the events.
    The lift-off is the last one, after which the vehicle stays airborne; the first one and
    the touch-downs between are metrics of their own. ``takeoff``: the run starts on the
    runway (else it gets no takeoff verdict). ``success`` is a safe outcome: the safe
    altitude after a lift-off, or a rejected takeoff stopped on the runway."""
    lof, first = _last(events, "liftoff"), _first(events, "liftoff")
    rot, safe = _first(events, "nose_wheel_liftoff"), _first(events, "safe_altitude")
    lifted = lof is not None
    stopped = _first(events, "stopped")
    success = (status == "safe_altitude" and lifted) or status == "stopped"
    reason = None if success or status == RUNNING else FAILURES.get(status, status)
    if status == "log_full":
        reason = chattered(events)
    if status == "safe_altitude" and not lifted:
        reason = "reached the safe altitude without a lift-off from the runway"
    result = outcome(takeoff, success, status)
    if not takeoff:
        reason = reason if result == "failure" else None
    screened = takeoff and lifted  # the 35 ft screen: measured only after a lift-off
    failed, recognised = _first(events, "engine_failure"), _first(events, "recognition")
    rows = stats[Stat.rows] > 0
    decision = DECISIONS.get(int(stats[Stat.decision_last])) if rows else None
    mass_first, mass_last = _stat(stats, Stat.mass_first), _stat(stats, Stat.mass_last)
    loads = [v for v in (_stat(stats, Stat.P_ml_min), _stat(stats, Stat.P_mr_min)) if v is not None]
    m: dict[str, Any] = {
        "outcome": result,
        "takeoff": takeoff,
        "success": success if takeoff and status != RUNNING else None,
        "failure_reason": reason,
        "status": status,
        "lifted_off": lifted if takeoff else None,
        "t_liftoff_s": _value(lof, "t_s"),
        "V_liftoff_mps": _value(lof, "V_mps"),
        "X_liftoff_m": _value(lof, "X_m"),
        "Y_liftoff_m": _value(lof, "Y_m"),
        "t_first_liftoff_s": _value(first, "t_s"),
        "V_first_liftoff_mps": _value(first, "V_mps"),
        "X_first_liftoff_m": _value(first, "X_m"),
        "recontacts": (
            sum(e["event"] == "ground_contact_after_liftoff" for e in events) if takeoff else None
        ),
        "t_rotation_s": _value(rot, "t_s"),
        "V_rotation_mps": _value(rot, "V_mps"),
        "X_rotation_m": _value(rot, "X_m"),
        "t_H_safe_s": _value(safe, "t_s"),
        "t_engine_failure_s": _value(failed, "t_s"),
        "V_EF_mps": _value(failed, "V_air_mps"),
        "V_recognition_mps": _value(recognised, "V_air_mps"),
        "X_recognition_m": _value(recognised, "X_m"),
        "decision": decision,
        "X_stop_m": _value(stopped, "X_m"),
        "V_H_safe_mps": _value(safe, "V_mps"),
        "X_screen_m": _stat(stats, Stat.screen_X) if screened else None,
        "V_screen_mps": _stat(stats, Stat.screen_V) if screened else None,
        "max_pitch_deg": _stat(stats, Stat.pitch_max),
        "max_alpha_deg": _stat(stats, Stat.alpha_max),
        "tail_strike": status == "tail_strike",
        "min_tail_clearance_m": _stat(stats, Stat.tail_clearance_min) if takeoff else None,
        "max_abs_Y_ground_m": _stat(stats, Stat.Y_ground_max),
        "psi_liftoff_deg": _value(lof, "yaw_deg"),
        "max_abs_beta_deg": _stat(stats, Stat.beta_max),
        "max_abs_roll_deg": _stat(stats, Stat.roll_max),
        "Y_final_m": _stat(stats, Stat.Y_last),
        "min_main_leg_load_N": min(loads) if loads else None,
        "fuel_used_kg": None if mass_first is None or mass_last is None else mass_first - mass_last,
        "t_end_s": _stat(stats, Stat.t_last),
    }
    if closed_loop:
        m["tlc_stability_ok"] = bool(stats[Stat.tlc_violation_max] == 0.0) if rows else None
        m.update(tracking_metrics(stats))
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in m.items()}


def tracking_metrics(stats: np.ndarray) -> dict[str, Any]:
    """Errors against the nominal: V over the whole run; H over the whole run once the nominal
    or the vehicle has left the runway (else not measured); alpha against its command while
    the pitch is free (two-wheel and airborne); the alpha correction and cond(B_a) of TLC,
    which act only airborne."""
    H_ref_max = _stat(stats, Stat.H_ref_max)
    climbing = (H_ref_max is not None and H_ref_max > 0.0) or stats[Stat.air_rows] > 0
    return {
        "H_rms_error_m": _rms(stats, Stat.dH_sq, Stat.rows) if climbing else None,
        "max_abs_H_error_m": _stat(stats, Stat.dH_max) if climbing else None,
        "V_rms_error_mps": _rms(stats, Stat.dV_sq, Stat.rows),
        "max_abs_V_error_mps": _stat(stats, Stat.dV_max),
        "alpha_rms_error_deg": _rms(stats, Stat.d_alpha_sq, Stat.free_rows),
        "max_abs_alpha_correction_deg": _stat(stats, Stat.alpha_correction_max),
        "max_abs_delta_e_deg": _stat(stats, Stat.delta_e_max),
        "max_abs_delta_r_deg": _stat(stats, Stat.delta_r_max),
        "max_cond_B_a": _stat(stats, Stat.cond_B_a_max),
    }


def markdown_table() -> str:
    """Every metric as a Markdown table (name, unit, meaning), for docs/metrics.md."""
    rows = [f"| `{k}` | {m.unit} | {m.doc} |" for k, m in {**METRICS, **TRACKING}.items()]
    return "\n".join(["| metric | unit | meaning |", "|---|---|---|", *rows])
