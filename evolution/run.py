"""`python -m evolution.run SCENARIO`: evolve a dog controller with the paper's genetic program.

Every generation is checkpointed in the run directory (see rundir.py); `--resume DIR`
continues an interrupted run and ends exactly where the uninterrupted run would have.
At the end the run's best program is chosen (Evolution.best_of_run: by default the best
of the hall of fame and the last generation's fittest on `gp.validation_episodes`
episodes) and re-measured on `gp.final_episodes` episodes that nothing else has seen.

On a cluster: start a scheduler (`dask scheduler`) and workers (`dask worker
tcp://HOST:8786 --nthreads 1`, each in an environment where this project is installed;
one thread per worker, since the batch engine already uses every core the worker has),
then pass `--dask tcp://HOST:8786` or set `parallel: {backend: dask, address: ...}`.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any, Sequence

import numba

from shepherd_pymunk.episodes import standard_error
from shepherd_pymunk.scenario import Scenario, load_scenario

from .algorithm import Evolution, GenerationCallback, State
from .cli import EXIT_INTERRUPTED, UserError, run_command
from .fitness import Backend, DaskBackend, LocalBackend, final_fractions
from .operators import node_depths
from .primitives import encode
from .progress import RunProgress
from .run_recording import RunRecording
from .rundir import (CHECKPOINT, load_checkpoint, plot_fitness, read_scenario, save_checkpoint, write_best,
                     write_hall_of_fame, write_logbook, write_scenario, write_summary)

# Sections that say where evaluations run, not what they compute: a run may resume elsewhere.
_EXECUTION_KEYS = ("parallel",)


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.run",
        description="Evolve a sheep-herding dog with the paper's genetic program. Defaults come from the scenario.")
    parser.add_argument("scenario", nargs="?", metavar="SCENARIO",
                        help="scenario YAML file (optional with --resume: the run's own scenario.yaml)")
    parser.add_argument("--out", metavar="DIR", help="run directory (default: runs/<scenario-name>-<timestamp>)")
    parser.add_argument("--generations", type=int, metavar="G", help="generations, the initial one included")
    parser.add_argument("--population", type=int, metavar="P", help="population size")
    parser.add_argument("--seed", type=int, metavar="S", help="the run's seed")
    parser.add_argument("--engine", choices=("kernel", "pymunk"), help="the engine that evaluates fitness")
    parser.add_argument("--workers", type=int, metavar="N",
                        help=f"threads of the batch engine on this machine (1 to {numba.config.NUMBA_NUM_THREADS}; "
                             "default: all); results do not depend on it")
    parser.add_argument("--dask", metavar="ADDRESS", help="evaluate on the Dask scheduler at ADDRESS (tcp://host:8786)")
    parser.add_argument("--resume", nargs="?", const=True, metavar="DIR",
                        help="continue the interrupted run in DIR (or in --out)")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    named = {"gp.generations": args.generations, "gp.population": args.population, "seed": args.seed,
             "engine": args.engine}
    overrides = {key: value for key, value in named.items() if value is not None}
    if args.dask:
        overrides.update({"parallel.backend": "dask", "parallel.address": args.dask})
    return overrides


def _requested(base: Scenario, args: argparse.Namespace) -> Scenario:
    overrides = _overrides(args)
    return base.with_overrides(**overrides) if overrides else base


def _prepare(args: argparse.Namespace) -> tuple[Path, Scenario, State | None]:
    """The run directory, the scenario and, when resuming, the saved state; writes nothing."""
    if isinstance(args.resume, str) and args.scenario is None and Path(args.resume).is_file():
        args.scenario, args.resume = args.resume, True  # `--resume SCENARIO --out DIR`
    if args.workers is not None and not 1 <= args.workers <= numba.config.NUMBA_NUM_THREADS:
        raise UserError(f"--workers: must be between 1 and {numba.config.NUMBA_NUM_THREADS}")
    if args.resume:
        if args.resume is True and not args.out:
            raise UserError("--resume: name the run directory (--resume DIR)")
        run = Path(args.out if args.resume is True else args.resume)
        stored = read_scenario(run)
        scenario = _requested(load_scenario(args.scenario) if args.scenario else stored, args)
        changed = [key for key, value in scenario.resolved().items()
                   if key not in _EXECUTION_KEYS and value != stored.resolved()[key]]
        if changed:
            raise UserError(f"--resume: the run in {run} was started with other settings ({', '.join(changed)}); "
                            "resume it without changing them")
        return run, scenario, load_checkpoint(run)
    if args.scenario is None:
        raise UserError("SCENARIO: required (or --resume DIR)")
    scenario = _requested(load_scenario(args.scenario), args)
    run = Path(args.out) if args.out else Path("runs") / f"{scenario.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    if (run / CHECKPOINT).exists():
        raise UserError(f"--out: {run} already holds a run; continue it with --resume {run} or choose another")
    return run, scenario, None


def _backend(scenario: Scenario, workers: int | None) -> tuple[Backend, Any]:
    """The backend the scenario asks for, and the Dask client to close (or None)."""
    if scenario.parallel.backend == "local":
        return LocalBackend(scenario, workers), None
    if workers is not None:
        raise UserError("--workers: applies to this machine; a Dask cluster's size is its workers'")
    from dask.distributed import Client

    try:
        client = Client(scenario.parallel.address, timeout="10s")
    except (OSError, TimeoutError) as error:
        raise UserError(f"cannot reach the Dask scheduler at {scenario.parallel.address}: {error}") from None
    return DaskBackend(scenario, client), client


def _saver(run: Path) -> GenerationCallback:
    def save(state: State) -> None:
        save_checkpoint(run, state)
        write_logbook(run, state)
        write_hall_of_fame(run, state)

    return save


def _finish(run: Path, scenario: Scenario, evolution: Evolution, state: State, backend: Backend,
            recording: RunRecording) -> dict[str, Any]:
    """Choose the run's best, re-measure it on fresh episodes, write the remaining files."""
    started = time.perf_counter()
    best, validation, candidates = evolution.best_of_run(state)
    fractions = final_fractions(backend, scenario, encode(best, evolution.language), scenario.gp.final_episodes,
                                scenario.seed)
    final_seconds = time.perf_counter() - started
    sem = standard_error(fractions)
    summary = {
        "scenario": scenario.name, "seed": scenario.seed, "engine": scenario.engine,
        "backend": scenario.parallel.backend, "generations": state.generation + 1,
        "population": scenario.gp.population,
        "best_program": str(best), "best_size": len(best), "best_depth": max(node_depths(best)),
        "best_fitness": {"mean": float(fractions.mean()), "sem": sem, "episodes": len(fractions)},
        "best_training_fitness": best.fitness.values[0],
        "best_validation": {"mean": validation, "episodes": scenario.gp.validation_episodes,
                            "candidates": candidates},
        "breeding": vars(state.breeding),
        "seconds": state.seconds + final_seconds, "evolution_seconds": state.seconds, "final_seconds": final_seconds,
    }
    write_best(run, best)
    recording.finish(best)
    write_hall_of_fame(run, state)
    write_logbook(run, state)
    plot_fitness(run, state, f"{scenario.name}, seed {scenario.seed}")
    write_summary(run, summary)
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command with `argv` (default: sys.argv); the exit status."""
    args = build_parser().parse_args(argv)
    run, scenario, state = _prepare(args)
    backend, client = _backend(scenario, args.workers)
    if state is None:
        write_scenario(run, scenario)
    evolution = Evolution(scenario, backend)
    recording = RunRecording(run, scenario, evolution.language, state)
    done = 0 if state is None else state.generation + 1
    saved = [done - 1]

    def note(state: State) -> None:
        saved[0] = state.generation

    try:
        with RunProgress(scenario.gp.generations, done, args.quiet) as progress:
            progress.message(f"{'resuming' if state else 'evolving'} {scenario.name} (seed {scenario.seed}) in {run}")
            state = evolution.run(state, [_saver(run), recording, note, progress])
            progress.message(f"choosing the best program and measuring it on {scenario.gp.final_episodes} "
                             "new episodes")
            summary = _finish(run, scenario, evolution, state, backend, recording)
            fitness = summary["best_fitness"]
            progress.message(f"best: {fitness['mean']:.3f} +- {fitness['sem']:.3f} over {fitness['episodes']} "
                             f"episodes, size {summary['best_size']}; {summary['seconds']:.0f} s; files in {run}")
    except KeyboardInterrupt:
        recording.close()
        where = f"generation {saved[0]} is saved" if saved[0] >= 0 else "nothing was saved yet"
        print(f"interrupted: {where} in {run}; continue with: python -m evolution.run --resume {run}",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        if client is not None:
            client.close()
    return 0


if __name__ == "__main__":
    run_command(main)
