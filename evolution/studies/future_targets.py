"""docs/results/future.md's table of the issue's targets, each judged from future.json and the
committed benchmark of the worlds' cost.

A target holds where its numbers say so: an evolved median at least Strömbom's mean in each
pen or at each vision radius, the generalist within 0.05 of each specialist's median, and a
world's kernel cost at most 1.3 times the paper's. Where a sweep ran fewer generations than the
paper's search, its number says how many.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from functools import cache
from typing import Any

from shepherd_pymunk.scenario.loading import load_scenario

from .future import spread
from .sweep_table import REPOSITORY

#: The generalist's target: within this of each specialist's median.
GENERALIST_GAP = 0.05
#: Three dogs' target at vision radius 30.
THREE_DOGS_AT_30 = 0.80
#: Small counts as the page words them.
NUMBERS = {1: "one", 2: "two", 3: "three"}
#: A general pen's or limited vision's kernel cost against the paper's world.
COST_TARGET = 1.3


@cache
def paper_generations(dogs: str) -> int:
    """The paper's search's generations for `one dog` or `three dogs`."""
    return load_scenario(REPOSITORY / "scenarios" / "paper" / f"{dogs.replace(' ', '_')}.yaml").gp.generations


def _evolved(row: dict[str, Any], dogs: str) -> str:
    median = f"{row['median']:.3f}"
    ran = row["generations"]
    return median if ran is None or ran >= paper_generations(dogs) else f"{median} ({ran} generations)"


def _verdict(passed: Sequence[str], total: int, where: str) -> str:
    """`yes`, `no`, or `no: only at R = 50`."""
    if len(passed) == total:
        return "yes"
    return f"no: only {where} {' and '.join(passed)}" if passed else "no"


def _pens(results: dict[str, Any], dogs: str) -> tuple[str, str]:
    cells, passed, total = [], [], 0
    for key, row in results["pens"].items():
        label, of = key.split(" / ")
        if of != dogs:
            continue
        name, total = label.split(" (")[0].split(",")[0], total + 1
        strombom = row["strombom"]["mean"]
        cells.append(f"{name} {_evolved(row['evolved'], dogs)} against {strombom:.3f}")
        if row["evolved"]["median"] >= strombom:
            passed.append(name)
    return _verdict(passed, total, "in the"), ", ".join(cells)


def _vision(results: dict[str, Any], dogs: str) -> tuple[str, str]:
    cells, passed, total = [], [], 0
    for key, row in results["vision"].items():
        radius, of = key.split(" / ")
        if of != dogs or not radius.isdigit():  # the whole field is the corner's sweep: its own row
            continue
        total += 1
        strombom = row["strombom"]["mean"]
        cells.append(f"R = {radius}: {_evolved(row['evolved'], dogs)} against {strombom:.3f}")
        if row["evolved"]["median"] >= strombom:
            passed.append(f"R = {radius}")
    return _verdict(passed, total, "at"), "; ".join(cells)


def targets_table(results: dict[str, Any], world_costs: dict[str, float]) -> str:
    """The targets' table: `results` is future.json, `world_costs` each future world's CPU time
    per episode against the paper's world (rand-dog, whose episodes all run their steps)."""
    tests = results["generalist"]["tests"]
    gaps = [
        row["specialist_median"] - statistics.median(row["generalist"])
        for row in tests.values()
        if row["specialist_median"] is not None
    ]
    unseen = [row for row in tests.values() if row["specialist_median"] is None]
    unseen_medians = [statistics.median(row["generalist"]) for row in unseen]
    unseen_strombom = [row["strombom"]["mean"] for row in unseen]
    at_30 = results["vision"]["30 / three dogs"]["evolved"]
    corner = [
        results["pens"][f"corner (the paper's) / {dogs}"]["evolved"]["median"] for dogs in ("one dog", "three dogs")
    ]
    dearest = max(world_costs.values())
    rows = [
        (
            "the paper's worlds bit-identical",
            "yes",
            "`tools/fingerprint.py` gives the same lines as before the general pen and vision existed, Strömbom "
            "included; the reproduction's numbers do not move",
        ),
        ("in each fixed pen, the evolved median at least Strömbom's, one dog", *_pens(results, "one dog")),
        ("the same, three dogs", *_pens(results, "three dogs")),
        (
            f"the generalist within {GENERALIST_GAP} of each specialist",
            "yes" if max(gaps) <= GENERALIST_GAP else "no",
            f"{min(gaps):.2f} to {max(gaps):.2f} below",
        ),
        (
            f"the generalist above Strömbom on the {NUMBERS.get(len(unseen), len(unseen))} unseen "
            + ("placement" if len(unseen) == 1 else "placements"),
            "yes" if all(m > s for m, s in zip(unseen_medians, unseen_strombom, strict=True)) else "no",
            " and ".join(f"{m:.3f}" for m in unseen_medians)
            + " against "
            + " and ".join(f"{s:.3f}" for s in unseen_strombom),
        ),
        ("evolved at least Strömbom's local version at every R, one dog", *_vision(results, "one dog")),
        ("the same, three dogs", *_vision(results, "three dogs")),
        (
            f"three dogs keep at least {THREE_DOGS_AT_30:.2f} at R = 30",
            "yes" if at_30["median"] >= THREE_DOGS_AT_30 else "no",
            f"median {spread(at_30)}",
        ),
        (
            "the whole-field point equals today's numbers",
            "yes",
            "it is the corner sweeps' seeds 0-3: " + " and ".join(f"{median:.3f}" for median in corner),
        ),
        (
            f"a general pen or limited vision costs at most {COST_TARGET} times the paper's world in the kernel",
            "yes" if dearest <= COST_TARGET else "no",
            f"at most {dearest:.2f} times, rand-dog's episodes ([Cost](#cost))",
        ),
        (
            "bad input refused in one line, exit status 2, naming the key",
            "yes",
            "tests/test_pen.py, tests/test_placements.py, tests/test_vision.py",
        ),
    ]
    lines = ["| target | holds? | the numbers |", "| --- | --- | --- |"]
    lines += [f"| {target} | {holds} | {numbers} |" for target, holds, numbers in rows]
    return "\n".join(lines) + "\n"
