"""`python -m evolution.replay`: record a saved program or a baseline as a Rerun file.

Runs fresh episodes of the controller and writes them, with each dog's features, to an
`.rrd` file that `rerun FILE.rrd` opens. `--spawn` also opens the viewer when one can be
shown here (the `rerun` program and a display); otherwise it says why and prints the command.
"""

from __future__ import annotations

import argparse
import os
import shlex
import shutil
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from shepherd_pymunk.outputs.atomic import check_writable
from shepherd_pymunk.pictures.recording import RecordingError, record_episodes
from shepherd_pymunk.scenario.schema import MAX_RECORDED_EPISODES

from .cli import ControllerRequest, UserError, add_controller_arguments, checked_episodes, run_command


def build_parser() -> argparse.ArgumentParser:
    """The command line of `python -m evolution.replay`."""
    parser = argparse.ArgumentParser(
        prog="python -m evolution.replay",
        description="Record a saved program or a baseline on fresh episodes as a Rerun recording (.rrd).",
    )
    add_controller_arguments(parser)
    parser.add_argument(
        "--episodes",
        type=int,
        metavar="N",
        help=f"episodes to record, 1 to {MAX_RECORDED_EPISODES} (default: the scenario's recording.best_episodes)",
    )
    parser.add_argument(
        "--out", metavar="FILE.rrd", help="where to write (default: <controller>-<scenario>.rrd in the current folder)"
    )
    parser.add_argument("--no-features", action="store_true", help="leave out the dogs' features")
    parser.add_argument("--spawn", action="store_true", help="open the Rerun viewer on the file when possible")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Record the episodes, print where they are and how to open them; 0 on success."""
    args = build_parser().parse_args(argv)
    if args.episodes is not None:
        checked_episodes(args.episodes, MAX_RECORDED_EPISODES)
    request = ControllerRequest.from_arguments(args)
    episodes = request.scenario.recording.best_episodes if args.episodes is None else args.episodes
    out = Path(args.out) if args.out else Path(f"{Path(args.controller).stem}-{request.scenario.name}.rrd")
    if out.suffix != ".rrd":
        raise UserError(f"--out: {out}: a Rerun recording must end in .rrd")
    check_writable(out)
    results, trajectories = request.run_recorded(episodes)
    title = request.title(episodes)
    try:
        record_episodes(
            request.scenario,
            trajectories,
            out,
            title=title,
            program_text=request.text,
            features=not args.no_features,
            controller=request.program,
            sheep_controller=request.sheep,
        )
    except RecordingError as error:
        raise UserError(f"{out}: cannot write the recording ({error})") from None
    print(f"{title}: captured fraction {results.mean:.3f} +- {results.sem:.3f}")
    print(f"wrote {out}")
    if args.spawn:
        reason = spawn_viewer(out)
        print("opening the Rerun viewer" if reason is None else f"not opening the viewer: {reason}")
    print(f"open it with: rerun {shlex.quote(str(out))}")
    return 0


def spawn_viewer(path: Path) -> str | None:
    """Open the Rerun viewer on `path` in the background; the reason if it cannot be shown here."""
    viewer = _viewer_program()
    if viewer is None:
        return "the rerun program was not found (it ships with rerun-sdk)"
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    try:
        subprocess.Popen(
            [viewer, str(path)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
    except OSError as error:
        return f"cannot start {viewer} ({error.strerror})"
    return None


def _viewer_program() -> str | None:
    """The `rerun` program beside this Python (a virtualenv's), else the one on PATH."""
    beside = Path(sys.executable).with_name("rerun")
    return str(beside) if beside.is_file() else shutil.which("rerun")


if __name__ == "__main__":
    run_command(main)
