"""The one way the world's rules and the batch kernel are compiled.

Rule functions are compiled with numba and never allocate, so they are compiled without
numba's reference counting: with it, every call that passes arrays pays atomic
increments and decrements that cost far more than the rule itself in the kernel's inner
loops (measured about 35 ns a call against 3 ns).

Compiled code is cached on disk. numba checks a cached function only against its own
source file, not against the functions it calls, so an edit to a rule would leave the
kernel's cache stale. The cache therefore lives in a folder named after a hash of every
compiled module's source: any edit starts a fresh cache.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from numba import config, njit

F = TypeVar("F", bound=Callable)

_PACKAGE = Path(__file__).resolve().parent.parent
_COMPILED_SOURCES = (
    "controllers/kinds.py",
    "controllers/forces.py",
    "engines/step.py",
    "world/compiled.py",
    "world/geometry.py",
    "world/sight.py",
    "world/rng.py",
    "world/rules.py",
    "controllers/program.py",
    "controllers/strombom.py",
    "scenario/strombom.py",
    "world/herding.py",
    "engines/kernel.py",
    "engines/batch.py",
)


def cache_base() -> Path:
    """The folder this package keeps its caches in: SHEPHERD_CACHE_DIR, else NUMBA_CACHE_DIR,
    else $XDG_CACHE_HOME/shepherd-gp (~/.cache/shepherd-gp)."""
    return Path(
        os.environ.get("SHEPHERD_CACHE_DIR")
        or os.environ.get("NUMBA_CACHE_DIR")
        or Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "shepherd-gp"
    )


def _cache_dir() -> str:
    digest = hashlib.sha256()
    for name in _COMPILED_SOURCES:
        digest.update((_PACKAGE / name).read_bytes())
    return str(cache_base() / f"numba-{digest.hexdigest()[:16]}")


_CACHE_DIR = _cache_dir()

# Threads that finish a parallel loop first sleep instead of spinning (unless the user says
# otherwise), read by OpenMP when numba first starts its threads. The vector environment
# runs one short parallel loop per step: on a shared machine a spinning thread takes the
# core its sibling needs, and two threads stepped 40x slower than one (docs/results/performance.md).
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


def _compile(function: F, **options: object) -> F:
    previous = config.CACHE_DIR
    config.CACHE_DIR = _CACHE_DIR  # read once, when the dispatcher's cache is created
    try:
        return njit(cache=True, **options)(function)  # type: ignore[return-value]
    finally:
        config.CACHE_DIR = previous


def rule(function: F) -> F:
    """Compile `function`, which must not allocate arrays, for the engines. Division by zero
    gives IEEE infinities and NaNs (numpy's rule), which the rules handle, instead of raising."""
    return _compile(function, _nrt=False, error_model="numpy")


def kernel(function: F) -> F:
    """Compile a batch loop: may allocate, runs its `prange` loops in parallel."""
    return _compile(function, parallel=True)


def episode(function: F) -> F:
    """Compile a per-episode function: may allocate, runs on the calling thread."""
    return _compile(function)
