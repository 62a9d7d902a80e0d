"""Build the gallery of evolved dogs, docs/dogs/, from the committed sweeps.

    python -m evolution.study gallery                  # every seed of every sweep of SWEEPS
    python -m evolution.study gallery --only one_dog:3 # one dog (repeatable)
    python -m evolution.study gallery --table          # only print the tables, from the folders as they are
    python -m evolution.study gallery --pictures       # only redraw policy.png, behaviour.png and whereabouts.txt

For each seed of each section's sweep (docs/sweeps/<sweep>/sweep.json, or one a seed), writes
the seed's best program to `docs/dogs/<section>/seed-<N>/best.txt` (for a readable section, its
readable dog, the seed's readable.txt, to `readable.txt`) and runs, into that folder,

    python -m evolution.explain <its scenario> --controller .../best.txt --prune 0.01 --out .../

(one dog at a time). Beside explain's files it writes `pruned-readable.txt`, the
readable form of pruned.txt (another program), and `whereabouts.txt`: on the episodes
behaviour.png records, each dog's mean position while sheep are free and its time at the bottom
corners, before and after the last sheep is penned (behaviour.png counts only the former).
Every file is written atomically, and the same sweeps give the same files. Seed folders the sweep
no longer has are removed. Prints a Markdown table per sweep for docs/dogs/README.md: the sweep's
fitness, the sizes from explain.md, the pruned program's fitness beside the original's on the
same episodes, and how often its force differs. A section whose sweep is missing stops it
(RunError) before anything is written or removed.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from shepherd_pymunk.analysis.expression import Forest
from shepherd_pymunk.analysis.readable import decision_tree, render
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.pictures.policy import BEHAVIOUR_EPISODES, draw_program, running_frames
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from ..runs.errors import RunError
from .command import study_parser
from .experiments import REPOSITORY


@dataclass(frozen=True)
class Section:
    """A section of the gallery, docs/dogs/<its name>/: one dog a seed of a sweep."""

    scenario: str  # the scenario the sweep was swept with
    sweeps: str  # its sweep.json, or one a seed (a glob), under docs/sweeps/
    readable: bool = False  # each seed's readable dog (readable.txt beside sweep.json), not its best

    @property
    def program_file(self) -> str:
        """The name of a dog's program in its folder."""
        return "readable.txt" if self.readable else "best.txt"


#: The gallery's sections. The shipped one-dog search's runs are the readable scenario's (the same
#: evolution, the readable dog chosen after it): one section shows their bests, one their readable dogs.
SHIPPED_ONE_DOG_RUNS = "confirmation/readable_one_dog_race_restarts/seed-*/sweep.json"
SWEEPS = {
    "one_dog": Section("scenarios/one_dog.yaml", SHIPPED_ONE_DOG_RUNS),
    "readable_one_dog": Section("scenarios/readable/one_dog.yaml", SHIPPED_ONE_DOG_RUNS, True),
    "one_dog_race_restarts": Section("scenarios/search/one_dog_race_restarts.yaml", "one_dog_race_restarts/sweep.json"),
    "one_dog_relative_features": Section(
        "scenarios/search/one_dog_relative_features.yaml", "one_dog_relative_features/sweep.json"
    ),
    "three_dogs": Section(
        "scenarios/three_dogs.yaml", "confirmation/three_dogs_size_100_generations_200/seed-*/sweep.json"
    ),
    "three_dogs_relative_rank": Section(
        "scenarios/search/three_dogs_relative_rank.yaml", "three_dogs_relative_rank/sweep.json"
    ),
    "readable_three_dogs": Section(
        "scenarios/readable/three_dogs.yaml", "confirmation/readable_three_dogs_max_size/seed-*/sweep.json", True
    ),
}
SHARE = "0.01"
SIZES = re.compile(r"Simplified exactly from (\d+) to (\d+) nodes")
DIFFERS = re.compile(r"Its force differs from the original's on ([\d.]+%)")
MEASURED = re.compile(r"^\| (original|pruned) \| (\d+) \| ([\d.]+) \+- ([\d.]+) \|$", re.MULTILINE)


