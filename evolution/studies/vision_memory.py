"""The vision curve with memory (docs/results/generalisation.md): dogs evolved at each vision
radius of future.md's curve with the memory group, beside the dogs evolved there without it
(future.md) and Strömbom's local version on each run's own final episodes.

Each radius R has a folder docs/results/generalisation/vision_memory/R/GROUP/ holding the
resolved scenario its runs used (scenario.yaml: future.md's R world and search, the memory
group added), cpu.txt and seed-S/{best.txt, summary.json, logbook.csv}; a run's
`summary.json` gives its best re-measured on 10,000 fresh episodes and `baseline`, Strömbom
on those very episodes. The whole field has no memory row: a dog that sees every sheep always
sees the flock's centre, so the row is future.md's shipped-search dogs.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .future import DOGS, RADII, WHOLE_FIELD
from .sweep_table import REPOSITORY, MissingData, spread

RUNS = REPOSITORY / "docs" / "results" / "generalisation" / "vision_memory"
#: The level three dogs should keep at R = 30 (issue 37).
THREE_DOGS_AT_30 = 0.80


def summaries(radius: int, group: str, folder: Path = RUNS) -> dict[int, dict[str, Any]]:
    """Each committed seed's summary.json at `radius` for `group`, by seed; MissingData if none."""
    found = {}
    for path in sorted((folder / str(radius) / group).glob("seed-*/summary.json")):
        found[int(path.parent.name.removeprefix("seed-"))] = json.loads(path.read_text(encoding="utf-8"))
    if not found:
        raise MissingData(f"{folder / str(radius) / group}: no seed-S/summary.json (run the R = {radius} searches)")
    for seed, summary in found.items():
        if summary.get("baseline") is None:
            raise MissingData(f"{folder / str(radius) / group}/seed-{seed}: no baseline in summary.json")
    return dict(sorted(found.items()))


def curve_table(future: dict[str, Any], folder: Path = RUNS) -> str:
    """Per radius and group: the memory runs' bests (median, range), how many beat Strömbom's
    local version on their own episodes, Strömbom's mean there, and whether their median is
    at least Strömbom's; beside them the dogs evolved without memory and Strömbom on their
    episodes (future.json), with the same verdict."""
    lines = [
        "| vision R | dogs | with memory: median (range) | seeds above Strömbom | Strömbom (local), same "
        "episodes | at least Strömbom | without memory (future.md): median (range) | Strömbom there "
        "| at least Strömbom |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for label, group in DOGS.items():
        for radius in (*RADII, WHOLE_FIELD):
            without = future["vision"][f"{radius} / {label}"]
            evolved, strombom_there = without["evolved"]["means"], without["strombom"]["mean"]
            beside = f"{spread(evolved)} | {strombom_there:.3f} | {_verdict(evolved, [strombom_there])}"
            if radius == WHOLE_FIELD:
                lines.append(f"| {radius} | {label} | (sees the flock: no memory needed) | | | | {beside} |")
                continue
            runs = summaries(radius, group, folder)
            means = [summary["best_fitness"]["mean"] for summary in runs.values()]
            strombom = [summary["baseline"]["mean"] for summary in runs.values()]
            beaten = sum(summary["baseline"]["beaten"] for summary in runs.values())
            lines.append(
                f"| {radius} | {label} | {spread(means)} | {beaten} of {len(runs)} | {spread(strombom)} | "
                f"{_verdict(means, strombom)} | {beside} |"
            )
    return "\n".join(lines) + "\n"


def _verdict(means: Sequence[float], strombom: Sequence[float]) -> str:
    """Whether the median of `means` is at least the median of Strömbom's."""
    return "yes" if statistics.median(means) >= statistics.median(strombom) else "no"


def medians(group: str, folder: Path = RUNS) -> dict[int, float]:
    """The median best of `group`'s memory runs at each radius that has runs, by radius."""
    found = {}
    for radius in RADII:
        try:
            runs = summaries(radius, group, folder)
        except MissingData:
            continue
        found[radius] = statistics.median(summary["best_fitness"]["mean"] for summary in runs.values())
    return found
