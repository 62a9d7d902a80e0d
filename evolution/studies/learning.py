"""Evolution against learning at equal compute (docs/results/learning.md): the shipped GP
search and PPO (captured reward, shaped reward, shaped with simple-dog's warm start), three
seeds each, best-so-far fitness against the CPU and wall seconds of training.

    python -m evolution.study learning run one_dog --out study     # trains, into study/one_dog/
    python -m evolution.study learning measure one_dog --out study # measures, writes the results
    python -m evolution.study learning measure one_dog --check     # what measure would write

`run` trains every method on every seed that no other `run` has claimed, one run after
another, each in its own process on one thread (start one `run` per core): the GP
search through `python -m evolution.sweep`, PPO through `python -m evolution.train_ppo --checkpoints`.
`measure` takes every run's points (each generation's best program; each PPO checkpoint),
scores each on VALIDATION_EPISODES episodes of VALIDATION_SEED, and at CPU budgets of 15,
30, 60, ... seconds and at the run's end hands in the best so far by that score, as a run
stopped there would. Each handed-in controller is measured on the 10,000 episodes
`evolution.evaluate` uses (the scenario's seed), beside simple-dog and Strömbom. A run's
measurement is kept in its folder (`best_so_far.json`); start one `measure` per core, then
one more to write the results. It writes `<world>.json` (every point) and `<world>.png` into
docs/results/learning/ (--results) and prints the Markdown table of the page. With --check it
trains, measures and writes nothing: it reads the committed <world>.json and says the rows a
measure would write (RunError if one of the world's methods or seeds is missing from it).
Needs the rl extra (the PPO policies are read through shepherd_pymunk.learning).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import NullFormatter

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.episodes import EpisodeResults
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.learning.policy import load_policy
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.pictures.png import save_png
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from ..runs.errors import RunError
from .command import study_parser
from .experiments import MEASURED_ONE_DOG, MEASURED_THREE_DOGS, REPOSITORY

ROOT = REPOSITORY
SEEDS = (0, 1, 2)
#: The episodes that choose a run's best so far: neither the evaluation's (the scenario's
#: seed 0) nor any training run's (GP: the run's seed; PPO: shepherd_pymunk.learning.training's TRAINING_SEED + seed).
VALIDATION_SEED, VALIDATION_EPISODES = 7_919, 200
EVALUATION_EPISODES = 10_000
#: Every run on one thread, so that CPU seconds and wall seconds tell the same story.
ONE_THREAD = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1"}
FIRST_BUDGET = 15.0  # CPU seconds: a run is measured at 15, 30, 60, ... and at its end
TABLE_BUDGETS = tuple(FIRST_BUDGET * 2**k for k in range(1, 6))  # the table's columns: 30 to 480
MEASURED, CLAIM = "best_so_far.json", "best_so_far.claim"  # in each run's folder


@dataclass(frozen=True)
class Method:
    """One way to train a dog: its label, the scenario it trains on and its arguments."""

    label: str
    folder: str
    scenario: str
    arguments: tuple[str, ...]
    colour: str

    @property
    def evolved(self) -> bool:
        """Whether it is the GP search (else PPO)."""
        return self.folder == "gp"


@dataclass(frozen=True)
class World:
    """A world of the study: the scenario its measurements run on, and its methods."""

    scenario: str
    methods: tuple[Method, ...]


def _ppo(reward: str, warm: bool, scenario: str, colour: str) -> Method:
    label = f"PPO, {reward} reward" + (", simple-dog's warm start" if warm else "")
    folder = f"ppo-{reward}" + ("-warm" if warm else "")
    arguments = ("--reward", reward, "--minutes", "20") + (("--warm-start", "simple-dog") if warm else ())
    return Method(label, folder, scenario, arguments, colour)


def _world(name: str, searched: str, label: str) -> World:
    """The study of the paper's world `name`: GP with the search `searched` (a file under
    scenarios/, named `label`) at its budget, PPO on the paper's features (where simple-dog's
    clone herds)."""
    paper, shipped = f"scenarios/paper/{name}.yaml", f"scenarios/{searched}"
    search = load_scenario(ROOT / shipped).gp
    budget = f"{'up to ' if search.stop_after else ''}{search.generations} generations"
    gp = Method(f"GP, {label} (`{searched}`, {budget})", "gp", shipped, (), "tab:blue")
    ppo = (
        _ppo("captured", False, paper, "tab:grey"),
        _ppo("shaped", False, paper, "tab:orange"),
        _ppo("shaped", True, paper, "tab:red"),
    )
    return World(paper, (gp, *ppo))


#: The searches the committed results were measured with (scenarios/one_dog.yaml and
#: three_dogs.yaml then; they have since changed): a rerun runs what the page reports.
WORLDS = {
    "one_dog": _world("one_dog", MEASURED_ONE_DOG, "relative features"),
    "three_dogs": _world("three_dogs", MEASURED_THREE_DOGS, "relative rank"),
}


def run_folder(out: Path, world: str, method: Method, seed: int) -> Path:
    """Where one run of `method` on `seed` keeps its points: a GP run in a sweep folder of its
    own (`gp/seed-<s>/seed-<s>`, so that the seeds can run side by side)."""
    folder = out / world / method.folder / f"seed-{seed}"
    return folder / f"seed-{seed}" if method.evolved else folder


def finished(folder: Path, method: Method) -> bool:
    """Whether the run in `folder` ended (a GP run's summary, a PPO run's policy)."""
    return (folder / ("summary.json" if method.evolved else "policy.zip")).exists()


def command(folder: Path, method: Method, seed: int) -> list[str]:
    """The command that trains one run into `folder`."""
    if method.evolved:
        sweep = ["-m", "evolution.sweep", method.scenario, "--seeds", str(seed), "--workers", "1"]
        return [sys.executable, *sweep, "--out", str(folder.parent)]
    outputs = ["--checkpoints", str(folder), "--out", str(folder / "policy.zip")]
    training = ["-m", "evolution.train_ppo", method.scenario, "--seed", str(seed), *method.arguments]
    return [sys.executable, *training, *outputs, "--episodes", str(VALIDATION_EPISODES)]


def train_all(out: Path, world: str) -> None:
    """Train every method on every seed that no process has claimed, seed by seed, so that
    the methods share the machine's hours alike. A run is claimed by creating its log
    (`<method>/seed-<s>.log`), so that several of these processes can share the work, one per
    core; delete the log of a run that was killed to train it again."""
    environment = {**os.environ, **ONE_THREAD, "PYTHONPATH": str(ROOT)}
    for seed in SEEDS:
        for method in WORLDS[world].methods:
            folder = run_folder(out, world, method, seed)
            folder.parent.mkdir(parents=True, exist_ok=True)
            try:
                output = (folder.parent / f"seed-{seed}.log").open("x", encoding="utf-8")
            except FileExistsError:
                continue
            print(f"{world}: {method.label}, seed {seed}", flush=True)
            with output:
                subprocess.run(command(folder, method, seed), cwd=ROOT, env=environment, stdout=output, check=True)


@dataclass(frozen=True)
class Point:
    """A controller a run had when its training clocks read `cpu` and `wall` seconds."""

    cpu: float
    wall: float
    label: str  # "generation 12", "steps 250000"
    measure: Callable[[int, int], EpisodeResults]  # (episodes, seed) -> results


def gp_points(folder: Path, scenario: Scenario) -> list[Point]:
    """Each generation's best program of a GP run, at the run's clocks when it ended."""
    programs = (folder / "generation_bests.txt").read_text(encoding="utf-8").splitlines()
    clocks = json.loads((folder / "cpu_seconds.json").read_text())["generations"]
    points = []
    for generation, (text, (wall, cpu)) in enumerate(zip(programs, clocks, strict=True)):
        program = program_from_text(text, scenario)
        points.append(
            Point(cpu, wall, f"generation {generation}", lambda n, s, p=program: run_episodes(scenario, p, n, seed=s))
        )
    return points


def ppo_points(folder: Path, scenario: Scenario) -> list[Point]:
    """Each checkpoint of a PPO run (the clone first, with a warm start)."""
    points = []
    for entry in json.loads((folder / "checkpoints.json").read_text()):
        policy = load_policy(folder / entry["file"], scenario)
        points.append(
            Point(
                entry["cpu_seconds"],
                entry["wall_seconds"],
                f"steps {entry['steps']}",
                lambda n, s, p=policy: run_episodes(scenario, p, n, s),
            )
        )
    return points


def budget_grid(points: list[Point]) -> list[int]:
    """The indices of the points a run is measured at: the last point reached by each CPU
    budget of FIRST_BUDGET seconds doubled again and again, and the run's last point."""
    chosen, budget = [], FIRST_BUDGET
    while budget < points[-1].cpu:
        reached = [index for index, point in enumerate(points) if point.cpu <= budget]
        if reached and reached[-1] not in chosen:
            chosen.append(reached[-1])
        budget *= 2
    return [*chosen, len(points) - 1] if len(points) - 1 not in chosen else chosen


