"""One failure keeps the others: a study runs each of its parts (a sweep's seeds, the
reproduction's experiments) through `attempt`, stores a failure as that part's result and
goes on; the command reports the failed parts and exits 1 (`evolution.cli.study_status`)."""

from __future__ import annotations

import traceback
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

T = TypeVar("T")


@dataclass(frozen=True)
class Failure:
    """A part of a study that raised: `error` is one line, `<exception type>: <message>`."""

    error: str
    traceback: str


def attempt(part: Callable[[], T]) -> T | Failure:
    """`part()`, or the Failure it raised (any Exception; Ctrl-C and exits pass through)."""
    try:
        return part()
    except Exception as error:  # one part's failure must not lose the others
        return Failure(f"{type(error).__name__}: {error}", traceback.format_exc())
