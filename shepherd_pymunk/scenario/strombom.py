"""Strömbom's parameters as a scenario sets them (its `strombom:` section, docs/world.md#strombom):
the parameter array the heuristic's rules read, in the section's order, with the values
tuned for one dog and for several where the section leaves a key out.

The heuristic itself is `controllers.strombom` (its force) and `world.herding` (its target,
also the dogs' `strombom` feature group).
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from .schema import Scenario


class Parameter(IntEnum):
    """The parameter array's entries (the program's code_args), in the order of the
    `strombom:` scenario section: each member is its index, a compile-time constant to numba
    as `geometry.Constant`'s are. `tests/test_strombom.py` checks the order against the section's."""

    SPACING = 0
    COHESION = 1
    DRIVE_DISTANCE = 2
    COLLECT_DISTANCE = 3
    SLOW_RADIUS = 4
    SLOW_SPEED = 5
    GAIN = 6
    DAMPING = 7
    ENTRANCE_DEPTH = 8
    FUNNEL = 9
    DETOUR = 10


#: The parameters' names, as the `strombom:` scenario section spells them.
PARAMETERS = tuple(name.lower() for name in Parameter.__members__)

#: The controller's parameters as tuned for one dog and for several
#: (python -m evolution.study tune-strombom, docs/world.md#strombom): a key the scenario leaves out takes
#: the value for its number of dogs.
STROMBOM_TUNED = {
    "one dog": {
        "cohesion": 1.1,
        "drive_distance": 0.75,
        "collect_distance": 2.0,
        "slow_radius": 3.0,
        "slow_speed": 0.6,
        "gain": 0.2,
        "damping": 0.5,
        "entrance_depth": 10.0,
        "funnel": 0.4,
    },
    "several dogs": {
        "cohesion": 1.5,
        "drive_distance": 1.0,
        "collect_distance": 2.0,
        "slow_radius": 0.0,
        "slow_speed": 0.6,
        "gain": 0.05,
        "damping": 0.0,
        "entrance_depth": 5.0,
        "funnel": 0.3,
    },
}


#: `detour`'s value in the parameter array when the scenario leaves it out: decided for each
#: episode's pen, on for a free-standing pen.
DETOUR_AUTO = -1.0


def tuned_parameters(scenario: Scenario) -> dict[str, float]:
    """Every tuned parameter (all but `spacing` and `detour`): the scenario's `strombom:`
    value, else the one tuned for its number of dogs."""
    settings = scenario.strombom
    table = STROMBOM_TUNED["one dog" if scenario.dogs.count == 1 else "several dogs"]
    chosen = {key: getattr(settings, key) for key in table}
    return {key: table[key] if value is None else value for key, value in chosen.items()}


def with_parameters(scenario: Scenario, settings: dict[str, float]) -> Scenario:
    """`scenario` with `settings` (names of the `strombom:` section) as its Strömbom parameters."""
    return scenario.with_overrides(**{f"strombom.{key}": value for key, value in settings.items()})


def sheep_spacing(scenario: Scenario) -> float:
    """The distance at which two sheep's clustering balances, d_s / sqrt(1 + F_a / F_r)
    (docs/world.md#clustering): this world's r_a."""
    forces = scenario.forces
    return forces.d_s / math.sqrt(1.0 + forces.F_a / forces.F_r) if forces.F_r > 0 else forces.d_s


def strombom_parameters(scenario: Scenario) -> np.ndarray:
    """The parameter array (float64, in the order of PARAMETERS): the scenario's `strombom:`
    values, the tuned ones where it leaves a key out, r_a (`sheep_spacing`) for a missing
    spacing and DETOUR_AUTO for a missing detour."""
    spacing = sheep_spacing(scenario) if scenario.strombom.spacing is None else scenario.strombom.spacing
    tuned = tuned_parameters(scenario)
    detour = DETOUR_AUTO if scenario.strombom.detour is None else float(scenario.strombom.detour)
    return np.array([spacing, *(tuned[name] for name in PARAMETERS[1:-1]), detour], dtype=np.float64)
