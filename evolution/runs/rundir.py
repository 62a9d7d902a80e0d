"""A run directory: the files an evolution run leaves, under fixed names, written atomically.

`scenario.yaml` (a copy of the resolved scenario), `checkpoint.pkl` (the run's record: the
State after the latest generation, the scenario it runs, each generation's best),
`logbook.csv` and `logbook.json`, `best.txt` and `halloffame.txt` (program text, one
program a line), `best_simplified.txt` (the best, simplified exactly),
`fitness.png` (max and mean fitness per generation, the paper's Figure 2),
`summary.json`, and with `gp.readable` `readable.txt` (the readable dog, another program).
"""

from __future__ import annotations

import csv
import io
import json
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shepherd_pymunk.outputs.atomic import atomic_output, check_writable, is_temporary, write_text_atomic
from shepherd_pymunk.scenario.loading import changed_settings, dump_scenario, load_scenario
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError, parse_scenario

from ..gp.algorithm import COLUMNS, State
from ..gp.coevolution import CoState
from ..gp.primitives import Fitness, Individual
from .errors import RunError
from .figures import fitness_figure, save_figure

SCENARIO = "scenario.yaml"
CHECKPOINT = "checkpoint.pkl"
LOGBOOK_CSV = "logbook.csv"
LOGBOOK_JSON = "logbook.json"
BEST = "best.txt"
BEST_SIMPLIFIED = "best_simplified.txt"
READABLE = "readable.txt"
HALL_OF_FAME = "halloffame.txt"
FITNESS_PLOT = "fitness.png"
SUMMARY = "summary.json"


# Settings a resumed run may change: where evaluations run (a run may resume elsewhere),
# and how many generations it runs (the loop never reads it, so a run can be extended).
RESUMABLE_CHANGES = ("parallel.", "gp.generations")


@dataclass(frozen=True)
class Checkpoint:
    """What checkpoint.pkl holds: the run's state after its latest generation (a State, or
    a CoState for coevolution), the resolved scenario it runs (`scenario.yaml` is a copy for
    reading; resume reads this one), and the best program of each generation so far (what
    evolution.rrd replays, so that a resumed run keeps the replays of its first sessions)."""

    scenario: dict[str, Any]  # Scenario.resolved()
    state: Any
    bests: tuple[str, ...] = ()

    def run_scenario(self, run: Path) -> Scenario:
        """The scenario the run runs."""
        return parse_scenario(self.scenario, source=str(run / CHECKPOINT))


def holds_run(run: Path) -> bool:
    """Whether `run` holds a run (finished or not) that `--resume` can continue."""
    return (run / CHECKPOINT).is_file()


def check_new_run(run: Path) -> None:
    """Refuse, before anything is written, a run directory that cannot take a new run: one
    that cannot be written (see `check_writable`), already holds a run, or holds anything
    else (a user's files, a run whose checkpoint is gone): a new run takes a new or empty
    folder, or one holding only the temporary files of a run killed before it saved."""
    check_writable(run, folder=True)
    if holds_run(run):
        raise RunError(f"{run}: already holds a run; continue it with --resume {run} or choose another")
    there = sorted(path.name for path in run.iterdir() if not is_temporary(path)) if run.is_dir() else []
    if there:
        shown = ", ".join(there[:3]) + (f" and {len(there) - 3} more" if len(there) > 3 else "")
        raise RunError(f"{run}: holds files that are not a run's checkpoint ({shown}); choose a new or empty folder")


def read_scenario(run: Path) -> Scenario:
    """The scenario of the run in `run`, as its checkpoint recorded it; RunError if `run`
    holds no run, or if its scenario.yaml disagrees with the checkpoint."""
    if not holds_run(run):
        raise RunError(f"{run}: no {CHECKPOINT} here, so there is no run to resume")
    return checked_scenario(run, load_checkpoint(run, None))


def checked_scenario(run: Path, checkpoint: Checkpoint) -> Scenario:
    """`checkpoint`'s scenario, after checking that the folder's scenario.yaml (if there) says
    the same but for RESUMABLE_CHANGES (which the next save rewrites): RunError naming the
    settings that differ, if they do."""
    scenario = checkpoint.run_scenario(run)
    if not (run / SCENARIO).is_file():
        return scenario
    try:
        written = load_scenario(run / SCENARIO)
    except ScenarioError as error:
        raise RunError(f"cannot resume: {error}") from None
    differing = differing_settings(written, scenario)
    if differing:
        raise RunError(
            f"{run / SCENARIO}: differs from the scenario its {CHECKPOINT} recorded ({', '.join(differing)}); "
            f"undo the change, or start a new run with it"
        )
    return scenario


def differing_settings(scenario: Scenario, recorded: Scenario) -> list[str]:
    """The settings (dotted keys, and `name`) in which `scenario` differs from the scenario a
    run `recorded`, but for RESUMABLE_CHANGES: what a resumed run may not change."""
    differing = [key for key in changed_settings(scenario, recorded) if not key.startswith(RESUMABLE_CHANGES)]
    return differing + (["name"] if scenario.name != recorded.name else [])


