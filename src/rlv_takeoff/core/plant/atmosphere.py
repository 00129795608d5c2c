"""International Standard Atmosphere (ISO 2533) up to 20 km: density and speed of sound."""

import math

from rlv_takeoff.core._jit import njit

T0_K, P0_PA, LAPSE_K_M, R_AIR, GAMMA_AIR, G_ISA = 288.15, 101325.0, 0.0065, 287.05287, 1.4, 9.80665
H_TROPOPAUSE_M = 11000.0
_T11 = T0_K - LAPSE_K_M * H_TROPOPAUSE_M
_EXP = G_ISA / (R_AIR * LAPSE_K_M)
_P11 = P0_PA * (_T11 / T0_K) ** _EXP


@njit
def isa(h):
    """(rho [kg/m^3], a [m/s]) at geopotential altitude h [m] above mean sea level."""
    if h < H_TROPOPAUSE_M:
        T = T0_K - LAPSE_K_M * h
        p = P0_PA * (T / T0_K) ** _EXP
    else:
        T = _T11
        p = _P11 * math.exp(-G_ISA * (h - H_TROPOPAUSE_M) / (R_AIR * _T11))
    return p / (R_AIR * T), math.sqrt(GAMMA_AIR * R_AIR * T)


@njit
def isa_density_gradient(h):
    """d(rho)/dh [kg/m^4] at altitude h (analytic, for the guidance Jacobians)."""
    rho, _ = isa(h)
    if h < H_TROPOPAUSE_M:
        return -rho * (_EXP - 1.0) * LAPSE_K_M / (T0_K - LAPSE_K_M * h)
    return -rho * G_ISA / (R_AIR * _T11)
