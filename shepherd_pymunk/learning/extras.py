"""The one-line error for a missing extra, shared by the policy's loaders."""

from __future__ import annotations

from ..controllers.kinds import ControllerError

EXTRA = "the rl-train extra (pip install 'shepherd-gp[rl-train]': stable-baselines3 and torch)"


def missing_extra(what: str, error: ImportError) -> ControllerError:
    """The one-line error for `what` needing the rl-train extra that is not installed."""
    return ControllerError(f"{what} needs {EXTRA}; {error.name or 'it'} cannot be imported")
