"""The tables of docs/results/search.md, each declared over the committed sweeps it reports.

Every table is a `sweep_table.Table`: its rows and columns name the sweep folders under
docs/sweeps/ and the seeds, and its cells say which field of a run they show. A search is
called "shipped" only where it is `scenarios/one_dog.yaml` or `scenarios/three_dogs.yaml` as
they are now; the searches shipped when a section was written are "shipped then".
"""

from __future__ import annotations

import json
import statistics
from functools import cache

from shepherd_pymunk.scenario.loading import load_scenario

from ..gp.algorithm import stop_generation
from . import sweep_table
from .sweep_table import (
    REPOSITORY,
    Cell,
    Column,
    Row,
    Run,
    Table,
    beat,
    cpu,
    cpu_wall,
    each,
    extreme,
    fitness,
    median_of,
    median_range,
    runs,
    seconds,
    share_at_least,
    value,
    wall,
)

TUNING = "tuning/"
CONFIRMATION = "confirmation/"
COST = "cost/"
#: The three-dog search of 200 generations, shipped as `scenarios/three_dogs.yaml`.
SHIPPED_THREE = "three_dogs_size_100_generations_200"
#: Strömbom's three-dog level: a three-dog search's fitness or curve below it is marked.
STROMBOM_THREE = 0.950
#: Issue 19's one-dog target: every seed at least this.
ONE_DOG_TARGET = 0.85


def _seeds(*seeds: int, tuning: tuple[int, ...] = ()) -> tuple[Row, ...]:
    """A row a seed, tuning seeds first and marked as such."""
    return tuple(Row((f"{seed} (tuning)",), seed=seed) for seed in tuning) + tuple(
        Row((str(seed),), seed=seed) for seed in seeds
    )


def tuning_bests() -> str:
    """How the configuration was chosen: each search's best on tuning seeds 8 and 9."""
    rows = (
        ("one dog: shared episodes, tournaments of 7", "one_dog_shared_t7"),
        ("one dog: shared episodes, epsilon-lexicase", "one_dog_lexicase"),
        (
            "one dog: shared episodes, tournaments of 7, 5 islands with ring migration, constant mutation",
            "one_dog_islands",
        ),
        ("one dog: shared, tournaments of 7, centre of mass and steering point seen", "one_dog_features"),
        ("one dog: shared, tournaments of 7, relative frame", "one_dog_relative"),
        ("one dog: all of it (`search/one_dog_relative_features.yaml`, shipped then)", "one_dog_relative_features"),
        ("three dogs: shared, tournaments of 7, four functions, rank", "three_dogs_rank"),
        (
            "three dogs: that and the relative frame (`search/three_dogs_relative_rank.yaml`, shipped then)",
            "three_dogs_relative_rank",
        ),
    )
    return Table(
        ("search",),
        (Column("seeds", each(value("seed"))), Column("best of each", each(fitness()))),
        tuple(Row((label,), TUNING + folder) for label, folder in rows),
    ).render()


def _pairs_beside_paper(paper: str, search: str, label: str) -> str:
    """A search's runs on seeds 0 and 1, each beside the paper's run of the same seed."""
    rows = tuple(
        Row((str(seed), name), folder, seed)
        for seed in (0, 1)
        for name, folder in (("the paper's", paper), (label, search))
    )
    return Table(
        ("seed", "search"),
        (
            Column("captured (10,000 episodes)", fitness()),
            Column("CPU s", cpu),
            Column("wall s", wall),
            Column("CPU s until it beat the paper's 0.743", beat("paper")),
            Column("until it beat Strömbom", beat("strombom")),
        ),
        rows,
    ).render()


def cost_race_restarts() -> str:
    """Racing and restarts beside the paper's configuration, seeds 0-1."""
    return _pairs_beside_paper(
        COST + "paper",
        COST + "race_restarts",
        "racing and restarts (`search/one_dog_race_restarts.yaml`, shipped then)",
    )


def cost_population_200() -> str:
    """A population of 200 beside the paper's configuration, seeds 0-1."""
    return _pairs_beside_paper(
        COST + "paper_beside_population_200", CONFIRMATION + "one_dog_population_200", "population 200"
    )


def cost_size_limit() -> str:
    """The shipped one-dog search (the size limit) beside the paper's configuration, seeds 0-1."""
    return _pairs_beside_paper(
        COST + "paper_beside_size_limit", COST + "shipped_size_limit", "the size limit (shipped `one_dog.yaml`)"
    )


def race_restarts_summary() -> str:
    """Seeds 0-7 of the one-dog search before racing and restarts, and with them."""
    return Table(
        ("search",),
        (
            Column("median", median_of("mean", 3)),
            Column("minimum", extreme(min)),
            Column("maximum", extreme(max)),
            Column(f"seeds at or above {ONE_DOG_TARGET}", share_at_least(ONE_DOG_TARGET)),
            Column("CPU s a run, median (range)", median_range("cpu_seconds")),
        ),
        (
            Row(
                (
                    "before (`one_dog_relative_features.yaml`, `docs/sweeps/one_dog_relative_features/`), "
                    "on the 2-core AMD EPYC of 2026-12-15",
                ),
                "one_dog_relative_features",
            ),
            Row(
                (
                    "racing and restarts (`search/one_dog_race_restarts.yaml`, shipped then, "
                    "`docs/sweeps/one_dog_race_restarts/`), on the Intel Xeon of 2026-12-20",
                ),
                "one_dog_race_restarts",
            ),
        ),
    ).render()


