"""One evolution run, start to finish, as a function: `evolve(scenario, out)`.

`python -m evolution.run` and `python -m evolution.paper` both call `evolve`, and so can a
notebook. A run evaluates through a backend (this machine's threads, or a Dask cluster),
saves a checkpoint (the run's record: its state, scenario and each generation's best) and
the logbook after every generation in its run directory (rundir.py), and at the end
chooses the run's best (`Evolution.best_of_run`: by default the best of the hall of fame
and the last generation's fittest on `gp.validation_episodes` episodes), re-measures it on
`gp.final_episodes` episodes that nothing else has seen, and writes the remaining files,
evolution.rrd whole from the record. `resume=True` continues the run in `out` and ends
exactly where an uninterrupted run does, with the same files; a finished run is left as it is.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable
from contextlib import ExitStack
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numba

from shepherd_pymunk.analysis.expression import Forest
from shepherd_pymunk.analysis.readable import decision_tree, render
from shepherd_pymunk.analysis.simplify import Simplified, simplify, verify
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.engines.episodes import standard_error
from shepherd_pymunk.outputs.atomic import remove_temporaries
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.algorithm import BestOfRun, Evolution, GenerationCallback, State, last_rise
from ..gp.coevolution import CoState
from ..gp.fitness import Backend, DaskBackend, LocalBackend, final_fractions
from ..gp.operators import Breeding, node_depths
from ..gp.primitives import Individual, encode, tree_from_text
from ..gp.readable import choose_readable
from .baseline import BaselineCheck, baseline_check
from .cluster import connect
from .coevolve import CoRun
from .errors import RunError, RunInterrupted
from .plain import from_plain
from .progress import RunProgress
from .recording import RunRecording
from .rundir import (
    CHECKPOINT,
    SUMMARY,
    Checkpoint,
    check_new_run,
    checked_scenario,
    differing_settings,
    finished_summary,
    holds_run,
    load_checkpoint,
    plot_fitness,
    read_scenario,
    save_checkpoint,
    write_best,
    write_best_simplified,
    write_hall_of_fame,
    write_logbook,
    write_readable,
    write_scenario,
    write_summary,
)
from .versions import versions

# Episodes on which the simplified best program is checked against the best, bit for bit: at
# most this many, and no more than the run's final measure (a quick run checks quickly).
SIMPLIFICATION_EPISODES = 1_000


@dataclass(frozen=True)
class Measurement:
    """A mean captured fraction over some episodes, with its standard error."""

    mean: float
    sem: float
    episodes: int


@dataclass(frozen=True)
class Validation:
    """How the run's best was chosen: its mean over `episodes` validation episodes (None
    when `gp.validation_episodes` is 0: the hall of fame's first), among `candidates`."""

    mean: float | None
    episodes: int
    candidates: int


@dataclass(frozen=True)
class ValidationCurve:
    """With gp.stop_after: each generation's best on the same `episodes` validation starts,
    its highest point and the first generation that reached it, the generation of its last
    rise (by more than gp.stop_min_delta), and whether the run stopped early (no rise for
    gp.stop_after generations) or ran every generation."""

    episodes: int
    values: list[float]
    best: float
    best_generation: int
    last_rise: int
    stopped_early: bool


@dataclass(frozen=True)
class ReadableDog:
    """The run's readable dog (gp.readable): the smallest program within one standard error
    of the best on the validation episodes; another program, measured on its own."""

    program: str  # simplified exactly; readable.txt
    size: int
    lines: int  # of its readable form (python -m evolution.explain readable.txt)
    origin: str  # a candidate for the best, the size archive, or a pruned candidate
    validation: float
    best_validation: float
    best_validation_sem: float
    candidates: int
    fitness: Measurement  # over gp.final_episodes fresh episodes, the best's own


