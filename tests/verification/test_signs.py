"""Sign checks of docs/model.md §3: weathervane, dihedral, damping, and each control surface."""

import math

import numpy as np
import pytest

from helpers import evaluate, scenario
from rlv_takeoff import simulate
from rlv_takeoff.core import layout as lay

# airborne, wings level, engine off, so every moment is aerodynamic
FLIGHT = dict(
    initial={"H_m": 300.0, "V_mps": 120.0, "pitch_deg": 5.0},
    forces={"thrust": False, "gravity": False},
    run={"t_end_s": 2.0},
)


def accel(u=None, **initial):
    sc = scenario(**{**FLIGHT, "initial": {**FLIGHT["initial"], **initial}})
    xdot, aux, packed = evaluate(sc, u=u)
    return xdot[[lay.State.omega_x, lay.State.omega_y, lay.State.omega_z]], aux, packed


def test_sideslip_from_the_right_is_positive_beta():
    """Velocity 2 deg to the right of the nose (nose yawed left of it): air from the right."""
    _, aux, _ = accel(yaw_deg=2.0, psi_V_deg=0.0)
    assert aux[lay.Aux.beta] == pytest.approx(math.radians(2.0), rel=0.05)


def test_weathervane_and_dihedral():
    """beta > 0 yaws the nose right (omega_y' < 0, into the wind) and lifts the windward
    (right) wing: roll to the left is negative roll (positive roll puts the right wing down)."""
    w, _, _ = accel(yaw_deg=2.0, psi_V_deg=0.0)
    w0, _, _ = accel()
    assert w[1] < 0.0 and w0[1] == pytest.approx(0.0, abs=1e-12)
    assert w[0] < 0.0 and w0[0] == pytest.approx(0.0, abs=1e-12)


def test_weathervane_turns_the_nose_into_the_wind_over_time():
    r = simulate(
        scenario(**{**FLIGHT, "initial": {**FLIGHT["initial"], "yaw_deg": 2.0, "psi_V_deg": 0.0}})
    )
    beta = r.column("beta_deg")
    assert beta[0] > 1.9 and beta[-1] < 0.5 * beta[0]
    assert r.column("yaw_deg")[-1] < r.column("yaw_deg")[0]


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_each_rate_is_damped(axis):
    rates = [0.0, 0.0, 0.0]
    rates[axis] = 5.0
    w, _, _ = accel(omega_deg_s=rates)
    w0, _, _ = accel()
    assert w[axis] < w0[axis]


@pytest.mark.parametrize(
    ("index", "axis"),
    [(lay.Cmd.delta_e_cmd, 2), (lay.Cmd.delta_r_cmd, 1), (lay.Cmd.delta_a_cmd, 0)],
)
def test_positive_deflection_gives_a_negative_moment_about_its_axis(index, axis):
    sc = scenario(**FLIGHT)
    _, _, packed = evaluate(sc)
    x = packed.x0.copy()
    state = {
        lay.Cmd.delta_e_cmd: lay.State.delta_e,
        lay.Cmd.delta_r_cmd: lay.State.delta_r,
        lay.Cmd.delta_a_cmd: lay.State.delta_a,
    }[index]
    x[state] = math.radians(5.0)
    xdot, _, _ = evaluate(sc, x=x)
    xdot0, _, _ = evaluate(sc)
    moment_axis = [lay.State.omega_x, lay.State.omega_y, lay.State.omega_z][axis]
    assert xdot[moment_axis] < xdot0[moment_axis]


def test_nose_up_elevator_pitches_up_and_lifts_nose_wheel():
    """On the runway a negative elevator unloads the nose wheel."""
    sc = scenario(initial={"V_mps": 80.0})
    _, aux0, packed = evaluate(sc)
    x = packed.x0.copy()
    x[lay.State.delta_e] = math.radians(-20.0)
    _, aux, _ = evaluate(sc, x=x)
    assert aux[lay.Aux.P_n] < aux0[lay.Aux.P_n]


def test_nose_wheel_steering_right_yaws_right():
    """delta_nw > 0 steers the nose wheel right: negative yaw moment, as for the rudder."""
    sc = scenario(initial={"V_mps": 20.0})
    _, _, packed = evaluate(sc)
    x = packed.x0.copy()
    x[lay.State.delta_nw] = math.radians(3.0)
    xdot, aux, _ = evaluate(sc, x=x)
    assert xdot[lay.State.omega_y] < 0.0 and aux[lay.Aux.F_side] > 0.0
    assert np.isfinite(xdot).all()