def three_dogs_race() -> str:
    """Racing, with and without restarts, on the three-dog tuning seeds."""
    return Table(
        ("tuning seed",),
        (
            Column(
                "`search/three_dogs_relative_rank.yaml` (shipped then)",
                fitness(),
                (TUNING + "three_dogs_relative_rank",),
            ),
            Column("racing and restarts", fitness(), (TUNING + "three_dogs_race_restarts",), missing={8: ""}),
            Column("racing alone", fitness(), (TUNING + "three_dogs_race",)),
            Column("its best's size", value("best_size"), (TUNING + "three_dogs_race",)),
            Column("it beat Strömbom's 0.950 (CPU s)", beat("strombom", True), (TUNING + "three_dogs_race",)),
            Column("CPU s", cpu, (TUNING + "three_dogs_race",)),
        ),
        tuple(Row((str(seed),), seed=seed) for seed in (8, 9)),
    ).render()


def size_100() -> str:
    """The three-dog size limit of 100 at 100 and 200 generations, tuning and confirmation seeds."""
    hundred = (CONFIRMATION + "three_dogs_size_100", TUNING + "three_dogs_size_100")
    shipped = (CONFIRMATION + SHIPPED_THREE, TUNING + SHIPPED_THREE)
    return Table(
        ("seed",),
        (
            Column(
                "before (`three_dogs_relative_rank.yaml`)",
                fitness(),
                ("three_dogs_relative_rank", TUNING + "three_dogs_relative_rank"),
            ),
            Column("size limit 100, 100 generations", fitness(bold_below=STROMBOM_THREE), hundred),
            Column("CPU s", cpu, hundred, missing=""),
            Column("size limit 100, 200 generations (shipped)", fitness(), shipped),
            Column("its best's size", value("best_size"), shipped),
            Column("CPU s", cpu, shipped),
            Column("beat Strömbom's 0.950 (CPU s)", beat("strombom", True), shipped),
        ),
        _seeds(0, 1, 2, 3, tuning=(9, 10)),
    ).render()


@cache
def _stop_after() -> int:
    """The early-stopping search's patience, from its scenario."""
    return load_scenario(REPOSITORY / "scenarios" / "search" / "three_dogs_stop.yaml").gp.stop_after


def _stopped(runs_: list[Run]) -> str:
    """The generation a stopped run ended after, and its curve's last rise: `62 (32)`."""
    (run,) = runs_
    last = run["generations"] - 1
    return f"{last} ({last - _stop_after()})"


def early_stopping() -> str:
    """Early stopping on seeds 0-3, beside the shipped search and the paper's configuration."""
    stop = (CONFIRMATION + "three_dogs_stop",)
    return Table(
        ("seed",),
        (
            Column("200 generations (shipped)", fitness(), (CONFIRMATION + SHIPPED_THREE,)),
            Column("early stopping", fitness(4, STROMBOM_THREE), stop),
            Column("stopped after (last rise)", _stopped, stop),
            Column("best's size", value("best_size"), stop),
            Column("CPU s (wall s)", cpu_wall, stop),
            Column("the paper's configuration: CPU s (wall s)", cpu_wall, (COST + "paper_three_dogs_beside_stop",)),
            Column("beat Strömbom at (CPU s)", beat("strombom", True), stop),
        ),
        _seeds(0, 1, 2, 3),
    ).render()


def _cheaper(
    folder: str, digits: int, cost: tuple[str, Cell], missing: dict[str, dict[int, str]]
) -> tuple[Column, ...]:
    """The shipped search, 5 episodes and a population of 150 in `folder` (tuning or
    confirmation), each with its cost column (header, cell)."""
    columns = [Column("shipped (200 generations, 10 episodes)", fitness(), (folder + SHIPPED_THREE,))]
    for label, name in (("5 episodes", "three_dogs_episodes_5"), ("population 150", "three_dogs_population_150")):
        gaps = missing.get(name, {})
        columns.append(Column(label, fitness(digits, STROMBOM_THREE), (folder + name,), missing=gaps))
        columns.append(Column(*cost, (folder + name,), missing=dict.fromkeys(gaps, "")))
    return tuple(columns)


def cheaper_tuning() -> str:
    """5 episodes and a population of 150 on tuning seeds 10 and 12."""
    return Table(("tuning seed",), _cheaper(TUNING, 3, ("CPU s", cpu), {}), _seeds(10, 12)).render()


