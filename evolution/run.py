"""`python -m evolution.run SCENARIO`: evolve a dog controller with the paper's genetic program.

The command reads its arguments and calls `evolution.evolve` (runner.py), which does the
run. Every generation is checkpointed in the run directory (see rundir.py); `--resume DIR`
continues an interrupted run and ends exactly where the uninterrupted run would have.

On a cluster: start a scheduler (`dask scheduler`) and workers (`dask worker
tcp://HOST:8786 --nthreads 1`, each in an environment where this project is installed with
the cluster extra, `pip install "shepherd-gp[cluster]"`;
one thread per worker, since the batch engine already uses every core the worker has),
then pass `--dask tcp://HOST:8786` or set `parallel: {backend: dask, address: ...}`.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

from .cli import (
    EXIT_INTERRUPTED,
    UserError,
    add_engine_argument,
    add_scenario_argument,
    add_search_arguments,
    add_seed_argument,
    checked_search,
    checked_seed,
    run_command,
    search_overrides,
)
from .runs.rundir import SCENARIO, read_scenario
from .runs.runner import RunInterrupted, evolve


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.run",
        description="Evolve a sheep-herding dog with the paper's genetic program. Defaults come from the scenario; "
        "with a coevolution: section, dogs and sheep programs evolve together (docs/world.md#coevolution).",
    )
    add_scenario_argument(parser, optional=True, extra=" (optional with --resume: the one its checkpoint recorded)")
    parser.add_argument("--out", metavar="DIR", help="run directory (default: runs/<scenario-name>-<timestamp>)")
    add_seed_argument(parser, "the run's seed")
    add_engine_argument(parser, "the engine that evaluates fitness")
    add_search_arguments(parser, dask="evaluate on the Dask scheduler at ADDRESS")
    parser.add_argument(
        "--resume", nargs="?", const=True, metavar="DIR", help="continue the interrupted run in DIR (or in --out)"
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    named = {"seed": checked_seed(args.seed), "engine": args.engine}
    overrides = search_overrides(args) | {key: value for key, value in named.items() if value is not None}
    if args.dask:
        overrides.update({"parallel.backend": "dask", "parallel.address": args.dask})
    return overrides


def _request(args: argparse.Namespace) -> tuple[Scenario, Path | None, bool]:
    """The scenario to run, the run directory (None: the default) and whether to resume.

    `--resume DIR` names the run; `--resume` alone resumes --out; `--resume SCENARIO --out
    DIR` is read as SCENARIO with `--resume --out DIR`; `--resume DIR` with another `--out`
    is refused. Without SCENARIO, a resumed run uses the scenario its checkpoint recorded.
    """
    scenario_file, resume = args.scenario, args.resume
    if isinstance(resume, str) and scenario_file is None and Path(resume).is_file():
        scenario_file, resume = resume, True
    if resume:
        if resume is True and not args.out:
            raise UserError("--resume: name the run directory (--resume DIR)")
        if resume is not True and args.out and Path(args.out) != Path(resume):
            raise UserError(f"--out {args.out}: a resumed run stays in its own folder ({resume}); leave --out out")
        run = Path(args.out if resume is True else resume)
        base = load_scenario(scenario_file) if scenario_file else read_scenario(run)
    else:
        if scenario_file is None:
            raise UserError("SCENARIO: required (or --resume DIR)")
        run = Path(args.out) if args.out else None
        base = load_scenario(scenario_file)
    overrides = _overrides(args)
    scenario = base.with_overrides(**overrides) if overrides else base
    return checked_search(scenario, scenario_file or run / SCENARIO), run, bool(resume)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command with `argv` (default: sys.argv); the exit status."""
    args = build_parser().parse_args(argv)
    scenario, run, resume = _request(args)
    try:
        evolve(scenario, run, workers=args.workers, resume=resume, quiet=args.quiet)
    except RunInterrupted as stopped:
        saved = f"generation {stopped.generation} is saved" if stopped.generation >= 0 else "nothing was saved yet"
        print(
            f"interrupted: {saved} in {stopped.run}; continue with: python -m evolution.run --resume {stopped.run}",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    return 0


if __name__ == "__main__":
    run_command(main)