def build_dog(sweep: str, seed: int, program: str) -> Path:
    """Write one dog's folder: its program (best.txt or readable.txt), and what explain writes beside it."""
    folder = Path("docs/dogs") / sweep / f"seed-{seed}"
    program_file = folder / SWEEPS[sweep].program_file
    write_text_atomic(program_file, program.strip() + "\n")
    arguments = [SWEEPS[sweep].scenario, "--controller", str(program_file), "--prune", SHARE]
    # The explain command as a user runs it (a command is above the studies: not imported).
    explained = subprocess.run([sys.executable, "-m", "evolution.explain", *arguments, "--out", str(folder)])
    if explained.returncode != 0:
        raise RunError(f"{folder}: explain failed or its exact simplification failed its check")
    scenario, forest = load_scenario(arguments[0]), Forest()
    pruned = forest.parse((folder / "pruned.txt").read_text(encoding="utf-8").strip(), scenario)
    readable = "\n".join(render(decision_tree(pruned, forest, scenario)))
    write_text_atomic(
        folder / "pruned-readable.txt", f"# pruned.txt, ANOTHER program than {program_file.name}\n{readable}\n"
    )
    simplified = (folder / "simplified.txt").read_text(encoding="utf-8").strip()
    write_text_atomic(folder / "whereabouts.txt", whereabouts(scenario, simplified))
    return folder


def redraw(sweep: str, seed: int) -> None:
    """Redraw one built dog's pictures and whereabouts.txt from its simplified.txt, as explain
    draws them, without measuring it again (no pruning, no fresh episodes)."""
    folder = Path("docs/dogs") / sweep / f"seed-{seed}"
    scenario, forest = load_scenario(SWEEPS[sweep].scenario), Forest()
    text = (folder / "simplified.txt").read_text(encoding="utf-8").strip()
    tree = decision_tree(forest.parse(text, scenario), forest, scenario)
    name = f"{Path(SWEEPS[sweep].program_file).stem} on {scenario.name}"  # as explain names them
    program = program_from_text(text, scenario)
    draw_program(
        scenario,
        program,
        tree,
        folder,
        name,
        episodes=BEHAVIOUR_EPISODES,
        seed=scenario.seed,
        engine=scenario.engine,
    )
    write_text_atomic(folder / "whereabouts.txt", whereabouts(scenario, text))


def whereabouts(scenario: Scenario, text: str) -> str:
    """Where each dog is, in numbers: on the episodes behaviour.png records, the share of frames
    after the last sheep is penned (which behaviour.png leaves out), and for each dog its mean
    position while sheep are free and its share of frames near the bottom corners before and after."""
    recorded = run_episodes(
        scenario, program_from_text(text, scenario), BEHAVIOUR_EPISODES, trajectories=True
    ).trajectories
    assert recorded is not None
    after = ~running_frames(recorded)
    lines = [
        f"# the {BEHAVIOUR_EPISODES} episodes of behaviour.png; frames after the last sheep is penned: "
        f"{after.mean():.1%}"
    ]
    for dog in range(recorded.dogs.shape[2]):
        at = recorded.dogs[:, :, dog, :]
        near = [
            (np.abs(at[..., 0] - x) < 4) & (np.abs(at[..., 1] - scenario.field.height) < 4)
            for x in (0.0, scenario.field.width)
        ]
        shares = [f"{corner[mask].mean() if mask.any() else 0.0:.1%}" for mask in (~after, after) for corner in near]
        lines.append(
            f"dog {dog}: while sheep are free, mean position ({at[~after][:, 0].mean():.0f}, "
            f"{at[~after][:, 1].mean():.0f}), within 4 of the bottom-left / bottom-right corner "
            f"{shares[0]} / {shares[1]}; after the last capture {shares[2]} / {shares[3]}"
        )
    return "\n".join(lines) + "\n"


