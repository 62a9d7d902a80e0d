"""Strömbom et al.'s herding heuristic (J. R. Soc. Interface 11: 20140719, 2014), adapted to
this world: a controller that is not a program (docs/world.md#strombom).

It is a controller kind of its own (`kinds.STROMBOM`): the engines pass its parameters to
`strombom_force`, dispatched by `forces.controller_forces` beside the programs' rule, so every
engine, command and environment that runs a program runs it too.

Each dog herds the free sheep nearer to it than to any other dog (all free sheep if it is
nearest to none). With G their centre and N their number: if one of them is further than
f_N = cohesion r_a N^(2/3) from G, the dog *collects* it (goes collect_distance r_a beyond it,
away from G); otherwise it *drives* (goes drive_distance r_a sqrt(N) behind G, away from
the goal). The goal is a point entrance_depth out of the pen's entrance (below it, for the
paper's pen) until G lies in front of the entrance, within its width scaled by `funnel`,
then the pen's centre: the flock goes in through the entrance, not against a fenced side.
With `detour` (by default for a free-standing pen) a flock behind the entrance's line is
first driven round the pen's side, and a dog whose way to its target crosses the pen goes
round the pen's corners. The dog turns the target P into a force F = gain (P - x) -
damping v, its speed held to slow_speed v_d within slow_radius r_a of a free sheep.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..scenario.schema import Scenario
from ..scenario.strombom import Parameter, strombom_parameters
from ..world.compiled import rule
from ..world.geometry import Constant
from ..world.herding import sees, strombom_target
from .kinds import STROMBOM


@dataclass(frozen=True)
class Strombom:
    """The heuristic as a controller of its own kind: its parameters, in the order of PARAMETERS."""

    parameters: np.ndarray  # float64 (len(PARAMETERS),)
    kind: ClassVar[int] = STROMBOM
    stack_size: ClassVar[int] = 2  # scratch for a dog's target

    @classmethod
    def of(cls, scenario: Scenario) -> Strombom:
        """The heuristic with the scenario's `strombom:` parameters, tuned values elsewhere."""
        return cls(strombom_parameters(scenario))

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """No code; the parameters as the arguments `strombom_force` reads."""
        return np.empty(0, dtype=np.int8), self.parameters


@rule
def strombom_force(
    c: np.ndarray,
    p: np.ndarray,
    dog: int,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    target: np.ndarray,
) -> tuple[float, float]:
    """Dog `dog`'s force towards its `strombom_target` (written to `target`):
    gain (P - x) - damping v, held so that the new velocity v + F dt is at most v_d, or
    slow_speed v_d within slow_radius r_a of a free sheep it sees."""
    strombom_target(c, p, dog, dogs, sheep, free, target)
    x, y = dogs[dog, 0], dogs[dog, 1]
    vx, vy = dog_velocity[dog, 0], dog_velocity[dog, 1]
    dt = c[Constant.DT]
    fx = p[Parameter.GAIN] * (target[0] - x) - p[Parameter.DAMPING] * vx
    fy = p[Parameter.GAIN] * (target[1] - y) - p[Parameter.DAMPING] * vy
    slow = p[Parameter.SLOW_RADIUS] * p[Parameter.SPACING]
    speed = c[Constant.V_DOG]
    for s in range(sheep.shape[0]):
        if free[s] and sees(c, dogs, dog, sheep, s):
            dx, dy = sheep[s, 0] - x, sheep[s, 1] - y
            if dx * dx + dy * dy < slow * slow:
                speed = p[Parameter.SLOW_SPEED] * c[Constant.V_DOG]
                break
    nx, ny = vx + fx * dt, vy + fy * dt
    speed2 = nx * nx + ny * ny
    if speed2 > speed * speed:
        scale = speed / math.sqrt(speed2)
        fx, fy = (nx * scale - vx) / dt, (ny * scale - vy) / dt
    return fx, fy
