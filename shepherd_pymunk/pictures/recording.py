"""Rerun recordings of episodes and of evolution runs, to review long after the run.

A recording is built from the trajectories an engine returned (the ones the fitness
measured), never from a re-simulation. Every per-step quantity goes out as whole columns,
one `send_columns` call per entity, so the cost grows with the data and not with calls.
Files are written atomically, and read back before they take their place: the `.rrd` appears
complete or not at all.

Entity paths (field units; origin top-left, y down, as in docs/world.md#coordinates and
Rerun's 2D views):

    scenario                                  TextDocument: title, legend, program, scenario
    episode/<i>/field/fences                  LineStrips2D, static: every fence
    episode/<i>/field/pen                     Image, static: the pen's area, filled (a 2 x 2 image
                                              scaled to the pen by its Transform3D)
    episode/<i>/field/entrance                LineStrips2D, static: the pen's open side, dashed,
                                              between two posts
    episode/<i>/field/labels                  Points2D, static: "pen" and "entrance (open)" beside
                                              the geometry they name, never on it
    episode/<i>/status                        Points2D on `step`: the captured count and the
                                              episode's outcome, as a label above the field
    episode/<i>/sheep                         Points2D on `step`; instance s is sheep s throughout;
                                              a captured sheep is drawn in the pen (`drawn_sheep`)
    episode/<i>/dogs                          Points2D on `step`; instance d is dog d throughout
    episode/<i>/dogs/velocity                 Arrows2D on `step`
    episode/<i>/sheep/program_force           Arrows2D on `step`, with a sheep program: the capped
                                              force it adds to each free sheep next step
                                              (`sheep_force_track`), drawn SHEEP_FORCE_ARROW long a unit
    episode/<i>/features/nearest_free_sheep   LineStrips2D on `step`: each dog to its nearest free sheep
    episode/<i>/features/centre_of_mass       Points2D on `step`
    episode/<i>/features/steering_point       Points2D on `step`, one per dog
    episode/<i>/strombom/target               Points2D on `step`, one per dog: a `strombom` dog's target,
                                              coloured and labelled by its mode (collect, drive, idle)
    episode/<i>/captured                      Scalars on `step`: how many sheep are captured, at
                                              the first and last steps and either side of each change

Step t of the `step` timeline is trajectory frame t: 0 is the start, t the state after step
t. Sizes are field units, for the paper's 100 x 100 field, and scale with a larger or smaller
one; a component that rarely changes (the sheep's colours, a label) is logged only at the
steps where it changes, and the viewer shows its latest value; positions are recorded to
1/64 of a unit. Features are drawn only for
the feature groups the scenario enables (what the dog reads), and only while some sheep is
free; a `strombom` controller's decisions likewise come from its own compiled rule on the
recorded positions. An evolution recording holds `scenario`, the statistics
`evolution/<group>/<name>` on the `generation` timeline, and each replay as an episode
subtree at `replay/<generation>/...` with its program text at `replay/<generation>/program`;
a replay's last frame (sheep, dogs, status) is also logged at
its generation on the `generation` timeline, so the default view shows how it ended.
"""

from __future__ import annotations

import os
import uuid
import warnings
from collections.abc import Iterator, Mapping
from contextlib import ExitStack, contextmanager
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.chunk import RrdReader

from ..controllers.forces import sheep_program_forces, sheep_workspace
from ..controllers.kinds import Controller
from ..controllers.program import SheepProgram
from ..controllers.sheep_forces import FORCE_KEYS, SheepForces
from ..controllers.strombom import Strombom
from ..engines.episodes import Trajectories
from ..outputs.atomic import OutputError, atomic_output
from ..scenario.features import feature_offsets
from ..scenario.loading import dump_scenario
from ..scenario.schema import Scenario
from ..world.geometry import build_world, fence_segments, field_points
from ..world.herding import MODES, strombom_target
from ..world.rules import dog_features, forget, remember
from .palette import (
    CAPTURED_SHEEP,
    CENTRE_OF_MASS,
    DOG_COLOURS,
    FIELD,
    FREE_SHEEP,
    NEAREST_FREE_SHEEP,
    PATH,
    SHEEP_PROGRAM_FORCE,
    STEERING_POINT,
)

STEP = "step"
GENERATION = "generation"
APPLICATION_ID = "shepherd-gp"

