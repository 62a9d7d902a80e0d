"""What `import shepherd_pymunk` registers of this room, without importing its libraries: the
environments with Gymnasium when Gymnasium is installed (the `rl` extra), and the learned
policy as a controller kind that `load_controller` loads from a `.zip`
(docs/architecture.md#controller-kinds), importing `learning.policy`, and with it Gymnasium,
stable-baselines3 and torch, only when it loads one. `make` and `make_vec` make the
environments as Gymnasium's own functions do, wrappers included, for code outside this room
(which does not import Gymnasium itself: tools/bench.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..controllers.kinds import Controller
from ..controllers.loading import register_file_kind
from ..scenario.schema import Scenario
from .extras import missing_extra

ENV_ID = "shepherd_pymunk/Herding-v0"
#: A learned policy's file suffix: stable-baselines3's zip (`learning.policy.save_policy`).
POLICY_SUFFIX = ".zip"


def register_environments() -> bool:
    """Register ENV_ID (entry points in `shepherd_pymunk.learning.env`) if Gymnasium can be imported
    and has not got it yet; whether it is registered."""
    try:
        import gymnasium
    except ImportError:
        return False
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="shepherd_pymunk.learning.env:HerdingEnv",
            vector_entry_point="shepherd_pymunk.learning.env:HerdingVectorEnv",
            disable_env_checker=False,
        )
    return True


def make(**settings: Any) -> Any:
    """`gymnasium.make(ENV_ID, **settings)`: one environment, with Gymnasium's wrappers."""
    import gymnasium

    register_environments()
    return gymnasium.make(ENV_ID, **settings)


def make_vec(count: int, **settings: Any) -> Any:
    """`gymnasium.make_vec(ENV_ID, ...)`: `count` episodes stepped together by one compiled call."""
    import gymnasium

    register_environments()
    return gymnasium.make_vec(ENV_ID, num_envs=count, vectorization_mode="vector_entry_point", **settings)


def register_policy_kind() -> None:
    """Have `load_controller` load a POLICY_SUFFIX file as a learned policy (`load_learned_policy`)."""
    register_file_kind(POLICY_SUFFIX, load_learned_policy)


def load_learned_policy(path: Path, scenario: Scenario) -> Controller:
    """The learned policy at `path` for `scenario` (`learning.policy.load_policy`, imported only
    now); ControllerError in one line, naming the file, if it cannot be used or an extra is missing."""
    try:
        from .policy import load_policy
    except ImportError as error:
        raise missing_extra(f"{path}: a learned policy", error) from None
    return load_policy(path, scenario)
