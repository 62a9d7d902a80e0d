"""The coevolution study (issue 38, docs/results/coevolution.md): the coevolution scenarios'
runs, sheep evolved against fixed dogs, and every dog against every evolved flock.

    python -m evolution.run scenarios/coevolution/one_dog.yaml --seed S --out sweeps/coevolution/one_dog/seed-S
    python -m evolution.run scenarios/coevolution/three_dogs.yaml --seed S --out sweeps/coevolution/three_dogs/seed-S
    python -m evolution.run scenarios/coevolution/seeded/three_dogs.yaml --seed S \
        --out sweeps/coevolution/three_dogs_seeded/seed-S
    python -m evolution.run scenarios/coevolution/forces/three_dogs.yaml --seed S \
        --out sweeps/coevolution/three_dogs_forces/seed-S
    python -m evolution.study coevolution --runs sweeps/coevolution   # gather the runs, measure, write
    python -m evolution.study coevolution --check                     # is every part measured?

A coevolution scenario is not swept: each seed is a run. `--runs DIR` copies each run's
small files (RUN_FILES: its summary, logbook, best programs, CIAO and master-tournament
tables and plots) from DIR/GROUP/seed-N into docs/results/coevolution/study/GROUP/seed-N,
where the page's tables read them. Then, in the coevolution world of each group (the pen
drawn per episode, sheep that do not sense it, the cap of 0.01):

- **fixed** (the study's (a)): sheep evolve against each fixed dog (FIXED_DOGS: the shipped
  dogs and Strömbom), seeds 0-3 at the shipped setting of the group's sheep (KNOBS: the cap of
  a sheep program, the spread of sheep coefficients) and seed 0 at each of its others, at a
  small budget (FIXED_BUDGET), the dog then measured by the run on 10,000 fresh episodes
  against the paper's sheep and against the run's best sheep;
- **cross** ((b) and (c)): every dog (each run's best, the fixed dogs) against every flock
  (the paper's sheep, each run's best sheep program, and those of the group's OTHER_FLOCKS)
  on the same EPISODES episodes (stream 0 of seed SEED, as `python -m evolution.evaluate
  --seed 0` draws them).

Cells and runs go to worker processes, one thread each; the results do not depend on how many.
`--parts` and `--groups` measure some and keep the others of the committed json.
"""

from __future__ import annotations

import argparse
import csv
import json
import multiprocessing
import shutil
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.loading import PAPER_SHEEP_NAME, load_controller, load_sheep
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from ..runs.errors import RunError
from ..runs.runner import evolve
from ..runs.versions import versions
from .command import numbers, one_thread, study_parser
from .experiments import REPOSITORY
from .sweep_table import runs as sweep_runs

