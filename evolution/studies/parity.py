"""The engines measured against each other (`python -m evolution.study parity`): for every
shipped scenario, the batch kernel's captured fraction against the pymunk engine's, on the
same seeds, for Strömbom, simple-dog and the scenario's committed best program.

Scenarios whose worlds are the same (they differ only in how a dog is evolved or what it
sees, which no baseline reads) share one baseline measurement. A cell whose engines stand
more than `FLAGGED` standard errors apart is measured a third time, in pymunk with thin
fences (`THIN_FENCES`): if that closes the gap, the cell's cause is the thickness of
pymunk's fences (docs/world.md#the-pymunk-engine), shown on its own episodes. Cells run in
worker processes, each from its own seeds, so the results do not depend on how many.

    python -m evolution.study parity                  # measure, write docs/results/data/parity.json
    python -m evolution.study parity --check          # does the committed json cover every scenario?
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import sys
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import OutputError, check_writable, write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError

from ..runs.errors import RunError
from ..runs.versions import versions
from .command import one_thread, study_parser
from .experiments import BY_NAME, REPOSITORY, SCENARIOS, VIEW_KEYS

DATA = REPOSITORY / "docs" / "results" / "data" / "parity.json"
PAGE = REPOSITORY / "docs" / "results" / "parity.md"  # parity_table, in its `parity` block
WORLD = REPOSITORY / "docs" / "world.md"  # departure_table, in its `parity-departure` block
DEFAULT_EPISODES = 400
SEED = 0  # evolution.evaluate's stream 0: `--seed 0` repeats any cell
FLAGGED = 3.0  # standard errors apart beyond which a cell needs a named cause
#: pymunk with fences and agents thin enough that agents rest 0.1 from a fence line, as in the
#: kernel's rule (0 to 0.2), instead of 0.8; 40 substeps keep the tunnelling bound for speed 3.
THIN_FENCES = {"pymunk.fence_radius": 0.05, "pymunk.agent_radius": 0.05, "pymunk.substeps": 40}
FENCE_THICKNESS = "fence thickness"
BASELINES = ("strombom", "simple-dog")
#: The reproduction's evolved programs (docs/reproduction/) and the experiments they come from,
#: whose scenarios they were evolved and measured on (evolution/studies/experiments.py).
REPRODUCTION_PROGRAMS = {
    "one-dog evolved": "one_dog_best.txt",
    "three-dog evolved": "three_dogs_best.txt",
    "one-dog evolved, four functions": "one_dog_four_functions_best.txt",
    "three-dog evolved, four functions": "three_dogs_four_functions_best.txt",
    "one-dog evolved, improved search": "one_dog_improved_best.txt",
    "three-dog evolved, improved search": "three_dogs_improved_best.txt",
}
# What a baseline's world is: every setting but those of the search and of the dogs' view
# (Strömbom reads positions, simple-dog adapts its program to the view).
_NOT_WORLD = {"name", "seed", "engine", "episodes", "gp", "parallel", "recording", "coevolution", "sheep_program"}


@dataclass(frozen=True)
class Cell:
    """One controller on one world: `scenarios` share it, the first is the one run.
    `program` is a best program's text (None for a baseline), from `source`."""

    scenarios: tuple[str, ...]
    controller: str
    source: str
    program: str | None = None


def shipped_scenarios() -> list[str]:
    """Every scenario file under scenarios/, relative to the repository, sorted."""
    return sorted(str(path.relative_to(REPOSITORY)) for path in SCENARIOS.rglob("*.yaml"))


def world_key(scenario: Scenario) -> str:
    """What a baseline's outcome depends on, as one string: equal keys, equal episodes."""
    data = scenario.resolved()
    return json.dumps({k: v for k, v in data.items() if k not in _NOT_WORLD and k not in VIEW_KEYS}, sort_keys=True)


