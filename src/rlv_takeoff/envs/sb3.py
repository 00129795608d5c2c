"""The native vector environment as a stable-baselines3 ``VecEnv`` (``sb3_vec_env``), for its
algorithms (examples/train_ppo.py). stable-baselines3 is imported when an adapter is made, not
before (``pip install "rlv-takeoff[rl]"``: it needs torch)."""

from __future__ import annotations

import functools
import importlib
from collections.abc import Iterable
from typing import Any

import numpy as np

from rlv_takeoff.envs.vector import TakeoffVectorEnv


def sb3_vec_env(env: TakeoffVectorEnv) -> Any:
    """``env`` as a stable-baselines3 ``VecEnv``: ``reset() -> obs``; ``step_async(actions)``
    then ``step_wait() -> (obs, rewards, dones, infos)``, ``infos`` a dict per copy, one whose
    episode ended holding ``terminal_observation``, the end's ``reason``, ``success`` and
    ``t_s``, and every one ``TimeLimit.truncated``; ``seed(s)`` seeds the next reset (copy i:
    s + i). Attributes and methods are the vector environment's, the same for every copy.
    ``ImportError`` (with the extra to install) if stable-baselines3 is not installed."""
    return _adapter()(env)


def copy_info(info: dict[str, Any], i: int) -> dict[str, Any]:
    """Copy ``i``'s entries of a Gymnasium vector ``info`` (each key's array with its ``_key``
    mask, nested dicts alike), numpy scalars as Python's."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        mask = info.get(f"_{key}")
        if key.startswith("_") or mask is None or not mask[i]:
            continue
        item = copy_info(value, i) if isinstance(value, dict) else value[i]
        out[key] = item.item() if isinstance(item, np.generic) else item
    return out


@functools.cache
def _adapter() -> type:
    """The adapter class, made once stable-baselines3 is imported."""
    try:
        vec_env = importlib.import_module("stable_baselines3.common.vec_env")
    except ImportError as exc:
        raise ImportError(
            "the stable-baselines3 adapter needs stable-baselines3 (and torch): "
            'pip install "rlv-takeoff[rl]"'
        ) from exc

    class TakeoffSB3VecEnv(vec_env.VecEnv):  # type: ignore[name-defined]
        """A ``TakeoffVectorEnv`` as stable-baselines3 steps a ``VecEnv`` (``sb3_vec_env``)."""

        def __init__(self, env: TakeoffVectorEnv) -> None:
            self.env = env
            self._actions = np.zeros((env.num_envs, len(env.task.channels)))
            super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)

        def reset(self) -> np.ndarray:
            seeds = None if all(s is None for s in self._seeds) else self._seeds
            obs, info = self.env.reset(seed=seeds, options=self._options[0] or None)
            self.reset_infos = [copy_info(info, i) for i in range(self.num_envs)]
            self._reset_seeds()
            self._reset_options()
            return obs

        def step_async(self, actions: np.ndarray) -> None:
            self._actions = actions

        def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
            obs, rewards, terminated, truncated, info = self.env.step(self._actions)
            dones = terminated | truncated
            infos: list[dict[str, Any]] = [{"TimeLimit.truncated": False} for _ in dones]
            for i in np.flatnonzero(dones).tolist():
                mine = copy_info(info, i)
                infos[i].update(mine.pop("final_info", {}))
                infos[i]["terminal_observation"] = mine.pop("final_obs")
                infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                self.reset_infos[i] = mine  # the new episode's dispersions
            return obs, rewards.astype(np.float32), dones, infos

        def close(self) -> None:
            self.env.close()

        def _indices(self, indices: int | Iterable[int] | None) -> list[int]:
            if indices is None:
                return list(range(self.num_envs))
            return [indices] if isinstance(indices, int) else list(indices)

        def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
            return [getattr(self.env, attr_name) for _ in self._indices(indices)]

        def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
            setattr(self.env, attr_name, value)

        def env_method(
            self, method_name: str, *method_args: Any, indices: Any = None, **kwargs: Any
        ) -> list[Any]:
            method = getattr(self.env, method_name)
            return [method(*method_args, **kwargs) for _ in self._indices(indices)]

        def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
            return [False for _ in self._indices(indices)]

    return TakeoffSB3VecEnv
