"""The generalist beside the specialists (docs/results/generalisation.md): each seed's best
in the four fixed pens of future.md beside each pen's specialist, each pen's specialists in
the suite worlds with their pen, and the generalist at every vision radius of future.md's
curve, with its memory, beside the dogs evolved there without it.

    python -m evolution.study generalisation
    python -m evolution.study generalisation --check   # what a rerun would write, measuring nothing

Reads each generalist seed's best (docs/results/generalisation/general_GROUP/seed-S/best.txt,
every seed committed; those of the generalists started from Strömbom in seeded/) and
future.json (the specialists', the dogs evolved without memory and Strömbom's figures:
`python -m evolution.study future`), and measures each best in each world as its generalist
scenario's dogs see it (scenarios/general/NAME.yaml: the pen frame, the memory), and each
specialist (seeds 0-3 of future.md's sweeps) in each suite world whose pen is its own as its
scenario's dogs see it, on --episodes (10,000) episodes of its run's final-measure stream.
The measurements of a previous worlds.json in --out are reused where they measure the same
thing. Writes worlds.json, vision.png (the curve with memory beside future.md's without) and
suite.png (the score in every suite world: each seed, their median, the median of those
started from Strömbom, Strömbom with the one rule and tuned per world, simple-dog:
docs/results/generalisation/suite/ and seeded/suite/), and prints the tables.
"""

from __future__ import annotations

import argparse
import json
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.streams import FINAL_STREAM
from ..runs.errors import RunError
from ..runs.figures import save_figure
from . import vision_memory
from .command import study_parser
from .experiments import REPOSITORY, SCENARIOS, dog_view
from .future import DOGS, PENS, RADII, WHOLE_FIELD, Measurements, scenario_of, vision_file
from .generalist import ATTEMPTS, SCORES, SEEDED, baselines_of, seed_scores
from .suite import suite_worlds
from .sweep_table import MissingData, spread

RESULTS = REPOSITORY / "docs" / "results" / "generalisation"
FUTURE = REPOSITORY / "docs" / "results" / "future" / "future.json"
#: How close to each pen's specialist the generalist's median should come (issue 37).
SPECIALIST_MARGIN = 0.03
#: The figures' colour of the generalists started from Strömbom.
SEEDED_COLOUR = "tab:brown"
#: Each generalist, by its scenario's name in scenarios/general/: the dogs it is (a DOGS
#: value), its label, and the folder of its seeds' runs relative to the study's --out.
GENERALISTS = {
    "one_dog": ("one_dog", "one dog", "."),
    "three_dogs": ("three_dogs", "three dogs", "."),
    "one_dog_seeded": ("one_dog", "one dog, started from Strömbom", SEEDED.name),
    "three_dogs_seeded": ("three_dogs", "three dogs, started from Strömbom", SEEDED.name),
    "one_dog_seeded_size_60": ("one_dog", "one dog, started from Strömbom, 60 nodes", ATTEMPTS["size-60"][0].name),
}


def bests(group: str, folder: Path = RESULTS) -> dict[int, str]:
    """Each committed seed's best program of the `group` generalist, by seed; RunError if none."""
    found = {}
    for path in sorted((folder / f"general_{group}").glob("seed-*/best.txt")):
        found[int(path.parent.name.removeprefix("seed-"))] = path.read_text(encoding="utf-8").strip()
    if not found:
        raise RunError(f"{folder / f'general_{group}'}: no seed-S/best.txt: run and commit the generalist first")
    return dict(sorted(found.items()))


def _generalist(programs: dict[int, str], template: str, name: str, measure: Measurements) -> list[float]:
    """Each seed's best in the world `template` for generalist `name`'s dogs, as they see it."""
    view = dog_view(load_scenario(SCENARIOS / "general" / f"{name}.yaml"))
    world = scenario_of(template, GENERALISTS[name][0]).with_overrides(**view)
    return [measure(world, text, seed, FINAL_STREAM)["mean"] for seed, text in programs.items()]


def _pen(scenario: Scenario) -> tuple[float, float, str]:
    return scenario.pen.x, scenario.pen.y, scenario.pen.entrance


