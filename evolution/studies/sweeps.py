"""A seed sweep: one evolution per seed, and how the results spread (`python -m evolution.sweep`).

Each seed's run goes to `DIR/seed-<s>/` through `evolution.evolve`: one after another on
this machine, side by side on a Dask cluster (`dask=ADDRESS`; each worker runs whole
evolutions and must see DIR). After each generation the run's best-of-generation program
is noted, so that at the end each seed's curve can be measured: every generation's best on
`CURVE_EPISODES` validation episodes. The folder gets `sweep.csv` and `sweep.json` (per
seed: the best's mean and SE over gp.final_episodes fresh episodes; the first generation
whose best beat simple-dog, the paper and Strömbom, and the run's wall and CPU seconds when it
ended, the time to quality; wall and CPU seconds in all, size; the versions of what ran it)
and `sweep.png`. Killed, `resume=True` continues each unfinished run; a failed seed
is reported and the others kept (attempts.py).
"""

from __future__ import annotations

import csv
import io
import json
import statistics
import time
from contextlib import ExitStack, suppress
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from matplotlib.figure import Figure

from shepherd_pymunk.controllers.kinds import Controller
from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.outputs.atomic import check_writable, prepare_folder, write_text_atomic
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.algorithm import State
from ..gp.fitness import Backend, LocalBackend, validation_fitness
from ..runs.cluster import connect
from ..runs.errors import RunError
from ..runs.figures import save_figure
from ..runs.rundir import SUMMARY, differing_settings, holds_run, read_scenario
from ..runs.runner import evolve
from ..runs.versions import versions
from .attempts import Failure, attempt
from .experiments import PAPER_ONE_DOG, PAPER_THREE_DOGS

if TYPE_CHECKING:
    from distributed import Client
    from matplotlib.axes import Axes

