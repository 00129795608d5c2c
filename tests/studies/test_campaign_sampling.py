"""Campaign sampling: the inputs of a case are a pure function of (seed, case, key), the
distributions are the ones asked for (truncation by the inverse CDF, copula correlation,
stratification), and a grid is a full factorial."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from rlv_takeoff.studies.campaign.sampling import case_inputs
from rlv_takeoff.studies.campaign.spec import CampaignSpec, resolve

LIFT = {"dist": "normal", "mean": 1.0, "std": 0.05}
WIND = {"dist": "uniform", "min": -5.0, "max": 5.0}
MU = {"dist": "choice", "values": [0.02, 0.05], "weights": [0.8, 0.2]}


def campaign(**spec):
    return resolve(CampaignSpec.model_validate({"base": "nominal", "seed": 7, **spec}))


@pytest.mark.parametrize("sampling", ["random", "lhs", "sobol"])
def test_a_case_does_not_depend_on_its_chunk(sampling):
    c = campaign(
        runs=64,
        sampling=sampling,
        dispersions={"uncertainty.lift": LIFT, "wind.crosswind_mps": WIND, "runway.mu": MU},
    )
    whole = case_inputs(c, np.arange(64))
    parts = [case_inputs(c, np.arange(a, b)) for a, b in ((0, 5), (5, 6), (6, 64))]
    backwards = case_inputs(c, np.arange(64)[::-1])
    for key in c.keys:
        assert np.array_equal(whole[key], np.concatenate([p[key] for p in parts]))
        assert np.array_equal(whole[key], backwards[key][::-1])


@pytest.mark.parametrize("sampling", ["random", "lhs", "sobol"])
def test_adding_a_key_leaves_the_other_draws_alone(sampling):
    one = campaign(runs=50, sampling=sampling, dispersions={"uncertainty.lift": LIFT})
    two = campaign(
        runs=50,
        sampling=sampling,  # sobol: appended keys only (its dimensions)
        dispersions={"uncertainty.lift": LIFT, "wind.crosswind_mps": WIND},
    )
    cases = np.arange(50)
    assert np.array_equal(
        case_inputs(one, cases)["uncertainty.lift"], case_inputs(two, cases)["uncertainty.lift"]
    )


def test_another_seed_gives_other_draws():
    a = campaign(runs=10, dispersions={"uncertainty.lift": LIFT})
    b = resolve(a.spec.model_copy(update={"seed": 8}))
    assert not np.array_equal(
        case_inputs(a, np.arange(10))["uncertainty.lift"],
        case_inputs(b, np.arange(10))["uncertainty.lift"],
    )


def test_a_truncated_normal_stays_inside_and_has_the_truncated_mean():
    spec = {"dist": "normal", "mean": 1.0, "std": 0.1, "min": 0.95, "max": 1.3}
    x = case_inputs(campaign(runs=20000, dispersions={"uncertainty.lift": spec}), np.arange(20000))[
        "uncertainty.lift"
    ]
    assert x.min() >= 0.95 and x.max() <= 1.3
    truth = stats.truncnorm((0.95 - 1.0) / 0.1, (1.3 - 1.0) / 0.1, loc=1.0, scale=0.1)
    assert abs(x.mean() - truth.mean()) < 4 * truth.std() / np.sqrt(x.size)
    assert abs(x.std() - truth.std()) < 0.02 * truth.std()
    assert (x == 0.95).sum() == 0  # truncated, not clipped: no mass piled on the bound


def test_a_gaussian_copula_gives_the_correlation():
    c = campaign(
        runs=20000,
        dispersions={"uncertainty.lift": LIFT, "uncertainty.drag": LIFT},
        correlations=[
            {"keys": ["uncertainty.lift", "uncertainty.drag"], "matrix": [[1.0, 0.5], [0.5, 1.0]]}
        ],
    )
    x = case_inputs(c, np.arange(20000))
    r = np.corrcoef(x["uncertainty.lift"], x["uncertainty.drag"])[0, 1]
    assert abs(r - 0.5) < 0.03
    assert abs(x["uncertainty.lift"].std() - 0.05) < 0.002  # the marginals are kept


@pytest.mark.parametrize("n", [37, 64])
def test_lhs_hits_every_stratum_once(n):
    c = campaign(
        runs=n, sampling="lhs", dispersions={"uncertainty.lift": LIFT, "wind.crosswind_mps": WIND}
    )
    wind = case_inputs(c, np.arange(n))["wind.crosswind_mps"]
    strata = np.floor((wind + 5.0) / 10.0 * n).astype(int)
    assert sorted(strata) == list(range(n))


def test_sobol_is_stratified_per_key_and_not_degenerate_across_keys():
    n = 256
    c = campaign(
        runs=n,
        sampling="sobol",
        dispersions={
            "wind.crosswind_mps": WIND,
            "initial.Y_m": {"dist": "uniform", "min": 0.0, "max": 1.0},
        },
    )
    x = case_inputs(c, np.arange(n))
    u = (x["wind.crosswind_mps"] + 5.0) / 10.0
    assert sorted(np.floor(u * n).astype(int)) == list(range(n))
    # 2-D: each of the 16 x 16 squares holds one point (a (0, 8, 2)-net), no diagonal
    cells = np.floor(u * 16).astype(int) * 16 + np.floor(x["initial.Y_m"] * 16).astype(int)
    assert len(set(cells)) == 256
    assert abs(np.corrcoef(u, x["initial.Y_m"])[0, 1]) < 0.1


def test_choice_frequencies_follow_the_weights():
    mu = case_inputs(campaign(runs=5000, dispersions={"runway.mu": MU}), np.arange(5000))[
        "runway.mu"
    ]
    assert set(mu) == {0.02, 0.05}
    assert abs((mu == 0.05).mean() - 0.2) < 0.02


def test_a_grid_is_a_full_factorial_with_runs_per_point():
    c = campaign(
        runs=2,
        grid={"uncertainty.lift": [0.9, 1.0, 1.1], "control.pitch": ["impc", "mpc"]},
        dispersions={"wind.crosswind_mps": WIND},
    )
    assert c.n_cases == 12
    x = case_inputs(c, np.arange(12))
    points = list(zip(x["uncertainty.lift"], x["control.pitch"], strict=True))
    assert points[::2] == [(a, b) for a in (0.9, 1.0, 1.1) for b in ("impc", "mpc")]
    assert points[::2] == points[1::2]
    assert len(set(x["wind.crosswind_mps"])) == 12


def test_a_saltelli_sample_has_the_layout_of_salib():
    c = campaign(
        runs=8 * 4,
        sampling="saltelli",
        dispersions={"uncertainty.lift": LIFT, "wind.crosswind_mps": WIND},
    )
    x = case_inputs(c, np.arange(32))
    a, b = x["uncertainty.lift"].reshape(8, 4), x["wind.crosswind_mps"].reshape(8, 4)
    # rows: A, AB_1 (B's first column), AB_2 (B's second), B
    assert np.array_equal(a[:, 1], a[:, 3]) and np.array_equal(b[:, 1], b[:, 0])
    assert np.array_equal(a[:, 2], a[:, 0]) and np.array_equal(b[:, 2], b[:, 3])


@pytest.mark.parametrize("sampling", ["random", "lhs", "sobol"])
def test_a_seed_is_an_integer_that_validates_as_one(sampling):
    """{ dist = "seed" }: integers in [0, 2^31), distinct across cases, that a scenario's int
    key takes (strict validation refuses a float), in an integer column."""
    from rlv_takeoff.studies.campaign.cases import case_scenario
    from rlv_takeoff.studies.campaign.runner import chunks, input_types

    c = campaign(runs=64, sampling=sampling, dispersions={"wind.turbulence_seed": {"dist": "seed"}})
    seeds = case_inputs(c, np.arange(64))["wind.turbulence_seed"]
    assert seeds.dtype == np.int64 and seeds.min() >= 0 and seeds.max() < 2**31
    assert len(set(seeds.tolist())) == 64
    chunk = next(chunks(c, [(0, 63)], 8))
    value = chunk.inputs(3)["wind.turbulence_seed"]
    assert type(value) is int
    assert case_scenario(c.base, "t", 3, chunk.inputs(3)).wind.turbulence_seed == value
    assert str(input_types(c)["wind.turbulence_seed"]) == "int64"


@pytest.mark.parametrize("sampling", ["random", "sobol", "lhs"])
def test_a_campaign_grows_where_its_draws_do_not_depend_on_its_size(sampling):
    """--resume with more runs: allowed where case i draws the same whatever the runs."""
    dispersions = {"uncertainty.lift": LIFT, "wind.crosswind_mps": WIND, "runway.mu": MU}
    small, big = (campaign(runs=n, sampling=sampling, dispersions=dispersions) for n in (20, 50))
    prefix = [
        np.array_equal(case_inputs(small, np.arange(20))[k], case_inputs(big, np.arange(20))[k])
        for k in small.keys
    ]
    assert small.grows == all(prefix) == (sampling != "lhs")
    assert not campaign(grid={"uncertainty.lift": [1.0, 1.1]}, runs=3).grows
