"""The constrained MPC's QP solver (core/qp.py) equals quadprog, an independent solver, and
never leaves its bounds: on random box-and-rate problems and on the pitch MPC's own."""

import numpy as np
import pytest

from helpers import box_and_rate_rows, quadprog_solution
from rlv_takeoff.core.gnc import qp
from rlv_takeoff.design.gains import mpc_hessian

TOL = 1e-12


def _ours(P, q, lo, hi, ws=None):
    n = P.shape[0]
    Pinv = np.linalg.inv(P)
    Pinv = 0.5 * (Pinv + Pinv.T)
    ws = qp.workspace(n) if ws is None else ws
    d = np.empty(n)
    status, _ = qp.solve(Pinv, -Pinv @ q, lo, hi, ws, d, TOL, 1000)
    return status, d, ws


def _check(P, q, lo, hi, ws=None):
    status, d, ws = _ours(P, q, lo, hi, ws)
    assert status == qp.OPTIMAL
    A = box_and_rate_rows(P.shape[0])
    assert np.all(A @ d <= hi + 1e-10) and np.all(A @ d >= lo - 1e-10)
    np.testing.assert_allclose(d, quadprog_solution(P, q, lo, hi), rtol=0, atol=1e-9)
    return ws


def _random_problem(rng, n):
    M = rng.standard_normal((n, n))
    P = M @ M.T + n * np.eye(n) * rng.uniform(0.01, 1.0)
    q = rng.standard_normal(n) * 10.0
    box = rng.uniform(0.1, 2.0, n)
    step = rng.uniform(0.01, 0.5, n - 1)
    lo = np.concatenate([-box, -step])
    hi = np.concatenate([box * rng.uniform(0.0, 1.0, n), step])
    return P, q, lo, hi


@pytest.mark.parametrize("seed", range(40))
def test_random_problems_equal_quadprog(seed):
    rng = np.random.default_rng(seed)
    _check(*_random_problem(rng, int(rng.integers(2, 40))))


@pytest.mark.parametrize("n", [20, 100])
def test_the_mpc_hessian_saturated_and_warm_equals_quadprog(n):
    """The pitch MPC's own P, with a linear term that drives the moves far past the box and
    the rate, replayed warm from one problem to the next."""
    P = mpc_hessian(n, 0.01, 100.0)
    rng = np.random.default_rng(n)
    box, step = np.radians(30.0), np.radians(0.3)
    ws = None
    for scale in np.linspace(-3.0, 3.0, 13):
        q = -P @ (scale + 0.2 * np.cumsum(rng.standard_normal(n)))
        prev = rng.uniform(-box, box)
        lo = np.concatenate([np.full(n, -box), np.full(n - 1, -step)])
        hi = -lo
        lo[0], hi[0] = max(-box, prev - step), min(box, prev + step)
        ws = _check(P, q, lo, hi, ws)
