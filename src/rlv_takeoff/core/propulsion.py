"""Propulsion: thrust along the body x axis through the CG, and the mass flow of (1)."""

from .._jit import njit
from .layout import P_G, P_ISP, P_ON_THRUST, P_T_MAX


@njit
def thrust(p, throttle):
    """(T [N], dm/dt [kg/s]) for the actual throttle; dm/dt = -T / (Isp g) as in (1)."""
    T = p[P_ON_THRUST] * p[P_T_MAX] * throttle
    return T, -T / (p[P_ISP] * p[P_G])