@dataclass(frozen=True)
class RunSummary:
    """What `summary.json` holds: the run's settings, its best program and its measures."""

    scenario: str
    seed: int
    engine: str
    backend: str
    generations: int
    population: int
    best_program: str
    best_size: int
    best_depth: int
    best_simplified_program: str  # best_simplified.txt: the best, simplified exactly
    best_simplified_size: int
    best_simplified_verified: int  # episodes on which it ran bit for bit like the best (0: not simplified)
    best_fitness: Measurement  # over gp.final_episodes fresh episodes
    best_training_fitness: float  # its fitness in its generation (scenario.episodes episodes)
    best_validation: Validation
    breeding: Breeding  # totals over the run
    seconds: float  # evolution and final measure, over every session of the run
    evolution_seconds: float
    final_seconds: float
    versions: dict[str, str | None]  # Python's, the libraries' and this package's (versions.py)
    readable: ReadableDog | None = None  # with gp.readable: readable.txt, another program
    restarts: tuple[int, ...] = ()  # with gp.restart_after: the generations that started again
    validation_curve: ValidationCurve | None = None  # with gp.stop_after
    baseline: BaselineCheck | None = None  # Strömbom on the final episodes: did this seed fail? (None: older runs)

    def to_json(self) -> dict[str, Any]:
        """The summary as plain data, as summary.json stores it."""
        return asdict(self)


@dataclass(frozen=True)
class RunResult:
    """A finished run: where it is, its summary, its best program and its logbook."""

    run: Path
    summary: RunSummary
    best: Individual  # the best program as a DEAP tree
    logbook: list[dict[str, Any]]  # one row per generation, columns algorithm.COLUMNS

    @property
    def best_text(self) -> str:
        """The best program as program text (what best.txt holds)."""
        return self.summary.best_program

    @property
    def fitness(self) -> Measurement:
        """The best program's fitness over gp.final_episodes fresh episodes."""
        return self.summary.best_fitness


def default_run_directory(scenario: Scenario) -> Path:
    """`runs/<scenario name>-<timestamp>`."""
    return Path("runs") / f"{scenario.name}-{time.strftime('%Y%m%d-%H%M%S')}"


def evolve(
    scenario: Scenario,
    out: str | Path | None = None,
    *,
    workers: int | None = None,
    backend: Backend | None = None,
    resume: bool = False,
    quiet: bool = True,
    on_generation: Iterable[GenerationCallback] = (),
) -> Any:
    """Evolve a dog for `scenario` in the run directory `out`; the finished run, a RunResult.
    With a `coevolution:` section, coevolve dogs and sheep programs instead (coevolve.py);
    the finished run is then a CoRunResult, and the callbacks get a CoState.

    `out` defaults to `runs/<name>-<timestamp>`. `workers` is the number of threads of the
    batch engine on this machine (default: all); `backend` replaces the backend the
    scenario's `parallel` section asks for (e.g. a `DaskBackend` on your own client).
    Neither changes the result. `resume=True` continues the run saved in `out`, whose
    scenario must equal `scenario` but for `parallel` and `gp.generations` (more
    generations extend the run; the first ones stay what they were); a finished run is
    returned as its files hold it, nothing written. `quiet=False` shows
    progress on stdout. Every callback of `on_generation` is called with the State after
    each generation. Raises RunError (or OutputError) for a run directory that cannot be
    used as asked, before anything is written, and RunInterrupted on Ctrl-C, after saving
    the latest generation.
    """
    if workers is not None and not 1 <= workers <= numba.config.NUMBA_NUM_THREADS:
        raise RunError(f"workers: must be between 1 and {numba.config.NUMBA_NUM_THREADS} (got {workers})")
    if resume and out is None:
        raise RunError("resume: name the run directory to continue")
    run = Path(out) if out is not None else default_run_directory(scenario)
    coevolving = scenario.coevolution is not None
    checkpoint = _resumed(run, scenario, CoState if coevolving else State) if resume else None
    if checkpoint is None:
        check_new_run(run)  # nothing is written before the first generation is saved
    with ExitStack() as cleanup:
        if backend is None:
            backend = _scenario_backend(scenario, workers, cleanup)
        # Built before anything is written: a coevolution's fixed dog that cannot be read stops here.
        runner = (
            CoRun(run, scenario, backend, checkpoint, quiet)
            if coevolving
            else _Run(run, scenario, backend, checkpoint, quiet)
        )
        remove_temporaries(run)  # those of a killed session: nothing else writes in a run directory
        finished = runner.finished()
        if finished is not None:  # its files are its record: nothing to do, nothing rewritten
            if not quiet:
                print(
                    f"{run}: the run there is finished ({finished.summary.generations} generations); nothing to do "
                    "(extend it with --generations)"
                )
            return finished
        return runner.execute(tuple(on_generation))  # type: ignore[arg-type]