def save_checkpoint(run: Path, scenario: Scenario, state: State | CoState, bests: tuple[str, ...] = ()) -> None:
    """Save the run's record after a generation, atomically (a kill at any instant leaves the
    old or the new file). The files read from it (scenario.yaml, the logbook, the halls of
    fame) come after, and every run writes them again at its end: a session killed between
    the two leaves them to the next one, even when it has no generation left to evolve."""
    resolved = scenario.resolved()
    with atomic_output(run / CHECKPOINT) as temporary, open(temporary, "wb") as handle:
        pickle.dump(Checkpoint(resolved, state, bests), handle, protocol=pickle.HIGHEST_PROTOCOL)


def write_scenario(run: Path, scenario: Scenario) -> None:
    """scenario.yaml, the fully resolved scenario, unless the file already says it."""
    text, path = dump_scenario(scenario), run / SCENARIO
    if not path.is_file() or path.read_text(encoding="utf-8") != text:
        write_text_atomic(path, text)


def load_checkpoint(run: Path, kind: type | None = State) -> Checkpoint:
    """The checkpoint saved by save_checkpoint, of a `kind` (a State, or a CoState for coevolution;
    None: either); RunError if the file is unreadable or holds another kind. A checkpoint of
    an earlier version, the state alone, is read with scenario.yaml as its scenario."""
    try:
        with open(run / CHECKPOINT, "rb") as handle:
            saved = pickle.load(handle)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError) as error:
        raise RunError(f"{run / CHECKPOINT}: cannot read the checkpoint ({error})") from None
    checkpoint = saved if isinstance(saved, Checkpoint) else _earlier_checkpoint(run, saved)
    state = checkpoint.state
    if not isinstance(state, kind or (State, CoState)):
        what = "coevolution" if kind is CoState else "one-sided"
        raise RunError(f"{run / CHECKPOINT}: not a checkpoint of a {what} run of this program")
    populations = (state.dogs, state.sheep) if isinstance(state, CoState) else (state.population,)
    if any(len(individual.fitness.wvalues) != len(Fitness.weights) for group in populations for individual in group):
        # Before gp.tie_break a fitness had one value; resumed, ties would now compare differently.
        raise RunError(f"{run / CHECKPOINT}: written by an earlier version of this program: start the run again")
    return checkpoint


def _earlier_checkpoint(run: Path, state: Any) -> Checkpoint:
    """A checkpoint of an earlier version (the state alone): its scenario is scenario.yaml's,
    and its generations' bests are unknown (empty: evolution.rrd replays none of them)."""
    try:
        scenario = load_scenario(run / SCENARIO)
    except ScenarioError as error:
        raise RunError(f"cannot resume: {error}") from None
    unknown = ("",) * (state.generation + 1) if isinstance(state, State) else ()  # its bests were not kept
    return Checkpoint(scenario.resolved(), state, unknown)


def write_logbook(run: Path, state: State | CoState, columns: tuple[str, ...] = COLUMNS) -> None:
    """The logbook as CSV and JSON, one row per generation, columns `columns` (a one-sided
    run's COLUMNS, or coevolution's)."""
    rows = [{column: row[column] for column in columns} for row in state.logbook]
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text_atomic(run / LOGBOOK_CSV, text.getvalue())
    write_text_atomic(run / LOGBOOK_JSON, json.dumps(rows, indent=1) + "\n")


def write_hall_of_fame(run: Path, state: State) -> None:
    """halloffame.txt: the hall of fame's programs, one a line, the fittest first."""
    write_text_atomic(run / HALL_OF_FAME, "".join(f"{individual}\n" for individual in state.hall_of_fame))


def write_best(run: Path, best: Individual) -> None:
    """best.txt: the run's best program, a program file."""
    write_text_atomic(run / BEST, f"{best}\n")


def write_best_simplified(run: Path, text: str) -> None:
    """best_simplified.txt: the best program simplified exactly (shepherd_pymunk.analysis.simplify)."""
    write_text_atomic(run / BEST_SIMPLIFIED, f"{text}\n")


def write_readable(run: Path, text: str) -> None:
    """readable.txt: the run's readable dog (evolution/gp/readable.py), a program file."""
    write_text_atomic(run / READABLE, f"{text}\n")


def plot_fitness(run: Path, state: State, title: str) -> None:
    """fitness.png: maximum and mean fitness per generation."""
    save_figure(fitness_figure(state.logbook, title), run / FITNESS_PLOT)


def finished_summary(run: Path, state: Any) -> dict[str, Any] | None:
    """summary.json of the run in `run` if it was written after `state`'s generation (the run
    finished there); None if there is none, or one of an earlier end (the run was extended)."""
    try:
        summary = json.loads((run / SUMMARY).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    finished = state is not None and isinstance(summary, dict) and summary.get("generations") == state.generation + 1
    return summary if finished else None


def write_summary(run: Path, summary: dict[str, Any]) -> None:
    """summary.json."""
    write_text_atomic(run / SUMMARY, json.dumps(summary, indent=2) + "\n")
