"""`python -m evolution.paper`: every experiment of the paper, and a report beside its numbers.

    python -m evolution.paper --out paper-report          # the full reproduction
    python -m evolution.paper --quick --out paper-quick   # the same code path, small sizes

It composes the other commands: baselines through the engines, evolutions through
`evolution.run`, recordings through the recorder. Every finished experiment is stored in
`results.json` at once, so a failure of one keeps the others and `--resume` skips what
is done. The report (`REPORT.md`) and figures are rebuilt from `results.json` alone.
"""

from __future__ import annotations

import argparse
import json
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from shepherd_pymunk.atomic import write_text_atomic
from shepherd_pymunk.controllers import load_controller, program_from_text
from shepherd_pymunk.program import Program
from shepherd_pymunk.scenario import Scenario, dump_scenario, load_scenario
from shepherd_pymunk.simulate import run_episodes

from . import run as run_module
from .cli import UserError, run_command
from .paper_report import FOUR_FUNCTIONS, write_figures, write_report

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"
ADAPTABILITY = ("five_sheep", "hundred_sheep", "fast_sheep", "weak_clustering", "lower_half_spawn")
RESULTS = "results.json"
ONE_DOG_FEATURES = Scenario.model_fields["features"].default  # what simple-dog reads

# What the paper reports (mean +- standard error over 10,000 episodes; SPEC.md). Its
# numbers come from the authors' final runs, which used the four functions.
PAPER = {
    "rand-dog": (0.054, 0.001),
    "simple-dog": (0.640, 0.002),
    "one-dog evolved": (0.743, 0.003),
    "three-dog evolved": (0.780, 0.003),
    "one-dog evolved" + FOUR_FUNCTIONS: (0.743, 0.003),
    "three-dog evolved" + FOUR_FUNCTIONS: (0.780, 0.003),
}
# The controller the adaptability study runs: like the paper's, from a final-runs evolution.
ADAPTABILITY_CONTROLLER = "three-dog evolved" + FOUR_FUNCTIONS


@dataclass(frozen=True)
class Sizes:
    """How big each experiment is: the paper's, or --quick's."""

    episodes: int  # baselines, evolved controllers and adaptability, per measurement
    one_dog: tuple[int, int]  # population, generations
    three_dogs: tuple[int, int]
    split_generations: int
    validation_episodes: int | None  # choosing a run's best (None: the scenario's)


FULL = Sizes(episodes=10_000, one_dog=(250, 220), three_dogs=(250, 100), split_generations=10,
             validation_episodes=None)
QUICK = Sizes(episodes=300, one_dog=(30, 5), three_dogs=(20, 3), split_generations=2, validation_episodes=50)


class Results:
    """results.json: one entry per experiment, saved after each one."""

    def __init__(self, folder: Path, resume: bool) -> None:
        self.path = folder / RESULTS
        self.data: dict[str, Any] = {"experiments": {}}
        if resume and self.path.is_file():
            try:
                self.data = json.loads(self.path.read_text(encoding="utf-8"))
            except json.JSONDecodeError as error:
                raise UserError(f"{self.path}: not readable results ({error}); remove it or run without --resume")

    @property
    def experiments(self) -> dict[str, Any]:
        """Every experiment's entry by name."""
        return self.data["experiments"]

    def done(self, name: str) -> bool:
        """Whether `name` finished in an earlier run."""
        return self.experiments.get(name, {}).get("status") == "ok"

    def store(self, name: str, entry: dict[str, Any]) -> None:
        """Record one experiment and save the whole file."""
        self.experiments[name] = entry
        self.save()

    def save(self) -> None:
        """Write results.json atomically."""
        write_text_atomic(self.path, json.dumps(self.data, indent=1) + "\n")


def measure(scenario: Scenario, program: Program, episodes: int, seed: int) -> dict[str, Any]:
    """Mean +- SE of `program` over `episodes` fresh episodes from `seed`, with the wall time."""
    result = run_episodes(scenario, program, episodes, seed=seed)
    return {"mean": result.mean, "sem": result.sem, "episodes": episodes, "seed": seed,
            "seconds": result.seconds}


def one_dog_version(scenario: Scenario) -> Scenario:
    """The scenario with a single dog that sees only what simple-dog needs."""
    return scenario.with_overrides(**{"dogs.count": 1, "features": ONE_DOG_FEATURES})