def _resumed(run: Path, scenario: Scenario, kind: type = State) -> Checkpoint:
    """The checkpoint (its state a `kind`: State, or CoState for coevolution) of the run in
    `run`, after checking it was started with `scenario` (but for RESUMABLE_CHANGES)."""
    if not holds_run(run):
        raise RunError(f"{run}: no {CHECKPOINT} here, so there is no run to resume")
    checkpoint = load_checkpoint(run, kind)
    refused = differing_settings(scenario, checked_scenario(run, checkpoint))
    if refused:
        raise RunError(
            f"{run}: the run there was started with other settings ({', '.join(refused)}); "
            "resume it without changing them"
        )
    if scenario.gp.generations <= checkpoint.state.generation:
        raise RunError(
            f"{run}: the run there has {checkpoint.state.generation + 1} generations already; "
            f"gp.generations must be at least that (got {scenario.gp.generations})"
        )
    return checkpoint


def reanalyse(run: str | Path, workers: int | None = None) -> dict[str, Any]:
    """Simplify a finished run's best and choose its readable dog again, with this version's
    simplifier and readable rule, and measure Strömbom beside it (baseline.py), rewriting
    best_simplified.txt, readable.txt (with gp.readable) and those entries of summary.json
    (`baseline` too); the summary, as written. Evolution, the
    best and its measurement stay as they are: for runs finished before the simplifier or
    the rule changed, it gives the files a run started now writes. RunError for a folder
    that holds no finished one-sided run."""
    run = Path(run)
    scenario = read_scenario(run)
    checkpoint = load_checkpoint(run)
    state = checkpoint.state
    summary_file = run / SUMMARY
    unfinished = RunError(f"{run}: the run there is not finished (no {SUMMARY}); resume it first")
    if not summary_file.is_file():
        raise unfinished
    with ExitStack() as cleanup:
        finished = _Run(run, scenario, _scenario_backend(scenario, workers, cleanup), checkpoint, quiet=True)
        if not finished.evolution.finished(state):  # extended since its summary was written
            raise unfinished
        summary = json.loads(summary_file.read_text(encoding="utf-8"))
        chosen = finished.evolution.best_of_run(state)
        simplified, verified = finished._simplified(chosen.best)
        readable = finished._readable(chosen, state)
        baseline = finished._baseline(chosen.best, summary["best_fitness"]["mean"])
    summary.update(_simplified_fields(simplified, verified, chosen.best))
    summary["readable"] = None if readable is None else asdict(readable)
    summary["baseline"] = asdict(baseline)
    write_best_simplified(run, summary["best_simplified_program"])
    if readable is not None:
        write_readable(run, readable.program)
    write_summary(run, summary)
    return summary


def _simplified_fields(simplified: Simplified, verified: int, best: Individual) -> dict[str, Any]:
    """The summary's best_simplified_* entries: the simplified best, or the best itself when
    the simplification did not verify."""
    return {
        "best_simplified_program": simplified.text if verified else str(best),
        "best_simplified_size": simplified.size_after if verified else len(best),
        "best_simplified_verified": verified,
    }


def _scenario_backend(scenario: Scenario, workers: int | None, cleanup: ExitStack) -> Backend:
    """The backend the scenario's `parallel` section asks for; a Dask client is closed by `cleanup`."""
    if scenario.parallel.backend == "local":
        return LocalBackend(scenario, workers)
    client = connect(scenario.parallel.address, workers)
    cleanup.callback(client.close)
    return DaskBackend(scenario, client)