def best_so_far(points: list[Point], evaluation_seed: int) -> list[dict[str, Any]]:
    """At each point of the budget grid, the controller with the best validation score so
    far, and its measurement on the evaluation episodes (each handed-in controller measured
    once)."""
    scores = [point.measure(VALIDATION_EPISODES, VALIDATION_SEED).mean for point in points]
    measured: dict[int, EpisodeResults] = {}
    rows = []
    for index in budget_grid(points):
        best = max(range(index + 1), key=lambda i: (scores[i], -i))  # the first of equals
        if best not in measured:
            measured[best] = points[best].measure(EVALUATION_EPISODES, evaluation_seed)
        result, point = measured[best], points[index]
        rows.append(
            {
                "cpu_seconds": point.cpu,
                "wall_seconds": point.wall,
                "point": point.label,
                "validation": scores[best],
                "handed_in": points[best].label,
                "mean": result.mean,
                "sem": result.sem,
            }
        )
    return rows


def measure_run(folder: Path, method: Method, own: Scenario, evaluation_seed: int) -> list[dict[str, Any]] | None:
    """A finished run's best-so-far rows, kept in its folder (MEASURED) once computed; None
    while another `measure` computes them (it claims a run by creating CLAIM)."""
    kept = folder / MEASURED
    if not kept.exists():
        try:
            (folder / CLAIM).open("x").close()
        except FileExistsError:
            return None
        points = gp_points(folder, own) if method.evolved else ppo_points(folder, own)
        write_text_atomic(kept, json.dumps(best_so_far(points, evaluation_seed), indent=1) + "\n")
    return json.loads(kept.read_text())


