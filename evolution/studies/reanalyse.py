"""Simplify finished runs' best programs, choose their readable dogs again and measure
Strömbom beside them, with this version.

    python -m evolution.study reanalyse runs/readable_one_dog-seed-9 docs-sweep/seed-8/seed-8

For runs finished before the exact simplifier, the readable dog's rule or the baseline check
(summary.json `baseline`: did the seed fail?) changed: rewrites each run's best_simplified.txt,
readable.txt and those entries of summary.json as a run started now writes them
(`evolution.runs.runner.reanalyse`); evolution, the best and its measurement are left as they
are. Prints one line a run: the simplified best's size and the
readable dog's size, lines and fitness, and Strömbom's mean beside the best, before and after.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..runs.rundir import SUMMARY
from ..runs.runner import reanalyse
from .command import study_parser


def _described(summary: dict[str, Any]) -> str:
    readable, baseline = summary.get("readable"), summary.get("baseline")
    best = f"best simplified {summary['best_simplified_size']} nodes"
    if baseline:
        best += f", {'beats' if baseline['beaten'] else 'below'} {baseline['controller']}'s {baseline['mean']:.4f}"
    if not readable:
        return best
    return f"{best}, readable {readable['size']} nodes, {readable['lines']} lines, {readable['fitness']['mean']:.4f}"


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("reanalyse", __doc__)
    parser.add_argument("runs", type=Path, nargs="+", metavar="RUN", help="a finished run's folder")
    parser.add_argument("--workers", type=int, help="threads of the batch engine (default: all)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Reanalyse every run folder given, printing what changed."""
    args = build_parser().parse_args(argv)
    for run in args.runs:
        before = json.loads((run / SUMMARY).read_text(encoding="utf-8")) if (run / SUMMARY).is_file() else None
        after = reanalyse(run, args.workers)
        print(f"{run}: {_described(before) if before else '-'} -> {_described(after)}", flush=True)
    return 0
