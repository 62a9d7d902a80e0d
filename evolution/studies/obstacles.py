"""The obstacles study: the shipped worlds with fences and obstacles (scenarios/obstacles/),
each dog's and baseline's captured fraction there, the data behind docs/results/obstacles.md.

    python -m evolution.study obstacles            # measure, write docs/results/data/obstacles.json
    python -m evolution.study obstacles --check    # measure nothing: verify the committed file covers every world

For each world, one dog and three: Strömbom (following the paths, docs/world.md#strombom)
and simple-dog on EPISODES fresh episodes in the kernel (stream 0 of seed 0, as
`python -m evolution.evaluate` measures them); Strömbom in both engines on PARITY_EPISODES
episodes of seed 1. The table adds, where a sweep of the world is committed under
docs/sweeps/obstacles/ (`python -m evolution.sweep scenarios/obstacles/WORLD.yaml --seeds 0-3`),
its seeds' bests, each measured by its run on 10,000 fresh episodes; and a row for each
variant of the world's search with a sweep committed under docs/sweeps/obstacles/VARIANT/
(scenarios/obstacles/VARIANT/WORLD.yaml, the same world: its baselines are the world's).
A world of TESTS_OF, the drawn layouts no dog was evolved with, has no sweep of its own: its
row measures the bests of the sweep of the world it tests, on EPISODES fresh episodes there.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario

from ..runs.errors import RunError
from .command import study_parser

REPOSITORY = Path(__file__).resolve().parents[2]
WORLDS = REPOSITORY / "scenarios" / "obstacles"
SWEEPS = REPOSITORY / "docs" / "sweeps" / "obstacles"
DATA = REPOSITORY / "docs" / "results" / "data" / "obstacles.json"
EPISODES = 10_000
PARITY_EPISODES = 2_000
#: The baselines measured in every world, in the table's order.
BASELINES = ("strombom", "simple-dog")
#: Variants of a world's search (a subfolder of WORLDS and of SWEEPS) -> what the table calls them.
VARIANTS = {"seeded": "started from Strömbom"}
#: Worlds that test the dogs evolved in another -> that world: the unseen drawn layouts.
TESTS_OF = {"drawn_unseen_one_dog": "drawn_one_dog", "drawn_unseen_three_dogs": "drawn_three_dogs"}


def world_names() -> list[str]:
    """Every shipped obstacle world, by file name without `.yaml`."""
    return sorted(path.stem for path in WORLDS.glob("*.yaml"))


def measure_world(name: str, episodes: int, parity_episodes: int, sweeps: Path = SWEEPS) -> dict[str, Any]:
    """One world's row: each baseline in the kernel, and Strömbom in both engines; for a world
    of TESTS_OF, the bests of the sweep it tests too (`evolved`)."""
    scenario = load_scenario(WORLDS / f"{name}.yaml")
    row: dict[str, Any] = {"world": name, "dogs": scenario.dogs.count, "episodes": episodes}
    for baseline in BASELINES:
        result = run_episodes(scenario, load_controller(baseline, scenario), episodes, seed=0)
        row[baseline] = {"mean": result.mean, "sem": result.sem}
    tested = _sweep_seeds(TESTS_OF[name], sweeps) if name in TESTS_OF else None
    if tested:
        row["evolved_in"], row["evolved"] = TESTS_OF[name], []
        for seed in tested:
            program = program_from_text(seed["best_program"], scenario)
            result = run_episodes(scenario, program, episodes, seed=0)
            row["evolved"].append({"seed": seed["seed"], "mean": result.mean, "sem": result.sem})
    strombom = load_controller("strombom", scenario)
    row["parity"] = {"episodes": parity_episodes}
    for engine in ("kernel", "pymunk"):
        result = run_episodes(scenario, strombom, parity_episodes, seed=1, engine=engine)
        row["parity"][engine] = {"mean": result.mean, "sem": result.sem, "seconds": result.seconds}
    return row


def evolved(name: str, sweeps: Path = SWEEPS) -> list[dict[str, Any]] | None:
    """The seeds' bests of the world's committed sweep (seed, mean, sem, size), or None."""
    seeds = _sweep_seeds(name, sweeps)
    if seeds is None:
        return None
    keys = ("seed", "mean", "sem")
    return [{**{key: seed[key] for key in keys}, "size": seed.get("best_size")} for seed in seeds]


def _sweep_seeds(name: str, sweeps: Path) -> list[dict[str, Any]] | None:
    """The seeds that ran of the world's committed sweep, as sweep.json gives them, or None."""
    path = sweeps / name / "sweep.json"
    if not path.is_file():
        return None
    return [seed for seed in json.loads(path.read_text(encoding="utf-8"))["seeds"] if seed.get("status") == "ok"]