CURVE_EPISODES = 200
BESTS = "generation_bests.txt"  # in each run folder: the best program of every generation
CPU = "cpu_seconds.json"  # in each run folder: the CPU and wall time the run has taken, in all and by generation
#: The levels a seed's curve is timed against: simple-dog, the paper's evolved number, Strömbom.
TARGETS = ("simple_dog", "paper", "strombom")
COLUMNS = (
    "seed",
    "status",
    "mean",
    "sem",
    "episodes",
    *(f"beat_{target}" for target in TARGETS),
    *(f"{clock}_to_{target}" for target in TARGETS for clock in ("wall", "cpu")),
    "generations",
    "wall_seconds",
    "cpu_seconds",
    "best_size",
    "best_program",
    "readable_mean",
    "readable_sem",
    "readable_size",
    "readable_lines",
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
    beat_strombom: int | None = None
    # The run's wall and CPU seconds when that generation ended (None: never beaten).
    wall_to_simple_dog: float | None = None
    cpu_to_simple_dog: float | None = None
    wall_to_paper: float | None = None
    cpu_to_paper: float | None = None
    wall_to_strombom: float | None = None
    cpu_to_strombom: float | None = None
    generations: int | None = None  # evaluated: fewer than gp.generations when the run stopped early
    wall_seconds: float | None = None
    cpu_seconds: float | None = None
    best_size: int | None = None
    best_program: str | None = None
    # With gp.readable: the run's readable dog (readable.txt), measured on the best's final episodes.
    readable_mean: float | None = None
    readable_sem: float | None = None
    readable_size: int | None = None
    readable_lines: int | None = None
    curve: list[float] | None = None  # each generation's best on CURVE_EPISODES episodes
    curve_cpu: list[float] | None = None  # the run's CPU seconds when each generation ended


def paper_target(scenario: Scenario) -> float:
    """What the paper reports for an evolved controller with this many dogs."""
    return (PAPER_ONE_DOG if scenario.dogs.count == 1 else PAPER_THREE_DOGS)[0]


class _Notes:
    """A generation callback keeping on disk a run's best-of-generation programs, its CPU and
    wall time, and both times at the end of each generation, so that a resumed run still
    knows them (a resumed run's clocks go on from where they stopped)."""

    def __init__(self, run: Path) -> None:
        self.bests_path, self.cpu_path = run / BESTS, run / CPU
        self.bests = self.bests_path.read_text(encoding="utf-8").splitlines() if self.bests_path.exists() else []
        saved = json.loads(self.cpu_path.read_text()) if self.cpu_path.exists() else {}
        self.cpu, self.wall = saved.get("cpu_seconds", 0.0), saved.get("wall_seconds", 0.0)
        self.generations: list[list[float]] = saved.get("generations", [])  # [wall, cpu] at each end
        self.clock, self.wall_clock = time.process_time(), time.perf_counter()

    def __call__(self, state: State) -> None:
        del self.bests[state.generation :]  # generations a killed run is about to redo
        del self.generations[state.generation :]
        self.bests.append(str(state.best))
        write_text_atomic(self.bests_path, "".join(f"{text}\n" for text in self.bests))
        self.save_cpu()
        self.generations.append([self.wall, self.cpu])
        self._write()

    def save_cpu(self) -> None:
        """Add the CPU and wall time since the last note to the run's totals."""
        now, wall_now = time.process_time(), time.perf_counter()
        self.cpu += now - self.clock
        self.wall += wall_now - self.wall_clock
        self.clock, self.wall_clock = now, wall_now
        self._write()

    def _write(self) -> None:
        data = {"cpu_seconds": self.cpu, "wall_seconds": self.wall, "generations": self.generations}
        write_text_atomic(self.cpu_path, json.dumps(data) + "\n")

    def time_at(self, generation: int | None) -> tuple[float | None, float | None]:
        """The run's wall and CPU seconds when `generation` ended (None, None: no such generation)."""
        if generation is None or generation >= len(self.generations):
            return None, None
        wall, cpu = self.generations[generation]
        return wall, cpu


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
    simple, strombom = baseline_fitness(backend, scenario, CURVE_EPISODES, seed)
    levels = {"simple_dog": simple, "paper": paper_target(scenario), "strombom": strombom}
    firsts = {
        target: None if level is None else next((g for g, value in enumerate(curve) if value > level), None)
        for target, level in levels.items()
    }
    times = {}
    for target, generation in firsts.items():
        times[f"wall_to_{target}"], times[f"cpu_to_{target}"] = notes.time_at(generation)
    fitness = result.fitness
    readable = result.summary.readable
    return SeedResult(
        seed,
        "ok",
        fitness.mean,
        fitness.sem,
        fitness.episodes,
        **{f"beat_{target}": generation for target, generation in firsts.items()},
        **times,
        generations=result.summary.generations,
        wall_seconds=result.summary.seconds,
        cpu_seconds=notes.cpu,
        best_size=result.summary.best_size,
        best_program=result.best_text,
        readable_mean=None if readable is None else readable.fitness.mean,
        readable_sem=None if readable is None else readable.fitness.sem,
        readable_size=None if readable is None else readable.size,
        readable_lines=None if readable is None else readable.lines,
        curve=curve,
        curve_cpu=[cpu for _, cpu in notes.generations] if len(notes.generations) == len(curve) else None,
    )


def baseline_fitness(backend: Backend, scenario: Scenario, episodes: int, seed: int) -> tuple[float | None, ...]:
    """simple-dog's and Strömbom's fitness on `episodes` validation episodes of `seed`; None
    for a baseline the scenario does not take (simple-dog and pen.placements)."""
    names = ("simple-dog", "strombom")
    taken: dict[str, Controller] = {}
    for name in names:
        with suppress(ProgramError):  # a baseline the scenario refuses has no level
            taken[name] = load_controller(name, scenario)
    values = validation_fitness(backend, scenario, list(taken.values()), episodes, seed) if taken else []
    measured = dict(zip(taken, (float(value) for value in values), strict=True))
    return tuple(measured.get(name) for name in names)


def _median_or_none(values: list[float | None]) -> float | None:
    reached = [value for value in values if value is not None]
    return statistics.median(reached) if reached else None


def write_outputs(
    out: Path, scenario: Scenario, results: list[SeedResult], simple_dog: float | None, strombom: float | None = None
) -> str:
    """sweep.csv, sweep.json and sweep.png; the summary line. `simple_dog` and `strombom` are
    the baselines' fitness on the final episodes (None: the scenario does not take it)."""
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
        "beat_simple_dog": None if simple_dog is None else sum(value > simple_dog for value in ok),
        "beat_paper": sum(value >= paper for value in ok),
        "strombom": strombom,
        "beat_strombom": None if strombom is None else sum(value >= strombom for value in ok),
        # Time to quality: the median over the seeds whose curve got there of the run's wall and
        # CPU seconds when its best first beat each level (simple-dog, the paper, Strömbom).
        "time_to": {
            target: {
                "seeds": sum(getattr(result, f"beat_{target}") is not None for result in results),
                "wall_seconds": _median_or_none([getattr(result, f"wall_to_{target}") for result in results]),
                "cpu_seconds": _median_or_none([getattr(result, f"cpu_to_{target}") for result in results]),
            }
            for target in TARGETS
        },
        "failed": [result.seed for result in results if result.status != "ok"],
    }
    data = {"summary": summary, "versions": versions(), "seeds": rows}
    write_text_atomic(out / "sweep.json", json.dumps(data, indent=1) + "\n")
    save_figure(sweep_figure(scenario, results, simple_dog, paper, strombom), out / "sweep.png")
    if not ok:
        return f"{scenario.name}: no seed finished"
    return (
        f"{scenario.name}, seeds {summary['seeds'][0]}-{summary['seeds'][-1]}: median {summary['median']:.3f}, "
        f"minimum {summary['minimum']:.3f}, maximum {summary['maximum']:.3f}; "
        + ("" if simple_dog is None else f"{summary['beat_simple_dog']}/{len(ok)} beat simple-dog ({simple_dog:.3f}), ")
        + f"{summary['beat_paper']}/{len(ok)} reach the paper ({paper:.3f})"
        + ("" if strombom is None else f", {summary['beat_strombom']}/{len(ok)} reach Strömbom ({strombom:.3f})")
    )