def evolve(out: Path, scenario: Scenario, generations: int, seed: int) -> dict[str, Any]:
    """Run `python -m evolution.run` in-process on `scenario` (written into `out` as the
    file the run reads) and return its summary.json with the run's folder; a finished
    run is not repeated and an interrupted one is resumed."""
    run_dir = out / "runs" / f"{scenario.name}-seed{seed}-g{generations}"
    if not (run_dir / "summary.json").exists():
        if (run_dir / "checkpoint.pkl").exists():
            args = ["--resume", str(run_dir), "--quiet"]
        else:
            scenario_file = out / "scenarios" / f"{scenario.name}.yaml"
            write_text_atomic(scenario_file, dump_scenario(scenario))
            args = [str(scenario_file), "--out", str(run_dir), "--generations", str(generations),
                    "--seed", str(seed), "--quiet"]
        status = run_module.main(args)
        if status != 0:
            raise RuntimeError(f"evolution.run exited with status {status}")
    summary = json.loads((run_dir / "summary.json").read_text(encoding="utf-8"))
    return summary | {"run": str(run_dir)}


def _summary_entry(summary: dict[str, Any], seed: int) -> dict[str, Any]:
    fitness = summary["best_fitness"]
    return {"mean": fitness["mean"], "sem": fitness["sem"], "episodes": fitness["episodes"], "seed": seed,
            "seconds": summary["seconds"], "program": summary["best_program"]}


def _recording(run: Path, out: Path) -> str | None:
    best = run / "best.rrd"
    return str(best.relative_to(out)) if best.exists() else None