def measure_world(out: Path, world: str) -> tuple[dict[str, Any], int]:
    """Every run's best-so-far curve, and the baselines, on the world's episodes; and how many
    runs another `measure` is still measuring. RunError if a run has not finished."""
    scenario = load_scenario(ROOT / WORLDS[world].scenario)
    results: dict[str, Any] = {"scenario": scenario.name, "episodes": EVALUATION_EPISODES, "methods": {}}
    pending = 0
    for method in WORLDS[world].methods:
        own = load_scenario(ROOT / method.scenario)
        runs = {}
        for seed in SEEDS:
            folder = run_folder(out, world, method, seed)
            if not finished(folder, method):  # a seed left out would shrink the table's row unnoticed
                raise RunError(f"{folder}: {method.label}, seed {seed} has not finished: train it with `run` first")
            rows = measure_run(folder, method, own, scenario.seed)
            pending += rows is None
            if rows is not None:
                runs[str(seed)] = rows
        results["methods"][method.label] = {"colour": method.colour, "runs": runs}
    for name in ("simple-dog", "strombom"):
        baseline = run_episodes(scenario, load_controller(name, scenario), EVALUATION_EPISODES)
        results[name] = {"mean": baseline.mean, "sem": baseline.sem}
    return results, pending


def at_budget(rows: list[dict[str, Any]], cpu: float) -> float | None:
    """A run's handed-in fitness at `cpu` CPU seconds (None: it had nothing by then)."""
    reached = [row["mean"] for row in rows if row["cpu_seconds"] <= cpu]
    return reached[-1] if reached else None


def table(results: dict[str, Any]) -> str:
    """The page's table: per method, the median (range) over seeds of the handed-in fitness at
    TABLE_BUDGETS CPU seconds, and at each run's end."""
    header = "| method | seeds | " + " | ".join(f"at {b:.0f} CPU s" for b in TABLE_BUDGETS) + " | at its end (CPU s) |"
    lines = [header, "|" + " --- |" * (len(TABLE_BUDGETS) + 3)]
    for label, method in results["methods"].items():
        runs = list(method["runs"].values())
        cells = [_spread([at_budget(rows, budget) for rows in runs]) for budget in TABLE_BUDGETS]
        ends = _spread([rows[-1]["mean"] for rows in runs])
        seconds = "-".join(f"{value:.0f}" for value in _range([rows[-1]["cpu_seconds"] for rows in runs]))
        lines.append(f"| {label} | {len(runs)} | " + " | ".join(cells) + f" | {ends} ({seconds}) |")
    for name in ("simple-dog", "strombom"):
        cells = [f"{results[name]['mean']:.3f}"] * len(TABLE_BUDGETS)
        lines.append(f"| {name} (no training) | | " + " | ".join(cells) + " | |")
    return "\n".join(lines) + "\n"