def best_programs(loaded: dict[str, Scenario]) -> dict[str, tuple[str, str]]:
    """scenario file -> (program text, where it is committed): the reproduction's program for
    the scenarios its experiments ran on, else the best seed of every committed sweep
    (docs/sweeps/**/sweep.json) of a scenario of that name."""
    path_of_name = {scenario.name: path for path, scenario in loaded.items()}
    found: dict[str, tuple[float, str, str]] = {}
    for sweep in sorted((REPOSITORY / "docs" / "sweeps").rglob("sweep.json")):
        data = json.loads(sweep.read_text(encoding="utf-8"))
        path = path_of_name.get(data["summary"]["scenario"])
        for seed in data["seeds"]:
            if path and seed.get("status") == "ok" and seed["mean"] > found.get(path, (-1.0,))[0]:
                where = f"{sweep.relative_to(REPOSITORY)} seed {seed['seed']}"
                found[path] = (seed["mean"], seed["best_program"], where)
    programs = {path: (text, where) for path, (_, text, where) in found.items()}
    for experiment, file in REPRODUCTION_PROGRAMS.items():
        program = REPOSITORY / "docs" / "reproduction" / file
        path = str((SCENARIOS / BY_NAME[experiment].scenario).relative_to(REPOSITORY))
        programs[path] = (program.read_text(encoding="utf-8").strip(), str(program.relative_to(REPOSITORY)))
    return programs


def plan() -> tuple[list[Cell], list[dict[str, str]]]:
    """The cells to measure, and the (scenario, controller, reason) of every one skipped."""
    loaded = {path: load_scenario(REPOSITORY / path) for path in shipped_scenarios()}
    worlds: dict[str, list[str]] = {}
    for path, scenario in loaded.items():
        worlds.setdefault(world_key(scenario), []).append(path)
    cells, skipped = [], []
    for paths in worlds.values():
        paths.sort(key=lambda path: (len(path), path))  # run the shortest: scenarios/one_dog.yaml, paper/...
        for baseline in BASELINES:
            reason = _refusal(loaded[paths[0]], baseline, None)
            if reason:
                skipped += [{"scenario": path, "controller": baseline, "reason": reason} for path in paths]
            else:
                cells.append(Cell(tuple(paths), baseline, "baseline"))
    for path, (text, where) in sorted(best_programs(loaded).items()):
        reason = _refusal(loaded[path], "best program", text)
        if reason:
            skipped.append({"scenario": path, "controller": "best program", "reason": f"{where}: {reason}"})
        else:
            cells.append(Cell((path,), "best program", where, text))
    return cells, skipped


def _refusal(scenario: Scenario, controller: str, program: str | None) -> str | None:
    """Why `controller` (or `program`) cannot run on `scenario` in both engines, or None."""
    try:
        _controller(scenario, controller, program)
        for thin in (False, True):
            _scenario_for(scenario, thin)
    except (ScenarioError, ProgramError) as error:
        return str(error)
    return None


def _controller(scenario: Scenario, controller: str, program: str | None) -> Any:
    return program_from_text(program, scenario) if program is not None else load_controller(controller, scenario)


def _scenario_for(scenario: Scenario, thin: bool) -> Scenario:
    """The scenario as run: with THIN_FENCES for the cause experiment (checked for tunnelling)."""
    if not thin:
        return scenario
    from shepherd_pymunk.engines.pymunk_engine import check_no_tunnelling

    thinned = scenario.with_overrides(**THIN_FENCES)
    check_no_tunnelling(thinned)
    return thinned


def _measure(scenario: Scenario, cell: Cell, engine: str, episodes: int, thin: bool = False) -> dict[str, float]:
    """Mean and SE of `cell`'s controller on `episodes` episodes from SEED in `engine`."""
    run = _scenario_for(scenario, thin)
    result = run_episodes(run, _controller(run, cell.controller, cell.program), episodes, seed=SEED, engine=engine)
    return {"mean": result.mean, "sem": result.sem, "seconds": result.seconds}


def apart(a: dict[str, float], b: dict[str, float]) -> float:
    """How many standard errors b's mean lies above a's (the two measured independently:
    from the first fence contact on, the same seeds give unrelated episodes)."""
    spread = math.hypot(a["sem"], b["sem"])
    return (b["mean"] - a["mean"]) / spread if spread > 0 else 0.0


