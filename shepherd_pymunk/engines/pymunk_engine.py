"""The pymunk engine: the paper's rules, with fence contact resolved by pymunk's solver.

Each episode gets its own pymunk Space: static segments for the field's fences and the
pen's inner fences, a sensor over the pen, and one small dynamic circle per dog and sheep.
Every step calls the compiled rules of `rules.py` from Python (the dogs' forces from their
program, sheep forces with a sheep program's if any, v += F dt with the speed cap), hands the velocities to pymunk, lets
pymunk move the bodies in `scenario.pymunk.substeps` substeps and stop them at the fences
(zero elasticity, zero friction), and reads positions and velocities back. That contact
replaces the paper's fence reset rule (`rules.move`), the engine's one departure
(docs/world.md#the-pymunk-engine). Sheep touching the pen sensor are the capture
candidates; `rules.capture_among` decides, and a captured sheep's body leaves the space.
Before the first step pymunk pushes agents that spawned inside a fence's thickness out of it.

State goes in and out of the space through `pymunk.batch`, never a loop over bodies.
Agents only touch fences (and sheep the pen sensor): shape filters keep sheep from
colliding with each other and with dogs.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np
import pymunk
from pymunk.batch import BodyFields, Buffer, get_space_bodies, set_space_bodies

from ..controllers.forces import controller_forces, controls_workspace, flock_constants, sheep_workspace
from ..controllers.kinds import Controller, PaperSheep
from ..scenario.schema import Scenario, ScenarioError
from ..world.compiled import rule
from ..world.geometry import Constant, World, build_world, fence_segments
from ..world.rules import capture_among, episode_constants, forces_workspace, forget, remember
from .episodes import ABSENT, EpisodeResults, Trajectories
from .step import push, start_episode

# Shape-filter categories: fences stop dogs and sheep, the pen sensor sees sheep only.
_FENCE, _PEN, _DOG, _SHEEP = 1, 2, 4, 8
_FENCE_FILTER = pymunk.ShapeFilter(categories=_FENCE, mask=_DOG | _SHEEP)
_PEN_FILTER = pymunk.ShapeFilter(categories=_PEN, mask=_SHEEP)
_DOG_FILTER = pymunk.ShapeFilter(categories=_DOG, mask=_FENCE)
_SHEEP_FILTER = pymunk.ShapeFilter(categories=_SHEEP, mask=_FENCE | _PEN)
_SHEEP_TYPE, _PEN_TYPE = 1, 2

# The overlap pymunk tolerates before pushing an agent out of a fence. Small, because the
# agents and fences are small; it also enters the tunnelling bound (`check_no_tunnelling`).
COLLISION_SLOP = 0.01

_STATE = BodyFields.POSITION | BodyFields.VELOCITY
# Substeps at rest that push agents spawned inside a fence's thickness out of it.
_SETTLE_SUBSTEPS = 8


def check_no_tunnelling(scenario: Scenario) -> None:
    """Raise ScenarioError unless no agent can pass through a fence in one physics substep.

    pymunk moves a body before it detects contact, so a body whose centre travels past a
    fence's centre line within one substep is pushed out on the far side. The centre of
    a body in contact sits at least (fence_radius + agent_radius - slop) from that line,
    so the distance one substep covers at the top speed must stay below that.
    """
    settings = scenario.pymunk
    top_speed = max(scenario.dogs.v_max, scenario.sheep.v_max)
    advance = top_speed * scenario.simulation.dt / settings.substeps
    clearance = settings.fence_radius + settings.agent_radius - COLLISION_SLOP
    if advance >= clearance:
        raise ScenarioError(
            f"{scenario.name}: pymunk.substeps: agents move {advance:g} per substep, fences stop "
            f"them only below {clearance:g}: raise pymunk.substeps or pymunk.fence_radius"
        )


@rule
def _gather(velocities: np.ndarray, rows: np.ndarray, out: np.ndarray) -> None:
    """out[i] = velocities[rows[i]]: engine rows into the space's body order."""
    for i in range(rows.shape[0]):
        out[i, 0], out[i, 1] = velocities[rows[i], 0], velocities[rows[i], 1]


@rule
def _scatter(state: np.ndarray, rows: np.ndarray, positions: np.ndarray, velocities: np.ndarray) -> None:
    """Body records [x, y, vx, vy] in the space's order back into the engine's rows."""
    for i in range(rows.shape[0]):
        row = rows[i]
        positions[row, 0], positions[row, 1] = state[i, 0], state[i, 1]
        velocities[row, 0], velocities[row, 1] = state[i, 2], state[i, 3]


