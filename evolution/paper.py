"""`python -m evolution.paper`: every experiment of the paper, and a report beside its numbers.

    python -m evolution.paper --out paper-report          # the full reproduction
    python -m evolution.paper --quick --out paper-quick   # the same code path, small sizes

The command reads its arguments and calls `evolution.studies.reproduction.reproduce`: the
experiments of experiments.py's table, each stored in `results.json` as it finishes (a
failure of one keeps the others, `--resume` skips what is done), then `REPORT.md` and the
figures, rebuilt from `results.json` alone.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from .cli import add_seed_argument, checked_seed, run_command, study_status
from .studies.reproduction import reproduce


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.paper", description="Reproduce the paper's experiments and write a report."
    )
    parser.add_argument("--out", default="paper-report", help="report folder (default: paper-report)")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="small populations, few generations and episodes: the same code path at a fraction of the cost",
    )
    add_seed_argument(parser, "seed of every experiment (default 1)")
    parser.add_argument("--resume", action="store_true", help="keep finished experiments in --out and run the rest")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the reproduction; 0 if every experiment finished, 1 if any failed."""
    args = build_parser().parse_args(argv)
    seed = checked_seed(args.seed)
    seed = 1 if seed is None else seed
    out = Path(args.out)
    failed = reproduce(out, quick=args.quick, seed=seed, resume=args.resume)
    print(f"report: {out / 'REPORT.md'}")
    return study_status(failed, "see REPORT.md; rerun with --resume")


if __name__ == "__main__":
    run_command(main)
