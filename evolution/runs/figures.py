"""Figures of runs and reports, each drawn by one function with matplotlib's object API
(no pyplot, no global state), and saved atomically."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from shepherd_pymunk.pictures.png import save_png


def fitness_figure(logbook: Sequence[dict[str, Any]], title: str) -> Figure:
    """Maximum and mean fitness per generation of a logbook (the paper's Figure 2)."""
    generations = [row["generation"] for row in logbook]
    figure = Figure(figsize=(6.4, 4.0), dpi=120)
    axes = figure.add_subplot()
    axes.plot(generations, [row["max"] for row in logbook], label="maximum")
    axes.plot(generations, [row["mean"] for row in logbook], label="mean")
    axes.set(xlabel="generation", ylabel="fitness (captured fraction)", ylim=(0, 1.02), title=title)
    axes.legend(loc="lower right")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    return figure


def save_figure(figure: Figure, path: Path, dpi: float | None = None) -> None:
    """Write a figure as PNG, atomically (at the figure's own dpi unless `dpi` is given)."""
    save_png(figure, path, dpi or figure.dpi)