#: Each group's coevolution scenario, under scenarios/coevolution/. The one-dog group of the
#: first round (220 generations, 250 sheep programs) is kept as an attempt: its runs and their
#: cross table are committed, and its flocks are sheep that the shipped one-dog runs never met.
SCENARIOS = {
    "one_dog": "one_dog.yaml",
    "three_dogs": "three_dogs.yaml",
    "three_dogs_seeded": "seeded/three_dogs.yaml",
    "one_dog_220_generations": "attempts/one_dog_220_generations.yaml",
    "three_dogs_forces": "forces/three_dogs.yaml",
}
GROUPS = tuple(SCENARIOS)
#: Attempts whose runs alone are committed (their runs table; no part of the study): a
#: scenario of a group's that the group's own replaced, each run kept as evidence.
ATTEMPTS = {"three_dogs_forces_no_immigrants": "attempts/three_dogs_forces_no_immigrants.yaml"}
#: A group that plays in another's world: the seeded three dogs' scenario only adds the
#: strombom features and the warm start, the first round's only a budget. Such a group has
#: that group's fixed dogs and no part (a) of its own (the sheep evolved against fixed dogs
#: are the world's).
WORLD_OF = {"three_dogs_seeded": "three_dogs", "one_dog_220_generations": "one_dog"}
FIXED_GROUPS = tuple(group for group in GROUPS if group not in WORLD_OF)
#: A group whose sheep are another kind than its dogs' group's has a world, and a part (a), of
#: its own, but that group's fixed dogs (and their files): the sheep coefficients' three dogs.
DOGS_OF = WORLD_OF | {"three_dogs_forces": "three_dogs"}
#: Flocks of another group's runs that a group's dogs also meet in its cross table, none of
#: them met: sheep evolved in the same world against other dogs, or (three_dogs_forces) sheep
#: programs evolved against the same seeded dogs. Each is named "seed N, LABEL" after its
#: group's label.
OTHER_FLOCKS = {
    "one_dog": "one_dog_220_generations",
    "three_dogs_seeded": "three_dogs",
    "three_dogs_forces": "three_dogs_seeded",
}
LABELS = {
    "one_dog_220_generations": "220 generations",
    "three_dogs": "not seeded",
    "three_dogs_seeded": "sheep-program",
}
STUDY = REPOSITORY / "docs" / "results" / "coevolution" / "study"
DATA = REPOSITORY / "docs" / "results" / "data" / "coevolution.json"
#: CPU seconds (user time, as /usr/bin/time measured each run's process): "coevolution", group ->
#: seed -> seconds of each coevolution run; "shipped beside", group -> seed -> seconds of the
#: shipped scenario's run of that seed, measured on the same machine at the same hour.
COST = STUDY / "cost.json"
RUN_FILES = (
    "summary.json",
    "logbook.csv",
    "best_dog.txt",
    "best_sheep.txt",
    "ciao.csv",
    "ciao.png",
    "master.csv",
    "master.png",
)
EPISODES = 10_000
SEED = 0


@dataclass(frozen=True)
class Knob:
    """The setting of a kind of evolved sheep that part (a) varies: its scenario key, its
    name in the tables and the data, and the values tried on seed 0 beside the scenario's."""

    key: str
    label: str
    others: tuple[float, ...]

    def shipped(self, scenario: Scenario) -> float:
        """The setting's value in `scenario` (the group's shipped one)."""
        section, name = self.key.split(".")
        return float(getattr(getattr(scenario, section), name))


#: By `coevolution.sheep_genome`: a sheep program's cap; sheep coefficients' spread.
KNOBS = {
    "program": Knob("sheep_program.max_force", "cap", (0.005, 0.02)),
    "forces": Knob("coevolution.forces_spread", "spread", (0.25, 0.75)),
}
#: The sheep-only runs' budget: as the caps calibration's (sheep-caps), final episodes aside.
FIXED_BUDGET = {
    "gp.population": 100,
    "coevolution.sheep_population": 100,
    "gp.generations": 15,
    "gp.validation_episodes": 200,
    "coevolution.ciao_every": 5,
    "coevolution.ciao_episodes": 200,
}
#: Each group's fixed dogs: name -> the committed sweep (docs/sweeps/) whose best seed's
#: program it is, or a baseline's name.
FIXED_DOGS = {
    "one_dog": {
        "shipped": "confirmation/readable_one_dog_race_restarts",
        "drawn pens": "future/placements_one_dog",
        "strombom": "strombom",
    },
    "three_dogs": {"shipped": "confirmation/three_dogs_size_100_generations_200", "strombom": "strombom"},
}
FIXED_DOGS |= {group: FIXED_DOGS[world] for group, world in DOGS_OF.items()}
#: The sheep coefficients' dogs also meet the best dogs of the coevolution against sheep
#: programs that started from the same seeded dogs (a fixed dog "coevolution:GROUP",
#: `fixed_dog_file`): does coevolving against the coefficients add to that?
FIXED_DOGS["three_dogs_forces"] = FIXED_DOGS["three_dogs"] | {"seeded coevolution": "coevolution:three_dogs_seeded"}
#: A fixed dog that is a coevolution group's: its run whose best dog captures most of the paper's sheep.
COEVOLVED_DOG = "coevolution:"
PARTS = ("fixed", "cross")


