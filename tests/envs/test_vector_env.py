"""The native vector environment: the transitions of ``SyncVectorEnv`` of the single one for
the same seeds and actions, through autoresets; what ``make_vec`` gives; the adapter to
stable-baselines3 (where it is installed)."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import rlv_takeoff.envs  # noqa: F401 (registers the ids)
from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.envs import Obs, TakeoffEnv, TakeoffVectorEnv
from rlv_takeoff.envs.sb3 import copy_info

N = 4


def _pair(limit, scenario="nominal", task="pitch"):
    """(native, SyncVectorEnv of the single environment) of N copies."""
    native = TakeoffVectorEnv(N, task, scenario, max_episode_steps=limit)
    sync = SyncVectorEnv(
        [lambda: TakeoffEnv(task, scenario, max_episode_steps=limit) for _ in range(N)],
        autoreset_mode=AutoresetMode.SAME_STEP,
    )
    return native, sync


def _same(a, b):
    """Two vector infos (nested dicts of arrays) equal, the object arrays element by element."""
    assert a.keys() == b.keys()
    for key in a:
        if isinstance(a[key], dict):
            _same(a[key], b[key])
        elif a[key].dtype == object:
            assert all(
                (x is None and y is None) or np.array_equal(x, y)
                for x, y in zip(a[key], b[key], strict=True)
            ), key
        else:
            assert np.array_equal(a[key], b[key]), key


def test_the_native_vector_env_gives_sync_vector_envs_transitions():
    """Copies of a short time limit and one that strikes its tail (a fast start on full
    nose-up elevator) end at different steps, each reset within the step (SAME_STEP)."""
    scenario, _ = load_scenario("nominal")
    fast = override(scenario, initial={"V_mps": 90.0})
    native, sync = _pair(160, fast)
    rng = np.random.default_rng(0)
    obs, info = native.reset(seed=11)
    obs_s, info_s = sync.reset(seed=11)
    assert np.array_equal(obs, obs_s)
    _same(info, info_s)
    ends = 0
    for step in range(400):
        actions = rng.uniform(-1.0, 1.0, (N, 1)).astype(np.float32)
        actions[0] = -1.0  # copy 0 pulls: a tail strike
        got, want = native.step(actions), sync.step(actions)
        for a, b in zip(got[:4], want[:4], strict=True):
            assert np.array_equal(a, b), step
        _same(got[4], want[4])
        ends += int(np.sum(got[2] | got[3]))
        if got[2][0]:
            assert got[4]["final_info"]["reason"][0] == "tail_strike"
            assert got[0][0][Obs.V] == pytest.approx(0.9)  # its new episode, at 90 m/s
    assert ends >= N + 2  # every copy reset at least once, the striking one more often


def test_the_vector_env_is_what_make_vec_gives():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make_vec("RLVTakeoff-v0", num_envs=3, max_episode_steps=5)
    assert isinstance(env, TakeoffVectorEnv) and env.num_envs == 3
    assert env.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert env.action_space.shape == (3, 5) and env.observation_space.shape == (3, len(Obs))
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, rewards, terminated, truncated, info = env.step(env.action_space.sample())
    assert truncated.all() and not terminated.any()  # the time limit, every copy reset
    assert list(info["final_info"]["reason"]) == ["time_limit"] * 3
    assert env.observation_space.contains(obs) and rewards.dtype == np.float64


def test_a_reset_mask_resets_those_copies_alone():
    env = TakeoffVectorEnv(3, max_episode_steps=50)
    env.reset(seed=0)
    for _ in range(10):
        before, *_ = env.step(np.zeros((3, 1)))
    after, info = env.reset(options={"reset_mask": np.array([False, True, False])})
    assert np.array_equal(after[[0, 2]], before[[0, 2]])
    assert after[1][Obs.V] == 0.0 and list(info["_uncertainty.lift"]) == [False, True, False]


def test_the_stable_baselines3_adapter():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.env_checker import check_env

    from rlv_takeoff.envs.sb3 import sb3_vec_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(TakeoffEnv(max_episode_steps=20))
    venv = sb3_vec_env(TakeoffVectorEnv(2, max_episode_steps=3))
    assert venv.seed(5) == [5, 6]
    obs = venv.reset()
    assert obs.shape == (2, len(Obs)) and "uncertainty.lift" in venv.reset_infos[1]
    for _ in range(3):
        obs, rewards, dones, infos = venv.step(np.zeros((2, 1)))
    assert dones.all() and rewards.dtype == np.float32
    assert all(i["TimeLimit.truncated"] and i["reason"] == "time_limit" for i in infos)
    assert infos[0]["terminal_observation"].shape == (len(Obs),)
    assert venv.get_attr("render_mode") == [None, None]


def test_an_info_is_split_by_copy():
    info = {
        "a": np.array([1.0, 2.0]),
        "_a": np.array([False, True]),
        "f": {"r": np.array(["x", None], object), "_r": np.array([True, False])},
        "_f": np.array([True, False]),
    }
    assert copy_info(info, 0) == {"f": {"r": "x"}}
    assert copy_info(info, 1) == {"a": 2.0}
    assert type(copy_info(info, 1)["a"]) is float