def dogs(section: Section) -> list[tuple[dict[str, Any], str]]:
    """Each seed's sweep entry and its dog's program (the best, or readable.txt), by seed."""
    found = []
    files = sorted(Path("docs/sweeps").glob(section.sweeps))
    if not files:  # building on would remove the section's dogs
        raise RunError(f"docs/sweeps/{section.sweeps}: no sweep of the gallery's section {section.scenario}")
    for sweep_file in files:
        data = json.loads(sweep_file.read_text(encoding="utf-8"))
        for entry in data["seeds"]:
            if entry["status"] != "ok":
                continue
            readable = sweep_file.parent / "readable.txt"
            found.append((entry, readable.read_text(encoding="utf-8") if section.readable else entry["best_program"]))
    return sorted(found, key=lambda dog: dog[0]["seed"])


def summary_row(entry: dict, folder: Path) -> str:
    """One dog's row of the summary table, from the sweep's entry and the dog's explain.md."""
    text = (folder / "explain.md").read_text(encoding="utf-8")
    sizes, differs, measured = SIZES.search(text), DIFFERS.search(text), MEASURED.findall(text)
    if sizes is None or differs is None or [row[0] for row in measured] != ["original", "pruned"]:
        raise RunError(f"{folder}/explain.md: not the layout the gallery reads")
    (_, _, original, _), (_, size, pruned, error) = measured
    return (
        f"| {entry['seed']} | {entry['mean']:.4f} | {sizes[1]} | {sizes[2]} | {size} | "
        f"{pruned} +- {error} | {original} | {differs[1]} |"
    )


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("gallery", __doc__)
    parser.add_argument("--only", action="append", metavar="SWEEP:SEED", help="build only this dog (repeatable)")
    parser.add_argument("--table", action="store_true", help="build nothing: print the tables of the built dogs")
    parser.add_argument("--pictures", action="store_true", help="only redraw the built dogs' pictures")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Build the dogs asked for (all by default) and print the summary tables."""
    args = build_parser().parse_args(argv)
    os.chdir(REPOSITORY)  # explain is given paths from the repository's root, as the page shows them
    only = {tuple(item.split(":")) for item in args.only or ()}
    every = {sweep: dogs(section) for sweep, section in SWEEPS.items()}  # every sweep there before any change
    known = {(sweep, str(entry["seed"])) for sweep, found in every.items() for entry, _ in found}
    if only - known:
        raise RunError(f"--only: no such dog in the sweeps: {', '.join(':'.join(dog) for dog in sorted(only - known))}")
    for sweep, found in every.items():
        if not only and not args.table and not args.pictures:
            kept = {f"seed-{entry['seed']}" for entry, _ in found}
            for stale in sorted((Path("docs/dogs") / sweep).glob("seed-*")):
                if stale.name not in kept:
                    shutil.rmtree(stale)
        rows = []
        for entry, program in found:
            folder = Path("docs/dogs") / sweep / f"seed-{entry['seed']}"
            chosen = not only or (sweep, str(entry["seed"])) in only
            if args.pictures and chosen:
                redraw(sweep, entry["seed"])
            elif not args.table and chosen:
                build_dog(sweep, entry["seed"], program)
            if (folder / "explain.md").is_file():
                rows.append(summary_row(entry, folder))
            elif args.table:  # a row left out of the table would go unnoticed
                raise RunError(f"{folder}: not built; build it with --only {sweep}:{entry['seed']}")
        print(f"\n{sweep}:\n")
        print(
            "| seed | the seed's best (sweep) | nodes | simplified | pruned | pruned: captured | "
            "this dog on the same episodes | force differs |"
        )
        print("|" + " --- |" * 8)
        print("\n".join(rows), flush=True)
    return 0
