"""Reinforcement-learning environments of the world (the `rl` extra): Gymnasium's `Env` for
one episode, a Gymnasium `VectorEnv` stepping many in one compiled parallel call, and a
PettingZoo `ParallelEnv` in which each dog is an agent.

    env = gymnasium.make("shepherd_pymunk/Herding-v0", scenario="scenarios/one_dog.yaml")
    envs = gymnasium.make_vec("shepherd_pymunk/Herding-v0", num_envs=256,
                              vectorization_mode="vector_entry_point", scenario="scenarios/one_dog.yaml")
    dogs = parallel_env(scenario="scenarios/three_dogs.yaml")

They step the world's own rules: the kernel's `rules.world_step` (through `engines/batch.py`)
or, with `engine="pymunk"`, the pymunk engine's step. An action is each dog's force, taken
as a controller's output is (docs/world.md#step-order). The reward (`reward=`) is `captured`,
the sheep captured by the step over the sheep count, so an episode's return is the paper's
fitness, or `shaped`: that plus gamma * Phi(s') - Phi(s), a potential-based shaping term
(docs/environments.md#rewards) that leaves the optimal policy unchanged.

Seeds: `reset(seed=s)` starts the episodes of `run_episodes(scenario, controller, n, seed=s)`
in order: the first reset after it plays that run's episode 0, the next reset episode 1, and
so on (a vector environment hands them to its sub-environments in index order, then to each
as it resets). Without any seed the scenario's `seed` is used; `options={"episode_seed": u}`
starts from the engine's uint64 episode seed u itself.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from pettingzoo import ParallelEnv

from ..analysis.ranges import feature_ranges
from ..controllers.kinds import Controller
from ..controllers.loading import load_sheep
from ..controllers.program import ProgramError
from ..engines.batch import (
    NO_SHAPING,
    EpisodeBatch,
    all_features,
    flock_potential,
    reset,
    shaping_constants,
    step,
)
from ..engines.episodes import Trajectories
from ..scenario.features import enabled_features, feature_bounds, feature_index
from ..scenario.loading import load_scenario
from ..scenario.schema import ENGINES, Scenario, ScenarioError, parse_scenario
from ..world.geometry import Constant, build_world
from ..world.rng import EpisodeSeeds
from ..world.rules import forget

OBSERVATIONS = ("features", "normalised", "state")
REWARDS = ("captured", "shaped")
#: The weights of the shaping potential's flock terms: the free sheep's distances to the pen
#: entrance's midpoint and to their centre of mass (docs/environments.md#rewards).
GOAL_WEIGHT, SPREAD_WEIGHT = 1.0, 1.0
#: The default weight of its dog term, each dog's distance to its steering point (`dog_weight`):
#: 0, the potential without it; the PPO recipe (learning/recipe.py) uses 1.
DOG_WEIGHT = 0.0
DEFAULT_GAMMA = 0.99  # stable-baselines3 PPO's default discount
RENDER_FPS = 25
NOT_FINITE = "action: every force component must be finite"


class HerdingEnvError(ValueError):
    """An environment argument or action that cannot be used; one line naming it."""


#: A scenario file's path, plain scenario data, a Scenario, or None for the paper's one-dog defaults.
ScenarioLike = str | Path | Scenario | Mapping[str, Any] | None


def as_scenario(scenario: ScenarioLike) -> Scenario:
    """The Scenario `scenario` names; ScenarioError naming the file or key if it is invalid,
    HerdingEnvError for a world the environments do not step (`feature_frame: pen`, whose
    forces are read in the pen's frame: an action is a force in the field's)."""
    if scenario is None:
        return Scenario()
    if isinstance(scenario, (str, Path)):
        scenario = load_scenario(scenario)
    elif not isinstance(scenario, Scenario):
        scenario = parse_scenario(scenario, source="<environment scenario>")
    if scenario.feature_frame == "pen":
        raise HerdingEnvError(
            "feature_frame: pen: an action is a force in the field's frame; give absolute or relative"
        )
    return scenario


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise HerdingEnvError(f"{name}: must be one of {', '.join(allowed)} (got {value!r})")
    return value


def _widened(low: np.ndarray, high: np.ndarray) -> spaces.Box:
    """A float64 Box a little wider than [low, high], for bounds that hold in real arithmetic
    and that rounding may pass by a unit in the last place (a velocity after the speed cap)."""
    slack = 1e-9 * np.maximum(1.0, np.maximum(np.abs(low), np.abs(high)))
    return spaces.Box(low - slack, high + slack, dtype=np.float64)


def as_sheep(sheep: str | Controller | None, scenario: Scenario) -> Controller | None:
    """The sheep controller an environment's `sheep` names: None or `paper` (the paper's
    sheep), a sheep-program file (reading what the scenario's sheep sense), or a sheep
    controller; HerdingEnvError if it cannot be read."""
    if sheep is None or not isinstance(sheep, str):
        return sheep
    try:
        return load_sheep(sheep, scenario)
    except ProgramError as error:
        raise HerdingEnvError(f"sheep: {error}") from None


class Reward:
    """How a step is rewarded: the captured fraction it gained, plus with shaping
    gamma * Phi(s') - Phi(s) (`engines.batch.flock_potential`, computed in the step's call)."""

    def __init__(self, scenario: Scenario, reward: str, gamma: float, dog_weight: float = DOG_WEIGHT) -> None:
        """`reward`: `captured` or `shaped`; `gamma` in (0, 1], the learner's discount;
        `dog_weight` >= 0, the weight of the potential's dog term."""
        self.mode = _choice("reward", reward, REWARDS)
        if not (isinstance(gamma, (int, float)) and 0.0 < gamma <= 1.0):
            raise HerdingEnvError(f"gamma: must be a number in (0, 1] (got {gamma!r})")
        if not (isinstance(dog_weight, (int, float)) and 0.0 <= dog_weight < np.inf):
            raise HerdingEnvError(f"dog_weight: must be a finite number >= 0 (got {dog_weight!r})")
        self.gamma = float(gamma)
        self.shaped = self.mode == "shaped"
        weights = (GOAL_WEIGHT, SPREAD_WEIGHT, float(dog_weight))
        self.shaping = shaping_constants(scenario, *weights) if self.shaped else NO_SHAPING

    def __call__(self, newly: Any, flock: Any, potential: Any, previous: Any) -> Any:
        """The reward of a step that captured `newly` of the episode's `flock` sheep and moved
        the potential from `previous` to `potential` (numbers or arrays alike)."""
        if self.shaped:
            return newly / flock + (self.gamma * potential - previous)
        return newly / flock


class Layout:
    """What an agent of a scenario observes and does: the spaces, and observations from
    the world's arrays (with any leading batch dimensions)."""

    def __init__(self, scenario: Scenario, observation: str) -> None:
        """`observation`: `features` (each dog's terminals, in `feature_names()` order),
        `normalised` (the same, each mapped from the feature table's bounds `feature_bounds`
        [low, high] to [-1, 1]) or `state` (every position and velocity, and which sheep
        are captured)."""
        self.mode = _choice("observation", observation, OBSERVATIONS)
        self.scenario = scenario
        self.feature_names = scenario.feature_names()
        self.selected = np.array(list(feature_index(scenario).values()), dtype=np.intp)
        first = int(self.selected[0]) if len(self.selected) else 0
        contiguous = np.array_equal(self.selected, np.arange(first, first + len(self.selected)))
        self._columns = slice(first, first + len(self.selected)) if contiguous else self.selected
        dogs, sheep = scenario.dogs.count, scenario.sheep.most
        v_dog = scenario.dogs.v_max
        self.action_space = spaces.Box(-2 * v_dog, 2 * v_dog, shape=(dogs, 2), dtype=np.float64)
        if self.mode != "state":
            ranges = feature_ranges(scenario)  # what every feature can be (docs/world.md#feature-ranges)
            low, high = (
                np.tile([getattr(ranges[name], end) for name in self.feature_names], (dogs, 1)) for end in ("lo", "hi")
            )
            if self.mode == "normalised":
                self.centre, self.scale = normalisation(scenario)
                low, high = (low - self.centre) * self.scale, (high - self.centre) * self.scale
            self.observation_space: spaces.Space = spaces.Box(low, high, dtype=np.float64)
        else:
            self.observation_space = spaces.Dict(
                {
                    "dogs": self._positions(dogs),
                    "dog_velocity": self._velocities(dogs, v_dog),
                    "sheep": self._positions(sheep),
                    "sheep_velocity": self._velocities(sheep, scenario.sheep.v_max),
                    "captured": spaces.MultiBinary(sheep),
                }
            )

    def _positions(self, count: int) -> spaces.Box:
        field = self.scenario.field
        return _widened(np.zeros((count, 2)), np.tile([field.width, field.height], (count, 1)))

    @staticmethod
    def _velocities(count: int, v_max: float) -> spaces.Box:
        return _widened(np.full((count, 2), -v_max), np.full((count, 2), v_max))

    def observe(
        self,
        features: np.ndarray,
        dogs: np.ndarray,
        dog_velocity: np.ndarray,
        sheep: np.ndarray,
        sheep_velocity: np.ndarray,
        free: np.ndarray,
    ) -> np.ndarray | dict[str, np.ndarray]:
        """The observation of this state (a copy)."""
        if self.mode == "features":
            return features[..., self._columns].copy()
        if self.mode == "normalised":
            return (features[..., self._columns] - self.centre) * self.scale
        return {
            "dogs": dogs.copy(),
            "dog_velocity": dog_velocity.copy(),
            "sheep": sheep.copy(),
            "sheep_velocity": sheep_velocity.copy(),
            "captured": (~free).astype(np.int8),
        }

    def forces(self, action: Any, batch: tuple[int, ...] = (), finite: bool = True) -> np.ndarray:
        """`action` as float64 forces of shape batch + (dogs, 2); HerdingEnvError if it
        has another shape or (unless `finite` is False: the caller checks) a component
        that is not a finite number."""
        shape = batch + self.action_space.shape
        if type(action) is np.ndarray and action.dtype == np.float64 and action.shape == shape:
            forces = action  # the common case, checked without a copy
            if finite and not np.isfinite(forces).all():
                raise HerdingEnvError(NOT_FINITE)
            return forces
        try:
            forces = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise HerdingEnvError(
                f"action: must be an array of numbers of shape {shape} (a force per dog), got {type(action).__name__}"
            ) from None
        if forces.shape != shape:
            raise HerdingEnvError(f"action: must have shape {shape} (a force (fx, fy) per dog), got {forces.shape}")
        if finite and not np.isfinite(forces).all():
            raise HerdingEnvError(NOT_FINITE)
        return forces


def normalisation(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Per enabled feature, the centre c and scale k with (x - c) * k mapping the feature
    table's bounds [low, high] (`feature_bounds`) to [-1, 1]; k = 0 for a feature that
    takes one value only (a lone dog's rank), which observes as 0."""
    bounds = np.array([feature_bounds(feature, scenario) for feature in enabled_features(scenario)]).reshape(-1, 2)
    low, high = bounds[:, 0], bounds[:, 1]
    width = high - low
    return (low + high) / 2, np.divide(2.0, width, out=np.zeros_like(width), where=width > 0)


class _KernelRun:
    """One episode on the batch engine's arrays (an EpisodeBatch of one): the forces checked
    and the step taken, with the potential if shaping, in one compiled call."""

    def __init__(
        self, scenario: Scenario, seed: np.uint64, shaping: np.ndarray, sheep: Controller | None = None
    ) -> None:
        self.world = build_world(scenario)
        self.batch = EpisodeBatch.allocate(self.world, 1, sheep)
        self.shaping = shaping
        reset(self.world, self.batch, np.zeros(1, dtype=np.int64), np.array([seed], dtype=np.uint64), shaping)
        b = self.batch
        self.potential = b.potential
        self.dogs, self.dog_velocity, self.sheep = b.dogs[0], b.dog_velocity[0], b.sheep[0]
        self.sheep_velocity, self.free, self.features, self.captured_at = (
            b.sheep_velocity[0],
            b.free[0],
            b.features[0],
            b.captured_at[0],
        )

    @property
    def pen(self) -> int:
        """The placement the episode drew."""
        return int(self.batch.pen[0])

    @property
    def vision(self) -> float:
        """The radius the episode's dogs see within (inf: the whole field)."""
        return math.sqrt(self.batch.constants[0, Constant.VISION2])

    @property
    def flock(self) -> int:
        """How many sheep the episode has (docs/world.md#flock-size)."""
        return int(self.batch.constants[0, Constant.FLOCK])

    def step(self, forces: np.ndarray) -> int:
        if not step(self.world, self.batch, forces[None], False, self.shaping):
            raise HerdingEnvError(NOT_FINITE)
        return int(self.batch.newly[0])


class _PymunkRun:
    """One episode in a pymunk space (the pymunk engine's step)."""

    def __init__(
        self, scenario: Scenario, seed: np.uint64, shaping: np.ndarray, sheep: Controller | None = None
    ) -> None:
        from ..engines.pymunk_engine import PymunkEpisode

        self.shaping, self.potential = shaping, np.zeros(1)
        self.world = world = build_world(scenario)
        self.captured_at = np.full(world.sheep, -1, dtype=np.int64)
        self.episode = episode = PymunkEpisode(scenario, world, seed, self.captured_at, sheep)
        self.dogs, self.dog_velocity = episode.dogs, episode.dog_velocity
        # Every row, as the kernel's batch observes them: past the flock, at its spawn and not free.
        self.sheep, self.sheep_velocity, self.free = (
            episode.spawned_sheep,
            episode.spawned_velocity,
            episode.spawned_free,
        )
        self.features = np.empty((world.dogs, world.feature_count))
        self.memory = np.empty((world.dogs, 3))
        forget(episode.c, self.memory)
        self._observed()

    @property
    def pen(self) -> int:
        """The placement the episode drew."""
        return self.episode.pen

    @property
    def vision(self) -> float:
        """The radius the episode's dogs see within (inf: the whole field)."""
        return math.sqrt(self.episode.c[Constant.VISION2])

    @property
    def flock(self) -> int:
        """How many sheep the episode has (docs/world.md#flock-size)."""
        return len(self.episode.sheep)

    def _observed(self) -> None:
        c, sheep, free = self.episode.c, self.episode.sheep, self.episode.free  # the pen drawn, the flock
        all_features(c, self.dogs, sheep, free, self.memory, self.features)
        if self.shaping is not NO_SHAPING:
            self.potential[0] = flock_potential(c, self.shaping, sheep, free, self.dogs, self.features)

    def step(self, forces: np.ndarray) -> int:
        if not np.isfinite(forces).all():
            raise HerdingEnvError(NOT_FINITE)
        newly = self.episode.step(forces)
        self._observed()
        return newly


class _History:
    """The frames of the episodes played, for the render modes: the current one grows, the
    finished ones are kept for a Rerun recording."""

    def __init__(self, frames: int) -> None:
        self.frames = frames
        self.finished: list[Trajectories] = []
        self.current: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []

    def add(self, run: _KernelRun | _PymunkRun) -> None:
        self.current.append((run.sheep.copy(), run.dogs.copy(), run.dog_velocity.copy()))

    def trajectories(self, run: _KernelRun | _PymunkRun, frames: int | None = None) -> Trajectories:
        """The current episode, `run`'s, as Trajectories (padded with its last frame to `frames`)."""
        track = self.current + [self.current[-1]] * max(0, (frames or len(self.current)) - len(self.current))
        sheep, dogs, velocity = (np.stack(part)[None] for part in zip(*track))
        pens, visions = np.array([run.pen]), np.array([run.vision])
        return Trajectories(sheep, dogs, velocity, run.captured_at[None].copy(), pens, visions)

    def finish(self, run: _KernelRun | _PymunkRun) -> None:
        if self.current:
            self.finished.append(self.trajectories(run, self.frames))
        self.current = []


class HerdingEnv(gym.Env):
    """One episode of a scenario: observations (dogs, features) or the whole state, an
    action of a force per dog, the captured fraction gained (and with `shaped` a shaping
    term) as reward (module docstring)."""

    metadata = {"render_modes": ["rgb_array", "rerun"], "render_fps": RENDER_FPS}

    def __init__(
        self,
        scenario: ScenarioLike = None,
        observation: str = "features",
        engine: str | None = None,
        render_mode: str | None = None,
        recording: str | Path | None = None,
        reward: str = "captured",
        gamma: float = DEFAULT_GAMMA,
        dog_weight: float = DOG_WEIGHT,
        sheep: str | Controller | None = None,
    ) -> None:
        """`scenario`: a file, plain data or a Scenario; `engine`: kernel or pymunk (default
        the scenario's); `render_mode`: rgb_array (a frame like `evolution.render`'s) or rerun
        (every episode played is written to the Rerun file `recording`, default
        `<scenario name>-env.rrd`, on `close`); `reward`: captured or shaped, with the
        shaping's discount `gamma` (the learner's) and its dog term's weight `dog_weight`;
        `sheep`: the sheep, a sheep-program file or controller (docs/world.md#sheep-program;
        default: the paper's)."""
        self.scenario = as_scenario(scenario)
        self.sheep = as_sheep(sheep, self.scenario)
        self.layout = Layout(self.scenario, observation)
        self.reward = Reward(self.scenario, reward, gamma, dog_weight)
        self.engine = _choice("engine", engine or self.scenario.engine, ENGINES)
        if self.engine == "pymunk":
            from ..engines.pymunk_engine import check_no_tunnelling

            check_no_tunnelling(self.scenario)
        if render_mode is not None:
            _choice("render_mode", render_mode, tuple(self.metadata["render_modes"]))
        self.render_mode = render_mode
        self.recording = Path(recording or f"{self.scenario.name}-env.rrd")
        self.observation_space, self.action_space = self.layout.observation_space, self.layout.action_space
        self._seeds = EpisodeSeeds(self.scenario.seed)
        self._steps = self.scenario.simulation.steps
        self._run: _KernelRun | _PymunkRun | None = None
        self._history = _History(self._steps + 1) if render_mode else None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Start the next episode (see the module docstring for seeds)."""
        super().reset(seed=seed)
        if seed is not None:
            self._seeds = EpisodeSeeds(seed)
        if options and "episode_seed" in options:
            episode_seed = np.uint64(options["episode_seed"])
        else:
            episode_seed = self._seeds.next()
        if self._history is not None and self._run is not None:
            self._history.finish(self._run)
        self._run = (_KernelRun if self.engine == "kernel" else _PymunkRun)(
            self.scenario, episode_seed, self.reward.shaping, self.sheep
        )
        self._frame, self._captured, self._episode_seed = 0, 0, int(episode_seed)
        self._potential = self._run.potential.item()
        if self._history is not None:
            self._history.add(self._run)
        return self._observe(), self._info()

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """One step of the world with dog d pushed by the force `action[d]`."""
        run = self._run
        if run is None:
            raise HerdingEnvError("step: call reset() first")
        previous = self._potential
        newly = run.step(self.layout.forces(action, finite=False))  # the run checks
        self._potential = run.potential.item()  # a Python float: cheaper arithmetic
        self._frame += 1
        self._captured += newly
        if self._history is not None:
            self._history.add(run)
        terminated = self._captured == run.flock
        return (
            self._observe(),
            self.reward(newly, run.flock, self._potential, previous),
            terminated,
            not terminated and self._frame >= self._steps,
            self._info(),
        )

    def _observe(self) -> Any:
        run = self._run
        return self.layout.observe(run.features, run.dogs, run.dog_velocity, run.sheep, run.sheep_velocity, run.free)

    def _info(self) -> dict[str, Any]:
        info = {
            "captured": self._captured,
            "captured_fraction": self._captured / self._run.flock,
            "frame": self._frame,
            "episode_seed": self._episode_seed,
        }
        if self.reward.shaped:
            info["potential"] = self._potential
        return info

    def render(self) -> np.ndarray | None:
        """rgb_array: the current frame, uint8 (600, 600, 3); rerun: None (written on close)."""
        if self.render_mode != "rgb_array" or self._history is None or self._run is None:
            return None
        from ..pictures.render import frame_image

        return frame_image(
            self.scenario,
            self._history.trajectories(self._run),
            title=f"{self.scenario.name} · episode seed {self._episode_seed}",
        )

    def close(self) -> None:
        """With render_mode rerun, write every episode played to the recording."""
        if self.render_mode == "rerun" and self._history is not None and self._run is not None:
            from ..pictures.recording import record_episodes

            self._history.finish(self._run)
            played = self._history.finished
            joined = Trajectories(
                *(
                    np.concatenate([getattr(t, name) for t in played])
                    for name in ("sheep", "dogs", "dog_velocity", "captured_at", "pens", "visions")
                )
            )
            record_episodes(self.scenario, joined, self.recording, title=f"{self.scenario.name}: environment")
            self._history.finished, self._run = [], None
        super().close()


class HerdingVectorEnv(VectorEnv):
    """`num_envs` episodes of a scenario stepped together by one compiled parallel call.

    Sub-environments reset themselves in the step that ends their episode (Gymnasium's
    same-step autoreset): that step returns the next episode's first observation, with the
    last one in `infos["final_obs"]` (and `infos["_final_obs"]` marking which).
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        scenario: ScenarioLike = None,
        observation: str = "features",
        engine: str = "kernel",
        reward: str = "captured",
        gamma: float = DEFAULT_GAMMA,
        dog_weight: float = DOG_WEIGHT,
        sheep: str | Controller | None = None,
    ) -> None:
        """As HerdingEnv, on the kernel engine only: pymunk steps one episode at a time."""
        if not isinstance(num_envs, int) or num_envs < 1:
            raise HerdingEnvError(f"num_envs: must be a positive integer (got {num_envs!r})")
        if engine != "kernel":
            raise HerdingEnvError(f"engine: the vector environment runs on the kernel engine only (got {engine!r})")
        self.scenario = as_scenario(scenario)
        self.layout = Layout(self.scenario, observation)
        self.reward = Reward(self.scenario, reward, gamma, dog_weight)
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = (
            self.layout.observation_space,
            self.layout.action_space,
        )
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.world = build_world(self.scenario)
        self.batch = EpisodeBatch.allocate(self.world, num_envs, as_sheep(sheep, self.scenario))
        self._seeds = EpisodeSeeds(self.scenario.seed)
        self._steps = self.scenario.simulation.steps

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Start a new episode in every sub-environment (see the module docstring for seeds)."""
        super().reset(seed=seed)
        if seed is not None:
            self._seeds = EpisodeSeeds(seed)
        reset(self.world, self.batch, np.arange(self.num_envs), self._seeds.next(self.num_envs), self.reward.shaping)
        return self._observe(), {}

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One step of every episode; ended ones restart at once (the class docstring)."""
        forces = self.layout.forces(actions, (self.num_envs,))
        batch = self.batch
        previous = batch.potential.copy() if self.reward.shaped else batch.potential
        step(self.world, batch, forces, True, self.reward.shaping)
        flocks = batch.constants[:, Constant.FLOCK]
        rewards = self.reward(batch.newly, flocks, batch.potential, previous)
        terminated = batch.captured == flocks
        truncated = ~terminated & (batch.frame >= self._steps)
        observation = self._observe()
        infos: dict[str, Any] = {"captured": batch.captured.copy()}
        if self.reward.shaped:
            infos["potential"] = batch.potential.copy()
        ended = terminated | truncated
        if ended.any():
            infos |= {"final_obs": observation, "_final_obs": ended}
            restart = np.flatnonzero(ended)
            reset(self.world, batch, restart, self._seeds.next(len(restart)), self.reward.shaping)
            observation = self._observe()
        return observation, rewards, terminated, truncated, infos

    def _observe(self) -> Any:
        b = self.batch
        return self.layout.observe(b.features, b.dogs, b.dog_velocity, b.sheep, b.sheep_velocity, b.free)


class HerdingParallelEnv(ParallelEnv):
    """PettingZoo: each dog an agent (`dog_0`, ...), its features its observation, its force
    its action, every agent rewarded with the captured fraction the step gained."""

    metadata = {
        "name": "shepherd_herding_v0",
        "render_modes": HerdingEnv.metadata["render_modes"],
        "render_fps": RENDER_FPS,
    }

    def __init__(
        self,
        scenario: ScenarioLike = None,
        engine: str | None = None,
        render_mode: str | None = None,
        observation: str = "features",
        reward: str = "captured",
        gamma: float = DEFAULT_GAMMA,
        dog_weight: float = DOG_WEIGHT,
        sheep: str | Controller | None = None,
    ) -> None:
        """As HerdingEnv, with `features` or `normalised` observations."""
        if observation == "state":
            raise HerdingEnvError("observation: each agent observes its own features (features or normalised)")
        self.env = HerdingEnv(
            scenario, observation, engine, render_mode, reward=reward, gamma=gamma, dog_weight=dog_weight, sheep=sheep
        )
        self.render_mode = render_mode
        self.possible_agents = [f"dog_{d}" for d in range(self.env.scenario.dogs.count)]
        self.agents: list[str] = []
        features = self.env.observation_space
        self._observation_space = spaces.Box(features.low[0], features.high[0], dtype=np.float64)
        self._action_space = spaces.Box(self.env.action_space.low[0], self.env.action_space.high[0], dtype=np.float64)

    def observation_space(self, agent: str) -> spaces.Box:
        """One dog's features."""
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Box:
        """One dog's force."""
        return self._action_space

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start the next episode, every dog an agent again."""
        observation, info = self.env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._per_agent(observation), {agent: dict(info) for agent in self.agents}

    def step(self, actions: Mapping[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        """One step with each agent's force; when the episode ends every agent leaves."""
        missing = [agent for agent in self.agents if agent not in actions]
        if missing:
            raise HerdingEnvError(f"actions: no force for {', '.join(missing)}")
        observation, reward, terminated, truncated, info = self.env.step([actions[a] for a in self.agents])
        agents = self.agents
        if terminated or truncated:
            self.agents = []
        return (
            self._per_agent(observation, agents),
            {a: reward for a in agents},
            {a: terminated for a in agents},
            {a: truncated for a in agents},
            {a: dict(info) for a in agents},
        )

    def _per_agent(self, observation: np.ndarray, agents: list[str] | None = None) -> dict[str, np.ndarray]:
        return {agent: observation[d] for d, agent in enumerate(agents or self.agents)}

    def render(self) -> np.ndarray | None:
        """As HerdingEnv.render."""
        return self.env.render()

    def close(self) -> None:
        """As HerdingEnv.close."""
        self.env.close()


def parallel_env(
    scenario: ScenarioLike = None, engine: str | None = None, render_mode: str | None = None, **options: Any
) -> HerdingParallelEnv:
    """The PettingZoo parallel environment of `scenario` (HerdingParallelEnv; `options`:
    observation, reward, gamma, dog_weight)."""
    return HerdingParallelEnv(scenario, engine, render_mode, **options)


__all__ = [
    "HerdingEnv",
    "HerdingEnvError",
    "HerdingParallelEnv",
    "HerdingVectorEnv",
    "Layout",
    "Reward",
    "ScenarioError",
    "as_scenario",
    "parallel_env",
]
