"""Train a stable-baselines3 PPO dog with the recipe of recipe.py, save it, and measure it on
the episodes `evolution.evaluate` uses, through the same route as `--controller policy.zip`:
`python -m evolution.train_ppo` (the `rl-train` extra; docs/environments.md#a-learned-dog-ppo).
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList

from ..controllers.kinds import Controller
from ..controllers.loading import load_controller
from ..controllers.program import ProgramError
from ..engines.simulate import run_episodes
from ..outputs.atomic import OutputError, check_writable, write_text_atomic
from ..scenario.loading import load_scenario
from ..scenario.schema import Scenario, ScenarioError
from .cloning import Cloned, clone
from .demonstrations import demonstrate
from .env import HerdingEnv, HerdingEnvError
from .policy import Policy, load_policy, save_policy
from .recipe import CHECKPOINTS, HYPERPARAMETERS, OBSERVATION, TRAINING_SEED, build_parser
from .sb3 import HerdingSB3VecEnv


class _Budget(BaseCallback):
    """Stops training once `seconds` of wall time have passed."""

    def __init__(self, seconds: float) -> None:
        super().__init__()
        self.deadline = time.perf_counter() + seconds

    def _on_step(self) -> bool:
        return time.perf_counter() < self.deadline


class Checkpoints:
    """Saves the policy as `folder`/steps-<n>.zip when asked, and lists in
    `folder`/checkpoints.json each file's steps and the wall and CPU seconds since `started`
    (the training's clocks, the warm start's included; the saving's own time is left out)."""

    def __init__(self, folder: Path, scenario: Scenario, every: int) -> None:
        self.folder, self.scenario, self.every = folder, scenario, every
        self.started, self.cpu_started = time.perf_counter(), time.process_time()
        self.paused, self.cpu_paused = 0.0, 0.0
        self.points: list[dict[str, Any]] = []
        folder.mkdir(parents=True, exist_ok=True)

    def save(self, model: PPO, steps: int) -> None:
        """Save `model` as trained for `steps` PPO steps."""
        wall, cpu = time.perf_counter(), time.process_time()
        name = f"steps-{steps}.zip"
        save_policy(model, self.folder / name, self.scenario, OBSERVATION)
        self.points.append(
            {
                "file": name,
                "steps": steps,
                "wall_seconds": round(wall - self.started - self.paused, 3),
                "cpu_seconds": round(cpu - self.cpu_started - self.cpu_paused, 3),
            }
        )
        write_text_atomic(self.folder / CHECKPOINTS, json.dumps(self.points, indent=1) + "\n")
        self.paused += time.perf_counter() - wall
        self.cpu_paused += time.process_time() - cpu


class _Saving(BaseCallback):
    """Asks `checkpoints` to save the policy whenever a rollout ends past the next multiple of
    its `every` steps."""

    def __init__(self, checkpoints: Checkpoints) -> None:
        super().__init__()
        self.checkpoints, self.next = checkpoints, checkpoints.every

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        if self.num_timesteps >= self.next:
            self.checkpoints.save(self.model, self.num_timesteps)
            self.next = (self.num_timesteps // self.checkpoints.every + 1) * self.checkpoints.every


def train(
    scenario: Scenario,
    reward: str,
    envs: int,
    steps: int,
    minutes: float,
    seed: int,
    settings: dict[str, Any],
    warm_start: tuple[Controller, int, int] | None = None,
    checkpoints: Checkpoints | None = None,
) -> tuple[PPO, Cloned | None]:
    """PPO trained on `envs` episodes at a time for `steps` steps or `minutes`, whichever
    first, with HYPERPARAMETERS and `settings` (gamma, the shaping's too, and dog_weight);
    with `warm_start` (expert, episodes, epochs) its policy is first cloned from that many of
    the expert's training episodes, within the same minutes; with `checkpoints` the clone and
    the policy every `checkpoints.every` steps are saved. The model and what cloning did."""
    started = time.perf_counter()
    options = {**HYPERPARAMETERS, **settings}
    gamma, dog_weight = options["gamma"], options.pop("dog_weight")
    vector = HerdingSB3VecEnv(scenario, envs, TRAINING_SEED + seed, OBSERVATION, reward, gamma, dog_weight)
    model = PPO("MlpPolicy", vector, seed=seed, verbose=0, device="cpu", **options)
    cloned = None
    if warm_start is not None:
        expert, episodes, epochs = warm_start
        demonstrations = demonstrate(
            scenario, expert, episodes, TRAINING_SEED + seed, OBSERVATION, reward, gamma, dog_weight
        )
        cloned = clone(model, demonstrations, gamma, epochs, seed=seed)
        if checkpoints is not None:
            checkpoints.save(model, 0)
    if steps:
        callbacks: list[BaseCallback] = [_Budget(60 * minutes - (time.perf_counter() - started))]
        if checkpoints is not None:
            callbacks.append(_Saving(checkpoints))
        model.learn(total_timesteps=steps, callback=CallbackList(callbacks))
        if checkpoints is not None and (
            not checkpoints.points or checkpoints.points[-1]["steps"] != model.num_timesteps
        ):
            checkpoints.save(model, int(model.num_timesteps))
    return model, cloned


def record(scenario: Scenario, policy: Policy, path: Path, episodes: int) -> None:
    """Write `episodes` episodes of the policy to the Rerun file `path` through the
    environment's `rerun` render mode (the evaluation's first episodes)."""
    env = HerdingEnv(scenario, policy.observation, render_mode="rerun", recording=path)
    for episode in range(episodes):
        observation, _ = env.reset(seed=scenario.seed if episode == 0 else None)
        done = False
        while not done:
            observation, _, terminated, truncated, _ = env.step(policy.forces(observation[None])[0])
            done = terminated or truncated
    env.close()


def main(argv: Sequence[str] | None = None) -> int:
    """Train, save, measure, print; one line and status 2 for bad arguments."""
    args = build_parser().parse_args(argv)
    try:
        if args.minutes <= 0 or args.steps < 0 or args.envs < 1 or args.episodes < 1 or args.seed < 0:
            raise HerdingEnvError("--minutes, --steps, --envs and --episodes must be positive, --seed >= 0")
        if args.steps == 0 and not args.warm_start:
            raise HerdingEnvError("--steps 0 trains nothing without --warm-start")
        if args.checkpoint_steps < 1:
            raise HerdingEnvError("--checkpoint-steps must be positive")
        if args.imitation_episodes < 1 or args.imitation_epochs < 1:
            raise HerdingEnvError("--imitation-episodes and --imitation-epochs must be positive")
        if not (0.0 < args.gamma <= 1.0 and args.dog_weight >= 0.0):
            raise HerdingEnvError("--gamma must be in (0, 1] and --dog-weight >= 0")
        if not args.out.endswith(".zip") or (args.record and not args.record.endswith(".rrd")):
            raise HerdingEnvError("--out must end in .zip and --record in .rrd")
        for path in filter(None, (args.out, args.record)):
            check_writable(path)
        if args.checkpoints:
            check_writable(args.checkpoints, folder=True)
        scenario = load_scenario(args.scenario)
        expert = load_controller(args.warm_start, scenario) if args.warm_start else None
    except (HerdingEnvError, ScenarioError, OutputError, ProgramError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    started, cpu = time.perf_counter(), time.process_time()
    settings = {"gamma": args.gamma, "dog_weight": args.dog_weight}
    warm_start = None if expert is None else (expert, args.imitation_episodes, args.imitation_epochs)
    checkpoints = (
        None if args.checkpoints is None else Checkpoints(Path(args.checkpoints), scenario, args.checkpoint_steps)
    )
    model, cloned = train(
        scenario, args.reward, args.envs, args.steps, args.minutes, args.seed, settings, warm_start, checkpoints
    )
    trained, cpu_seconds = time.perf_counter() - started, time.process_time() - cpu
    save_policy(model, args.out, scenario, OBSERVATION)
    policy = load_policy(args.out, scenario)
    results = run_episodes(scenario, policy, args.episodes)
    if args.record:
        record(scenario, policy, Path(args.record), 3)
    summary = {
        "scenario": scenario.name,
        "reward": args.reward,
        "seed": args.seed,
        "envs": args.envs,
        "steps": int(model.num_timesteps),
        "minutes": round(trained / 60, 2),
        "cpu_seconds": round(cpu_seconds, 1),
        "episodes": args.episodes,
        "captured_fraction": round(results.mean, 4),
        "sem": round(results.sem, 4),
        "none_captured": round(results.none_captured, 4),
        "policy": args.out,
        "hyperparameters": {**HYPERPARAMETERS, **settings},
        "warm_start": None if cloned is None else {"expert": args.warm_start, **asdict(cloned)},
    }
    warm = f", cloned from {args.warm_start}" if args.warm_start else ""
    print(
        f"PPO ({args.reward}{warm}) on {scenario.name}: {summary['steps']:,} steps in {summary['minutes']} min "
        f"({summary['cpu_seconds']} CPU s); captured fraction {results.mean:.4f} +- {results.sem:.4f} over "
        f"{args.episodes} fresh episodes; saved {args.out}"
    )
    print(json.dumps(summary))
    return 0