def load(path: Path = DATA) -> list[dict[str, Any]]:
    """The committed rows."""
    return json.loads(path.read_text(encoding="utf-8"))["worlds"]


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("obstacles", __doc__)
    parser.add_argument("--check", action="store_true", help="measure nothing: exit 1 if a world is missing")
    parser.add_argument("--only", help="measure these worlds only (comma-separated names), keeping the others")
    parser.add_argument("--episodes", type=int, default=EPISODES, help=f"episodes per baseline (default {EPISODES})")
    parser.add_argument(
        "--parity-episodes",
        type=int,
        default=PARITY_EPISODES,
        help=f"episodes per engine for Strömbom's parity (default {PARITY_EPISODES})",
    )
    parser.add_argument("--out", type=Path, default=DATA, help=f"the json to write (default {DATA.name})")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Measure every world (or check the committed file) and write the json atomically."""
    args = build_parser().parse_args(argv)
    names = world_names()
    kept = {row["world"]: row for row in load(args.out)} if args.out.is_file() else {}
    if args.check:
        absent = [name for name in names if name not in kept]
        for name in absent:
            print(f"{args.out}: no row for {name}")
        if not absent:
            print(f"{args.out}: every one of the {len(names)} worlds is measured")
        return 1 if absent else 0
    only = set(args.only.split(",")) if args.only else set(names)
    unknown = only - set(names)
    if unknown:
        raise RunError(f"--only: no such world: {', '.join(sorted(unknown))}; the worlds are {', '.join(names)}")
    rows = []
    for name in names:
        if name not in only and name in kept:
            rows.append(kept[name])
            continue
        row = measure_world(name, args.episodes, args.parity_episodes)
        parity = row["parity"]
        print(
            f"{name}: strombom {row['strombom']['mean']:.4f}, simple-dog {row['simple-dog']['mean']:.4f}; "
            f"parity kernel {parity['kernel']['mean']:.4f} pymunk {parity['pymunk']['mean']:.4f}"
        )
        rows.append(row)
    write_text_atomic(args.out, json.dumps({"worlds": rows}, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


def _estimate(measured: dict[str, float]) -> str:
    return f"{measured['mean']:.3f} +- {measured['sem']:.3f}"


def results_table(rows: list[dict[str, Any]], sweeps: Path = SWEEPS) -> str:
    """Each world's evolved dogs (median and range of the seeds' bests, how many are more than
    two standard errors above Strömbom), Strömbom's and simple-dog's captured fractions; then
    a row for each variant of its search that has a sweep (VARIANTS)."""
    lines = [
        "| world | dogs | evolved: median (range), seeds | above Strömbom | Strömbom (path) | simple-dog |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for row in rows:
        if "evolved_in" in row:
            lines.append(_result_line(f"{row['world']}: the dogs of {row['evolved_in']}", row, row["evolved"]))
            continue
        lines.append(_result_line(row["world"], row, evolved(row["world"], sweeps)))
        for folder, label in VARIANTS.items():
            seeds = evolved(row["world"], sweeps / folder)
            if seeds:
                lines.append(_result_line(f"{row['world']}, {label}", row, seeds))
    return "\n".join(lines) + "\n"


def _result_line(world: str, row: dict[str, Any], seeds: list[dict[str, Any]] | None) -> str:
    """One line of results_table: `seeds` evolved in `row`'s world, beside its baselines."""
    strombom = row["strombom"]
    evolved_text, above_text = "not evolved yet", ""
    if seeds:
        means = sorted(seed["mean"] for seed in seeds)
        above = sum(seed["mean"] - strombom["mean"] > 2.0 * math.hypot(seed["sem"], strombom["sem"]) for seed in seeds)
        evolved_text = f"{statistics.median(means):.3f} ({means[0]:.3f}-{means[-1]:.3f}), {len(seeds)}"
        above_text = f"{above} of {len(seeds)}"
    return (
        f"| {world} | {row['dogs']} | {evolved_text} | {above_text} | {_estimate(strombom)} | "
        f"{_estimate(row['simple-dog'])} |"
    )


def parity_table(rows: list[dict[str, Any]]) -> str:
    """Strömbom's captured fraction in each engine, and how far apart in standard errors."""
    lines = [
        "| world | kernel | pymunk | pymunk - kernel (SE) | episodes |",
        "| --- | --- | --- | --- | --- |",
    ]
    for row in rows:
        kernel, pymunk = row["parity"]["kernel"], row["parity"]["pymunk"]
        apart = (pymunk["mean"] - kernel["mean"]) / math.hypot(kernel["sem"], pymunk["sem"])
        lines.append(
            f"| {row['world']} | {_estimate(kernel)} | {_estimate(pymunk)} | {apart:+.1f} | "
            f"{row['parity']['episodes']} |"
        )
    return "\n".join(lines) + "\n"
