"""docs/results/performance.md's benchmark tables, from the committed output of
`python tools/bench.py worlds sheep` (docs/results/data/bench/, one file a run).

The benchmark prints its figures (each the median of its repeats); every run of it committed
is read, and a cell gives the range over the runs where they differ, since the machine is
shared and one run's figure is not the machine's.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Sequence

from .sweep_table import REPOSITORY, MissingData

BENCH = REPOSITORY / "docs" / "results" / "data" / "bench"
#: A line of the worlds section: controller, world, ms an episode and ratio, ms a 1,000 steps and ratio.
WORLD_LINE = re.compile(
    r"^\s+(?P<dog>\S+)\s+(?P<world>\S+)\s+(?P<ms>[\d.]+) ms/episode\s+x(?P<ratio>[\d.]+)"
    r"\s+(?P<per_steps>[\d.]+) ms/1000 steps\s+x(?P<steps_ratio>[\d.]+)$"
)
#: A line of the sheep section: dog, flock, ms an episode and ratio to the paper's sheep.
SHEEP_LINE = re.compile(
    r"^\s+(?P<dog>\S+)\s+(?P<flock>paper sheep|sheep program)\s+(?P<ms>[\d.]+) ms/episode\s+x(?P<ratio>[\d.]+)$"
)
#: The worlds in the page's order: the benchmark's name (the scenario's file stem) and the label.
WORLDS = {
    "paper": "the paper's",
    "corner_one_dog": "corner, written out",
    "left_fence_open_right_one_dog": "left fence, open right",
    "top_fence_open_down_one_dog": "top fence, open down",
    "centre_open_up_one_dog": "free-standing, open up",
    "placements_one_dog": "placements",
    **{f"vision_{radius}_one_dog": f"vision {radius}" for radius in (10, 20, 30, 50)},
}

#: The sheep table's dogs, as the page describes them.
DOGS = {"rand-dog": "rand-dog (every episode runs its 500 steps)", "simple-dog": "simple-dog"}

Figures = dict[tuple[str, ...], list[float]]


def bench_outputs() -> list[str]:
    """Every committed run's output."""
    files = sorted(BENCH.glob("*.txt"))
    if not files:
        raise MissingData(f"{BENCH.relative_to(REPOSITORY)}: no benchmark output")
    return [path.read_text(encoding="utf-8") for path in files]


def parse(outputs: Sequence[str]) -> tuple[Figures, Figures]:
    """The worlds' and the sheep's figures over the runs: (controller, world, figure) and
    (dog, flock, figure) -> one value a run."""
    worlds: Figures = defaultdict(list)
    sheep: Figures = defaultdict(list)
    for output in outputs:
        for line in output.splitlines():
            if match := WORLD_LINE.match(line):
                for figure in ("ms", "ratio", "per_steps", "steps_ratio"):
                    worlds[match["dog"], match["world"], figure].append(float(match[figure]))
            elif match := SHEEP_LINE.match(line):
                for figure in ("ms", "ratio"):
                    sheep[match["dog"], match["flock"], figure].append(float(match[figure]))
    return worlds, sheep


def span(values: Sequence[float], digits: int) -> str:
    """One value, or the range of the runs' values: `1.04` or `1.01-1.06`."""
    low, high = f"{min(values):.{digits}f}", f"{max(values):.{digits}f}"
    return low if low == high else f"{low}-{high}"


def world_costs() -> dict[str, float]:
    """Each future world's highest rand-dog cost an episode against the paper's world, over the runs."""
    worlds, _ = parse(bench_outputs())
    return {world: max(worlds["rand-dog", world, "ratio"]) for world in WORLDS if world != "paper"}


def worlds_table() -> str:
    """CPU time an episode of each one-dog world of scenarios/future/ against the paper's."""
    worlds, _ = parse(bench_outputs())
    runs = len(worlds["rand-dog", "paper", "ms"])
    lines = [
        "| world | rand-dog, per episode | Strömbom, per episode | Strömbom, per 1,000 steps run |",
        "| --- | --- | --- | --- |",
    ]
    for world, label in WORLDS.items():
        if world == "paper":
            cells = [
                f"{span(worlds[dog, world, figure], 3)} ms (x1.00)"
                for dog, figure in (("rand-dog", "ms"), ("strombom", "ms"), ("strombom", "per_steps"))
            ]
        else:
            cells = [
                f"x{span(worlds[dog, world, figure], 2)}"
                for dog, figure in (("rand-dog", "ratio"), ("strombom", "ratio"), ("strombom", "steps_ratio"))
            ]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", f"Over {runs} runs of the benchmark (a range where they differ)."]
    return "\n".join(lines) + "\n"


def sheep_table() -> str:
    """CPU time an episode of the paper's sheep against a random sheep program, by dog."""
    _, sheep = parse(bench_outputs())
    lines = ["| dog | paper sheep | sheep program | ratio |", "| --- | --- | --- | --- |"]
    for dog, label in DOGS.items():
        paper, program = (span(sheep[dog, flock, "ms"], 2) for flock in ("paper sheep", "sheep program"))
        lines.append(f"| {label} | {paper} ms | {program} ms | x{span(sheep[dog, 'sheep program', 'ratio'], 1)} |")
    return "\n".join(lines) + "\n"
