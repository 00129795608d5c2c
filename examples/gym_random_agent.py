"""A random agent on the pitch task (docs/open-loop.md, A Gymnasium environment): a few
episodes of ``RLVTakeoffPitch-v0``, the elevator drawn uniformly at every step while the
guidance, its throttle and the lateral law fly the rest; each episode's dispersions drawn from
its seed. Prints each return and how each episode ended (a random elevator never rotates the
vehicle: it runs off the end of the runway, or out of time).

Run it: ``python examples/gym_random_agent.py [--episodes 3] [--max-steps N] [--seed 0]``.
"""

from __future__ import annotations

import argparse

import gymnasium as gym

import rlv_takeoff.envs  # noqa: F401 (registers the ids)


def main(argv: list[str] | None = None) -> list[tuple[float, str]]:
    """Fly the episodes; returns (return, reason) of each."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--max-steps", type=int, default=None, help="time limit in steps")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    limit = {} if args.max_steps is None else {"max_episode_steps": args.max_steps}
    env = gym.make("RLVTakeoffPitch-v0", **limit)
    env.action_space.seed(args.seed)
    ended = []
    for episode in range(args.episodes):
        _, dispersed = env.reset(seed=args.seed + episode)
        total, steps, done, info = 0.0, 0, False, {}
        while not done:
            _, reward, terminated, truncated, info = env.step(env.action_space.sample())
            total, steps, done = total + reward, steps + 1, terminated or truncated
        reason = info.get("reason", "time_limit")  # gymnasium's TimeLimit says no reason
        print(
            f"episode {episode}: return {total:8.2f} after {steps} steps, {reason} "
            f"(lift x{dispersed['uncertainty.lift']:.3f}, "
            f"crosswind {dispersed['wind.crosswind_mps']:+.1f} m/s)"
        )
        ended.append((total, reason))
    env.close()
    return ended


if __name__ == "__main__":
    main()