def scenario_path(group: str) -> Path:
    """The group's shipped coevolution scenario (or the attempt's)."""
    return REPOSITORY / "scenarios" / "coevolution" / (SCENARIOS | ATTEMPTS)[group]


def run_folder(group: str, seed: int) -> Path:
    """Where a coevolution run's committed files are."""
    return STUDY / group / f"seed-{seed}"


def coevolution_seeds(group: str) -> list[int]:
    """The seeds of the group's committed runs."""
    return sorted(int(path.parent.name.removeprefix("seed-")) for path in (STUDY / group).glob("seed-*/summary.json"))


def gather(runs: Path, groups: Sequence[str]) -> None:
    """Copy every run's RUN_FILES from runs/GROUP/seed-N of `groups`; RunError if one is unfinished."""
    for group in groups:
        for source in sorted(path for path in (runs / group).glob("seed-*") if path.is_dir()):  # not seed-N.log
            missing = [name for name in RUN_FILES if not (source / name).is_file()]
            if missing:
                raise RunError(f"{source}: not a finished coevolution run (no {', '.join(missing)})")
            target = STUDY / group / source.name
            target.mkdir(parents=True, exist_ok=True)
            for name in RUN_FILES:
                shutil.copyfile(source / name, target / name)


def knob(group: str) -> Knob:
    """What part (a) of the group varies: the setting of its kind of evolved sheep."""
    coevolution = load_scenario(scenario_path(group)).coevolution
    assert coevolution is not None, "a coevolution scenario"
    return KNOBS[coevolution.sheep_genome]


def fixed_dog_file(group: str, name: str) -> str:
    """The fixed dog `name` as `--controller` takes it: a baseline's name, the best dog of a
    coevolution group's run (COEVOLVED_DOG), or the committed file of its sweep's best seed's
    program (written from the sweep if absent)."""
    source = FIXED_DOGS[group][name]
    if source == "strombom":
        return source
    if source.startswith(COEVOLVED_DOG):
        other = source.removeprefix(COEVOLVED_DOG)

        def on_paper_sheep(seed: int) -> float:
            summary = json.loads((run_folder(other, seed) / "summary.json").read_text(encoding="utf-8"))
            return summary["dog_vs_paper_sheep"][0]

        return str(run_folder(other, max(coevolution_seeds(other), key=on_paper_sheep)) / "best_dog.txt")
    path = STUDY / "dogs" / f"{DOGS_OF.get(group, group)}_{name.replace(' ', '_')}.txt"
    if not path.is_file():
        best = max(sweep_runs(source).values(), key=lambda row: row["mean"])
        path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(path, best["best_program"] + "\n")
    return str(path)


def dogs(group: str) -> dict[str, str]:
    """Every dog of the cross table: each run's best, then the fixed dogs."""
    evolved = {
        f"coevolved, seed {seed}": str(run_folder(group, seed) / "best_dog.txt") for seed in coevolution_seeds(group)
    }
    return evolved | {name: fixed_dog_file(group, name) for name in FIXED_DOGS[group]}


def flocks(group: str) -> dict[str, str]:
    """Every flock of the cross table: the paper's sheep, each run's best sheep program, then
    each run's of the group's OTHER_FLOCKS."""
    evolved = {f"seed {seed}": str(run_folder(group, seed) / "best_sheep.txt") for seed in coevolution_seeds(group)}
    other = OTHER_FLOCKS.get(group)
    borrowed = (
        {
            f"seed {seed}, {LABELS[other]}": str(run_folder(other, seed) / "best_sheep.txt")
            for seed in coevolution_seeds(other)
        }
        if other
        else {}
    )
    return {PAPER_SHEEP_NAME: PAPER_SHEEP_NAME} | evolved | borrowed


