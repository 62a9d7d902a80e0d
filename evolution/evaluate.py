"""`python -m evolution.evaluate`: measure a controller's captured fraction over many episodes.

python -m evolution.evaluate scenarios/one_dog.yaml --controller simple-dog --episodes 10000
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence

from .cli import ControllerRequest, add_controller_arguments, add_episodes_argument, checked_episodes, run_command

DEFAULT_EPISODES = 10_000


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.evaluate",
        description="Run a controller for many episodes and report its mean captured fraction.",
    )
    add_controller_arguments(parser)
    add_episodes_argument(parser, DEFAULT_EPISODES, f"episodes to run (default {DEFAULT_EPISODES})")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Evaluate the controller and print the mean, its standard error and the wall time."""
    args = build_parser().parse_args(argv)
    episodes = checked_episodes(args.episodes)
    request = ControllerRequest.from_arguments(args)
    scenario, engine, seed = request.scenario, request.engine, request.seed
    result = request.run(episodes)
    report = {
        "scenario": scenario.name,
        "controller": args.controller,
        "sheep": args.sheep,
        "engine": engine,
        "episodes": args.episodes,
        "seed": seed,
        "mean": result.mean,
        "sem": result.sem,
        "none_captured": result.none_captured,
        "seconds": result.seconds,
    }
    if args.json:
        print(json.dumps(report))
    else:
        print(f"{request.title(args.episodes)}")
        print(f"  captured fraction  {result.mean:.4f} +- {result.sem:.4f} (standard error)")
        print(f"  nothing captured   {result.none_captured:.1%} of episodes")
        print(f"  wall time          {result.seconds:.2f} s ({1000 * result.seconds / args.episodes:.3f} ms/episode)")
    return 0


if __name__ == "__main__":
    run_command(main)
