"""Try early-stopping rules on finished runs, exactly as a run with them would stop.

    python -m evolution.study stop-rule RUN... --out curves.json     # measure, then print the grid
    python -m evolution.study stop-rule --curves curves.json --min-delta 0.005,0.01 --after 20,30

Each RUN is a sweep's run folder (`DIR/seed-<N>/seed-<N>`: its scenario.yaml,
generation_bests.txt and cpu_seconds.json) or a run folder of `evolution.run` (its checkpoint
holds each generation's best, its logbook the seconds of each). Every generation's best is measured as a run with
`gp.stop_after` measures it (`stop_curve_fitness`: the scenario's `gp.stop_episodes` starts of
the stop stream), so the curves are the ones such a run computes. Since stopping changes
nothing before the stop, the generation at which each rule (`gp.stop_min_delta`,
`gp.stop_after`) stops each run is exact; printed with the curve's highest point then and the
run's CPU seconds when that generation ended (the curve's own cost not included), one line a
rule, and the median of those seconds over the runs. The curves are written atomically to
`--out` as JSON, to try other rules with `--curves` without measuring again.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.outputs.atomic import write_text_atomic

from ..gp.algorithm import stop_generation
from ..gp.fitness import LocalBackend, stop_curve_fitness
from ..runs.errors import RunError
from ..runs.rundir import LOGBOOK_CSV, load_checkpoint, read_scenario
from .command import numbers, study_parser
from .sweeps import BESTS, CPU


def bests_and_clocks(run: Path) -> tuple[list[str], list[float]]:
    """Each generation's best program and the run's seconds when that generation ended: a
    sweep's run folder keeps them in generation_bests.txt and cpu_seconds.json (CPU seconds);
    a run folder of `evolution.run` in its checkpoint and its logbook (the seconds of each
    generation, added up: the run's own clock, which is its CPU time on one thread alone)."""
    try:
        if (run / BESTS).is_file():
            texts = (run / BESTS).read_text(encoding="utf-8").splitlines()
            return texts, [c for _, c in json.loads((run / CPU).read_text(encoding="utf-8"))["generations"]]
        with open(run / LOGBOOK_CSV, encoding="utf-8", newline="") as handle:
            seconds = [float(row["seconds"]) for row in csv.DictReader(handle)]
    except (OSError, ValueError, KeyError) as error:
        raise RunError(f"{run}: not a sweep's run folder nor a run's ({error})") from None
    return list(load_checkpoint(run).bests), list(itertools.accumulate(seconds))


def measure_run(run: Path, workers: int | None = None) -> dict[str, Any]:
    """One run's curve as the stop rule measures it, with its seconds at each generation's end."""
    scenario = read_scenario(run)
    texts, clocks = bests_and_clocks(run)
    distinct = list(dict.fromkeys(texts))  # each program measured once, as a run does
    values = stop_curve_fitness(
        LocalBackend(scenario, workers), scenario, [program_from_text(t, scenario) for t in distinct]
    )
    value_of = dict(zip(distinct, values.tolist(), strict=True))
    return {
        "run": str(run),
        "seed": scenario.seed,
        "curve": [value_of[t] for t in texts],
        "cpu": clocks,
    }


def read_curves(path: Path) -> list[dict[str, Any]]:
    """Curves written by `--out`; RunError for a file that does not hold them."""
    try:
        curves = json.loads(path.read_text(encoding="utf-8"))
        for entry in curves:
            if not entry["curve"] or len(entry["curve"]) != len(entry["cpu"]) or not isinstance(entry["seed"], int):
                raise ValueError("a run's curve and CPU seconds must be as long as each other, and not empty")
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise RunError(f"{path}: not the curves of the stop-rule study's --out ({error})") from None
    return curves


def grid(curves: Sequence[dict[str, Any]], min_deltas: Sequence[float], afters: Sequence[int]) -> list[str]:
    """One line a rule: where it stops each run, the curve's highest point then, the CPU seconds, and their median."""
    lines = []
    for min_delta in min_deltas:
        for after in afters:
            cells, seconds = [], []
            for entry in curves:
                curve = entry["curve"]
                stop = stop_generation(curve, after, min_delta)
                last = len(curve) - 1 if stop is None else stop
                seconds.append(entry["cpu"][last])
                where = "never" if stop is None else f"after {stop}"
                cells.append(f"seed {entry['seed']}: {where}, {max(curve[: last + 1]):.3f}, {seconds[-1]:.0f} s")
            lines.append(
                f"{min_delta:g}, {after}: " + " | ".join(cells) + f" | median {statistics.median(seconds):.0f} s"
            )
    return lines


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("stop-rule", __doc__)
    parser.add_argument(
        "runs", nargs="*", type=Path, help="run folders: a sweep's (DIR/seed-<N>/seed-<N>) or evolution.run's"
    )
    parser.add_argument("--curves", type=Path, help="curves measured before (--out of an earlier call)")
    parser.add_argument("--out", type=Path, help="write the measured curves here (JSON)")
    parser.add_argument("--min-delta", default="0,0.005,0.01,0.015,0.02", help="the stop_min_delta values to try")
    parser.add_argument("--after", default="10,15,20,25,30,35,40,50", help="the stop_after values to try")
    parser.add_argument("--workers", type=int, default=None, help="threads of the batch engine (default: all)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """The command line: measure runs (or read measured curves), print the grid of rules."""
    args = build_parser().parse_args(argv)
    min_deltas, afters = numbers(args.min_delta, float, "--min-delta"), numbers(args.after, int, "--after")
    if bool(args.runs) == bool(args.curves):
        raise RunError("give run folders or --curves, one of the two")
    if args.curves:
        curves = read_curves(args.curves)
    else:
        curves = [measure_run(run, args.workers) for run in args.runs]
        if args.out:
            write_text_atomic(args.out, json.dumps(curves) + "\n")
    print("\n".join(grid(curves, min_deltas, afters)))
    return 0