@dataclass(frozen=True)
class Cell:
    """One dog against one flock in one group's world."""

    group: str
    dog: str
    dog_file: str
    sheep: str
    sheep_file: str


def measure_cell(cell: Cell, episodes: int) -> dict[str, Any]:
    """The cell's captured fraction on `episodes` episodes of SEED."""
    scenario = load_scenario(scenario_path(cell.group))
    sheep = None if cell.sheep_file == PAPER_SHEEP_NAME else load_sheep(cell.sheep_file, scenario)
    result = run_episodes(scenario, load_controller(cell.dog_file, scenario), episodes, seed=SEED, sheep=sheep)
    return {"dog": cell.dog, "sheep": cell.sheep, "mean": result.mean, "sem": result.sem, "seconds": result.seconds}


@dataclass(frozen=True)
class FixedRun:
    """Sheep evolved against one fixed dog, at one setting of the group's `knob` and one seed."""

    group: str
    dog: str
    dog_file: str
    knob: Knob
    value: float
    seed: int

    @property
    def name(self) -> str:
        return f"{self.dog.replace(' ', '_')}-{self.knob.label}-{self.value:g}-seed-{self.seed}"


def evolve_fixed(run: FixedRun, scratch: Path, episodes: int) -> dict[str, Any]:
    """Evolve the run's sheep, keep its small files, and return its row."""
    scenario = load_scenario(scenario_path(run.group)).with_overrides(
        seed=run.seed,
        **{
            "coevolution.mode": "sheep",
            "coevolution.dog": run.dog_file,
            "coevolution.dog_opponents": 1,
            "coevolution.paper_sheep": False,  # no dog evolves: no warm start, no anchor
            "gp.initial_programs": [],
            run.knob.key: run.value,
            **FIXED_BUDGET,
            "gp.final_episodes": episodes,
        },
    )
    out = scratch / run.group / run.name
    shutil.rmtree(out, ignore_errors=True)
    summary = evolve(scenario, out).summary
    kept = STUDY / run.group / "fixed" / run.name
    kept.mkdir(parents=True, exist_ok=True)
    for name in ("summary.json", "logbook.csv", "best_sheep.txt"):
        shutil.copyfile(out / name, kept / name)
    paper, evolved = summary.dog_vs_paper_sheep, summary.dog_vs_best_sheep
    return {
        "dog": run.dog,
        run.knob.label: run.value,
        "seed": run.seed,
        "paper_sheep": {"mean": paper[0], "sem": paper[1]},
        "evolved_sheep": {"mean": evolved[0], "sem": evolved[1]},
        "seconds": summary.seconds,
    }


def fixed_runs(group: str, seeds: Sequence[int]) -> list[FixedRun]:
    """The (a) runs of a group: every fixed dog, `seeds` at the shipped setting of its knob,
    the first seed at the others."""
    setting = knob(group)
    shipped = setting.shipped(load_scenario(scenario_path(group)))
    grid = [(shipped, seed) for seed in seeds] + [(value, seeds[0]) for value in setting.others]
    return [
        FixedRun(group, name, fixed_dog_file(group, name), setting, value, seed)
        for name in FIXED_DOGS[group]
        for value, seed in grid
    ]


