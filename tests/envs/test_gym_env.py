"""The Gymnasium environment of one takeoff (docs/open-loop.md, A Gymnasium environment):
Gymnasium's own checker, seeding, dispersions from ``np_random``, the action's sign, how an
episode ends, and the random agent of the examples."""

import ast
import runpy
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rlv_takeoff.envs as envs
from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.envs import KEYS, SPREADS, Obs, Spread, TakeoffEnv
from rlv_takeoff.envs.task import make_task

ROOT = Path(__file__).parents[2]
SHORT = 30  # steps of an episode where the test needs no more


@pytest.fixture(scope="module")
def pitch():
    return TakeoffEnv("pitch", max_episode_steps=SHORT)


@pytest.fixture(scope="module")
def rolling():
    """The pitch task from 90 m/s on the runway, undispersed: the elevator acts at once."""
    scenario, _ = load_scenario("nominal")
    return TakeoffEnv("pitch", override(scenario, initial={"V_mps": 90.0}), dispersions=())


@pytest.mark.parametrize("env_id", list(envs.IDS))
def test_gymnasiums_checker_passes_without_a_warning(env_id):
    made = gym.make(env_id, max_episode_steps=SHORT)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(made.unwrapped)
    with warnings.catch_warnings(record=True) as caught:  # through make's wrappers too: the
        warnings.simplefilter("always")  # checker's one warning is that they are there
        check_env(made)
    assert [str(w.message) for w in caught if "unwrapped" not in str(w.message)] == []
    assert made.spec.vector_entry_point == "rlv_takeoff.envs.vector:TakeoffVectorEnv"


def test_the_spaces_are_the_documented_float32_boxes(pitch):
    space = pitch.observation_space
    assert space.dtype == np.float32 and space.shape == (len(Obs),)
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
    assert space.low[Obs.alpha] == -9.0 and space.high[Obs.V] == 3.0
    assert pitch.action_space.shape == (1,) and pitch.action_space.low[0] == -1.0
    full = gym.make("RLVTakeoff-v0", max_episode_steps=SHORT).unwrapped
    assert full.action_space.shape == (5,)
    assert [lay.Cmd(c).name for c in full.task.channels][-1] == "throttle_cmd"


def test_a_seed_gives_the_same_episode(pitch):
    def episode(seed):
        obs, info = pitch.reset(seed=seed)
        out = [obs]
        for a in np.linspace(-1.0, 1.0, 10):
            out.append(pitch.step(np.array([a], np.float32))[0])
        return np.array(out), info

    first, info = episode(3)
    again, info_again = episode(3)
    other, info_other = episode(4)
    assert np.array_equal(first, again) and info == info_again
    assert not np.array_equal(first, other) and info != info_other


def test_every_dispersion_comes_from_np_random_within_its_bounds():
    a, b = TakeoffEnv("pitch", max_episode_steps=SHORT), TakeoffEnv(max_episode_steps=SHORT)
    first = [a.reset(seed=s)[1] for s in range(20)]
    assert [b.reset(seed=s)[1] for s in range(20)] == first  # two environments, one stream
    assert np.array_equal(a.reset(seed=9)[0], b.reset(seed=9)[0])
    assert not np.array_equal(a.reset(seed=9)[0], b.reset(seed=10)[0])  # Y, yaw, mass drawn
    assert set(first[0]) == set(KEYS)
    for spread in SPREADS:
        drawn = [info[spread.key] for info in first]
        assert all(spread.low <= v <= spread.high for v in drawn), spread
        assert len(set(drawn)) == 20, spread  # each seed its own value
    for key in ("wind.turbulence_seed", "sensors.seed", "control.user.seed"):
        assert len({info[key] for info in first}) == 20
    # the draws are np_random's: the generator of a seed reproduces them
    rng = np.random.default_rng(7)
    expected = a.task.dispersal.draw(rng, None)
    assert a.reset(seed=7)[1] == expected
    # after a reset without a seed the stream goes on
    assert a.reset()[1] != expected


def test_the_options_switch_dispersions_off_or_set_them(pitch):
    nominal = pitch.task.dispersal.nominal
    obs, info = pitch.reset(seed=1, options={"dispersions": False})
    assert info == nominal
    assert obs[Obs.Y] == 0.0  # the scenario's start, on the centreline
    _, info = pitch.reset(seed=1, options={"set": {"initial.Y_m": 1.5}})
    assert info["initial.Y_m"] == 1.5
    assert pitch.step(np.zeros(1))[0][Obs.Y] == pytest.approx(0.15, abs=1e-4)  # 1.5 m / 10 m
    with pytest.raises(ValueError, match=r"did you mean initial\.Y_m"):
        pitch.reset(options={"set": {"initial.Y": 1.0}})


