"""What an agent observes of a run (docs/open-loop.md, A Gymnasium environment): the signals,
each with its unit, where it lies in the run's state, its scale and the bounds of its scaled
value; and what each way a run ends means to an episode."""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.layout.user import N_RUN, Seg

DEG = math.radians(1.0)
# the parts of a run's floats a signal is read from, with their tables
_ARRAYS = {
    "x": (Seg.x, lay.State),
    "aux": (Seg.aux, lay.Aux),
    "u": (Seg.u, lay.Cmd),
    "tel": (Seg.tel, lay.Tel),
}


class Obs(IntEnum):
    """The signals of an observation, in this order: the truth of the run (sensor errors reach
    the laws the agent flies with, not the agent), SI and radians. Each is observed as its value
    over ``scale``, clipped to [``low``, ``high``] (declared ``name = unit, doc, source, scale,
    low, high``; the source ``array.member`` of ``layout``, ``d`` the discrete state)."""

    unit: str
    doc: str
    source: str
    scale: float
    low: float
    high: float

    def __new__(
        cls, unit: str, doc: str, source: str, scale: float, low: float, high: float
    ) -> Obs:
        value = len(cls.__members__)
        member = int.__new__(cls, value)
        member._value_ = value
        member.unit, member.doc, member.source = unit, doc, source
        member.scale, member.low, member.high = scale, low, high
        return member

    V = "m/s", "ground speed", "aux.V", 100.0, 0.0, 3.0
    V_air = "m/s", "airspeed", "aux.V_air", 100.0, 0.0, 3.0
    X = "m", "downrange position", "x.X", 1000.0, -1.0, 10.0
    H = "m", "height of the CG above its rest height", "x.H", 100.0, -1.0, 10.0
    H_dot = "m/s", "climb rate", "x.v_yg", 10.0, -10.0, 10.0
    Y = "m", "lateral offset, positive right", "x.Y", 10.0, -10.0, 10.0
    Y_dot = "m/s", "lateral velocity", "x.v_zg", 10.0, -10.0, 10.0
    alpha = "rad", "angle of attack", "aux.alpha", 10 * DEG, -9.0, 9.0
    beta = "rad", "sideslip", "aux.beta", 10 * DEG, -9.0, 9.0
    theta = "rad", "flight-path angle", "aux.theta", 10 * DEG, -9.0, 9.0
    pitch = "rad", "pitch angle", "aux.pitch", 10 * DEG, -9.0, 9.0
    yaw = "rad", "yaw angle, positive left", "aux.yaw", 10 * DEG, -18.0, 18.0
    roll = "rad", "roll angle, positive right wing down", "aux.roll", 10 * DEG, -18.0, 18.0
    omega_x = "rad/s", "body roll rate", "x.omega_x", 10 * DEG, -10.0, 10.0
    omega_y = "rad/s", "body yaw rate", "x.omega_y", 10 * DEG, -10.0, 10.0
    omega_z = "rad/s", "body pitch rate", "x.omega_z", 10 * DEG, -10.0, 10.0
    delta_e = "rad", "elevator deflection", "x.delta_e", 10 * DEG, -9.0, 9.0
    delta_r = "rad", "rudder deflection", "x.delta_r", 10 * DEG, -9.0, 9.0
    delta_a = "rad", "aileron deflection", "x.delta_a", 10 * DEG, -9.0, 9.0
    delta_nw = "rad", "nose-wheel steering angle", "x.delta_nw", 10 * DEG, -9.0, 9.0
    throttle = "-", "engine setting", "x.throttle", 1.0, -1.0, 2.0
    tail_clearance = "m", "tail point above the runway", "aux.tail_clearance", 1.0, -5.0, 50.0
    alpha_cmd = "rad", "alpha command of the guidance", "u.alpha_cmd", 10 * DEG, -9.0, 9.0
    alpha_ref = "rad", "nominal alpha of the guidance", "tel.alpha_ref", 10 * DEG, -9.0, 9.0
    V_ref = "m/s", "nominal speed of the guidance", "tel.V_ref", 100.0, 0.0, 3.0
    H_ref = "m", "nominal height of the guidance", "tel.H_ref", 100.0, -1.0, 10.0
    H_dot_ref = "m/s", "nominal climb rate of the guidance", "tel.H_dot_ref", 10.0, -10.0, 10.0
    phase = "-", "contact phase: 3 three wheels, 2 two, 1 airborne", "d.phase", 1.0, 1.0, 3.0


N_OBS = len(Obs)
LOW = np.array([s.low for s in Obs], np.float32)
HIGH = np.array([s.high for s in Obs], np.float32)
INV_SCALE = np.array([1.0 / s.scale for s in Obs])
BOUNDS = LOW.astype(np.float64), HIGH.astype(np.float64)  # as the clipping compares


def columns(offsets: np.ndarray) -> np.ndarray:
    """Where each signal lies in a run's state whose parts start at ``offsets``
    (``loop.segments``): its index in the floats ``m``, or -1 - its index in the integers
    ``k`` (the discrete state)."""
    out = np.empty(N_OBS, np.int64)
    for signal in Obs:
        array, member = signal.source.split(".")
        if array == "d":
            out[signal] = -1 - (N_RUN + lay.Disc[member])
        else:
            part, table = _ARRAYS[array]
            out[signal] = offsets[part] + table[member]
    return out


# how each status of the loop ends an episode: RUNNING goes on, time_limit truncates it, any
# other terminates it; safe_altitude is a success, stopped (a rejected takeoff at rest) neither
# a success nor a failure, the others failures
TIME_LIMIT, SAFE_ALTITUDE = int(lay.Status.time_limit), int(lay.Status.safe_altitude)
_NEUTRAL = (lay.Status.RUNNING, lay.Status.time_limit, lay.Status.stopped)
TERMINATED = np.array([s not in (lay.Status.RUNNING, lay.Status.time_limit) for s in lay.Status])
OUTCOME = np.array(
    [1.0 if s == SAFE_ALTITUDE else 0.0 if s in _NEUTRAL else -1.0 for s in lay.Status]
)
REASONS = tuple("running" if s == lay.Status.RUNNING else s.name for s in lay.Status)


def markdown() -> str:
    """The signals as a Markdown table (docs/open-loop.md)."""
    rows = []
    for s in Obs:
        angle = s.unit.startswith("rad")
        scale = f"{s.scale / DEG:g} {s.unit.replace('rad', 'deg')}" if angle else f"{s.scale:g}"
        scale += f" {s.unit}" if not angle and s.unit != "-" else ""
        rows.append(
            f"| {int(s)} | `{s.name}` | {s.unit} | {s.doc} | `{s.source}` | {scale} "
            f"| [{s.low:g}, {s.high:g}] |"
        )
    head = "| # | signal | unit | meaning | source | scale | bounds (scaled) |"
    return "\n".join([head, "|---|---|---|---|---|---|---|", *rows])
