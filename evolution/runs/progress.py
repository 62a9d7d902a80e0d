"""Showing a run's progress: a rich progress bar on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time
from types import TracebackType

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..gp.algorithm import State


class RunProgress:
    """A context manager showing each generation of a run of `generations` generations.

    On a terminal: one bar with the generation, best and mean fitness, the best program's
    size, elapsed and remaining time. Otherwise (a pipe, a log file) one line per
    generation with the same figures. `quiet` shows nothing.
    """

    def __init__(self, generations: int, done: int, quiet: bool = False) -> None:
        self.generations = generations
        self.done = done
        self.quiet = quiet
        self.console = Console(file=sys.stdout)
        self.started = time.perf_counter()
        self._bar: Progress | None = None
        self._task = 0

    def __enter__(self) -> RunProgress:
        if not self.quiet and self.console.is_terminal:
            self._bar = Progress(
                TextColumn("generation {task.fields[done]}/{task.fields[of]}"),
                BarColumn(),
                TextColumn("best {task.fields[best]:.3f}  mean {task.fields[mean]:.3f}  size {task.fields[size]}"),
                TimeElapsedColumn(),
                TextColumn("left"),
                TimeRemainingColumn(),
                console=self.console,
            )
            self._bar.start()
            self._task = self._bar.add_task(
                "evolution",
                total=self.generations,
                completed=self.done,
                done=self.done,
                of=self.generations,
                best=0.0,
                mean=0.0,
                size=0,
            )
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, traceback: TracebackType | None
    ) -> None:
        if self._bar is not None:
            self._bar.stop()

    def __call__(self, state: State) -> None:
        """Show that `state.generation` is done (a callback for Evolution.run)."""
        row, size = state.row, len(state.best)
        if self._bar is not None:
            self._bar.update(
                self._task,
                completed=state.generation + 1,
                done=state.generation + 1,
                best=row["max"],
                mean=row["mean"],
                size=size,
            )
        elif not self.quiet:
            elapsed = time.perf_counter() - self.started
            finished = state.generation + 1 - self.done
            left = elapsed / finished * (self.generations - state.generation - 1) if finished else 0.0
            print(
                f"generation {state.generation + 1}/{self.generations}  best {row['max']:.3f}  "
                f"mean {row['mean']:.3f}  size {size}  elapsed {elapsed:.0f} s  left {left:.0f} s",
                flush=True,
            )

    def message(self, text: str) -> None:
        """Print a line above the bar (or plainly), unless quiet."""
        if not self.quiet:
            self.console.print(text, highlight=False, markup=False)
