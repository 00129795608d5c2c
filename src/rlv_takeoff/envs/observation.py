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
    over ``scale``, clipped to [``low``, ``high``] (declared ``name = source, scale, low, high``;
    the source ``array.member`` of ``layout``, ``d`` the discrete state, whose unit and doc
    are the signal's)."""

    unit: str
    doc: str
    source: str
    scale: float
    low: float
    high: float

    def __new__(cls, source: str, scale: float, low: float, high: float) -> Obs:
        value = len(cls.__members__)
        member = int.__new__(cls, value)
        member._value_ = value
        array, name = source.split(".")
        declared = lay.Disc[name] if array == "d" else _ARRAYS[array][1][name]
        member.unit, member.doc, member.source = declared.unit, declared.doc, source
        member.scale, member.low, member.high = scale, low, high
        return member

    V = "aux.V", 100.0, 0.0, 3.0
    V_air = "aux.V_air", 100.0, 0.0, 3.0
    X = "x.X", 1000.0, -1.0, 10.0
    H = "x.H", 100.0, -1.0, 10.0
    H_dot = "x.v_yg", 10.0, -10.0, 10.0
    Y = "x.Y", 10.0, -10.0, 10.0
    Y_dot = "x.v_zg", 10.0, -10.0, 10.0
    alpha = "aux.alpha", 10 * DEG, -9.0, 9.0
    beta = "aux.beta", 10 * DEG, -9.0, 9.0
    theta = "aux.theta", 10 * DEG, -9.0, 9.0
    pitch = "aux.pitch", 10 * DEG, -9.0, 9.0
    yaw = "aux.yaw", 10 * DEG, -18.0, 18.0
    roll = "aux.roll", 10 * DEG, -18.0, 18.0
    omega_x = "x.omega_x", 10 * DEG, -10.0, 10.0
    omega_y = "x.omega_y", 10 * DEG, -10.0, 10.0
    omega_z = "x.omega_z", 10 * DEG, -10.0, 10.0
    delta_e = "x.delta_e", 10 * DEG, -9.0, 9.0
    delta_r = "x.delta_r", 10 * DEG, -9.0, 9.0
    delta_a = "x.delta_a", 10 * DEG, -9.0, 9.0
    delta_nw = "x.delta_nw", 10 * DEG, -9.0, 9.0
    throttle = "x.throttle", 1.0, -1.0, 2.0
    tail_clearance = "aux.tail_clearance", 1.0, -5.0, 50.0
    alpha_cmd = "u.alpha_cmd", 10 * DEG, -9.0, 9.0
    alpha_ref = "tel.alpha_ref", 10 * DEG, -9.0, 9.0
    V_ref = "tel.V_ref", 100.0, 0.0, 3.0
    H_ref = "tel.H_ref", 100.0, -1.0, 10.0
    H_dot_ref = "tel.H_dot_ref", 10.0, -10.0, 10.0
    phase = "d.phase", 1.0, 1.0, 3.0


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
