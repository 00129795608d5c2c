"""``TakeoffEnv``: one takeoff as a Gymnasium environment (docs/open-loop.md, A Gymnasium
environment): an episode from brake release to the safe altitude, a failure or the time limit,
a step one control period with the agent's commands in place of the laws' own."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.envs.dispersion import SPREADS, Spread
from rlv_takeoff.envs.flights import Flights
from rlv_takeoff.envs.observation import HIGH, LOW
from rlv_takeoff.envs.reward import Reward, RewardFn
from rlv_takeoff.envs.task import make_task


def spaces(n_actions: int) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """(observation space, action space) of one copy: the scaled signals within their bounds
    (``observation.Obs``), and an action in [-1, 1] per command of the task."""
    observation = gym.spaces.Box(LOW, HIGH, dtype=np.float32)
    action = gym.spaces.Box(-1.0, 1.0, (n_actions,), dtype=np.float32)
    return observation, action


class TakeoffEnv(gym.Env[np.ndarray, np.ndarray]):
    """One takeoff, a control period a step (registered as ``RLVTakeoffPitch-v0``, the
    elevator's task, and ``RLVTakeoff-v0``, every surface and the throttle).

    Parameters
    ----------
    task : str
        "pitch": the action is the elevator, the guidance and the configured lateral law fly
        the rest; "full": elevator, rudder, aileron, nose wheel and throttle.
    scenario : Scenario, str or Path
        The scenario flown (a built-in name, a TOML file or a ``Scenario``).
    vehicle : Vehicle, optional
        Its vehicle; by default the scenario's own.
    dispersions : sequence of Spread
        What each reset draws from ``np_random`` (``dispersion.SPREADS`` by default).
    reward : RewardFn, optional
        ``reward(signals, actions, status) -> rewards`` over a batch of one (``reward.Reward()``
        by default).
    max_episode_steps : int, optional
        The time limit in steps (by default the scenario's ``run.t_end_s``).
    render_mode : None
        No rendering.
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 (gymnasium's own attribute)

    def __init__(
        self,
        task: str = "pitch",
        scenario: Scenario | str | Path = "nominal",
        vehicle: Vehicle | None = None,
        dispersions: Sequence[Spread] = SPREADS,
        reward: RewardFn | None = None,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode = {render_mode!r}: the environment does not render")
        self.task = make_task(task, scenario, vehicle, dispersions, max_episode_steps)
        self.observation_space, self.action_space = spaces(len(self.task.channels))
        self.reward = reward if reward is not None else Reward()
        self.render_mode = render_mode
        self._flights = Flights(self.task, 1)
        self._actions = np.zeros((1, len(self.task.channels)))
        self._ended = True

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Brake release with the dispersions drawn from ``np_random`` (``options``:
        ``{"dispersions": False}`` the scenario's own values, ``{"set": {key: value}}`` some
        given); ``info`` holds every dispersed value (floats)."""
        super().reset(seed=seed)
        values = self.task.dispersal.draw(self.np_random, options)
        flights = self._flights
        flights.reset(0, values)
        flights.read()
        self._ended = False
        return flights.obs[0].copy(), values

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One control period with ``action``; ``info`` is empty until the episode ends, then
        says how (``reason``, ``success``, ``t_s``)."""
        if self._ended:
            raise RuntimeError("the episode has ended: reset() before step()")
        flights, actions = self._flights, self._actions
        actions[0] = action
        status = flights.step(actions)
        reward = float(self.reward(flights.signals, actions, status)[0])
        terminated, truncated, ended = flights.ended()
        self._ended = ended > 0
        info = flights.outcome(0) if ended else {}
        return flights.obs[0].copy(), reward, bool(terminated[0]), bool(truncated[0]), info
