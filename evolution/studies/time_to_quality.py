"""One figure of best fitness against CPU seconds, for sweeps run side by side on one machine.

    python -m evolution.study time-to-quality docs/sweeps/cost/paper_beside_size_limit \
        docs/sweeps/cost/shipped_size_limit --out docs/sweeps/cost/time_to_quality.png

Each SWEEP is a sweep folder (`sweep.json`) or a folder of per-seed sweep folders
(`seed-<N>/sweep.json`). Every seed's curve (the best of each generation on the sweep's
validation episodes) is drawn against the run's CPU seconds when that generation ended, one
colour a sweep, one line style a seed, with the paper's, simple-dog's and Strömbom's lines of
the first sweep. The figure is written atomically. With --check it draws nothing and says
which curves it would draw.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from ..runs.errors import RunError
from ..runs.figures import save_figure
from .command import study_parser
from .sweeps import reference_lines

STYLES = ["-", "--", ":", "-."]


def sweep_files(folder: Path) -> list[Path]:
    """The sweep.json files of a sweep folder: its own, or one a seed folder's."""
    if (folder / "sweep.json").is_file():
        return [folder / "sweep.json"]
    found = sorted(folder.glob("seed-*/sweep.json"))
    if not found:
        raise RunError(f"{folder}: no sweep.json, and no seed-<N>/sweep.json in it")
    return found


def load_sweep(folder: Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """A sweep folder's summary (of its first file) and every seed's entry."""
    summaries, seeds = [], []
    for path in sweep_files(folder):
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            summaries.append(data["summary"])
            seeds.extend(data["seeds"])
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise RunError(f"{path}: not a sweep.json ({error})") from error
    timed = [seed for seed in seeds if seed.get("mean") is not None and seed.get("curve") and seed.get("curve_cpu")]
    if not timed:
        raise RunError(f"{folder}: no finished seed has a curve with CPU seconds (swept before they were recorded?)")
    return summaries[0], timed


def figure_of(sweeps: list[tuple[dict[str, Any], list[dict[str, Any]]]]) -> Figure:
    """Every seed's curve of every sweep against its CPU seconds, on one axes."""
    figure = Figure(figsize=(8, 4.5), dpi=100)
    axes = figure.subplots()
    colours = [f"C{index}" for index in range(len(sweeps))]
    for (summary, seeds), colour in zip(sweeps, colours, strict=True):
        for place, seed in enumerate(seeds):
            label = f"{summary['scenario']}, seed {seed['seed']} ({seed['mean']:.3f})"
            axes.plot(
                seed["curve_cpu"],
                seed["curve"],
                color=colour,
                linestyle=STYLES[place % len(STYLES)],
                linewidth=0.9,
                label=label,
            )
    first = sweeps[0][0]
    reference_lines(axes, first["paper"], first.get("simple_dog"), first.get("strombom"))
    axes.set(
        xlabel="the run's CPU seconds",
        ylabel="best of generation (validation episodes)",
        ylim=(0, 1),
        title="time to quality, side by side",
    )
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7, loc="lower right")
    figure.tight_layout()
    return figure


def build_parser() -> argparse.ArgumentParser:
    """The study's arguments."""
    parser = study_parser("time-to-quality", __doc__)
    parser.add_argument("sweeps", type=Path, nargs="+", metavar="SWEEP", help="a sweep folder")
    parser.add_argument("--out", type=Path, required=True, help="the figure to write (.png)")
    parser.add_argument("--check", action="store_true", help="draw nothing: say which curves it would draw")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Draw the figure of the sweeps given."""
    args = build_parser().parse_args(argv)
    sweeps = [load_sweep(folder) for folder in args.sweeps]
    if args.check:
        for folder, (summary, seeds) in zip(args.sweeps, sweeps, strict=True):
            print(f"{folder}: {summary['scenario']}, seeds {', '.join(str(seed['seed']) for seed in seeds)}")
        return 0
    save_figure(figure_of(sweeps), args.out)
    print(f"wrote {args.out}")
    return 0
