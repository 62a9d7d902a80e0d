"""The generalist's seeds on a suite (docs/results/generalisation.md): one table per group
from the suite scores of each seed's best program (`python -m evolution.evaluate --suite`),
committed as docs/results/generalisation/suite/GROUP-seed-S.json.

Per world: every seed's captured fraction, their median, and Strömbom's (one rule, the same
episodes); then the mean and the worst over the worlds, each seed's own and Strömbom's.
"""

from __future__ import annotations

import json
import re
import statistics
from collections.abc import Callable
from pathlib import Path
from typing import Any

from shepherd_pymunk.scenario.loading import load_scenario

from ..gp.algorithm import stop_generation
from .sweep_table import REPOSITORY, MissingData

RUNS = REPOSITORY / "docs" / "results" / "generalisation"
SCORES = RUNS / "suite"
#: The generalists started from Strömbom (scenarios/general/GROUP_seeded.yaml): their runs'
#: general_GROUP/seed-S/ and suite/GROUP-seed-S.json, laid out as the generalists'.
SEEDED = RUNS / "seeded"
#: Later attempts at the targets the generalists miss, each laid out as SEEDED: its folder and
#: the groups it ran (scenarios/general/GROUP_seeded_tuned.yaml, three_dogs_obstacles_paths.yaml,
#: three_dogs_seeded_stop.yaml, one_dog_seeded_size_60.yaml, one_dog_seeded_size_60_episodes_20.yaml,
#: three_dogs_walls.yaml).
ATTEMPTS = {
    "tuned-start": (RUNS / "tuned_start", ("one_dog",)),
    "obstacles-paths": (RUNS / "obstacles_paths", ("three_dogs",)),
    "stop": (RUNS / "stop", ("three_dogs",)),
    "size-60": (RUNS / "size_60", ("one_dog",)),
    "size-60-episodes-20": (RUNS / "size_60_episodes_20", ("one_dog",)),
    "walls": (RUNS / "walls", ("three_dogs",)),
}
#: Seeds run after an attempt was reported, of both the attempt and the run it changes, laid out
#: as SEEDED in HELD_OUT/NAME: a check on seeds no choice was made on.
HELD_OUT = RUNS / "held_out"
_SEED_FILE = re.compile(r"(?P<group>.+)-seed-(?P<seed>\d+)\.json")


def seed_scores(group: str, folder: Path = SCORES) -> dict[int, dict[str, Any]]:
    """Each seed's suite report (the suite command's json) for `group`, by seed."""
    found = {}
    for path in sorted(folder.glob(f"{group}-seed-*.json")):
        match = _SEED_FILE.fullmatch(path.name)
        if match and match["group"] == group:
            found[int(match["seed"])] = json.loads(path.read_text(encoding="utf-8"))
    if not found:
        raise MissingData(f"{folder}: no {group}-seed-S.json (python -m evolution.evaluate --suite ... --out)")
    return dict(sorted(found.items()))


def baselines_of(group: str, folder: Path = SCORES) -> dict[str, Any] | None:
    """The baselines' suite report for `group` (GROUP-baselines.json: simple-dog as the
    controller, Strömbom with the one rule and tuned per world), if committed."""
    path = folder / f"{group}-baselines.json"
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


def seeds_table(group: str, folder: Path = SCORES, baselines_folder: Path | None = None) -> str:
    """The markdown table of `group`'s seeds on its suite (see the module docstring), the
    baselines' columns from `baselines_folder` (default: `folder`)."""
    reports = seed_scores(group, folder)
    seeds = list(reports)
    worlds = [row["world"] for row in next(iter(reports.values()))["rows"]]
    rows = {seed: {row["world"]: row for row in report["rows"]} for seed, report in reports.items()}
    baselines = baselines_of(group, folder if baselines_folder is None else baselines_folder)
    extra = {} if baselines is None else {row["world"]: row for row in baselines["rows"]}
    header = ["world", "sheep", *(f"seed {seed}" for seed in seeds), "median", "Strömbom", "median above"]
    header += ["Strömbom tuned", "simple-dog"] if extra else []
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    means: dict[int, list[float]] = {seed: [] for seed in seeds}
    strombom_means, tuned_means = [], []
    above = 0
    for world in worlds:
        scores = {seed: rows[seed][world]["controller"]["mean"] for seed in seeds}
        strombom = rows[seeds[0]][world]["strombom"]["mean"]
        median = statistics.median(scores.values())
        above += median >= strombom
        for seed, value in scores.items():
            means[seed].append(value)
        strombom_means.append(strombom)
        cells = [f"{scores[seed]:.3f}" for seed in seeds]
        sheep = rows[seeds[0]][world]["sheep"]
        verdict = "yes" if median >= strombom else "no"
        line = f"| {world} | {sheep} | {' | '.join(cells)} | {median:.3f} | {strombom:.3f} | {verdict} |"
        if extra:
            tuned_means.append(extra[world]["tuned"]["mean"])
            dog = extra[world]["controller"]
            line += f" {tuned_means[-1]:.3f} | {'cannot run' if dog is None else format(dog['mean'], '.3f')} |"
        lines.append(line)
    seed_means = [statistics.fmean(means[seed]) for seed in seeds]
    strombom_mean = statistics.fmean(strombom_means)
    line = (
        f"| mean over the {len(worlds)} worlds | | {' | '.join(f'{m:.3f}' for m in seed_means)} | "
        f"{statistics.median(seed_means):.3f} | {strombom_mean:.3f} | {above} of {len(worlds)} worlds |"
    )
    lines.append(line + (f" {statistics.fmean(tuned_means):.3f} | |" if extra else ""))
    worst = [min(means[seed]) for seed in seeds]
    line = (
        f"| worst world | | {' | '.join(f'{w:.3f}' for w in worst)} | {statistics.median(worst):.3f} | "
        f"{min(strombom_means):.3f} | |"
    )
    lines.append(line + (f" {min(tuned_means):.3f} | |" if extra else ""))
    return "\n".join(lines) + "\n"


