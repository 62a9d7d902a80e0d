"""Train a stable-baselines3 PPO dog on the vector environment for a wall-time budget, then
measure it on fresh episodes as `evolution.evaluate` measures a controller.

    python tools/train_ppo.py scenarios/one_dog.yaml --minutes 10 --out ppo-dog.zip

Training episodes come from seed TRAINING_SEED, never the evaluation's (the scenario's seed,
stream 0, as `evolution.evaluate`); the policy acts deterministically when measured.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

from shepherd_pymunk.engines.episodes import standard_error
from shepherd_pymunk.learning.sb3 import HerdingSB3VecEnv
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

TRAINING_SEED = 20_140_719  # Strömbom et al.'s article number: any seed but the evaluation's


class _WallClock(BaseCallback):
    """Stops training once `seconds` of wall time have passed."""

    def __init__(self, seconds: float) -> None:
        super().__init__()
        self.deadline = time.perf_counter() + seconds

    def _on_step(self) -> bool:
        return time.perf_counter() < self.deadline


def measure(model: PPO, scenario: Scenario, episodes: int) -> np.ndarray:
    """Captured fraction of the first `episodes` episodes of the scenario's seed (those of
    `run_episodes(scenario, ..., episodes)`), the deterministic policy acting: one
    sub-environment each, all stepped together."""
    envs = HerdingSB3VecEnv(scenario, episodes, seed=scenario.seed)
    observation = envs.reset()
    captured = np.full(episodes, -1)
    while (captured < 0).any():
        actions, _ = model.predict(observation, deterministic=True)
        observation, _, dones, infos = envs.step(actions)
        for e in np.flatnonzero(dones & (captured < 0)):
            captured[e] = infos[e]["captured"]
    return captured / scenario.sheep.count


def main() -> None:
    """Train, save, measure, print."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario")
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--envs", type=int, default=64)
    parser.add_argument("--episodes", type=int, default=10_000, help="fresh episodes to measure on")
    parser.add_argument("--out", default="ppo-dog.zip")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    envs = HerdingSB3VecEnv(scenario, args.envs, seed=TRAINING_SEED)
    model = PPO("MlpPolicy", envs, n_steps=256, batch_size=1024, gamma=0.995, learning_rate=3e-4, seed=0, verbose=0)
    started = time.perf_counter()
    model.learn(total_timesteps=10**12, callback=_WallClock(60 * args.minutes))
    trained = time.perf_counter() - started
    model.save(args.out)
    fractions = measure(model, scenario, args.episodes)
    print(
        f"PPO on {scenario.name}: {model.num_timesteps:,} steps in {trained / 60:.1f} min; "
        f"captured fraction {fractions.mean():.4f} +- {standard_error(fractions):.4f} over {len(fractions)} "
        f"fresh episodes; saved {args.out}"
    )


if __name__ == "__main__":
    main()