FENCE = (120, 85, 50)
PEN_FILL = (205, 225, 205, 255)
ENTRANCE = (20, 140, 60)
LABEL = (50, 50, 50)  # a label's text (a point of radius 0 only carries its label)
# Radii and margins in field units for a 100 x 100 field; `_Sizes` scales them to the field.
SHEEP_RADIUS, DOG_RADIUS, MARK_RADIUS, LINE_RADIUS = 0.65, 1.4, 0.9, 0.25
ARROW_RADIUS, FENCE_RADIUS, ENTRANCE_RADIUS, POST_RADIUS = 0.45, 0.45, 0.3, 0.8
FIELD_MARGIN = 6.0
QUANTUM = 64  # positions are recorded to 1/64 of a field unit (`_quantised`)
DASHES = 7  # the entrance is drawn as this many dashes: open, not a fence
# Strömbom's modes, in the order of strombom.MODES: idle, collect, drive, search.
MODE_COLOURS = ((150, 150, 150), (220, 30, 120), (110, 60, 220), (240, 170, 0))
VISION_SEGMENTS = 64  # sides of the polygon drawn for a vision circle
# A velocity arrow reaches where the dog would be 4 steps on: one step is too short to see.
VELOCITY_ARROW_STEPS = 4.0
# A sheep program's force (at most sheep_program.max_force, 0.5 by default) is drawn this many
# field units long per unit of force.
SHEEP_FORCE_ARROW = 10.0

LEGEND = (
    "Sheep: dark blue discs while free, green once captured; a captured sheep is drawn inside "
    "the pen, in the column nearest to where it entered, rows filling from the entrance in the "
    "order of capture (the world itself keeps captured sheep at the pen's corner). "
    f"Dogs: large discs, each its own colour; arrows: velocity, drawn {VELOCITY_ARROW_STEPS:g} steps long. "
    "Above the field: the captured count at this step and the episode's outcome. "
    "Features (the groups the scenario enables): yellow line to the nearest free sheep, "
    "cyan centre of mass, magenta steering point, teal line from the centre of mass to the next "
    "waypoint of its path round the fences. Brown lines: fences, obstacles' sides among them. "
    "Dashed green line between two posts: the pen's open entrance. "
    "A strombom dog's target: pink while it collects a straggler, "
    "violet while it drives the flock, amber while it searches for sheep it cannot see. With `dogs.vision`, "
    "a circle in each dog's colour is what it sees. With a sheep program, red arrows: the force it adds "
    f"to each free sheep next step, {SHEEP_FORCE_ARROW:g} field units long per unit of force."
)


class _Sizes:
    """The drawing's radii and margin for `scenario`'s field: the constants above, scaled."""

    def __init__(self, scenario: Scenario) -> None:
        scale = max(scenario.field.width, scenario.field.height) / 100.0
        self.sheep, self.dog, self.mark, self.line = (
            r * scale for r in (SHEEP_RADIUS, DOG_RADIUS, MARK_RADIUS, LINE_RADIUS)
        )
        self.arrow, self.fence, self.entrance, self.post = (
            r * scale for r in (ARROW_RADIUS, FENCE_RADIUS, ENTRANCE_RADIUS, POST_RADIUS)
        )
        self.margin = FIELD_MARGIN * scale


#: The values of the environment variable RERUN with which rerun-sdk logs nothing.
RERUN_OFF = ("0", "false", "no", "off")


class RecordingError(OutputError):
    """A recording that cannot be written; the message says why, in one line (an output
    error, so every command reports it as one line with exit status 2)."""


def record_episodes(
    scenario: Scenario,
    trajectories: Trajectories,
    path: str | Path,
    *,
    title: str,
    program_text: str | None = None,
    features: bool = True,
    controller: Controller | None = None,
    sheep_controller: Controller | None = None,
) -> Path:
    """Write every episode of `trajectories` to the Rerun file `path`, atomically; return the path.

    Assumes the trajectories come from `scenario` (same sheep, dogs and steps). Episode i
    goes under `episode/<i>`; the default blueprint shows one large 2D view per episode, as
    tabs, with the captured-count plot and the scenario text beside them. `features` adds each dog's
    features, computed by the world's own rule from the recorded positions; a `strombom`
    `controller` adds its mode and target, from its own rule likewise; a sheep program
    `sheep_controller` (the one the trajectories ran against) adds the force it gives each
    free sheep, from its own rule likewise.
    """
    prefixes = [f"episode/{episode}" for episode in range(trajectories.sheep.shape[0])]
    captured = [int(trajectories.captured_count(episode)[-1]) for episode in range(len(prefixes))]
    flocks = [trajectories.flock(episode) for episode in range(len(prefixes))]
    summary = (
        f"Captured per episode: {', '.join(f'{n}/{flock}' for n, flock in zip(captured, flocks))} "
        f"(mean fraction {np.mean(np.divide(captured, flocks)):.3f})."
    )
    with _rrd_file(path) as recording:
        _log_text(recording, "scenario", _describe(scenario, title, summary, program_text, sheep_controller))
        for episode, prefix in enumerate(prefixes):
            # The episode alone, in the world it drew: its pen and its flock.
            placed, one = scenario.drawn(trajectories.pen(episode), flocks[episode]), trajectories.one(episode)
            _log_episode(recording, prefix, placed, one, 0, features, f"episode {episode}")
            if isinstance(controller, Strombom):
                _log_strombom(recording, prefix, placed, controller, one, 0)
            if isinstance(sheep_controller, SheepProgram):
                _log_sheep_force(recording, prefix, placed, sheep_controller, one, 0)
        names = [_episode_name(scenario, trajectories, episode) for episode in range(len(prefixes))]
        views = [_field_view(prefix, name, scenario) for prefix, name in zip(prefixes, names)]
        recording.send_blueprint(
            _blueprint(
                rrb.Tabs(*views, active_tab=0), [_captured_plot(scenario, prefixes), _text_view("scenario")], STEP
            )
        )
    return Path(path)


