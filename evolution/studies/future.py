"""The paper's next experiment, measured: pens moved and turned, a generalist dog, and dogs
that see only what is near (docs/results/future.md).

    python -m evolution.study future --sweeps docs/sweeps/future --out docs/results/future
    python -m evolution.study future --check   # what a rerun would write, measuring nothing

Reads the committed sweeps (`python -m evolution.sweep SCENARIO --seeds 0-3`, one folder per
scenario name under --sweeps, or for the shipped scenarios, the paper's corner, under
--shipped: each seed's best already measured on 10,000 episodes it never saw; seeds 0-3 of
each), and measures what the sweeps do not hold, each on --episodes (10,000) episodes (the
measurements of a previous future.json in --out are reused where they measure the same thing):
- Strömbom and simple-dog in every world, as `python -m evolution.evaluate` does;
- the generalist (the best of each seed of the placements sweep) on every fixed pen and on
  two pens its placements never hold, from the final-measure stream of its run's seed.

Writes `future.json` (every number), `vision.png` (fitness against vision radius, like the
paper's Figure 4) and prints the tables of docs/results/future.md. A sweep the study reads
that is missing, or lacks one of seeds 0-3, stops it (RunError) before anything is measured.
With --check it measures and writes nothing: it reads the sweeps and the previous future.json
and says which rows a rerun would write, how many measurements it would reuse and make, and
which rows of the previous future.json it would drop or change (RunError for a dropped row).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from shepherd_pymunk.controllers.loading import BASELINES, load_controller, program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import changed_settings, load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.streams import FINAL_STREAM
from ..runs.errors import RunError
from ..runs.figures import save_figure
from .command import study_parser
from .experiments import MEASURED_ONE_DOG, MEASURED_THREE_DOGS, REPOSITORY, SCENARIOS

DOGS = {"one dog": "one_dog", "three dogs": "three_dogs"}
#: The paper's corner for each number of dogs: the scenario whose search the other worlds extend.
CORNERS = {"one_dog": MEASURED_ONE_DOG, "three_dogs": MEASURED_THREE_DOGS}
#: The fixed pens, each by its scenario file ({dogs} is one_dog or three_dogs, {corner} its CORNERS entry).
PENS = {
    "corner (the paper's)": "{corner}",
    "left fence, open right": "future/pens/left_fence_open_right_{dogs}.yaml",
    "top fence, open down": "future/pens/top_fence_open_down_{dogs}.yaml",
    "free-standing, open up": "future/pens/centre_open_up_{dogs}.yaml",
}
#: Two pens the placements never hold, each with its default regions: the middle of the
#: bottom fence, open up, and the middle of the right fence, open left; each the mirror image
#: of a fixed pen, whose scenario (and so Strömbom's parameters tuned for it) it takes.
UNSEEN = {
    "bottom fence, open up": ({"x": 37.5, "y": 75.0, "entrance": "top"}, "top fence, open down"),
    "right fence, open left": ({"x": 75.0, "y": 37.5, "entrance": "left"}, "left fence, open right"),
}
RADII = (10, 20, 30, 50)
STUDY_SEEDS = (0, 1, 2, 3)
WHOLE_FIELD = "whole field"


def vision_file(radius: int | str) -> str:
    """The scenario file of vision radius `radius` ({dogs} to fill), the corner for the whole field."""
    return PENS["corner (the paper's)"] if radius == WHOLE_FIELD else f"future/vision/vision_{radius}_{{dogs}}.yaml"


def scenario_file(template: str, dogs: str) -> str:
    """The scenario file of `template` for `dogs` (one_dog or three_dogs), under scenarios/."""
    return template.format(dogs=dogs, corner=CORNERS[dogs])


def scenario_of(template: str, dogs: str) -> Scenario:
    """The shipped scenario `template` for `dogs` (one_dog or three_dogs)."""
    return load_scenario(SCENARIOS / scenario_file(template, dogs))


def evolved(sweeps: list[Path], scenario: Scenario) -> dict[str, Any]:
    """The sweep of `scenario`, in the first of `sweeps` that holds one: each of STUDY_SEEDS'
    10,000-episode mean and best program. RunError if none holds it, or if it lacks a seed:
    a row left out would go unnoticed in the tables."""
    paths = [folder / scenario.name / "sweep.json" for folder in sweeps]
    path = next((path for path in paths if path.exists()), None)
    if path is None:
        raise RunError(f"{scenario.name}: no sweep of it: none of {', '.join(map(str, paths))} exists")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        seeds = [entry for entry in data["seeds"] if entry["status"] == "ok" and entry["seed"] in STUDY_SEEDS]
    except (ValueError, KeyError, TypeError) as error:
        raise RunError(f"{path}: not a sweep.json ({error})") from None
    if [entry["seed"] for entry in seeds] != list(STUDY_SEEDS):
        raise RunError(f"{path}: seeds {', '.join(map(str, STUDY_SEEDS))} must all have finished")
    means = [entry["mean"] for entry in seeds]
    return {
        "seeds": [entry["seed"] for entry in seeds],
        "means": means,
        "median": statistics.median(means),
        "minimum": min(means),
        "maximum": max(means),
        "programs": [entry["best_program"] for entry in seeds],
        "generations": len(seeds[0]["curve"]) if seeds and seeds[0].get("curve") else None,
    }


class Measurements:
    """Every measurement of the study, kept under the key of what it measured (the resolved
    scenario, the controller, the episodes, their seed and stream): a study run again reuses
    those of its previous future.json that still measure the same thing. With `dry`, what is
    not kept is counted in `to_make` and not measured (its value is NaN, and never written)."""

    def __init__(self, episodes: int, previous: dict[str, Any], dry: bool = False) -> None:
        self.episodes, self.measured, self.dry = episodes, dict(previous), dry
        self.reused: set[str] = set()
        self.to_make: set[str] = set()

    def __call__(
        self, scenario: Scenario, controller: str, seed: int | None = None, stream: int = 0
    ) -> dict[str, float] | None:
        """The mean and standard error of `controller` (a baseline's name or a program's
        text) on the episodes of (seed, stream), by default `evolution.evaluate`'s; None if
        it refuses the scenario."""
        # The settings that differ from the schema's defaults: a new setting whose default
        # keeps the old behaviour leaves every key, and so every measurement, as it was.
        settings = json.dumps(changed_settings(scenario, Scenario()), sort_keys=True)
        text = f"{settings} {controller} {self.episodes}"
        if seed is not None or stream:
            text += f" {seed} {stream}"
        key = hashlib.sha256(text.encode("utf-8")).hexdigest()
        if key in self.measured:
            self.reused.add(key)
        elif self.dry:
            self.to_make.add(key)
            return {"mean": math.nan, "sem": math.nan}
        else:
            try:
                if controller in BASELINES:
                    loaded = load_controller(controller, scenario)
                else:
                    loaded = program_from_text(controller, scenario)
            except ProgramError:
                self.measured[key] = None
            else:
                result = run_episodes(scenario, loaded, self.episodes, seed=seed, stream=stream)
                self.measured[key] = {"mean": result.mean, "sem": result.sem}
        return self.measured[key]


def generalist_on(programs: list[str], seeds: list[int], scenario: Scenario, measure: Measurements) -> list[float]:
    """Each seed's generalist on `scenario`, from its run's final-measure episodes."""
    return [measure(scenario, text, seed, FINAL_STREAM)["mean"] for text, seed in zip(programs, seeds, strict=True)]


def spread(values: dict[str, Any]) -> str:
    """A sweep's cell: median (minimum-maximum) over its seeds."""
    return f"{values['median']:.3f} ({values['minimum']:.3f}-{values['maximum']:.3f})"