class _Space:
    """One episode's pymunk space and the exchange of agent state with it.

    Agent rows are the engine's: dogs, then sheep. The space iterates its bodies in its
    own order (removing a body moves the last one into its slot), so `_rows` maps each
    body record to its agent row; any static body pymunk iterates comes after them.
    """

    def __init__(self, scenario: Scenario, positions: np.ndarray, n_dogs: int) -> None:
        """Build the fences, the pen sensor and one body per agent at `positions`."""
        settings, pen = scenario.pymunk, scenario.pen
        self.space = space = pymunk.Space()
        space.collision_slop = COLLISION_SLOP
        static = space.static_body
        for a, b in fence_segments(scenario):
            fence = pymunk.Segment(static, a, b, settings.fence_radius)
            fence.filter = _FENCE_FILTER
            space.add(fence)
        sensor = pymunk.Poly.create_box_bb(static, pymunk.BB(pen.x, pen.y, pen.x + pen.size, pen.y + pen.size))
        sensor.sensor = True
        sensor.filter = _PEN_FILTER
        sensor.collision_type = _PEN_TYPE
        space.add(sensor)

        self._bodies: list[pymunk.Body] = []
        self._shapes: list[pymunk.Circle] = []
        for row, (x, y) in enumerate(positions):
            body = pymunk.Body(1.0, math.inf)  # infinite moment: bodies never spin
            body.position = float(x), float(y)
            shape = pymunk.Circle(body, settings.agent_radius)
            shape.filter = _DOG_FILTER if row < n_dogs else _SHEEP_FILTER
            if row >= n_dogs:
                shape.collision_type = _SHEEP_TYPE
            space.add(body, shape)
            self._bodies.append(body)
            self._shapes.append(shape)
        self._n_dogs = n_dogs
        self._row_of_id = {body.id: row for row, body in enumerate(self._bodies)}

        # Sheep in contact with the pen sensor, kept up to date by its callbacks.
        self.touching: set[int] = set()
        sheep_of_shape = {shape: row - n_dogs for row, shape in enumerate(self._shapes) if row >= n_dogs}

        def begin(arbiter: pymunk.Arbiter, _space: pymunk.Space, _data: object) -> None:
            self.touching.add(sheep_of_shape[arbiter.shapes[0]])

        def separate(arbiter: pymunk.Arbiter, _space: pymunk.Space, _data: object) -> None:
            self.touching.discard(sheep_of_shape[arbiter.shapes[0]])

        space.on_collision(_SHEEP_TYPE, _PEN_TYPE, begin=begin, separate=separate)

        self._state_out = Buffer()  # pymunk's own storage: get_space_bodies appends and may grow it
        # Reads our own array in place; never used for a get, which could reallocate storage
        # that numpy owns.
        self._velocities_in = Buffer()
        self._index_bodies()

    def _index_bodies(self) -> None:
        """Read the space's body order and size the velocity records to it."""
        ids = Buffer()
        get_space_bodies(self.space, BodyFields.BODY_ID, ids)
        record_ids = np.frombuffer(ids.int_buf(), dtype=np.uintp).tolist()
        rows = [self._row_of_id[i] for i in record_ids if i in self._row_of_id]
        if not all(i in self._row_of_id for i in record_ids[: len(rows)]):
            raise RuntimeError("pymunk iterates a static body before a dynamic one")
        self._rows = np.array(rows, dtype=np.intp)
        # Static bodies read their (zero) velocity records too: the records cover every body.
        self._velocity_records = np.zeros((len(record_ids), 2))
        self._agent_velocity_records = self._velocity_records[: len(rows)]
        self._velocities_in.set_float_buf(self._velocity_records)
        self._state_out.clear()
        get_space_bodies(self.space, _STATE, self._state_out)
        # pymunk moves this storage only to grow it, and the space never gains bodies:
        # the view stays valid for every later get.
        self._state = np.frombuffer(self._state_out.float_buf(), dtype=np.float64).reshape(-1, 4)

    def push_velocities(self, velocities: np.ndarray) -> None:
        """Hand the agents' velocities (engine rows) to their bodies."""
        _gather(velocities, self._rows, self._agent_velocity_records)
        set_space_bodies(self.space, BodyFields.VELOCITY, self._velocities_in)

    def pull_state(self, positions: np.ndarray, velocities: np.ndarray) -> None:
        """Copy the bodies' positions and velocities back into the engine's rows."""
        self._state_out.clear()
        get_space_bodies(self.space, _STATE, self._state_out)
        _scatter(self._state, self._rows, positions, velocities)

    def settle(self, dt: float) -> None:
        """Let pymunk push the (resting) bodies that overlap a fence out of it.

        Agents spawn anywhere in their regions, some within a fence's thickness; moved
        from there at full speed, one could end up past the fence's centre line. Only the
        bodies move: the engine's rows keep the spawn until the first step reads them back.
        """
        for _ in range(_SETTLE_SUBSTEPS):
            self.space.step(dt)

    def remove_sheep(self, sheep: int) -> None:
        """Take a captured sheep's body out of the space."""
        row = self._n_dogs + sheep
        self.space.remove(self._bodies[row], self._shapes[row])  # its sensor `separate` fires here
        del self._row_of_id[self._bodies[row].id]
        self._index_bodies()