class _Run:
    """One session of a run: evolve from the saved checkpoint (or from scratch) to the end."""

    def __init__(
        self, run: Path, scenario: Scenario, backend: Backend, checkpoint: Checkpoint | None, quiet: bool
    ) -> None:
        self.run, self.scenario, self.backend, self.quiet = run, scenario, backend, quiet
        self.state: State | None = None if checkpoint is None else checkpoint.state
        self.evolution = Evolution(scenario, backend)
        self.recording = RunRecording(run, scenario, () if checkpoint is None else checkpoint.bests)
        self.saved = -1 if self.state is None else self.state.generation

    def _save(self, state: State) -> None:
        save_checkpoint(self.run, self.scenario, state, self.recording.bests_until(state.generation))
        self.saved = state.generation
        self._write_generation(state)

    def _write_generation(self, state: State) -> None:
        """The files read from the record after each generation: scenario.yaml, the logbook, the hall of fame."""
        write_scenario(self.run, self.scenario)
        write_logbook(self.run, state)
        write_hall_of_fame(self.run, state)

    def finished(self) -> RunResult | None:
        """The run's result as its files hold it, if it is finished (nothing to evolve or
        write); None otherwise."""
        summary = finished_summary(self.run, self.state)
        if summary is None or not self.evolution.finished(self.state):  # type: ignore[arg-type]
            return None
        result = from_plain(RunSummary, summary)
        best = tree_from_text(result.best_program, self.evolution.language)
        return RunResult(self.run, result, best, [dict(row) for row in self.state.logbook])  # type: ignore[union-attr]

    def execute(self, on_generation: Iterable[GenerationCallback]) -> RunResult:
        """Run the remaining generations and finish; RunInterrupted on Ctrl-C."""
        scenario, state, recording = self.scenario, self.state, self.recording
        done = 0 if state is None else state.generation + 1
        try:
            with RunProgress(scenario.gp.generations, done, self.quiet) as progress:
                progress.message(
                    f"{'resuming' if state else 'evolving'} {scenario.name} (seed {scenario.seed}) in {self.run}"
                )
                state = self.evolution.run(state, [recording, self._save, *on_generation, progress])
                if self.evolution.stopped(state):
                    rise = last_rise(state.curve, scenario.gp.stop_min_delta)
                    progress.message(
                        f"stopping early: the validation curve has not risen by more than "
                        f"{scenario.gp.stop_min_delta} since generation {rise} "
                        f"({scenario.gp.stop_after} generations; its highest point {max(state.curve):.3f})"
                    )
                progress.message(
                    f"choosing the best program and measuring it on {scenario.gp.final_episodes} new episodes"
                )
                result = self._finish(state)
                fitness = result.fitness
                progress.message(
                    f"best: {fitness.mean:.3f} +- {fitness.sem:.3f} over {fitness.episodes} episodes, "
                    f"size {result.summary.best_size}; {result.summary.seconds:.0f} s; "
                    f"files in {self.run}"
                )
                progress.message(result.summary.baseline.verdict())  # type: ignore[union-attr]
        except KeyboardInterrupt:
            if self.saved >= 0:  # evolution.rrd as far as the run got: the saved record (the state may be half-bred)
                saved = load_checkpoint(self.run)
                RunRecording(self.run, scenario, saved.bests).write_evolution(saved.state, finished=False)
            raise RunInterrupted(self.run, self.saved) from None
        return result

    def _simplified(self, best: Individual) -> tuple[Simplified, int]:
        """The best program simplified, and on how many episodes it ran bit for bit like the
        best (0: it did not, so the run keeps the best as it is: the simplifier has a bug)."""
        simplified = simplify(str(best), self.scenario)
        episodes = min(SIMPLIFICATION_EPISODES, self.scenario.gp.final_episodes)
        check = verify(self.scenario, simplified.original, simplified.text, episodes, self.scenario.seed)
        return simplified, check.episodes if check.identical else 0

    def _readable(self, chosen: BestOfRun, state: State) -> ReadableDog | None:
        """With `gp.readable`: the run's readable dog (gp/readable.py), measured on the best's
        final episodes."""
        scenario = self.scenario
        if not scenario.gp.readable:
            return None
        assert chosen.fractions is not None and state.archive is not None
        texts = [str(individual) for individual in chosen.candidates]
        readable = choose_readable(self.backend, scenario, texts, chosen.fractions, state.archive.front())
        program = program_from_text(readable.text, scenario)
        fractions = final_fractions(self.backend, scenario, program, scenario.gp.final_episodes, scenario.seed)
        forest = Forest()
        lines = len(render(decision_tree(forest.parse(readable.text, scenario), forest, scenario)))
        return ReadableDog(
            program=readable.text,
            size=readable.size,
            lines=lines,
            origin=readable.origin,
            validation=readable.validation,
            best_validation=readable.best_validation,
            best_validation_sem=readable.best_standard_error,
            candidates=readable.candidates,
            fitness=Measurement(float(fractions.mean()), standard_error(fractions), len(fractions)),
        )

    def _baseline(self, best: Individual, measured: float) -> BaselineCheck:
        """Strömbom beside the finished run's `best`, whose final measure was `measured`;
        RunError if this version measures the best otherwise."""
        scenario = self.scenario
        program = encode(best, self.evolution.language)
        fractions = final_fractions(self.backend, scenario, program, scenario.gp.final_episodes, scenario.seed)
        if float(fractions.mean()) != measured:
            raise RunError(
                f"{self.run}: its best measures {fractions.mean()!r} with this version, not the summary's "
                f"{measured!r}: the run is of another version's world"
            )
        return baseline_check(self.backend, scenario, fractions, scenario.seed)

    def _curve(self, state: State) -> ValidationCurve | None:
        """With `gp.stop_after`: the run's validation curve, for its summary."""
        if not self.scenario.gp.stop_after:
            return None
        return ValidationCurve(
            episodes=self.scenario.gp.stop_episodes,
            values=list(state.curve),
            best=max(state.curve),
            best_generation=state.curve.index(max(state.curve)),
            last_rise=last_rise(state.curve, self.scenario.gp.stop_min_delta),
            stopped_early=self.evolution.stopped(state),
        )

    def _finish(self, state: State) -> RunResult:
        """Choose the run's best, re-measure it on fresh episodes, write the remaining files."""
        scenario, evolution = self.scenario, self.evolution
        started = time.perf_counter()
        chosen = evolution.best_of_run(state)
        best = chosen.best
        fractions = final_fractions(
            self.backend, scenario, encode(best, evolution.language), scenario.gp.final_episodes, scenario.seed
        )
        simplified, verified = self._simplified(best)
        readable = self._readable(chosen, state)
        baseline = baseline_check(self.backend, scenario, fractions, scenario.seed)
        final_seconds = time.perf_counter() - started
        summary = RunSummary(
            scenario=scenario.name,
            seed=scenario.seed,
            engine=scenario.engine,
            backend=scenario.parallel.backend,
            generations=state.generation + 1,
            population=scenario.gp.population,
            best_program=str(best),
            best_size=len(best),
            best_depth=max(node_depths(best)),
            **_simplified_fields(simplified, verified, best),
            best_fitness=Measurement(float(fractions.mean()), standard_error(fractions), len(fractions)),
            best_training_fitness=best.fitness.values[0],
            best_validation=Validation(chosen.validation, scenario.gp.validation_episodes, len(chosen.candidates)),
            readable=readable,
            restarts=state.restarts,
            validation_curve=self._curve(state),
            baseline=baseline,
            breeding=state.breeding,
            seconds=state.seconds + final_seconds,
            evolution_seconds=state.seconds,
            final_seconds=final_seconds,
            versions=versions(),
        )
        write_best(self.run, best)
        write_best_simplified(self.run, summary.best_simplified_program)
        if readable is not None:
            write_readable(self.run, readable.program)
        self.recording.finish(best, state)
        self._write_generation(state)
        plot_fitness(self.run, state, f"{scenario.name}, seed {scenario.seed}")
        write_summary(self.run, summary.to_json())
        logbook = [dict(row) for row in state.logbook]
        return RunResult(self.run, summary, best, logbook)
