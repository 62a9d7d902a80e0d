"""What made a result: the versions of Python, of the libraries the numbers depend on, and
of this package, as `summary.json`, `sweep.json` and `results.json` record them."""

from __future__ import annotations

import platform
from importlib import metadata

# The distributions whose versions can change a result: the engines' and the search's.
PACKAGES = ("shepherd-gp", "numpy", "numba", "llvmlite", "pymunk", "deap")


def versions() -> dict[str, str | None]:
    """{"python": ..., "shepherd-gp": ..., "numpy": ..., ...}; None for a package that is not installed."""
    found: dict[str, str | None] = {"python": platform.python_version()}
    for package in PACKAGES:
        try:
            found[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            found[package] = None
    return found
