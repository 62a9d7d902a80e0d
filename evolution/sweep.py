"""`python -m evolution.sweep SCENARIO --seeds 0-7`: one evolution per seed, and how they spread.

    python -m evolution.sweep scenarios/one_dog.yaml --seeds 0-7 --out sweeps/one_dog
    python -m evolution.sweep scenarios/three_dogs.yaml --seeds 0-3 --resume --out sweeps/three_dogs

The command reads its arguments and calls `evolution.studies.sweeps.run_sweep`, which runs
each seed's evolution into `DIR/seed-<s>/` (here, or side by side on a Dask cluster with
`--dask`; each worker runs whole evolutions and must see DIR) and writes `sweep.csv`,
`sweep.json` and `sweep.png`. Killed, `--resume` continues each unfinished run; a failed
seed is reported and the others kept.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from shepherd_pymunk.scenario.loading import load_scenario

from .cli import (
    EXIT_INTERRUPTED,
    UserError,
    add_scenario_argument,
    add_search_arguments,
    checked_count,
    checked_search,
    checked_seed,
    run_command,
    search_overrides,
    study_status,
)
from .runs.runner import RunInterrupted
from .studies.sweeps import run_sweep

#: The most seeds one sweep runs (each is a whole evolution).
MAX_SEEDS = 1000


def parse_seeds(text: str) -> list[int]:
    """`0-7`, `0,2,5` or `3` as a list of at most MAX_SEEDS seeds, each one `--seed` takes;
    UserError otherwise, before the list is made."""
    ranges = []
    for part in text.split(","):
        match = re.fullmatch(r"\s*(\d{1,30})\s*(?:-\s*(\d{1,30})\s*)?", part)
        if not match or (match.group(2) and int(match.group(2)) < int(match.group(1))):
            raise UserError(f"--seeds: expected seeds like 0-7 or 0,2,5 (got {text!r})")
        first = int(match.group(1))
        last = checked_seed(int(match.group(2) or first), "--seeds")
        ranges.append(range(first, last + 1))
    checked_count("--seeds: the number of seeds", sum(map(len, ranges)), 1, MAX_SEEDS)
    seeds = [seed for seeds in ranges for seed in seeds]
    if len(set(seeds)) != len(seeds):
        raise UserError(f"--seeds: a seed is named twice ({text!r})")
    return seeds


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.sweep", description="Evolve once per seed and report how the results spread."
    )
    add_scenario_argument(parser)
    parser.add_argument(
        "--seeds",
        default="0-7",
        help=f"seeds, e.g. 0-7 or 0,2,5 (default 0-7; at most {MAX_SEEDS:,} seeds, each 0 to 2^63 - 1)",
    )
    parser.add_argument("--out", metavar="DIR", help="sweep folder (default: sweeps/<scenario-name>)")
    add_search_arguments(parser, dask="run the seeds side by side on the Dask scheduler at ADDRESS")
    parser.add_argument("--resume", action="store_true", help="continue the sweep in --out")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the sweep; 0 if every seed finished, 1 if any failed."""
    args = build_parser().parse_args(argv)
    seeds = parse_seeds(args.seeds)
    overrides = search_overrides(args)
    scenario = load_scenario(args.scenario)
    scenario = checked_search(scenario.with_overrides(**overrides) if overrides else scenario, args.scenario)
    out = Path(args.out) if args.out else Path("sweeps") / scenario.name
    try:
        outcome = run_sweep(scenario, seeds, out, workers=args.workers, dask=args.dask, resume=args.resume)
    except RunInterrupted:
        print(
            f"interrupted; continue with: python -m evolution.sweep {args.scenario} --seeds {args.seeds} "
            f"--out {out} --resume",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    print(outcome.line)
    return study_status(outcome.failed, f"see {out}/seed-<s>.error.txt; rerun with --resume")


if __name__ == "__main__":
    run_command(main)
