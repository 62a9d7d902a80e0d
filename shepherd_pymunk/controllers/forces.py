"""The controllers' step (docs/world.md#step-order, step 1): every dog's force from its
controller, dispatched by the controller's kind, compiled like the world's rules."""

from __future__ import annotations

import numpy as np

from ..world.compiled import episode, rule
from ..world.rules import dog_features
from .kinds import STROMBOM
from .program import evaluate
from .strombom import strombom_force


@episode
def controls_workspace(n_features: int, stack_size: int) -> tuple[np.ndarray, np.ndarray]:
    """The scratch arrays `dog_forces` needs: one dog's features and the program's stack."""
    return np.empty(n_features), np.empty(stack_size)


@rule
def dog_forces(
    c: np.ndarray,
    code: np.ndarray,
    code_args: np.ndarray,
    dogs: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    rng_state: np.ndarray,
    out: np.ndarray,
    workspace: tuple[np.ndarray, np.ndarray],
) -> None:
    """Step 1: every dog's force, in dog order, from the program (compiled code) reading
    that dog's features; a non-finite component is no force (0). A program's noise leaves
    draw from `rng_state`. `workspace` comes from `controls_workspace(feature count, the
    program's stack size)`.
    """
    features, stack = workspace
    for d in range(dogs.shape[0]):
        dog_features(c, d, dogs, sheep, free, features)
        fx, fy = evaluate(code, code_args, features, stack, rng_state)
        out[d, 0] = fx if np.isfinite(fx) else 0.0
        out[d, 1] = fy if np.isfinite(fy) else 0.0


@rule
def controller_forces(
    kind: int,
    c: np.ndarray,
    code: np.ndarray,
    code_args: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    rng_state: np.ndarray,
    out: np.ndarray,
    workspace: tuple[np.ndarray, np.ndarray],
) -> None:
    """Step 1 for a controller of any kind (`kinds`): a program's `dog_forces`, or every
    dog's `strombom_force` (its parameters the arguments; the program stack of `workspace`
    holds its target)."""
    if kind == STROMBOM:
        strombom_forces(c, code_args, dogs, dog_velocity, sheep, free, out, workspace[1])
    else:
        dog_forces(c, code, code_args, dogs, sheep, free, rng_state, out, workspace)


@rule
def strombom_forces(
    c: np.ndarray,
    parameters: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    out: np.ndarray,
    target: np.ndarray,
) -> None:
    """Every dog's `strombom_force` in dog order, with the controller's `parameters`;
    `target` (2 values) is scratch."""
    for d in range(dogs.shape[0]):
        out[d, 0], out[d, 1] = strombom_force(c, parameters, d, dogs, dog_velocity, sheep, free, target)
