"""The console scripts of pyproject.toml's [project.scripts]: `shepherd-run ARGS` is
`python -m evolution.run ARGS`, and so on for every command, with the same one-line errors
and exit statuses (`cli.run_command`). Each imports its command only when it runs."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import NoReturn

from .cli import run_command


def _script(module: str) -> Callable[[], NoReturn]:
    """The console script running `module`'s `main` on the command line's arguments."""

    def script() -> NoReturn:
        run_command(importlib.import_module(module).main)

    script.__doc__ = f"`python -m {module}`, as a console script."
    return script


run = _script("evolution.run")
sweep = _script("evolution.sweep")
evaluate = _script("evolution.evaluate")
replay = _script("evolution.replay")
render = _script("evolution.render")
explain = _script("evolution.explain")
paper = _script("evolution.paper")
study = _script("evolution.study")
train_ppo = _script("evolution.train_ppo")
