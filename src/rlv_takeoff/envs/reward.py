"""The reward of an environment step: the default (``Reward``), documented and tunable, and the
signature of one of your own (``RewardFn``), vectorised over the copies of a batch."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np

from rlv_takeoff.envs.kernels import shaped_reward
from rlv_takeoff.envs.observation import OUTCOME


class RewardFn(Protocol):
    """A reward: ``reward(signals, actions, status) -> rewards``, for a batch of n copies.

    ``signals`` float64 (n, len(Obs)): each copy's signals after the step, SI and radians,
    unscaled and unclipped (columns by ``observation.Obs``); ``actions`` float64 (n, actions):
    the actions as given; ``status`` int64 (n,): ``layout.Status`` (0 RUNNING, else how the
    episode ended). Returns float64 (n,). The single environment calls it with n = 1."""

    def __call__(
        self, signals: np.ndarray, actions: np.ndarray, status: np.ndarray
    ) -> np.ndarray: ...


@dataclass(frozen=True)
class Reward:
    """The default reward of a step (docs/open-loop.md):

    ``per_step * (1 / (1 + e^2) - lateral * min(|Y| / offset_m, 1) - clearance * clip(1 -
    c / margin_m, 0, 1))``, plus ``success`` on reaching the safe altitude and minus
    ``failure`` on a tail strike, excursion, overrun, ground contact after lift-off or a
    non-finite state. e = (alpha - alpha_cmd) / alpha_sd * min(V_air / alpha_from_mps, 1):
    the error of alpha to the guidance's alpha command (the nominal with TLC's correction,
    what the paper's pitch laws track), in full from ``alpha_from_mps`` of airspeed (alpha
    means little at a standstill); Y the lateral offset, c the tail's clearance. A time limit
    or a rejected takeoff at rest adds nothing."""

    alpha_sd_deg: float = 1.0
    alpha_from_mps: float = 30.0
    offset_m: float = 10.0
    lateral: float = 0.5
    margin_m: float = 0.25  # the guidance's own tail margin (guidance.tail_margin_m)
    clearance: float = 1.0
    per_step: float = 0.01  # a control period of the built-in scenarios, in s: a return in s
    success: float = 25.0
    failure: float = 50.0

    def __post_init__(self) -> None:
        for name in ("alpha_sd_deg", "alpha_from_mps", "offset_m", "margin_m"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"Reward.{name} = {getattr(self, name)}: must be positive")

    def __call__(self, signals: np.ndarray, actions: np.ndarray, status: np.ndarray) -> np.ndarray:
        """The rewards of a batch (``RewardFn``)."""
        out = np.empty(signals.shape[0])
        shaped_reward(signals, status, OUTCOME, self._weights, out)
        return out

    @cached_property
    def _weights(self) -> np.ndarray:
        """The weights as ``kernels.shaped_reward`` takes them."""
        return np.array(
            [
                1.0 / math.radians(self.alpha_sd_deg),
                1.0 / self.alpha_from_mps,
                1.0 / self.offset_m,
                self.lateral,
                self.margin_m,
                self.clearance,
                self.per_step,
                self.success,
                self.failure,
            ]
        )
