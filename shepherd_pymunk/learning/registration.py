"""Registration of the environments with Gymnasium, when Gymnasium is installed (the `rl`
extra): `import shepherd_pymunk` calls `register_environments`, which does nothing without it."""

from __future__ import annotations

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