def verdicts_table(
    groups: tuple[str, ...] = ("one_dog", "three_dogs"), runs: Path = RUNS, scores: Path = SCORES
) -> str:
    """Each committed seed's verdict on itself (summary.json `baseline`: its best beside
    Strömbom on its own drawn worlds), beside its suite mean and Strömbom's (one rule)."""
    lines = [
        "| dogs | seed | best, own worlds | Strömbom there | difference | verdict | suite mean | Strömbom's |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for group in groups:
        reports = seed_scores(group, scores)
        for seed, report in reports.items():
            path = runs / f"general_{group}" / f"seed-{seed}" / "summary.json"
            if not path.is_file():
                raise MissingData(f"{path}: no summary of seed {seed}")
            summary = json.loads(path.read_text(encoding="utf-8"))
            check = summary.get("baseline")
            if check is None:
                raise MissingData(f"{path}: no baseline (python -m evolution.study reanalyse RUN)")
            verdict = "beats it" if check["beaten"] else "failed: run another seed"
            lines.append(
                f"| {group.replace('_', ' ')} | {seed} | {summary['best_fitness']['mean']:.3f} | {check['mean']:.3f} | "
                f"{check['difference']:+.3f} +- {check['difference_sem']:.3f} | {verdict} | "
                f"{report['overall']['controller']['mean']:.3f} | {report['overall']['strombom']['mean']:.3f} |"
            )
    return "\n".join(lines) + "\n"


#: A column of beside_table: its header ("{base}" stands for the base run's name) and its cell,
#: from the attempt's summary and the base run's.
Column = tuple[str, Callable[[dict[str, Any], dict[str, Any]], str]]
#: Where the `stop` attempt's runs stopped and what they cost.
STOP_COLUMNS: tuple[Column, ...] = (
    ("generations run", lambda run, base: f"{run['generations']} of {base['generations']}"),
    ("wall seconds", lambda run, base: f"{run['seconds']:,.0f}"),
)
#: The sizes of an attempt's bests and of the base run's.
SIZE_COLUMNS: tuple[Column, ...] = (
    ("best's nodes", lambda run, base: str(run["best_size"])),
    ("{base}", lambda run, base: str(base["best_size"])),
)


def beside_table(
    group: str,
    attempt: Path,
    columns: tuple[Column, ...],
    base_name: str,
    base: Path = SEEDED,
) -> str:
    """Each seed of an attempt at the `group` generalist beside the same seed of the run it
    changes (`base`, named `base_name` in the headers; by default the generalist started from
    Strömbom): the attempt's own `columns`, then its best on its own drawn worlds and its suite
    mean, each beside the base run's."""
    header = ["seed", *(name.format(base=base_name) for name, _ in columns)]
    header += ["best, own worlds", base_name, "suite mean", base_name]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    suites = {name: seed_scores(group, folder / "suite") for name, folder in (("attempt", attempt), ("base", base))}
    for seed, report in suites["attempt"].items():
        summaries = {}
        for name, folder in (("attempt", attempt), ("base", base)):
            path = folder / f"general_{group}" / f"seed-{seed}" / "summary.json"
            if not path.is_file() or seed not in suites[name]:
                raise MissingData(f"{path}: no summary or suite scores of seed {seed}")
            summaries[name] = json.loads(path.read_text(encoding="utf-8"))
        run, whole = summaries["attempt"], summaries["base"]
        cells = [cell(run, whole) for _, cell in columns]
        lines.append(
            f"| {seed} | {' | '.join(cells)} | "
            f"{run['best_fitness']['mean']:.3f} | {whole['best_fitness']['mean']:.3f} | "
            f"{report['overall']['controller']['mean']:.3f} | "
            f"{suites['base'][seed]['overall']['controller']['mean']:.3f} |"
        )
    return "\n".join(lines) + "\n"


#: The scenario of the `stop` attempt, whose gp.stop_min_delta and gp.stop_after are the rule tried.
STOP_SCENARIO = REPOSITORY / "scenarios" / "general" / "three_dogs_seeded_stop.yaml"


def curve_stops_table(group: str, folder: Path = ATTEMPTS["stop"][0]) -> str:
    """Where the `stop` attempt's rule (STOP_SCENARIO's) would stop each full run of the
    `group` generalist started from Strömbom (their curves as `evolution.study stop-rule`
    measured them: folder/curves-GROUP.json), the curve's highest point by then and over the
    whole run, and the share of the run's clock spent by then."""
    path = folder / f"curves-{group.replace('_', '-')}.json"
    if not path.is_file():
        raise MissingData(f"{path}: no curves (python -m evolution.study stop-rule RUN... --out {path.name})")
    rule = load_scenario(STOP_SCENARIO).gp
    lines = [
        "| seed | stops after | curve then | curve's highest | share of the run's clock |",
        "| --- | --- | --- | --- | --- |",
    ]
    for entry in json.loads(path.read_text(encoding="utf-8")):
        curve, clock = entry["curve"], entry["cpu"]
        stop = stop_generation(curve, rule.stop_after, rule.stop_min_delta)
        last = len(curve) - 1 if stop is None else stop
        lines.append(
            f"| {entry['seed']} | {'never' if stop is None else stop} | {max(curve[: last + 1]):.3f} | "
            f"{max(curve):.3f} | {clock[last] / clock[-1]:.2f} |"
        )
    return "\n".join(lines) + "\n"
