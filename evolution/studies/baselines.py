"""The baselines study: the hand-written controllers measured in the paper's worlds, the data
behind docs/results/baselines.md and the README's baseline rows.

    python -m evolution.study baselines            # measure, write docs/results/data/baselines.json
    python -m evolution.study baselines --check    # measure nothing: verify the committed file covers every row
    python -m evolution.study baselines --missing  # measure only the rows the committed file lacks

Each row is one controller in one scenario on one seed's fresh episodes (stream 0 of the
scenario's seed with that seed, as `python -m evolution.evaluate` measures it), in the kernel.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from dataclasses import asdict, astuple, dataclass
from pathlib import Path

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario

from .command import study_parser

REPOSITORY = Path(__file__).resolve().parents[2]
DATA = REPOSITORY / "docs" / "results" / "data" / "baselines.json"
EPISODES = 10_000
ENGINE = "kernel"


@dataclass(frozen=True)
class Row:
    """One baseline measurement: which controller, where, on which seed."""

    controller: str
    scenario: str  # relative to the repository
    seed: int


#: The learned policies committed beside the learning study (docs/results/learning.md),
#: measured here from their files like any controller (they need the rl-train extra).
POLICIES = {world: f"docs/results/learning/{world}_policy.zip" for world in ("one_dog", "three_dogs")}

#: Every measured row. The paper reports rand-dog and simple-dog with one dog; Strömbom's
#: heuristic and the learned policies are not in the paper.
ROWS = tuple(
    Row(controller, f"scenarios/paper/{world}.yaml", seed)
    for world, controllers in (
        ("one_dog", ("rand-dog", "simple-dog", "strombom")),
        ("three_dogs", ("simple-dog", "strombom")),
    )
    for controller in controllers
    for seed in (0, 1)
) + tuple(Row(policy, f"scenarios/paper/{world}.yaml", 0) for world, policy in POLICIES.items())


@dataclass(frozen=True)
class Measured:
    """A row's measurement, as baselines.json stores it."""

    controller: str
    scenario: str
    seed: int
    engine: str
    episodes: int
    mean: float
    sem: float


def measure(row: Row, episodes: int = EPISODES) -> Measured:
    """The row's captured fraction on `episodes` fresh episodes of its seed."""
    scenario = load_scenario(REPOSITORY / row.scenario).with_overrides(seed=row.seed)
    spec = str(REPOSITORY / row.controller) if row.controller.endswith(".zip") else row.controller
    result = run_episodes(scenario, load_controller(spec, scenario), episodes=episodes, seed=row.seed)
    return Measured(row.controller, row.scenario, row.seed, ENGINE, episodes, result.mean, result.sem)


def load(path: Path = DATA) -> list[dict]:
    """The committed measurements."""
    return json.loads(path.read_text(encoding="utf-8"))["rows"]


def lookup(rows: list[dict], controller: str, scenario: str, seed: int = 0) -> dict:
    """The committed measurement of `controller` in `scenario` on `seed`."""
    for row in rows:
        if (row["controller"], row["scenario"], row["seed"]) == (controller, scenario, seed):
            return row
    raise KeyError(f"{DATA.relative_to(REPOSITORY)} has no row for {controller} in {scenario}, seed {seed}")


def missing(rows: list[dict]) -> list[Row]:
    """The study's rows that the committed measurements lack."""
    have = {(row["controller"], row["scenario"], row["seed"]) for row in rows}
    return [row for row in ROWS if (row.controller, row.scenario, row.seed) not in have]


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("baselines", __doc__)
    parser.add_argument("--check", action="store_true", help="measure nothing: exit 1 if a row is missing")
    parser.add_argument(
        "--missing", action="store_true", help="measure only the rows the json lacks, keeping the others"
    )
    parser.add_argument("--out", type=Path, default=DATA, help=f"the json to write (default {DATA.name})")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Measure every row (or check the committed file) and write the json atomically."""
    args = build_parser().parse_args(argv)
    if args.check:
        absent = missing(load(args.out))
        for row in absent:
            print(f"{args.out}: no row for {row.controller} in {row.scenario}, seed {row.seed}")
        if not absent:
            print(f"{args.out}: every one of the {len(ROWS)} rows is measured")
        return 1 if absent else 0
    kept = load(args.out) if args.missing and args.out.is_file() else []
    measured = []
    for row in ROWS:
        known = [entry for entry in kept if (entry["controller"], entry["scenario"], entry["seed"]) == astuple(row)]
        if known:
            measured.append(known[0])
            continue
        entry = measure(row)
        print(f"{row.controller:>10} {row.scenario} seed {row.seed}: {entry.mean:.4f} +- {entry.sem:.4f}")
        measured.append(asdict(entry))
    write_text_atomic(args.out, json.dumps({"rows": measured}, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0
