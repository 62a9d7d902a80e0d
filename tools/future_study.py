"""The paper's next experiment, measured: pens moved and turned, a generalist dog, and dogs
that see only what is near (docs/results/future.md).

    python tools/future_study.py --sweeps docs/sweeps/future --out docs/results/future

Reads the committed sweeps (`python -m evolution.sweep SCENARIO --seeds 0-3`, one folder per
scenario name under --sweeps, or for the shipped scenarios, the paper's corner, under
--shipped: each seed's best already measured on 10,000 episodes it never saw; seeds 0-3 of
each), and measures what the sweeps do not hold, each on --episodes (10,000) episodes (the
measurements of a previous future.json in --out are reused where they measure the same thing):
- Strömbom and simple-dog in every world, as `python -m evolution.evaluate` does;
- the generalist (the best of each seed of the placements sweep) on every fixed pen and on
  two pens its placements never hold, from the final-measure stream of its run's seed.

Writes `future.json` (every number), `vision.png` (fitness against vision radius, like the
paper's Figure 4) and prints the tables of docs/results/future.md.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import statistics
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from evolution.gp.streams import FINAL_STREAM
from evolution.runs.figures import save_figure
from evolution.studies.experiments import MEASURED_ONE_DOG
from shepherd_pymunk.controllers.loading import BASELINES, load_controller, program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import changed_settings, load_scenario
from shepherd_pymunk.scenario.schema import Scenario

REPOSITORY = Path(__file__).resolve().parents[1]
SCENARIOS = REPOSITORY / "scenarios"
FUTURE = SCENARIOS / "future"
DOGS = {"one dog": "one_dog", "three dogs": "three_dogs"}
#: The paper's corner for each number of dogs: the scenario whose search the other worlds extend.
CORNERS = {"one_dog": MEASURED_ONE_DOG, "three_dogs": "three_dogs.yaml"}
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


def evolved(sweeps: list[Path], scenario: Scenario) -> dict[str, Any] | None:
    """The sweep of `scenario`, in the first of `sweeps` that holds one: each of STUDY_SEEDS'
    10,000-episode mean and best program; None if not swept."""
    paths = [folder / scenario.name / "sweep.json" for folder in sweeps]
    path = next((path for path in paths if path.exists()), None)
    if path is None:
        return None
    data = json.loads(path.read_text(encoding="utf-8"))
    seeds = [entry for entry in data["seeds"] if entry["status"] == "ok" and entry["seed"] in STUDY_SEEDS]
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
    those of its previous future.json that still measure the same thing."""

    def __init__(self, episodes: int, previous: dict[str, Any]) -> None:
        self.episodes, self.measured = episodes, dict(previous)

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
        if key not in self.measured:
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


def spread(values: dict[str, Any] | None) -> str:
    """A sweep's cell: median (minimum-maximum) over its seeds."""
    if values is None:
        return "not run"
    return f"{values['median']:.3f} ({values['minimum']:.3f}-{values['maximum']:.3f})"


def generations(values: dict[str, Any] | None) -> str:
    """A sweep's generations, from its seeds' curves."""
    return "" if values is None or values["generations"] is None else str(values["generations"])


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
    if generalist is not None:
        worlds = {label: scenario_of(template, "one_dog") for label, template in PENS.items()}
        for label, (pen, mirror) in UNSEEN.items():
            worlds[label] = worlds[mirror].with_overrides(pen=pen)
        for label, world in worlds.items():
            print(f"  generalist: {label}", flush=True)
            tested = world.with_overrides(features=placements.features)
            specialist = pens.get(f"{label} / one dog", {}).get("evolved")
            tests[label] = {
                "generalist": generalist_on(generalist["programs"], generalist["seeds"], tested, baseline),
                "specialist_median": None if specialist is None else specialist["median"],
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


def tables(results: dict[str, Any]) -> str:
    """The Markdown tables of docs/results/future.md."""
    lines = [
        "| pen | dogs | evolved, seeds 0-3: median (range) | generations | Strömbom | simple-dog |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for key, row in results["pens"].items():
        label, dogs = key.split(" / ")
        lines.append(
            f"| {label} | {dogs} | {spread(row['evolved'])} | {generations(row['evolved'])} | "
            f"{one(row['strombom'])} | {one(row['simple-dog'])} |"
        )
    lines += [
        "",
        "| pen | generalist, seeds 0-3: median (range) | specialist median | Strömbom |",
        "| --- | --- | --- | --- |",
    ]
    for label, row in results["generalist"]["tests"].items():
        values = row["generalist"]
        cell = f"{statistics.median(values):.3f} ({min(values):.3f}-{max(values):.3f})"
        if row["specialist_median"] is not None:
            specialist = f"{row['specialist_median']:.3f}"
        else:
            specialist = "none: a pen no dog was evolved on" if label in UNSEEN else "not run"
        lines.append(f"| {label} | {cell} | {specialist} | {one(row['strombom'])} |")
    lines += [
        "",
        "| vision R | dogs | evolved, seeds 0-3: median (range) | generations | Strömbom |",
        "| --- | --- | --- | --- | --- |",
    ]
    for key, row in results["vision"].items():
        radius, dogs = key.split(" / ")
        lines.append(
            f"| {radius} | {dogs} | {spread(row['evolved'])} | {generations(row['evolved'])} | {one(row['strombom'])} |"
        )
    return "\n".join(lines) + "\n"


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


def main() -> None:
    """Measure, write future.json and vision.png, print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sweeps", type=Path, default=REPOSITORY / "docs" / "sweeps" / "future")
    parser.add_argument("--shipped", type=Path, default=REPOSITORY / "docs" / "sweeps", help="the shipped sweeps")
    parser.add_argument("--out", type=Path, default=REPOSITORY / "docs" / "results" / "future")
    parser.add_argument("--episodes", type=int, default=10_000, help="episodes per measurement (default 10,000)")
    args = parser.parse_args()
    previous = args.out / "future.json"
    kept = json.loads(previous.read_text(encoding="utf-8")).get("measurements", {}) if previous.exists() else {}
    results = study([args.sweeps, args.shipped], args.episodes, Measurements(args.episodes, kept))
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.out / "future.json", json.dumps(results, indent=1) + "\n")
    draw_vision(results, args.out / "vision.png")
    print(tables(results))


if __name__ == "__main__":
    main()