def specialists_on_suite(dogs: str, dogs_label: str, future: dict[str, Any], measure: Measurements) -> dict[str, Any]:
    """Each suite world whose pen is one of future.md's fixed pens: that pen's specialists
    (seeds 0-3), each as its own scenario's dogs see."""
    pens = {_pen(scenario_of(template, dogs)): (label, template) for label, template in PENS.items()}
    found = {}
    for name, path in suite_worlds(SCENARIOS / "suite" / dogs).items():
        world = load_scenario(path)
        if _pen(world) not in pens:
            continue
        label, template = pens[_pen(world)]
        evolved = future["pens"][f"{label} / {dogs_label}"]["evolved"]
        seen = world.with_overrides(**dog_view(scenario_of(template, dogs)))
        means = [
            measure(seen, text, seed, FINAL_STREAM)["mean"]
            for text, seed in zip(evolved["programs"], evolved["seeds"], strict=True)
        ]
        found[name] = {"pen": label, "specialist": means}
    return found


def study(
    future: dict[str, Any], measure: Measurements, groups_asked: Sequence[str], folder: Path = RESULTS
) -> dict[str, Any]:
    """Every number of the study, for each generalist of `groups_asked` (GENERALISTS' names);
    each pen's specialists on the suite for the plain generalists alone (the same for both)."""
    groups: dict[str, Any] = {}
    for name in (name for name in GENERALISTS if name in groups_asked):
        dogs, generalist_label, runs = GENERALISTS[name]
        dogs_label = next(label for label, value in DOGS.items() if value == dogs)
        programs = bests(dogs, folder / runs)
        pens, vision = {}, {}
        for label, template in PENS.items():
            print(f"  {generalist_label}: pen {label}", flush=True)
            specialist = future["pens"][f"{label} / {dogs_label}"]
            pens[label] = {
                "generalist": _generalist(programs, template, name, measure),
                "specialist": specialist["evolved"]["median"],
                "strombom": specialist["strombom"],
            }
        for radius in (*RADII, WHOLE_FIELD):
            print(f"  {generalist_label}: vision {radius}", flush=True)
            without = future["vision"][f"{radius} / {dogs_label}"]
            vision[str(radius)] = {
                "generalist": _generalist(programs, vision_file(radius), name, measure),
                "without_memory": without["evolved"]["means"],
                "strombom": without["strombom"],
            }
        groups[name] = {"label": generalist_label, "dogs": dogs, "seeds": list(programs)}
        groups[name] |= {"pens": pens, "vision": vision}
        if name == dogs:
            print(f"  {dogs_label}: the specialists on the suite", flush=True)
            groups[name]["specialists"] = specialists_on_suite(dogs, dogs_label, future, measure)
    return {"episodes": measure.episodes, "groups": groups, "measurements": measure.measured}


