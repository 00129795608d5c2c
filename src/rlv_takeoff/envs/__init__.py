"""Gymnasium environments of the takeoff (docs/open-loop.md, A Gymnasium environment), the one
package that imports gymnasium (``pip install "rlv-takeoff[gym]"``). Importing it registers
the ids, each with its native vector environment:

- ``RLVTakeoffPitch-v0``: the agent commands the elevator; the guidance, its throttle and the
  configured lateral law fly the rest;
- ``RLVTakeoff-v0``: the agent commands the elevator, rudder, aileron, nose wheel and throttle.

``gymnasium.make("rlv_takeoff.envs:RLVTakeoffPitch-v0")`` imports it by itself (Gymnasium 1.x
loads no plugins of its own accord)."""

from gymnasium.envs.registration import register, registry

from rlv_takeoff.envs.dispersion import KEYS, SPREADS, Spread
from rlv_takeoff.envs.observation import Obs
from rlv_takeoff.envs.reward import Reward, RewardFn
from rlv_takeoff.envs.single import TakeoffEnv
from rlv_takeoff.envs.vector import TakeoffVectorEnv

IDS = {"RLVTakeoffPitch-v0": "pitch", "RLVTakeoff-v0": "full"}

for _id, _task in IDS.items():
    if _id not in registry:  # a reload registers nothing twice
        register(
            id=_id,
            entry_point="rlv_takeoff.envs.single:TakeoffEnv",
            vector_entry_point="rlv_takeoff.envs.vector:TakeoffVectorEnv",
            kwargs={"task": _task},
        )

__all__ = [
    "IDS",
    "KEYS",
    "SPREADS",
    "Obs",
    "Reward",
    "RewardFn",
    "Spread",
    "TakeoffEnv",
    "TakeoffVectorEnv",
]