def _episode_name(scenario: Scenario, trajectories: Trajectories, episode: int) -> str:
    """The tab name of `episode`: its number, and the drawn layout it met."""
    layout = scenario.layout_number(trajectories.pen(episode))
    return f"episode {episode}" if layout is None else f"episode {episode} · layout {layout}"


class EvolutionRecording:
    """The recording of an evolution run (`evolution.rrd`): statistics and replays.

    Statistics are kept in memory and sent as whole columns on `close`; each replay is sent
    as it comes. Nothing appears at `path` until `close` writes it atomically; `abort`
    (or leaving a `with` block by an exception) discards the recording. The blueprint,
    sent on `close`, has a tab per replay and a plot per statistics group.
    """

    def __init__(self, scenario: Scenario, path: str | Path, *, title: str = "evolution") -> None:
        """Start the recording of a run of `scenario`, to be written to `path` on close."""
        self.scenario = scenario
        self.path = Path(path)
        self._series: dict[tuple[str, str], tuple[list[int], list[float]]] = {}
        self._replays: list[int] = []
        self._stack = ExitStack()
        self._recording = self._stack.enter_context(_rrd_file(self.path))
        summary = (
            f"Statistics per generation on the `{GENERATION}` timeline; the best program of a "
            f"generation is replayed every {scenario.recording.every} generations on one fixed "
            f"episode (switch the time panel to `{STEP}` to play a replay)."
        )
        _log_text(self._recording, "scenario", _describe(scenario, title, summary, None))

    def log_generation(self, generation: int, stats: Mapping[str, float]) -> None:
        """Record one generation's statistics, named as in the run's logbook: `max`, `mean`
        (no underscore) are fitness statistics, `size_mean` is `mean` of the group `size`.
        Each group is one plot; a statistic goes to `evolution/<group>/<name>`."""
        for key, value in stats.items():
            group, _, name = key.rpartition("_") if "_" in key else ("fitness", "", key)
            generations, series = self._series.setdefault((group, name), ([], []))
            generations.append(int(generation))
            series.append(float(value))

    def log_replay(self, generation: int, program_text: str, trajectories: Trajectories) -> None:
        """Record the best program of `generation` replayed on one episode (`trajectories` must
        hold exactly one) under `replay/<generation>`, with the program's text. A generation
        replayed again shows the latest replay (every step of every entity is logged anew)."""
        if trajectories.sheep.shape[0] != 1:
            raise ValueError(f"a replay is one episode, got {trajectories.sheep.shape[0]}")
        prefix = f"replay/{generation}"
        placed, one = self.scenario.drawn(trajectories.pen(0), trajectories.flock(0)), trajectories.one(0)
        _log_episode(self._recording, prefix, placed, one, 0, True, f"generation {generation}")
        self._log_outcome(prefix, generation, placed, one)
        _log_text(self._recording, f"{prefix}/program", f"```\n{program_text}\n```")
        if generation not in self._replays:
            self._replays.append(generation)

    def close(self) -> Path:
        """Send the statistics and the blueprint, and write the file in place; return its path."""
        for (group, name), (generations, values) in self._series.items():
            entity = rr.new_entity_path(["evolution", group, name])
            self._recording.log(entity, rr.SeriesLines(names=f"{group} {name}"), static=True)
            self._recording.send_columns(
                entity,
                [rr.TimeColumn(GENERATION, sequence=generations)],
                rr.Scalars.columns(scalars=np.asarray(values)),
            )
        self._recording.send_blueprint(self._blueprint())
        self._stack.close()
        return self.path

    def abort(self) -> None:
        """Discard the recording: `path` is left as it was."""
        error = RecordingError("recording aborted")
        self._stack.__exit__(type(error), error, None)

    def __enter__(self) -> EvolutionRecording:
        """The recording itself; leaving the block closes it, or aborts it on an exception."""
        return self

    def __exit__(self, error_type: type[BaseException] | None, error: BaseException | None, traceback: object) -> None:
        """Close on success, abort on an exception (which goes on)."""
        if error is None:
            self.close()
        else:
            self.abort()

    def _log_outcome(self, prefix: str, generation: int, placed: Scenario, trajectories: Trajectories) -> None:
        """The replay's last frame at `generation` on the `generation` timeline: the statistics'
        timeline then shows how each replay ended (the `step` timeline plays it); `placed` the
        world the episode drew."""
        at = [rr.TimeColumn(GENERATION, sequence=[generation])]
        count = trajectories.captured_count(0)
        free = trajectories.free(0, trajectories.frames - 1)
        sheep = rr.Points2D.columns(
            positions=drawn_sheep(placed, trajectories, 0)[-1],
            colors=np.where(free[:, None], np.uint8(FREE_SHEEP), np.uint8(CAPTURED_SHEEP)),
        )
        self._recording.send_columns(f"{prefix}/sheep", at, sheep.partition([len(free)]))
        dogs = trajectories.dogs[0, -1]
        self._recording.send_columns(f"{prefix}/dogs", at, rr.Points2D.columns(positions=dogs).partition([len(dogs)]))
        label = f"generation {generation}: {_status(count[-1], count[-1], placed.sheep.count)}"
        self._recording.send_columns(f"{prefix}/status", at, rr.Points2D.columns(labels=[label]))

    def _blueprint(self) -> rrb.Blueprint:
        groups = list(dict.fromkeys(group for group, _ in self._series))
        plots: list[rrb.View] = [
            rrb.TimeSeriesView(name=group, origin=rr.new_entity_path(["evolution", group])) for group in groups
        ]
        if not self._replays:
            return _blueprint(rrb.Vertical(*plots), [_text_view("scenario")], GENERATION)
        prefixes = [f"replay/{generation}" for generation in self._replays]
        tabs = [
            rrb.Vertical(
                _field_view(prefix, f"generation {g}", self.scenario),
                _text_view(f"{prefix}/program"),
                row_shares=[6, 1],
                name=f"generation {g}",
            )
            for g, prefix in zip(self._replays, prefixes)
        ]
        side = [*plots, _captured_plot(self.scenario, prefixes), _text_view("scenario")]
        return _blueprint(rrb.Tabs(*tabs, active_tab=len(tabs) - 1), side, GENERATION)


