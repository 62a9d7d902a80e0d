"""Tune the `strombom` controller's parameters by coordinate search on tuning episodes.

    python -m evolution.study tune-strombom scenarios/one_dog.yaml --episodes 500 --rounds 3
    python -m evolution.study tune-strombom --suite scenarios/suite/one_dog --out tuned.json

Every candidate is measured on the same episodes of TUNING_STREAM (never the episodes a
report measures on); each round tries, parameter by parameter, every value of its grid
with the others at their best so far, and keeps a value only if it raises the mean.
Prints each improvement and, at the end, the `strombom:` section to paste into a scenario.
With --suite, tunes every world of a suite (Strömbom tuned per world, beside the one rule of
the suite's files: `python -m evolution.evaluate --suite DIR --tuned tuned.json`) and writes
each world's parameters to --out as it finishes it; a rerun keeps the worlds --out holds for
the same --episodes and --rounds and tunes the rest. With --check it measures and writes
nothing: it says what a run would tune.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.scenario.strombom import tuned_parameters, with_parameters

from ..gp.streams import TUNING_STREAM
from ..runs.errors import RunError
from .command import study_parser
from .suite import suite_worlds

GRID: dict[str, list[float]] = {
    "cohesion": [0.6, 0.8, 1.0, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5],
    "drive_distance": [0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0, 1.1, 1.2, 1.4],
    "collect_distance": [0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
    "slow_radius": [0.0, 1.0, 2.0, 3.0],
    "slow_speed": [0.3, 0.6, 0.8],
    "gain": [0.02, 0.03, 0.05, 0.075, 0.1, 0.2, 0.5],
    "damping": [0.0, 0.05, 0.1, 0.25, 0.5],
    "entrance_depth": [0.0, 2.5, 5.0, 7.5, 10.0, 15.0],
    "funnel": [0.1, 0.2, 0.3, 0.4, 0.6, 0.8],
}


def score(scenario: Scenario, settings: dict[str, Any], episodes: int) -> float:
    """Mean captured fraction of strombom with `settings` over the tuning episodes."""
    tuned = with_parameters(scenario, settings)
    return run_episodes(tuned, load_controller("strombom", tuned), episodes, stream=TUNING_STREAM).mean


def coordinate_search(scenario: Scenario, episodes: int, rounds: int) -> tuple[dict[str, Any], float, float]:
    """The best settings found, their tuning mean, and the tuning mean of the scenario's own
    settings, where the search starts."""
    best = tuned_parameters(scenario)
    best_score = start = score(scenario, best, episodes)
    print(f"start {best_score:.4f} {best}")
    for round_ in range(rounds):
        improved = False
        for key, values in GRID.items():
            for value in values:
                if value == best[key]:
                    continue
                candidate = best | {key: value}
                mean = score(scenario, candidate, episodes)
                if mean > best_score:
                    best, best_score, improved = candidate, mean, True
                    print(f"round {round_}: {key} = {value} -> {mean:.4f}", flush=True)
        if not improved:
            break
    return best, best_score, start


def kept_worlds(folder: Path, out: Path, episodes: int, rounds: int) -> dict[str, Any]:
    """The tuned file's contents so far: its worlds when `out` was tuned on the same suite with
    the same episodes and rounds (a rerun keeps them), none otherwise."""
    settings = {"suite": folder.as_posix(), "episodes": episodes, "rounds": rounds}
    tuned: dict[str, Any] = {**settings, "worlds": {}}
    if out.is_file():
        previous = json.loads(out.read_text(encoding="utf-8"))
        if all(previous.get(key) == value for key, value in settings.items()):
            tuned["worlds"] = previous["worlds"]
    return tuned


def tune_suite(folder: Path, out: Path, episodes: int, rounds: int) -> dict[str, Any]:
    """Tune every world of the suite in `folder` that `out` does not hold yet, writing `out`
    after each; the tuned file's contents (`worlds`: each world's `parameters`, `tuning_mean`
    and the one rule's `one_rule_mean`)."""
    tuned = kept_worlds(folder, out, episodes, rounds)
    for name, path in suite_worlds(folder).items():
        if name in tuned["worlds"]:
            continue
        print(f"{name}:", flush=True)
        best, best_score, one_rule = coordinate_search(load_scenario(path), episodes, rounds)
        tuned["worlds"][name] = {"parameters": best, "tuning_mean": best_score, "one_rule_mean": one_rule}
        write_text_atomic(out, json.dumps(tuned, indent=1) + "\n")
    return tuned


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("tune-strombom", __doc__)
    parser.add_argument("scenario", nargs="?", help="the scenario whose strombom: section is tuned")
    parser.add_argument("--suite", type=Path, metavar="DIR", help="tune every world of the suite in DIR instead")
    parser.add_argument("--out", type=Path, metavar="FILE.json", help="with --suite: where each world's parameters go")
    parser.add_argument("--episodes", type=int, default=500, help="tuning episodes per candidate (default 500)")
    parser.add_argument("--rounds", type=int, default=3, help="rounds over every parameter at most (default 3)")
    parser.add_argument("--check", action="store_true", help="measure and write nothing: say what a run would tune")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Tune and print the result (with --check: say what it would tune)."""
    args = build_parser().parse_args(argv)
    if args.episodes < 1 or args.rounds < 1:
        raise RunError(f"--episodes and --rounds must be >= 1 (got {args.episodes}, {args.rounds})")
    if (args.scenario is None) == (args.suite is None):
        raise RunError("give either a scenario or --suite DIR")
    if args.suite is not None:
        if args.out is None:
            raise RunError("--suite: name the file for the tuned parameters with --out FILE.json")
        if args.check:
            worlds = suite_worlds(args.suite)
            kept = kept_worlds(args.suite, args.out, args.episodes, args.rounds)["worlds"]
            print(
                f"{args.out}: {sum(name in kept for name in worlds)} of {len(worlds)} worlds tuned; would tune "
                f"{', '.join(name for name in worlds if name not in kept) or 'none'}"
            )
            return 0
        tuned = tune_suite(args.suite, args.out, args.episodes, args.rounds)
        print(f"wrote {args.out}: {len(tuned['worlds'])} worlds")
        return 0
    if args.out is not None:
        raise RunError("--out: only with --suite")
    scenario = load_scenario(args.scenario)
    if args.check:
        candidates = sum(len(values) - 1 for values in GRID.values())
        print(
            f"would tune {scenario.name}: up to {args.rounds} rounds of {candidates} candidates, "
            f"{args.episodes} episodes each"
        )
        return 0
    best, best_score, _ = coordinate_search(scenario, args.episodes, args.rounds)
    print(f"best {best_score:.4f} on {args.episodes} tuning episodes")
    print("strombom:\n" + "".join(f"  {key}: {value}\n" for key, value in best.items()))
    return 0
