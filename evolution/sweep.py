"""`python -m evolution.sweep SCENARIO --seeds 0-7`: one evolution per seed, and how they spread.

    python -m evolution.sweep scenarios/one_dog.yaml --seeds 0-7 --out sweeps/one_dog
    python -m evolution.sweep scenarios/three_dogs.yaml --seeds 0-3 --resume --out sweeps/three_dogs

Each seed's run goes to `DIR/seed-<s>/` through `evolution.evolve`: one after another on
this machine, side by side on a Dask cluster (`--dask`; each worker runs whole evolutions
and must see DIR). After each generation the run's best-of-generation program is noted,
so that at the end each seed's curve can be measured: every generation's best on
`CURVE_EPISODES` validation episodes. The folder gets `sweep.csv` and `sweep.json` (per
seed: the best's mean and SE over gp.final_episodes fresh episodes, the first generation
whose best beat simple-dog and the paper, wall and CPU seconds, size) and `sweep.png`.
Killed, `--resume` continues each unfinished run; a failed seed is reported and the others
kept.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import re
import statistics
import sys
import time
import traceback
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from matplotlib.figure import Figure

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.outputs.atomic import check_writable, prepare_folder, write_text_atomic
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from .cli import EXIT_INTERRUPTED, UserError, add_scenario_argument, run_command
from .gp.algorithm import State
from .gp.fitness import Backend, LocalBackend, validation_fitness
from .runs.figures import save_figure
from .runs.rundir import SUMMARY, holds_run
from .runs.runner import RunInterrupted, evolve
from .studies.experiments import PAPER_ONE_DOG, PAPER_THREE_DOGS

CURVE_EPISODES = 200
BESTS = "generation_bests.txt"  # in each run folder: the best program of every generation
CPU = "cpu_seconds.json"  # in each run folder: the CPU time the run has taken so far
COLUMNS = (
    "seed",
    "status",
    "mean",
    "sem",
    "episodes",
    "beat_simple_dog",
    "beat_paper",
    "wall_seconds",
    "cpu_seconds",
    "best_size",
    "best_program",
)


@dataclass
class SeedResult:
    """One seed's run, as sweep.csv and sweep.json hold it."""

    seed: int
    status: str  # ok, or failed: the error
    mean: float | None = None
    sem: float | None = None
    episodes: int | None = None
    beat_simple_dog: int | None = None  # first generation whose best beat simple-dog (None: never)
    beat_paper: int | None = None
    wall_seconds: float | None = None
    cpu_seconds: float | None = None
    best_size: int | None = None
    best_program: str | None = None
    curve: list[float] | None = None  # each generation's best on CURVE_EPISODES episodes


def parse_seeds(text: str) -> list[int]:
    """`0-7`, `0,2,5` or `3` as a list of seeds; UserError otherwise."""
    seeds: list[int] = []
    for part in text.split(","):
        match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not match or (match.group(2) and int(match.group(2)) < int(match.group(1))):
            raise UserError(f"--seeds: expected seeds like 0-7 or 0,2,5 (got {text!r})")
        seeds.extend(range(int(match.group(1)), int(match.group(2) or match.group(1)) + 1))
    if len(set(seeds)) != len(seeds):
        raise UserError(f"--seeds: a seed is named twice ({text!r})")
    return seeds


def paper_target(scenario: Scenario) -> float:
    """What the paper reports for an evolved controller with this many dogs."""
    return (PAPER_ONE_DOG if scenario.dogs.count == 1 else PAPER_THREE_DOGS)[0]


class _Notes:
    """A generation callback keeping a run's best-of-generation programs and CPU time on disk,
    so that a resumed run still knows them."""

    def __init__(self, run: Path) -> None:
        self.bests_path, self.cpu_path = run / BESTS, run / CPU
        self.bests = self.bests_path.read_text(encoding="utf-8").splitlines() if self.bests_path.exists() else []
        self.cpu = json.loads(self.cpu_path.read_text())["cpu_seconds"] if self.cpu_path.exists() else 0.0
        self.clock = time.process_time()

    def __call__(self, state: State) -> None:
        del self.bests[state.generation :]  # generations a killed run is about to redo
        self.bests.append(str(state.best))
        write_text_atomic(self.bests_path, "".join(f"{text}\n" for text in self.bests))
        self.save_cpu()

    def save_cpu(self) -> None:
        """Add the CPU time since the last note to the run's total."""
        now = time.process_time()
        self.cpu += now - self.clock
        self.clock = now
        write_text_atomic(self.cpu_path, json.dumps({"cpu_seconds": self.cpu}) + "\n")


