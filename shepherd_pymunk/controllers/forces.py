"""The controllers' steps (docs/world.md#step-order): every dog's force from its
controller (steps 1 and 2), and the force a sheep program adds to every free sheep's (the
end of step 3), each dispatched by the controller's kind, compiled like the world's rules;
and the episode's constants that a sheep-forces controller sets (`flock_constants`)."""

from __future__ import annotations

import math

import numpy as np

from ..world.compiled import episode, rule
from ..world.geometry import Constant
from ..world.rules import dog_features, flock_centre, pen_frame_force, sheep_features
from .kinds import SHEEP_FORCES, SHEEP_PROGRAM, STROMBOM
from .program import evaluate, evaluate_lanes
from .strombom import strombom_force


@episode
def controls_workspace(n_features: int, stack_size: int, n_dogs: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What `dog_forces` needs: scratch for one dog's features and the program's stack, and
    the dogs' memory (`rules.forget` fills it at an episode's start, `rules.remember` each step)."""
    return np.empty(n_features), np.empty(stack_size), np.zeros((n_dogs, 3))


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
    workspace: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """Step 1: every dog's force, in dog order, from the program (compiled code) reading
    that dog's features; a non-finite component is no force (0). A program's noise leaves
    draw from `rng_state`. `workspace` comes from `controls_workspace(feature count, the
    program's stack size)`.
    """
    features, stack, memory = workspace
    for d in range(dogs.shape[0]):
        dog_features(c, d, dogs, sheep, free, memory, features)
        fx, fy = evaluate(code, code_args, features, stack, rng_state)
        fx, fy = (fx if np.isfinite(fx) else 0.0), (fy if np.isfinite(fy) else 0.0)
        if c[Constant.PEN_FRAME]:
            fx, fy = pen_frame_force(c, fx, fy)
        out[d, 0], out[d, 1] = fx, fy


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
    workspace: tuple[np.ndarray, np.ndarray, np.ndarray],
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


@rule
def capped(fx: float, fy: float, cap: float) -> tuple[float, float]:
    """A program's force as a sheep feels it: a non-finite component is 0, and a force
    longer than `cap` is rescaled to length `cap` (docs/world.md#sheep-program)."""
    fx = fx if np.isfinite(fx) else 0.0
    fy = fy if np.isfinite(fy) else 0.0
    length = math.hypot(fx, fy)
    if length > cap:
        scale = cap / length
        fx *= scale
        fy *= scale
    return fx, fy


@episode
def sheep_workspace(n_sheep: int, n_features: int, stack_size: int, code_length: int) -> tuple:
    """The scratch arrays `sheep_program_forces` needs for `n_sheep` sheep and a sheep program
    of `code_length` compiled instructions and `stack_size` stack (`evaluate_lanes`'s, every
    sheep a lane, and the lanes' sheep)."""
    levels = code_length + 1  # a qif nests in fewer levels than the code has instructions
    return (
        np.empty((n_sheep, n_features)),
        np.empty((stack_size, n_sheep)),
        np.empty((levels + 1, n_sheep), dtype=np.bool_),
        np.empty((levels, n_sheep), dtype=np.bool_),
        np.empty((levels, n_sheep)),
        np.empty((levels, 2), dtype=np.int64),
        np.empty(n_sheep, dtype=np.int64),
    )


@rule
def sheep_program_forces(
    c: np.ndarray,
    code: np.ndarray,
    code_args: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    dogs: np.ndarray,
    rng_state: np.ndarray,
    out: np.ndarray,
    workspace: tuple,
) -> None:
    """The end of step 3 with a sheep program: for every free sheep, the program's force on
    that sheep's features (`rules.sheep_features`, from the positions at the start of the
    step), `capped` at `sheep_program.max_force`, added to its force in `out`. The free
    sheep are the lanes of one `evaluate_lanes`, in index order (a noise leaf draws from
    `rng_state` for each sheep that evaluates it, in that order). `workspace` comes from
    `sheep_workspace`."""
    features, stack, active, other, saved, marks, lanes = workspace
    centre = flock_centre(sheep, free)
    n = 0
    for s in range(sheep.shape[0]):
        if free[s]:
            sheep_features(c, s, sheep, dogs, centre, features[n])
            lanes[n] = s
            n += 1
    evaluate_lanes(code, code_args, features, n, stack, active, other, saved, marks, rng_state)
    cap = c[Constant.SHEEP_MAX_FORCE]
    for lane in range(n):
        fx, fy = capped(stack[0, lane], stack[1, lane], cap)
        s = lanes[lane]
        out[s, 0] += fx
        out[s, 1] += fy


@rule
def flock_constants(kind: int, arguments: np.ndarray, c: np.ndarray) -> None:
    """After `rules.episode_constants`: with sheep forces (docs/world.md#sheep-coefficients), the
    episode's sheep coefficients are the controller's `arguments`, in the order of
    `sheep_forces.FORCE_KEYS`; with any other sheep controller `c` stays as it is."""
    if kind == SHEEP_FORCES:
        c[Constant.F_A], c[Constant.F_R], c[Constant.D_S] = arguments[0], arguments[1], arguments[2]
        c[Constant.F_D], c[Constant.D_D] = arguments[3], arguments[4]


@rule
def sheep_controller_forces(
    kind: int,
    c: np.ndarray,
    code: np.ndarray,
    code_args: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    dogs: np.ndarray,
    rng_state: np.ndarray,
    out: np.ndarray,
    workspace: tuple,
) -> None:
    """The end of step 3 for a sheep controller of any kind (`kinds`): a sheep program's
    `sheep_program_forces`; the paper's sheep and sheep forces add nothing."""
    if kind == SHEEP_PROGRAM:
        sheep_program_forces(c, code, code_args, sheep, free, dogs, rng_state, out, workspace)
