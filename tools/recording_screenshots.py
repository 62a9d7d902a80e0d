"""Screenshots of recordings in the Rerun web viewer, for docs/recordings.md.

    python tools/recording_screenshots.py [--out docs/images] [--run RUN_DIR]

Records simple-dog on scenarios/paper/one_dog.yaml (2 episodes, seed 3, as
`python -m evolution.replay ... --episodes 2 --seed 3` does), cut at STEP (the viewer opens a
file at its last step), and screenshots it at 1400 x 900 with the code the browser test uses
(shepherd_pymunk.pictures.viewer). With --run, also the run's best.rrd and evolution.rrd as
they are. Prints, per picture, the pixels of each palette colour in the field view and per
visible agent: the issue's legibility targets.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
from pathlib import Path

import numpy as np

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.episodes import Trajectories
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.pictures.palette import CAPTURED_SHEEP, FREE_SHEEP, dog_colour
from shepherd_pymunk.pictures.recording import record_episodes
from shepherd_pymunk.pictures.viewer import FIELD_VIEW, colour_pixels, load, screenshot, showing
from shepherd_pymunk.scenario.loading import load_scenario

REPOSITORY = Path(__file__).resolve().parent.parent
STEP = 269


def cut(trajectories: Trajectories, step: int) -> Trajectories:
    """The trajectories' frames 0..step; a sheep captured later is free throughout."""
    captured_at = np.where(trajectories.captured_at > step, -1, trajectories.captured_at)
    return dataclasses.replace(
        trajectories,
        sheep=trajectories.sheep[:, : step + 1],
        dogs=trajectories.dogs[:, : step + 1],
        dog_velocity=trajectories.dog_velocity[:, : step + 1],
        captured_at=captured_at,
    )


def measure(png: Path, free: int, captured: int, dogs: int) -> str:
    """Pixels of each agent colour in the field view, and per visible agent."""
    pixels = load(png)
    parts = []
    for name, colour, count in (("free sheep", FREE_SHEEP, free), ("captured sheep", CAPTURED_SHEEP, captured)):
        n = colour_pixels(pixels, colour, FIELD_VIEW)
        parts.append(f"{name}: {n} px / {count} = {n / max(count, 1):.0f}")
    for dog in range(dogs):
        n = colour_pixels(pixels, dog_colour(dog), FIELD_VIEW)
        parts.append(f"dog {dog} (disc and arrow): {n} px")
    return "; ".join(parts)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=REPOSITORY / "docs" / "images")
    parser.add_argument("--run", type=Path, help="a run directory: also screenshot its best.rrd and evolution.rrd")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    scenario = load_scenario(REPOSITORY / "scenarios" / "paper" / "one_dog.yaml")
    controller = load_controller("simple-dog", scenario)
    trajectories = run_episodes(scenario, controller, 2, seed=3, trajectories=True).trajectories
    shown = cut(trajectories, STEP)
    with tempfile.TemporaryDirectory() as folder:
        recording = record_episodes(
            scenario, shown, Path(folder) / "simple.rrd", title=f"simple-dog, seed 3, cut at step {STEP}"
        )
        png = args.out / f"after-simple-dog-step-{STEP}.png"
        result = screenshot(recording, png, ready=showing(FREE_SHEEP))
    free = int(shown.free(0, STEP).sum())
    print(f"{png}: {len(result.errors)} console errors; {measure(png, free, scenario.sheep.count - free, 1)}")
    for name in ("best.rrd", "evolution.rrd") if args.run else ():
        png = args.out / f"{Path(name).stem}.png"
        result = screenshot(args.run / name, png)
        print(f"{png}: {len(result.errors)} console errors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
