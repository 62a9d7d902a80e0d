"""The result tables of the README and of docs/results/, written from committed data.

Each table is a function of the committed json (sweeps under docs/sweeps/, studies under
docs/results/, the reproduction's results.json) that returns markdown. `tools/docs.py` puts
each between `<!-- generated: NAME -->` and `<!-- end generated -->` in its page, and
tests/test_docs.py fails when a page's table differs from what its data give, so no table
can go stale and none is copied by hand.

Numbers carry what their data give: a single measurement its standard error (`0.840 +- 0.002`),
a sweep the median and range of its seeds' bests. A seed counts as above a baseline only when
its mean is more than two standard errors of the difference above it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from . import (
    baselines,
    bench_engines,
    bench_tables,
    coevolution,
    future,
    generalisation,
    generalist,
    learning,
    obstacles,
    parity,
    vision_memory,
)
from .experiments import BY_NAME, PAPER_ONE_DOG, PAPER_THREE_DOGS
from .future_targets import targets_table
from .search_tables import SEARCH_TABLES
from .sweep_table import REPOSITORY, MissingData, read_json, runs, spread

REPRODUCTION = REPOSITORY / "docs" / "reproduction" / "results.json"
LEARNING = REPOSITORY / "docs" / "results" / "learning"
CAPS = REPOSITORY / "docs" / "results" / "coevolution" / "caps" / "caps.json"
FUTURE = REPOSITORY / "docs" / "results" / "future" / "future.json"
GENERALISATION = generalisation.RESULTS / "worlds.json"
#: How many standard errors of a difference make a seed "above" a baseline.
MARGIN = 2.0
#: The PPO recipe of the README's row (docs/results/learning.md).
PPO_RECIPE = "PPO, shaped reward, simple-dog's warm start"


@dataclass(frozen=True)
class SeedBest:
    """One seed's run of a sweep: its best, and its readable dog where the run chose one,
    each over the run's final episodes."""

    seed: int
    mean: float
    sem: float
    readable_mean: float | None
    readable_sem: float | None
    readable_size: int | None


def sweep_seeds(folder: str) -> list[SeedBest]:
    """Every finished seed of the sweep in docs/sweeps/`folder`, in seed order."""
    return [
        SeedBest(
            seed,
            row["mean"],
            row["sem"],
            row.get("readable_mean"),
            row.get("readable_sem"),
            row.get("readable_size"),
        )
        for seed, row in sorted(runs(folder).items())
    ]


def seeds_text(seeds: Sequence[int]) -> str:
    """`0-7` for a run of seeds, else the list."""
    ordered = sorted(seeds)
    if ordered == list(range(ordered[0], ordered[-1] + 1)) and len(ordered) > 1:
        return f"{ordered[0]}-{ordered[-1]}"
    return ", ".join(str(seed) for seed in ordered)


def measured(mean: float, sem: float) -> str:
    """One measurement with its standard error."""
    return f"{mean:.3f} +- {sem:.3f}"


def above(mean: float, sem: float, level: float, level_sem: float) -> bool:
    """Whether `mean` is more than MARGIN standard errors of the difference above `level`."""
    return mean - level > MARGIN * math.hypot(sem, level_sem)


def count_above(pairs: Sequence[tuple[float, float]], level: float, level_sem: float) -> int:
    """How many (mean, sem) pairs are above `level`."""
    return sum(above(mean, sem, level, level_sem) for mean, sem in pairs)


def baseline(controller: str, world: str, seed: int = 0) -> dict[str, Any]:
    """A committed baseline measurement in the paper's world `world` (one_dog, three_dogs)."""
    try:
        return baselines.lookup(baselines.load(), controller, f"scenarios/paper/{world}.yaml", seed)
    except FileNotFoundError as error:
        raise MissingData(f"{baselines.DATA.relative_to(REPOSITORY)}: no such committed data") from error


def _paper(world: str) -> tuple[float, float]:
    return PAPER_ONE_DOG if world == "one_dog" else PAPER_THREE_DOGS


def evolved_cell(pairs: Sequence[tuple[float, float]], world: str) -> str:
    """A sweep's cell: median (range), and how many seeds are above the paper and Strömbom."""
    strombom = baseline("strombom", world)
    paper = _paper(world)
    n = len(pairs)
    return (
        f"{spread([mean for mean, _ in pairs])}; above the paper {count_above(pairs, *paper)}/{n}, "
        f"above Strömbom {count_above(pairs, strombom['mean'], strombom['sem'])}/{n}"
    )


