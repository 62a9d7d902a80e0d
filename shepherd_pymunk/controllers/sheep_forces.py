"""Sheep whose own force coefficients differ from the scenario's (docs/world.md#sheep-coefficients):
a sheep controller that adds no force, but sets the five coefficients of the sheep's own
forces for the episode, clustering (F_a, F_r, d_s) and dog avoidance (F_d, d_d). The
fences' push (F_f, d_f) is the fence's, and stays the scenario's.

Its text is `forces(F_a=0.1, F_r=0.05, d_s=20.0, F_d=5.0, d_d=30.0)`, every key once, in
that order, each value a finite number (F_a, F_r, F_d at least 0; d_s, d_d above 0), as
the `forces:` section allows. Each value is written as Python's `repr`, so that a text read
back is the same sheep, bit for bit.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..scenario.schema import Forces
from .kinds import SHEEP_FORCES, ControllerError

#: The coefficients a sheep-forces controller sets, in the order of its arguments.
FORCE_KEYS = ("F_a", "F_r", "d_s", "F_d", "d_d")
#: Those that must be above 0 (the reaches; the others may be 0): as the scenario's `forces:`
#: says, read from its schema so that the rule lives there.
_REACHES = frozenset(
    key for key in FORCE_KEYS if any(getattr(bound, "gt", None) == 0 for bound in Forces.model_fields[key].metadata)
)
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf|nan"
_TEXT = re.compile(
    r"\s*forces\(\s*" + r"\s*,\s*".join(rf"{key}\s*=\s*(?P<{key}>{_NUMBER})" for key in FORCE_KEYS) + r"\s*\)\s*"
)


@dataclass(frozen=True)
class SheepForces:
    """The sheep's five force coefficients, in the order of `FORCE_KEYS`."""

    values: tuple[float, ...]

    kind: ClassVar[int] = SHEEP_FORCES
    stack_size: ClassVar[int] = 0

    def __post_init__(self) -> None:
        if len(self.values) != len(FORCE_KEYS):
            raise ControllerError(f"sheep forces: {len(FORCE_KEYS)} coefficients, got {len(self.values)}")
        for key, value in zip(FORCE_KEYS, self.values):
            smallest = "above 0" if key in _REACHES else "at least 0"
            if not math.isfinite(value) or value < 0 or (key in _REACHES and value == 0):
                raise ControllerError(f"sheep forces: {key} must be a finite number {smallest}, got {value!r}")

    @classmethod
    def of(cls, forces: Forces) -> SheepForces:
        """The coefficients of a scenario's `forces:` section: sheep exactly like the paper's
        when it is the default."""
        return cls(tuple(float(getattr(forces, key)) for key in FORCE_KEYS))

    @property
    def text(self) -> str:
        """The text form, which `parse_sheep_forces` reads back exactly."""
        return "forces(" + ", ".join(f"{key}={value!r}" for key, value in zip(FORCE_KEYS, self.values)) + ")"

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """No code; the arguments are the coefficients (`forces.flock_constants` reads them)."""
        return np.empty(0, dtype=np.int8), np.array(self.values, dtype=np.float64)


def is_sheep_forces_text(text: str) -> bool:
    """Whether `text` is meant as sheep forces (it starts with `forces(`), well formed or not."""
    return text.lstrip().startswith("forces(")


def parse_sheep_forces(text: str) -> SheepForces:
    """The sheep forces of `text`; ControllerError, saying what is expected, if it is not
    exactly the five keys in order, each with an allowed value."""
    match = _TEXT.fullmatch(text)
    if match is None:
        shown = ", ".join(f"{key}=..." for key in FORCE_KEYS)
        raise ControllerError(f"sheep forces: expected forces({shown}), every key once in this order")
    return SheepForces(tuple(float(match.group(key)) for key in FORCE_KEYS))
