"""`python -m evolution.train_ppo SCENARIO`: train a PPO dog, save it and measure it.

    python -m evolution.train_ppo scenarios/paper/one_dog.yaml --minutes 15 --out ppo-dog.zip

A thin command over `shepherd_pymunk.learning.training` (the recipe and its arguments:
`shepherd_pymunk.learning.recipe`), imported only when it runs: evolution imports without
the learning libraries, and without them the command says which extra it needs.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from types import ModuleType

from .cli import UserError, run_command


def _learning(module: str) -> ModuleType:
    """`shepherd_pymunk.learning.<module>`; UserError in one line if its libraries are missing."""
    import importlib

    try:
        return importlib.import_module(f"shepherd_pymunk.learning.{module}")
    except ImportError as error:
        raise UserError(
            f"python -m evolution.train_ppo needs the rl-train extra (pip install 'shepherd-gp[rl-train]'); "
            f"{error.name or 'a library'} cannot be imported"
        ) from None


def build_parser() -> argparse.ArgumentParser:
    """The command's arguments (the recipe's)."""
    return _learning("recipe").build_parser()


def main(argv: Sequence[str] | None = None) -> int:
    """Train, save, measure and print (`shepherd_pymunk.learning.training.main`)."""
    return _learning("training").main(argv)


if __name__ == "__main__":
    run_command(main)
