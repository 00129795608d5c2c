"""Design functions of the paper's laws, on arrays (python-control style): the second-order
specification of TLC (19)-(20), the closed-form MPC (25)-(28) and the constant parts of its
constrained form (docs/model.md §8)."""

from __future__ import annotations

import functools
import math

import numpy as np


def second_order(rise_time_s: float, overshoot_pct: float) -> tuple[float, float]:
    """(omega_n, zeta) of the underdamped second-order system with the given rise time (19)
    and percent overshoot (20)."""
    ln_s = math.log(overshoot_pct / 100.0)
    zeta = -ln_s / math.sqrt(math.pi**2 + ln_s**2)
    omega_n = (math.pi - math.acos(zeta)) / (rise_time_s * math.sqrt(1.0 - zeta**2))
    return omega_n, zeta


def mpc_prediction_matrix(n: int, h: float) -> np.ndarray:
    """b of (25): alpha(t + k h) responds to u(t + j h), held over a step, with
    h^2/2 + (k - 1 - j) h^2 for j < k (rows k = 1..n, columns j = 0..n-1)."""
    k = np.arange(1, n + 1)[:, None]
    j = np.arange(n)[None, :]
    return np.where(j < k, h * h / 2.0 + (k - 1 - j) * h * h, 0.0)


def mpc_hessian(n: int, h: float, Q: float) -> np.ndarray:
    """P = Q b'b + I, the Hessian of the cost that (28) minimises."""
    b = mpc_prediction_matrix(n, h)
    return Q * b.T @ b + np.eye(n)


def mpc_gain(n: int, h: float, Q: float) -> np.ndarray:
    """(Q b'b + I)^-1 Q b' of (28): maps the predicted error y_c - y0 to the moves."""
    return np.linalg.solve(mpc_hessian(n, h, Q), Q * mpc_prediction_matrix(n, h).T)


@functools.lru_cache(maxsize=16)
def mpc_first_row(n: int, h: float, Q: float) -> np.ndarray:
    """The first row of (28), the only one the controller applies (29); designed once per
    (n, h, Q) in a process and shared, so it is read-only."""
    g = mpc_gain(n, h, Q)[0].copy()
    g.setflags(write=False)
    return g


def mpc_preview(alpha_nominal: np.ndarray, g: np.ndarray) -> np.ndarray:
    """The reference-preview part of the first move on the nominal's grid (its step being the
    control period): P[i] = sum_k g[k] (alpha[i + k + 1] - alpha[i]), alpha held at its end."""
    return _preview_windows(alpha_nominal, g.size) @ g - alpha_nominal * g.sum()


def _preview_windows(alpha_nominal: np.ndarray, n: int) -> np.ndarray:
    """Row i: alpha[i + 1 .. i + n], alpha held at its end (a read-only view)."""
    padded = np.concatenate([alpha_nominal, np.full(n, alpha_nominal[-1])])
    return np.lib.stride_tricks.sliding_window_view(padded[1:], n)[: alpha_nominal.size]


@functools.lru_cache(maxsize=8)
def constrained_mpc(n: int, h: float, Q: float) -> np.ndarray:
    """The constrained MPC's constant table for (n, h, Q) (``core/mpc.py: cmpc_elevator``): P^-1
    (n x n, symmetrised; the QP solver reads its Gram matrix off it), then the whole gain K of
    (28) applied to the error's constant part (K 1) and to its ramp (K (k + 1))_k, 2n more.
    Designed once in a process and shared, so it is read-only."""
    Pinv = np.linalg.inv(mpc_hessian(n, h, Q))
    Pinv = 0.5 * (Pinv + Pinv.T)
    K = mpc_gain(n, h, Q)
    table = np.concatenate([Pinv.ravel(), K.sum(axis=1), K @ np.arange(1.0, n + 1.0)])
    table.setflags(write=False)
    return table


def mpc_preview_bounds(alpha_nominal: np.ndarray, n: int, h: float, Q: float) -> np.ndarray:
    """Per sample i of the nominal's grid, bounds on the reference-preview part p_i = K w_i of
    the closed form's whole sequence of moves (w_i[k] = alpha[i + k + 1] - alpha[i], alpha held
    at its end, as ``mpc_preview``): max_k |p_i[k]| (first row) and max_k |p_i[k] - p_i[k-1]|
    (second). Between samples p is their linear interpolation, so the larger bound of the two
    samples holds: the constrained MPC's test that the closed form meets every row."""
    K = mpc_gain(n, h, Q)
    moves = _preview_windows(alpha_nominal, n) @ K.T - np.multiply.outer(alpha_nominal, K.sum(1))
    return np.stack([np.abs(moves).max(axis=1), np.abs(np.diff(moves, axis=1)).max(axis=1)])
