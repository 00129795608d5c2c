"""Allocation of the lateral moment demands (32), (39) to the nose wheel, the rudder and the
ailerons, continuous in the speed (docs/model.md §9): k_l = 1 below V1, (V2 - V)/(V2 - V1)
between, 0 above V2. The nose wheel gets k_l M_y and the rudder the rest; once the nose wheel
carries no load it has no authority and the rudder takes it all. On the runway the ailerons
take the same share 1 - k_l of evening out the main-gear loads (the wing into the wind);
airborne they hold the roll, solved together with the rudder for their cross terms."""

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import Aux, Par, State
from rlv_takeoff.core.plant.aero import forces_moments
from rlv_takeoff.core.plant.frames import dcm_bg, to_body
from rlv_takeoff.core.plant.gear import yaw_moment_at_loads

MIN_EFFECTIVENESS = 1.0  # N m per rad: below this a surface is taken to have no authority


@njit
def nose_wheel_share(V, p):
    """k_l of (32), made continuous."""
    V1, V2 = p[Par.alloc_V1], p[Par.alloc_V2]
    if V <= V1:
        return 1.0
    if V >= V2:
        return 0.0
    return (V2 - V) / (V2 - V1)


@njit
def _clip(v, lim):
    return min(lim, max(-lim, v))


@njit
def allocate(acc_yaw, acc_roll, x, aux, p, airborne, My_known):
    """(delta_nw, delta_r, delta_a, k_l, M_yc, M_xc): the deflections that produce the demanded
    yaw and roll accelerations after the modelled non-control moments (aerodynamics without
    the surfaces, gyroscopic terms, the known yaw moment ``My_known`` of the thrust and, on the
    runway, the tyres with the nose wheel straight).
    M_yc, M_xc are the control moments asked of the actuators."""
    wx, wy, wz = x[State.omega_x], x[State.omega_y], x[State.omega_z]
    Jx, Jy, Jz = p[Par.J_x], p[Par.J_y], p[Par.J_z]
    _, _, _, Mx0, My0, _ = forces_moments(
        p,
        aux[Aux.rho],
        aux[Aux.V_air],
        aux[Aux.alpha],
        aux[Aux.beta],
        wx,
        wy,
        wz,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
    )
    My_c = Jy * acc_yaw - My0 - My_known - (Jz - Jx) * wx * wz
    qSb = 0.5 * aux[Aux.rho] * aux[Aux.V_air] ** 2 * p[Par.S] * p[Par.b]
    E_ry, E_ay, E_rx, E_ax = (
        qSb * p[Par.Cmy_delta_r],
        qSb * p[Par.Cmy_delta_a],
        qSb * p[Par.Cmx_delta_r],
        qSb * p[Par.Cmx_delta_a],
    )
    if airborne:
        Mx_c = Jx * acc_roll - Mx0 - (Jy - Jz) * wy * wz
        det = E_ry * E_ax - E_ay * E_rx
        if abs(det) < MIN_EFFECTIVENESS**2:
            return 0.0, 0.0, 0.0, 0.0, My_c, Mx_c
        d_r = (E_ax * My_c - E_ay * Mx_c) / det
        d_a = (-E_rx * My_c + E_ry * Mx_c) / det
        return 0.0, _clip(d_r, p[Par.dr_max]), _clip(d_a, p[Par.da_max]), 0.0, My_c, Mx_c
    C = dcm_bg(x[State.q0], x[State.q1], x[State.q2], x[State.q3])
    ub, vb, wb = to_body(C, x[State.v_xg], x[State.v_yg], x[State.v_zg])
    My_gear, E_nw = yaw_moment_at_loads(
        p, aux[Aux.P_n], aux[Aux.P_ml], aux[Aux.P_mr], ub, vb, wb, wx, wy, wz
    )
    My_c -= My_gear
    k_l = nose_wheel_share(aux[Aux.V], p) if abs(E_nw) > MIN_EFFECTIVENESS else 0.0
    # the ailerons take the surfaces' share 1 - k_l of the roll moment the main legs hold
    # unevenly (the loads answer the aileron at once, so this is the balance, not a loop):
    # in a crosswind the dihedral and the tyres' side force load the downwind leg and the
    # ailerons push the upwind wing down, so both legs keep load and little roll moment is
    # released at lift-off; at low speed, where they can do nothing, they stay neutral
    Mx_c = (1.0 - k_l) * (
        E_ax * x[State.delta_a] + 0.5 * p[Par.b_w] * (aux[Aux.P_ml] - aux[Aux.P_mr])
    )
    d_a = _clip(Mx_c / E_ax, p[Par.da_max]) if abs(E_ax) > MIN_EFFECTIVENESS else 0.0
    My_c -= E_ay * d_a
    d_nw = k_l * My_c / E_nw if k_l > 0.0 else 0.0
    d_r = (1.0 - k_l) * My_c / E_ry if abs(E_ry) > MIN_EFFECTIVENESS else 0.0
    return _clip(d_nw, p[Par.dnw_max]), _clip(d_r, p[Par.dr_max]), d_a, k_l, My_c, Mx_c