def generations(values: dict[str, Any]) -> str:
    """A sweep's generations, from its seeds' curves."""
    return "" if values["generations"] is None else str(values["generations"])


def one(values: dict[str, float] | None) -> str:
    """A baseline's cell: mean +- standard error."""
    return "refused" if values is None else f"{values['mean']:.3f} +- {values['sem']:.3f}"


def study(sweeps: list[Path], episodes: int, baseline: Measurements) -> dict[str, Any]:
    """Every number of the three studies."""
    pens: dict[str, Any] = {}
    for label, template in PENS.items():
        for dogs_label, dogs in DOGS.items():
            scenario = scenario_of(template, dogs)
            print(f"  pens: {label}, {dogs_label}", flush=True)
            pens[f"{label} / {dogs_label}"] = {
                "scenario": scenario_file(template, dogs),
                "evolved": evolved(sweeps, scenario),
                "strombom": baseline(scenario, "strombom"),
                "simple-dog": baseline(scenario, "simple-dog"),
            }
    placements = scenario_of("future/placements/placements_{dogs}.yaml", "one_dog")
    generalist = evolved(sweeps, placements)
    tests: dict[str, Any] = {}
    worlds = {label: scenario_of(template, "one_dog") for label, template in PENS.items()}
    for label, (pen, mirror) in UNSEEN.items():
        worlds[label] = worlds[mirror].with_overrides(pen=pen)
    for label, world in worlds.items():
        print(f"  generalist: {label}", flush=True)
        tested = world.with_overrides(features=placements.features)
        specialist = pens.get(f"{label} / one dog")  # none on the pens no dog was evolved on
        tests[label] = {
            "generalist": generalist_on(generalist["programs"], generalist["seeds"], tested, baseline),
            "specialist_median": None if specialist is None else specialist["evolved"]["median"],
            "strombom": baseline(world, "strombom"),
        }
    vision: dict[str, Any] = {}
    for radius in (*RADII, WHOLE_FIELD):
        for dogs_label, dogs in DOGS.items():
            scenario = scenario_of(vision_file(radius), dogs)
            print(f"  vision: {radius}, {dogs_label}", flush=True)
            vision[f"{radius} / {dogs_label}"] = {
                "evolved": evolved(sweeps, scenario),
                "strombom": baseline(scenario, "strombom"),
            }
    return {
        "episodes": episodes,
        "pens": pens,
        "generalist": {"sweep": generalist, "tests": tests},
        "vision": vision,
        "measurements": baseline.measured,
    }


