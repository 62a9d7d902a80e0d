"""What every study's command line shares: `python -m evolution.study NAME` as its program
name, its module's docstring as its help, and lists of numbers read from one argument.

A study module exposes `build_parser()` and `main(argv) -> int`; `evolution.study` runs it,
and a RunError it raises is one line and exit status 2.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import TypeVar

from ..runs.errors import RunError

PROG = "python -m evolution.study"
T = TypeVar("T")


def summary(docstring: str) -> str:
    """A study's one-line description: its docstring's first paragraph, on one line."""
    return " ".join(docstring.strip().split("\n\n")[0].split())


def study_parser(name: str, docstring: str) -> argparse.ArgumentParser:
    """The parser of study `name`: its docstring's first paragraph as the description, the
    rest (usage examples and details, as written) after the arguments."""
    _, _, rest = docstring.strip().partition("\n\n")
    return argparse.ArgumentParser(
        prog=f"{PROG} {name}",
        description=summary(docstring),
        epilog=rest or None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


def numbers(text: str, kind: Callable[[str], T], option: str) -> list[T]:
    """A comma-separated list given to `option`, each item read by `kind` (int, float); RunError
    naming the option if an item is not one."""
    try:
        return [kind(part) for part in text.split(",")]
    except ValueError:
        raise RunError(
            f"{option}: not a comma-separated list of {getattr(kind, '__name__', kind)}s: {text!r}"
        ) from None


def one_thread() -> None:
    """A study worker's numba runs on one thread: one cell per worker process, one core each."""
    import numba

    numba.set_num_threads(1)
