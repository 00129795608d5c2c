"""Dryden turbulence, low altitude (MIL-F-8785C §3.7.2, MIL-HDBK-1797 below 1,000 ft;
docs/disturbances.md "Turbulence"): forming filters in unit-variance states, advanced once per
integration step by their exact discrete-time equivalent, driven by the standard normals the
shell draws (``config.pack``), one row of the table per step.

Time constants: T = L/V for the linear components, T_q = 4b/(pi V) and T_r = 3b/(pi V) for the
pitch and yaw rates (the lags of the filtered derivatives of w_g and v_g) and T_p = 4b/(pi V)
for the roll rate, b the span."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import N_TURB, Cmd, Disc, Par, State, Turb
from rlv_takeoff.core.plant.wind import mean_wind

FT = 0.3048  # m
H_MIN_FT, H_MAX_FT = 10.0, 1000.0  # the heights the low-altitude model is given between
SQRT2 = math.sqrt(2.0)
# (1 + sqrt3 T s) / (1 + T s)^2 in unit states (z1, z2) of covariance [[1, R], [R, 1]], whatever
# T: dz1/dt = (-z1 + sqrt2 z2) / T, dz2/dt = (-z2 + sqrt(2 T) xi) / T, output C1 z1 + C2 z2
R = 1.0 / SQRT2
C1, C2 = 0.5 * (1.0 - math.sqrt(3.0)), math.sqrt(1.5)
M1, M2 = C1 + C2 * R, C1 * R + C2  # E[y z1], E[y z2]


@njit
def intensities(h_m, W20, b):
    """(sigma_u, sigma_w, sigma_p, L_u, L_w) [m/s, rad/s, m] at h_m above the runway, h held in
    [10, 1000] ft: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
    sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (MIL-HDBK-1797), and sigma_p the
    integral of Phi_p = sigma_w^2 / (V L_w) 0.8 (pi L_w / 4b)^(1/3) / (1 + (4b omega / pi V)^2)
    (MIL-F-8785C), which V leaves out."""
    h = min(max(h_m / FT, H_MIN_FT), H_MAX_FT)
    s = 0.177 + 0.000823 * h
    L_w = h * FT
    sigma_w = 0.1 * W20
    sigma_p = sigma_w * math.sqrt(
        0.1 * math.pi**2 * (math.pi * L_w / (4.0 * b)) ** (1.0 / 3.0) / (b * L_w)
    )
    return sigma_w / s**0.4, sigma_w, sigma_p, L_w / s**1.2, L_w


@njit
def _phi1(delta):
    """The integral of exp(-delta s) over s in [0, 1]."""
    return 1.0 if delta == 0.0 else -math.expm1(-delta) / delta


@njit
def _phi2(delta):
    """The integral of s exp(-delta s) over s in [0, 1] (its series near 0, where the closed
    form cancels)."""
    if abs(delta) < 1e-2:
        return 0.5 - delta / 3.0 + delta**2 / 8.0 - delta**3 / 30.0 + delta**4 / 144.0
    return (1.0 - math.exp(-delta) * (1.0 + delta)) / (delta * delta)


@njit
def _advance(z, k, n, w):
    """z[k:k+3] <- F z + chol(P - F P F^T) n[k:k+3] with F = w[4], P = w[5]: the exact discrete
    step of a linear filter whose transition over the step is F and stationary covariance P
    (the innovation of the step has covariance P - F P F^T); F = 0 draws z from the stationary
    law. w[0:4] is work space (FP, Q, L, F z), indexed in place: views would cost more here
    than the arithmetic."""
    for i in range(3):
        w[3, 0, i] = 0.0
        for j in range(3):
            w[3, 0, i] += w[4, i, j] * z[k + j]
            w[0, i, j] = 0.0
            for q in range(3):
                w[0, i, j] += w[4, i, q] * w[5, q, j]
    for i in range(3):
        for j in range(3):
            w[1, i, j] = w[5, i, j]
            w[2, i, j] = 0.0
            for q in range(3):
                w[1, i, j] -= w[0, i, q] * w[4, j, q]
    for j in range(3):  # Cholesky; a pivot lost to rounding (a tiny step) is taken as zero
        s = w[1, j, j]
        for q in range(j):
            s -= w[2, j, q] ** 2
        w[2, j, j] = math.sqrt(s) if s > 0.0 else 0.0
        for i in range(j + 1, 3):
            if w[2, j, j] > 0.0:
                s = w[1, i, j]
                for q in range(j):
                    s -= w[2, i, q] * w[2, j, q]
                w[2, i, j] = s / w[2, j, j]
    for i in range(3):
        z[k + i] = w[3, 0, i]
        for j in range(i + 1):
            z[k + i] += w[2, i, j] * n[k + j]


@njit
def first_order(z, k, n, theta, start):
    """Unit state k of dz/dt = (-z + sqrt(2 T) xi) / T over a step of theta = dt / T: the
    step of ``_advance`` with F = exp(-theta), P = 1."""
    e = 0.0 if start else math.exp(-theta)
    z[k] = e * z[k] + math.sqrt(1.0 - e * e) * n[k]


@njit
def dryden_block(z, k, n, theta, kappa, start, work):
    """States k, k+1 (the second-order filter of time constant T, output y = C1 z1 + C2 z2)
    and k+2 (its lag of time constant T_r, dz3/dt = (y - z3) / T_r) over a step of
    theta = dt / T and kappa = dt / T_r; ``work`` is (6, 3, 3)."""
    F, P = work[4], work[5]  # _advance reads them there
    rho = theta / (theta + kappa)  # T_r / (T + T_r)
    p23 = (1.0 - rho) * M2
    p13 = SQRT2 * rho * p23 + (1.0 - rho) * M1
    P[0, 0], P[0, 1], P[1, 1] = 1.0, R, 1.0
    P[0, 2], P[1, 2], P[2, 2] = p13, p23, C1 * p13 + C2 * p23
    for i in range(3):
        for j in range(i):
            P[i, j] = P[j, i]
    F[:] = 0.0
    if not start:
        e, delta = math.exp(-theta), theta - kappa
        F[0, 0], F[0, 1], F[1, 1] = e, SQRT2 * theta * e, e
        F[2, 2] = math.exp(-kappa)
        F[2, 0] = kappa * F[2, 2] * C1 * _phi1(delta)
        F[2, 1] = kappa * F[2, 2] * (C2 * _phi1(delta) + SQRT2 * C1 * theta * _phi2(delta))
    _advance(z, k, n, work)


@njit
def dryden(z, n, V, h_m, dt, W20, b, start, u, work):
    """Advance the unit states ``z`` (``layout.Turb``) over a step dt with the normals ``n`` at
    the speed V through the field and height h_m above the runway (``start``: draw them from
    their stationary law) and write the six turbulence components of the step into ``u``
    (``layout.Cmd``); ``work`` is (6, 3, 3). At low altitude sigma_v = sigma_u, L_v = L_u."""
    sigma_u, sigma_w, sigma_p, L_u, L_w = intensities(h_m, W20, b)
    theta_q = dt * math.pi * V / (4.0 * b)
    first_order(z, Turb.z_u, n, dt * V / L_u, start)
    dryden_block(z, Turb.z_v1, n, dt * V / L_u, dt * math.pi * V / (3.0 * b), start, work)
    dryden_block(z, Turb.z_w1, n, dt * V / L_w, theta_q, start, work)
    first_order(z, Turb.z_p, n, theta_q, start)
    y_v = C1 * z[Turb.z_v1] + C2 * z[Turb.z_v2]
    y_w = C1 * z[Turb.z_w1] + C2 * z[Turb.z_w2]
    u[Cmd.u_g] = sigma_u * z[Turb.z_u]
    u[Cmd.v_g] = sigma_u * y_v
    u[Cmd.w_g] = sigma_w * y_w
    u[Cmd.p_g] = sigma_p * z[Turb.z_p]
    # (1/V) d/dt through the lag: (y - lag) / (V T_r), V T_r = 4b/pi (pitch), 3b/pi (yaw)
    u[Cmd.q_g] = sigma_w * math.pi / (4.0 * b) * (y_w - z[Turb.z_q])
    u[Cmd.r_g] = sigma_u * math.pi / (3.0 * b) * (y_v - z[Turb.z_r])


@njit
def turbulence(i, x, u, d, p, tab, z, work):
    """The turbulence of integration step i into ``u``: the filters ``z`` advanced with row i of
    the table (row 0 starts them) at the vehicle's speed through the field, which the mean wind
    carries (Taylor's frozen field), not below W20, and the CG's height above the runway;
    ``work`` is (6, 3, 3)."""
    wx, wy, wz = mean_wind(p, x[State.H], x[State.X], d[Disc.wind_on])
    V = math.sqrt((x[State.v_xg] - wx) ** 2 + (x[State.v_yg] - wy) ** 2 + (x[State.v_zg] - wz) ** 2)
    start = int(p[Par.turb_off]) + i * N_TURB
    dryden(
        z,
        tab[start : start + N_TURB],
        max(V, p[Par.turb_W20]),
        x[State.H] + p[Par.cg_height],
        p[Par.dt],
        p[Par.turb_W20],
        p[Par.b],
        i == 0,
        u,
        work,
    )
