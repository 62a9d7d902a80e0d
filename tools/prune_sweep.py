"""Prune every seed's best program of a committed sweep, and measure each pruned program.

    python tools/prune_sweep.py docs/sweeps/one_dog_race_restarts \
        --scenario scenarios/search/one_dog_race_restarts.yaml --shares 0.01 0.05

For each seed of `SWEEP/sweep.json` (its scenario read from the seed's run folder when there,
else given with --scenario), the best program is simplified exactly, pruned at each share on
200 episodes it plays (`shepherd_pymunk.analysis.pruning`), and the original and every pruned
program are measured on 10,000 fresh episodes of the pruning stream. Prints a Markdown table:
sizes, captured fractions and the share of watched steps on which the force differs.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from evolution.gp.streams import PRUNING_STREAM
from shepherd_pymunk.analysis.pruning import prune
from shepherd_pymunk.analysis.simplify import simplify
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario

WATCHED, MEASURED = 200, 10_000


def main() -> None:
    """Print the table for the sweep and shares given."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", type=Path, help="a sweep folder holding sweep.json")
    parser.add_argument("--scenario", help="the sweep's scenario file (default: scenarios/<its name>.yaml)")
    parser.add_argument("--shares", type=float, nargs="+", default=[0.01, 0.05])
    args = parser.parse_args()
    data = json.loads((args.sweep / "sweep.json").read_text(encoding="utf-8"))
    scenario = load_scenario(args.scenario or Path("scenarios") / f"{data['summary']['scenario']}.yaml")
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


if __name__ == "__main__":
    main()
