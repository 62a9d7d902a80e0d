"""What every command shares: its common arguments, user errors as one line and exit
status 2, and Ctrl-C."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NoReturn

from shepherd_pymunk.controllers.kinds import Controller, ControllerError
from shepherd_pymunk.controllers.loading import BASELINES, PAPER_SHEEP_NAME, load_controller, load_sheep
from shepherd_pymunk.engines.episodes import EpisodeResults, Trajectories
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.learning.registration import POLICY_SUFFIX
from shepherd_pymunk.outputs.atomic import OutputError
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import (
    ENGINES,
    GP,
    MAX_EPISODES,
    SEED_LIMIT,
    Scenario,
    ScenarioError,
    int_bounds,
)

from .gp.operators import seeded_trees
from .gp.primitives import language
from .runs.errors import RunError

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class UserError(Exception):
    """A mistake in what the user asked for; its message is one line that says what and where."""


# Everything a user can get wrong: a command prints these as one line and exits 2.
USER_ERRORS = (ScenarioError, ControllerError, UserError, RunError, OutputError)


def add_scenario_argument(parser: argparse.ArgumentParser, *, optional: bool = False, extra: str = "") -> None:
    """The positional SCENARIO (a scenario YAML file)."""
    parser.add_argument(
        "scenario", nargs="?" if optional else None, metavar="SCENARIO", help=f"scenario YAML file{extra}"
    )


def add_engine_argument(parser: argparse.ArgumentParser, purpose: str = "engine") -> None:
    """--engine kernel|pymunk (default: the scenario's)."""
    parser.add_argument("--engine", choices=ENGINES, help=f"{purpose} (default: the scenario's)")


def add_seed_argument(parser: argparse.ArgumentParser, help_text: str) -> None:
    """--seed S, checked by `checked_seed`."""
    parser.add_argument("--seed", type=int, metavar="S", help=f"{help_text}; 0 to 2^63 - 1")


def checked_count(option: str, value: int, least: int, most: int) -> int:
    """`value` if `least` <= value <= `most`; UserError naming `option` and the bounds
    otherwise. Every count a command takes is checked so, before anything is allocated."""
    if not least <= value <= most:
        raise UserError(f"{option}: must be {least:,} to {most:,} (got {value})")
    return value


def checked_seed(seed: int | None, option: str = "--seed") -> int | None:
    """`seed` if absent or a seed the scenario's `seed` takes (0 to SEED_LIMIT - 1); UserError otherwise."""
    return None if seed is None else checked_count(option, seed, 0, SEED_LIMIT - 1)


def add_episodes_argument(parser: argparse.ArgumentParser, default: int | None, help_text: str) -> None:
    """--episodes N, checked by `checked_episodes`."""
    parser.add_argument(
        "--episodes", type=int, default=default, metavar="N", help=f"{help_text}; at most {MAX_EPISODES:,}"
    )


def checked_episodes(episodes: int, most: int = MAX_EPISODES) -> int:
    """`episodes` if 1 to `most` (a measurement's MAX_EPISODES); UserError otherwise."""
    return checked_count("--episodes", episodes, 1, most)


def add_search_arguments(parser: argparse.ArgumentParser, *, dask: str) -> None:
    """--generations G, --population P, --workers N and --dask ADDRESS (what `dask` says it
    does there): how big a search is and where it runs. `search_overrides` reads the first two."""
    generations, population = (int_bounds(GP, key) for key in ("generations", "population"))
    parser.add_argument(
        "--generations",
        type=int,
        metavar="G",
        help=f"generations of a run, the initial one included ({generations[0]:,} to {generations[1]:,})",
    )
    parser.add_argument(
        "--population", type=int, metavar="P", help=f"population of a run ({population[0]:,} to {population[1]:,})"
    )
    parser.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="threads of the batch engine on this machine (1 to numba's NUMBA_NUM_THREADS, its cores; "
        "default: all); results do not depend on it",
    )
    parser.add_argument("--dask", metavar="ADDRESS", help=f"{dask} (tcp://host:8786; needs the cluster extra)")