def reference_lines(axes: Axes, paper: float, simple_dog: float | None, strombom: float | None) -> None:
    """The paper's, simple-dog's and (where known) Strömbom's fitness as labelled horizontal lines."""
    axes.axhline(paper, color="black", linestyle="--", linewidth=0.8, label=f"paper {paper:.3f}")
    if simple_dog is not None:
        axes.axhline(simple_dog, color="grey", linestyle=":", linewidth=0.8, label=f"simple-dog {simple_dog:.3f}")
    if strombom is not None:
        axes.axhline(strombom, color="tab:red", linestyle="-.", linewidth=0.8, label=f"Strömbom {strombom:.3f}")


def sweep_figure(
    scenario: Scenario,
    results: list[SeedResult],
    simple_dog: float | None,
    paper: float,
    strombom: float | None = None,
) -> Figure:
    """Each seed's curve of the best (on CURVE_EPISODES episodes) by generation and by the
    run's CPU seconds, and the final fitnesses as points, beside the paper's, simple-dog's
    and Strömbom's lines."""
    figure = Figure(figsize=(13, 4.5), dpi=100)
    curves, timed, finals = figure.subplots(1, 3, gridspec_kw={"width_ratios": [3, 3, 1]}, sharey=True)
    ok = [result for result in results if result.mean is not None]
    for place, result in enumerate(ok):
        (line,) = curves.plot(
            range(len(result.curve or [])), result.curve or [], linewidth=0.9, label=f"seed {result.seed}"
        )
        if result.curve_cpu:
            timed.plot(result.curve_cpu, result.curve or [], linewidth=0.9, color=line.get_color())
        finals.errorbar([place], [result.mean], yerr=[result.sem], fmt="o", color=line.get_color())
    timed.set(xlabel="the run's CPU seconds", title="time to quality")
    for axes in (curves, timed, finals):
        reference_lines(axes, paper, simple_dog, strombom)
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


