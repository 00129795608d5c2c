"""Component models alone: the actuator (its slope is the rate limit, as JSBSim tests its
actuator) and the ISA atmosphere against the standard table."""

import numpy as np
import pytest

from rlv_takeoff.core.plant.actuators import actuator_rate
from rlv_takeoff.core.plant.atmosphere import isa

RATE, TAU, LIMIT = np.radians(30.0), 0.05, np.radians(30.0)


def _respond(command, t_end=2.0, dt=1e-4):
    """Integrate the actuator alone from 0 towards ``command`` (forward Euler, fine step)."""
    t = np.arange(0.0, t_end, dt)
    x = np.zeros_like(t)
    for i in range(1, t.size):
        x[i] = x[i - 1] + dt * actuator_rate(x[i - 1], command, -LIMIT, LIMIT, RATE, TAU)
    return t, x


def test_a_large_step_moves_at_the_rate_limit_then_settles_on_the_lag():
    t, x = _respond(np.radians(20.0))
    slope = np.diff(x) / np.diff(t)
    assert slope.max() == pytest.approx(RATE, rel=1e-12)  # never faster than the limit
    moving = x < np.radians(20.0) - RATE * TAU  # where the lag would be faster
    np.testing.assert_allclose(slope[moving[1:]], RATE, rtol=1e-9)
    assert x[-1] == pytest.approx(np.radians(20.0), abs=1e-9)


def test_a_small_step_is_a_first_order_lag():
    step = np.radians(0.5)  # step / tau < rate: no limit
    t, x = _respond(step, t_end=0.3)
    np.testing.assert_allclose(x, step * (1.0 - np.exp(-t / TAU)), atol=1e-3 * step)


def test_the_command_is_clipped_to_the_position_limit():
    _, x = _respond(np.radians(60.0), t_end=4.0)
    assert x.max() == pytest.approx(LIMIT, abs=1e-9)


# ISO 2533 / U.S. Standard Atmosphere 1976 by geopotential altitude: h [m], T [K], p [Pa]
ISA_TABLE = [
    (0.0, 288.15, 101325.0),
    (1000.0, 281.65, 89874.6),
    (5000.0, 255.65, 54019.9),
    (11000.0, 216.65, 22632.1),
    (15000.0, 216.65, 12044.6),
    (20000.0, 216.65, 5474.89),
]
R_AIR = 287.05287


@pytest.mark.parametrize(("h", "T", "p"), ISA_TABLE)
def test_isa_against_the_standard_table(h, T, p):
    rho, a = isa(h)
    assert rho == pytest.approx(p / (R_AIR * T), rel=1e-4)
    assert a == pytest.approx(np.sqrt(1.4 * R_AIR * T), rel=1e-6)