def _evolved_table(rows: dict[str, Any], first: str, baselines: tuple[str, ...]) -> str:
    """A table of worlds (`first` names the key's first part; the second is the dogs): the
    evolved seeds' median (range), their generations, and each baseline of `baselines`."""
    names = {"strombom": "Strömbom", "simple-dog": "simple-dog"}
    lines = [
        f"| {first} | dogs | evolved, seeds 0-3: median (range) | generations | "
        + " | ".join(names[name] for name in baselines)
        + " |",
        "|" + " --- |" * (4 + len(baselines)),
    ]
    for key, row in rows.items():
        world, dogs = key.split(" / ")
        cells = " | ".join(one(row[name]) for name in baselines)
        lines.append(f"| {world} | {dogs} | {spread(row['evolved'])} | {generations(row['evolved'])} | {cells} |")
    return "\n".join(lines) + "\n"


def pens_table(results: dict[str, Any]) -> str:
    """docs/results/future.md's table of the fixed pens: evolved, Strömbom and simple-dog in each."""
    return _evolved_table(results["pens"], "pen", ("strombom", "simple-dog"))


def generalist_table(results: dict[str, Any]) -> str:
    """docs/results/future.md's table of the generalist in every pen, beside each specialist."""
    lines = [
        "| pen | generalist, seeds 0-3: median (range) | specialist median | Strömbom |",
        "| --- | --- | --- | --- |",
    ]
    for label, row in results["generalist"]["tests"].items():
        values = row["generalist"]
        cell = f"{statistics.median(values):.3f} ({min(values):.3f}-{max(values):.3f})"
        if row["specialist_median"] is not None:
            specialist = f"{row['specialist_median']:.3f}"
        else:
            specialist = "none: a pen no dog was evolved on"
        lines.append(f"| {label} | {cell} | {specialist} | {one(row['strombom'])} |")
    return "\n".join(lines) + "\n"


def vision_table(results: dict[str, Any]) -> str:
    """docs/results/future.md's table of evolved dogs and Strömbom by vision radius."""
    return _evolved_table(results["vision"], "vision R", ("strombom",))