@contextmanager
def _rrd_file(path: str | Path) -> Iterator[rr.RecordingStream]:
    """A fresh recording stream; when the block succeeds, what it logged replaces `path`
    (`write_rrd`). The stream writes to memory, not to a file: rerun's file writer reports a
    full disk only in its own log, so Python writes the bytes and sees every error."""
    # Asked before a stream exists: a disabled stream warns on stderr when it is dropped.
    if os.environ.get("RERUN", "").strip().lower() in RERUN_OFF:
        raise RecordingError("Rerun logging is disabled (the environment sets RERUN=off)")
    recording = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    if not recording.is_enabled():
        raise RecordingError("Rerun logging is disabled (the environment sets RERUN=off)")
    memory = recording.memory_recording()
    try:
        yield recording
        recording.flush()
        data = memory.drain_as_bytes()  # the whole file, its footer included
    finally:
        recording.disconnect()
    write_rrd(path, data)


def write_rrd(path: str | Path, data: bytes) -> None:
    """Write the recording `data` to `path` atomically, after reading it back: OutputError,
    naming the path and why, if it cannot be written or does not read back whole."""
    with atomic_output(path) as temporary:
        temporary.write_bytes(data)
        try:
            with warnings.catch_warnings():  # a file without a footer warns before it fails
                warnings.simplefilter("ignore")
                RrdReader(temporary).store()  # reads the footer's manifest: the file is whole
        except (RuntimeError, ValueError) as error:
            raise OutputError(f"{path}: the recording does not read back whole ({error})") from None


def _describe(
    scenario: Scenario, title: str, summary: str, program_text: str | None, sheep: Controller | None = None
) -> str:
    low, high = scenario.sheep.count_range
    flock = f"{low}" if low == high else f"{low} to {high} (drawn per episode)"
    parts = [
        f"# {title}",
        "",
        f"Scenario `{scenario.name}`: {flock} sheep, {scenario.dogs.count} dog(s), "
        f"{scenario.simulation.steps} steps, features {', '.join(scenario.features)}.",
        "",
        summary,
        "",
        LEGEND,
    ]
    if program_text is not None:
        parts += ["", "## Program", "", "```", program_text, "```"]
    if isinstance(sheep, SheepProgram):
        parts += ["", "## Sheep program", "", "```", sheep.text, "```"]
    if isinstance(sheep, SheepForces):
        parts += ["", "## Sheep coefficients", "", _coefficients(scenario, sheep)]
    parts += ["", "## Scenario", "", "```yaml", dump_scenario(scenario).rstrip(), "```"]
    return "\n".join(parts)


def _coefficients(scenario: Scenario, sheep: SheepForces) -> str:
    """Each of the sheep's coefficients beside the scenario's, as a markdown table."""
    rows = ["| coefficient | these sheep | the scenario's | ratio |", "| --- | --- | --- | --- |"]
    for key, value, scenario_value in zip(FORCE_KEYS, sheep.values, SheepForces.of(scenario.forces).values):
        ratio = f"{value / scenario_value:.2f}" if scenario_value else "-"
        rows.append(f"| {key} | {value:.4g} | {scenario_value:g} | {ratio} |")
    return "\n".join(rows)


