"""Score one controller on every world of a suite, beside Strömbom in the same worlds
(`python -m evolution.evaluate --suite DIR`, docs/results/generalisation.md).

A suite is a folder of world files (`scenarios/suite/`; its subfolders' files too, named by
their path within it). Each world runs the controller and Strömbom, with the world's own
`strombom:` parameters (the suite's worlds keep the schema's: one rule for every world), on
the same episodes; with a tuned file (`python -m evolution.study tune-strombom --suite`),
Strömbom tuned for each world runs them too. What the controller sees is each world's own view, or with `view` that of
another scenario (its features, feature frame and steering settings: the scenario a program
was evolved on), so that a program means in every world what it meant there. A world the
controller cannot run (a program reading what the world does not give, simple-dog with pen
placements) is a skipped row with the reason, not an error; a world file that is not a valid
scenario is an error naming it. The built-in controllers' scores (Strömbom's in every world)
are kept between runs, keyed by everything they depend on (suite_cache.py), so that a second
program on the same suite costs about half of the first.
"""

from __future__ import annotations

import csv
import io
import json
import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.kinds import ControllerError
from shepherd_pymunk.controllers.loading import PAPER_SHEEP_NAME, load_controller, load_sheep
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError
from shepherd_pymunk.scenario.strombom import with_parameters

from ..runs.baseline import BASELINE
from ..runs.errors import RunError
from ..runs.versions import versions
from . import suite_cache
from .experiments import dog_view


@dataclass(frozen=True)
class Estimate:
    """A mean captured fraction and its standard error."""

    mean: float
    sem: float

    def __str__(self) -> str:
        return f"{self.mean:.3f} +- {self.sem:.3f}"


@dataclass(frozen=True)
class WorldScore:
    """One world's row: the controller's and Strömbom's captured fractions, or why it was skipped."""

    world: str
    dogs: int
    sheep: int | str  # the flock's size, or "low-high" when drawn per episode
    controller: Estimate | None
    strombom: Estimate | None
    skipped: str | None
    seconds: float
    tuned: Estimate | None = None  # Strömbom tuned for this world, with a tuned file
    cached: tuple[str, ...] = ()  # the measures read from the cache (controller, strombom, tuned)


def suite_worlds(folder: Path) -> dict[str, Path]:
    """The suite's world files by name (path within `folder`, without `.yaml`), in name order;
    RunError if the folder is missing or holds none."""
    if not folder.is_dir():
        raise RunError(f"--suite: {folder}: no such folder")
    worlds = {path.relative_to(folder).with_suffix("").as_posix(): path for path in sorted(folder.rglob("*.yaml"))}
    if not worlds:
        raise RunError(f"--suite: {folder}: holds no world file (*.yaml)")
    return worlds


