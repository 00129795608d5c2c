"""Propulsion: the engines' thrust along the body x axis, the yaw moment of their lateral
positions (an engine out gives the asymmetric thrust of FAR 25.149), and the mass flow of (1)."""

import math

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.layout import Par


@njit
def engines(p, throttle, t_fail, k):
    """(T [N], yaw moment M_y [N m]) of the engines at the actual ``throttle`` with the thrust
    multiplier k. Each of the ``engines`` gives T/n at its lateral position z_k (M_y =
    sum z_k T_k: an engine on the right yaws the nose left); the failed one loses
    (1 - thrust_left)(1 - exp(-t_fail / tau)) of its share, t_fail [s] since it failed.
    Scalars but p, as in every helper of the derivatives (``eom._fault``)."""
    T_all = p[Par.on_thrust] * k * p[Par.T_max] * throttle
    share = T_all / p[Par.engines]
    if t_fail == 0.0:  # no failure yet: the common case, without the exponential
        return T_all, share * p[Par.engine_sum_z]
    lost = share * (1.0 - p[Par.fail_left]) * (1.0 - math.exp(-t_fail / p[Par.fail_tau]))
    return T_all - lost, share * p[Par.engine_sum_z] - lost * p[Par.fail_z]


@njit
def thrust(p, throttle, t_fail):
    """(T [N], dm/dt [kg/s], M_y [N m]) of the truth (its thrust multiplier k_T);
    dm/dt = -T / (Isp g) as in (1)."""
    T, M_y = engines(p, throttle, t_fail, p[Par.k_T])
    return T, -T / (p[Par.Isp] * p[Par.g]), M_y
