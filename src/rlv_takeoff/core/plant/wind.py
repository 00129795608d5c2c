"""Wind in the earth frame (docs/model.md §5): a steady wind by speed and direction with a
logarithmic shear profile (MIL-F-8785C), a 1-cosine discrete gust (CS/FAR 25.341's shape) and
the paper's crosswind (V.C), on from brake release or switched on by the onset event; the
Dryden turbulence of the step (``turbulence.py``) adds to them."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import Cmd, GustAxis, Par

H_REF_M = 6.096  # 20 ft: the height the steady wind is given at (MIL-F-8785C)


@njit
def shear_factor(h, z0):
    """W(h) / W(20 ft) = ln(h / z0) / ln(20 ft / z0), zero below z0; 1 without shear."""
    if z0 <= 0.0:
        return 1.0
    return math.log(max(h, z0) / z0) / math.log(H_REF_M / z0)


@njit
def gust(s, amplitude, length):
    """The 1-cosine gust U(s) = A/2 (1 - cos(pi s / H)) over 0 <= s <= 2H, zero elsewhere."""
    if s < 0.0 or s > 2.0 * length:
        return 0.0
    return 0.5 * amplitude * (1.0 - math.cos(math.pi * s / length))


@njit
def mean_wind(p, H, X, wind_on):
    """(w_x, w_y, w_z) [m/s] without the turbulence at the vehicle, H above the runway and X
    along it (``wind_on`` 1 once the paper's crosswind is on): x_g along the runway, y_g up,
    z_g to the right.

    The steady wind blows from ``wind_from`` (0 a headwind, pi/2 from the right) at its speed
    times the shear factor at the CG's height above the runway; the gust acts along its axis
    (a headwind, an updraft, or blowing to the right) by the distance X run into it."""
    h = H + p[Par.cg_height]
    W = p[Par.wind_speed] * shear_factor(h, p[Par.wind_z0])
    wx = -W * math.cos(p[Par.wind_from])
    wy = 0.0
    wz = -W * math.sin(p[Par.wind_from]) + p[Par.crosswind] * wind_on
    U = gust(X - p[Par.gust_start], p[Par.gust_amplitude], p[Par.gust_length])
    axis = int(p[Par.gust_axis])
    if axis == GustAxis.HEAD:
        wx -= U
    elif axis == GustAxis.VERTICAL:
        wy += U
    else:
        wz += U
    return wx, wy, wz


@njit
def wind_earth(p, u, H, X, wind_on):
    """(w_x, w_y, w_z) [m/s] acting at the vehicle: the mean wind and the turbulence of the
    step (u_g along x_g, w_g up, v_g along z_g)."""
    wx, wy, wz = mean_wind(p, H, X, wind_on)
    if p[Par.turb_W20] <= 0.0:  # the mean wind bit for bit (adding +0.0 would turn a -0.0)
        return wx, wy, wz
    return wx + u[Cmd.u_g], wy + u[Cmd.w_g], wz + u[Cmd.v_g]
