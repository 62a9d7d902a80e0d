"""A learned policy as a controller: saved with what it observes, loaded for a scenario, and
run on the same episodes as the kernel runs a program (the `rl-train` extra for loading).

A policy is not a compiled controller kind: its network runs in torch, not in the kernel's
compiled loop, and evaluating it there one episode at a time would put the hot loop in
Python. So `run_policy` runs every episode through the stepped batch engine
(`engines/batch.py`, the world's compiled rules), and at each step evaluates the network
once on all the episodes' observations together (one batched forward pass, deterministic
actions). Episode e starts from the seed the kernel gives episode e of
`run_episodes(scenario, controller, n, seed)`, as the environments' `reset(seed)` does, and
the results are `run_episodes`'s: an `EpisodeResults`, with `Trajectories` if asked.

A policy file is stable-baselines3's zip with one more member, `shepherd.json`: the
observation mode, the dogs and the feature names it was trained on, so that a policy is
never run on features it was not trained to read. Neither torch nor stable-baselines3 is
imported before a policy is loaded.
"""

from __future__ import annotations

import io
import json
import reprlib
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..engines.batch import EpisodeBatch, reset, step
from ..engines.episodes import EpisodeResults, Trajectories
from ..inputs.reading import POLICY_METADATA, InputError, open_regular, read_member
from ..outputs.atomic import atomic_output
from ..scenario.schema import Scenario
from ..world.geometry import build_world
from ..world.rng import episode_seeds
from .env import OBSERVATIONS, Layout

METADATA = "shepherd.json"
# A wrong value in a message, cut short.
_SHOWN = reprlib.Repr()
_SHOWN.maxstring = _SHOWN.maxother = 60
EXTRA = "the rl-train extra (pip install 'shepherd-gp[rl-train]': stable-baselines3 and torch)"


class PolicyError(ValueError):
    """A policy file that cannot be used on a scenario, or a missing extra; one line."""


def missing_extra(what: str, error: ImportError) -> PolicyError:
    """The one-line error for `what` needing the rl-train extra that is not installed."""
    return PolicyError(f"{what} needs {EXTRA}; {error.name or 'it'} cannot be imported")


def policy_input(observation: np.ndarray) -> np.ndarray:
    """Observations (episodes, dogs, features) as a policy network reads them: flat, float32."""
    return observation.reshape(observation.shape[0], -1).astype(np.float32)


def save_policy(model: Any, path: str | Path, scenario: Scenario, observation: str) -> Path:
    """Write the stable-baselines3 `model`, trained on `scenario`'s `observation` features,
    to `path` (a .zip) atomically, with the metadata `load_policy` checks; the path."""
    buffer = io.BytesIO()
    model.save(buffer)
    metadata = {
        "algorithm": type(model).__name__,
        "observation": observation,
        "scenario": scenario.name,
        "dogs": scenario.dogs.count,
        "features": scenario.feature_names(),
        "feature_frame": scenario.feature_frame,
    }
    with zipfile.ZipFile(buffer, "a") as archive:
        archive.writestr(METADATA, json.dumps(metadata, indent=1))
    with atomic_output(path) as temporary:
        temporary.write_bytes(buffer.getvalue())
    return Path(path)


@dataclass(frozen=True)
class Policy:
    """A loaded policy: its network and what it observes, checked against a scenario."""

    path: Path
    model: Any  # a stable-baselines3 algorithm
    observation: str
    layout: Layout

    def forces(self, observation: np.ndarray) -> np.ndarray:
        """Each episode's dogs' forces (episodes, dogs, 2) float64: the deterministic actions
        of one batched forward pass over `observation` (episodes, dogs, features)."""
        actions, _ = self.model.predict(policy_input(observation), deterministic=True)
        return np.ascontiguousarray(actions, dtype=np.float64).reshape(observation.shape[0], -1, 2)

    @property
    def text(self) -> str:
        """A line describing the policy (where a program would show its text)."""
        return f"learned policy {self.path.name} ({type(self.model).__name__}, {self.observation} features)"


