"""Where the two engines' episodes part (`python -m evolution.study divergence`): each
episode run from the same seed in the kernel and in pymunk, compared frame by frame.

    python -m evolution.study divergence scenarios/paper/three_dogs.yaml --controller strombom

For each episode it prints the first frame at which an agent's position differs between the
engines by more than `NOISE` (the engines share every rule but fence contact, so until then
they agree to the last bit), which agent, its distance to the nearest fence at the
frame before, and both engines' moves into that frame; then how many episodes parted where
pymunk's contact could reach a fence.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError
from shepherd_pymunk.world.geometry import ALONG_X, ALONG_Y, HIGH, LINE, LOW, NORMAL_X, NORMAL_Y, pen_fences

from ..runs.errors import RunError
from .command import study_parser

NOISE = 1e-9  # far above float noise, far below any move: positions agree bit for bit until contact


@dataclass(frozen=True)
class Parting:
    """The first frame at which episode `episode`'s engines disagree, on agent `agent`
    (`dog` or `sheep` and its index), `fence` from the nearest fence the frame before, and
    `reach` how near a fence pymunk can stop it in that step (its step length in the kernel
    plus pymunk's contact distance, fence_radius + agent_radius)."""

    episode: int
    frame: int
    agent: str
    index: int
    fence: float
    reach: float
    kernel: tuple[np.ndarray, np.ndarray]
    pymunk: tuple[np.ndarray, np.ndarray]


def fence_distance(scenario: Scenario, point: np.ndarray) -> float:
    """The distance from `point` to the nearest fence: the field's sides, and each fence row
    of the (first) pen as the segment its extent spans (its ends count: pymunk's are round)."""
    x, y = float(point[0]), float(point[1])
    nearest = min(x, scenario.field.width - x, y, scenario.field.height - y)
    fences, starts = pen_fences(scenario)
    for row in fences[starts[0] : starts[1]]:
        across, along = row[NORMAL_X] * x + row[NORMAL_Y] * y, row[ALONG_X] * x + row[ALONG_Y] * y
        beyond = along - min(max(along, row[LOW]), row[HIGH])
        nearest = min(nearest, math.hypot(across - row[LINE], beyond))
    return nearest


def partings(scenario: Scenario, controller: str, episodes: int, seed: int) -> list[Parting | None]:
    """Each episode's first Parting (None if the engines play it identically)."""
    dog = load_controller(controller, scenario)
    tracks = [
        run_episodes(scenario, dog, episodes, seed=seed, engine=engine, trajectories=True).trajectories
        for engine in ("kernel", "pymunk")
    ]
    contact = scenario.pymunk.fence_radius + scenario.pymunk.agent_radius
    found: list[Parting | None] = []
    for e in range(episodes):
        first = None
        for agent, kernel, pymunk in (
            ("dog", tracks[0].dogs[e], tracks[1].dogs[e]),
            ("sheep", tracks[0].sheep[e], tracks[1].sheep[e]),
        ):
            gap = np.abs(kernel - pymunk).max(axis=2)  # (frames, agents)
            frames = np.nonzero(gap.max(axis=1) > NOISE)[0]
            if len(frames) and (first is None or frames[0] < first.frame):
                t = int(frames[0])
                i = int(gap[t].argmax())
                distance = fence_distance(scenario, kernel[t - 1, i])
                step = float(np.hypot(*(kernel[t, i] - kernel[t - 1, i])))
                first = Parting(
                    e,
                    t,
                    agent,
                    i,
                    distance,
                    contact + step,
                    (kernel[t - 1, i], kernel[t, i]),
                    (pymunk[t - 1, i], pymunk[t, i]),
                )
        found.append(first)
    return found


def report(found: list[Parting | None]) -> str:
    """One line per episode, then the count of episodes that parted within reach of a fence."""
    lines = []
    for e, parting in enumerate(found):
        if parting is None:
            lines.append(f"episode {e}: identical")
            continue
        (k0, k1), (_, p1) = parting.kernel, parting.pymunk
        where = f"frame {parting.frame}, {parting.agent} {parting.index}, {parting.fence:.2f} from a fence"
        moves = f"from {_point(k0)} the kernel to {_point(k1)}, pymunk to {_point(p1)}"
        lines.append(f"episode {e}: {where}: {moves}")
    parted = [p for p in found if p is not None]
    near = sum(p.fence <= p.reach for p in parted)
    lines.append(f"{near} of {len(parted)} episodes that part do so within reach of a fence (pymunk's contact)")
    return "\n".join(lines) + "\n"


def _point(p: np.ndarray) -> str:
    return f"({p[0]:.3f}, {p[1]:.3f})"


def build_parser() -> argparse.ArgumentParser:
    """The tool's arguments."""
    parser = study_parser("divergence", __doc__)
    parser.add_argument("scenario", type=Path, metavar="SCENARIO", help="scenario YAML file")
    parser.add_argument(
        "--controller", default="strombom", help="a baseline's name or a program file (default strombom)"
    )
    parser.add_argument("--episodes", type=int, default=10, metavar="N", help="episodes (default 10)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the episodes (default 0)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Print where each episode's engines part."""
    args = build_parser().parse_args(argv)
    if args.episodes < 1 or args.seed < 0:
        raise RunError(f"--episodes must be >= 1 and --seed >= 0 (got {args.episodes}, {args.seed})")
    try:
        scenario = load_scenario(args.scenario)
        found = partings(scenario, args.controller, args.episodes, args.seed)
    except (ScenarioError, ProgramError) as error:
        raise RunError(str(error)) from None
    print(report(found), end="")
    return 0


if __name__ == "__main__":  # until `python -m evolution.study divergence` runs it
    try:
        raise SystemExit(main())
    except RunError as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(2) from None