@dataclass(frozen=True)
class SweepOutcome:
    """A finished sweep: each seed's result, simple-dog's fitness and the summary line."""

    results: list[SeedResult]
    simple_dog: float | None
    line: str

    @property
    def failed(self) -> list[int]:
        """The seeds whose run failed."""
        return [result.seed for result in self.results if result.status != "ok"]


def run_sweep(
    scenario: Scenario,
    seeds: list[int],
    out: Path,
    *,
    workers: int | None = None,
    dask: str | None = None,
    resume: bool = False,
) -> SweepOutcome:
    """Evolve `scenario` once per seed into `out` (here, or on the Dask scheduler at `dask`),
    then write sweep.csv, sweep.json and sweep.png. RunError for a folder that already holds
    a sweep unless `resume`, or for a coevolution scenario (not swept yet: run each seed with
    `evolution.run --seed`); RunInterrupted on Ctrl-C, after saving what the runs had."""
    if scenario.coevolution is not None:
        raise RunError(
            f"{scenario.name}: a coevolution scenario is not swept yet; run each seed with "
            "python -m evolution.run SCENARIO --seed S"
        )
    check_writable(out, folder=True)
    started = (out / "sweep.json").exists() or any(holds_run(out / f"seed-{seed}") for seed in seeds)
    if started and not resume:
        raise RunError(f"--out: {out} already holds a sweep; continue it with --resume or choose another folder")
    if resume:
        _check_same_scenario(out, scenario)
    with ExitStack() as cleanup:
        client = cleanup.enter_context(connect(dask, workers)) if dask is not None else None
        prepare_folder(out)
        print(f"sweeping {scenario.name} over seeds {_seeds_text(seeds)} into {out}", flush=True)
        results = _run_all(scenario, seeds, out, workers, client)
    backend = LocalBackend(scenario, workers)
    simple_dog, strombom = baseline_fitness(backend, scenario, scenario.gp.final_episodes, scenario.seed)
    return SweepOutcome(results, simple_dog, write_outputs(out, scenario, results, simple_dog, strombom))


def _check_same_scenario(out: Path, scenario: Scenario) -> None:
    """Refuse, before anything is written, to resume the sweep in `out` with another scenario
    than the one its runs recorded (but for their seeds and RESUMABLE_CHANGES)."""
    for run in sorted(out.glob("seed-*")):
        if holds_run(run):
            recorded = read_scenario(run)
            differing = differing_settings(scenario.with_overrides(seed=recorded.seed), recorded)
            if differing:
                raise RunError(
                    f"--resume: {run} runs another scenario (it differs in {', '.join(differing)}); "
                    "resume the sweep with its own scenario, or choose another folder"
                )


def _seeds_text(seeds: list[int]) -> str:
    return f"{seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else ",".join(map(str, seeds))


def _run_all(
    scenario: Scenario, seeds: list[int], out: Path, workers: int | None, client: Client | None
) -> list[SeedResult]:
    if client is not None:
        futures = [client.submit(_guarded, scenario, seed, out.absolute(), None, pure=False) for seed in seeds]
        return client.gather(futures)
    results = []
    for seed in seeds:
        results.append(_guarded(scenario, seed, out, workers))
        result = results[-1]
        print(
            f"seed {seed}: " + (f"{result.mean:.3f} +- {result.sem:.3f}" if result.status == "ok" else result.status),
            flush=True,
        )
    return results


def _guarded(scenario: Scenario, seed: int, out: Path, workers: int | None) -> SeedResult:
    """run_seed, with a failure reported as the seed's result instead of ending the sweep."""
    result = attempt(lambda: run_seed(scenario, seed, out, workers))
    if isinstance(result, Failure):
        write_text_atomic(out / f"seed-{seed}.error.txt", result.traceback)
        return SeedResult(seed, f"failed: {result.error}")
    return result
