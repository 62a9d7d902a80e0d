"""A markdown table declared as rows and columns over the committed sweeps' runs.

Each cell is one run (a seed of a sweep folder under docs/sweeps/) or all of a folder's runs,
formatted by a small function of them. The row or the column names the folder, the row or the
column names the seed, so one declaration serves a table of seeds (one column per search) and a
table of searches (one column per seed). A run the page reports as not run gets the column's
`missing` text; a folder or seed that should exist and does not is MissingData.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

REPOSITORY = Path(__file__).resolve().parents[2]
SWEEPS = REPOSITORY / "docs" / "sweeps"

Run = Mapping[str, Any]
#: A cell's text from its runs: one run, or every run of a folder.
Cell = Callable[[Sequence[Run]], str]


class MissingData(LookupError):
    """A table names committed data that do not exist: one line, naming the path."""


def read_json(path: Path) -> Any:
    """A committed json file; MissingData naming it if it is not there."""
    if not path.is_file():
        raise MissingData(f"{path.relative_to(REPOSITORY)}: no such committed data")
    return json.loads(path.read_text(encoding="utf-8"))


def runs(folder: str) -> dict[int, Run]:
    """Every finished run of docs/sweeps/`folder`, by seed: its own sweep.json, or one per
    seed folder (seeds run side by side)."""
    root = SWEEPS / folder
    files = sorted(root.glob("sweep.json")) + sorted(root.glob("seed-*/sweep.json"))
    if not files:
        raise MissingData(f"{root.relative_to(REPOSITORY)}: no sweep.json")
    found = {}
    for path in files:
        for row in json.loads(path.read_text(encoding="utf-8"))["seeds"]:
            if row["status"] == "ok":
                found[row["seed"]] = row
    return found


@dataclass(frozen=True)
class Column:
    """A column: its header, its cell, and the folder and seed it reads where the row does not
    name them. `missing` is the text of a seed the column's search did not run (by seed, or
    one text for all)."""

    header: str
    cell: Cell
    folders: tuple[str, ...] = ()
    seed: int | None = None
    missing: str | Mapping[int, str] = "not run"


@dataclass(frozen=True)
class Row:
    """A row: its first cells (labels), and the folder and seed its columns read where they do
    not name them. With neither seed, a cell reads every run of the folder."""

    labels: tuple[str, ...]
    folder: str = ""
    seed: int | None = None


@dataclass(frozen=True)
class Table:
    """A table's label headers, its data columns and its rows."""

    label_headers: tuple[str, ...]
    columns: tuple[Column, ...]
    rows: tuple[Row, ...] = ()

    def render(self) -> str:
        """The table in markdown."""
        headers = (*self.label_headers, *(column.header for column in self.columns))
        lines = ["| " + " | ".join(headers) + " |", "|" + " --- |" * len(headers)]
        for row in self.rows:
            cells = [*row.labels, *(_cell(column, row) for column in self.columns)]
            lines.append("| " + " | ".join(cells) + " |")
        return "\n".join(lines) + "\n"


def _cell(column: Column, row: Row) -> str:
    folders = column.folders or (row.folder,)
    seed = column.seed if column.seed is not None else row.seed
    if seed is None:
        return column.cell(list(runs(folders[0]).values()))
    for folder in folders:
        if seed in runs(folder):
            return column.cell([runs(folder)[seed]])
    if isinstance(column.missing, str):
        return column.missing
    if seed in column.missing:
        return column.missing[seed]
    raise MissingData(f"docs/sweeps/{', '.join(folders)}: no seed {seed}")


# ---------------------------------------------------------------------------------------
# Cells: each a function of the runs.


def _one(runs_: Sequence[Run]) -> Run:
    (run,) = runs_
    return run


def seconds(value: float) -> str:
    """Seconds to the second, with a thousands separator (`1,078`)."""
    return f"{value:,.0f}"


def fitness(digits: int = 3, bold_below: float | None = None) -> Cell:
    """The run's best on its final episodes, in bold where it is below `bold_below` (a
    target the page's search failed)."""

    def cell(runs_: Sequence[Run]) -> str:
        mean = _one(runs_)["mean"]
        text = f"{mean:.{digits}f}"
        return f"**{text}**" if bold_below is not None and mean < bold_below else text

    return cell


def value(key: str, text: Callable[[Any], str] = str) -> Cell:
    """One field of the run."""
    return lambda runs_: text(_one(runs_)[key])


def cpu(runs_: Sequence[Run]) -> str:
    """The run's CPU seconds."""
    return seconds(_one(runs_)["cpu_seconds"])


def wall(runs_: Sequence[Run]) -> str:
    """The run's wall seconds."""
    return seconds(_one(runs_)["wall_seconds"])


def cpu_wall(runs_: Sequence[Run]) -> str:
    """`CPU s (wall s)`."""
    return f"{cpu(runs_)} ({wall(runs_)})"


def beat(target: str, generation_first: bool = False) -> Cell:
    """When the run first beat `target` (paper, strombom): `449 (generation 117)`, or with
    `generation_first` `generation 117 (449)`; `never` if it did not."""

    def cell(runs_: Sequence[Run]) -> str:
        run = _one(runs_)
        generation, spent = run[f"beat_{target}"], run[f"cpu_to_{target}"]
        if generation is None:
            return "never"
        if generation_first:
            return f"generation {generation} ({seconds(spent)})"
        return f"{seconds(spent)} (generation {generation})"

    return cell


def median_of(key: str, digits: int = 3) -> Cell:
    """The median of a field over the folder's runs."""
    return lambda runs_: f"{statistics.median(run[key] for run in runs_):.{digits}f}"


def extreme(pick: Callable[..., float]) -> Cell:
    """The lowest or highest best (`min`, `max`) over the folder's runs."""
    return lambda runs_: f"{pick(run['mean'] for run in runs_):.3f}"


def share_at_least(level: float) -> Cell:
    """How many of the folder's runs end at or above `level`: `6/8`."""
    return lambda runs_: f"{sum(run['mean'] >= level for run in runs_)}/{len(runs_)}"


def median_range(key: str) -> Cell:
    """Seconds' median and range over the folder's runs: `974 (884-1,015)`."""

    def cell(runs_: Sequence[Run]) -> str:
        values = [run[key] for run in runs_]
        return f"{seconds(statistics.median(values))} ({seconds(min(values))}-{seconds(max(values))})"

    return cell


def each(cell: Cell) -> Cell:
    """A cell of each of the folder's runs, in one: `0.450, 0.889` over its seeds."""
    return lambda runs_: ", ".join(cell([run]) for run in runs_)


def spread(values: Sequence[float]) -> str:
    """The median and range of a sweep's values: `0.942 (0.852-0.993)`."""
    return f"{statistics.median(values):.3f} ({min(values):.3f}-{max(values):.3f})"
