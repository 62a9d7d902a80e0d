"""Registration of the environments with Gymnasium, when Gymnasium is installed (the `rl`
extra): `import shepherd_pymunk` calls `register_environments`, which does nothing without it.
`make` and `make_vec` make them as Gymnasium's own functions do, wrappers included, for code
outside this room (which does not import Gymnasium itself: tools/bench.py)."""

from __future__ import annotations

from typing import Any

ENV_ID = "shepherd_pymunk/Herding-v0"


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