def search_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The scenario overrides of --generations and --population, those given, each within
    the bounds of its scenario key."""
    overrides = {}
    for key in ("generations", "population"):
        value = getattr(args, key)
        if value is not None:
            overrides[f"gp.{key}"] = checked_count(f"--{key} (gp.{key})", value, *int_bounds(GP, key))
    return overrides


def checked_search(scenario: Scenario, source: str | Path) -> Scenario:
    """`scenario`, once what only its search reads is checked too: every `gp.initial_programs`
    entry is a program of it within the size limits (UserError naming `source` and the entry
    otherwise), so that a run or a sweep refuses it before writing anything."""
    try:
        seeded_trees(language(scenario), scenario)
    except ControllerError as error:
        raise UserError(f"{source}: {error}") from None
    return scenario


def add_controller_arguments(parser: argparse.ArgumentParser, *, scenario_optional: bool = False) -> None:
    """SCENARIO --controller X [--sheep Y] [--seed S] [--engine E]: what evaluate, replay and
    render run (SCENARIO optional where the command has another way to name worlds)."""
    add_scenario_argument(parser, optional=scenario_optional)
    parser.add_argument(
        "--controller",
        required=True,
        metavar="PROGRAM_OR_BASELINE",
        help=f"a program file (e.g. runs/.../best.txt), a learned policy ({POLICY_SUFFIX}, saved by "
        f"python -m evolution.train_ppo; needs the rl-train extra), or one of {', '.join(BASELINES)}",
    )
    parser.add_argument(
        "--sheep",
        default=PAPER_SHEEP_NAME,
        metavar="PROGRAM",
        help=f"the sheep: a sheep-program file (e.g. runs/.../best_sheep.txt), whose capped force every free "
        f"sheep adds to the paper's (docs/world.md#sheep-program), a sheep-coefficients file (forces(F_a=..., "
        f"...), docs/world.md#sheep-coefficients), or {PAPER_SHEEP_NAME} (default: the paper's sheep)",
    )
    add_seed_argument(parser, "seed of the episodes' starts (default: the scenario's)")
    add_engine_argument(parser)


@dataclass(frozen=True)
class ControllerRequest:
    """A controller to run on a scenario, from a seed, with an engine: what the arguments
    of `add_controller_arguments` ask for. The controller (`program`) is of any kind, a
    learned policy's `.zip` included (`load_controller`); the engines dispatch on it."""

    name: str
    scenario: Scenario
    program: Controller
    seed: int
    engine: str
    sheep: Controller | None = None  # the sheep's controller (None: the paper's sheep)
    sheep_name: str = PAPER_SHEEP_NAME

    @classmethod
    def from_arguments(cls, args: argparse.Namespace) -> ControllerRequest:
        """Read the shared arguments; ScenarioError, ProgramError or UserError if they are wrong."""
        seed = checked_seed(args.seed)
        scenario = load_scenario(args.scenario)
        engine = args.engine or scenario.engine
        seed = scenario.seed if seed is None else seed
        sheep = load_sheep(args.sheep, scenario)
        program = load_controller(args.controller, scenario)
        return cls(args.controller, scenario, program, seed, engine, sheep=sheep, sheep_name=args.sheep)

    @property
    def text(self) -> str | None:
        """The controller's text: a program's, or a line describing a policy."""
        return getattr(self.program, "text", None)

    def run(self, episodes: int, trajectories: bool = False) -> EpisodeResults:
        """Run `episodes` fresh episodes (keeping their trajectories if asked); UserError,
        before anything is allocated, if they would keep too much (Scenario.too_many_values)."""
        too_many = self.scenario.too_many_values(episodes, trajectories)
        if too_many:
            raise UserError(f"--episodes: {too_many}")
        return run_episodes(
            self.scenario,
            self.program,
            episodes,
            seed=self.seed,
            engine=self.engine,
            trajectories=trajectories,
            sheep=self.sheep,
        )

    def run_recorded(self, episodes: int) -> tuple[EpisodeResults, Trajectories]:
        """Run `episodes` fresh episodes, keeping their trajectories."""
        results = self.run(episodes, trajectories=True)
        assert results.trajectories is not None
        return results, results.trajectories

    @property
    def against(self) -> str:
        """`against sheep <program>`, or nothing for the paper's sheep."""
        return "" if self.sheep_name == PAPER_SHEEP_NAME else f"against sheep {self.sheep_name}"

    def title(self, episodes: int) -> str:
        """One line naming the controller, the sheep (unless the paper's), scenario, episodes, seed and engine."""
        against = f" {self.against}" if self.against else ""
        return (
            f"{self.name}{against} on {self.scenario.name}: {episodes} episode(s), seed {self.seed}, "
            f"{self.engine} engine"
        )


def study_status(failed: Sequence[object], hint: str) -> int:
    """A study's exit status: 0, or 1 after a line naming the parts that failed (and `hint`)."""
    if not failed:
        return 0
    print(f"failed: {', '.join(map(str, failed))} ({hint})")
    return 1


def run_command(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> NoReturn:
    """Run a command's `main(argv)` and exit with its status.

    Any of USER_ERRORS prints `error: <message>` on stderr and exits 2 with no traceback;
    Ctrl-C exits 130.
    """
    try:
        status = main(argv)
    except USER_ERRORS as error:
        print(f"error: {error}", file=sys.stderr)
        sys.exit(EXIT_USAGE)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(EXIT_INTERRUPTED)
    sys.exit(status)