def measure_cell(cell: Cell, episodes: int) -> dict[str, Any]:
    """Both engines on `cell`, and for a cell beyond FLAGGED the thin-fence pymunk too."""
    scenario = load_scenario(REPOSITORY / cell.scenarios[0])
    kernel = _measure(scenario, cell, "kernel", episodes)
    pymunk = _measure(scenario, cell, "pymunk", episodes)
    row: dict[str, Any] = {**asdict(cell), "kernel": kernel, "pymunk": pymunk, "apart": apart(kernel, pymunk)}
    row["scenarios"] = list(cell.scenarios)
    row["thin_fences"] = row["cause"] = None
    if abs(row["apart"]) > FLAGGED:
        thin = _measure(scenario, cell, "pymunk", episodes, thin=True)
        thin["apart"] = apart(kernel, thin)
        row["thin_fences"] = thin
        row["cause"] = FENCE_THICKNESS if abs(thin["apart"]) <= FLAGGED else None
    return row


def _still_current(row: dict[str, Any], cells: list[Cell]) -> bool:
    """Whether a kept row measures what the plan would: a best program's row only while its
    scenario's best program is the one it ran (a sweep evolved again has another best)."""
    if row["controller"] != "best program":
        return True
    return any(cell.program == row["program"] and list(cell.scenarios) == row["scenarios"] for cell in cells)


def _measured(cell: Cell, rows: list[dict[str, Any]]) -> bool:
    """Whether a kept row measures `cell`: the same controller in one of its scenarios (a
    scenario whose baselines are kept may still lack its best program's cell)."""
    return any(row["controller"] == cell.controller and set(cell.scenarios) & set(row["scenarios"]) for row in rows)


def _with_its_world(row: dict[str, Any], cells: list[Cell]) -> dict[str, Any]:
    """A kept row whose world a new scenario shares (only what its dogs see differs) names
    that scenario too: the plan's cell of the same world and controller lists it."""
    for cell in cells:
        if cell.controller == row["controller"] and set(cell.scenarios) & set(row["scenarios"]):
            return {**row, "scenarios": row["scenarios"] + [s for s in cell.scenarios if s not in row["scenarios"]]}
    return row


def run_study(episodes: int, workers: int, kept: dict[str, Any] | None = None) -> dict[str, Any]:
    """Every cell of `plan`, measured by `workers` processes; the study's json data. With
    `kept` (the committed data, measured with as many episodes), only the cells it holds no
    row for are measured (`_measured`), and its own are kept, but for a best program that is
    no longer its scenario's best: that cell is measured again."""
    cells, skipped = plan()
    rows: list[dict[str, Any]] = []
    if kept is not None:
        if kept["episodes"] != episodes:
            raise RunError(
                f"--missing: the json was measured on {kept['episodes']} episodes: give --episodes {kept['episodes']}"
            )
        current = [row for row in kept["cells"] if _still_current(row, cells)]
        rows = [_with_its_world(row, cells) for row in current]
        cells = [cell for cell in cells if not _measured(cell, current)]
    context = multiprocessing.get_context("spawn")  # no forked numba threads
    with context.Pool(workers, initializer=one_thread) as pool:
        rows += pool.starmap(measure_cell, [(cell, episodes) for cell in cells])
    return {
        "episodes": episodes,
        "seed": SEED,
        "flagged": FLAGGED,
        "thin_fences": THIN_FENCES,
        "cells": rows,
        "skipped": skipped,
        "versions": versions(),
    }


def _estimate(result: dict[str, float]) -> str:
    return f"{result['mean']:.4f} ± {result['sem']:.4f}"


def _cause(row: dict[str, Any]) -> str:
    thin = row["thin_fences"]
    if thin is None:
        return ""
    measured = f"thin fences: pymunk {_estimate(thin)}, {thin['apart']:+.1f} SE from the kernel"
    return f"{row['cause']} ({measured})" if row["cause"] else f"not named ({measured})"


