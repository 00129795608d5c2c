"""Actuators: position limit on the command, first-order lag, rate limit on the motion."""

from rlv_takeoff.core._jit import njit


@njit
def actuator_rate(actual, command, lo, hi, rate, tau):
    """d(actual)/dt = clip((clip(command, lo, hi) - actual) / tau, -rate, rate)."""
    target = min(hi, max(lo, command))
    return min(rate, max(-rate, (target - actual) / tau))
