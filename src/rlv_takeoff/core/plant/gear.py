"""Landing gear on the runway: quasi-static support forces (2)-(3), friction (4)-(6) and the tyre
side force of docs/model.md §4, solved as the constraint forces of the ground phase.

Wheel sets sit at r_n = (a_n, -h_1, 0), r_ml = (-a_m, -h_2, -b_w/2), r_mr = (-a_m, -h_2, b_w/2)
in body axes, with constant lever arms as in the paper. Per unit load P, a wheel set pushes
up (earth y_g), rubs back with mu*s (s a smooth sign of its rolling speed; a braked main wheel
with its braking coefficient instead of mu, so braking is limited by each wheel's load) and
sideways with the
tyre force f = clip(-C_s * slip, +-side_max); its body moment is r x F, which reproduces the
printed (3) and (6) with theta_L = 0. Every gear force is linear in its P, so the supports that
hold the constraints of a phase are one linear solve:
- three-wheel: H'' = 0, omega_z' = 0 and wings level (gamma'' = 0);
- two-wheel: P_n = 0, H'' = 0 and wings level (pitch is free);
- airborne: no gear forces.
"""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import Par, Phase

KT = 1852.0 / 3600.0  # m/s per knot: FAR 25.109(c)'s polynomial is in knots of ground speed
# FAR 25.109(c)(1): the maximum wet tyre-to-ground braking coefficient
# mu = c0 + c1 r + c2 r^2 + c3 r^3, r = V / 100 kt, at each tyre pressure [psi] (linear
# interpolation between them); (c)(2): the anti-skid efficiency that multiplies it
WET_BRAKING = (
    (50.0, (0.883, -0.851, 0.306, -0.0350)),
    (100.0, (0.804, -0.805, 0.320, -0.0437)),
    (200.0, (0.692, -0.658, 0.252, -0.0331)),
    (300.0, (0.614, -0.611, 0.263, -0.0401)),
)
ANTISKID_EFFICIENCY = {"on-off": 0.30, "quasi-modulating": 0.50, "fully-modulating": 0.80}


@njit
def brake_coefficient(p, v):
    """Braking friction per unit load of a braked main wheel at ground speed v [m/s]: the dry
    coefficient, or on a wet runway FAR 25.109(c)(1)'s maximum tyre-to-ground coefficient at
    the tyre pressure times the anti-skid efficiency of (c)(2), never above the dry one."""
    if p[Par.wet] == 0.0:
        return p[Par.brake_mu]
    r = abs(v) / (100.0 * KT)
    mu_max = ((p[Par.wet_c3] * r + p[Par.wet_c2]) * r + p[Par.wet_c1]) * r + p[Par.wet_c0]
    return min(p[Par.brake_mu], p[Par.antiskid] * mu_max)


@njit
def _wheel(p, x, y, z, ub, vb, wb, wx, wy, wz, steer, braked, side_on):
    """Friction and side force per unit load of one wheel set at body position (x, y, z):
    rolling friction, or the braking coefficient of a ``braked`` set; the side force times
    ``side_on`` (0: a castoring wheel)."""
    v_long = ub + wy * z - wz * y  # body x component of v + omega x r
    v_lat = wb + wx * y - wy * x  # body z component
    eps = p[Par.v_eps_friction]
    mu = brake_coefficient(p, v_long) if braked else p[Par.mu]
    fr = mu * v_long / math.sqrt(v_long * v_long + eps * eps)
    ref = p[Par.v_slip_ref]
    slip = math.atan2(v_lat, math.sqrt(v_long * v_long + ref * ref)) - steer
    side = min(p[Par.side_max], max(-p[Par.side_max], -p[Par.C_s] * slip))
    return fr, side_on * side


@njit
def _unit_moment(x, y, z, fr, side):
    """r x (-fr, 1, side): body moment per unit load."""
    return y * side - z, -z * fr - x * side, x + y * fr


@njit
def _wheel_sets(p, ub, vb, wb, wx, wy, wz, steer, brake_l, brake_r, nose_side):
    """(friction, side force, unit moment x, y, z) per unit load of the nose, left and right
    main wheel sets; ``brake_l``, ``brake_r``: the main brakes acting, ``nose_side``: 1 if the
    nose tyre carries side force, 0 if it castors."""
    a_n, a_m, h1, h2, hb = p[Par.a_n], p[Par.a_m], p[Par.h_1], p[Par.h_2], 0.5 * p[Par.b_w]
    fr_n, s_n = _wheel(p, a_n, -h1, 0.0, ub, vb, wb, wx, wy, wz, steer, False, nose_side)
    fr_l, s_l = _wheel(p, -a_m, -h2, -hb, ub, vb, wb, wx, wy, wz, 0.0, brake_l, 1.0)
    fr_r, s_r = _wheel(p, -a_m, -h2, hb, ub, vb, wb, wx, wy, wz, 0.0, brake_r, 1.0)
    mx_n, my_n, mz_n = _unit_moment(a_n, -h1, 0.0, fr_n, s_n)
    mx_l, my_l, mz_l = _unit_moment(-a_m, -h2, -hb, fr_l, s_l)
    mx_r, my_r, mz_r = _unit_moment(-a_m, -h2, hb, fr_r, s_r)
    return (fr_n, s_n, mx_n, my_n, mz_n, fr_l, s_l, mx_l, my_l, mz_l, fr_r, s_r, mx_r, my_r, mz_r)