def run_seed(scenario: Scenario, seed: int, out: Path, workers: int | None) -> SeedResult:
    """Evolve (or finish) the seed's run and measure its curve; the seed's result."""
    scenario = scenario.with_overrides(seed=seed)
    run = out / f"seed-{seed}"
    notes = _Notes(run)
    finished = (run / SUMMARY).is_file()  # re-finishing a run costs no CPU of the run's own
    result = evolve(scenario, run, workers=workers, resume=holds_run(run), on_generation=[notes])
    if not finished:
        notes.save_cpu()
    backend: Backend = LocalBackend(scenario, workers)
    programs = [program_from_text(text, scenario) for text in notes.bests]
    # A run evolved elsewhere (`evolution.run`) into the sweep's folder has no notes: no curve.
    curve = validation_fitness(backend, scenario, programs, CURVE_EPISODES, seed).tolist() if programs else []
    simple = validation_fitness(backend, scenario, [load_controller("simple-dog", scenario)], CURVE_EPISODES, seed)[0]
    fitness = result.fitness

    def first_above(level: float) -> int | None:
        return next((generation for generation, value in enumerate(curve) if value > level), None)

    return SeedResult(
        seed,
        "ok",
        fitness.mean,
        fitness.sem,
        fitness.episodes,
        first_above(simple),
        first_above(paper_target(scenario)),
        result.summary.seconds,
        notes.cpu,
        result.summary.best_size,
        result.best_text,
        curve,
    )


def write_outputs(out: Path, scenario: Scenario, results: list[SeedResult], simple_dog: float) -> str:
    """sweep.csv, sweep.json and sweep.png; the summary line."""
    rows = [asdict(result) for result in results]
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text_atomic(out / "sweep.csv", text.getvalue())
    ok = [result.mean for result in results if result.mean is not None]
    paper = paper_target(scenario)
    summary = {
        "scenario": scenario.name,
        "seeds": [result.seed for result in results],
        "median": statistics.median(ok) if ok else None,
        "minimum": min(ok) if ok else None,
        "maximum": max(ok) if ok else None,
        "simple_dog": simple_dog,
        "paper": paper,
        "beat_simple_dog": sum(value > simple_dog for value in ok),
        "beat_paper": sum(value >= paper for value in ok),
        "failed": [result.seed for result in results if result.status != "ok"],
    }
    write_text_atomic(out / "sweep.json", json.dumps({"summary": summary, "seeds": rows}, indent=1) + "\n")
    save_figure(sweep_figure(scenario, results, simple_dog, paper), out / "sweep.png")
    if not ok:
        return f"{scenario.name}: no seed finished"
    return (
        f"{scenario.name}, seeds {summary['seeds'][0]}-{summary['seeds'][-1]}: median {summary['median']:.3f}, "
        f"minimum {summary['minimum']:.3f}, maximum {summary['maximum']:.3f}; "
        f"{summary['beat_simple_dog']}/{len(ok)} beat simple-dog ({simple_dog:.3f}), "
        f"{summary['beat_paper']}/{len(ok)} reach the paper ({paper:.3f})"
    )


