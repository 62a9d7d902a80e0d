"""Prune every seed's best program of a committed sweep, and measure each pruned program.

    python -m evolution.study prune docs/sweeps/one_dog_race_restarts \
        --scenario scenarios/search/one_dog_race_restarts.yaml --shares 0.01 0.05

For each seed of `SWEEP/sweep.json` (its scenario read from the seed's run folder when there,
else given with --scenario), the best program is simplified exactly, pruned at each share on
200 episodes it plays (`shepherd_pymunk.analysis.pruning`), and the original and every pruned
program are measured on 10,000 fresh episodes of the pruning stream. Prints a Markdown table:
sizes, captured fractions and the share of watched steps on which the force differs. With
--check it measures nothing and says which seeds' programs it would prune.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from shepherd_pymunk.analysis.pruning import prune
from shepherd_pymunk.analysis.simplify import simplify
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario

from ..gp.streams import PRUNING_STREAM
from ..runs.errors import RunError
from .command import study_parser

WATCHED, MEASURED = 200, 10_000


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("prune", __doc__)
    parser.add_argument("sweep", type=Path, help="a sweep folder holding sweep.json")
    parser.add_argument("--scenario", help="the sweep's scenario file (default: scenarios/<its name>.yaml)")
    parser.add_argument("--shares", type=float, nargs="+", default=[0.01, 0.05], help="the shares to prune at")
    parser.add_argument("--check", action="store_true", help="measure nothing: say which seeds it would prune")
    return parser


def read_sweep(folder: Path) -> dict[str, Any]:
    """The sweep.json of `folder`; RunError if there is none or it is not one."""
    path = folder / "sweep.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(data["summary"]["scenario"], str) or not isinstance(data["seeds"], list):
            raise TypeError("its scenario and seeds are not a name and a list")
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise RunError(f"{path}: not a sweep.json ({error})") from None
    return data


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table for the sweep and shares given."""
    args = build_parser().parse_args(argv)
    data = read_sweep(args.sweep)
    scenario = load_scenario(args.scenario or Path("scenarios") / f"{data['summary']['scenario']}.yaml")
    if args.check:
        seeds = [str(entry["seed"]) for entry in data["seeds"] if entry["status"] == "ok"]
        print(f"{args.sweep}: would prune the best of seeds {', '.join(seeds)} at shares {args.shares}")
        return 0
    header = " | ".join(f"pruned {share:g}: nodes, captured, force differs" for share in args.shares)
    print(f"| seed | simplified: nodes, captured | {header} |")
    print("|" + " --- |" * (2 + len(args.shares)))
    for entry in data["seeds"]:
        if entry["status"] != "ok":
            continue
        seed, simplified = entry["seed"], simplify(entry["best_program"], scenario)
        watched = run_episodes(
            scenario, program_from_text(simplified.text, scenario), WATCHED, seed=seed, trajectories=True
        ).trajectories

        def measured(text: str, seed: int = seed) -> str:
            result = run_episodes(
                scenario, program_from_text(text, scenario), MEASURED, seed=seed, stream=PRUNING_STREAM
            )
            return f"{result.mean:.3f}"

        cells = [f"{simplified.size_after}, {measured(simplified.text)}"]
        for share in args.shares:
            pruned = prune(simplified.text, scenario, watched, share)
            cells.append(f"{pruned.size}, {measured(pruned.text)}, {pruned.differs:.1%}")
        print(f"| {seed} | " + " | ".join(cells) + " |", flush=True)
    return 0
