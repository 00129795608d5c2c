"""The laws as LTI systems at a point of a run (docs/analysis.md): for each law of the
registry (``controllers``) a function of the ``RunPoint`` that returns a ``control.StateSpace``
from its references and the plant outputs it measures (the names of ``linearize``'s outputs)
to the commands (the plant's inputs). Saturations and rate limits are left out (small
signals), and the moments of the controllers' model that the laws cancel are frozen at the
point: only the gains of the law and the model's mapping to the surfaces remain.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.gnc.allocation import allocate
from rlv_takeoff.core.gnc.mpc import modelled_moments
from rlv_takeoff.core.gnc.tables import table_at
from rlv_takeoff.design.point import RunPoint

Par, S, A = lay.Par, lay.State, lay.Aux


def _static(gains: np.ndarray, inputs: list[str], outputs: list[str], name: str) -> Any:
    import control as ct  # on use: python-control takes 1 s to import

    return ct.ss([], [], [], gains, inputs=inputs, outputs=outputs, name=name)


def mpc_gains(p: np.ndarray, lateral: bool = False) -> tuple[float, float]:
    """(K_p, K_d) of the closed form (28) as the LTI law u = K_p (y_c - y) - K_d y' (29):
    the sums of the first row g (``gains.mpc_first_row``, packed as ``mpc_sum_g``,
    ``mpc_sum_gk``): K_p = sum g_k, K_d = h sum k g_k."""
    h = p[Par.control_period]
    if lateral:
        return p[Par.latmpc_sum_g], h * p[Par.latmpc_sum_gk]
    return p[Par.mpc_sum_g], h * p[Par.mpc_sum_gk]


def _moment_slopes(op: RunPoint) -> tuple[float, float]:
    """(dM_F0/d alpha, dM_F0/d omega_z) of the controllers' model at the point, by central
    differences of ``mpc.modelled_moments``; on the runway the pitch moves with alpha (the
    thrust's share of the main-gear load)."""
    h = 1e-6
    slopes = []
    for array, entries in (("aux", (A.alpha, A.pitch)), ("x", (S.omega_z,))):
        moved = []
        for sign in (1.0, -1.0):
            x, aux = op.x0.copy(), op.aux0.copy()
            target = aux if array == "aux" else x
            for k in entries if op.phase != lay.Phase.AIRBORNE else entries[:1]:
                target[k] += sign * h
            moved.append(modelled_moments(x, aux, op.d, op.p)[0])
        slopes.append((moved[0] - moved[1]) / (2.0 * h))
    return slopes[0], slopes[1]


def _pitch(op: RunPoint, K_F: float, name: str) -> Any:
    """delta_e_cmd = (J_z (K_p (alpha_cmd - alpha) - K_d alpha') - M_F0) / (K_F E + G): (28)
    through ``mpc.elevator_for``, with the modelled moment M_F0 that the law cancels moving
    with the alpha and omega_z it measures (E, G frozen: they follow the slower speed)."""
    if op.plane != "pitch":
        raise ValueError(f"the {name} law closes the pitch plane, not the {op.plane} plane")
    _, E, G = modelled_moments(op.x0, op.aux0, op.d, op.p)
    effectiveness = K_F * E + G
    k = op.p[Par.J_z] / effectiveness
    K_p, K_d = mpc_gains(op.p)
    M_alpha, M_omega = _moment_slopes(op)
    gains = np.array(
        [[k * K_p, -k * K_p - M_alpha / effectiveness, -k * K_d, -M_omega / effectiveness]]
    )
    inputs = ["alpha_cmd", "alpha", "alpha_dot", "omega_z"]
    return _static(gains, inputs, ["delta_e_cmd"], name)


def mpc(op: RunPoint) -> Any:
    """The paper's pitch MPC, closed form (28)-(29), through the controllers' model."""
    return _pitch(op, 1.0, "mpc")


def impc(op: RunPoint) -> Any:
    """IMPC (30)-(31): the MPC law with the run's K_F estimate at the point, frozen."""
    return _pitch(op, float(op.log[lay.Log.K_F_hat]), "impc")


def cmpc(op: RunPoint) -> Any:
    """The constrained MPC where no limit binds: the IMPC law, its exact small-signal form."""
    return _pitch(op, float(op.log[lay.Log.K_F_hat]), "cmpc")


# the gain tables' (offset, breakpoints) parameters by plane and regime (airborne or not)
_TABLES = {
    ("pitch", False): (Par.sched_pg_off, Par.sched_pg_n),
    ("pitch", True): (Par.sched_pa_off, Par.sched_pa_n),
    ("lateral", False): (Par.sched_lg_off, Par.sched_lg_n),
    ("lateral", True): (Par.sched_la_off, Par.sched_la_n),
}


def scheduled_gains(op: RunPoint, plane: str, name: str, rows: int) -> np.ndarray:
    """The first ``rows`` gains of the law ``name`` (its analysis name) of ``plane`` at the
    point: its gain table (runway or airborne) at the airspeed there, as the core's laws read
    it (``feedback.gain``). A ValueError if the point is in another plane or the run carries
    no such table (another law flew it)."""
    if op.plane != plane:
        raise ValueError(f"the {name} law closes the {plane} plane, not the {op.plane} plane")
    off, n = _TABLES[(plane, op.phase == lay.Phase.AIRBORNE)]
    if op.p[n] == 0:
        value = name.removeprefix("lateral-")
        raise ValueError(f"the run has no {name} gains: fly it with control.{plane} = {value!r}")
    V = op.aux0[A.V_air]
    return np.array([table_at(op.tab, op.p[off], op.p[n], row, V) for row in range(1, rows + 1)])


def lqr(op: RunPoint) -> Any:
    """Pitch LQR: delta_e_cmd = delta_ff - k_1 e - k_2 e' - k_3 (delta_e - delta_ff)."""
    k1, k2, k3 = scheduled_gains(op, "pitch", "lqr", 3)
    inputs = ["alpha_cmd", "alpha", "alpha_dot", "delta_e"]
    return _static(np.array([[k1, -k1, -k2, -k3]]), inputs, ["delta_e_cmd"], "lqr")


def pid(op: RunPoint) -> Any:
    """Pitch PID: delta_e_cmd = delta_ff - k_1 e - k_2 e' + I, I' = -k_3 e (e = alpha -
    alpha_cmd); its one state is the integral term."""
    k1, k2, k3 = scheduled_gains(op, "pitch", "pid", 3)
    import control as ct

    return ct.ss(
        [[0.0]],
        [[k3, -k3, 0.0]],
        [[1.0]],
        [[k1, -k1, -k2]],
        inputs=["alpha_cmd", "alpha", "alpha_dot"],
        outputs=["delta_e_cmd"],
        states=["integral"],
        name="pid",
    )


def _allocation(op: RunPoint, acc: tuple[float, float], x: Any, aux: Any) -> np.ndarray:
    """(delta_nw, delta_r, delta_a) of ``allocation.allocate`` for the accelerations ``acc``
    (yaw, roll) at the state ``x``, ``aux`` (the known thrust moment is a constant: left out)."""
    airborne = op.phase == lay.Phase.AIRBORNE
    return np.array(allocate(acc[0], acc[1], x, aux, op.p, airborne, 0.0)[:3])


def _allocation_slopes(op: RunPoint) -> tuple[np.ndarray, np.ndarray]:
    """d(delta_nw, delta_r, delta_a) by central differences of the allocation: against the
    accelerations (yaw, roll), and against beta, omega_x, omega_y through the modelled moments
    it cancels (aerodynamics, and on the runway the tyres)."""
    h = 1e-6

    def moved(acc: tuple[float, float], entry: tuple[str, int] | None, sign: float) -> np.ndarray:
        x, aux = op.x0.copy(), op.aux0.copy()
        if entry is not None:
            (aux if entry[0] == "aux" else x)[entry[1]] += sign * h
        return _allocation(op, acc, x, aux)

    def slope(acc_step: tuple[float, float], entry: tuple[str, int] | None) -> np.ndarray:
        up = moved((acc_step[0] * h, acc_step[1] * h), entry, 1.0)
        down = moved((-acc_step[0] * h, -acc_step[1] * h), entry, -1.0)
        return (up - down) / (2.0 * h)

    per_acc = np.array([slope((1.0, 0.0), None), slope((0.0, 1.0), None)]).T
    entries = (("aux", A.beta), ("x", S.omega_x), ("x", S.omega_y))
    per_state = np.array([slope((0.0, 0.0), entry) for entry in entries]).T
    return per_acc, per_state


def _lateral_commands(
    op: RunPoint, acc: np.ndarray, inputs: list[str]
) -> tuple[np.ndarray, list[str], list[str]]:
    """(gains, inputs, commands) of a lateral law whose (yaw, roll) accelerations are ``acc``
    (2 x len(inputs)) per input signal, through the allocation at the point; the moments the
    allocation cancels against beta, omega_x and omega_y join those inputs, or are added."""
    per_acc, per_state = _allocation_slopes(op)
    gains = per_acc @ acc
    inputs = list(inputs)
    for k, name in enumerate(("beta", "omega_x", "omega_y")):
        if name in inputs:  # one input per signal
            gains[:, inputs.index(name)] += per_state[:, k]
        else:
            gains = np.hstack([gains, per_state[:, k : k + 1]])
            inputs.append(name)
    rows = [1, 2] if op.phase == lay.Phase.AIRBORNE else [1, 2, 0]  # (nw, r, a) -> commands
    commands = ["delta_r_cmd", "delta_a_cmd", "delta_nw_cmd"][: len(rows)]
    return gains[rows], inputs, commands


def _to_body(op: RunPoint, v: np.ndarray) -> np.ndarray:
    """Stability-axis moves (v1 yaw channel, v2 roll channel) as body accelerations (34)."""
    ca, sa = math.cos(op.aux0[A.alpha]), math.sin(op.aux0[A.alpha])
    return np.array([[ca, -sa], [sa, ca]]) @ v


def _check_lateral(op: RunPoint, name: str) -> None:
    if op.plane != "lateral":
        raise ValueError(f"the {name} law closes the lateral plane, not the {op.plane} plane")


def lateral_mpc(op: RunPoint) -> Any:
    """The lateral MPC (33)-(38) with the allocation (32), (39) at the point."""
    _check_lateral(op, "lateral-mpc")
    g0, gk = mpc_gains(op.p, lateral=True)
    if op.phase == lay.Phase.AIRBORNE:
        # v1 (yaw channel) and v2 (roll channel) against [beta_cmd, beta, beta', gamma_V,
        # gamma_V'], rotated by alpha into the body accelerations (34)
        v = np.array([[g0, -g0, -gk, 0.0, 0.0], [0.0, -g0 * op.p[Par.K_beta], 0.0, -g0, -gk]])
        acc = _to_body(op, v)
        inputs = ["beta_cmd", "beta", "beta_dot", "gamma_V", "gamma_V_dot"]
    else:  # on the runway the yaw channel on the ground sideslip; the gear holds the roll
        acc = np.array([[g0, -g0, -gk], [0.0, 0.0, 0.0]])
        inputs = ["beta_cmd", "beta_g", "beta_g_dot"]
    return _static(*_lateral_commands(op, acc, inputs), "lateral_mpc")


def lateral_pid(op: RunPoint) -> Any:
    """Lateral PID: v1 = -k_p e - k_d y' + I, I' = -k_i e (e = y - beta_cmd), airborne the
    roll PD v2 = -k_pr (gamma_V + K_beta beta) - k_dr gamma_V'; one state, the integral."""
    airborne = op.phase == lay.Phase.AIRBORNE
    k = scheduled_gains(op, "lateral", "lateral-pid", 5 if airborne else 3)
    kp, kd, ki = k[:3]
    if airborne:
        v = np.array([[kp, -kp, -kd, 0.0, 0.0], [0.0, -k[3] * op.p[Par.K_beta], 0.0, -k[3], -k[4]]])
        acc, per_integral = _to_body(op, v), _to_body(op, np.array([[1.0], [0.0]]))
        inputs = ["beta_cmd", "beta", "beta_dot", "gamma_V", "gamma_V_dot"]
    else:
        acc = np.array([[kp, -kp, -kd], [0.0, 0.0, 0.0]])
        per_integral = np.array([[1.0], [0.0]])
        inputs = ["beta_cmd", "beta_g", "beta_g_dot"]
    D, names, commands = _lateral_commands(op, acc, inputs)
    C = _lateral_commands(op, per_integral, ["integral"])[0][:, :1]
    B = np.zeros((1, len(names)))
    B[0, 0], B[0, 1] = ki, -ki  # I' = k_i (beta_cmd - y)
    import control as ct

    return ct.ss(
        [[0.0]], B, C, D, inputs=names, outputs=commands, states=["integral"], name="lateral_pid"
    )


def lateral_lqr(op: RunPoint) -> Any:
    """Lateral LQR: on the runway a_y = -k_1 e - k_2 omega_y, airborne
    [a_y, a_x] = -K [e, roll, omega_x, omega_y] (e = y - beta_cmd)."""
    if op.phase == lay.Phase.AIRBORNE:
        K = scheduled_gains(op, "lateral", "lateral-lqr", 8).reshape(2, 4)
        acc = np.hstack([K[:, :1], -K])
        inputs = ["beta_cmd", "beta", "roll", "omega_x", "omega_y"]
    else:
        k1, k2 = scheduled_gains(op, "lateral", "lateral-lqr", 2)
        acc = np.array([[k1, -k1, -k2], [0.0, 0.0, 0.0]])
        inputs = ["beta_cmd", "beta_g", "omega_y"]
    return _static(*_lateral_commands(op, acc, inputs), "lateral_lqr")
