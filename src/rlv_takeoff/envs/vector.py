"""``TakeoffVectorEnv``: n takeoffs as one Gymnasium vector environment, all copies stepped by
one call of the compiled loop a step (docs/open-loop.md, A Gymnasium environment); its
transitions are those of ``SyncVectorEnv`` of ``TakeoffEnv`` for the same seeds."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.envs.dispersion import SPREADS, Spread
from rlv_takeoff.envs.flights import Flights
from rlv_takeoff.envs.reward import Reward, RewardFn
from rlv_takeoff.envs.single import spaces
from rlv_takeoff.envs.task import make_task


class TakeoffVectorEnv(VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """``num_envs`` takeoffs of one task, stepped together (``gymnasium.make_vec`` of the ids
    gives it). The parameters are ``TakeoffEnv``'s; copy i is seeded ``seed + i``.

    Autoreset is ``SAME_STEP``: a copy whose episode ends is reset in the same step; the
    observation returned is its new episode's first, ``infos["final_obs"][i]`` and
    ``infos["final_info"][i]`` (reason, success, t_s) the end's, and the dispersed values of
    the new episode are in ``infos`` as a reset gives them. ``infos`` is empty on a step where
    no episode ended.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (gymnasium's own attribute)
        "autoreset_mode": AutoresetMode.SAME_STEP,
        "render_modes": [],
    }

    def __init__(
        self,
        num_envs: int = 1,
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
        if num_envs < 1:
            raise ValueError(f"num_envs = {num_envs}: at least 1")
        self.task = make_task(task, scenario, vehicle, dispersions, max_episode_steps)
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = spaces(len(self.task.channels))
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.reward = reward if reward is not None else Reward()
        self.render_mode = render_mode
        self._flights = Flights(self.task, num_envs)
        self._rngs: list[np.random.Generator | None] = [None] * num_envs

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Every copy (or those of ``options["reset_mask"]``) at brake release, copy i seeded
        ``seed + i`` (or ``seed[i]``; None: its generator goes on, or a fresh one); the other
        ``options`` are ``TakeoffEnv.reset``'s."""
        n = self.num_envs
        seeds = [seed + i for i in range(n)] if isinstance(seed, int) else seed or [None] * n
        if len(seeds) != n:
            raise ValueError(f"{len(seeds)} seeds for {n} copies")
        options = dict(options or {})
        mask = np.asarray(options.pop("reset_mask", np.ones(n, bool)), bool)
        infos: dict[str, Any] = {}
        for i in np.flatnonzero(mask).tolist():
            if seeds[i] is not None or self._rngs[i] is None:
                self._rngs[i] = seeding.np_random(seeds[i])[0]
            infos = self._add_info(infos, self._reset_copy(i, options), i)
        self._flights.read()
        return self._flights.obs.copy(), infos

    def _reset_copy(self, i: int, options: dict[str, Any] | None) -> dict[str, float]:
        """Copy ``i`` at brake release, its dispersions drawn from its generator; their
        values."""
        rng = self._rngs[i]
        assert rng is not None
        values = self.task.dispersal.draw(rng, options)
        self._flights.reset(i, values)
        return values

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Every copy one control period with its row of ``actions``; a copy whose episode
        ended is reset (``SAME_STEP``)."""
        flights = self._flights
        actions = np.asarray(actions, np.float64).reshape(self.num_envs, -1)
        status = flights.step(actions)
        rewards = self.reward(flights.signals, actions, status)
        terminated, truncated, ended = flights.ended()
        infos: dict[str, Any] = {}
        if ended:  # rare: a copy's episode lasts thousands of steps
            for i in np.flatnonzero(terminated | truncated).tolist():
                end = {"final_obs": flights.obs[i].copy(), "final_info": flights.outcome(i)}
                infos = self._add_info(infos, end, i)
                infos = self._add_info(infos, self._reset_copy(i, None), i)
            flights.read()
        return flights.obs.copy(), rewards, terminated, truncated, infos
