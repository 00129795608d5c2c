"""PPO of stable-baselines3 on the pitch task (docs/open-loop.md, A Gymnasium environment):
the native vector environment, all its copies stepped in one compiled call, through the
adapter to SB3's ``VecEnv``. Not run by the tests (it needs torch): install the extra first,
``pip install "rlv-takeoff[rl]"``.

Run it: ``python examples/train_ppo.py [--envs 16] [--steps 200000] [--out ppo_pitch]``;
then it flies one deterministic episode of the trained policy and says how it ended.
"""

from __future__ import annotations

import argparse
import sys

try:
    from stable_baselines3 import PPO
except ImportError:
    sys.exit('error: train_ppo.py needs stable-baselines3 and torch: pip install "rlv-takeoff[rl]"')

from rlv_takeoff.envs import TakeoffVectorEnv
from rlv_takeoff.envs.sb3 import sb3_vec_env


def main(argv: list[str] | None = None) -> None:
    """Train, save, and fly the policy once."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=16, help="copies stepped together")
    parser.add_argument("--steps", type=int, default=200_000, help="environment steps in all")
    parser.add_argument("--out", default="ppo_pitch", help="where the model is saved")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    env = sb3_vec_env(TakeoffVectorEnv(num_envs=args.envs, task="pitch"))
    env.seed(args.seed)
    model = PPO("MlpPolicy", env, n_steps=512, batch_size=2048, gamma=0.999, verbose=1)
    model.learn(total_timesteps=args.steps)
    model.save(args.out)
    print(f"saved {args.out}.zip")
    obs, total = env.reset(), 0.0
    while True:
        action, _ = model.predict(obs, deterministic=True)
        obs, rewards, dones, infos = env.step(action)
        total += float(rewards[0])
        if dones[0]:
            print(f"one episode of the policy: return {total:.2f}, {infos[0]['reason']}")
            break


if __name__ == "__main__":
    main()