def draw_vision(results: dict[str, Any], path: Path) -> None:
    """Fitness against vision radius, one panel per number of dogs: each seed's evolved dog,
    their median, and Strömbom's local version."""
    figure = Figure(figsize=(10, 4), dpi=110)
    panels = figure.subplots(1, 2, sharey=True)
    radii = [*RADII, WHOLE_FIELD]
    x = list(range(len(radii)))
    for axes, dogs_label in zip(panels, DOGS, strict=True):
        rows = [results["vision"][f"{radius} / {dogs_label}"] for radius in radii]
        for i, row in enumerate(rows):
            if row["evolved"] is not None:
                axes.scatter([i] * len(row["evolved"]["means"]), row["evolved"]["means"], color="tab:green", s=12)
        shown = [(i, row["evolved"]["median"]) for i, row in enumerate(rows) if row["evolved"] is not None]
        if shown:
            axes.plot(*zip(*shown, strict=True), color="tab:green", marker="o", label="evolved (median, seeds)")
        axes.errorbar(
            x,
            [row["strombom"]["mean"] for row in rows],
            yerr=[row["strombom"]["sem"] for row in rows],
            color="tab:purple",
            marker="s",
            label="Strömbom",
        )
        axes.set_xticks(x, [str(radius) for radius in radii])
        axes.set_xlabel("vision radius R")
        axes.set_title(dogs_label)
        axes.set_ylim(0, 1)
        axes.grid(alpha=0.3)
    panels[0].set_ylabel(f"captured fraction ({results['episodes']:,} episodes)")
    panels[0].legend(loc="lower right")
    figure.tight_layout()
    save_figure(figure, path)


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("future", __doc__)
    parser.add_argument(
        "--sweeps", type=Path, default=REPOSITORY / "docs" / "sweeps" / "future", help="the future worlds' sweeps"
    )
    parser.add_argument("--shipped", type=Path, default=REPOSITORY / "docs" / "sweeps", help="the shipped sweeps")
    parser.add_argument(
        "--out", type=Path, default=REPOSITORY / "docs" / "results" / "future", help="where future.json goes"
    )
    parser.add_argument("--episodes", type=int, default=10_000, help="episodes per measurement (default 10,000)")
    parser.add_argument("--check", action="store_true", help="measure and write nothing: say what a rerun would write")
    return parser


def compared(results: dict[str, Any], previous: dict[str, Any]) -> tuple[list[str], list[str]]:
    """The rows of `previous` (a future.json) that `results` leaves out, and those whose
    numbers from the sweeps (evolved dogs, the generalist's specialist) differ, each as
    `section: row`."""
    dropped, changed = [], []
    old_generalist = previous.get("generalist", {})
    for section, rows, old, field in (
        ("pens", results["pens"], previous.get("pens", {}), "evolved"),
        ("generalist", results["generalist"]["tests"], old_generalist.get("tests", {}), "specialist_median"),
        ("vision", results["vision"], previous.get("vision", {}), "evolved"),
    ):
        dropped += [f"{section}: {key}" for key in old if key not in rows]
        changed += [f"{section}: {key}" for key, row in rows.items() if key in old and row[field] != old[key][field]]
    if old_generalist and results["generalist"]["sweep"] != old_generalist.get("sweep"):
        changed.append("generalist: its sweep")
    return dropped, changed


def check(results: dict[str, Any], previous: dict[str, Any], measure: Measurements) -> None:
    """Print what a rerun would write; RunError if it would drop a row of `previous`."""
    dropped, changed = compared(results, previous)
    if dropped:
        raise RunError(f"future: a rerun would drop {len(dropped)} row(s) of future.json: {'; '.join(dropped)}")
    rows = {"pens": results["pens"], "generalist": results["generalist"]["tests"], "vision": results["vision"]}
    print(", ".join(f"{len(value)} {section} rows" for section, value in rows.items()) + ", every one from its sweep")
    print(f"measurements: {len(measure.reused)} kept in future.json, {len(measure.to_make)} to make")
    print("rows whose evolved dogs differ from future.json: " + ("; ".join(changed) or "none"))


def main(argv: Sequence[str] | None = None) -> int:
    """Measure, write future.json and vision.png, print the tables (with --check: only say what it would write)."""
    args = build_parser().parse_args(argv)
    path = args.out / "future.json"
    previous = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    measure = Measurements(args.episodes, previous.get("measurements", {}), dry=args.check)
    results = study([args.sweeps, args.shipped], args.episodes, measure)
    if args.check:
        check(results, previous, measure)
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.out / "future.json", json.dumps(results, indent=1) + "\n")
    draw_vision(results, args.out / "vision.png")
    print("\n".join(table(results) for table in (pens_table, generalist_table, vision_table)))
    return 0