def _log_text(recording: rr.RecordingStream, entity: str, markdown: str) -> None:
    recording.log(entity, rr.TextDocument(markdown, media_type=rr.MediaType.MARKDOWN), static=True)


def _log_field(recording: rr.RecordingStream, prefix: str, scenario: Scenario, sizes: _Sizes) -> None:
    pen = scenario.pen
    (ax, ay), (bx, by) = pen.entrance_ends
    (ox, oy), (cx, cy), (mx, my) = pen.outward, pen.centre, pen.entrance_midpoint
    recording.log(
        f"{prefix}/field/fences",
        rr.LineStrips2D(np.array(fence_segments(scenario)), colors=FENCE, radii=sizes.fence),
        static=True,
    )
    recording.log(
        f"{prefix}/field/pen",
        rr.Transform3D(translation=(pen.x, pen.y, 0.0), scale=(pen.size / 2, pen.size / 2, 1.0)),
        static=True,
    )
    recording.log(
        f"{prefix}/field/pen",
        rr.Image(np.full((2, 2, 4), PEN_FILL, dtype=np.uint8), color_model="RGBA", draw_order=-5.0),
        static=True,
    )
    ends = np.linspace(0.0, 1.0, 2 * DASHES)
    points = [(ax + t * (bx - ax), ay + t * (by - ay)) for t in ends]
    dashes = [[points[k], points[k + 1]] for k in range(0, 2 * DASHES - 1, 2)]
    recording.log(
        f"{prefix}/field/entrance",
        rr.LineStrips2D(dashes, colors=ENTRANCE, radii=sizes.entrance),
        static=True,
    )
    recording.log(
        f"{prefix}/field/entrance/posts",
        rr.Points2D([(ax, ay), (bx, by)], colors=ENTRANCE, radii=sizes.post),
        static=True,
    )
    # Each label on an invisible point beside what it names: outside the entrance, inside the
    # pen by its far side.
    inside = pen.size / 2 - 2.0 * sizes.post
    out = (2.5 if oy else 8.0) * sizes.post  # a label is wider than it is tall
    recording.log(
        f"{prefix}/field/labels",
        rr.Points2D(
            [(mx + ox * out, my + oy * out), (cx - ox * inside, cy - oy * inside)],
            colors=LABEL,
            radii=0.0,
            labels=["entrance (open)", "pen"],
            show_labels=True,
        ),
        static=True,
    )


def _log_episode(
    recording: rr.RecordingStream,
    prefix: str,
    scenario: Scenario,
    trajectories: Trajectories,
    episode: int,
    features: bool,
    series_name: str,
) -> None:
    """Log one episode's field, agents, features, status and captured count under `prefix`."""
    frames = trajectories.frames
    sizes = _Sizes(scenario)
    steps = [rr.TimeColumn(STEP, sequence=np.arange(frames))]
    sheep, dogs = _quantised(drawn_sheep(scenario, trajectories, episode)), _quantised(trajectories.dogs[episode])
    n_sheep, n_dogs = sheep.shape[1], dogs.shape[1]
    free = trajectories.free_track(episode)
    dog_colours = np.array([DOG_COLOURS[d % len(DOG_COLOURS)] for d in range(n_dogs)], dtype=np.uint8)

    _log_field(recording, prefix, scenario, sizes)
    recording.log(f"{prefix}/sheep", rr.Points2D.from_fields(radii=sizes.sheep), static=True)
    recording.send_columns(
        f"{prefix}/sheep",
        steps,
        rr.Points2D.columns(positions=sheep.reshape(-1, 2)).partition(np.full(frames, n_sheep)),
    )
    changed = _changes(trajectories.captured_count(episode))
    sheep_colours = np.where(free[changed, :, None], np.uint8(FREE_SHEEP), np.uint8(CAPTURED_SHEEP))
    recording.send_columns(
        f"{prefix}/sheep",
        [rr.TimeColumn(STEP, sequence=changed)],
        rr.Points2D.columns(colors=sheep_colours.reshape(-1, 3)).partition(np.full(len(changed), n_sheep)),
    )
    _log_status(recording, prefix, scenario, trajectories, episode, sizes)
    recording.log(f"{prefix}/dogs", rr.Points2D.from_fields(radii=sizes.dog, colors=dog_colours), static=True)
    recording.send_columns(
        f"{prefix}/dogs", steps, rr.Points2D.columns(positions=dogs.reshape(-1, 2)).partition(np.full(frames, n_dogs))
    )
    arrows = trajectories.dog_velocity[episode] * (scenario.simulation.dt * VELOCITY_ARROW_STEPS)
    recording.log(
        f"{prefix}/dogs/velocity", rr.Arrows2D.from_fields(colors=dog_colours, radii=sizes.arrow), static=True
    )
    recording.send_columns(
        f"{prefix}/dogs/velocity",
        steps,
        rr.Arrows2D.columns(origins=dogs.reshape(-1, 2), vectors=arrows.reshape(-1, 2)).partition(
            np.full(frames, n_dogs)
        ),
    )
    radius = trajectories.vision(episode)  # the episode's own, drawn with dogs.vision: [low, high]
    if radius is not None:
        _log_vision(recording, prefix, radius, dogs, dog_colours, steps, sizes.arrow / 2)
    if features:
        _log_features(recording, prefix, scenario, trajectories, episode, steps, free, sizes)
    count = trajectories.captured_count(episode)
    corners = _corners(count)  # the plot's staircase needs only its corners
    recording.log(f"{prefix}/captured", rr.SeriesLines(names=series_name), static=True)
    recording.send_columns(
        f"{prefix}/captured",
        [rr.TimeColumn(STEP, sequence=corners)],
        rr.Scalars.columns(scalars=count[corners].astype(np.float64)),
    )


