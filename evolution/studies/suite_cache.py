"""Scores of the built-in controllers in a suite's worlds, kept on disk, so that scoring a
second program on a suite does not measure Strömbom there again (about half of a suite
run's cost; `python -m evolution.evaluate --suite`, `--no-cache` to measure afresh).

A score is kept under a key that hashes everything it depends on: the world as the
controller runs it (every setting, Strömbom's parameters included), the controller's name,
the episodes, the seed, the engine, the versions of Python and of the libraries a result
depends on, and the source of every module of shepherd_pymunk. An edit to the world's code,
to the world or to a library makes a new key, so a kept score is always the one a fresh
measurement gives. Only built-in controllers (their code is in that source) with the
paper's sheep are kept; a program, a policy and evolved sheep are always measured. The
scores live in `suite-scores/` of the package's cache folder (`cache_base()`), one small
json file a score, written atomically; a file that cannot be read is measured again.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import shepherd_pymunk
from shepherd_pymunk.controllers.loading import BASELINES, PAPER_SHEEP_NAME
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.compiled import cache_base

from ..runs.versions import versions

FOLDER = cache_base() / "suite-scores"


@dataclass(frozen=True)
class Measured:
    """A mean captured fraction and its standard error, and whether it was read from the cache."""

    mean: float
    sem: float
    cached: bool


@cache
def source_digest() -> str:
    """A hash of every module of shepherd_pymunk (its path and its bytes)."""
    package = Path(shepherd_pymunk.__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def key(scenario: Scenario, controller: str, episodes: int, seed: int | None, engine: str | None) -> str:
    """The hash a score is kept under (see the module docstring)."""
    what = {
        "world": scenario.resolved(),
        "controller": controller,
        "episodes": episodes,
        "seed": seed,
        "engine": engine,
        "versions": versions(),
        "source": source_digest(),
    }
    return hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()


def cacheable(controller: str, sheep: str) -> bool:
    """Whether a score of `controller` against `sheep` is kept: a built-in with the paper's sheep."""
    return controller in BASELINES and sheep == PAPER_SHEEP_NAME


def measured(
    scenario: Scenario,
    controller: str,
    episodes: int,
    seed: int | None,
    engine: str | None,
    measure: Callable[[], tuple[float, float]],
    *,
    use: bool = True,
    folder: Path | None = None,
) -> Measured:
    """The kept score of `controller` in `scenario` if there is one (and `use`), else
    `measure()`'s (mean, sem), kept for next time (when `use`)."""
    folder = FOLDER if folder is None else folder
    path = folder / f"{key(scenario, controller, episodes, seed, engine)}.json"
    if use:
        try:
            kept = json.loads(path.read_text(encoding="utf-8"))
            return Measured(float(kept["mean"]), float(kept["sem"]), True)
        except (OSError, ValueError, KeyError, TypeError):
            pass  # not kept yet, or unreadable: measure it
    mean, sem = measure()
    if use:
        with contextlib.suppress(OSError):  # a cache that cannot be written costs time, not correctness
            write_text_atomic(path, json.dumps({"mean": mean, "sem": sem}) + "\n")
    return Measured(mean, sem, False)