def tuned_parameters_of(path: Path, worlds: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Each world's tuned Strömbom parameters from the tuned file `path`; RunError if it cannot
    be read or lacks one of `worlds`."""
    try:
        tuned = json.loads(path.read_text(encoding="utf-8"))["worlds"]
        parameters = {name: dict(tuned[name]["parameters"]) for name in tuned}
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise RunError(f"--tuned: {path}: not a tuned file of tune-strombom --suite ({error})") from None
    missing = [name for name in worlds if name not in parameters]
    if missing:
        raise RunError(
            f"--tuned: {path}: no parameters for {', '.join(missing)} "
            "(python -m evolution.study tune-strombom --suite DIR --out FILE.json)"
        )
    return parameters


def _measure(
    scenario: Scenario, spec: str, sheep: str, episodes: int, seed: int | None, engine: str | None, use_cache: bool
) -> tuple[Estimate, bool]:
    """`spec`'s score in `scenario` and whether it was read from the cache (suite_cache.py)."""

    def measure() -> tuple[float, float]:
        flock = None if sheep == PAPER_SHEEP_NAME else load_sheep(sheep, scenario)
        controller = load_controller(spec, scenario)
        result = run_episodes(scenario, controller, episodes, seed=seed, engine=engine, sheep=flock)
        return result.mean, result.sem

    if not suite_cache.cacheable(spec, sheep):
        return Estimate(*measure()), False
    score = suite_cache.measured(scenario, spec, episodes, seed, engine, measure, use=use_cache)
    return Estimate(score.mean, score.sem), score.cached


def score_world(
    name: str,
    path: Path,
    spec: str,
    view: dict[str, Any] | None,
    *,
    sheep: str = PAPER_SHEEP_NAME,
    episodes: int,
    seed: int | None = None,
    engine: str | None = None,
    tuned: dict[str, Any] | None = None,
    use_cache: bool = True,
) -> WorldScore:
    """The controller `spec` and Strömbom in one world, on the same episodes; with `tuned`
    (parameters of the `strombom:` section), Strömbom with them too; the built-ins' scores
    kept between runs unless not `use_cache` (suite_cache.py)."""
    world = load_scenario(path)  # a broken world file is the user's error, not a skip
    too_many = world.too_many_values(episodes, False)
    if too_many:
        raise RunError(f"--episodes: {name}: {too_many}")
    low, high = world.sheep.count_range
    counts = {"dogs": world.dogs.count, "sheep": low if low == high else f"{low}-{high}"}
    scores: dict[str, Estimate | None] = {"controller": None, "strombom": None, "tuned": None}
    cached: list[str] = []
    skipped, start = None, time.perf_counter()
    try:
        seen = world if view is None else world.with_overrides(**view)
        measures = [("controller", seen, spec), ("strombom", world, BASELINE)]
        if tuned is not None:
            measures.append(("tuned", with_parameters(world, tuned), BASELINE))
        for who, scenario, controller in measures:
            scores[who], kept = _measure(scenario, controller, sheep, episodes, seed, engine, use_cache)
            cached += [who] if kept else []
    except (ScenarioError, ControllerError) as error:
        skipped = str(error)
    seconds = time.perf_counter() - start
    return WorldScore(
        name,
        counts["dogs"],
        counts["sheep"],
        scores["controller"],
        scores["strombom"],
        skipped,
        seconds,
        scores["tuned"],
        tuple(cached),
    )


def score_suite(
    folder: Path,
    spec: str,
    view_path: Path | None = None,
    *,
    sheep: str = PAPER_SHEEP_NAME,
    episodes: int,
    seed: int | None = None,
    engine: str | None = None,
    tuned_path: Path | None = None,
    use_cache: bool = True,
) -> list[WorldScore]:
    """Every world of the suite in `folder`, in name order; with `tuned_path`, beside Strömbom
    tuned per world too; the built-ins' scores kept between runs unless not `use_cache`.
    RunError if the controller runs in none of them (a broken file, a program that needs a
    view): a table of skipped rows would only hide that."""
    worlds = suite_worlds(folder)
    tuned = None if tuned_path is None else tuned_parameters_of(tuned_path, list(worlds))
    view = None if view_path is None else dog_view(load_scenario(view_path))
    scores = [
        score_world(
            name,
            path,
            spec,
            view,
            sheep=sheep,
            episodes=episodes,
            seed=seed,
            engine=engine,
            tuned=None if tuned is None else tuned[name],
            use_cache=use_cache,
        )
        for name, path in worlds.items()
    ]
    if all(score.skipped is not None for score in scores):  # the controller's fault, not the worlds'
        first = scores[0]
        hint = "" if view_path is not None else "; does it need --view, the scenario it was evolved in?"
        raise RunError(
            f"--controller: {spec} runs in none of the {len(scores)} worlds of {folder} "
            f"({first.world}: {first.skipped}){hint}"
        )
    return scores


def overall(scores: Sequence[WorldScore]) -> dict[str, Any]:
    """The mean and the worst over the worlds both ran, for the controller and for Strömbom
    (and Strömbom tuned per world, when measured)."""
    ran = [score for score in scores if score.skipped is None]
    summary: dict[str, Any] = {"worlds": len(scores), "ran": len(ran)}
    for who in _measured(ran):
        means = {score.world: getattr(score, who).mean for score in ran}
        worst = min(means, key=means.__getitem__) if means else None
        summary[who] = {
            "mean": sum(means.values()) / len(means) if means else math.nan,
            "worst": means[worst] if worst else math.nan,
            "worst_world": worst,
        }
    return summary


def report(scores: Sequence[WorldScore], request: dict[str, Any]) -> dict[str, Any]:
    """The json a suite run writes: what was asked, every world's row, the mean and worst."""
    return {**request, "rows": [asdict(score) for score in scores], "overall": overall(scores), "versions": versions()}


def _measured(ran: Sequence[WorldScore]) -> tuple[str, ...]:
    """Who was measured in the worlds that ran: the controller, Strömbom, and Strömbom tuned
    when it was."""
    tuned = bool(ran) and all(score.tuned is not None for score in ran)
    return ("controller", "strombom", "tuned") if tuned else ("controller", "strombom")


CSV_COLUMNS = (
    "world",
    "dogs",
    "sheep",
    "mean",
    "sem",
    "strombom_mean",
    "strombom_sem",
    "tuned_mean",
    "tuned_sem",
    "skipped",
    "seconds",
)


def csv_text(scores: Sequence[WorldScore]) -> str:
    """One row a world, CSV_COLUMNS (empty cells for a skipped world's measures, and for
    Strömbom tuned when it was not measured)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for score in scores:
        cells: list[Any] = [score.world, score.dogs, score.sheep]
        for estimate in (score.controller, score.strombom, score.tuned):
            cells += [estimate.mean, estimate.sem] if estimate else ["", ""]
        writer.writerow([*cells, score.skipped or "", f"{score.seconds:.2f}"])
    return out.getvalue()


def table(scores: Sequence[WorldScore]) -> str:
    """The printed table: a row a world, then the mean and worst over the worlds that ran;
    Strömbom tuned per world in two more columns when it was measured."""
    summary = overall(scores)
    tuned = "tuned" in summary
    header = ["world", "dogs", "sheep", "captured", "Strömbom", "difference"]
    header += ["Strömbom tuned", "difference"] if tuned else []
    blank = [""] * (len(header) - 4)
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for score in scores:
        if score.skipped is not None:
            lines.append(_row([score.world, score.dogs, score.sheep, f"skipped: {score.skipped}", *blank]))
            continue
        assert score.controller is not None and score.strombom is not None
        cells = [score.world, score.dogs, score.sheep, score.controller]
        for baseline in (score.strombom, score.tuned) if tuned else (score.strombom,):
            assert baseline is not None
            cells += [baseline, f"{score.controller.mean - baseline.mean:+.3f}"]
        lines.append(_row(cells))
    who = _measured([score for score in scores if score.skipped is None])
    means = [f"{summary[name]['mean']:.3f}" for name in who]
    worst = [f"{summary[name]['worst']:.3f} ({summary[name]['worst_world']})" for name in who]
    for label, values in ((f"mean over {summary['ran']} of {summary['worlds']} worlds", means), ("worst", worst)):
        lines.append(_row([label, "", "", values[0], *(cell for value in values[1:] for cell in (value, ""))]))
    return "\n".join(lines)


def _row(cells: Sequence[Any]) -> str:
    return "| " + " | ".join(str(cell) for cell in cells) + " |"


def write_outputs(out: Path, scores: Sequence[WorldScore], request: dict[str, Any]) -> tuple[Path, Path]:
    """`out` (json) and the csv beside it, each written atomically."""
    json_path, csv_path = out.with_suffix(".json"), out.with_suffix(".csv")
    write_text_atomic(json_path, json.dumps(report(scores, request), indent=1) + "\n")
    write_text_atomic(csv_path, csv_text(scores))
    return json_path, csv_path
