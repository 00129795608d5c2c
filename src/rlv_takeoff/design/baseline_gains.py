"""Design of the baseline laws (docs/controllers.md): gain tables against the airspeed for the
LQR and PID pitch laws and the PID and LQR lateral laws of ``core.gnc.feedback``, each a
function of the plants it is designed on (``Basis``: the linearisations of the nominal program
as designed, flown, with the attitude controlled). The registry (``controllers``) names each
law's design; ``schedules`` makes them.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.point import Linearized

RAD = math.pi / 180.0
# Bryson's rule: Q = diag(1 / z_max^2), R = diag(1 / u_max^2) with the largest acceptable
# excursions. Pitch: 2 deg of alpha (pitch on two wheels), 5 deg/s of rate, 30 deg of
# elevator (its state and its command, the elevator's travel)
PITCH_MAX = (2.0 * RAD, 5.0 * RAD, 30.0 * RAD)
PITCH_INPUT_MAX = 30.0 * RAD
# lateral: the paper's sideslip command limit (lateral.beta_max_deg's default, 3 deg) of
# sideslip error, 5 deg of roll, 10 deg/s of roll and yaw rate; the largest angular
# accelerations are what the effectors give at the point (rudder and nose wheel in yaw,
# ailerons in roll, at their limits). The rate loop's pole is about a_max / rate_max: at
# 10 deg/s the fastest closed-loop pole is 7-24 rad/s, near the actuators' bandwidth
# 1/tau = 20 rad/s, which the allocated plane leaves out; at 5 deg/s it was 17-49 rad/s and
# that loop rolled 5 deg and struck the tail in moderate turbulence (docs/controllers.md)
LATERAL_MAX = (3.0 * RAD, 5.0 * RAD, 10.0 * RAD, 10.0 * RAD)
# pole placement of the PID laws: a dominant pair at omega_n, zeta (the response of the
# paper's closed form (28), omega_n = 3.07 rad/s, zeta = 0.71) and the integral's real pole
PID_OMEGA_N = 3.0  # rad/s
PID_ZETA = 0.7
PID_INTEGRAL_POLE = 0.5  # rad/s
REGIMES = (False, True)  # the runway, then airborne (whether the table is the airborne one)


def pid_poles() -> np.ndarray:
    """The closed-loop poles the PID laws are placed at: -zeta omega_n +- j omega_n
    sqrt(1 - zeta^2) and -p_i."""
    wd = PID_OMEGA_N * math.sqrt(1.0 - PID_ZETA**2)
    re = -PID_ZETA * PID_OMEGA_N
    return np.array([complex(re, wd), complex(re, -wd), -PID_INTEGRAL_POLE])


def _block(G, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    s = G.state_labels
    idx = [s.index(n) for n in names]
    return G.A[np.ix_(idx, idx)], G.B[idx, :]


def pitch_model(G) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the short period and the elevator actuator: the states [angle, omega_z,
    delta_e] (angle: alpha airborne, the pitch on two wheels), input delta_e_cmd. The speed
    and the height are the guidance's."""
    angle = "alpha" if "alpha" in G.state_labels else "pitch"
    return _block(G, (angle, "omega_z", "delta_e"))


def pitch_lqr(G) -> np.ndarray:
    """K = lqr(A, B, Q, R) of ``pitch_model`` with Bryson's weights (PITCH_MAX)."""
    A, B = pitch_model(G)
    Q = np.diag(1.0 / np.square(PITCH_MAX))
    import control as ct  # on use: python-control takes 1 s to import

    return ct.lqr(A, B, Q, np.array([[1.0 / PITCH_INPUT_MAX**2]]))[0][0]