def parity_table(data: dict[str, Any]) -> str:
    """The markdown of the study's data: a row per cell (scenario, controller, kernel and pymunk
    mean ± SE, pymunk's difference in SE, the cause where the thin-fence experiment names
    it), then the scenarios sharing each baseline's world and the skipped ones."""
    lines = [
        f"{data['episodes']} episodes per engine and cell, seed {data['seed']}; a cause is looked for beyond "
        f"{data['flagged']:g} SE.",
        "",
        "| scenario | controller | kernel | pymunk | apart (SE) | cause |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for row in data["cells"]:
        first, others = row["scenarios"][0], len(row["scenarios"]) - 1
        scenario = f"{first} (+{others})" if others else first
        controller = row["controller"] if row["program"] is None else f"best program ({row['source']})"
        lines.append(
            f"| {scenario} | {controller} | {_estimate(row['kernel'])} | {_estimate(row['pymunk'])} | "
            f"{row['apart']:+.1f} | {_cause(row)} |"
        )
    shared = [row for row in data["cells"] if len(row["scenarios"]) > 1 and row["controller"] == BASELINES[0]]
    if shared:
        lines += ["", "Scenarios whose world a baseline row measures (the first is the one run):", ""]
        lines += [f"- {', '.join(row['scenarios'])}" for row in shared]
    if data["skipped"]:
        lines += ["", "Skipped:", ""]
        lines += [f"- {item['scenario']}, {item['controller']}: {item['reason']}" for item in data["skipped"]]
    return "\n".join(lines) + "\n"


def departure_table(data: dict[str, Any]) -> str:
    """The markdown of the cells beyond the flag (docs/world.md#the-pymunk-engine): scenario,
    controller, both engines' means, pymunk's difference, and with thin fences how far apart."""
    lines = [
        "| scenario | controller | kernel | pymunk | pymunk - kernel | apart (SE) | apart with thin fences (SE) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in data["cells"]:
        if abs(row["apart"]) > data["flagged"]:
            controller = row["controller"] if row["program"] is None else "best program"
            thin = row["thin_fences"]
            lines.append(
                f"| {row['scenarios'][0]} | {controller} | {row['kernel']['mean']:.3f} | {row['pymunk']['mean']:.3f} | "
                f"{row['pymunk']['mean'] - row['kernel']['mean']:+.3f} | {row['apart']:+.1f} | {thin['apart']:+.1f} |"
            )
    return "\n".join(lines) + "\n"


def uncovered(data: dict[str, Any]) -> list[str]:
    """The shipped scenarios that neither a cell nor a skip of `data` names."""
    named = {path for row in data["cells"] for path in row["scenarios"]}
    named |= {item["scenario"] for item in data["skipped"]}
    return [path for path in shipped_scenarios() if path not in named]


def check(path: Path) -> int:
    """0 if the json at `path` covers every shipped scenario and both pages show its tables;
    1 after a line naming what is missing or stale. RunError if `path` holds no study."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise RunError(f"{path}: cannot be read as json ({error})") from None
    if not isinstance(data, dict) or not {"cells", "skipped"} <= data.keys():
        raise RunError(f"{path}: not the parity study's json (no cells and skipped)")
    missing = uncovered(data)
    if missing:
        print(f"{path}: does not cover {', '.join(missing)}; rerun the study")
        return 1
    for page, table in ((PAGE, parity_table(data)), (WORLD, departure_table(data))):
        if not page.is_file() or table not in page.read_text(encoding="utf-8"):
            print(f"{page.relative_to(REPOSITORY)}: its parity table is not the json's; regenerate it")
            return 1
    print(f"{path}: covers all {len(shipped_scenarios())} shipped scenarios")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("parity", __doc__)
    parser.add_argument(
        "--episodes",
        type=int,
        default=DEFAULT_EPISODES,
        metavar="N",
        help=f"episodes per engine and cell (default {DEFAULT_EPISODES}: 21 CPU minutes, 11 on 2 idle cores)",
    )
    parser.add_argument("--workers", type=int, default=2, help="worker processes, one cell each (default 2)")
    parser.add_argument("--out", type=Path, default=DATA, help="the json to write (default docs/results/data/)")
    parser.add_argument("--check", action="store_true", help="measure nothing: check the committed json and page")
    parser.add_argument(
        "--missing",
        action="store_true",
        help="measure only the cells of scenarios the json does not cover and best programs that changed",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study and write its json (or, with --check, check the committed one)."""
    args = build_parser().parse_args(argv)
    if args.check:
        return check(args.out)
    for option, value in (("--episodes", args.episodes), ("--workers", args.workers)):
        if value < 1:
            raise RunError(f"{option}: must be >= 1 (got {value})")
    check_writable(args.out)
    kept = json.loads(args.out.read_text(encoding="utf-8")) if args.missing and args.out.is_file() else None
    data = run_study(args.episodes, args.workers, kept)
    write_text_atomic(args.out, json.dumps(data, indent=1) + "\n")
    print(parity_table(data), end="")
    return 0


if __name__ == "__main__":  # until `python -m evolution.study parity` runs it
    try:
        raise SystemExit(main())
    except (RunError, OutputError) as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(2) from None
