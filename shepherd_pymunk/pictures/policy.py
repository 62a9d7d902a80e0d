"""Pictures of what a controller does, drawn on the field as `render` draws it.

`draw_policy`: the force a dog's program gives (its direction, as the engines take it: a
non-finite component is 0) over the dog's own position, for a few nearest-sheep positions,
each arrow coloured by the case of the readable form (`readable.py`) that decides it.
`draw_behaviour`: over many recorded episodes, where each dog spends its time while they
run, and the path of the free flock's centre of mass in a few of them. `draw_program`: both, for
a program on episodes it plays (what `evolution.explain` and the gallery draw). matplotlib's
object API; files written atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LinearSegmentedColormap, PowerNorm
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..analysis.readable import Tree, case_of
from ..controllers.forces import controls_workspace, dog_forces
from ..controllers.kinds import Controller
from ..controllers.program import Program
from ..engines.episodes import NEVER, Trajectories
from ..engines.simulate import run_episodes
from ..scenario.schema import Scenario
from ..world.geometry import build_world
from ..world.rules import dog_features, forget, remember
from .palette import CENTRE_OF_MASS, dog_colour, rgb
from .png import save_png
from .render import DPI, SHEEP_EDGE, draw_field

GRID = 21  # arrows along each side of a panel
HEAT_BINS = 50
PATHS = 5  # centre-of-mass paths drawn
# Cases by colour: tab20's ten strong colours, then its ten light ones.
CASE_COLOURS = [colormaps["tab20"](i) for i in (*range(0, 20, 2), *range(1, 20, 2))]
BEHAVIOUR_EPISODES = 200  # the episodes behaviour.png records, at most


def draw_program(
    scenario: Scenario,
    program: Program,
    tree: Tree,
    out: Path,
    name: str,
    *,
    episodes: int,
    seed: int,
    engine: str,
    sheep: Controller | None = None,
) -> None:
    """Record `episodes` episodes of `program` (from `seed`, on `engine`, against `sheep`) and
    draw `out`/policy.png and `out`/behaviour.png, titled with `name`."""
    recorded = run_episodes(
        scenario, program, episodes, seed=seed, engine=engine, trajectories=True, sheep=sheep
    ).trajectories
    assert recorded is not None
    draw_policy(
        scenario,
        program,
        tree,
        representative_others(recorded),
        out / "policy.png",
        f"{name}: the dog's force (direction) by case",
    )
    draw_behaviour(scenario, recorded, out / "behaviour.png", f"{name}: where the dogs are over {episodes} episodes")


def panel_sheep(scenario: Scenario) -> list[tuple[float, float]]:
    """The nearest-sheep positions of the policy panels: two in the flock's half, one in
    the other half, one just out of the pen's entrance (all outside the pen)."""
    width, height, pen = scenario.field.width, scenario.field.height, scenario.placed(0).pen
    (ex, ey), (ox, oy) = pen.entrance_midpoint, pen.outward
    before_pen = (min(width, max(0.0, ex + ox * 0.15 * width)), min(height, max(0.0, ey + oy * 0.15 * height)))
    return [
        (0.75 * width, 0.25 * height),
        (0.75 * width, 0.75 * height),
        (0.35 * width, 0.75 * height),
        before_pen,
    ]


def draw_policy(
    scenario: Scenario, program: Program, tree: Tree, others: np.ndarray, path: str | Path, title: str
) -> Path:
    """Draw the force of dog 0 over its position, one panel per `panel_sheep` position (the
    only sheep, so also the centre of mass), the other dogs at `others` (dogs - 1, 2); the
    arrows' colours are the cases of `tree`. Returns the path."""
    width, height = scenario.field.width, scenario.field.height
    figure = Figure(figsize=(10, 10.8), dpi=DPI, facecolor="white")
    FigureCanvasAgg(figure)
    figure.suptitle(title, fontsize=11)
    seen: set[int] = set()
    for panel, sheep_at in enumerate(panel_sheep(scenario)):
        axes = figure.add_subplot(2, 2, panel + 1)
        draw_field(axes, scenario)
        arrows = policy_arrows(scenario, program, tree, sheep_at, others)
        seen |= set(arrows[:, 4].astype(int))
        _quiver(axes, arrows, min(width, height) / GRID)
        axes.scatter([sheep_at[0]], [sheep_at[1]], s=120, c="white", edgecolors=SHEEP_EDGE, linewidths=1.5, zorder=8)
        for d, (ox, oy) in enumerate(others, start=1):
            axes.scatter([ox], [oy], s=90, color=rgb(dog_colour(d)), edgecolors="black", zorder=8)
        axes.set_title(f"nearest sheep at ({sheep_at[0]:.4g}, {sheep_at[1]:.4g})", fontsize=9)
    handles = [
        Line2D([], [], marker=">", linestyle="", color=_case_colour(case), label=f"case {case}")
        for case in sorted(seen)
    ]
    figure.legend(handles=handles, loc="lower center", ncols=min(8, len(handles)), fontsize=8, frameon=False)
    figure.subplots_adjust(left=0.02, right=0.98, top=0.93, bottom=0.08, wspace=0.05, hspace=0.12)
    return save_png(figure, path, DPI)