class Paper:
    """The experiments, in order; each stores its entry in the results."""

    def __init__(self, out: Path, sizes: Sizes, seed: int, results: Results) -> None:
        self.out, self.sizes, self.seed, self.results = out, sizes, seed, results
        self.one_dog = self._sized("one_dog", sizes.one_dog[0])
        self.three_dogs = self._sized("three_dogs", sizes.three_dogs[0])
        self.one_dog_four = self._sized("four_functions/one_dog", sizes.one_dog[0])
        self.three_dogs_four = self._sized("four_functions/three_dogs", sizes.three_dogs[0])

    def _sized(self, stem: str, population: int) -> Scenario:
        sizes = {"gp.population": population, "gp.final_episodes": self.sizes.episodes}
        if self.sizes.validation_episodes is not None:
            sizes["gp.validation_episodes"] = self.sizes.validation_episodes
        return load_scenario(SCENARIOS / f"{stem}.yaml").with_overrides(**sizes)

    def experiments(self) -> list[tuple[str, Callable[[], dict[str, Any]]]]:
        """(name, function) of every experiment, in the order they run."""
        steps: list[tuple[str, Callable[[], dict[str, Any]]]] = [
            ("rand-dog", lambda: self.baseline("rand-dog")),
            ("simple-dog", lambda: self.baseline("simple-dog")),
            ("one-dog evolved", lambda: self.evolved(self.one_dog, self.sizes.one_dog[1])),
            ("split-dog", self.split_dog),
            ("three-dog evolved", lambda: self.evolved(self.three_dogs, self.sizes.three_dogs[1])),
            ("one-dog evolved" + FOUR_FUNCTIONS, lambda: self.evolved(self.one_dog_four, self.sizes.one_dog[1])),
            ("three-dog evolved" + FOUR_FUNCTIONS,
             lambda: self.evolved(self.three_dogs_four, self.sizes.three_dogs[1])),
        ]
        for variant in ("reference", *ADAPTABILITY):
            steps.append((f"adaptability/{variant}", lambda variant=variant: self.adaptability(variant)))
        return steps

    def baseline(self, name: str) -> dict[str, Any]:
        """A baseline measured on the one-dog scenario."""
        entry = measure(self.one_dog, load_controller(name, self.one_dog), self.sizes.episodes, self.seed)
        return entry | {"program": name}

    def evolved(self, scenario: Scenario, generations: int) -> dict[str, Any]:
        """An evolution run and its best program's re-measure on fresh episodes."""
        summary = evolve(self.out, scenario, generations, self.seed)
        run = Path(summary["run"])
        return _summary_entry(summary, self.seed) | {
            "population": scenario.gp.population, "generations": generations,
            "run": str(run.relative_to(self.out)), "recording": _recording(run, self.out),
            "logbook": json.loads((run / "logbook.json").read_text(encoding="utf-8"))}

    def split_dog(self) -> dict[str, Any]:
        """The best program after the first generations of the same seeded one-dog run
        (the runs are deterministic, so these are that run's first generations)."""
        summary = evolve(self.out, self.one_dog, self.sizes.split_generations, self.seed)
        return _summary_entry(summary, self.seed) | {"generations": self.sizes.split_generations,
                                                     "recording": _recording(Path(summary["run"]), self.out)}

    def adaptability(self, variant: str) -> dict[str, Any]:
        """simple-dog (one dog) and the evolved three-dog controller (ADAPTABILITY_CONTROLLER)
        on one variant."""
        three = self.results.experiments.get(ADAPTABILITY_CONTROLLER, {})
        if three.get("status") != "ok":
            raise RuntimeError(f"needs the {ADAPTABILITY_CONTROLLER} evolution, which did not finish")
        scenario = self.three_dogs if variant == "reference" else load_scenario(
            SCENARIOS / "adaptability" / f"{variant}.yaml")
        started = time.perf_counter()
        evolved = measure(scenario, program_from_text(three["program"], scenario), self.sizes.episodes, self.seed)
        single = one_dog_version(scenario)
        simple = measure(single, load_controller("simple-dog", single), self.sizes.episodes, self.seed)
        return {"simple-dog": simple, "three-dog evolved": evolved, "controller": ADAPTABILITY_CONTROLLER,
                "seed": self.seed, "seconds": time.perf_counter() - started}

    def run(self) -> list[str]:
        """Run every experiment not done yet; the names of those that failed."""
        failed = []
        for name, experiment in self.experiments():
            if self.results.done(name):
                continue
            started = time.perf_counter()
            try:
                entry = experiment() | {"status": "ok"}
            except Exception as error:  # one experiment's failure must not lose the others
                entry = {"status": "failed", "error": f"{type(error).__name__}: {error}",
                         "traceback": traceback.format_exc(limit=5)}
                failed.append(name)
            entry.setdefault("seconds", time.perf_counter() - started)
            self.results.store(name, entry)
        return failed


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(prog="python -m evolution.paper",
                                     description="Reproduce the paper's experiments and write a report.")
    parser.add_argument("--out", default="paper-report", help="report folder (default: paper-report)")
    parser.add_argument("--quick", action="store_true",
                        help="small populations, few generations and episodes: the same code path in ~2 minutes")
    parser.add_argument("--seed", type=int, default=1, help="seed of every experiment (default 1)")
    parser.add_argument("--resume", action="store_true", help="keep finished experiments in --out and run the rest")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the reproduction; 0 if every experiment finished, 1 if any failed."""
    args = build_parser().parse_args(argv)
    if args.seed < 0:
        raise UserError(f"--seed: must be >= 0 (got {args.seed})")
    out = Path(args.out)
    results = Results(out, args.resume)
    if not args.resume and (out / RESULTS).exists():
        raise UserError(f"--out: {out} already holds a report; use --resume to continue it or choose another folder")
    stored = {key: results.data[key] for key in ("quick", "seed") if key in results.data}
    if stored and stored != {"quick": args.quick, "seed": args.seed}:
        raise UserError(f"--resume: the report in {out} was started with {stored}; resume it with the same "
                        "--seed and --quick")
    sizes = QUICK if args.quick else FULL
    results.data.update({"quick": args.quick, "seed": args.seed, "sizes": vars(sizes)})
    started = time.perf_counter()
    paper = Paper(out, sizes, args.seed, results)
    print(f"reproducing the paper{' (quick)' if args.quick else ''} into {out}")
    failed = paper.run()
    results.data["seconds"] = results.data.get("seconds", 0.0) + time.perf_counter() - started
    results.data["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
    results.save()
    write_figures(out, results.data, paper.one_dog)
    write_report(out, results.data, PAPER)
    print(f"report: {out / 'REPORT.md'}")
    if failed:
        print(f"failed: {', '.join(failed)} (see REPORT.md; rerun with --resume)")
        return 1
    return 0


if __name__ == "__main__":
    run_command(main)