def _log_vision(
    recording: rr.RecordingStream,
    prefix: str,
    radius: float,
    dogs: np.ndarray,
    colours: np.ndarray,
    steps: list[rr.TimeColumn],
    width: float,
) -> None:
    """Each dog's vision circle (`dogs.vision`): a static circle, moved with the dog by a
    translation a step (two numbers a step, not the circle's points)."""
    angles = np.linspace(0.0, 2.0 * np.pi, VISION_SEGMENTS + 1)
    circle = radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    for dog in range(dogs.shape[1]):
        entity = f"{prefix}/dogs/vision/{dog}"
        recording.log(entity, rr.LineStrips2D([circle], colors=colours[dog], radii=width), static=True)
        translation = np.concatenate([dogs[:, dog], np.zeros((len(dogs), 1))], axis=1)
        recording.send_columns(entity, steps, rr.Transform3D.columns(translation=translation))


def _quantised(positions: np.ndarray) -> np.ndarray:
    """Positions rounded to 1/QUANTUM of a unit (a tenth of a pixel at full screen): float32's
    low mantissa bytes become zeros, which the file's compression removes."""
    return np.round(positions * QUANTUM) / QUANTUM


def _changes(values: np.ndarray) -> np.ndarray:
    """The frames at which `values` (one row per frame) differs from the frame before, and frame 0."""
    values = values.reshape(len(values), -1)
    return np.flatnonzero(np.r_[True, (values[1:] != values[:-1]).any(axis=1)])


def _corners(count: np.ndarray) -> np.ndarray:
    """The frames that draw the staircase of `count` exactly: the first and the last, and
    either side of each step up."""
    changed = _changes(count)[1:]
    return np.unique(np.r_[0, changed - 1, changed, len(count) - 1])


def _log_status(
    recording: rr.RecordingStream,
    prefix: str,
    scenario: Scenario,
    trajectories: Trajectories,
    episode: int,
    sizes: _Sizes,
) -> None:
    """The captured count and the outcome as a label above the field, at each step the count changes."""
    count = trajectories.captured_count(episode)
    changed = _changes(count)
    entity = f"{prefix}/status"
    recording.log(
        entity,
        rr.Points2D([(scenario.field.width / 2, -0.8 * sizes.margin)], colors=LABEL, radii=0.0, show_labels=True),
        static=True,
    )
    recording.send_columns(
        entity,
        [rr.TimeColumn(STEP, sequence=changed)],
        rr.Points2D.columns(labels=[_status(count[f], count[-1], scenario.sheep.count) for f in changed]),
    )


def _status(captured: int, final: int, sheep: int) -> str:
    return f"captured {captured} / {sheep}   (episode ends with {final} / {sheep})"


def drawn_sheep(scenario: Scenario, trajectories: Trajectories, episode: int) -> np.ndarray:
    """Where the recording draws each sheep at each frame, float64 (frames, sheep, 2).

    A free sheep is where it is. The world moves a captured sheep to the pen's corner (all of
    them on one point); the drawing puts it in a slot of a grid inside the pen instead, from
    its capture frame on: the free slot of the column nearest to where it entered (its
    position at the frame before), rows filling from the entrance inward in capture order.
    """
    pen = scenario.pen
    (ax, ay), (bx, by) = pen.entrance_ends
    ux, uy = (bx - ax) / pen.size, (by - ay) / pen.size  # along the entrance, a unit vector
    ox, oy = pen.outward
    drawn = trajectories.sheep[episode].copy()
    captured_at = trajectories.captured_at[episode]
    side = int(np.ceil(np.sqrt(max(scenario.sheep.count, 1))))
    spacing = pen.size / side
    filled = np.zeros(side, dtype=np.int64)
    for s in sorted(np.flatnonzero(captured_at >= 0), key=lambda s: (captured_at[s], s)):
        frame = int(captured_at[s])
        ex, ey = drawn[max(frame - 1, 0), s]
        wanted = ((ex - ax) * ux + (ey - ay) * uy) / spacing - 0.5
        column = min(np.flatnonzero(filled < side), key=lambda c: (abs(c - wanted), c))
        row = filled[column]
        filled[column] += 1
        along, inward = (column + 0.5) * spacing, (row + 0.5) * spacing
        drawn[frame:, s] = (ax + ux * along - ox * inward, ay + uy * along - oy * inward)
    return drawn