def pitch_pid_model(G) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the short period with the actuator at its steady state (delta_e =
    delta_e_cmd: its lag is 0.05 s, against a 3 rad/s loop), states [angle, omega_z], and
    the integral of the angle: z = [e, omega_z, int e]."""
    A3, B3 = pitch_model(G)
    # the actuator's steady gain -A[d, d]^-1 B[d] is 1: its column is the elevator's effect
    B2 = A3[:2, 2:3] * (-B3[2, 0] / A3[2, 2])
    A = np.zeros((3, 3))
    A[:2, :2], A[2, 0] = A3[:2, :2], 1.0
    return A, np.vstack([B2, [[0.0]]])


def pitch_pid(G) -> np.ndarray:
    """[k_p, k_d, k_i] of u = -K z on ``pitch_pid_model``, the poles placed at ``pid_poles``
    (Ackermann's formula: one input, three states)."""
    A, B = pitch_pid_model(G)
    import control as ct

    return np.asarray(ct.place(A, B, pid_poles()))[0]


def lateral_model(G, vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, a_max) of the plane the allocation flies: its yaw and roll acceleration
        demands are met (it inverts the modelled moments), so omega_y' = a_y, omega_x' = a_x, and
        the kinematic rows of the sideslip (and roll) stay those of the linearisation. States
        [beta, roll, omega_x, omega_y] airborne (inputs a_y, a_x), [beta, omega_y] on the runway
        (input a_y); a_max: the accelerations the effectors give at ``vehicle``'s limits (the
    linearisation lifts them)."""
    airborne = "roll" in G.state_labels
    names = ("beta", "roll", "omega_x", "omega_y") if airborne else ("beta", "omega_y")
    A, _ = _block(G, names)
    A[[names.index(r) for r in names if r.startswith("omega")], :] = 0.0
    B = np.zeros((len(names), 2 if airborne else 1))
    B[names.index("omega_y"), 0] = 1.0
    s, act = G.state_labels, vehicle.actuators
    yaw = [("delta_r", act.rudder)] + ([] if airborne else [("delta_nw", act.nose_wheel)])
    a_max = [sum(abs(G.A[s.index("omega_y"), s.index(d)]) * a.max_deg * RAD for d, a in yaw)]
    if airborne:
        B[names.index("omega_x"), 1] = 1.0
        a_max.append(abs(G.A[s.index("omega_x"), s.index("delta_a")]) * act.aileron.max_deg * RAD)
    return A, B, np.array(a_max)


def lateral_lqr(G, vehicle: Vehicle) -> np.ndarray:
    """K = lqr(A, B, Q, R) of ``lateral_model`` with Bryson's weights (LATERAL_MAX, a_max),
    flattened row by row."""
    A, B, a_max = lateral_model(G, vehicle)
    z_max = LATERAL_MAX if A.shape[0] == 4 else (LATERAL_MAX[0], LATERAL_MAX[3])
    Q = np.diag(1.0 / np.square(z_max))
    import control as ct

    return np.asarray(ct.lqr(A, B, Q, np.diag(1.0 / np.square(a_max)))[0]).ravel()


def lateral_pid() -> tuple[np.ndarray, np.ndarray]:
    """The lateral PID gains (runway [k_p, k_d, k_i], airborne with the roll PD [k_pr, k_dr]):
    pole placement on the double integrator the allocation makes of each channel,
    s^3 + k_d s^2 + k_p s + k_i = (s^2 + 2 zeta w s + w^2)(s + p_i) and s^2 + k_dr s + k_pr =
    s^2 + 2 zeta w s + w^2."""
    w, z, pi = PID_OMEGA_N, PID_ZETA, PID_INTEGRAL_POLE
    yaw = [w * w + 2.0 * z * w * pi, 2.0 * z * w + pi, w * w * pi]
    return np.array(yaw), np.array([*yaw, w * w, 2.0 * z * w])


class Basis(Protocol):
    """What a law's gain design reads (``schedules.Basis`` is one): the scenario, the vehicle
    and the plants of the nominal run as designed, linearised in one plane and contact regime
    (airborne, or on the runway from the speed V_from), each with its point."""

    @property
    def scenario(self) -> Scenario: ...
    @property
    def vehicle(self) -> Vehicle: ...

    def plants(self, plane: str, airborne: bool, V_from: float = 0.0) -> list[Linearized]:
        """The plants at evenly spaced times of the regime, the attitude controlled."""
        ...


Tables = tuple[np.ndarray, np.ndarray]  # (runway, airborne): airspeeds, then a row per gain


def table(plants: list[Linearized], law: Callable[[Any], np.ndarray]) -> np.ndarray:
    """The gain table of ``law`` (a function of a plant) over ``plants``: their airspeeds,
    then a row per gain."""
    V = [plant.point.aux0[lay.Aux.V_air] for plant in plants]
    return np.vstack([V, np.array([law(plant.system) for plant in plants]).T])


def scheduled(
    basis: Basis, plane: str, law: Callable[[Any], np.ndarray], V_from: float = 0.0
) -> Tables:
    """The tables of ``law`` on the runway and airborne (``REGIMES``)."""
    runway, airborne = (table(basis.plants(plane, air, V_from), law) for air in REGIMES)
    return runway, airborne


def design_pitch_lqr(basis: Basis) -> Tables:
    """The pitch LQR's gains (``pitch_lqr``) along the nominal, on two wheels and airborne."""
    return scheduled(basis, "pitch", pitch_lqr)


def design_pitch_pid(basis: Basis) -> Tables:
    """The pitch PID's gains (``pitch_pid``) along the nominal, on two wheels and airborne."""
    return scheduled(basis, "pitch", pitch_pid)


def design_lateral_lqr(basis: Basis) -> Tables:
    """The lateral LQR's gains (``lateral_lqr``) along the nominal from the speed where the
    lateral laws start (the sideslip means nothing at rest), on the runway and airborne."""
    V_on = max(basis.scenario.lateral.V_on_mps, 1.0)
    law = functools.partial(lateral_lqr, vehicle=basis.vehicle)
    return scheduled(basis, "lateral", law, V_on)


def design_lateral_pid(basis: Basis) -> Tables:
    """The lateral PID's gains (``lateral_pid``): one breakpoint, they hold at every speed."""
    runway, airborne = (np.concatenate([[0.0], k])[:, None] for k in lateral_pid())
    return runway, airborne