def _bests(folder: str) -> list[tuple[float, float]]:
    return [(seed.mean, seed.sem) for seed in sweep_seeds(folder)]


def _readables(folder: str) -> list[tuple[float, float]]:
    seeds = sweep_seeds(folder)
    missing = [seed.seed for seed in seeds if seed.readable_mean is None]
    if missing:
        raise MissingData(f"docs/sweeps/{folder}: seeds {missing} have no readable dog's fitness")
    return [(seed.readable_mean, seed.readable_sem) for seed in seeds]  # type: ignore[misc]


def learned_ends(world: str, method: str = PPO_RECIPE) -> list[float]:
    """Each seed's end of a learning study's method (10,000 episodes)."""
    runs = read_json(LEARNING / f"{world}.json")["methods"][method]["runs"]
    return [points[-1]["mean"] for _, points in sorted(runs.items())]


# ---------------------------------------------------------------------------------------
# The sweeps behind the README's table: (one dog, three dogs).

PAPER_SWEEPS = ("paper_one_dog", "paper_three_dogs")
SHIPPED_SWEEPS = ("confirmation/readable_one_dog_race_restarts", "confirmation/three_dogs_size_100_generations_200")
READABLE_SWEEPS = ("confirmation/readable_one_dog_race_restarts", "confirmation/readable_three_dogs_max_size")


def readme_results() -> str:
    """The README's one results table: the paper's search, the shipped search, its readable
    dogs, the baselines and the learned dog, one dog and three, in the paper's world."""

    def seeds_of(folder: str) -> str:
        return seeds_text([seed.seed for seed in sweep_seeds(folder)])

    def sweep_row(label: str, folders: tuple[str, str], cells: Callable[[str], list[tuple[float, float]]]) -> str:
        one, three = (evolved_cell(cells(folder), world) for folder, world in zip(folders, WORLDS))
        return f"| {label} (seeds {seeds_of(folders[0])} / {seeds_of(folders[1])}) | {one} | {three} |"

    def baseline_row(label: str, controller: str) -> str:
        one, three = (baseline(controller, world) for world in WORLDS)
        return f"| {label} | {measured(one['mean'], one['sem'])} | {measured(three['mean'], three['sem'])} |"

    ppo = [learned_ends(world) for world in WORLDS]
    lines = [
        "| controller | one dog | three dogs |",
        "| --- | --- | --- |",
        f"| the paper's evolved dog, as the paper reports it | {measured(*PAPER_ONE_DOG)} | "
        f"{measured(*PAPER_THREE_DOGS)} |",
        sweep_row("the paper's search, rerun here (`scenarios/paper/`)", PAPER_SWEEPS, _bests),
        sweep_row("the shipped search (`scenarios/one_dog.yaml`, `three_dogs.yaml`)", SHIPPED_SWEEPS, _bests),
        sweep_row("readable dogs (`scenarios/readable/`)", READABLE_SWEEPS, _readables),
        baseline_row("Strömbom's heuristic (not in the paper)", "strombom"),
        baseline_row("simple-dog, the paper's hand-written dog", "simple-dog"),
        f"| PPO, shaped reward, simple-dog's warm start (seeds 0-2, not in the paper) | {spread(ppo[0])} | "
        f"{spread(ppo[1])} |",
    ]
    return "\n".join(lines) + "\n"


WORLDS = ("one_dog", "three_dogs")


# ---------------------------------------------------------------------------------------
# docs/results/search.md: every committed confirmation sweep of a search, one row each.