class PymunkEpisode:
    """One episode in its own pymunk space, stepped with the dogs' forces from outside.

    The state is in the engine's rows (`dogs`, `sheep` and their velocities are views of
    `positions`, `velocities`: dogs, then sheep); `step` is the engine's step after the
    controller: sheep forces, the speed caps, pymunk's move, capture.
    """

    def __init__(
        self,
        scenario: Scenario,
        world: World,
        seed: np.uint64,
        captured_at: np.ndarray,
        sheep_controller: Controller | None = None,
    ) -> None:
        """Draw the pen and spawn from `seed` (as the kernel does) and settle the space;
        `captured_at` (all -1) receives each capture's frame. The sheep feel the paper's
        forces plus `sheep_controller`'s (default: the paper's sheep, nothing more)."""
        self.world = world
        n_dogs = world.dogs
        self.rng_state = np.empty(1, dtype=np.uint64)
        positions, velocities = np.empty((n_dogs + world.sheep, 2)), np.empty((n_dogs + world.sheep, 2))
        free = np.empty(world.sheep, dtype=np.bool_)
        self.pen = pen = start_episode(
            world.pen_constants,
            seed,
            self.rng_state,
            positions[n_dogs:],
            velocities[n_dogs:],
            positions[:n_dogs],
            velocities[:n_dogs],
            free,
        )
        sheep_controller = sheep_controller or PaperSheep()
        code, code_args = sheep_controller.engine_arrays()
        self._sheep_controller = (sheep_controller.kind, code, code_args)
        self.c = np.empty(world.pen_constants.shape[1])
        episode_constants(world.pen_constants[pen], self.rng_state, self.c)
        flock_constants(sheep_controller.kind, code_args, self.c)
        # The episode's flock: the first n_sheep of those spawned, the only ones with bodies;
        # the rest stay where they spawned, never free (the spawned_* views hold every row,
        # for the tracks and the environments' observations).
        n_sheep = int(self.c[Constant.FLOCK])
        free[n_sheep:], captured_at[n_sheep:] = False, ABSENT
        self.spawned_sheep, self.spawned_velocity, self.spawned_free = positions[n_dogs:], velocities[n_dogs:], free
        self.positions, self.velocities = positions[: n_dogs + n_sheep], velocities[: n_dogs + n_sheep]
        self.dogs, self.sheep = self.positions[:n_dogs], self.positions[n_dogs:]
        self.dog_velocity, self.sheep_velocity = self.velocities[:n_dogs], self.velocities[n_dogs:]
        self.free, self.captured_at = free[:n_sheep], captured_at[:n_sheep]
        self.fences = world.pen_fences[world.pen_fence_starts[pen] : world.pen_fence_starts[pen + 1]]
        self._space = _Space(scenario.placed(pen), self.positions, n_dogs)
        self._substep_dt = scenario.simulation.dt / scenario.pymunk.substeps
        self._space.settle(self._substep_dt)
        self._substeps = range(scenario.pymunk.substeps)
        self._captured = np.empty(n_sheep, dtype=np.intp)
        self._all_dogs = np.ones(n_dogs, dtype=np.bool_)
        self._sheep_force = np.empty((n_sheep, 2))
        self._workspace = forces_workspace(n_sheep)
        self._sheep_workspace = sheep_workspace(
            n_sheep, world.sheep_feature_count, sheep_controller.stack_size, len(code)
        )
        self.frame = 0

    def step(self, dog_force: np.ndarray) -> int:
        """One step with dog d pushed by `dog_force[d]`; returns how many sheep it captured."""
        c, space = self.c, self._space
        push(
            c,
            self.fences,
            self.dogs,
            self.dog_velocity,
            dog_force,
            self.sheep,
            self.sheep_velocity,
            self.free,
            self._all_dogs,
            self._sheep_force,
            self._workspace,
            self._sheep_controller,
            self._sheep_workspace,
            self.rng_state,
        )
        space.push_velocities(self.velocities)
        for _ in self._substeps:
            space.space.step(self._substep_dt)
        space.pull_state(self.positions, self.velocities)
        self.frame += 1
        if not space.touching:
            return 0
        candidates = np.fromiter(space.touching, dtype=np.intp, count=len(space.touching))
        newly = capture_among(
            c, self.sheep, self.sheep_velocity, self.free, self.captured_at, self.frame, candidates, self._captured
        )
        for s in self._captured[:newly].tolist():
            space.remove_sheep(s)
        return newly


