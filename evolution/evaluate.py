"""`python -m evolution.evaluate`: measure a controller's captured fraction over many episodes,
in one scenario or on every world of a suite.

python -m evolution.evaluate scenarios/one_dog.yaml --controller simple-dog --episodes 10000
python -m evolution.evaluate --suite scenarios/suite/one_dog --controller strombom --episodes 2000
python -m evolution.evaluate --suite scenarios/suite/one_dog --controller simple-dog \
    --tuned docs/results/generalisation/strombom_tuned/one_dog.json
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

from .cli import (
    ControllerRequest,
    UserError,
    add_controller_arguments,
    add_episodes_argument,
    checked_episodes,
    checked_seed,
    run_command,
)
from .studies import suite, suite_cache

DEFAULT_EPISODES = 10_000


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.evaluate",
        description="Run a controller for many episodes and report its mean captured fraction, in one "
        "scenario or, with --suite, in every world of a suite beside Strömbom.",
    )
    add_controller_arguments(parser, scenario_optional=True)
    add_episodes_argument(
        parser, DEFAULT_EPISODES, f"episodes to run (a world, with --suite; default {DEFAULT_EPISODES})"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    parser.add_argument(
        "--suite", type=Path, metavar="DIR", help="score every world file under DIR instead of one SCENARIO"
    )
    parser.add_argument(
        "--view",
        type=Path,
        metavar="SCENARIO",
        help="with --suite: the controller sees each world as SCENARIO's dogs do (its features, feature frame "
        "and steering settings, and the strombom: values that place the strombom group's target; default: "
        "each world's own)",
    )
    parser.add_argument(
        "--tuned",
        type=Path,
        metavar="FILE.json",
        help="with --suite: Strömbom tuned for each world too, with the parameters of FILE.json "
        "(python -m evolution.study tune-strombom --suite)",
    )
    parser.add_argument(
        "--no-cache",
        action="store_true",
        help="with --suite: measure the built-in controllers (Strömbom) again instead of reading the scores "
        "kept from an earlier run, and keep none",
    )
    parser.add_argument(
        "--out",
        type=Path,
        metavar="FILE.json",
        help="with --suite: where to write the json (and the csv beside it; default: <suite>-<controller>.json)",
    )
    return parser


def evaluate_scenario(args: argparse.Namespace, episodes: int) -> int:
    """One scenario: the mean, its standard error and the wall time."""
    request = ControllerRequest.from_arguments(args)
    result = request.run(episodes)
    report = {
        "scenario": request.scenario.name,
        "controller": args.controller,
        "sheep": args.sheep,
        "engine": request.engine,
        "episodes": episodes,
        "seed": request.seed,
        "mean": result.mean,
        "sem": result.sem,
        "none_captured": result.none_captured,
        "seconds": result.seconds,
    }
    if args.json:
        print(json.dumps(report))
    else:
        print(f"{request.title(episodes)}")
        print(f"  captured fraction  {result.mean:.4f} +- {result.sem:.4f} (standard error)")
        print(f"  nothing captured   {result.none_captured:.1%} of episodes")
        print(f"  wall time          {result.seconds:.2f} s ({1000 * result.seconds / episodes:.3f} ms/episode)")
    return 0


def evaluate_suite(args: argparse.Namespace, episodes: int) -> int:
    """Every world of the suite: print the table, write the json and csv."""
    if args.scenario is not None:
        raise UserError(f"{args.scenario}: give either SCENARIO or --suite, not both")
    seed = checked_seed(args.seed)
    scores = suite.score_suite(
        args.suite,
        args.controller,
        args.view,
        sheep=args.sheep,
        episodes=episodes,
        seed=seed,
        engine=args.engine,
        tuned_path=args.tuned,
        use_cache=not args.no_cache,
    )
    request = {
        "suite": str(args.suite),
        "controller": args.controller,
        "view": None if args.view is None else str(args.view),
        "tuned": None if args.tuned is None else str(args.tuned),
        "sheep": args.sheep,
        "episodes": episodes,
        "seed": seed,
        "engine": args.engine,
    }
    out = args.out or Path(f"{args.suite.resolve().name}-{Path(args.controller).stem}.json")
    written = suite.write_outputs(out, scores, request)
    if args.json:
        print(json.dumps(suite.report(scores, request)))
    else:
        print(f"{args.controller} on the suite {args.suite}: {episodes} episode(s) a world")
        print(suite.table(scores))
        kept = sum(len(score.cached) for score in scores)
        if kept:
            print(f"{kept} score(s) of built-in controllers read from {suite_cache.FOLDER} (--no-cache: measure again)")
        print(f"wrote {written[0]} and {written[1]}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Evaluate the controller in the scenario, or on the suite."""
    args = build_parser().parse_args(argv)
    episodes = checked_episodes(args.episodes)
    if args.suite is not None:
        return evaluate_suite(args, episodes)
    for option in ("view", "tuned", "out"):
        if getattr(args, option) is not None:
            raise UserError(f"--{option}: only with --suite")
    if args.no_cache:
        raise UserError("--no-cache: only with --suite")
    if args.scenario is None:
        raise UserError("SCENARIO: give a scenario file, or --suite DIR")
    return evaluate_scenario(args, episodes)


if __name__ == "__main__":
    run_command(main)
