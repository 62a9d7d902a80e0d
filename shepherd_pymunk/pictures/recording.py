"""Rerun recordings of episodes and of evolution runs, to review long after the run.

A recording is built from the trajectories an engine returned (the ones the fitness
measured), never from a re-simulation. Every per-step quantity goes out as whole columns,
one `send_columns` call per entity, so the cost grows with the data and not with calls.
Files are written atomically: the `.rrd` appears complete or not at all.

Entity paths (field units; origin top-left, y down, as in docs/world.md#coordinates and
Rerun's 2D views):

    scenario                                  TextDocument: title, legend, program, scenario
    episode/<i>/field/fences                  LineStrips2D, static: every fence
    episode/<i>/field/pen                     Boxes2D, static: the pen's area
    episode/<i>/field/entrance                LineStrips2D, static: the pen's open side
    episode/<i>/sheep                         Points2D on `step`; instance s is sheep s throughout
    episode/<i>/dogs                          Points2D on `step`; instance d is dog d throughout
    episode/<i>/dogs/velocity                 Arrows2D on `step`
    episode/<i>/features/nearest_free_sheep   LineStrips2D on `step`: each dog to its nearest free sheep
    episode/<i>/features/centre_of_mass       Points2D on `step`
    episode/<i>/features/steering_point       Points2D on `step`, one per dog
    episode/<i>/strombom/target               Points2D on `step`, one per dog: a `strombom` dog's target,
                                              coloured and labelled by its mode (collect, drive, idle)
    episode/<i>/captured                      Scalars on `step`: how many sheep are captured

Step t of the `step` timeline is trajectory frame t: 0 is the start, t the state after step
t. Features are drawn only for the feature groups the scenario enables (what the dog
reads), and only while some sheep is free; a `strombom` controller's decisions likewise come
from its own compiled rule on the recorded positions. An evolution recording holds `scenario`, the
statistics `evolution/<group>/<name>` on the `generation` timeline, and each replay as an
episode subtree at `replay/<generation>/...` with its program text at
`replay/<generation>/program`.
"""

from __future__ import annotations

import uuid
from collections.abc import Iterator, Mapping
from contextlib import ExitStack, contextmanager
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..controllers.kinds import Controller
from ..controllers.strombom import MODES, Strombom, strombom_target
from ..engines.episodes import Trajectories
from ..outputs.atomic import atomic_output
from ..scenario.features import feature_offsets
from ..scenario.loading import dump_scenario
from ..scenario.schema import Scenario
from ..world.geometry import build_world, fence_segments
from ..world.rules import dog_features
from .palette import CAPTURED_SHEEP, CENTRE_OF_MASS, DOG_COLOURS, FREE_SHEEP, NEAREST_FREE_SHEEP, STEERING_POINT

STEP = "step"
GENERATION = "generation"
APPLICATION_ID = "shepherd-gp"

FENCE = (190, 140, 80)
ENTRANCE = (80, 200, 120)
SHEEP_RADIUS, DOG_RADIUS, MARK_RADIUS, LINE_RADIUS = 0.8, 1.6, 0.7, 0.2
MODE_COLOURS = ((150, 150, 150), (255, 80, 80), (60, 120, 255))  # strombom: idle, collect, drive
# A velocity arrow reaches where the dog would be 3 steps on: one step is too short to see.
VELOCITY_ARROW_STEPS = 3.0
FIELD_MARGIN = 3.0

LEGEND = (
    f"Sheep: grey while free, green once captured (captured sheep sit at the pen's corner). "
    f"Dogs: large points, each its own colour; arrows: velocity, drawn {VELOCITY_ARROW_STEPS:g} steps long. "
    "Features (the groups the scenario enables): yellow line to the nearest free sheep, "
    "cyan centre of mass, magenta steering point. Green line: the pen's open entrance. "
    "A strombom dog's target: red while it collects a straggler, blue while it drives the flock."
)


class RecordingError(RuntimeError):
    """A recording that cannot be written; the message says why, in one line."""