def _log_features(
    recording: rr.RecordingStream,
    prefix: str,
    scenario: Scenario,
    trajectories: Trajectories,
    episode: int,
    steps: list[rr.TimeColumn],
    free: np.ndarray,
    sizes: _Sizes,
) -> None:
    """Log the enabled features of every dog, at the frames where some sheep is free."""
    dogs = trajectories.dogs[episode]
    n_dogs = dogs.shape[1]
    track = _feature_track(scenario, trajectories, episode, free)
    shown = free.any(axis=1)
    offsets = feature_offsets(n_dogs)
    per_dog = np.where(shown, n_dogs, 0)

    origin = dogs[shown] if scenario.feature_frame == "relative" else 0.0  # relative points: from the dog
    c = build_world(scenario).constants

    def at(group: str) -> np.ndarray:
        """The point feature `group` where it lies in the field, at the shown frames: (shown frames, dogs, 2)."""
        points = track[shown][:, :, offsets[group] : offsets[group] + 2]
        return field_points(c, points) if scenario.feature_frame == "pen" else points + origin

    if "nearest_free_sheep" in scenario.features:
        strips = _quantised(np.stack([dogs[shown], at("nearest_free_sheep")], axis=2).reshape(-1, 2, 2))
        entity = f"{prefix}/features/nearest_free_sheep"
        recording.log(entity, rr.LineStrips2D.from_fields(colors=NEAREST_FREE_SHEEP, radii=sizes.line), static=True)
        recording.send_columns(entity, steps, rr.LineStrips2D.columns(strips=strips).partition(per_dog))
    if "centre_of_mass" in scenario.features:  # the same for every dog: one point
        entity = f"{prefix}/features/centre_of_mass"
        recording.log(entity, rr.Points2D.from_fields(colors=CENTRE_OF_MASS, radii=sizes.mark), static=True)
        centres = rr.Points2D.columns(positions=at("centre_of_mass")[:, 0])
        recording.send_columns(entity, steps, centres.partition(shown.astype(np.int64)))
    if "path" in scenario.features:  # the leg from the centre of mass to the path's next waypoint
        centres, ways = at("centre_of_mass"), at("path")
        strips = _quantised(np.stack([centres, ways], axis=2).reshape(-1, 2, 2))
        entity = f"{prefix}/features/path"
        recording.log(entity, rr.LineStrips2D.from_fields(colors=PATH, radii=sizes.line), static=True)
        recording.send_columns(entity, steps, rr.LineStrips2D.columns(strips=strips).partition(per_dog))
    if "steering_point" in scenario.features:
        entity = f"{prefix}/features/steering_point"
        recording.log(entity, rr.Points2D.from_fields(colors=STEERING_POINT, radii=sizes.mark), static=True)
        recording.send_columns(
            entity, steps, rr.Points2D.columns(positions=at("steering_point").reshape(-1, 2)).partition(per_dog)
        )


def _feature_track(scenario: Scenario, trajectories: Trajectories, episode: int, free: np.ndarray) -> np.ndarray:
    """Every dog's features at every frame, float64 (frames, dogs, features): what the rule
    `dog_features` computes from that frame's positions, i.e. what the dog reads next step."""
    world = build_world(scenario)
    dogs, sheep = trajectories.dogs[episode], trajectories.sheep[episode]
    track = np.empty((trajectories.frames, dogs.shape[1], world.feature_count))
    memory = np.empty((dogs.shape[1], 3))
    forget(world.constants, memory)
    for frame in range(trajectories.frames):
        remember(world.constants, dogs[frame], sheep[frame], free[frame], memory)
        for dog in range(dogs.shape[1]):
            dog_features(world.constants, dog, dogs[frame], sheep[frame], free[frame], memory, track[frame, dog])
    return track


def strombom_track(
    scenario: Scenario, controller: Strombom, trajectories: Trajectories, episode: int
) -> tuple[np.ndarray, np.ndarray]:
    """Every dog's strombom mode and target at every frame, int64 (frames, dogs) and float64
    (frames, dogs, 2): what `strombom_target` decides from that frame's positions."""
    c = build_world(scenario).constants
    dogs, sheep = trajectories.dogs[episode], trajectories.sheep[episode]
    free = trajectories.free_track(episode)
    modes = np.empty(dogs.shape[:2], dtype=np.int64)
    targets = np.empty(dogs.shape)
    for frame in range(trajectories.frames):
        for dog in range(dogs.shape[1]):
            modes[frame, dog] = strombom_target(
                c, controller.parameters, dog, dogs[frame], sheep[frame], free[frame], targets[frame, dog]
            )
    return modes, targets