def pens_table(results: dict[str, Any]) -> str:
    """The generalist in future.md's four fixed pens, beside each pen's specialist."""
    lines = [
        "| pen | dogs | generalist: median (range) | specialist median | within 0.03 | Strömbom tuned for the pen |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for group in results["groups"].values():
        for label, row in group["pens"].items():
            median = statistics.median(row["generalist"])
            near = (
                "yes" if median >= row["specialist"] - SPECIALIST_MARGIN else f"no ({median - row['specialist']:+.3f})"
            )
            strombom = f"{row['strombom']['mean']:.3f}"
            lines.append(
                f"| {label} | {group['label']} | {spread(row['generalist'])} | {row['specialist']:.3f} | {near} | "
                f"{strombom} |"
            )
    return "\n".join(lines) + "\n"


def specialists_table(results: dict[str, Any], scores: Path = SCORES) -> str:
    """Each pen's specialists in the suite worlds with their pen, beside the generalist's
    median there (its committed suite scores) and Strömbom with the one rule."""
    lines = [
        "| world | dogs | specialist for its pen | specialists, seeds 0-3: median (range) | generalist median "
        "| Strömbom |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for dogs, group in results["groups"].items():
        if "specialists" not in group:  # a generalist started from Strömbom: its plain one's rows
            continue
        reports = seed_scores(dogs, scores)
        for world, row in group["specialists"].items():
            rows = [next(r for r in report["rows"] if r["world"] == world) for report in reports.values()]
            median = statistics.median(r["controller"]["mean"] for r in rows)
            lines.append(
                f"| {world} | {group['label']} | {row['pen']} | {spread(row['specialist'])} | {median:.3f} | "
                f"{rows[0]['strombom']['mean']:.3f} |"
            )
    return "\n".join(lines) + "\n"


def vision_table(results: dict[str, Any]) -> str:
    """The generalist (memory) at every vision radius, beside the dogs evolved there without
    memory (future.md) and Strömbom's local version."""
    lines = [
        "| vision R | dogs | generalist with memory: median (range) | evolved at R without memory: median (range) "
        "| Strömbom (local) | generalist at least Strömbom |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for group in results["groups"].values():
        for radius, row in group["vision"].items():
            median, strombom = statistics.median(row["generalist"]), row["strombom"]["mean"]
            lines.append(
                f"| {radius} | {group['label']} | {spread(row['generalist'])} | {spread(row['without_memory'])} | "
                f"{strombom:.3f} | {'yes' if median >= strombom else 'no'} |"
            )
    return "\n".join(lines) + "\n"


def draw_vision(results: dict[str, Any], path: Path, dedicated: Path = vision_memory.RUNS) -> None:
    """Captured fraction against vision radius, a panel per group of dogs: the generalist's
    seeds (with memory) and their median, the median of the generalist started from Strömbom
    (where measured), the medians of the dogs evolved at R with memory (`dedicated`, where
    run) and without it, and Strömbom's local version."""
    plain = {name: group for name, group in results["groups"].items() if group.get("dogs", name) == name}
    seeded = {
        name.removesuffix("_seeded"): group for name, group in results["groups"].items() if name.endswith("_seeded")
    }
    figure = Figure(figsize=(10, 4), dpi=110)
    panels = figure.subplots(1, len(plain), sharey=True, squeeze=False)[0]
    for axes, (dogs, group) in zip(panels, plain.items(), strict=True):
        rows = list(group["vision"].values())
        x = list(range(len(rows)))
        for i, row in enumerate(rows):
            label = "generalist, each seed" if i == 0 else None
            axes.scatter(
                [i] * len(row["generalist"]), row["generalist"], color="tab:blue", s=10, alpha=0.6, label=label
            )
        axes.plot(
            x,
            [statistics.median(r["generalist"]) for r in rows],
            "o-",
            color="tab:blue",
            label="generalist with memory, median",
        )
        axes.plot(
            x,
            [statistics.median(r["without_memory"]) for r in rows],
            "^--",
            color="tab:green",
            label="evolved at R, no memory",
        )
        if dogs in seeded:
            started = [statistics.median(r["generalist"]) for r in seeded[dogs]["vision"].values()]
            axes.plot(x, started, "D-", color=SEEDED_COLOUR, label="generalist started from Strömbom, median")
        with_memory = vision_memory.medians(dogs, dedicated)
        radii = [int(r) if r.isdigit() else None for r in group["vision"]]
        points = [(i, with_memory[r]) for i, r in enumerate(radii) if r in with_memory]
        if points:
            axes.plot(*zip(*points, strict=True), "v-", color="tab:orange", label="evolved at R with memory, median")
        strombom = [r["strombom"] for r in rows]
        axes.errorbar(
            x,
            [s["mean"] for s in strombom],
            yerr=[s["sem"] for s in strombom],
            color="tab:purple",
            marker="s",
            label="Strömbom",
        )
        axes.set_xticks(x, list(group["vision"]))
        axes.set_xlabel("vision radius R")
        axes.set_title(group["label"])
        axes.set_ylim(0, 1)
        axes.grid(alpha=0.3)
    panels[0].set_ylabel(f"captured fraction ({results['episodes']:,} episodes)")
    panels[0].legend(loc="lower right", fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)


def _world_medians(reports: dict[int, dict[str, Any]], worlds: Sequence[str]) -> list[float]:
    """The median over seeds of each world's captured fraction, from each seed's suite report."""
    per_seed = [{row["world"]: row["controller"]["mean"] for row in report["rows"]} for report in reports.values()]
    return [statistics.median(means[world] for means in per_seed) for world in worlds]


def draw_suite(path: Path, scores: Path = SCORES, seeded: Path = SEEDED / "suite") -> None:
    """The score in every suite world, a panel per group with committed suite scores: each
    seed, their median, the median of the seeds started from Strömbom (where `seeded` has
    them), Strömbom with the one rule, and (with GROUP-baselines.json) Strömbom tuned per
    world and simple-dog."""
    groups = [dogs for dogs in DOGS.values() if list(scores.glob(f"{dogs}-seed-*.json"))]
    figure = Figure(figsize=(13, 4.2 * len(groups)), dpi=100)
    panels = figure.subplots(len(groups), 1, squeeze=False)[:, 0]
    for axes, dogs in zip(panels, groups, strict=True):
        reports = seed_scores(dogs, scores)
        worlds = [row["world"] for row in next(iter(reports.values()))["rows"]]
        per_seed = {seed: {row["world"]: row for row in report["rows"]} for seed, report in reports.items()}
        x = list(range(len(worlds)))
        for i, world in enumerate(worlds):
            means = [per_seed[seed][world]["controller"]["mean"] for seed in reports]
            label = "generalist, each seed" if i == 0 else None
            axes.scatter([i] * len(means), means, color="tab:blue", s=10, alpha=0.6, label=label)
        medians = _world_medians(reports, worlds)
        axes.plot(x, medians, "o", color="tab:blue", markersize=8, label=f"generalist, median of {len(reports)} seeds")
        if list(seeded.glob(f"{dogs}-seed-*.json")):
            started = seed_scores(dogs, seeded)
            axes.plot(
                x,
                _world_medians(started, worlds),
                "P",
                color=SEEDED_COLOUR,
                markersize=8,
                label=f"started from Strömbom, median of {len(started)} seeds",
            )
        first = per_seed[next(iter(reports))]
        axes.plot(
            x, [first[w]["strombom"]["mean"] for w in worlds], "s", color="tab:purple", label="Strömbom, one rule"
        )
        baselines = baselines_of(dogs, scores)
        if baselines is not None:
            rows = {row["world"]: row for row in baselines["rows"]}
            axes.plot(
                x, [rows[w]["tuned"]["mean"] for w in worlds], "D", color="tab:red", label="Strömbom, tuned per world"
            )
            dog = [(i, rows[w]["controller"]["mean"]) for i, w in enumerate(worlds) if rows[w]["controller"]]
            if dog:
                axes.plot(*zip(*dog, strict=True), "x", color="tab:gray", label="simple-dog")
        axes.set_xticks(x, worlds, rotation=30, ha="right", fontsize=8)
        axes.set_title(dogs.replace("_", " "))
        axes.set_ylim(0, 1)
        axes.set_ylabel("captured fraction")
        axes.grid(alpha=0.3)
        axes.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("generalisation", __doc__)
    parser.add_argument("--out", type=Path, default=RESULTS, help="where worlds.json and the figures go")
    parser.add_argument("--future", type=Path, default=FUTURE, help="future.json (python -m evolution.study future)")
    parser.add_argument("--episodes", type=int, default=10_000, help="episodes per measurement (default 10,000)")
    parser.add_argument(
        "--groups",
        default=",".join(GENERALISTS),
        help=f"the generalists measured, comma-separated (default {','.join(GENERALISTS)})",
    )
    parser.add_argument("--check", action="store_true", help="measure and write nothing: say what a rerun would write")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Measure, write worlds.json and the figures, print the tables (with --check: only say what it would)."""
    args = build_parser().parse_args(argv)
    if not args.future.is_file():
        raise RunError(f"--future: {args.future}: no such file (python -m evolution.study future)")
    path = args.out / "worlds.json"
    previous = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    measure = Measurements(args.episodes, previous.get("measurements", {}), dry=args.check)
    groups = args.groups.split(",")
    unknown = [group for group in groups if group not in GENERALISTS]
    if unknown:
        raise RunError(f"--groups: {', '.join(unknown)}: not one of {', '.join(GENERALISTS)}")
    scores = args.out / "suite"
    for group in groups:  # the specialists' table and the figure read the seeds' suite scores
        dogs, _, runs = GENERALISTS[group]
        try:
            seed_scores(dogs, args.out / runs / "suite")
        except MissingData as error:
            raise RunError(str(error)) from None
    results = study(json.loads(args.future.read_text(encoding="utf-8")), measure, groups, args.out)
    if args.check:
        print(f"measurements: {len(measure.reused)} kept in worlds.json, {len(measure.to_make)} to make")
        return 0
    write_text_atomic(path, json.dumps(results, indent=1) + "\n")
    draw_vision(results, args.out / "vision.png")
    draw_suite(args.out / "suite.png", scores, args.out / SEEDED.name / "suite")
    print(pens_table(results) + "\n" + specialists_table(results, scores) + "\n" + vision_table(results))
    return 0