def test_a_dispersion_outside_the_scenarios_range_is_refused():
    with pytest.raises(ValueError, match="no dispersible key"):
        Spread("uncertainty.lifts", 0.9, 1.1)
    with pytest.raises(Exception, match="Y_m"):  # off the runway: the scenario's own check
        make_task("pitch", dispersions=(Spread("initial.Y_m", -40.0, 40.0),))


def test_a_positive_elevator_action_pitches_the_nose_down(rolling):
    pitches = {}
    for action in (-1.0, 1.0):
        obs, _ = rolling.reset(seed=0)
        for _ in range(100):  # 1 s at 90 m/s
            obs, *_ = rolling.step(np.array([action], np.float32))
        pitches[action] = obs[Obs.pitch] * 10.0  # degrees
    ground = rolling.task.vehicle.gear.pitch_ground_deg
    assert pitches[-1.0] > ground + 2.0  # full nose-up elevator rotates it
    assert pitches[1.0] == pytest.approx(ground, abs=0.05)  # nose down: the nose wheel holds


def test_a_wild_policy_ends_in_a_failure_that_info_names(rolling):
    rolling.reset(seed=0)
    for _ in range(1000):
        obs, reward, terminated, truncated, info = rolling.step(np.array([-1.0], np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info == {"reason": "tail_strike", "success": False, "t_s": pytest.approx(1.44, abs=0.1)}
    assert reward < -49.0  # the failure's penalty
    assert rolling.observation_space.contains(obs)
    with pytest.raises(RuntimeError, match="reset"):
        rolling.step(np.zeros(1, np.float32))


def test_the_full_task_steers_off_the_runway():
    full = TakeoffEnv("full", dispersions=(), max_episode_steps=1000)
    full.reset(seed=0)
    hard_right = np.array([0.0, 1.0, 0.0, 1.0, 1.0], np.float32)  # rudder, nose wheel, throttle
    for _ in range(1000):
        *_, terminated, truncated, info = full.step(hard_right)
        if terminated or truncated:
            break
    assert terminated and info["reason"] == "runway_excursion"


def test_the_time_limit_truncates(pitch):
    pitch.reset(seed=0)
    for step in range(1, SHORT + 1):
        _, reward, terminated, truncated, info = pitch.step(np.zeros(1, np.float32))
        assert truncated == (step == SHORT) and not terminated
    assert info == {"reason": "time_limit", "success": False, "t_s": pytest.approx(0.3)}
    assert -0.1 < reward < 0.1  # no penalty for the time limit


def test_the_reward_is_swappable():
    calls = []

    def height(signals, actions, status):
        calls.append((signals.shape, actions.shape, status.shape))
        return signals[:, Obs.H]

    env = TakeoffEnv("pitch", reward=height, max_episode_steps=SHORT)
    env.reset(seed=0)
    _, reward, *_ = env.step(np.zeros(1, np.float32))
    assert calls == [((1, len(Obs)), (1, 1), (1,))]
    assert isinstance(reward, float) and abs(reward) < 0.1


def test_the_random_agent_example_runs(capsys):
    argv = ["gym_random_agent.py", "--episodes", "2", "--max-steps", "40"]
    old, sys.argv = sys.argv, argv
    try:
        runpy.run_path(str(ROOT / "examples" / "gym_random_agent.py"), run_name="__main__")
    finally:
        sys.argv = old
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 and all("after 40 steps, time_limit" in line for line in lines)


def test_gymnasium_is_imported_by_the_envs_package_alone():
    src = ROOT / "src" / "rlv_takeoff"
    importing = []
    for path in src.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom)
                else []
            )
            if any(n.split(".")[0] in ("gymnasium", "stable_baselines3") for n in names):
                importing.append(path.relative_to(src).as_posix())
    assert importing and all(p.startswith("envs/") for p in importing), importing


def test_the_docs_tables_are_the_code_s():
    from rlv_takeoff.envs import dispersion, observation

    text = (ROOT / "docs" / "open-loop.md").read_text()
    for name, table in (("observation: Obs", observation), ("dispersion: SPREADS", dispersion)):
        block = text.split(f"<!-- generated from envs/{name} -->\n")[1].split("\n<!-- end")[0]
        assert block == table.markdown(), name
