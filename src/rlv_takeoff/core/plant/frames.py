"""Direction-cosine matrices, quaternions and the alpha, beta, gamma_V relations
(docs/model.md §2).

Axes (docs/model.md §1): earth x_g downrange, y_g up, z_g right; body x forward, y up, z right.
Euler sequence yaw psi about y_g, pitch (vartheta) about z', roll gamma about x_b, so that
C_bg = R_x(gamma) R_z(pitch) R_y(psi). The quaternion q rotates the earth axes into the body
axes (Hamilton product); C_gb = R(q) = C_bg^T. Small matrices are 9-tuples, row-major, so no
kernel allocates.
"""

import math

from rlv_takeoff.core._jit import njit


@njit
def dcm_bg(q0, q1, q2, q3):
    """C_bg (earth -> body components) from a quaternion (normalised here)."""
    n = 1.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    q0, q1, q2, q3 = q0 * n, q1 * n, q2 * n, q3 * n
    # R(q) maps body to earth; C_bg is its transpose.
    return (
        1.0 - 2.0 * (q2 * q2 + q3 * q3),
        2.0 * (q1 * q2 + q0 * q3),
        2.0 * (q1 * q3 - q0 * q2),
        2.0 * (q1 * q2 - q0 * q3),
        1.0 - 2.0 * (q1 * q1 + q3 * q3),
        2.0 * (q2 * q3 + q0 * q1),
        2.0 * (q1 * q3 + q0 * q2),
        2.0 * (q2 * q3 - q0 * q1),
        1.0 - 2.0 * (q1 * q1 + q2 * q2),
    )


@njit
def quat_from_euler(psi, pitch, roll):
    """q = q_y(psi) * q_z(pitch) * q_x(roll), the paper's yaw-pitch-roll sequence."""
    cy, sy = math.cos(0.5 * psi), math.sin(0.5 * psi)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    # q_y * q_z = (cy cp, sy sp, sy cp, cy sp); then times q_x = (cr, sr, 0, 0)
    a0, a1, a2, a3 = cy * cp, sy * sp, sy * cp, cy * sp
    return (a0 * cr - a1 * sr, a0 * sr + a1 * cr, a2 * cr + a3 * sr, a3 * cr - a2 * sr)


@njit
def euler_from_dcm(C):
    """(psi, pitch, roll) from C_bg; rows of C_bg: x_b = (c.p c.psi, s.p, -c.p s.psi) ..."""
    pitch = math.asin(min(1.0, max(-1.0, C[1])))
    psi = math.atan2(-C[2], C[0])
    roll = math.atan2(-C[7], C[4])
    return psi, pitch, roll


@njit
def quat_rate(q0, q1, q2, q3, wx, wy, wz):
    """dq/dt = q * (0, omega_b) / 2."""
    return (
        0.5 * (-q1 * wx - q2 * wy - q3 * wz),
        0.5 * (q0 * wx + q2 * wz - q3 * wy),
        0.5 * (q0 * wy - q1 * wz + q3 * wx),
        0.5 * (q0 * wz + q1 * wy - q2 * wx),
    )


@njit
def to_body(C, vx, vy, vz):
    """Earth-frame vector -> body components (C_bg v)."""
    return (
        C[0] * vx + C[1] * vy + C[2] * vz,
        C[3] * vx + C[4] * vy + C[5] * vz,
        C[6] * vx + C[7] * vy + C[8] * vz,
    )


@njit
def to_earth(C, bx, by, bz):
    """Body vector -> earth components (C_bg^T b)."""
    return (
        C[0] * bx + C[3] * by + C[6] * bz,
        C[1] * bx + C[4] * by + C[7] * bz,
        C[2] * bx + C[5] * by + C[8] * bz,
    )


@njit
def aero_angles(ub, vb, wb):
    """(V_a, alpha, beta) from the air-relative velocity in body axes.

    alpha = atan2(-v_yb, v_xb) (air from below the nose is positive), sin(beta) = v_zb / V_a
    (air from the right of the nose is positive). At V_a = 0 both are zero.
    """
    V = math.sqrt(ub * ub + vb * vb + wb * wb)
    if V <= 0.0:
        return 0.0, 0.0, 0.0
    return V, math.atan2(-vb, ub), math.asin(min(1.0, max(-1.0, wb / V)))


@njit
def wind_axes(alpha, beta):
    """Unit vectors x_a, y_a, z_a of the velocity (wind) frame in body components."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    return (ca * cb, -sa * cb, sb), (sa, ca, 0.0), (-ca * sb, sa * sb, cb)


@njit
def path_angles(vx, vy, vz, psi_default):
    """(V, theta, psi_V) of the ground velocity: dH/dt = V sin(theta), dY/dt = -V cos(theta)
    sin(psi_V). At V = 0 the direction is undefined: theta = 0, psi_V = psi_default."""
    V = math.sqrt(vx * vx + vy * vy + vz * vz)
    if V <= 0.0:
        return 0.0, 0.0, psi_default
    return V, math.asin(min(1.0, max(-1.0, vy / V))), math.atan2(-vz, vx)


@njit
def velocity_bank(C, alpha, beta, theta, psi_V):
    """gamma_V: the angle from the trajectory frame's y_k to the wind frame's y_a about x_a."""
    _, ya, _ = wind_axes(alpha, beta)
    yx, yy, yz = to_earth(C, ya[0], ya[1], ya[2])
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(psi_V), math.cos(psi_V)
    # y_k = (-s.theta c.psiV, c.theta, s.theta s.psiV), z_k = (s.psiV, 0, c.psiV)
    cos_g = -st * cp * yx + ct * yy + st * sp * yz
    sin_g = sp * yx + cp * yz
    return math.atan2(sin_g, cos_g)


@njit
def dcm_from_euler(psi, pitch, roll):
    """C_bg = R_x(roll) R_z(pitch) R_y(psi)."""
    q = quat_from_euler(psi, pitch, roll)
    return dcm_bg(q[0], q[1], q[2], q[3])


@njit
def dcm_flying(alpha, beta, theta_a, psi_Va):
    """C_bg of a body at (alpha, beta) to an air velocity of direction (theta_a, psi_Va) with
    gamma_V = 0: C_bg = C_ba(alpha, beta) C_ag, the columns of C_ba being x_a, y_a, z_a."""
    xa, ya, za = wind_axes(alpha, beta)
    # C_ag = R_z(theta_a) R_y(psi_Va): rows are x_a, y_a, z_a of the wind frame in earth axes
    ct, st, cp, sp = math.cos(theta_a), math.sin(theta_a), math.cos(psi_Va), math.sin(psi_Va)
    r0 = (ct * cp, st, -ct * sp)
    r1 = (-st * cp, ct, st * sp)
    r2 = (sp, 0.0, cp)
    return (
        xa[0] * r0[0] + ya[0] * r1[0] + za[0] * r2[0],
        xa[0] * r0[1] + ya[0] * r1[1] + za[0] * r2[1],
        xa[0] * r0[2] + ya[0] * r1[2] + za[0] * r2[2],
        xa[1] * r0[0] + ya[1] * r1[0] + za[1] * r2[0],
        xa[1] * r0[1] + ya[1] * r1[1] + za[1] * r2[1],
        xa[1] * r0[2] + ya[1] * r1[2] + za[1] * r2[2],
        xa[2] * r0[0] + ya[2] * r1[0] + za[2] * r2[0],
        xa[2] * r0[1] + ya[2] * r1[1] + za[2] * r2[1],
        xa[2] * r0[2] + ya[2] * r1[2] + za[2] * r2[2],
    )
