"""The built-in lateral PID (``control.lateral = "pid"``, core/gnc/feedback.py) as a user law:
the same arithmetic and gains, so that it flies the same run to the bit (docs/open-loop.md,
"The built-in laws through the same door").

In the stability axes of the paper's lateral MPC (33), on the yaw channel y (the sideslip
airborne, the ground sideslip on the runway, the heading before the lateral guidance starts;
the core hands it over as ``Ref.y_lat``):

    v1 = -k_p e - k_d y' + I,   e = y - y_c,   I' = -k_i e  (frozen while the rudder or the
                                                            nose wheel is at its limit)
    v2 = -k_pr (gamma_V + K_beta beta) - k_dr gamma_V'     (airborne; 0 on the runway)

rotated to the body's (yaw, roll) accelerations, which the allocation (32), (39) turns into
nose wheel, rudder and aileron. The gains are the shell's (design/baseline_gains.lateral_pid:
pole placement, one breakpoint, the same at every speed); the defaults below are the default
vehicle's and scenario's, and ``params_of`` gives a run's own.

Run it: ``python examples/laws/lateral_pid.py`` flies ``crosswind`` both ways and compares.
"""

import math

import numpy as np
from numba import njit

from rlv_takeoff.laws import Out, Ref, Sig, law, names

RAD = math.pi / 180.0  # as the packing converts degrees
SATURATION_TOL = 1e-9  # rad: an effector this close to its limit is saturated
W, ZETA, P_I = 3.0, 0.7, 0.5  # the poles the gains are placed at (design/baseline_gains.py)
YAW = [W * W + 2.0 * ZETA * W * P_I, 2.0 * ZETA * W + P_I, W * W * P_I]  # k_p, k_d, k_i
P = names(
    lateral_ground=[0.0, *YAW],  # the runway: one airspeed [m/s], then k_p, k_d, k_i
    lateral_air=[0.0, *YAW, W * W, 2.0 * ZETA * W],  # airborne: then k_pr, k_dr of the roll PD
    h=0.01,  # the control period [s]
    K_beta=0.3,  # sideslip into the roll channel (lateral.K_beta)
    dr_max=25.0 * RAD,  # the rudder's limit [rad]
    dnw_max=15.0 * RAD,  # the nose wheel's limit [rad]
)
M = names(yaw_integral=0.0)  # I [rad/s^2]


@njit
def gain(prm, table, row, V):
    """Row ``row`` of the one-breakpoint gain table at ``table`` at airspeed V (as
    core/gnc/tables.table_at)."""
    return np.interp(V, prm[table : table + 1], prm[table + row : table + row + 1])


@law(params=P, memory=M)
def lateral_pid(t, sig, ref, prm, mem, rng, out):
    """(yaw, roll) angular accelerations [rad/s^2] of the PID lateral law, for the allocation."""
    airborne = ref[Ref.airborne] != 0.0
    table = P.lateral_air if airborne else P.lateral_ground
    V = sig[Sig.V_air]
    e = ref[Ref.y_lat] - ref[Ref.y_lat_cmd]
    kp, kd, ki = gain(prm, table, 1, V), gain(prm, table, 2, V), gain(prm, table, 3, V)
    saturated = (
        abs(sig[Sig.delta_r]) >= prm[P.dr_max] - SATURATION_TOL
        or abs(sig[Sig.delta_nw]) >= prm[P.dnw_max] - SATURATION_TOL
    )
    if not saturated:
        mem[M.yaw_integral] -= ki * e * prm[P.h]
    v1 = -kp * e - kd * ref[Ref.y_lat_dot] + mem[M.yaw_integral]
    if not airborne:
        out[Out.yaw_acc], out[Out.roll_acc] = v1, 0.0
        return 0
    kpr, kdr = gain(prm, table, 4, V), gain(prm, table, 5, V)
    v2 = -kpr * (sig[Sig.gamma_V] + prm[P.K_beta] * sig[Sig.beta]) - kdr * ref[Ref.gamma_V_dot]
    ca, sa = math.cos(sig[Sig.alpha]), math.sin(sig[Sig.alpha])
    out[Out.yaw_acc] = v1 * ca - v2 * sa
    out[Out.roll_acc] = v1 * sa + v2 * ca
    return 0


def params_of(result):
    """The law's parameters for the run of ``result`` (one flown with ``control.lateral =
    "pid"``): its designed gain tables, control period, K_beta and effector limits."""
    s, sc, actuators = result.schedules, result.scenario, result.vehicle.actuators
    return {
        "lateral_ground": s.lateral_ground.ravel().tolist(),
        "lateral_air": s.lateral_air.ravel().tolist(),
        "h": sc.control.period_s,
        "K_beta": sc.lateral.K_beta,
        "dr_max": actuators.rudder.max_deg * RAD,
        "dnw_max": actuators.nose_wheel.max_deg * RAD,
    }


if __name__ == "__main__":
    import rlv_takeoff as rt
    from rlv_takeoff.config import load_scenario, override

    scenario, vehicle = load_scenario("crosswind")
    builtin = rt.simulate(override(scenario, control={"lateral": "pid"}), vehicle)
    mine = override(scenario, control={"user": {"params": params_of(builtin)}})
    user = rt.simulate(mine, vehicle, lateral_law=lateral_pid)
    shared = [c for c in builtin.columns if c in user.columns]
    diff = max(np.nanmax(np.abs(builtin.column(c) - user.column(c))) for c in shared)
    print(f"crosswind, built-in lateral pid: {builtin.status}; the user law: {user.status}")
    print(f"largest difference over the {len(shared)} columns: {diff:.3g}")
    assert diff <= 1e-12