CONFIRMATION = "confirmation/"
#: (label, sweep folder, world) for the search page's summary table.
SEARCH_SWEEPS = (
    ("one dog, the paper's search (`paper/one_dog.yaml`)", "paper_one_dog", "one_dog"),
    ("one dog, relative features (`search/one_dog_relative_features.yaml`)", "one_dog_relative_features", "one_dog"),
    ("one dog, racing and restarts (`search/one_dog_race_restarts.yaml`)", "one_dog_race_restarts", "one_dog"),
    (
        "one dog, shipped: racing, restarts, size limit 30 (`one_dog.yaml`)",
        f"{CONFIRMATION}readable_one_dog_race_restarts",
        "one_dog",
    ),
    (
        "one dog, a population of 200 (`search/one_dog_population_200.yaml`)",
        f"{CONFIRMATION}one_dog_population_200",
        "one_dog",
    ),
    ("three dogs, the paper's search (`paper/three_dogs.yaml`)", "paper_three_dogs", "three_dogs"),
    ("three dogs, relative rank (`search/three_dogs_relative_rank.yaml`)", "three_dogs_relative_rank", "three_dogs"),
    (
        "three dogs, size limit 100 (`search/three_dogs_size_100.yaml`)",
        f"{CONFIRMATION}three_dogs_size_100",
        "three_dogs",
    ),
    (
        "three dogs, shipped: size limit 100, 200 generations (`three_dogs.yaml`)",
        f"{CONFIRMATION}three_dogs_size_100_generations_200",
        "three_dogs",
    ),
    (
        "three dogs, size limit 50 (`readable/three_dogs.yaml`)",
        f"{CONFIRMATION}readable_three_dogs_max_size",
        "three_dogs",
    ),
    ("three dogs, early stopping (`search/three_dogs_stop.yaml`)", f"{CONFIRMATION}three_dogs_stop", "three_dogs"),
    (
        "three dogs, 5 episodes a generation (`search/three_dogs_episodes_5.yaml`)",
        f"{CONFIRMATION}three_dogs_episodes_5",
        "three_dogs",
    ),
    (
        "three dogs, a population of 150 (`search/three_dogs_population_150.yaml`)",
        f"{CONFIRMATION}three_dogs_population_150",
        "three_dogs",
    ),
)


