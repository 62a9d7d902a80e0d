"""How far evolved sheep escape a fixed dog, against the cap on their evolved force
(docs/results/coevolution.md, issue 18's study (a)).

    python -m evolution.study sheep-caps --caps 0.005,0.01,0.02,0.05,0.5 --seeds 0 --out docs/results/coevolution/caps

For each cap (`sheep_program.max_force`) and seed, sheep programs evolve against the fixed dog
(`scenarios/coevolution/sheep_vs_shipped_dog.yaml`, `coevolution.mode: sheep`; `--dog strombom`
for Strömbom's heuristic) at a small budget (--population, --generations), and the dog is
measured against the paper's sheep and against the run's best sheep program on the run's
`gp.final_episodes` (--episodes) fresh episodes. Each run's folder is kept under --out; the
table is printed and written to `caps.json`. Run it from the repository's folder (the shipped
dog's path is relative to it). With --check it evolves and writes nothing: it says the rows a
run would write, and RunError if it would drop one of the rows of the `caps.json` in --out.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario

from ..runs.errors import RunError
from ..runs.runner import evolve
from .command import numbers, study_parser

SCENARIO = Path("scenarios/coevolution/sheep_vs_shipped_dog.yaml")


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("sheep-caps", __doc__)
    parser.add_argument("--caps", default="0.005,0.01,0.02,0.05,0.5", help="sheep_program.max_force values")
    parser.add_argument("--seeds", default="0", help="seeds, comma-separated (default 0)")
    parser.add_argument("--dog", default=None, help="the fixed dog (default: the scenario's, the shipped one-dog dog)")
    parser.add_argument("--population", type=int, default=100, help="sheep programs a generation (default 100)")
    parser.add_argument("--generations", type=int, default=15, help="generations of each run (default 15)")
    parser.add_argument("--episodes", type=int, default=2000, help="final episodes of each run (default 2,000)")
    parser.add_argument(
        "--out", type=Path, default=Path("docs/results/coevolution/caps"), help="the runs' folder and caps.json's"
    )
    parser.add_argument("--check", action="store_true", help="evolve and write nothing: say what a run would write")
    return parser


def check(grid: list[tuple[float, int, str]], out: Path) -> None:
    """Print the rows a run would write; RunError if it would drop a row of out/caps.json."""
    path = out / "caps.json"
    try:
        previous = json.loads(path.read_text(encoding="utf-8")) if path.exists() else []
        kept = [(row["cap"], row["seed"], row["dog"]) for row in previous]
    except (ValueError, KeyError, TypeError) as error:
        raise RunError(f"{path}: not a caps.json ({error})") from None
    dropped = [row for row in kept if row not in grid]
    if dropped:
        raise RunError(f"{path}: a run would drop its row(s) {', '.join(f'cap {c:g} seed {s}' for c, s, _ in dropped)}")
    print(f"would evolve and write {len(grid)} rows: " + ", ".join(f"cap {c:g} seed {s}" for c, s, _ in grid))


def main(argv: Sequence[str] | None = None) -> int:
    """Evolve sheep for every cap and seed, measure the dog against them, print and write the table."""
    args = build_parser().parse_args(argv)
    if not SCENARIO.is_file():
        raise RunError(f"{SCENARIO}: not found; run the study from the repository's folder")
    base = load_scenario(SCENARIO)
    dog = args.dog or base.coevolution.dog
    caps, seeds = numbers(args.caps, float, "--caps"), numbers(args.seeds, int, "--seeds")
    grid = [(cap, seed, dog) for cap in caps for seed in seeds]
    if args.check:
        check(grid, args.out)
        return 0
    rows: list[dict[str, Any]] = []
    for cap, seed, _ in grid:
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
    return 0
