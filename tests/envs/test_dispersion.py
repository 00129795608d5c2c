"""A reset's dispersions reach the run's arrays as ``design.pack`` would pack them: the fast
path of the environments (``envs.dispersion``) equals packing the scenario anew, bit for bit,
for every dispersible key, the seeds' tables included."""

import numpy as np
import pytest

from rlv_takeoff.config import load_scenario, override, validate_scenario
from rlv_takeoff.config.keys import nest
from rlv_takeoff.core import layout as lay
from rlv_takeoff.envs import KEYS
from rlv_takeoff.envs.dispersion import SEEDS, Dispersal, Spread
from rlv_takeoff.simulation.flight import prepare

# every dispersible key, wide, on a scenario with turbulence and a noisy sensor, so that the
# tables of both seeds are there; a psi_V given and not (the heading of the velocity)
WIDE = (
    Spread("uncertainty.lift", 0.7, 1.3),
    Spread("uncertainty.drag", 0.7, 1.3),
    Spread("uncertainty.pitch_moment", 0.5, 1.5),
    Spread("uncertainty.thrust", 0.8, 1.2),
    Spread("uncertainty.mass", 0.8, 1.2),
    Spread("ground_effect.delta", 0.0, 0.5),
    Spread("wind.speed_mps", 0.0, 10.0),
    Spread("wind.from_deg", -180.0, 180.0),
    Spread("wind.crosswind_mps", -8.0, 8.0),
    Spread("initial.Y_m", -3.0, 3.0),
    Spread("initial.yaw_deg", -5.0, 5.0),
)


@pytest.mark.parametrize("start", [{}, {"V_mps": 20.0, "psi_V_deg": 1.0}])
def test_the_fast_path_is_packing_anew(start):
    scenario, vehicle = load_scenario("turbulence-moderate")
    scenario, vehicle = validate_scenario(
        override(
            scenario,
            run={"t_end_s": 2.0, "log_every_steps": 0},
            sensors={"alpha": {"noise_deg_per_rtHz": 0.01}},
            initial=start,
        ),
        vehicle,
    )
    packed = prepare(scenario, vehicle)[0]
    dispersal = Dispersal(scenario, vehicle, packed, WIDE)
    assert set(dispersal.nominal) == set(KEYS)
    rng = np.random.default_rng(0)
    p, tab, seeds = packed.p.copy(), packed.tab.copy(), np.full(2, -1)
    for _ in range(4):
        values = dispersal.draw(rng, None)
        x0, d0 = dispersal.write(values, p, tab, seeds)
        given = {k: int(v) if k in SEEDS else v for k, v in values.items()}
        want = prepare(override(scenario, **nest(given)), vehicle)[0]
        for name, got in (("p", p), ("tab", tab), ("x0", x0), ("d0", d0)):
            assert np.array_equal(got, getattr(want, name)), name
    # the crosswind blows from the start only where its onset is below the start
    values["wind.crosswind_mps"] = 0.0
    assert dispersal.write(values, p, tab, seeds)[1][lay.Disc.wind_on] == 1