def _range(values: list[float]) -> tuple[float, float]:
    return (min(values), max(values)) if values else (0.0, 0.0)


def _spread(values: list[float | None]) -> str:
    """Median (range) of the runs that had a controller; how many had none."""
    present = [value for value in values if value is not None]
    missing = len(values) - len(present)
    if not present:
        return "none yet"
    low, high = _range(present)
    text = f"{float(np.median(present)):.3f} ({low:.3f}-{high:.3f})"
    return text + (f", {missing} none yet" if missing else "")


def figure(results: dict[str, Any], path: Path, title: str) -> None:
    """Best-so-far fitness against CPU seconds and wall seconds, a line per run."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for clock, ax in zip(("cpu_seconds", "wall_seconds"), axes, strict=True):
        for label, method in results["methods"].items():
            for index, rows in enumerate(method["runs"].values()):
                ax.step(
                    [row[clock] for row in rows],
                    [row["mean"] for row in rows],
                    where="post",
                    color=method["colour"],
                    linewidth=1.0,
                    label=label if index == 0 else None,
                )
        for name, style in (("simple-dog", ":"), ("strombom", "--")):
            ax.axhline(results[name]["mean"], color="black", linestyle=style, linewidth=0.8, label=name)
        ax.set(xscale="log", xlabel=clock.replace("_", " ") + " of training (log)")
        ax.xaxis.set_minor_formatter(NullFormatter())  # a range under a decade labels its minor ticks
    axes[0].set(ylabel=f"captured fraction, best so far ({EVALUATION_EPISODES:,} episodes)", ylim=(0, 1))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=3, fontsize=8)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    save_png(fig, path, 110)
    plt.close(fig)


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("learning", __doc__)
    parser.add_argument("action", choices=("run", "measure"), help="train the runs, or measure them")
    parser.add_argument("world", choices=sorted(WORLDS), help="the paper's world")
    parser.add_argument("--out", type=Path, default=Path("learning-study"), help="the runs' folder")
    parser.add_argument(
        "--results", type=Path, default=ROOT / "docs" / "results" / "learning", help="where <world>.json goes"
    )
    parser.add_argument("--check", action="store_true", help="with measure: only say what it would write")
    return parser


def check(path: Path, world: str) -> str:
    """The table `measure` wrote into `path` (a committed <world>.json); RunError if it lacks a
    method or seed of WORLDS[world], or is of another scenario."""
    try:
        results = json.loads(path.read_text(encoding="utf-8"))
        methods, scenario = results["methods"], results["scenario"]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise RunError(f"{path}: not the results of a measure ({error})") from None
    expected = load_scenario(ROOT / WORLDS[world].scenario).name
    if scenario != expected:
        raise RunError(f"{path}: measured on {scenario}, not {expected}")
    for method in WORLDS[world].methods:
        runs = methods.get(method.label, {}).get("runs", {})
        missing = [seed for seed in SEEDS if str(seed) not in runs]
        if missing:
            raise RunError(f"{path}: {method.label}: no run of seed(s) {', '.join(map(str, missing))}")
    return table(results)


def main(argv: Sequence[str] | None = None) -> int:
    """`run` or `measure` one world of the study."""
    args = build_parser().parse_args(argv)
    if args.check:
        if args.action != "measure":
            raise RunError("--check: checks what `measure` writes; `run` trains")
        print(check(args.results / f"{args.world}.json", args.world), end="")
        return 0
    if args.action == "run":
        train_all(args.out, args.world)
        return 0
    results, pending = measure_world(args.out, args.world)
    if pending:
        print(f"{pending} runs are being measured by another process: run measure again when it ends")
        return 0
    args.results.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.results / f"{args.world}.json", json.dumps(results, indent=1) + "\n")
    figure(results, args.results / f"{args.world}.png", f"{results['scenario']}: evolution against learning")
    print(table(results), end="")
    return 0