def record_episodes(
    scenario: Scenario,
    trajectories: Trajectories,
    path: str | Path,
    *,
    title: str,
    program_text: str | None = None,
    features: bool = True,
    controller: Controller | None = None,
) -> Path:
    """Write every episode of `trajectories` to the Rerun file `path`, atomically; return the path.

    Assumes the trajectories come from `scenario` (same sheep, dogs and steps). Episode i
    goes under `episode/<i>`; the default blueprint shows one 2D view per episode with the
    captured-count plot and the scenario text beside them. `features` adds each dog's
    features, computed by the world's own rule from the recorded positions; a `strombom`
    `controller` adds its mode and target, from its own rule likewise.
    """
    prefixes = [f"episode/{episode}" for episode in range(trajectories.sheep.shape[0])]
    captured = [int(trajectories.captured_count(episode)[-1]) for episode in range(len(prefixes))]
    summary = (
        f"Captured per episode: {', '.join(f'{n}/{scenario.sheep.count}' for n in captured)} "
        f"(mean fraction {np.mean(captured) / scenario.sheep.count:.3f})."
    )
    with _rrd_file(path) as recording:
        _log_text(recording, "scenario", _describe(scenario, title, summary, program_text))
        for episode, prefix in enumerate(prefixes):
            _log_episode(recording, prefix, scenario, trajectories, episode, features, f"episode {episode}")
            if isinstance(controller, Strombom):
                _log_strombom(recording, prefix, scenario, controller, trajectories, episode)
        views = [_field_view(prefix, f"episode {i}", scenario) for i, prefix in enumerate(prefixes)]
        recording.send_blueprint(
            rrb.Blueprint(
                rrb.Horizontal(
                    rrb.Grid(*views),
                    rrb.Vertical(_captured_plot(scenario, prefixes), _text_view("scenario")),
                    column_shares=[3, 2],
                ),
                rrb.TimePanel(timeline=STEP),
            )
        )
    return Path(path)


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
        _log_episode(self._recording, prefix, self.scenario, trajectories, 0, True, f"generation {generation}")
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

    def _blueprint(self) -> rrb.Blueprint:
        groups = list(dict.fromkeys(group for group, _ in self._series))
        plots: list[rrb.View] = [
            rrb.TimeSeriesView(name=group, origin=rr.new_entity_path(["evolution", group])) for group in groups
        ]
        plots.append(_text_view("scenario"))
        if not self._replays:
            return rrb.Blueprint(rrb.Vertical(*plots), rrb.TimePanel(timeline=GENERATION))
        prefixes = [f"replay/{generation}" for generation in self._replays]
        tabs = [
            rrb.Vertical(
                _field_view(prefix, f"generation {g}", self.scenario),
                _text_view(f"{prefix}/program"),
                row_shares=[4, 1],
                name=f"generation {g}",
            )
            for g, prefix in zip(self._replays, prefixes)
        ]
        plots.insert(len(groups), _captured_plot(self.scenario, prefixes))
        return rrb.Blueprint(
            rrb.Horizontal(rrb.Tabs(*tabs, active_tab=len(tabs) - 1), rrb.Vertical(*plots), column_shares=[3, 2]),
            rrb.TimePanel(timeline=GENERATION),
        )


@contextmanager
def _rrd_file(path: str | Path) -> Iterator[rr.RecordingStream]:
    """A fresh recording stream saving to a temporary file that replaces `path` when the block succeeds."""
    with atomic_output(path) as temporary:
        recording = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
        if not recording.is_enabled():
            raise RecordingError("Rerun logging is disabled (the environment sets RERUN=off)")
        recording.save(temporary)
        try:
            yield recording
        finally:
            recording.flush()
            recording.disconnect()  # closes the file and writes its footer


def _describe(scenario: Scenario, title: str, summary: str, program_text: str | None) -> str:
    parts = [
        f"# {title}",
        "",
        f"Scenario `{scenario.name}`: {scenario.sheep.count} sheep, {scenario.dogs.count} dog(s), "
        f"{scenario.simulation.steps} steps, features {', '.join(scenario.features)}.",
        "",
        summary,
        "",
        LEGEND,
    ]
    if program_text is not None:
        parts += ["", "## Program", "", "```", program_text, "```"]
    parts += ["", "## Scenario", "", "```yaml", dump_scenario(scenario).rstrip(), "```"]
    return "\n".join(parts)


def _log_text(recording: rr.RecordingStream, entity: str, markdown: str) -> None:
    recording.log(entity, rr.TextDocument(markdown, media_type=rr.MediaType.MARKDOWN), static=True)