def search_sweeps() -> str:
    """The search page's table: each confirmation sweep's seeds, bests and counts."""
    lines = [
        "| search | seeds | each seed's best (10,000 episodes) | median (range) | above the paper | above Strömbom |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for label, folder, world in SEARCH_SWEEPS:
        seeds = sweep_seeds(folder)
        pairs = [(seed.mean, seed.sem) for seed in seeds]
        strombom = baseline("strombom", world)
        n = len(seeds)
        lines.append(
            f"| {label} | {seeds_text([seed.seed for seed in seeds])} | "
            f"{', '.join(f'{seed.mean:.3f}' for seed in seeds)} | {spread([mean for mean, _ in pairs])} | "
            f"{count_above(pairs, *_paper(world))}/{n} | "
            f"{count_above(pairs, strombom['mean'], strombom['sem'])}/{n} |"
        )
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------
# docs/results/baselines.md and docs/results/reproduction.md

#: The baselines page's rows: (label, controller, world), each on seeds 0 and 1.
BASELINE_ROWS = (
    ("rand-dog", "rand-dog", "one_dog"),
    ("simple-dog", "simple-dog", "one_dog"),
    ("three simple-dogs", "simple-dog", "three_dogs"),
    ("strombom, one dog", "strombom", "one_dog"),
    ("strombom, three dogs", "strombom", "three_dogs"),
)


def baselines_table() -> str:
    """The baselines page's table: each hand-written controller on seeds 0 and 1, beside
    what the paper reports for it."""
    lines = ["| controller | scenario | seed | captured | the paper |", "| --- | --- | --- | --- | --- |"]
    for label, controller, world in BASELINE_ROWS:
        reported = BY_NAME[controller].paper if controller in BY_NAME and world == "one_dog" else None
        for seed in (0, 1):
            row = baseline(controller, world, seed)
            paper = measured(*reported) if reported and seed == 0 else ""
            lines.append(
                f"| {label} | `scenarios/paper/{world}.yaml` | {seed} | {measured(row['mean'], row['sem'])} | {paper} |"
            )
    return "\n".join(lines) + "\n"


#: The reproduction page's rows: results.json's experiment and the row's label.
REPRODUCTION_ROWS = (
    ("rand-dog", "rand-dog"),
    ("simple-dog", "simple-dog"),
    ("split-dog", "split-dog (10 generations)"),
    ("one-dog evolved", "best evolved, one dog (250 x 220)"),
    ("three-dog evolved", "best evolved, three dogs (250 x 100)"),
    ("one-dog evolved, four functions", "the same, one dog, `add, sub, mul, qif`"),
    ("three-dog evolved, four functions", "the same, three dogs, `add, sub, mul, qif`"),
    ("strombom", "strombom (not in the paper)"),
    (
        "one-dog evolved, improved search",
        "an earlier improved search, one dog (`search/one_dog_relative_features.yaml`)",
    ),
    (
        "three-dog evolved, improved search",
        "an earlier improved search, three dogs (`search/three_dogs_relative_rank.yaml`)",
    ),
)


def reproduction_table() -> str:
    """The reproduction page's table: results.json's controllers beside the paper's numbers,
    and what the shipped searches give on the reproduction's seed."""
    data = read_json(REPRODUCTION)
    seed = data["seed"]
    lines = ["| controller | paper | ours (10,000 episodes) |", "| --- | --- | --- |"]
    for name, label in REPRODUCTION_ROWS:
        entry = data["experiments"][name]
        experiment = BY_NAME[name]
        paper = measured(*experiment.paper) if experiment.paper else experiment.compared_with
        lines.append(f"| {label} | {paper} | {measured(entry['mean'], entry['sem'])} |")
    for folder, world in zip(SHIPPED_SWEEPS, WORLDS):
        best = next(s for s in sweep_seeds(folder) if s.seed == seed)
        label = f"the shipped search, `{world}.yaml`, seed {seed}'s run"
        lines.append(f"| {label} | {measured(*_paper(world))} | {measured(best.mean, best.sem)} |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------
# docs/results/learning.md and docs/results/coevolution.md


def learning_ends(world: str) -> str:
    """Each learning method's end per seed, in `world` (10,000 episodes)."""
    methods = read_json(LEARNING / f"{world}.json")["methods"]
    seeds = sorted({seed for method in methods.values() for seed in method["runs"]}, key=int)
    lines = ["| method | " + " | ".join(f"seed {seed}" for seed in seeds) + " |", "| --- |" + " --- |" * len(seeds)]
    for label, method in methods.items():
        cells = []
        for seed in seeds:
            end = method["runs"][seed][-1]
            cells.append(f"{measured(end['mean'], end['sem'])} ({end['cpu_seconds']:.0f} CPU s)")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def coevolution_caps() -> str:
    """The caps table: one dog against the paper's sheep and against sheep evolved under each
    cap, on the run's final episodes (caps.json)."""
    rows = read_json(CAPS)
    dogs = sorted({row["dog"] for row in rows})
    lines = [
        "| cap (`sheep_program.max_force`) | seed | the dog against the paper's sheep | against the evolved sheep |",
        "| --- | --- | --- | --- |",
    ]
    for row in rows:
        cap = f"{row['cap']}" + (" (the default)" if row["cap"] == 0.5 else "")
        paper, evolved = measured(*row["dog_vs_paper_sheep"]), measured(*row["dog_vs_best_sheep"])
        lines.append(f"| {cap} | {row['seed']} | {paper} | {evolved} |")
    lines.append("")
    lines.append("The dog: " + ", ".join(f"`{dog}`" for dog in dogs) + ".")
    return "\n".join(lines) + "\n"


def learned_policies() -> str:
    """The learned policies committed beside the learning study: how each was trained (the
    last line of its training log, `python -m evolution.train_ppo`'s summary) and what it
    captures, measured from its file by the baselines study."""
    rows = baselines.load()
    lines = [
        "| world | policy file | training | captured (10,000 episodes, seed 0) |",
        "| --- | --- | --- | --- |",
    ]
    for world, policy in baselines.POLICIES.items():
        log = REPOSITORY / policy.replace(".zip", ".log")
        if not log.is_file():
            raise MissingData(f"{log.relative_to(REPOSITORY)}: no such committed data")
        trained = json.loads(log.read_text(encoding="utf-8").strip().splitlines()[-1])
        row = baselines.lookup(rows, policy, f"scenarios/paper/{world}.yaml")
        training = (
            f"seed {trained['seed']}, {trained['reward']} reward, warm start from "
            f"{trained['warm_start']['expert']}: {trained['steps']:,} steps, {trained['cpu_seconds']:.0f} CPU s"
        )
        lines.append(f"| {world.replace('_', ' ')} | `{policy}` | {training} | {measured(row['mean'], row['sem'])} |")
    return "\n".join(lines) + "\n"


CALIBRATION = REPOSITORY / "docs" / "results" / "coevolution" / "calibration"


def coevolution_calibration() -> str:
    """Each calibration run of the shipped coevolution scenario (one cap each): in how many
    generations both sides' best was inside CONTESTED, the dogs' best at the first and last
    generation, and the run's best dog on 10,000 fresh episodes against the paper's sheep and
    against the run's best sheep (its logbook.csv and summary.json)."""
    lines = [
        "| cap | generations contested | dogs' best, first and last generation | sheep's best, lowest and highest "
        "| best dog against the paper's sheep | against the run's best sheep |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    folders = sorted(CALIBRATION.glob("cap-*"), key=lambda folder: float(folder.name.removeprefix("cap-")))
    if not folders:
        raise MissingData(f"{CALIBRATION.relative_to(REPOSITORY)}: no calibration runs")
    for folder in folders:
        count, dogs, sheep = coevolution.contested(folder)
        summary = read_json(folder / "summary.json")
        lines.append(
            f"| {folder.name.removeprefix('cap-')} | {count} of {len(dogs)} | {dogs[0]:.3f}, {dogs[-1]:.3f} | "
            f"{min(sheep):.3f}, {max(sheep):.3f} | {measured(*summary['dog_vs_paper_sheep'])} | "
            f"{measured(*summary['dog_vs_best_sheep'])} |"
        )
    return "\n".join(lines) + "\n"


PEN_FRAME = REPOSITORY / "docs" / "results" / "data" / "pen_frame.json"


def pen_frame_check() -> str:
    """One program in the paper's world in the pen frame, in its rotation and in its
    reflection (docs/results/data/pen_frame.json, from `python -m evolution.evaluate --json`):
    each world's captured fraction, and how far from the paper's world in standard errors."""
    rows = read_json(PEN_FRAME)["rows"]
    paper = rows[0]
    lines = ["| world | episodes | captured | from the paper's world |", "| --- | --- | --- | --- |"]
    for row in rows:
        apart = (row["mean"] - paper["mean"]) / math.hypot(row["sem"], paper["sem"])
        lines.append(
            f"| `{row['scenario']}` | {row['episodes']:,} | {measured(row['mean'], row['sem'])} | {apart:+.1f} SE |"
        )
    return "\n".join(lines) + "\n"


#: Every generated table: block name -> (page, function).
TABLES: dict[str, tuple[str, Callable[[], str]]] = {
    "results": ("README.md", readme_results),
    "search-sweeps": ("docs/results/search.md", search_sweeps),
    "baselines": ("docs/results/baselines.md", baselines_table),
    "reproduction": ("docs/results/reproduction.md", reproduction_table),
    "learning-one-dog-ends": ("docs/results/learning.md", lambda: learning_ends("one_dog")),
    "learning-three-dogs-ends": ("docs/results/learning.md", lambda: learning_ends("three_dogs")),
    "coevolution-caps": ("docs/results/coevolution.md", coevolution_caps),
    "coevolution-calibration": ("docs/results/coevolution.md", coevolution_calibration),
    "pen-frame": ("docs/results/generalisation.md", pen_frame_check),
    "generalist-one-dog": ("docs/results/generalisation.md", lambda: generalist.seeds_table("one_dog")),
    "generalist-three-dogs": ("docs/results/generalisation.md", lambda: generalist.seeds_table("three_dogs")),
    "generalist-verdicts": ("docs/results/generalisation.md", generalist.verdicts_table),
    **{
        f"generalist-seeded-{group.replace('_', '-')}": (
            "docs/results/generalisation.md",
            lambda group=group: generalist.seeds_table(group, generalist.SEEDED / "suite", generalist.SCORES),
        )
        for group in ("one_dog", "three_dogs")
    },
    "generalist-seeded-verdicts": (
        "docs/results/generalisation.md",
        lambda: generalist.verdicts_table(runs=generalist.SEEDED, scores=generalist.SEEDED / "suite"),
    ),
    **{
        f"generalist-{name}-{group.replace('_', '-')}": (
            "docs/results/generalisation.md",
            lambda folder=folder, group=group: generalist.seeds_table(group, folder / "suite", generalist.SCORES),
        )
        for name, (folder, groups) in generalist.ATTEMPTS.items()
        for group in groups
    },
    **{
        f"generalist-{name}-verdicts": (
            "docs/results/generalisation.md",
            lambda folder=folder, groups=groups: generalist.verdicts_table(groups, folder, folder / "suite"),
        )
        for name, (folder, groups) in generalist.ATTEMPTS.items()
    },
    "generalist-stop-cost": (
        "docs/results/generalisation.md",
        lambda: generalist.beside_table(
            "three_dogs", generalist.ATTEMPTS["stop"][0], generalist.STOP_COLUMNS, "full run's"
        ),
    ),
    "generalist-size-60-beside-seeded": (
        "docs/results/generalisation.md",
        lambda: generalist.beside_table(
            "one_dog", generalist.ATTEMPTS["size-60"][0], generalist.SIZE_COLUMNS, "at 30 nodes"
        ),
    ),
    "generalist-size-60-held-out": (
        "docs/results/generalisation.md",
        lambda: generalist.beside_table(
            "one_dog",
            generalist.HELD_OUT / "size_60",
            generalist.SIZE_COLUMNS,
            "at 30 nodes",
            generalist.HELD_OUT / "seeded",
        ),
    ),
    "generalist-size-60-episodes-20-beside-size-60": (
        "docs/results/generalisation.md",
        lambda: generalist.beside_table(
            "one_dog",
            generalist.ATTEMPTS["size-60-episodes-20"][0],
            generalist.SIZE_COLUMNS,
            "at 10 episodes",
            generalist.ATTEMPTS["size-60"][0],
        ),
    ),
    **{
        f"generalist-stop-curves-{group.replace('_', '-')}": (
            "docs/results/generalisation.md",
            lambda group=group: generalist.curve_stops_table(group),
        )
        for group in ("one_dog", "three_dogs")
    },
    "generalist-vision-memory": (
        "docs/results/generalisation.md",
        lambda: vision_memory.curve_table(read_json(FUTURE)),
    ),
    **{
        f"generalist-{part}": ("docs/results/generalisation.md", lambda table=table: table(read_json(GENERALISATION)))
        for part, table in (
            ("pens", generalisation.pens_table),
            ("specialists", generalisation.specialists_table),
            ("vision", generalisation.vision_table),
        )
    },
    **{
        f"coevolution-{part}-{group.replace('_', '-')}": ("docs/results/coevolution.md", table)
        for group in coevolution.GROUPS
        for part, table in (
            ("runs", lambda group=group: coevolution.game_table(group)),
            ("cross", lambda group=group: coevolution.cross_table(read_json(coevolution.DATA), group)),
        )
    },
    **{
        f"coevolution-runs-{group.replace('_', '-')}": (
            "docs/results/coevolution.md",
            lambda group=group: coevolution.game_table(group),
        )
        for group in coevolution.ATTEMPTS
    },
    **{
        f"coevolution-fixed-{group.replace('_', '-')}": (
            "docs/results/coevolution.md",
            lambda group=group: coevolution.fixed_table(read_json(coevolution.DATA), group),
        )
        for group in coevolution.FIXED_GROUPS
    },
    "coevolution-targets": (
        "docs/results/coevolution.md",
        lambda: coevolution.targets_table(read_json(coevolution.DATA)),
    ),
    "learned-policies": ("docs/results/learning.md", learned_policies),
    "parity": ("docs/results/parity.md", lambda: parity.parity_table(read_json(parity.DATA))),
    "parity-departure": ("docs/world.md", lambda: parity.departure_table(read_json(parity.DATA))),
    "obstacles": ("docs/results/obstacles.md", lambda: obstacles.results_table(obstacles.load())),
    "obstacles-parity": ("docs/results/obstacles.md", lambda: obstacles.parity_table(obstacles.load())),
    "future-pens": ("docs/results/future.md", lambda: future.pens_table(read_json(FUTURE))),
    "future-generalist": ("docs/results/future.md", lambda: future.generalist_table(read_json(FUTURE))),
    "future-vision": ("docs/results/future.md", lambda: future.vision_table(read_json(FUTURE))),
    "future-targets": (
        "docs/results/future.md",
        lambda: targets_table(read_json(FUTURE), bench_tables.world_costs()),
    ),
    "performance-engines": ("docs/results/performance.md", bench_engines.engines_table),
    "performance-worlds": ("docs/results/performance.md", bench_tables.worlds_table),
    "performance-sheep": ("docs/results/performance.md", bench_tables.sheep_table),
    "learning-one-dog": ("docs/results/learning.md", lambda: learning.table(read_json(LEARNING / "one_dog.json"))),
    "learning-three-dogs": (
        "docs/results/learning.md",
        lambda: learning.table(read_json(LEARNING / "three_dogs.json")),
    ),
    **{name: ("docs/results/search.md", render) for name, render in SEARCH_TABLES.items()},
}
