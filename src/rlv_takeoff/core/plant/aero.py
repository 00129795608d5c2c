"""Aerodynamic forces (wind axes) and moments (body axes), with the uncertainty multipliers
k_L, k_D, k_M (docs/model.md §3) and the ground-effect factor on elevator effectiveness
(docs/model.md §5, the paper's (40) corrected)."""

from rlv_takeoff.core._jit import njit, njit_inline
from rlv_takeoff.core.layout import Par


@njit
def ground_effect(p, H):
    """k(H) = 1 + Delta * max(0, 1 - H / H_ge): continuous, k(0) = 1 + Delta."""
    return 1.0 + p[Par.ge_delta] * max(0.0, 1.0 - H / p[Par.ge_H])


@njit_inline
def forces_moments(p, rho, V_a, alpha, beta, wx, wy, wz, de, dr, da, gear_down, k_ge, spoiler):
    """(L, D, Z) along (y_a, -x_a, z_a) and (M_x, M_y, M_z) about the body axes [N, N m];
    ``spoiler`` in [0, 1] adds that share of the spoilers' lift and drag increments.

    Rate damping is written as 0.25 rho V_a S l^2 C omega (= q S l C omega l / 2V_a), which stays
    finite at V_a = 0.
    """
    q_bar = 0.5 * rho * V_a * V_a
    qS = q_bar * p[Par.S]
    damp = 0.25 * rho * V_a * p[Par.S]
    b, c = p[Par.b], p[Par.c_A]
    CL = p[Par.CL_0] + p[Par.CL_alpha] * alpha + p[Par.CL_delta_e] * de
    CD0 = p[Par.CD_0_gear_down] if gear_down != 0 else p[Par.CD_0_gear_up]
    CD = CD0 + p[Par.CD_K] * CL * CL
    if spoiler != 0.0:  # the lift they dump is not induced drag's: added after it
        CL += spoiler * p[Par.CL_spoiler]
        CD += spoiler * p[Par.CD_spoiler]
    L = p[Par.k_L] * qS * CL
    D = p[Par.k_D] * qS * CD
    Z = qS * (p[Par.CZ_beta] * beta + p[Par.CZ_delta_r] * dr)
    Mz = p[Par.k_M] * (
        qS * c * (p[Par.Cm_0] + p[Par.Cm_alpha] * alpha + k_ge * p[Par.Cm_delta_e] * de)
        + damp * c * c * p[Par.Cm_omega_z] * wz
    )
    Mx = qS * b * (
        p[Par.Cmx_beta] * beta + p[Par.Cmx_delta_a] * da + p[Par.Cmx_delta_r] * dr
    ) + damp * b * b * (p[Par.Cmx_omega_x] * wx + p[Par.Cmx_omega_y] * wy)
    My = qS * b * (
        p[Par.Cmy_beta] * beta + p[Par.Cmy_delta_r] * dr + p[Par.Cmy_delta_a] * da
    ) + damp * b * b * (p[Par.Cmy_omega_x] * wx + p[Par.Cmy_omega_y] * wy)
    return L, D, Z, Mx, My, Mz