def _log_field(recording: rr.RecordingStream, prefix: str, scenario: Scenario) -> None:
    pen = scenario.pen
    entrance = [(pen.x, pen.y + pen.size), (pen.x + pen.size, pen.y + pen.size)]
    recording.log(
        f"{prefix}/field/fences",
        rr.LineStrips2D(np.array(fence_segments(scenario)), colors=FENCE, radii=0.3),
        static=True,
    )
    recording.log(
        f"{prefix}/field/pen",
        rr.Boxes2D(
            mins=[(pen.x, pen.y)], sizes=[(pen.size, pen.size)], colors=(*ENTRANCE, 70), radii=0.1, labels="pen"
        ),
        static=True,
    )
    recording.log(
        f"{prefix}/field/entrance",
        rr.LineStrips2D([entrance], colors=ENTRANCE, radii=0.25, labels="entrance (open)"),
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
    """Log one episode's field, agents, features and captured count under `prefix`."""
    frames = trajectories.frames
    steps = [rr.TimeColumn(STEP, sequence=np.arange(frames))]
    sheep, dogs = trajectories.sheep[episode], trajectories.dogs[episode]
    n_sheep, n_dogs = sheep.shape[1], dogs.shape[1]
    free = _free_track(trajectories, episode)
    dog_colours = np.array([DOG_COLOURS[d % len(DOG_COLOURS)] for d in range(n_dogs)], dtype=np.uint8)

    _log_field(recording, prefix, scenario)
    sheep_colours = np.where(free[..., None], np.uint8(FREE_SHEEP), np.uint8(CAPTURED_SHEEP))
    recording.log(f"{prefix}/sheep", rr.Points2D.from_fields(radii=SHEEP_RADIUS), static=True)
    recording.send_columns(
        f"{prefix}/sheep",
        steps,
        rr.Points2D.columns(positions=sheep.reshape(-1, 2), colors=sheep_colours.reshape(-1, 3)).partition(
            np.full(frames, n_sheep)
        ),
    )
    recording.log(f"{prefix}/dogs", rr.Points2D.from_fields(radii=DOG_RADIUS, colors=dog_colours), static=True)
    recording.send_columns(
        f"{prefix}/dogs", steps, rr.Points2D.columns(positions=dogs.reshape(-1, 2)).partition(np.full(frames, n_dogs))
    )
    arrows = trajectories.dog_velocity[episode] * (scenario.simulation.dt * VELOCITY_ARROW_STEPS)
    recording.log(f"{prefix}/dogs/velocity", rr.Arrows2D.from_fields(colors=dog_colours, radii=0.3), static=True)
    recording.send_columns(
        f"{prefix}/dogs/velocity",
        steps,
        rr.Arrows2D.columns(origins=dogs.reshape(-1, 2), vectors=arrows.reshape(-1, 2)).partition(
            np.full(frames, n_dogs)
        ),
    )
    if features:
        _log_features(recording, prefix, scenario, trajectories, episode, steps, free)
    recording.log(f"{prefix}/captured", rr.SeriesLines(names=series_name), static=True)
    recording.send_columns(
        f"{prefix}/captured", steps, rr.Scalars.columns(scalars=trajectories.captured_count(episode).astype(np.float64))
    )


def _free_track(trajectories: Trajectories, episode: int) -> np.ndarray:
    """Which sheep are free at each frame: bool (frames, sheep)."""
    captured_at = trajectories.captured_at[episode]
    frames = np.arange(trajectories.frames)[:, None]
    return (captured_at[None, :] < 0) | (captured_at[None, :] > frames)


def _log_features(
    recording: rr.RecordingStream,
    prefix: str,
    scenario: Scenario,
    trajectories: Trajectories,
    episode: int,
    steps: list[rr.TimeColumn],
    free: np.ndarray,
) -> None:
    """Log the enabled features of every dog, at the frames where some sheep is free."""
    dogs = trajectories.dogs[episode]
    n_dogs = dogs.shape[1]
    track = _feature_track(scenario, trajectories, episode, free)
    shown = free.any(axis=1)
    offsets = feature_offsets(n_dogs)
    per_dog = np.where(shown, n_dogs, 0)

    def at(group: str) -> np.ndarray:
        """The point feature `group`, at the shown frames: (shown frames, dogs, 2)."""
        return track[shown][:, :, offsets[group] : offsets[group] + 2]

    if "nearest_free_sheep" in scenario.features:
        strips = np.stack([dogs[shown], at("nearest_free_sheep")], axis=2).reshape(-1, 2, 2)
        entity = f"{prefix}/features/nearest_free_sheep"
        recording.log(entity, rr.LineStrips2D.from_fields(colors=NEAREST_FREE_SHEEP, radii=LINE_RADIUS), static=True)
        recording.send_columns(entity, steps, rr.LineStrips2D.columns(strips=strips).partition(per_dog))
    if "centre_of_mass" in scenario.features:  # the same for every dog: one point
        entity = f"{prefix}/features/centre_of_mass"
        recording.log(entity, rr.Points2D.from_fields(colors=CENTRE_OF_MASS, radii=MARK_RADIUS), static=True)
        centres = rr.Points2D.columns(positions=at("centre_of_mass")[:, 0])
        recording.send_columns(entity, steps, centres.partition(shown.astype(np.int64)))
    if "steering_point" in scenario.features:
        entity = f"{prefix}/features/steering_point"
        recording.log(entity, rr.Points2D.from_fields(colors=STEERING_POINT, radii=MARK_RADIUS), static=True)
        recording.send_columns(
            entity, steps, rr.Points2D.columns(positions=at("steering_point").reshape(-1, 2)).partition(per_dog)
        )


def _feature_track(scenario: Scenario, trajectories: Trajectories, episode: int, free: np.ndarray) -> np.ndarray:
    """Every dog's features at every frame, float64 (frames, dogs, features): what the rule
    `dog_features` computes from that frame's positions, i.e. what the dog reads next step."""
    world = build_world(scenario)
    dogs, sheep = trajectories.dogs[episode], trajectories.sheep[episode]
    track = np.empty((trajectories.frames, dogs.shape[1], world.feature_count))
    for frame in range(trajectories.frames):
        for dog in range(dogs.shape[1]):
            dog_features(world.constants, dog, dogs[frame], sheep[frame], free[frame], track[frame, dog])
    return track


def strombom_track(
    scenario: Scenario, controller: Strombom, trajectories: Trajectories, episode: int
) -> tuple[np.ndarray, np.ndarray]:
    """Every dog's strombom mode and target at every frame, int64 (frames, dogs) and float64
    (frames, dogs, 2): what `strombom_target` decides from that frame's positions."""
    c = build_world(scenario).constants
    dogs, sheep = trajectories.dogs[episode], trajectories.sheep[episode]
    free = _free_track(trajectories, episode)
    modes = np.empty(dogs.shape[:2], dtype=np.int64)
    targets = np.empty(dogs.shape)
    for frame in range(trajectories.frames):
        for dog in range(dogs.shape[1]):
            modes[frame, dog] = strombom_target(
                c, controller.parameters, dog, dogs[frame], sheep[frame], free[frame], targets[frame, dog]
            )
    return modes, targets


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
    recording.log(entity, rr.Points2D.from_fields(radii=MARK_RADIUS), static=True)
    recording.send_columns(
        entity,
        [rr.TimeColumn(STEP, sequence=np.arange(frames))],
        rr.Points2D.columns(
            positions=targets.reshape(-1, 2),
            colors=np.array(MODE_COLOURS, dtype=np.uint8)[modes.ravel()],
            labels=[MODES[mode] for mode in modes.ravel()],
        ).partition(np.full(frames, n_dogs)),
    )


def _field_view(prefix: str, name: str, scenario: Scenario) -> rrb.Spatial2DView:
    width, height = scenario.field.width, scenario.field.height
    return rrb.Spatial2DView(
        name=name,
        origin=f"/{prefix}",
        visual_bounds=rrb.VisualBounds2D(
            x_range=[-FIELD_MARGIN, width + FIELD_MARGIN], y_range=[-FIELD_MARGIN, height + FIELD_MARGIN]
        ),
    )


def _captured_plot(scenario: Scenario, prefixes: list[str]) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(
        name="captured sheep",
        origin="/",
        contents=[f"+ /{p}/captured" for p in prefixes],
        axis_y=rrb.ScalarAxis(range=[0.0, float(scenario.sheep.count)]),
    )


def _text_view(entity: str) -> rrb.TextDocumentView:
    return rrb.TextDocumentView(name=entity.rsplit("/", 1)[-1], origin=f"/{entity}")