def sheep_force_track(
    scenario: Scenario, program: SheepProgram, trajectories: Trajectories, episode: int
) -> np.ndarray:
    """The capped force `program` adds to every sheep at every frame, float64 (frames,
    sheep, 2), zero for a captured sheep: what `sheep_program_forces` adds from that
    frame's positions, i.e. what it adds next step. A noise leaf draws from a fresh stream,
    not the episode's (evolution never grows one)."""
    world = build_world(scenario)
    dogs, sheep = trajectories.dogs[episode], trajectories.sheep[episode]
    free = trajectories.free_track(episode)
    workspace = sheep_workspace(world.sheep, world.sheep_feature_count, program.stack_size, len(program.code))
    rng_state = np.zeros(1, dtype=np.uint64)
    forces = np.zeros(sheep.shape)
    for frame in range(trajectories.frames):
        sheep_program_forces(
            world.constants,
            program.code,
            program.code_args,
            sheep[frame],
            free[frame],
            dogs[frame],
            rng_state,
            forces[frame],
            workspace,
        )
    return forces


def _log_sheep_force(
    recording: rr.RecordingStream,
    prefix: str,
    scenario: Scenario,
    program: SheepProgram,
    trajectories: Trajectories,
    episode: int,
) -> None:
    forces = sheep_force_track(scenario, program, trajectories, episode)
    frames, n_sheep = forces.shape[:2]
    entity = f"{prefix}/sheep/program_force"
    recording.log(
        entity, rr.Arrows2D.from_fields(colors=SHEEP_PROGRAM_FORCE, radii=_Sizes(scenario).arrow / 2), static=True
    )
    recording.send_columns(
        entity,
        [rr.TimeColumn(STEP, sequence=np.arange(frames))],
        rr.Arrows2D.columns(
            origins=_quantised(drawn_sheep(scenario, trajectories, episode)).reshape(-1, 2),
            vectors=(forces * SHEEP_FORCE_ARROW).reshape(-1, 2),
        ).partition(np.full(frames, n_sheep)),
    )


def _log_strombom(
    recording: rr.RecordingStream,
    prefix: str,
    scenario: Scenario,
    controller: Strombom,
    trajectories: Trajectories,
    episode: int,
) -> None:
    modes, targets = strombom_track(scenario, controller, trajectories, episode)
    frames, n_dogs = modes.shape
    entity = f"{prefix}/strombom/target"
    recording.log(entity, rr.Points2D.from_fields(radii=_Sizes(scenario).mark * 1.5, show_labels=True), static=True)
    recording.send_columns(
        entity,
        [rr.TimeColumn(STEP, sequence=np.arange(frames))],
        rr.Points2D.columns(positions=targets.reshape(-1, 2)).partition(np.full(frames, n_dogs)),
    )
    changed = _changes(modes)  # the mode's colour and label, logged where some dog's mode changes
    recording.send_columns(
        entity,
        [rr.TimeColumn(STEP, sequence=changed)],
        rr.Points2D.columns(
            colors=np.array(MODE_COLOURS, dtype=np.uint8)[modes[changed].ravel()],
            labels=[f"dog {d}: {MODES[mode]}" for row in modes[changed] for d, mode in enumerate(row)],
        ).partition(np.full(len(changed), n_dogs)),
    )


def _field_view(prefix: str, name: str, scenario: Scenario) -> rrb.Spatial2DView:
    width, height, margin = scenario.field.width, scenario.field.height, _Sizes(scenario).margin
    return rrb.Spatial2DView(
        name=name,
        origin=f"/{prefix}",
        contents=["$origin/**", f"- /{prefix}/captured"],
        background=FIELD,
        visual_bounds=rrb.VisualBounds2D(x_range=[-margin / 2, width + margin / 2], y_range=[-margin, height + 1.0]),
    )


def _blueprint(main: rrb.Container, side: list[rrb.View], timeline: str) -> rrb.Blueprint:
    """The field (or tabs of fields) large on the left, `side` stacked on the right, and the side
    panels folded away: the field takes the screen."""
    return rrb.Blueprint(
        rrb.Horizontal(main, rrb.Vertical(*side), column_shares=[2, 1]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=timeline, state="collapsed"),
    )


def _captured_plot(scenario: Scenario, prefixes: list[str]) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(
        name="captured sheep",
        origin="/",
        contents=[f"+ /{p}/captured" for p in prefixes],
        axis_y=rrb.ScalarAxis(range=[0.0, float(scenario.sheep.most)]),
    )


def _text_view(entity: str) -> rrb.TextDocumentView:
    return rrb.TextDocumentView(name=entity.rsplit("/", 1)[-1], origin=f"/{entity}")