def policy_arrows(
    scenario: Scenario, program: Program, tree: Tree, sheep_at: tuple[float, float], others: np.ndarray
) -> np.ndarray:
    """Rows (x, y, fx, fy, case) for dog 0 at the centre of each of GRID x GRID cells of the
    field, one sheep at `sheep_at`, the other dogs at `others`: the force as the engines'
    rule computes it (`rules.dog_forces`), and the case the dog's features reach."""
    world = build_world(scenario)
    workspace = controls_workspace(world.feature_count, program.stack_size, world.dogs)
    features, force = np.zeros(world.feature_count), np.zeros((world.dogs, 2))
    rng_state = np.zeros(1, dtype=np.uint64)
    sheep, free = np.array([sheep_at]), np.ones(1, dtype=np.bool_)
    rows = []
    for x in (np.arange(GRID) + 0.5) * scenario.field.width / GRID:
        for y in (np.arange(GRID) + 0.5) * scenario.field.height / GRID:
            dogs = np.vstack([[x, y], others])
            forget(world.constants, workspace[2])  # a dog placed here: what it sees now is all it knows
            remember(world.constants, dogs, sheep, free, workspace[2])
            dog_forces(world.constants, program.code, program.code_args, dogs, sheep, free, rng_state, force, workspace)
            dog_features(world.constants, 0, dogs, sheep, free, workspace[2], features)
            rows.append((x, y, force[0, 0], force[0, 1], case_of(tree, features)))
    return np.array(rows)


def _quiver(axes: Axes, arrows: np.ndarray, cell: float) -> None:
    """Arrows (x, y, fx, fy, case) of one length, 0.8 cell: the direction only; a zero force is a dot."""
    x, y, fx, fy, case = arrows.T
    length = np.hypot(fx, fy)
    moving = length > 0
    colours = np.array([_case_colour(int(k)) for k in case])
    scale = 0.8 * cell / np.where(moving, length, 1.0)
    axes.quiver(
        x[moving],
        y[moving],
        (fx * scale)[moving],
        (fy * scale)[moving],
        color=colours[moving],
        angles="xy",
        scale_units="xy",
        scale=1.0,
        width=0.004,
        zorder=6,
    )
    axes.scatter(x[~moving], y[~moving], s=6, color=colours[~moving], zorder=6)


def _case_colour(case: int) -> tuple[float, float, float, float]:
    return CASE_COLOURS[(case - 1) % len(CASE_COLOURS)]


def representative_others(trajectories: Trajectories) -> np.ndarray:
    """Where dogs 1, 2, ... are on average over the recorded episodes: (dogs - 1, 2)."""
    return trajectories.dogs[:, :, 1:].mean(axis=(0, 1))


def draw_behaviour(scenario: Scenario, trajectories: Trajectories, path: str | Path, title: str) -> Path:
    """Draw where each dog is over the frames of the recorded episodes while they run (a heat
    map per dog, each on its own square-root scale; an episode ends at the frame its last sheep is
    penned), and the free flock's centre of mass in the first PATHS episodes. Returns the path."""
    width, height = scenario.field.width, scenario.field.height
    dogs = trajectories.dogs.shape[2]
    figure = Figure(figsize=(6.4 * dogs, 6.2), dpi=DPI, facecolor="white", layout="constrained")
    FigureCanvasAgg(figure)
    running = running_frames(trajectories)
    shares = []
    for dog in range(dogs):
        positions = trajectories.dogs[:, :, dog][running]
        counts, _, _ = np.histogram2d(positions[:, 0], positions[:, 1], bins=HEAT_BINS, range=[[0, width], [0, height]])
        shares.append(counts.T / max(counts.sum(), 1.0))
    for dog, (axes, share) in enumerate(zip(figure.subplots(1, dogs, squeeze=False)[0], shares)):
        draw_field(axes, scenario)
        red, green, blue = rgb(dog_colour(dog))
        heat = LinearSegmentedColormap.from_list(
            f"dog{dog}", [(red, green, blue, 0.0), (red, green, blue, 0.8), (red * 0.4, green * 0.4, blue * 0.4, 1.0)]
        )
        image = axes.imshow(
            np.ma.masked_equal(share, 0.0),
            extent=(0, width, height, 0),
            origin="upper",
            cmap=heat,
            norm=PowerNorm(0.5, vmin=0.0, vmax=float(share.max()) or 1.0),
            zorder=2,
            interpolation="nearest",
        )
        for episode in range(min(PATHS, trajectories.sheep.shape[0])):
            com = centre_of_mass_path(trajectories, episode)
            axes.plot(com[:, 0], com[:, 1], color=rgb(CENTRE_OF_MASS), linewidth=1.2, zorder=4)
            axes.scatter(com[:1, 0], com[:1, 1], s=25, color=rgb(CENTRE_OF_MASS), edgecolors="black", zorder=5)
        bar = figure.colorbar(image, ax=axes, fraction=0.046, pad=0.02)
        bar.set_label("share of the dog's steps in the cell")
        if dogs > 1:
            axes.set_title(f"dog {dog}", fontsize=10)
    figure.suptitle(title, fontsize=11)
    return save_png(figure, path, DPI)


def running_frames(trajectories: Trajectories) -> np.ndarray:
    """Which frames of each episode belong to it, (episodes, frames) bool: up to and including
    the frame its last sheep is penned, or every frame if a sheep stays free (a recording goes
    on after an episode's end, the dogs moving with no sheep left)."""
    captured = trajectories.captured_at[: trajectories.sheep.shape[0]]
    ended = np.where((captured != NEVER).all(axis=1), captured.max(axis=1), trajectories.frames - 1)
    return np.arange(trajectories.frames)[None, :] <= ended[:, None]


def centre_of_mass_path(trajectories: Trajectories, episode: int) -> np.ndarray:
    """The free sheep's centre of mass at each frame of `episode` (NaN once none is free)."""
    free = trajectories.free_track(episode)
    count = free.sum(axis=1)
    total = (trajectories.sheep[episode] * free[:, :, None]).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count[:, None] > 0, total / count[:, None], np.nan)