def _episode(
    scenario: Scenario,
    world: World,
    controller: Controller,
    seed: np.uint64,
    captured_at: np.ndarray,
    tracks: tuple[np.ndarray, np.ndarray, np.ndarray] | None,
    sheep_controller: Controller,
) -> int:
    """Run one episode from `seed` against `sheep_controller`; fill `captured_at` (and the
    frames of `tracks`); return how many sheep are captured at the end."""
    run = PymunkEpisode(scenario, world, seed, captured_at, sheep_controller)
    c = run.c
    dogs, sheep, dog_velocity, free, rng_state = run.dogs, run.sheep, run.dog_velocity, run.free, run.rng_state
    controls = controls_workspace(world.feature_count, controller.stack_size, world.dogs)
    forget(c, controls[2])
    kind, (code, code_args) = controller.kind, controller.engine_arrays()
    dog_force = np.empty((world.dogs, 2))
    if tracks is not None:
        sheep_track, dog_track, dog_velocity_track = tracks
        sheep_track[0], dog_track[0], dog_velocity_track[0] = run.spawned_sheep, dogs, dog_velocity
    n_captured = 0
    for step in range(world.steps):
        remember(c, dogs, sheep, free, controls[2])
        controller_forces(kind, c, code, code_args, dogs, dog_velocity, sheep, free, rng_state, dog_force, controls)
        n_captured += run.step(dog_force)
        if tracks is not None:
            sheep_track[step + 1], dog_track[step + 1], dog_velocity_track[step + 1] = (
                run.spawned_sheep,
                dogs,
                dog_velocity,
            )
        elif n_captured == len(sheep):
            break  # nothing left that can change the episode's outcome
    return n_captured


def run_pymunk(
    scenario: Scenario,
    controllers: Sequence[Controller],
    episode_controller: np.ndarray,
    seeds: np.ndarray,
    record: bool = False,
    sheep: Sequence[Controller] | None = None,
    episode_sheep: np.ndarray | None = None,
) -> EpisodeResults:
    """Run episode e of `scenario` with `controllers[episode_controller[e]]` from seed `seeds[e]`
    in pymunk, against sheep controller `sheep[episode_sheep[e]]` (default: the paper's sheep).

    Each episode's start and every draw of the rules come from its seed exactly as in the
    kernel, so frame 0 is the kernel's frame 0; from the first fence contact on the two
    engines differ (pymunk's contact instead of the reset rule). With `record`, the result
    carries every frame of every episode in the kernel's layout. Runs on the calling
    thread. Raises ScenarioError if agents could tunnel through a fence (see
    `check_no_tunnelling`).
    """
    check_no_tunnelling(scenario)
    world = build_world(scenario)
    n = len(seeds)
    out = Trajectories.allocate(n, n if record else 0, world.steps + 1, world.sheep, world.dogs)
    captured = np.zeros(n, dtype=np.int64)
    sheep = list(sheep) if sheep is not None else [PaperSheep()]
    episode_sheep = np.zeros(n, dtype=np.int64) if episode_sheep is None else episode_sheep
    started = time.perf_counter()
    for e in range(n):
        tracks = (out.sheep[e], out.dogs[e], out.dog_velocity[e]) if record else None
        dog, flock = controllers[int(episode_controller[e])], sheep[int(episode_sheep[e])]
        captured[e] = _episode(scenario, world, dog, np.uint64(seeds[e]), out.captured_at[e], tracks, flock)
    seconds = time.perf_counter() - started
    trajectories = out if record else None
    return EpisodeResults(captured, "pymunk", seconds, trajectories, captured_at=out.captured_at)
