"""`python -m evolution.evaluate`: measure a controller's captured fraction over many episodes.

    python -m evolution.evaluate scenarios/one_dog.yaml --controller simple-dog --episodes 10000
"""

from __future__ import annotations

import argparse
import json
from typing import Sequence

from shepherd_pymunk.controllers import BASELINES, load_controller
from shepherd_pymunk.scenario import load_scenario
from shepherd_pymunk.simulate import run_episodes

from .cli import UserError, run_command

DEFAULT_EPISODES = 10_000


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.evaluate",
        description="Run a controller for many episodes and report its mean captured fraction.")
    parser.add_argument("scenario", help="scenario YAML file")
    parser.add_argument("--controller", required=True,
                        help=f"{' or '.join(BASELINES)}, or a program file (e.g. runs/.../best.txt)")
    parser.add_argument("--episodes", type=int, default=DEFAULT_EPISODES,
                        help=f"episodes to run (default {DEFAULT_EPISODES})")
    parser.add_argument("--seed", type=int, help="seed of the episodes' starts (default: the scenario's)")
    parser.add_argument("--engine", choices=("kernel", "pymunk"), help="engine (default: the scenario's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Evaluate the controller and print the mean, its standard error and the wall time."""
    args = build_parser().parse_args(argv)
    if args.episodes < 1:
        raise UserError(f"--episodes: must be >= 1 (got {args.episodes})")
    if args.seed is not None and args.seed < 0:
        raise UserError(f"--seed: must be >= 0 (got {args.seed})")
    scenario = load_scenario(args.scenario)
    program = load_controller(args.controller, scenario)
    engine = args.engine or scenario.engine
    seed = scenario.seed if args.seed is None else args.seed
    result = run_episodes(scenario, program, args.episodes, seed=seed, engine=engine)
    report = {
        "scenario": scenario.name, "controller": args.controller, "engine": engine,
        "episodes": args.episodes, "seed": seed, "mean": result.mean, "sem": result.sem,
        "none_captured": result.none_captured, "seconds": result.seconds,
    }
    if args.json:
        print(json.dumps(report))
    else:
        print(f"{args.controller} on {scenario.name} ({engine} engine, {args.episodes} episodes, seed {seed})")
        print(f"  captured fraction  {result.mean:.4f} +- {result.sem:.4f} (standard error)")
        print(f"  nothing captured   {result.none_captured:.1%} of episodes")
        print(f"  wall time          {result.seconds:.2f} s ({1000 * result.seconds / args.episodes:.3f} ms/episode)")
    return 0


if __name__ == "__main__":
    run_command(main)
