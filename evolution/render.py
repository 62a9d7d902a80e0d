"""`python -m evolution.render`: a picture of one episode of a saved program or a baseline.

    python -m evolution.render scenarios/one_dog.yaml --controller simple-dog --out simple-dog.gif

`.png` is a still of the last frame with the whole episode's trails (like the paper's
Figure 1); `.gif` and `.mp4` animate the episode (MP4 needs ffmpeg on PATH).
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Sequence
from pathlib import Path

from shepherd_pymunk.outputs.atomic import check_writable
from shepherd_pymunk.pictures.render import FORMATS, RenderError, check_output, render_episode
from shepherd_pymunk.scenario.schema import Simulation, int_bounds

from .cli import ControllerRequest, UserError, add_controller_arguments, checked_count, run_command

DEFAULT_SIZE = "600x600"
MAX_SIDE = 4096
#: The most animation frames a second (a GIF's frames last whole hundredths of a second).
MAX_FPS = 100


def build_parser() -> argparse.ArgumentParser:
    """The command line of `python -m evolution.render`."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.render",
        description="Draw one episode of a saved program or a baseline: a still (.png) or an animation "
        "(.gif, .mp4 with ffmpeg).",
    )
    add_controller_arguments(parser)
    parser.add_argument("--size", default=DEFAULT_SIZE, metavar="WxH", help=f"pixels (default {DEFAULT_SIZE})")
    parser.add_argument(
        "--fps", type=int, default=25, metavar="N", help=f"animation frames a second, 1 to {MAX_FPS} (default 25)"
    )
    parser.add_argument(
        "--stride", type=int, default=1, metavar="K", help="animate every K-th step (default 1: every step)"
    )
    parser.add_argument("--out", required=True, metavar="FILE", help=f"the picture: {', '.join(FORMATS)}")
    return parser


def parse_size(text: str) -> tuple[int, int]:
    """`WxH` as (width, height) pixels, each 16 to MAX_SIDE; UserError otherwise."""
    match = re.fullmatch(r"(\d+)[xX](\d+)", text.strip())
    size = (int(match.group(1)), int(match.group(2))) if match else None
    if size is None or not all(16 <= side <= MAX_SIDE for side in size):
        raise UserError(f"--size: expected WxH with each side 16 to {MAX_SIDE} pixels (got {text!r})")
    return size


def main(argv: Sequence[str] | None = None) -> int:
    """Run one episode and draw it to --out; 0 on success."""
    args = build_parser().parse_args(argv)
    size = parse_size(args.size)
    checked_count("--fps", args.fps, 1, MAX_FPS)
    checked_count("--stride", args.stride, 1, int_bounds(Simulation, "steps")[1])  # at most an episode's steps
    try:
        check_output(args.out, size)
        check_writable(args.out)
        request = ControllerRequest.from_arguments(args)
        results, trajectories = request.run_recorded(1)
        path = render_episode(
            request.scenario,
            trajectories,
            Path(args.out),
            size=size,
            fps=args.fps,
            stride=args.stride,
            title=" · ".join(
                part for part in (request.name, request.against, request.scenario.name, f"seed {request.seed}") if part
            ),
        )
    except RenderError as error:
        raise UserError(str(error)) from None
    print(f"{request.title(1)}: captured {int(results.captured[0])}/{int(results.flocks[0])}")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    run_command(main)
