"""The error of a run that cannot be done as asked, and the stop of one interrupted."""

from __future__ import annotations

from pathlib import Path


class RunError(ValueError):
    """A run that cannot be done as asked: a run directory in the way or missing, settings
    that differ from the run being resumed, a backend that cannot be reached. The message
    is one line naming what is wrong and where."""


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C after saving what it had: `generation` is the latest saved
    generation (-1 if none), and `run` can be resumed."""

    def __init__(self, run: Path, generation: int) -> None:
        super().__init__(f"interrupted: {run}")
        self.run = run
        self.generation = generation