@njit
def yaw_moment_at_loads(p, P_n, P_ml, P_mr, ub, vb, wb, wx, wy, wz):
    """(yaw moment of the gear with the nose wheel straight, nose-wheel steering effectiveness
    dM_y/d(delta_nw) per radian) at known loads: the controllers' view of the tyres."""
    w = _wheel_sets(p, ub, vb, wb, wx, wy, wz, 0.0, False, False, 1.0)
    My = P_n * w[3] + P_ml * w[8] + P_mr * w[13]
    # d(side)/d(steer) = C_s while the tyre is not saturated; the moment arm is -a_n
    unsaturated = abs(w[1]) < p[Par.side_max]
    return My, -p[Par.a_n] * p[Par.C_s] * P_n if unsaturated else 0.0


@njit
def gear_loads(
    p,
    phase,
    ub,
    vb,
    wb,
    wx,
    wy,
    wz,
    steer,
    brake_l,
    brake_r,
    nose_side,
    s_pitch,
    c_pitch,
    pitch_rate,
    Fy_other,
    Mx_other,
    My_other,
    Mz_other,
):
    """Support forces and the resulting gear force (ground-plane axes) and body moment.

    ``ub, vb, wb`` is the ground velocity in body axes; ``brake_l``, ``brake_r`` the main
    brakes acting, ``nose_side`` 1 if the nose tyre carries side force (0: it castors);
    ``*_other`` are the vertical earth force and the body moments (gyroscopic terms included)
    of everything but the gear. Returns
    (P_n, P_ml, P_mr, F_long, F_side, M_x, M_y, M_z): F_long along the heading (negative:
    friction), F_side to the right in the ground plane; the vertical gear force is the sum of P.
    """
    if phase != Phase.THREE_WHEEL and phase != Phase.TWO_WHEEL:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    (fr_n, s_n, mx_n, my_n, mz_n, fr_l, s_l, mx_l, my_l, mz_l, fr_r, s_r, mx_r, my_r, mz_r) = (
        _wheel_sets(p, ub, vb, wb, wx, wy, wz, steer, brake_l, brake_r, nose_side)
    )
    # wings level: gamma'' = omega_x' - tan(pitch) omega_y' - sec^2(pitch) pitch' omega_y = 0
    t = s_pitch / c_pitch
    Jx, Jy = p[Par.J_x], p[Par.J_y]
    c_n = mx_n / Jx - t * my_n / Jy
    c_l = mx_l / Jx - t * my_l / Jy
    c_r = mx_r / Jx - t * my_r / Jy
    rhs_c = -(Mx_other / Jx - t * My_other / Jy - pitch_rate * wy / (c_pitch * c_pitch))
    rhs_a = -Fy_other
    if phase == Phase.THREE_WHEEL:
        rhs_b = -Mz_other  # omega_z' = 0
        det = (mz_l * c_r - mz_r * c_l) - (mz_n * c_r - mz_r * c_n) + (mz_n * c_l - mz_l * c_n)
        P_n = (
            rhs_a * (mz_l * c_r - mz_r * c_l)
            - (rhs_b * c_r - mz_r * rhs_c)
            + (rhs_b * c_l - mz_l * rhs_c)
        ) / det
        P_ml = (
            (rhs_b * c_r - mz_r * rhs_c)
            - rhs_a * (mz_n * c_r - mz_r * c_n)
            + (mz_n * rhs_c - rhs_b * c_n)
        ) / det
        P_mr = rhs_a - P_n - P_ml
    else:
        P_n = 0.0
        det = c_r - c_l
        P_ml = (rhs_a * c_r - rhs_c) / det
        P_mr = rhs_a - P_ml
    F_long = -(P_n * fr_n + P_ml * fr_l + P_mr * fr_r)
    F_side = P_n * s_n + P_ml * s_l + P_mr * s_r
    return (
        P_n,
        P_ml,
        P_mr,
        F_long,
        F_side,
        P_n * mx_n + P_ml * mx_l + P_mr * mx_r,
        P_n * my_n + P_ml * my_l + P_mr * my_r,
        P_n * mz_n + P_ml * mz_l + P_mr * mz_r,
    )
