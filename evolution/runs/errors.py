"""The error of a run that cannot be done as asked."""

from __future__ import annotations


class RunError(ValueError):
    """A run that cannot be done as asked: a run directory in the way or missing, settings
    that differ from the run being resumed, a backend that cannot be reached. The message
    is one line naming what is wrong and where."""
