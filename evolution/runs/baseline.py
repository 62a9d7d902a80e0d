"""Did the run's best beat Strömbom? A run's verdict on its own seed (summary.json `baseline`).

A search can fail on a seed: one seed's best is far below another's. The run says so itself.
Strömbom, with the scenario's `strombom:` parameters, runs the very episodes the best was
re-measured on (gp.final_episodes of FINAL_STREAM: the drawn worlds of a generalist's
distribution too), and the summary gives its mean and the best's difference, episode by
episode, with its standard error. A best not above Strömbom is a seed to run again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.episodes import standard_error
from shepherd_pymunk.scenario.schema import Scenario

from ..gp.fitness import Backend, captured_fractions
from ..gp.streams import FINAL_STREAM

BASELINE = "strombom"


@dataclass(frozen=True)
class BaselineCheck:
    """Strömbom on the best's final episodes, and whether the best beat it."""

    controller: str
    mean: float
    sem: float
    difference: float  # the best's mean minus Strömbom's, on the same episodes
    difference_sem: float  # of the episode-by-episode difference
    beaten: bool  # difference > 0: otherwise, run another seed

    def verdict(self) -> str:
        """One line for the run's progress: Strömbom's mean and what it means for the seed."""
        if self.beaten:
            return f"it beats {self.controller}'s {self.mean:.3f} on the same episodes by {self.difference:.3f}"
        return (
            f"it is not above {self.controller}'s {self.mean:.3f} on the same episodes "
            f"({self.difference:+.3f} +- {self.difference_sem:.3f}): this seed failed, run another"
        )


def baseline_check(backend: Backend, scenario: Scenario, best_fractions: np.ndarray, seed: int) -> BaselineCheck:
    """Strömbom against the best's `best_fractions` (its final measure, gp.final_episodes of
    FINAL_STREAM from `seed`)."""
    strombom = load_controller(BASELINE, scenario)
    fractions = captured_fractions(backend, scenario, [strombom], len(best_fractions), seed, FINAL_STREAM)[0]
    difference = best_fractions - fractions
    return BaselineCheck(
        controller=BASELINE,
        mean=float(fractions.mean()),
        sem=standard_error(fractions),
        difference=float(difference.mean()),
        difference_sem=standard_error(difference),
        beaten=bool(difference.mean() > 0),
    )
