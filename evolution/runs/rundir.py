"""A run directory: the files an evolution run leaves, under fixed names, written atomically.

`scenario.yaml` (the resolved scenario), `checkpoint.pkl` (the State after the latest
generation), `logbook.csv` and `logbook.json`, `best.txt` and `halloffame.txt` (program
text, one program a line), `best_simplified.txt` (the best, simplified exactly),
`fitness.png` (max and mean fitness per generation, the paper's Figure 2),
`summary.json`, and with `gp.readable` `readable.txt` (the readable dog, another program).
"""

from __future__ import annotations

import csv
import io
import json
import pickle
from pathlib import Path
from typing import Any

from shepherd_pymunk.outputs.atomic import atomic_output, check_writable, write_text_atomic
from shepherd_pymunk.scenario.loading import dump_scenario, load_scenario
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError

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


def holds_run(run: Path) -> bool:
    """Whether `run` holds a run (finished or not) that `--resume` can continue."""
    return (run / CHECKPOINT).is_file()


def check_new_run(run: Path) -> None:
    """Refuse, before anything is written, a run directory that cannot take a new run:
    one that cannot be written (see `check_writable`) or already holds a run."""
    check_writable(run, folder=True)
    if holds_run(run):
        raise RunError(f"{run}: already holds a run; continue it with --resume {run} or choose another")


def write_scenario(run: Path, scenario: Scenario) -> None:
    """Store the fully resolved scenario of the run."""
    write_text_atomic(run / SCENARIO, dump_scenario(scenario))


def read_scenario(run: Path) -> Scenario:
    """The scenario a run was started with; RunError if `run` holds no run."""
    if not holds_run(run):
        raise RunError(f"{run}: no {CHECKPOINT} here, so there is no run to resume")
    try:
        return load_scenario(run / SCENARIO)
    except ScenarioError as error:
        raise RunError(f"cannot resume: {error}") from None


def save_checkpoint(run: Path, state: State | CoState) -> None:
    """Write the state atomically: a kill at any instant leaves the old or the new file."""
    with atomic_output(run / CHECKPOINT) as temporary, open(temporary, "wb") as handle:
        pickle.dump(state, handle, protocol=pickle.HIGHEST_PROTOCOL)


def load_checkpoint(run: Path, kind: type = State) -> Any:
    """The state saved by save_checkpoint, a `kind` (a State, or a CoState for coevolution);
    RunError if the file is unreadable or holds another kind."""
    try:
        with open(run / CHECKPOINT, "rb") as handle:
            state = pickle.load(handle)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError) as error:
        raise RunError(f"{run / CHECKPOINT}: cannot read the checkpoint ({error})") from None
    if not isinstance(state, kind):
        what = "coevolution" if kind is CoState else "one-sided"
        raise RunError(f"{run / CHECKPOINT}: not a checkpoint of a {what} run of this program")
    populations = (state.dogs, state.sheep) if kind is CoState else (state.population,)
    if any(len(individual.fitness.wvalues) != len(Fitness.weights) for group in populations for individual in group):
        # Before gp.tie_break a fitness had one value; resumed, ties would now compare differently.
        raise RunError(f"{run / CHECKPOINT}: written by an earlier version of this program: start the run again")
    return state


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


def write_summary(run: Path, summary: dict[str, Any]) -> None:
    """summary.json."""
    write_text_atomic(run / SUMMARY, json.dumps(summary, indent=2) + "\n")
