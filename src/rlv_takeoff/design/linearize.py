"""Linearisation at a point of a run (docs/analysis.md): central differences of the equations of
motion (1) (``core.eom.derivatives``) in the coordinates of the pitch or the lateral plane, as
python-control systems, each paired with its ``RunPoint``. The result is the frozen-time
A(t), B(t) of an accelerating trajectory, not a trim point: the other states stay as the run
had them at t. The run is any ``RunLike``: the baseline design linearises its nominal flight
here, below the simulation that flies it.

The full state is rebuilt from the run's log row at t (velocity from V, theta, psi_V; the
quaternion from yaw, pitch, roll; rates, mass, actuators, commands, phase) and the discrete
state from its events. The actuators are linearised without their position and rate limits,
the small-signal model of a surface that is not saturated.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rlv_takeoff.config import override, validate_scenario
from rlv_takeoff.config.keys import nest
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.eom import derivatives
from rlv_takeoff.core.plant.frames import quat_from_euler
from rlv_takeoff.design.pack import Packed, pack
from rlv_takeoff.design.point import Linearized, RunLike, RunPoint

S, C, A = lay.State, lay.Cmd, lay.Aux
PLANES = ("pitch", "lateral")
REL_STEP = 1e-6  # central-difference step, relative to each coordinate's scale below
# the scale of a coordinate's perturbation: angles and rates in rad and rad/s, V in m/s, H, Y m
_SCALE = {"V": 100.0, "H": 10.0, "Y": 10.0}


_Values = dict[str, tuple[float, float]]  # coordinate -> (value, rate)


@dataclass(frozen=True)
class _Plane:
    """The coordinates of one plane in one contact regime: states, inputs (``Cmd`` members),
    outputs, the chart z -> x and the rates and outputs of a full-model evaluation."""

    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    chart: Callable[[RunPoint, np.ndarray], np.ndarray]
    quantities: Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], _Values]
    observe: Callable[[np.ndarray, np.ndarray, np.ndarray], dict[str, float]]

    def values(self, x: np.ndarray, xdot: np.ndarray, aux: np.ndarray, aux0: np.ndarray):
        """(z, dz/dt, y) of a full-model evaluation (x, dx/dt, aux); aux0: at the point."""
        q = self.quantities(x, xdot, aux, aux0)
        measured = self.observe(x, xdot, aux)
        z = np.array([q[name][0] for name in self.states])
        z_dot = np.array([q[name][1] for name in self.states])
        y = np.array([measured[n] if n in measured else q[n][0] for n in self.outputs])
        return z, z_dot, y


# --- the pitch plane -------------------------------------------------------------------------
def _velocity(x: np.ndarray, V: float, theta: float, psi_V: float) -> None:
    x[S.v_xg] = V * math.cos(theta) * math.cos(psi_V)
    x[S.v_yg] = V * math.sin(theta)
    x[S.v_zg] = -V * math.cos(theta) * math.sin(psi_V)


def _attitude(x: np.ndarray, yaw: float, pitch: float, roll: float) -> None:
    x[S.q0 : S.q3 + 1] = quat_from_euler(yaw, pitch, roll)


def _pitch_quantities(
    x: np.ndarray, xdot: np.ndarray, aux: np.ndarray, aux0: np.ndarray
) -> _Values:
    """Every pitch-plane coordinate and its rate. alpha is pitch - theta plus its offset at
    the point: the air-relative alpha there, and in still air everywhere in the plane."""
    V = math.sqrt(x[S.v_xg] ** 2 + x[S.v_yg] ** 2 + x[S.v_zg] ** 2)
    V_dot = (x[S.v_xg] * xdot[S.v_xg] + x[S.v_yg] * xdot[S.v_yg] + x[S.v_zg] * xdot[S.v_zg]) / V
    roll = aux[A.roll]
    # Euler kinematics of the yaw-pitch-roll sequence (docs/model.md §2)
    pitch_dot = x[S.omega_y] * math.sin(roll) + x[S.omega_z] * math.cos(roll)
    offset = aux0[A.alpha] - aux0[A.pitch] + aux0[A.theta]
    return {
        "V": (V, V_dot),
        "alpha": (aux[A.pitch] - aux[A.theta] + offset, pitch_dot - aux[A.theta_dot]),
        "pitch": (aux[A.pitch], pitch_dot),
        "omega_z": (x[S.omega_z], xdot[S.omega_z]),
        "H": (x[S.H], xdot[S.H]),
        "delta_e": (x[S.delta_e], xdot[S.delta_e]),
    }


def _pitch_chart(airborne: bool) -> Callable[[RunPoint, np.ndarray], np.ndarray]:
    def chart(op: RunPoint, z: np.ndarray) -> np.ndarray:
        a, x = op.aux0, op.x0.copy()
        if airborne:
            V, alpha, pitch, omega_z, H, delta_e = z
            theta = a[A.theta] + (pitch - a[A.pitch]) - (alpha - a[A.alpha])
            x[S.H] = H
        else:  # the gear holds the height: theta stays
            V, pitch, omega_z, delta_e = z
            theta = a[A.theta]
        _velocity(x, V, theta, a[A.psi_V])
        _attitude(x, a[A.yaw], pitch, a[A.roll])
        x[S.omega_z], x[S.delta_e] = omega_z, delta_e
        return x

    return chart


def _pitch_plane(airborne: bool) -> _Plane:
    states: tuple[str, ...] = ("V", "alpha", "pitch", "omega_z", "H", "delta_e")
    if not airborne:
        states = ("V", "pitch", "omega_z", "delta_e")
    outputs: tuple[str, ...] = ("alpha", "alpha_dot", "pitch", "omega_z", "V", "delta_e")
    outputs += ("H",) if airborne else ()

    def observe(x: np.ndarray, xdot: np.ndarray, aux: np.ndarray) -> dict[str, float]:
        # what the pitch law measures (core/mpc.py): alpha and alpha' = omega_z - theta'
        return {"alpha": aux[A.alpha], "alpha_dot": x[S.omega_z] - aux[A.theta_dot]}

    return _Plane(
        states, ("delta_e_cmd",), outputs, _pitch_chart(airborne), _pitch_quantities, observe
    )


# --- the lateral plane -----------------------------------------------------------------------
def _lateral_quantities(
    x: np.ndarray, xdot: np.ndarray, aux: np.ndarray, aux0: np.ndarray
) -> _Values:
    """Every lateral coordinate and its rate. beta is yaw - psi_V plus its offset at the
    point (the sideslip there, and against the ground track in the level plane)."""
    pitch, roll = aux[A.pitch], aux[A.roll]
    wx, wy, wz = x[S.omega_x], x[S.omega_y], x[S.omega_z]
    yaw_dot = (wy * math.cos(roll) - wz * math.sin(roll)) / math.cos(pitch)
    vx, vz = x[S.v_xg], x[S.v_zg]
    psi_V_dot = (vz * xdot[S.v_xg] - vx * xdot[S.v_zg]) / (vx * vx + vz * vz)
    offset = aux0[A.beta] - aux0[A.yaw] + aux0[A.psi_V]
    return {
        "beta": (aux[A.yaw] - aux[A.psi_V] + offset, yaw_dot - psi_V_dot),
        "roll": (roll, wx - yaw_dot * math.sin(pitch)),
        "yaw": (aux[A.yaw], yaw_dot),
        "omega_x": (wx, xdot[S.omega_x]),
        "omega_y": (wy, xdot[S.omega_y]),
        "Y": (x[S.Y], xdot[S.Y]),
        "delta_r": (x[S.delta_r], xdot[S.delta_r]),
        "delta_a": (x[S.delta_a], xdot[S.delta_a]),
        "delta_nw": (x[S.delta_nw], xdot[S.delta_nw]),
    }


def _lateral_plane(airborne: bool) -> _Plane:
    states: tuple[str, ...]
    if airborne:
        states = ("beta", "roll", "yaw", "omega_x", "omega_y", "Y", "delta_r", "delta_a")
        inputs: tuple[str, ...] = ("delta_r_cmd", "delta_a_cmd")
    else:  # the gear holds the roll; the nose wheel steers
        states = ("beta", "yaw", "omega_y", "Y", "delta_r", "delta_a", "delta_nw")
        inputs = ("delta_r_cmd", "delta_a_cmd", "delta_nw_cmd")
    outputs = (
        "beta",
        "beta_dot",
        "beta_g",
        "beta_g_dot",
        "gamma_V",
        "gamma_V_dot",
        "omega_x",
        "omega_y",
        "yaw",
        "roll",
        "Y",
    )

    def chart(op: RunPoint, z: np.ndarray) -> np.ndarray:
        a, x = op.aux0, op.x0.copy()
        named = dict(zip(states, z, strict=True))
        roll = named.get("roll", a[A.roll])
        psi_V = a[A.psi_V] + (named["yaw"] - a[A.yaw]) - (named["beta"] - a[A.beta])
        _velocity(x, a[A.V], a[A.theta], psi_V)
        _attitude(x, named["yaw"], a[A.pitch], roll)
        for name in states:
            if name in S.__members__:
                x[S[name]] = named[name]
        return x

    def observe(x: np.ndarray, xdot: np.ndarray, aux: np.ndarray) -> dict[str, float]:
        # what the lateral law measures (core/control.py: _lateral)
        alpha = aux[A.alpha]
        return {
            "beta": aux[A.beta],
            "beta_dot": aux[A.beta_dot],
            "beta_g": aux[A.beta_g],
            "beta_g_dot": aux[A.beta_g_dot],
            "gamma_V": aux[A.gamma_V],
            "gamma_V_dot": x[S.omega_x] * math.cos(alpha) - x[S.omega_y] * math.sin(alpha),
            "omega_x": x[S.omega_x],
            "omega_y": x[S.omega_y],
            "yaw": aux[A.yaw],
            "roll": aux[A.roll],
            "Y": x[S.Y],
        }

    return _Plane(states, inputs, outputs, chart, _lateral_quantities, observe)


@functools.cache
def plane_of(plane: str, phase: lay.Phase) -> _Plane:
    """The coordinates of ``plane`` ("pitch" or "lateral") in contact ``phase``."""
    if plane not in PLANES:
        raise ValueError(f"plane {plane!r}: expected one of {', '.join(PLANES)}")
    if plane == "pitch" and phase == lay.Phase.THREE_WHEEL:
        raise ValueError("on three wheels the gear holds the pitch: there is no pitch plane")
    airborne = phase == lay.Phase.AIRBORNE
    return _pitch_plane(airborne) if plane == "pitch" else _lateral_plane(airborne)


# --- the operating point -----------------------------------------------------------------------
def _parameters(result: RunLike, overrides: Mapping[str, Any] | None) -> tuple[np.ndarray, Packed]:
    """(p, packed) of the run, with ``overrides`` applied to the model (a what-if truth at the
    run's own operating point). The actuators' limits are lifted (small signals)."""
    scenario, vehicle = result.scenario, result.vehicle
    if overrides:
        changed = override(scenario, **nest(overrides))
        fresh_vehicle = any(key.startswith("vehicle.") for key in overrides)
        scenario, vehicle = validate_scenario(changed, None if fresh_vehicle else vehicle)
    packed = pack(scenario, vehicle, nominal=result.nominal, schedules=result.schedules)
    p = packed.p.copy()
    for _, _, limit, rate, *_ in lay.ACTUATORS:
        p[limit], p[rate] = math.inf, math.inf
    return p, packed


def _row_state(
    result: RunLike, log: np.ndarray, packed: Packed
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, u, d) of the core rebuilt from a log row (SI and radians) and the run's events."""
    L = lay.Log
    t = log[L.t_s]
    x = packed.x0.copy()
    x[S.X], x[S.H], x[S.Y] = log[L.X_m], log[L.H_m], log[L.Y_m]
    _velocity(x, log[L.V_mps], log[L.theta_deg], log[L.psi_V_deg])
    _attitude(x, log[L.yaw_deg], log[L.pitch_deg], log[L.roll_deg])
    x[S.omega_x], x[S.omega_y] = log[L.omega_x_deg_s], log[L.omega_y_deg_s]
    x[S.omega_z], x[S.m] = log[L.omega_z_deg_s], log[L.mass_kg]
    x[S.delta_e], x[S.delta_r] = log[L.delta_e_deg], log[L.delta_r_deg]
    x[S.delta_a], x[S.delta_nw] = log[L.delta_a_deg], log[L.delta_nw_deg]
    x[S.throttle] = log[L.throttle]
    u = np.zeros(lay.N_U)
    for column, member in lay.LOG_FROM_U:  # every command and the turbulence is logged
        u[member] = log[column]
    d = packed.d0.copy()
    d[lay.Disc.phase], d[lay.Disc.gear_down] = int(log[L.phase]), int(log[L.gear_down])
    d[lay.Disc.decision], d[lay.Disc.faults_on] = int(log[L.decision]), int(log[L.faults_on])
    happened = {e["event"]: e["t_s"] for e in result.events if e["t_s"] <= t}
    d[lay.Disc.wind_on] |= "crosswind_onset" in happened
    d[lay.Disc.past_V1] = "V1" in happened
    if "engine_failure" in happened:
        d[lay.Disc.engine_failed] = 1
        x[S.t_fail] = t - happened["engine_failure"]
    return x, u, d


def operating_points(
    result: RunLike,
    times: np.ndarray,
    plane: str = "pitch",
    overrides: Mapping[str, Any] | None = None,
) -> list[RunPoint]:
    """The points of ``result``'s log rows nearest to ``times`` [s], in ``plane``'s
    coordinates; ``overrides`` change the model there (``linearize``)."""
    if result.data.shape[0] == 0:
        raise ValueError(f"the run has no rows to linearise at ({result.status})")
    log_t = result.column("t_s")
    outside = [t for t in times if not log_t[0] <= t <= log_t[-1]]
    if outside:
        span = f"[{log_t[0]:.3f}, {log_t[-1]:.3f}] s"
        raise ValueError(f"t = {outside[0]} s: outside the run, {span}")
    p, packed = _parameters(result, overrides)
    points = []
    # the log's columns in ``Log`` order: a run with perfect sensors has no measured ones,
    # which the rebuilt state does not read
    present = [lay.Log[name] for name in result.columns]
    for t in times:
        row = int(np.argmin(np.abs(log_t - t)))
        log = np.zeros(lay.N_L)
        log[present] = result.data[row]
        log /= np.array(lay.LOG_SCALE)  # SI and radians
        x, u, d = _row_state(result, log, packed)
        xdot, aux = np.empty(lay.N_X), np.empty(lay.N_A)
        derivatives(x, u, d, p, xdot, aux)
        phase = lay.Phase(int(d[lay.Disc.phase]))
        coords = plane_of(plane, phase)
        z0 = coords.values(x, xdot, aux, aux)[0]
        v0 = np.array([u[C[name]] for name in coords.inputs])
        points.append(
            RunPoint(
                float(log_t[row]), aux[A.V], phase, x, u, d, p, plane, z0, v0, aux, log, packed.tab
            )
        )
    return points


def evaluate(op: RunPoint, z: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(dz/dt, y) of the full model at plane coordinates ``z`` and inputs ``v``."""
    coords = plane_of(op.plane, op.phase)
    x = coords.chart(op, z)
    u = op.u0.copy()
    for name, value in zip(coords.inputs, v, strict=True):
        u[C[name]] = value
    xdot, aux = np.empty(lay.N_X), np.empty(lay.N_A)
    derivatives(x, u, op.d, op.p, xdot, aux)
    _, z_dot, y = coords.values(x, xdot, aux, op.aux0)
    return z_dot, y


def _steps(names: tuple[str, ...]) -> np.ndarray:
    return np.array([REL_STEP * _SCALE.get(name, 1.0) for name in names])


def jacobians(
    op: RunPoint, step: float = 1.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) by central differences at ``op``, the steps ``step`` times the default."""
    coords = plane_of(op.plane, op.phase)
    columns = []
    for base, steps in ((op.z0, _steps(coords.states)), (op.v0, _steps(coords.inputs))):
        for j, h in enumerate(steps * step):
            e = np.zeros_like(base)
            e[j] = h
            if base is op.z0:
                hi, lo = evaluate(op, op.z0 + e, op.v0), evaluate(op, op.z0 - e, op.v0)
            else:
                hi, lo = evaluate(op, op.z0, op.v0 + e), evaluate(op, op.z0, op.v0 - e)
            columns.append(np.concatenate([hi[0] - lo[0], hi[1] - lo[1]]) / (2.0 * h))
    J = np.array(columns).T
    n = len(coords.states)
    return J[:n, :n], J[:n, n:], J[n:, :n], J[n:, n:]


def named(op: RunPoint, name: str) -> dict[str, Any]:
    """The keyword arguments that name a system's signals in ``op``'s plane (and the system)."""
    coords = plane_of(op.plane, op.phase)
    return {
        "states": list(coords.states),
        "inputs": list(coords.inputs),
        "outputs": list(coords.outputs),
        "name": name,
    }


def linearized(
    result: RunLike,
    times: np.ndarray,
    plane: str = "pitch",
    overrides: Mapping[str, Any] | None = None,
) -> list[Linearized]:
    """The linearisations of (1) at the log rows of ``result`` nearest to ``times`` [s], in
    ``plane``'s coordinates, as ``control.StateSpace`` with named signals (SI units, radians),
    each with its point; ``overrides`` (dotted keys) change the model there (a what-if
    truth at the run's own operating point)."""
    import control as ct  # on use: python-control takes 1 s to import

    out = []
    for op in operating_points(result, times, plane, overrides):
        name = f"{plane}_t{op.t:.2f}".replace(".", "_")
        out.append(Linearized(ct.ss(*jacobians(op), **named(op, name)), op))
    return out
