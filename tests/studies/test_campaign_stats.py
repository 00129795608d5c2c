"""Campaign statistics against known answers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from rlv_takeoff.studies.campaign import stats


def test_wilson_interval_matches_the_textbook():
    # Newcombe (1998), Stat. Med. 17, 857, example: 81 of 263 -> 0.2553 to 0.3662
    p = stats.proportion(81, 263)
    assert p["wilson"] == pytest.approx((0.2553, 0.3662), abs=5e-5)
    # and 0 of 10 (Wilson: 0 to 0.2775; Clopper-Pearson: 0 to 0.3085)
    zero = stats.proportion(0, 10)
    assert zero["wilson"] == pytest.approx((0.0, 0.2775), abs=5e-5)
    assert zero["exact"] == pytest.approx((0.0, 0.3085), abs=5e-5)


@pytest.mark.parametrize(("n", "order"), [(58, 0), (59, 1), (92, 1), (93, 2), (124, 3)])
def test_wilks_order_at_95_95(n, order):
    assert stats.wilks_order(n) == order


def test_tolerance_bounds_are_the_order_statistics():
    x = np.random.default_rng(0).permutation(np.arange(93.0))
    lower, upper, m = stats.tolerance_bounds(x)
    assert (lower, upper, m) == (1.0, 91.0, 2)
    assert stats.tolerance_bounds(np.arange(10.0)) == (None, None, 0)


def test_wilks_bounds_cover_at_the_confidence():
    """Over many samples of 59 normals the maximum exceeds the 95 % quantile about 95 % of
    the time (1 - 0.95^59 = 0.9515)."""
    rng = np.random.default_rng(1)
    maxima = rng.standard_normal((4000, 59)).max(axis=1)
    assert abs((maxima > 1.6449).mean() - 0.9515) < 0.012


def test_convergence_ends_at_the_estimate():
    flags = np.array([True] * 90 + [False] * 10)
    c = stats.convergence(flags)
    assert c["n"].iloc[-1] == 100 and c["p"].iloc[-1] == pytest.approx(0.9)
    assert (c["low"] <= c["p"] + 1e-12).all() and (c["p"] <= c["high"] + 1e-12).all()


def test_rank_correlation_and_failure_counts():
    x = np.linspace(0.0, 1.0, 50)
    table = pd.DataFrame(
        {
            "k": x,
            "m": x**3,
            "success": x > 0.2,
            "failure_reason": np.where(x > 0.2, None, "tail strike"),
        }
    )
    rho = stats.rank_correlations(table, ["k"], ["m"])
    assert rho.loc["k", "m"] == pytest.approx(1.0)
    assert rho.loc["k", "success"] > 0.5
    assert stats.failure_reasons(table).to_dict() == {"tail strike": 10}


def test_success_map_of_a_grid():
    table = pd.DataFrame(
        {"a": [1, 1, 2, 2], "b": ["x", "y", "x", "y"], "success": [True, False, True, None]}
    )
    m = stats.success_map(table, ["a", "b"])
    assert m["success"].tolist() == [1.0, 0.0, 1.0, 0.0]


def test_sobol_indices_of_a_known_model():
    """y = x1 + 0.2 x2 on a Saltelli sample of two uniforms: S1 = ST = (1, 0.04) / 1.04."""
    from rlv_takeoff.studies.campaign.sampling import case_inputs
    from rlv_takeoff.studies.campaign.spec import CampaignSpec, resolve

    u01 = {"dist": "uniform", "min": 0.0, "max": 1.0}
    c = resolve(
        CampaignSpec.model_validate(
            {
                "base": "nominal",
                "runs": 4 * 1024,
                "sampling": "saltelli",
                "dispersions": {"initial.Y_m": u01, "initial.X_m": u01},
            }
        )
    )
    x = case_inputs(c, np.arange(c.n_cases))
    table = pd.DataFrame({**x, "success": True, "y": x["initial.Y_m"] + 0.2 * x["initial.X_m"]})
    s = stats.sobol_indices(table, ["initial.Y_m", "initial.X_m"], ["y"], seed=1)
    assert set(s) == {"y"}  # success is constant: no indices for it
    assert s["y"]["S1"].tolist() == pytest.approx([1 / 1.04, 0.04 / 1.04], abs=0.02)
    assert s["y"]["ST"].tolist() == pytest.approx([1 / 1.04, 0.04 / 1.04], abs=0.02)