def load_policy(path: str | Path, scenario: Scenario) -> Policy:
    """The policy saved at `path` by `save_policy`, for `scenario`; PolicyError naming the
    file if it cannot be read, was trained on other features, or the extra is missing."""
    path = Path(path)
    metadata = read_metadata(path)
    trained = (metadata.get("dogs"), metadata.get("features"), metadata.get("feature_frame"))
    wanted = (scenario.dogs.count, scenario.feature_names(), scenario.feature_frame)
    if trained != wanted:
        raise PolicyError(
            f"{path}: trained on {trained[0]} dog(s) reading {', '.join(trained[1] or [])} ({trained[2]} frame); "
            f"{scenario.name} has {wanted[0]} reading {', '.join(wanted[1])} ({wanted[2]} frame)"
        )
    try:
        import stable_baselines3
    except ImportError as error:
        raise missing_extra(f"{path}: a learned policy", error) from None
    algorithm = getattr(stable_baselines3, str(metadata.get("algorithm")), None)
    if algorithm is None:
        raise PolicyError(f"{path}: unknown stable-baselines3 algorithm {metadata.get('algorithm')!r}")
    model = algorithm.load(path, device="cpu")
    return Policy(path, model, metadata["observation"], Layout(scenario, metadata["observation"]))


#: Each field of a policy's metadata, and the type its value must be.
_FIELDS: dict[str, type] = {
    "algorithm": str,
    "observation": str,
    "scenario": str,
    "dogs": int,
    "features": list,
    "feature_frame": str,
}
_TYPE_NAMES = {str: "a string", int: "an integer", list: "a list"}
_JSON_NAMES = {
    list: "an array",
    str: "a string",
    int: "a number",
    float: "a number",
    bool: "a boolean",
    type(None): "null",
}


def read_metadata(path: Path) -> dict[str, Any]:
    """The metadata that `save_policy` wrote into the archive at `path`, every field of the
    right type (`observation` one of the environments' modes); PolicyError naming the file
    and what is wrong otherwise."""
    try:
        with open_regular(path, "the policy") as handle, zipfile.ZipFile(handle) as archive:
            metadata = json.loads(read_member(archive, METADATA, POLICY_METADATA, str(path)))
    except InputError as error:
        raise PolicyError(str(error)) from None
    except (OSError, zipfile.BadZipFile, ValueError, RecursionError) as error:  # json: not JSON, or nested too deep
        reason = (
            error.strerror if isinstance(error, OSError) and error.strerror else "not a policy saved by save_policy"
        )
        raise PolicyError(f"{path}: cannot read the policy ({reason})") from None
    where = f"{path}: {METADATA}"
    if not isinstance(metadata, dict):
        got = _JSON_NAMES.get(type(metadata), "a value")
        raise PolicyError(f"{where}: must be a JSON object of the policy's fields (got {got})")
    for field, kind in _FIELDS.items():
        if field not in metadata:
            raise PolicyError(f"{where}: has no {field!r}")
        value = metadata[field]
        if not isinstance(value, kind) or isinstance(value, bool):
            raise PolicyError(f"{where}: {field!r} must be {_TYPE_NAMES[kind]} (got {_SHOWN.repr(value)})")
    if not all(isinstance(name, str) for name in metadata["features"]):
        raise PolicyError(f"{where}: 'features' must be a list of feature names")
    if metadata["observation"] not in OBSERVATIONS:
        raise PolicyError(f"{where}: 'observation' must be one of {', '.join(OBSERVATIONS)}")
    return metadata


def run_policy(
    scenario: Scenario, policy: Policy, episodes: int, seed: int | None = None, trajectories: bool = False
) -> EpisodeResults:
    """`episodes` fresh episodes driven by `policy`, from the starts of `run_episodes(scenario,
    ..., episodes, seed)` (default seed: the scenario's), stepped together on the batch
    engine; as the kernel, an episode whose sheep are all penned stops counting, and with
    `trajectories` every frame of every episode is kept."""
    started = time.perf_counter()
    seed = scenario.seed if seed is None else seed
    world = build_world(scenario)
    batch = EpisodeBatch.allocate(world, episodes)
    reset(world, batch, np.arange(episodes), episode_seeds(seed, episodes, 0))
    steps, sheep = scenario.simulation.steps, scenario.sheep.count
    track = Trajectories.allocate(episodes, episodes, steps + 1, sheep, world.dogs) if trajectories else None
    layout = policy.layout
    for frame in range(steps + 1):
        if track is not None:
            track.sheep[:, frame], track.dogs[:, frame], track.dog_velocity[:, frame] = (
                batch.sheep,
                batch.dogs,
                batch.dog_velocity,
            )
        if frame == steps or (track is None and (batch.captured == sheep).all()):
            break
        observation = layout.observe(
            batch.features, batch.dogs, batch.dog_velocity, batch.sheep, batch.sheep_velocity, batch.free
        )
        forces = layout.forces(policy.forces(observation), (episodes,))
        step(world, batch, forces, parallel=True)
    if track is not None:
        track.captured_at[:] = batch.captured_at
    seconds = time.perf_counter() - started
    return EpisodeResults(batch.captured.copy(), sheep, "kernel", seconds, track, captured_at=batch.captured_at.copy())