def cheaper_confirmation() -> str:
    """5 episodes and a population of 150 on seeds 0-3, beside the paper's configuration."""
    missing = {"three_dogs_episodes_5": {2: "stopped", 3: "not run"}, "three_dogs_population_150": {3: "stopped"}}
    paper = Column("the paper's configuration: CPU s (wall s)", cpu_wall, (COST + "paper_three_dogs_beside_cheaper",))
    return Table(
        ("seed",), (*_cheaper(CONFIRMATION, 4, ("CPU s (wall s)", cpu_wall), missing), paper), _seeds(0, 1, 2, 3)
    ).render()


def tie_break_tuning() -> str:
    """Each cheaper three-dog search on tuning seeds 13 and 14, beside the shipped and the paper's."""
    rows = (
        ("the paper's configuration", COST + "paper_three_dogs_tuning_seeds"),
        ("shipped (200 generations, 10 episodes)", TUNING + SHIPPED_THREE),
        ("5 episodes", TUNING + "three_dogs_episodes_5"),
        ("5 episodes, pen time", TUNING + "three_dogs_pen_time_episodes_5"),
        ("100 generations, pen time", TUNING + "three_dogs_pen_time_generations_100"),
        ("5 episodes, racing", TUNING + "three_dogs_race_episodes_5"),
        ("5 episodes, racing, pen time", TUNING + "three_dogs_pen_time_race_episodes_5"),
        ("screening on 5 starts (first rule)", TUNING + "three_dogs_screened_rank_cut"),
        ("screening on 3 starts", TUNING + "three_dogs_screened_3"),
        ("screening on 2 starts", TUNING + "three_dogs_screened_2"),
    )
    columns = tuple(
        column
        for seed in (13, 14)
        for column in (Column(f"seed {seed}", fitness(4), seed=seed), Column("CPU s", cpu, seed=seed))
    )
    return Table(("search",), columns, tuple(Row((label,), folder) for label, folder in rows)).render()


#: The stop-rule study's curves of the tuning seeds' runs of 200 generations.
STOP_CURVES = TUNING + "three_dogs_stop/curves.json"
#: The stop rules near the choice, (stop_min_delta, stop_after), and the one chosen.
STOP_RULES = ((0.005, 25), (0.005, 30), (0.01, 30), (0.01, 40), (0.015, 30), (0.02, 30))
CHOSEN_RULE = (0.01, 30)


def _marked(fitness_: float) -> str:
    text = f"{fitness_:.3f}"
    return f"**{text}**" if round(fitness_, 3) < STROMBOM_THREE else text


def stop_rules() -> str:
    """Where each stop rule near the choice stops the tuning seeds' runs of 200 generations
    (docs/sweeps/tuning/three_dogs_stop/curves.json, as `evolution.study stop-rule` reads it),
    beside the runs that do not stop."""
    curves = json.loads((sweep_table.SWEEPS / STOP_CURVES).read_text(encoding="utf-8"))
    headers = ["`stop_min_delta`, `stop_after`"]
    for index, entry in enumerate(curves):
        headers += [f"seed {entry['seed']}: stops after" if index == 0 else f"seed {entry['seed']}", "curve", "CPU s"]
    full = runs(TUNING + SHIPPED_THREE)
    cells, spent = [], []
    for entry in curves:
        run = full[entry["seed"]]
        cells += [str(len(run["curve"]) - 1), f"{run['mean']:.3f}", seconds(run["cpu_seconds"])]
        spent.append(run["cpu_seconds"])
    lines = [
        "| " + " | ".join([*headers, "median CPU s"]) + " |",
        "|" + " --- |" * (len(headers) + 1),
        "| never (200 generations; the 10,000-episode fitness) | "
        + " | ".join(cells)
        + f" | {seconds(statistics.median(spent))} |",
    ]
    for min_delta, after in STOP_RULES:
        cells, spent = [], []
        for entry in curves:
            stop = stop_generation(entry["curve"], after, min_delta)
            last = len(entry["curve"]) - 1 if stop is None else stop
            cells += ["never" if stop is None else str(stop), _marked(max(entry["curve"][: last + 1]))]
            cells.append(seconds(entry["cpu"][last]))
            spent.append(entry["cpu"][last])
        rule, median = f"{min_delta:g}, {after}", seconds(statistics.median(spent))
        if (min_delta, after) == CHOSEN_RULE:
            rule, median = f"**{rule} (chosen)**", f"**{median}**"
        lines.append("| " + " | ".join([rule, *cells, median]) + " |")
    return "\n".join(lines) + "\n"


#: The search page's tables: block name -> function.
SEARCH_TABLES = {
    "search-tuning": tuning_bests,
    "search-race-restarts-summary": race_restarts_summary,
    "search-cost-race-restarts": cost_race_restarts,
    "search-cost-population-200": cost_population_200,
    "search-cost-size-limit": cost_size_limit,
    "search-three-dogs-race": three_dogs_race,
    "search-size-100": size_100,
    "search-early-stopping": early_stopping,
    "search-cheaper-tuning": cheaper_tuning,
    "search-cheaper-confirmation": cheaper_confirmation,
    "search-tie-break-tuning": tie_break_tuning,
    "search-stop-rules": stop_rules,
}