def sweep_figure(scenario: Scenario, results: list[SeedResult], simple_dog: float, paper: float) -> Figure:
    """Each seed's curve of the best (on CURVE_EPISODES episodes), and the final fitnesses
    as points beside the paper's and simple-dog's lines."""
    figure = Figure(figsize=(9, 4.5), dpi=100)
    curves, finals = figure.subplots(1, 2, gridspec_kw={"width_ratios": [3, 1]}, sharey=True)
    ok = [result for result in results if result.mean is not None]
    for place, result in enumerate(ok):
        (line,) = curves.plot(
            range(len(result.curve or [])), result.curve or [], linewidth=0.9, label=f"seed {result.seed}"
        )
        finals.errorbar([place], [result.mean], yerr=[result.sem], fmt="o", color=line.get_color())
    for axes in (curves, finals):
        axes.axhline(paper, color="black", linestyle="--", linewidth=0.8, label=f"paper {paper:.3f}")
        axes.axhline(simple_dog, color="grey", linestyle=":", linewidth=0.8, label=f"simple-dog {simple_dog:.3f}")
        axes.grid(alpha=0.3)
    curves.set(
        xlabel="generation",
        ylabel=f"best of generation ({CURVE_EPISODES} episodes)",
        ylim=(0, 1),
        title=f"{scenario.name}: {len(results)} seeds",
    )
    curves.legend(fontsize=7, ncol=2, loc="lower right")
    finals.set(
        xticks=range(len(ok)),
        xticklabels=[str(result.seed) for result in ok],
        xlabel="seed",
        xlim=(-0.5, max(len(ok), 1) - 0.5),
        title=f"final ({ok[0].episodes if ok else 0} episodes)",
    )
    figure.tight_layout()
    return figure


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.sweep", description="Evolve once per seed and report how the results spread."
    )
    add_scenario_argument(parser)
    parser.add_argument("--seeds", default="0-7", help="seeds, e.g. 0-7 or 0,2,5 (default 0-7)")
    parser.add_argument("--out", metavar="DIR", help="sweep folder (default: sweeps/<scenario-name>)")
    parser.add_argument("--generations", type=int, metavar="G", help="generations of every run")
    parser.add_argument("--population", type=int, metavar="P", help="population of every run")
    parser.add_argument("--workers", type=int, metavar="N", help="threads of the batch engine (default: all)")
    parser.add_argument("--dask", metavar="ADDRESS", help="run the seeds side by side on the Dask scheduler at ADDRESS")
    parser.add_argument("--resume", action="store_true", help="continue the sweep in --out")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the sweep; 0 if every seed finished, 1 if any failed."""
    args = build_parser().parse_args(argv)
    seeds = parse_seeds(args.seeds)
    overrides = {
        key: value
        for key, value in (("gp.generations", args.generations), ("gp.population", args.population))
        if value is not None
    }
    scenario = load_scenario(args.scenario)
    scenario = scenario.with_overrides(**overrides) if overrides else scenario
    out = Path(args.out) if args.out else Path("sweeps") / scenario.name
    check_writable(out, folder=True)
    started = (out / "sweep.json").exists() or any(holds_run(out / f"seed-{seed}") for seed in seeds)
    if started and not args.resume:
        raise UserError(f"--out: {out} already holds a sweep; continue it with --resume or choose another folder")
    prepare_folder(out)
    print(f"sweeping {scenario.name} over seeds {args.seeds} into {out}", flush=True)
    try:
        results = _run_all(scenario, seeds, out, args.workers, args.dask)
    except RunInterrupted:
        print(
            f"interrupted; continue with: python -m evolution.sweep {args.scenario} --seeds {args.seeds} "
            f"--out {out} --resume",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    backend = LocalBackend(scenario, args.workers)
    simple_dog = float(
        validation_fitness(
            backend, scenario, [load_controller("simple-dog", scenario)], scenario.gp.final_episodes, scenario.seed
        )[0]
    )
    print(write_outputs(out, scenario, results, simple_dog))
    return 0 if all(result.status == "ok" for result in results) else 1


def _run_all(
    scenario: Scenario, seeds: list[int], out: Path, workers: int | None, dask: str | None
) -> list[SeedResult]:
    if dask is None:
        results = []
        for seed in seeds:
            results.append(_guarded(scenario, seed, out, workers))
            result = results[-1]
            print(
                f"seed {seed}: "
                + (f"{result.mean:.3f} +- {result.sem:.3f}" if result.status == "ok" else result.status),
                flush=True,
            )
        return results
    from dask.distributed import Client

    if workers is not None:
        raise UserError("--workers: applies to this machine; a Dask cluster's size is its workers'")
    try:
        client = Client(dask, timeout="10s")
    except (OSError, TimeoutError) as error:
        raise UserError(f"cannot reach the Dask scheduler at {dask}: {error}") from None
    with client:
        futures = [client.submit(_guarded, scenario, seed, out.absolute(), None, pure=False) for seed in seeds]
        return client.gather(futures)


def _guarded(scenario: Scenario, seed: int, out: Path, workers: int | None) -> SeedResult:
    """run_seed, with a failure reported as the seed's result instead of ending the sweep."""
    try:
        return run_seed(scenario, seed, out, workers)
    except Exception as error:  # one seed's failure must not lose the others
        write_text_atomic(out / f"seed-{seed}.error.txt", traceback.format_exc())
        return SeedResult(seed, f"failed: {type(error).__name__}: {error}")


if __name__ == "__main__":
    run_command(main)
