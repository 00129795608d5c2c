"""The controllers' model of the vehicle (docs/model.md §6-§9): the truth physics without the
uncertainty multipliers, wind or ground effect. It gives the longitudinal point-mass equations
(9)-(10) with their analytic Jacobians for TLC, and the modelled pitch moments that turn a
moment demand into an elevator deflection and that IMPC compares with the measured response.
"""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import Par
from rlv_takeoff.core.plant.atmosphere import isa, isa_density_gradient


@njit
def point_mass(p, V, H, H_dot, alpha, thr, m, de, on_ground, gear_down):
    """(10) and its Jacobian: returns (V', H'', dV'/d[V, H, H', alpha, thr],
    dH''/d[V, H, H', alpha, thr]) as a 12-tuple.

    V' = (T cos a - D - f)/m - g sin(theta), H'' = (T sin(a + theta) - D sin(theta)
    + L cos(theta) - m g)/m with theta = asin(H'/V) and gamma_V = 0. On the runway theta = 0,
    H'' = 0 (the gear holds the height) and the friction f = mu (m g - L - T sin a) enters V'.
    """
    g, S, T_max = p[Par.g], p[Par.S], p[Par.T_max]
    rho, _ = isa(p[Par.runway_elevation] + H)
    drho = isa_density_gradient(p[Par.runway_elevation] + H)
    CL = p[Par.CL_0] + p[Par.CL_alpha] * alpha + p[Par.CL_delta_e] * de
    CD0 = p[Par.CD_0_gear_down] if gear_down != 0 else p[Par.CD_0_gear_up]
    CD = CD0 + p[Par.CD_K] * CL * CL
    q = 0.5 * rho * V * V
    L, D = q * S * CL, q * S * CD
    L_V, D_V = rho * V * S * CL, rho * V * S * CD
    L_H, D_H = 0.5 * V * V * drho * S * CL, 0.5 * V * V * drho * S * CD
    L_a = q * S * p[Par.CL_alpha]
    D_a = q * S * 2.0 * p[Par.CD_K] * CL * p[Par.CL_alpha]
    T = thr * T_max
    ca, sa = math.cos(alpha), math.sin(alpha)
    if on_ground:
        mu = p[Par.mu]
        Vd = (T * ca - D - mu * (m * g - L - T * sa)) / m
        return (
            Vd,
            0.0,
            (-D_V + mu * L_V) / m,
            (-D_H + mu * L_H) / m,
            0.0,
            (-T * sa - D_a + mu * (L_a + T * ca)) / m,
            T_max * (ca + mu * sa) / m,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        )
    st = min(1.0, max(-1.0, H_dot / V))
    th = math.asin(st)
    ct = math.cos(th)
    th_V, th_Hd = -st / (V * ct), 1.0 / (V * ct)
    cat, sat = math.cos(alpha + th), math.sin(alpha + th)
    Vd = (T * ca - D) / m - g * st
    Hdd = (T * sat - D * st + L * ct - m * g) / m
    dHdd_dth = (T * cat - D * ct - L * st) / m
    return (
        Vd,
        Hdd,
        -D_V / m - g * ct * th_V,
        -D_H / m,
        -g * ct * th_Hd,
        (-T * sa - D_a) / m,
        T_max * ca / m,
        (-D_V * st + L_V * ct) / m + dHdd_dth * th_V,
        (-D_H * st + L_H * ct) / m,
        dHdd_dth * th_Hd,
        (T * cat - D_a * st + L_a * ct) / m,
        T_max * sat / m,
    )


@njit
def pitch_moments(p, rho, V_a, alpha, omega_z, m, T, pitch, on_ground, gyro):
    """Modelled pitch moments (M_F0, E, G): the moment without elevator, the elevator's
    aerodynamic moment per radian, and on the runway the extra main-gear moment per radian of
    elevator (its lift unloads the main gear, cutting the net effectiveness ~11 %).

    On the runway the main gear is taken to carry all the support (pitch about the main
    wheels, docs/model.md §8); its load is the weight less lift and the thrust's vertical
    component, and its moment includes friction: -(a_m + h_2 mu) P_m.
    """
    qS = 0.5 * rho * V_a * V_a * p[Par.S]
    c = p[Par.c_A]
    M = (
        qS * c * (p[Par.Cm_0] + p[Par.Cm_alpha] * alpha)
        + 0.25 * rho * V_a * p[Par.S] * c * c * p[Par.Cm_omega_z] * omega_z
        + gyro
    )
    E = qS * c * p[Par.Cm_delta_e]
    G = 0.0
    if on_ground:
        lever = p[Par.a_m] + p[Par.h_2] * p[Par.mu]
        P_m = m * p[Par.g] - qS * (p[Par.CL_0] + p[Par.CL_alpha] * alpha) - T * math.sin(pitch)
        M -= lever * P_m
        G = lever * qS * p[Par.CL_delta_e]
    return M, E, G
