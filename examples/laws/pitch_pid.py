"""The built-in pitch PID (``control.pitch = "pid"``, core/gnc/feedback.py) as a user law: the
same arithmetic, the same gain tables as parameters, so that it flies the same run to the bit
(docs/open-loop.md, "The built-in laws through the same door").

    delta_e = delta_ff - k_1 e - k_2 e' + I,   I' = -k_3 e

with e = alpha - alpha_c, e' = omega_z - theta' - alpha_nom', delta_ff the nominal's trim, the
gains interpolated in the airspeed in the table of the contact regime (two wheels or
airborne), and I integrated only while that does not drive a command past the elevator's limit
further out. The tables are the ones the shell designs on the nominal
(``Result.schedules`` of a run with ``control.pitch = "pid"``): ``params_of`` gives them.

Run it: ``python examples/laws/pitch_pid.py`` flies ``nominal`` both ways and compares.
"""

import math

import numpy as np
from numba import njit

from rlv_takeoff.laws import Out, Ref, Sig, law, names

N = 8  # airspeeds of each gain table (design/schedules.py: POINTS)
RAD = math.pi / 180.0  # as the packing converts degrees
P = names(
    pitch_ground=[0.0] * 4 * N,  # two wheels: N airspeeds [m/s], then N values of k_1, k_2, k_3
    pitch_air=[0.0] * 4 * N,  # airborne, the same
    h=0.01,  # the control period [s]
    de_max=30.0 * RAD,  # the elevator's limit [rad]
)
M = names(integral=0.0)  # I [rad]


@njit
def gain(prm, table, row, V):
    """Row ``row`` (1, 2, 3) of the gain table at ``table`` at airspeed V: linear between the
    airspeeds, held beyond them (as core/gnc/tables.table_at)."""
    return np.interp(V, prm[table : table + N], prm[table + row * N : table + (row + 1) * N])


@law(params=P, memory=M)
def pitch_pid(t, sig, ref, prm, mem, rng, out):
    """Elevator command [rad] of the PID pitch law."""
    table = P.pitch_air if ref[Ref.airborne] != 0.0 else P.pitch_ground
    V = sig[Sig.V_air]
    k1, k2, k3 = gain(prm, table, 1, V), gain(prm, table, 2, V), gain(prm, table, 3, V)
    e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
    e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
    base = ref[Ref.delta_e_nom] - k1 * e - k2 * e_dot
    step = -k3 * e * prm[P.h]
    lim = prm[P.de_max]
    de = base + mem[M.integral] + step
    if not ((de > lim and step > 0.0) or (de < -lim and step < 0.0)):
        mem[M.integral] += step
    out[Out.delta_e_cmd] = base + mem[M.integral]
    return 0


def params_of(result):
    """The law's parameters for the run of ``result`` (one flown with ``control.pitch =
    "pid"``): its designed gain tables, control period and elevator limit."""
    s = result.schedules
    assert s.pitch_ground.shape == s.pitch_air.shape == (4, N), "not a pitch PID's tables"
    return {
        "pitch_ground": s.pitch_ground.ravel().tolist(),
        "pitch_air": s.pitch_air.ravel().tolist(),
        "h": result.scenario.control.period_s,
        "de_max": result.vehicle.actuators.elevator.max_deg * RAD,
    }


if __name__ == "__main__":
    import rlv_takeoff as rt
    from rlv_takeoff.config import load_scenario, override

    scenario, vehicle = load_scenario("nominal")
    builtin = rt.simulate(override(scenario, control={"pitch": "pid"}), vehicle)
    mine = override(scenario, control={"user": {"params": params_of(builtin)}})
    user = rt.simulate(mine, vehicle, pitch_law=pitch_pid)
    shared = [c for c in builtin.columns if c in user.columns]
    diff = max(np.nanmax(np.abs(builtin.column(c) - user.column(c))) for c in shared)
    print(f"nominal, built-in pid: {builtin.status}; the user law: {user.status}")
    print(f"largest difference over the {len(shared)} columns: {diff:.3g}")
    assert diff <= 1e-12