def measure(
    groups: Sequence[str], parts: Sequence[str], seeds: Sequence[int], workers: int, scratch: Path, episodes: int
) -> dict[str, Any]:
    """The parts of each group, measured by `workers` one-thread processes."""
    cells = [
        Cell(group, dog, dog_file, sheep, sheep_file)
        for group in groups
        if "cross" in parts
        for dog, dog_file in dogs(group).items()
        for sheep, sheep_file in flocks(group).items()
    ]
    fixed_groups = [group for group in groups if "fixed" in parts and group in FIXED_GROUPS]
    planned = [run for group in fixed_groups for run in fixed_runs(group, seeds)]
    fixed_jobs = [(run, scratch, episodes) for run in planned]
    cross_jobs = [(cell, episodes) for cell in cells]
    if workers == 1:
        fixed_rows = [evolve_fixed(*job) for job in fixed_jobs]
        cross_rows = [measure_cell(*job) for job in cross_jobs]
    else:
        context = multiprocessing.get_context("spawn")  # no forked numba threads
        with context.Pool(workers, initializer=one_thread) as pool:
            fixed, crossed = pool.starmap_async(evolve_fixed, fixed_jobs), pool.starmap_async(measure_cell, cross_jobs)
            fixed_rows, cross_rows = fixed.get(), crossed.get()
    measured: dict[str, Any] = {group: {} for group in groups}
    for group in groups:
        if "fixed" in parts and group in FIXED_GROUPS:
            measured[group]["fixed"] = [row for run, row in zip(planned, fixed_rows) if run.group == group]
        if "cross" in parts:
            measured[group]["cross"] = [row for cell, row in zip(cells, cross_rows) if cell.group == group]
    return measured


def load(path: Path = DATA) -> dict[str, Any]:
    """The committed data."""
    return json.loads(path.read_text(encoding="utf-8"))


def uncovered(data: dict[str, Any]) -> list[str]:
    """Each `group part` the data lacks."""
    return [
        f"{group} {part}"
        for group in GROUPS
        for part in PARTS
        if part not in data["groups"].get(group, {}) and (part == "cross" or group in FIXED_GROUPS)
    ]


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("coevolution", __doc__)
    parser.add_argument("--runs", type=Path, help="gather the runs of DIR/GROUP/seed-N first")
    parser.add_argument(
        "--groups", default=",".join(GROUPS), help="groups to measure, or attempts to gather (default: every group)"
    )
    parser.add_argument("--parts", default=",".join(PARTS), help="parts to measure (default: fixed,cross)")
    parser.add_argument("--seeds", default="0,1,2,3", help="seeds of the fixed dogs' sheep runs (default 0-3)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes (default 2; 1: in this process)")
    parser.add_argument(
        "--episodes", type=int, default=EPISODES, help=f"episodes of every measure (default {EPISODES:,})"
    )
    parser.add_argument(
        "--scratch", type=Path, default=Path("runs/coevolution-study"), help="the sheep runs' full folders"
    )
    parser.add_argument("--check", action="store_true", help="measure nothing: exit 1 if a part is missing")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Gather, measure and write the json atomically, or check it."""
    args = build_parser().parse_args(argv)
    kept = load() if DATA.is_file() else {"groups": {}}
    if args.check:
        missing = uncovered(kept)
        print("\n".join(f"{DATA.name}: no {item}" for item in missing) or f"{DATA.name}: every part is measured")
        return 1 if missing else 0
    groups, parts = args.groups.split(","), args.parts.split(",")
    for option, given, allowed in (("--groups", groups, (*GROUPS, *ATTEMPTS)), ("--parts", parts, PARTS)):
        unknown = sorted(set(given) - set(allowed))
        if unknown:
            raise RunError(f"{option}: no such {option[2:-1]}: {', '.join(unknown)}; choose from {', '.join(allowed)}")
    if args.workers < 1:
        raise RunError(f"--workers: {args.workers}: give at least 1")
    if args.runs is not None:
        gather(args.runs, groups)
    groups = [group for group in groups if group in GROUPS]  # an attempt's runs are gathered, not measured
    absent = [group for group in groups if not coevolution_seeds(group)]
    if absent and "cross" in parts:
        raise RunError(f"{STUDY}: no runs of {', '.join(absent)}; give --runs DIR")
    measured = measure(groups, parts, numbers(args.seeds, int, "--seeds"), args.workers, args.scratch, args.episodes)
    data = {"episodes": args.episodes, "seed": SEED, "groups": kept["groups"]}
    for group, found in measured.items():
        data["groups"][group] = data["groups"].get(group, {}) | found
    data["versions"] = versions()
    write_text_atomic(DATA, json.dumps(data, indent=1) + "\n")
    print(f"wrote {DATA}")
    return 0


# ---------------------------------------------------------------------------------------
# The page's tables (evolution/studies/tables.py names them).

#: A game is contested in a generation when both sides' best lies strictly inside these bounds.
CONTESTED = (0.05, 0.95)


def _estimate(measured: dict[str, float]) -> str:
    return f"{measured['mean']:.3f} +- {measured['sem']:.3f}"


def contested(folder: Path) -> tuple[int, list[float], list[float]]:
    """A run's contested generations, and its dogs' and sheep's best by generation."""
    with (folder / "logbook.csv").open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    dog, sheep = [float(row["dog_max"]) for row in rows], [float(row["sheep_max"]) for row in rows]
    low, high = CONTESTED
    return sum(low < a < high and low < b < high for a, b in zip(dog, sheep)), dog, sheep


