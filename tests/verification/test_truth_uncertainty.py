"""The truth's mass and thrust multipliers: the vehicle changes, the controllers' model and the
nominal design do not."""

import pytest

from helpers import evaluate, scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.nominal import design_key


@pytest.mark.parametrize("key", ["mass", "thrust"])
def test_the_controllers_do_not_know_them(key):
    base, vehicle = load_scenario("nominal")
    assert design_key(scenario(base, uncertainty={key: 1.1}), vehicle) == design_key(base, vehicle)


def test_mass_multiplies_the_initial_mass_and_thrust_the_engine(vehicle):
    sc = scenario(uncertainty={"mass": 1.1, "thrust": 0.9}, control={"throttle": {"y": [0.8]}})
    xdot, aux, packed = evaluate(sc)
    assert packed.x0[lay.State.m] == pytest.approx(1.1 * vehicle.mass.m_kg, rel=1e-15)
    T = 0.9 * 0.8 * vehicle.propulsion.T_max_N
    assert aux[lay.Aux.T] == pytest.approx(T, rel=1e-15)
    g = sc.environment.g_mps2
    assert xdot[lay.State.m] == pytest.approx(-T / (vehicle.propulsion.Isp_s * g), rel=1e-15)


def test_a_heavier_vehicle_lifts_off_later_on_the_same_nominal():
    base, vehicle = load_scenario("nominal")
    nominal = simulate(base, vehicle)
    heavy = simulate(scenario(base, uncertainty={"mass": 1.05}), vehicle)
    assert heavy.metrics["success"], heavy.metrics["failure_reason"]
    assert heavy.metrics["t_liftoff_s"] > nominal.metrics["t_liftoff_s"] + 1.0
    assert heavy.metrics["t_liftoff_nominal_s"] == nominal.metrics["t_liftoff_nominal_s"]


def test_the_speed_guidance_opens_the_throttle_of_a_weaker_engine():
    """With 5 % less thrust per setting, TLC's speed channel asks for about 1/0.95 of the
    throttle and the speed still follows the nominal."""
    base, vehicle = load_scenario("nominal")
    nominal = simulate(base, vehicle)
    weak = simulate(scenario(base, uncertainty={"thrust": 0.95}), vehicle)
    assert weak.metrics["success"], weak.metrics["failure_reason"]
    ratio = weak.column("throttle").mean() / nominal.column("throttle").mean()
    assert ratio == pytest.approx(1.0 / 0.95, rel=0.01)
    assert weak.metrics["V_rms_error_mps"] < 0.2
