"""Wind as a field (docs/disturbances.md): direction and sign, the logarithmic shear profile,
the 1-cosine gust, and what they do to a takeoff."""

import math

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.config import load_vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.wind import H_REF_M, wind_earth
from rlv_takeoff.design.pack import pack


def _wind(x_overrides=None, **wind):
    """(w_x, w_y, w_z) of a scenario's wind at its initial state, with the state's H, X
    changed by ``x_overrides``, and the packed parameters."""
    sc = scenario(wind=wind)
    packed = pack(sc, load_vehicle())
    x = packed.x0.copy()
    for name, value in (x_overrides or {}).items():
        x[lay.State[name]] = value
    H, X, on = x[lay.State.H], x[lay.State.X], packed.d0[lay.Disc.wind_on]
    return np.array(wind_earth(packed.p, np.zeros(lay.N_U), H, X, on)), packed.p


@pytest.mark.parametrize(
    ("from_deg", "sign_x", "sign_z"), [(0.0, -1, 0), (90.0, 0, -1), (180.0, 1, 0), (270.0, 0, 1)]
)
def test_the_direction_is_where_the_wind_blows_from(from_deg, sign_x, sign_z):
    w, _ = _wind(speed_mps=10.0, from_deg=from_deg, shear_z0_m=0.0)
    assert np.allclose(w, [10.0 * sign_x, 0.0, 10.0 * sign_z], atol=1e-12)


def test_the_shear_is_the_logarithmic_profile_through_20_ft():
    z0 = 0.04572
    _, p = _wind(speed_mps=10.0)
    cg = p[lay.Par.cg_height]
    for H in (0.0, H_REF_M - cg, 30.0, 300.0):
        w, _ = _wind({"H": H}, speed_mps=10.0)
        h = H + cg
        assert -w[0] == pytest.approx(10.0 * math.log(h / z0) / math.log(H_REF_M / z0))
    at_ref, _ = _wind({"H": H_REF_M - cg}, speed_mps=10.0)
    assert -at_ref[0] == pytest.approx(10.0, rel=1e-12)  # the given speed at 20 ft
    heights = np.linspace(0.0, 500.0, 50)
    speeds = [-_wind({"H": H}, speed_mps=10.0)[0][0] for H in heights]
    assert np.all(np.diff(speeds) > 0.0)  # more wind higher up


def test_the_gust_is_one_minus_cosine_over_twice_its_length():
    gust = {"amplitude_mps": 8.0, "length_m": 40.0, "axis": "vertical", "start_X_m": 500.0}
    for s in (-1.0, 0.0, 10.0, 40.0, 65.0, 80.0, 81.0):
        w, _ = _wind({"X": 500.0 + s}, gust=gust)
        want = 4.0 * (1.0 - math.cos(math.pi * s / 40.0)) if 0.0 <= s <= 80.0 else 0.0
        assert w[1] == pytest.approx(want, abs=1e-12) and w[0] == w[2] == 0.0
    peak, _ = _wind({"X": 540.0}, gust=gust)
    assert peak[1] == pytest.approx(8.0)
    head, _ = _wind({"X": 540.0}, gust={**gust, "axis": "head"})
    cross, _ = _wind({"X": 540.0}, gust={**gust, "axis": "cross"})
    assert head[0] == pytest.approx(-8.0) and cross[2] == pytest.approx(8.0)


def test_a_headwind_shortens_the_ground_roll_and_a_tailwind_lengthens_it():
    base, _ = load_scenario("nominal")
    rolls = {}
    for from_deg in (0.0, 180.0):
        r = simulate(scenario(base, wind={"speed_mps": 8.0, "from_deg": from_deg}))
        assert r.metrics["success"], r.metrics["failure_reason"]
        rolls[from_deg] = r.metrics["X_liftoff_m"]
        # the log carries the wind acting: a headwind is negative along x_g
        assert np.sign(r.column("wind_x_mps")[0]) == (-1.0 if from_deg == 0.0 else 1.0)
    calm = simulate(base).metrics["X_liftoff_m"]
    assert rolls[0.0] < calm - 300.0 and rolls[180.0] > calm + 300.0


def test_an_updraft_gust_after_lift_off_raises_the_vehicle_and_it_recovers():
    base, _ = load_scenario("nominal")
    gust = {"amplitude_mps": 6.0, "length_m": 60.0, "axis": "vertical", "start_X_m": 3200.0}
    r = simulate(scenario(base, wind={"gust": gust}))
    calm = simulate(base)
    assert r.metrics["success"] and calm.metrics["success"]
    X = r.column("X_m")
    inside = (X > 3200.0) & (X < 3320.0)
    assert r.column("wind_y_mps")[inside].max() == pytest.approx(6.0, rel=1e-3)
    assert r.metrics["max_abs_H_error_m"] > calm.metrics["max_abs_H_error_m"]
