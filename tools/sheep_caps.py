"""How far evolved sheep escape a fixed dog, against the cap on their evolved force
(docs/results/coevolution.md, issue 18's study (a)).

    python tools/sheep_caps.py --caps 0.005,0.01,0.02,0.05,0.5 --seeds 0 --out docs/results/coevolution/caps

For each cap (`sheep_program.max_force`) and seed, sheep programs evolve against the fixed dog
(`scenarios/coevolution/sheep_vs_shipped_dog.yaml`, `coevolution.mode: sheep`; `--dog strombom`
for Strömbom's heuristic) at a small budget (--population, --generations), and the dog is
measured against the paper's sheep and against the run's best sheep program on the run's
`gp.final_episodes` (--episodes) fresh episodes. Each run's folder is kept under --out; the
table is printed and written to `caps.json`. Run it from the repository's folder (the shipped
dog's path is relative to it).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from evolution.runs.runner import evolve
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario

SCENARIO = Path("scenarios/coevolution/sheep_vs_shipped_dog.yaml")


def numbers(text: str, kind: type) -> list:
    """A comma-separated list of `kind`."""
    return [kind(item) for item in text.split(",") if item]


def main() -> None:
    """Evolve sheep for every cap and seed, measure the dog against them, print and write the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--caps", default="0.005,0.01,0.02,0.05,0.5", help="sheep_program.max_force values")
    parser.add_argument("--seeds", default="0", help="seeds, comma-separated (default 0)")
    parser.add_argument("--dog", default=None, help="the fixed dog (default: the scenario's, the shipped one-dog dog)")
    parser.add_argument("--population", type=int, default=100)
    parser.add_argument("--generations", type=int, default=15)
    parser.add_argument("--episodes", type=int, default=2000, help="final episodes of each run (default 2,000)")
    parser.add_argument("--out", type=Path, default=Path("docs/results/coevolution/caps"))
    args = parser.parse_args()
    base = load_scenario(SCENARIO)
    dog = args.dog or base.coevolution.dog
    rows = []
    for cap in numbers(args.caps, float):
        for seed in numbers(args.seeds, int):
            scenario = base.with_overrides(
                seed=seed,
                **{
                    "sheep_program.max_force": cap,
                    "coevolution.dog": dog,
                    "gp.population": args.population,
                    "gp.generations": args.generations,
                    "gp.final_episodes": args.episodes,
                    "gp.validation_episodes": 200,
                    "coevolution.ciao_every": 5,
                    "coevolution.ciao_episodes": 200,
                },
            )
            result = evolve(scenario, args.out / f"{Path(dog).stem}-cap-{cap:g}-seed-{seed}")
            summary = result.summary
            rows.append(
                {
                    "cap": cap,
                    "seed": seed,
                    "dog": dog,
                    "dog_vs_paper_sheep": summary.dog_vs_paper_sheep,
                    "dog_vs_best_sheep": summary.dog_vs_best_sheep,
                }
            )
            paper, evolved = summary.dog_vs_paper_sheep[0], summary.dog_vs_best_sheep[0]
            print(f"cap {cap:g} seed {seed}: the dog captures {paper:.4f} of paper sheep, {evolved:.4f} of evolved")
    write_text_atomic(args.out / "caps.json", json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
