"""A learned policy as a controller kind (`controllers.kinds.LEARNED_POLICY`): saved with what
it observes, loaded for a scenario (`load_controller` loads a `.zip` through
`learning.registration`), and run by `run_episodes` as every kind is (the `rl-train` extra
for loading).

Its network runs in torch, not in the kernel's compiled loop, and evaluating it there one
episode at a time would put the hot loop in Python. So the engines run it on the stepped
batch engine (`engines.stepped`, the world's compiled rules), and at each step it evaluates
the network once on all the episodes' observations together (`Policy.step_forces`: one
batched forward pass, deterministic actions). Episode e starts from the seed the kernel
gives episode e, as the environments' `reset(seed)` does.

A policy file is stable-baselines3's zip with one more member, `shepherd.json`: the
observation mode, the dogs and the feature names it was trained on, so that a policy is
never run on features it was not trained to read. Neither torch nor stable-baselines3 is
imported before a policy is loaded.
"""

from __future__ import annotations

import io
import json
import reprlib
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..controllers.kinds import LEARNED_POLICY, ControllerError
from ..engines.batch import EpisodeBatch
from ..inputs.reading import POLICY_METADATA, InputError, open_regular, read_member
from ..outputs.atomic import atomic_output
from ..scenario.schema import Scenario
from .env import OBSERVATIONS, Layout
from .extras import missing_extra

METADATA = "shepherd.json"
# A wrong value in a message, cut short.
_SHOWN = reprlib.Repr()
_SHOWN.maxstring = _SHOWN.maxother = 60


class PolicyError(ControllerError):
    """A policy file that cannot be used on a scenario; one line."""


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

    kind: ClassVar[int] = LEARNED_POLICY
    stack_size: ClassVar[int] = 0

    path: Path
    model: Any  # a stable-baselines3 algorithm
    observation: str
    layout: Layout

    def forces(self, observation: np.ndarray) -> np.ndarray:
        """Each episode's dogs' forces (episodes, dogs, 2) float64: the deterministic actions
        of one batched forward pass over `observation` (episodes, dogs, features)."""
        actions, _ = self.model.predict(policy_input(observation), deterministic=True)
        return np.ascontiguousarray(actions, dtype=np.float64).reshape(observation.shape[0], -1, 2)

    def step_forces(self, batch: EpisodeBatch) -> np.ndarray:
        """The forces (episodes, dogs, 2) of the policy's actions in `batch`'s current state,
        as the environments apply them: what the stepped batch engine asks each step."""
        observation = self.layout.observe(
            batch.features, batch.dogs, batch.dog_velocity, batch.sheep, batch.sheep_velocity, batch.free
        )
        return self.layout.forces(self.forces(observation), (observation.shape[0],))

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """None: a policy is not compiled, the stepped batch engine runs it (`engines.stepped`)."""
        raise ControllerError(f"{self.path}: a learned policy has no compiled code; run it with run_episodes")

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
