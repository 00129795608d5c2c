"""MPC (25)-(29) and IMPC (30)-(31)."""

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import load_scenario, simulate
from rlv_takeoff.design.gains import mpc_first_row, mpc_gain, mpc_prediction_matrix


@pytest.mark.parametrize("seed", range(5))
def test_closed_form_equals_numerical_minimisation(seed):
    """(28) minimises J = sum(Q e^2 + u^2) (the printed (27) puts Q on u^2; (28) as printed,
    which we keep, is the minimiser with Q on the tracking error)."""
    rng = np.random.default_rng(seed)
    n, h, Q = 12, 0.01, rng.uniform(10.0, 1000.0)
    b = mpc_prediction_matrix(n, h)
    y0, yc = rng.normal(size=n) * 0.05, rng.normal(size=n) * 0.05

    def J(u):
        e = y0 + b @ u - yc
        return Q * e @ e + u @ u

    # minimise J numerically as a stacked least-squares problem (SVD), not by (28)'s algebra
    A = np.vstack([np.sqrt(Q) * b, np.eye(n)])
    rhs = np.concatenate([np.sqrt(Q) * (yc - y0), np.zeros(n)])
    best = np.linalg.lstsq(A, rhs, rcond=None)[0]
    u = mpc_gain(n, h, Q) @ (yc - y0)  # (28)
    np.testing.assert_allclose(u, best, rtol=1e-9, atol=1e-12 * np.abs(u).max())
    for _ in range(20):  # and no move does better
        assert J(u) <= J(u + 1e-3 * rng.normal(size=n) * np.abs(u).max())
    assert mpc_first_row(n, h, Q) @ (yc - y0) == pytest.approx(u[0])  # (29)


def test_prediction_is_exact_on_a_double_integrator():
    """alpha'' = u / J_z with u held over each step of h: (25) predicts it exactly."""
    rng = np.random.default_rng(3)
    n, h, Jz = 30, 0.01, 9.2e6
    M = rng.normal(size=n) * 1e6
    alpha0, omega0 = 0.05, -0.02
    b = mpc_prediction_matrix(n, h)
    predicted = alpha0 + omega0 * h * np.arange(1, n + 1) + b @ (M / Jz)
    a, w, exact = alpha0, omega0, []
    for k in range(n):  # exact integration of a constant acceleration over each step
        acc = M[k] / Jz
        a, w = a + w * h + 0.5 * acc * h * h, w + acc * h
        exact.append(a)
    np.testing.assert_allclose(predicted, exact, rtol=0, atol=1e-15)


def test_first_row_is_a_damped_pd_law():
    """docs/model.md §8: with n = 100, Q = 100 the first row acts like a PD law of about
    omega_n 3.1 rad/s and zeta 0.7."""
    g = mpc_first_row(100, 0.01, 100.0)
    kp, kd = g.sum(), g @ np.arange(1, 101) * 0.01
    wn, zeta = np.sqrt(kp), kd / (2 * np.sqrt(kp))
    assert 2.5 < wn < 3.7 and 0.6 < zeta < 0.85


def _k_f_errors(delta):
    base, _ = load_scenario("ground-effect-impc")
    r = simulate(scenario(base, ground_effect={"delta": delta}))
    t, phase = r.column("t_s"), r.column("phase")
    free = phase < 2.5
    settled = free & (t > t[free][0] + 1.0)  # 5 filter time constants after pitch is free
    return r, np.abs(r.column("K_F_hat") / r.column("k_ge_true") - 1.0)[settled]


@pytest.mark.parametrize("delta", [0.15, -0.15])
def test_K_F_converges_to_the_ground_effect_factor(delta):
    r, err = _k_f_errors(delta)
    assert r.metrics["success"]
    assert err.max() < 0.05
    in_effect = (r.column("H_m") < 20.0) & (r.column("phase") < 2.5)
    assert np.abs(r.column("k_ge_true")[in_effect] - 1.0).max() > 0.1  # it was really there


def test_K_F_stays_near_one_without_ground_effect():
    r, _ = _k_f_errors(0.0)
    assert np.abs(r.column("K_F_hat") - 1.0).max() < 0.02


def test_K_F_is_not_estimated_on_three_wheels():
    r, _ = _k_f_errors(0.15)
    three = r.column("phase") == 3
    assert np.all(r.column("K_F_hat")[three] == 1.0)


def test_preview_table_equals_the_sum_over_the_horizon():
    """The tabulated preview term equals g . (alpha(tau + (k+1) h) - alpha(tau)) computed
    directly, on the grid and between its samples."""
    from rlv_takeoff.design.gains import mpc_preview

    rng = np.random.default_rng(1)
    n, h = 20, 0.01
    g = mpc_first_row(n, h, 100.0)
    alpha = np.cumsum(rng.normal(size=500)) * 1e-3
    table = mpc_preview(alpha, g)
    t_grid = h * np.arange(alpha.size)
    for tau in (0.0, 0.5, 1.234, 4.8, 4.995):
        direct = sum(
            g[k] * (np.interp(tau + (k + 1) * h, t_grid, alpha) - np.interp(tau, t_grid, alpha))
            for k in range(n)
        )
        assert np.interp(tau, t_grid, table) == pytest.approx(direct, abs=1e-15)


def test_the_pitch_rate_limit_cuts_the_demand_only_near_the_limit():
    from rlv_takeoff.config import load_vehicle
    from rlv_takeoff.core import layout as lay
    from rlv_takeoff.core.gnc.mpc import rate_limited
    from rlv_takeoff.design.pack import pack

    p = pack(scenario(), load_vehicle()).p
    q = p[lay.Par.pitch_rate_max]
    assert q == pytest.approx(np.radians(5.0))
    assert rate_limited(0.05, 0.0, p) == 0.05  # far from the limit: the MPC's own demand
    assert rate_limited(1.0, q, p) == pytest.approx(0.0, abs=1e-15)  # at it: no more rate
    assert rate_limited(-1.0, -q, p) == pytest.approx(0.0, abs=1e-15)
    assert rate_limited(1.0, 1.5 * q, p) < 0.0 < rate_limited(-1.0, -1.5 * q, p)  # back


@pytest.mark.parametrize("factor", [0.3, 0.35])
def test_a_weak_pitching_moment_rotates_at_the_rate_limit_and_takes_off(factor):
    """With a third of the pitching moment the nose lifts late under full elevator; the
    closed form then asked for -56 deg of elevator, the pitch rate built to 8.6 deg/s and the
    tail struck. Now the rate stays near its 5 deg/s limit and the tail clears."""
    base, _ = load_scenario("nominal")
    r = simulate(scenario(base, uncertainty={"pitch_moment": factor}))
    assert r.metrics["success"], r.metrics["failure_reason"]
    assert r.column("omega_z_deg_s").max() < 1.25 * 5.0
    assert r.metrics["min_tail_clearance_m"] > 0.3
    K_F = r.column("K_F_hat")
    assert K_F.min() < 0.5  # the estimate goes below the paper's clamp, as the truth does