def game_table(group: str) -> str:
    """Each run of a group: contested generations, both sides' best, the run's own measures."""
    lines = [
        "| seed | generations contested | dogs' best, first and last | sheep's best, lowest and highest "
        "| best dog against the paper's sheep | against its run's best sheep | wall seconds |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for seed in coevolution_seeds(group):
        folder = run_folder(group, seed)
        count, dog, sheep = contested(folder)
        summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
        paper, own = summary["dog_vs_paper_sheep"], summary["dog_vs_best_sheep"]
        lines.append(
            f"| {seed} | {count} of {len(dog)} | {dog[0]:.3f}, {dog[-1]:.3f} | {min(sheep):.3f}, {max(sheep):.3f} | "
            f"{paper[0]:.3f} +- {paper[1]:.3f} | {own[0]:.3f} +- {own[1]:.3f} | {summary['seconds']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def fixed_table(data: dict[str, Any], group: str) -> str:
    """(a): each fixed dog against the paper's sheep and against sheep evolved against it."""
    label = knob(group).label
    lines = [
        f"| dog | {label} | seed | against the paper's sheep | against the evolved sheep | lost |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for row in data["groups"][group]["fixed"]:
        lost = row["paper_sheep"]["mean"] - row["evolved_sheep"]["mean"]
        lines.append(
            f"| {row['dog']} | {row[label]:g} | {row['seed']} | {_estimate(row['paper_sheep'])} | "
            f"{_estimate(row['evolved_sheep'])} | {lost:.3f} |"
        )
    return "\n".join(lines) + "\n"


def _borrowed(flock: str) -> bool:
    """Whether a flock is another group's (OTHER_FLOCKS: "seed N, LABEL")."""
    return ", " in flock


def never_met(rows: list[dict[str, Any]], dog: str) -> list[float]:
    """A dog's captured fractions of its group's evolved flocks that it never met: every run's
    flock but, for a coevolved dog, its own run's."""
    own = dog.removeprefix("coevolved, ") if dog.startswith("coevolved") else None
    return [
        row["mean"]
        for row in rows
        if row["dog"] == dog and row["sheep"] not in (PAPER_SHEEP_NAME, own) and not _borrowed(row["sheep"])
    ]


def other_groups_flocks(rows: list[dict[str, Any]], dog: str) -> list[float]:
    """A dog's captured fractions of the other group's flocks (OTHER_FLOCKS), none of them met."""
    return [row["mean"] for row in rows if row["dog"] == dog and _borrowed(row["sheep"])]


def cross_table(data: dict[str, Any], group: str) -> str:
    """(b) and (c): every dog against every flock, the median over its group's flocks it never
    met, and with OTHER_FLOCKS the median over those."""
    rows = data["groups"][group]["cross"]
    flock_names = list(dict.fromkeys(row["sheep"] for row in rows))
    header = ["dog"] + [f"{name}'s sheep" if name == PAPER_SHEEP_NAME else f"sheep of {name}" for name in flock_names]
    medians = [("median, sheep never met", never_met)]
    if any(_borrowed(name) for name in flock_names):
        medians.append((f"median, the {LABELS[OTHER_FLOCKS[group]]} runs' sheep", other_groups_flocks))
    header += [title for title, _ in medians]
    lines = ["| " + " | ".join(header) + " |", "| --- " * len(header) + "|"]
    for dog in dict.fromkeys(row["dog"] for row in rows):
        cells = {row["sheep"]: row for row in rows if row["dog"] == dog}
        summaries = [f"{statistics.median(values(rows, dog)):.3f}" for _, values in medians]
        lines.append(f"| {dog} | " + " | ".join([*(_estimate(cells[name]) for name in flock_names), *summaries]) + " |")
    return "\n".join(lines) + "\n"


def _median_of(rows: list[dict[str, Any]], dog: str, flocks: Sequence[str]) -> float:
    return statistics.median(row["mean"] for row in rows if row["dog"] == dog and row["sheep"] in flocks)


def targets_table(data: dict[str, Any]) -> str:
    """Issue 38's targets, each measured: a contested game in every run at the shipped cap,
    dogs that adapt (never-met sheep; the paper's sheep) and the cost of a run (COST) against
    the CPU seconds of the shipped dogs' sweep's runs."""
    lines = ["| target | group | measured | met |", "| --- | --- | --- | --- |"]
    low, high = CONTESTED
    for group in GROUPS:
        if group not in data["groups"]:
            continue
        seeds = coevolution_seeds(group)
        counts = {seed: contested(run_folder(group, seed)) for seed in seeds}
        met = all(count >= len(dog) / 2 for count, dog, _ in counts.values())
        text = ", ".join(f"seed {seed}: {count} of {len(dog)}" for seed, (count, dog, _) in counts.items())
        lines.append(
            f"| both sides' best in ({low}, {high}) for half the generations | {group} | {text} | "
            f"{'yes' if met else 'no'} |"
        )
        rows = data["groups"][group]["cross"]
        coevolved = [f"coevolved, seed {seed}" for seed in seeds]
        evolved_flocks = [f"seed {seed}" for seed in seeds]
        mine = statistics.median(value for dog in coevolved for value in never_met(rows, dog))
        for fixed in FIXED_DOGS[group]:
            theirs = _median_of(rows, fixed, evolved_flocks)
            lines.append(
                f"| coevolved dogs above {fixed} on sheep they never met (medians) | {group} | "
                f"{mine:.3f} against {theirs:.3f} | {'yes' if mine > theirs else 'no'} |"
            )
        paper = statistics.median(_median_of(rows, dog, [PAPER_SHEEP_NAME]) for dog in coevolved)
        for fixed in FIXED_DOGS[group]:
            if fixed == "strombom":
                continue
            theirs = _median_of(rows, fixed, [PAPER_SHEEP_NAME])
            lines.append(
                f"| on the paper's sheep, at most 0.05 below {fixed} (median) | {group} | {paper:.3f} against "
                f"{theirs:.3f} | {'yes' if paper >= theirs - 0.05 else 'no'} |"
            )
    cost = json.loads(COST.read_text(encoding="utf-8")) if COST.is_file() else {}
    for group, runs in cost.get("coevolution", {}).items():
        beside = cost.get("shipped beside", {}).get(group)
        if beside:  # shipped runs of the same seeds, measured beside the coevolution runs
            mine, shipped = statistics.median(runs[seed] for seed in beside), statistics.median(beside.values())
            how = f"side by side, seeds {', '.join(beside)}"
        else:
            mine = statistics.median(runs.values())
            shipped = statistics.median(row["cpu_seconds"] for row in sweep_runs(FIXED_DOGS[group]["shipped"]).values())
            how = "not side by side: the shipped sweep's runs"
        lines.append(
            f"| a run at most 2 times a shipped run (CPU seconds, medians; {how}) | {group} | "
            f"{mine:.0f} against {shipped:.0f}: {mine / shipped:.2f} | {'yes' if mine <= 2 * shipped else 'no'} |"
        )
    return "\n".join(lines) + "\n"
