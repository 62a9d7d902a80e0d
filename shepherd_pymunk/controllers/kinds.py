"""The kinds of controller the engines run, each dispatched to a compiled rule of its own.

The dogs' (`controllers.forces.controller_forces`): a program tree, or Strömbom's heuristic.
The sheep's (`controllers.forces.sheep_controller_forces`): the paper's sheep, which add
nothing to the paper's forces, or a sheep program (docs/world.md#sheep-program); sheep
forces (`sheep_forces`, docs/world.md#sheep-coefficients) add nothing either, but set the
episode's force coefficients (`controllers.forces.flock_constants`). A new kind
is a constant here, a class with `engine_arrays`, and a branch of its dispatch.

One kind is not compiled: a learned policy (`LEARNED_POLICY`), whose network runs outside
compiled code. The engines' entry point (`engines.simulate`) runs it on the stepped batch
engine (`engines.stepped`), taking its forces each step; its class and its loading live in
`learning` (docs/architecture.md#controller-kinds)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, NamedTuple, Protocol

import numpy as np

# Plain ints, which numba reads as compile-time constants.
PROGRAM, STROMBOM, SHEEP_PROGRAM, PAPER_SHEEP, LEARNED_POLICY, SHEEP_FORCES = 0, 1, 2, 3, 4, 5
KIND_NAMES = {
    PROGRAM: "program",
    STROMBOM: "strombom",
    SHEEP_PROGRAM: "sheep program",
    PAPER_SHEEP: "paper sheep",
    LEARNED_POLICY: "learned policy",
    SHEEP_FORCES: "sheep forces",
}
#: The kinds that drive the sheep rather than the dogs.
SHEEP_KINDS = (SHEEP_PROGRAM, PAPER_SHEEP, SHEEP_FORCES)


class ControllerError(ValueError):
    """A controller that cannot be loaded, or cannot run as asked; one line, naming what and where."""


class Controller(Protocol):
    """What every kind of controller gives the engines."""

    kind: ClassVar[int]

    @property
    def stack_size(self) -> int:
        """The scratch values its rule needs (a program's stack)."""
        ...

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Its code (int8) and arguments (float64), as its compiled rule reads them."""
        ...


@dataclass(frozen=True)
class PaperSheep:
    """The paper's sheep: the paper's forces alone, no code and no arguments."""

    text: ClassVar[str] = "paper"
    kind: ClassVar[int] = PAPER_SHEEP
    stack_size: ClassVar[int] = 0

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """No code, no arguments."""
        return np.empty(0, dtype=np.int8), np.empty(0, dtype=np.float64)


class ControllerBatch(NamedTuple):
    """Several controllers packed for one engine call: controller i is of kind `kinds[i]`,
    its code `code[code_starts[i]:code_starts[i + 1]]` and its arguments likewise. A named
    tuple, so that the kernel's compiled loop takes it whole and reads its fields by name."""

    kinds: np.ndarray  # int64 (n,)
    code: np.ndarray  # int8
    code_starts: np.ndarray  # int64 (n + 1,)
    arguments: np.ndarray  # float64
    argument_starts: np.ndarray  # int64 (n + 1,)
    stack_size: int

    @classmethod
    def of(cls, controllers: Sequence[Controller]) -> ControllerBatch:
        """Pack `controllers` (at least one, each of a compiled kind)."""
        arrays = [controller.engine_arrays() for controller in controllers]
        return cls(
            np.array([controller.kind for controller in controllers], dtype=np.int64),
            np.concatenate([code for code, _ in arrays]).astype(np.int8),
            _starts([len(code) for code, _ in arrays]),
            np.concatenate([arguments for _, arguments in arrays]).astype(np.float64),
            _starts([len(arguments) for _, arguments in arrays]),
            max(controller.stack_size for controller in controllers),
        )


def _starts(lengths: list[int]) -> np.ndarray:
    starts = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=starts[1:])
    return starts
