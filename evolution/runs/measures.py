"""The measures of a coevolution run (docs/world.md#coevolution): whether the two sides make
progress, cycle or disengage.

- The CIAO table ("current individual versus ancestral opponents", Cliff and Miller 1995):
  the champion dog of every recorded generation against the champion sheep program of every
  recorded generation, the captured fraction of each pairing over the same fresh starts
  (`ciao.csv`, `ciao.png`).
- The master tournament (Nolfi and Floreano 1998), read from the same table: each recorded
  generation's dog champion scored by its mean captured fraction against every recorded
  sheep champion, and each sheep champion by one minus its mean against every dog champion
  (`master.csv`, `master.png`).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from shepherd_pymunk.controllers.kinds import Controller
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.rng import episode_seeds

from ..gp.coevolution import pairing_fractions
from ..gp.fitness import Backend
from ..gp.streams import CIAO_STREAM
from .figures import save_figure

CIAO_CSV, CIAO_PLOT = "ciao.csv", "ciao.png"
MASTER_CSV, MASTER_PLOT = "master.csv", "master.png"


def recorded_generations(last: int, every: int) -> list[int]:
    """The generations whose champions the measures compare: 0, every, 2 every, ..., and the last."""
    return sorted({*range(0, last + 1, every), last})


def ciao_table(
    backend: Backend, scenario: Scenario, dogs: Sequence[Controller], sheep: Sequence[Controller], episodes: int
) -> np.ndarray:
    """The mean captured fraction of dog i against sheep j, shape (dogs, sheep), every
    pairing on the same `episodes` starts of CIAO_STREAM: one engine call."""
    seeds = episode_seeds(scenario.seed, episodes, CIAO_STREAM)
    pairs = [(i, j) for i in range(len(dogs)) for j in range(len(sheep))]
    return pairing_fractions(backend, scenario, dogs, sheep, pairs, seeds).mean(axis=1).reshape(len(dogs), len(sheep))


def master_scores(table: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The master tournament from a CIAO table: each dog champion's mean against every sheep
    champion, and each sheep champion's one minus its mean against every dog champion."""
    return table.mean(axis=1), 1.0 - table.mean(axis=0)


def quarter_means(generations: Sequence[int], table: np.ndarray) -> dict[str, tuple[float, float]]:
    """For each side, the mean master-tournament score of the champions of the first quarter
    of the run's generations (generation <= last / 4) and of the last quarter (>= 3 last / 4):
    whether the side made progress against every recorded opponent."""
    last = generations[-1]
    first = [i for i, g in enumerate(generations) if 4 * g <= last]
    final = [i for i, g in enumerate(generations) if 4 * g >= 3 * last]
    scores = dict(zip(("dog", "sheep"), master_scores(table)))
    return {side: (float(s[first].mean()), float(s[final].mean())) for side, s in scores.items()}


def _csv(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return text.getvalue()


def write_ciao(run: Path, generations: Sequence[int], table: np.ndarray, title: str) -> None:
    """ciao.csv (a row per dog generation, a column per sheep generation) and ciao.png."""
    rows = [[g, *(f"{value:.6f}" for value in row)] for g, row in zip(generations, table)]
    write_text_atomic(run / CIAO_CSV, _csv(["dog \\ sheep", *map(str, generations)], rows))
    figure = Figure(figsize=(5.6, 4.8), dpi=120)
    axes = figure.add_subplot()
    image = axes.imshow(table, origin="lower", vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
    ticks = range(0, len(generations), max(1, len(generations) // 8))
    axes.set_xticks(list(ticks), [str(generations[i]) for i in ticks])
    axes.set_yticks(list(ticks), [str(generations[i]) for i in ticks])
    axes.set(xlabel="sheep champion of generation", ylabel="dog champion of generation", title=f"CIAO: {title}")
    figure.colorbar(image, ax=axes, label="captured fraction")
    figure.tight_layout()
    save_figure(figure, run / CIAO_PLOT)


def write_master(run: Path, generations: Sequence[int], table: np.ndarray, title: str) -> None:
    """master.csv (generation, dog score, sheep score) and master.png, the two curves."""
    dogs, sheep = master_scores(table)
    rows = [[g, f"{d:.6f}", f"{s:.6f}"] for g, d, s in zip(generations, dogs, sheep)]
    write_text_atomic(run / MASTER_CSV, _csv(["generation", "dog", "sheep"], rows))
    figure = Figure(figsize=(6.4, 4.0), dpi=120)
    axes = figure.add_subplot()
    axes.plot(generations, dogs, marker=".", label="dog champion vs every sheep champion (captured)")
    axes.plot(generations, sheep, marker=".", label="sheep champion vs every dog champion (1 - captured)")
    axes.set(xlabel="generation", ylabel="master tournament score", ylim=(0, 1.02), title=f"Master tournament: {title}")
    axes.legend(loc="lower right", fontsize="small")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    save_figure(figure, run / MASTER_PLOT)
