"""The readable dog of a run (`gp.readable`, docs/world.md#search-options): the smallest
program whose validated fitness is within one standard error of the run's best.

Its candidates are the programs that competed to be the run's best (the hall of fame and
the last generation's fittest), the run's size archive (the fittest program of each size
ever evaluated, kept when it beats every smaller one on its training fitness), and each of
the best few candidates pruned (shepherd_pymunk.analysis.pruning) at a few shares of the
steps. Every candidate is simplified exactly; those the run did not validate are measured on
as many validation episodes as the best was, from a stream of their own. The readable dog is a
program of its own, measured again on fresh episodes, never taken for the best.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from shepherd_pymunk.analysis.pruning import prune
from shepherd_pymunk.analysis.simplify import simplify
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.engines.episodes import standard_error
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.schema import Scenario

from .fitness import Backend, captured_fractions
from .primitives import Individual
from .streams import READABLE_STREAM, READABLE_WATCH_STREAM

# Shares of the watched steps below which a qif side is pruned, and how many of the best
# validated candidates are pruned; the episodes pruning watches.
PRUNE_SHARES = (0.01, 0.05, 0.2)
PRUNED_CANDIDATES = 3
WATCHED_EPISODES = 100


class SizeArchive:
    """The fittest individual (by training fitness, its tie-break included, the first on ties)
    of each size ever evaluated in a run; part of the run's State, so a resumed run keeps it."""

    def __init__(self) -> None:
        self.fittest_of_size: dict[int, Individual] = {}

    def update(self, population: Iterable[Individual]) -> None:
        """Take an evaluated generation into the archive."""
        for individual in population:
            size = len(individual)
            kept = self.fittest_of_size.get(size)
            if kept is None or individual.fitness > kept.fitness:
                self.fittest_of_size[size] = Individual(individual)
                self.fittest_of_size[size].fitness.values = individual.fitness.values

    def front(self) -> list[Individual]:
        """The archived individuals that beat every smaller one, smallest first."""
        front: list[Individual] = []
        for size in sorted(self.fittest_of_size):
            individual = self.fittest_of_size[size]
            if not front or individual.fitness > front[-1].fitness:
                front.append(individual)
        return front


@dataclass(frozen=True)
class Readable:
    """The readable dog: its program (simplified exactly), its size, where it came from,
    and its validation mean beside the best's and the best's standard error."""

    text: str
    size: int
    origin: str  # "candidate", "archive" or "pruned at <share> from candidate <rank>"
    validation: float
    best_validation: float
    best_standard_error: float
    candidates: int  # distinct simplified programs measured


def choose_readable(
    backend: Backend,
    scenario: Scenario,
    validated: Sequence[str],
    validated_fractions: np.ndarray,
    archive: Sequence[Individual],
) -> Readable:
    """The smallest program within one standard error of the best's validated mean.

    `validated` are the programs the run's best was chosen among and `validated_fractions`
    their captured fractions on the validation episodes (programs x episodes); `archive` is
    the size archive's front. Candidates that simplify to the same program are one program,
    measured on all their episodes together: the best's too, so that it is always eligible
    and the readable dog is never larger than the best simplified. Ties in size go to the
    higher validation mean.
    """
    means = validated_fractions.mean(axis=1)
    best = int(np.argmax(means))
    simplified = [simplify(text, scenario) for text in validated]
    rows: dict[str, list[int]] = {}
    for index, result in enumerate(simplified):
        rows.setdefault(result.text, []).append(index)
    pooled = {text: validated_fractions[indices].ravel() for text, indices in rows.items()}
    # A lone candidate keeps its row's mean as computed for all rows at once, bit for bit.
    mean_of = {
        text: float(means[indices[0]] if len(indices) == 1 else pooled[text].mean()) for text, indices in rows.items()
    }
    best_text = simplified[best].text
    best_mean, best_error = mean_of[best_text], standard_error(pooled[best_text])
    pool: dict[str, tuple[int, str, float | None]] = {  # simplified text -> size, origin, mean
        text: (simplified[indices[0]].size_after, "candidate", mean_of[text]) for text, indices in rows.items()
    }

    def offer(text: str, origin: str) -> None:
        result = simplify(text, scenario)
        if result.text not in pool:
            pool[result.text] = (result.size_after, origin, None)

    for individual in archive:
        offer(str(individual), "archive")
    for rank in np.argsort(-means, kind="stable")[:PRUNED_CANDIDATES]:
        for origin, text in _pruned(scenario, simplified[rank].text, int(rank)):
            offer(text, origin)
    unmeasured = [text for text, (_, _, mean) in pool.items() if mean is None]
    if unmeasured:
        fractions = captured_fractions(
            backend,
            scenario,
            [program_from_text(text, scenario) for text in unmeasured],
            validated_fractions.shape[1],
            scenario.seed,
            READABLE_STREAM,
            shared=True,
        )
        for text, row in zip(unmeasured, fractions):
            size, origin, _ = pool[text]
            pool[text] = (size, origin, float(row.mean()))
    threshold = best_mean - best_error
    eligible = [(size, -mean, text) for text, (size, _, mean) in pool.items() if mean is not None and mean >= threshold]
    size, negative_mean, text = min(eligible)
    return Readable(text, size, pool[text][1], -negative_mean, best_mean, best_error, len(pool))


def _pruned(scenario: Scenario, text: str, rank: int) -> list[tuple[str, str]]:
    """`text` pruned at each of PRUNE_SHARES, on episodes of its own it was watched on."""
    watched = run_episodes(
        scenario, program_from_text(text, scenario), WATCHED_EPISODES, trajectories=True, stream=READABLE_WATCH_STREAM
    ).trajectories
    assert watched is not None
    return [
        (f"pruned at {share:g} from candidate {rank}", prune(text, scenario, watched, share).text)
        for share in PRUNE_SHARES
    ]
