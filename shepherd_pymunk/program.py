"""A dog controller as the engines see it: a flat prefix array of opcodes and arguments.

The text form is DEAP's: `pair(add(dog_x, 3.5), qif(dog_y, nfs_y, 1.0, neg(nfs_x)))`.
Nodes are stored in that same prefix order and evaluated right to left with a small
stack, so that a DEAP tree maps onto the encoding node by node. The semantics of every
operator (protected division, qif) live in `evaluate` alone; both engines call it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .compiled import rule

from .rng import uniform

OP_CONST, OP_FEATURE, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_NEG, OP_QIF, OP_PAIR, OP_NOISE = range(10)

# name -> (opcode, arity) of every function a program may use.
FUNCTION_OPCODES: dict[str, tuple[int, int]] = {
    "add": (OP_ADD, 2), "sub": (OP_SUB, 2), "mul": (OP_MUL, 2), "div": (OP_DIV, 2),
    "neg": (OP_NEG, 1), "qif": (OP_QIF, 4),
}
ROOT = "pair"
# A leaf that draws U(-0.5, 0.5) from the episode's stream each time it is read; only the
# rand-dog baseline uses it, evolution never does.
NOISE = "uniform_noise"
NOISE_HALF_WIDTH = 0.5

_TOKEN = re.compile(r"\s*(?:(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<number>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<punct>[(),]))")


class ProgramError(ValueError):
    """A program text that cannot be a controller for the scenario; one line, with the reason."""


@dataclass(frozen=True)
class Program:
    """An encoded controller: prefix opcodes, their arguments, and the stack it needs."""

    text: str
    ops: np.ndarray  # int8, prefix order, ops[0] is OP_PAIR
    args: np.ndarray  # float64: the constant, or the feature's index in the engines' layout
    stack_size: int

    def __len__(self) -> int:
        return len(self.ops)


def _tokens(text: str) -> list[tuple[str, str]]:
    tokens, position = [], 0
    text = text.strip()
    while position < len(text):
        match = _TOKEN.match(text, position)
        if not match or match.end() == position:
            raise ProgramError(f"unexpected character {text[position:position + 1]!r} at offset {position}")
        kind = match.lastgroup or ""
        tokens.append((kind, match.group(kind)))
        position = match.end()
        while position < len(text) and text[position].isspace():
            position += 1
    return tokens


def parse_program(text: str, feature_index: dict[str, int]) -> Program:
    """Parse DEAP-style program text into a Program.

    `feature_index` maps each terminal name the scenario allows to its index in the
    engines' feature layout. Raises ProgramError on an unknown name, a wrong number of
    arguments, a malformed number, or a root other than `pair`.
    """
    tokens = _tokens(text)
    if not tokens:
        raise ProgramError("the program is empty")
    ops: list[int] = []
    args: list[float] = []
    position = 0

    def expect(punct: str) -> None:
        nonlocal position
        if position >= len(tokens) or tokens[position] != ("punct", punct):
            found = tokens[position][1] if position < len(tokens) else "the end"
            raise ProgramError(f"expected {punct!r} but found {found!r}")
        position += 1

    def node(depth: int) -> None:
        nonlocal position
        if position >= len(tokens):
            raise ProgramError("the program ends too early")
        kind, value = tokens[position]
        position += 1
        if kind == "punct":
            raise ProgramError(f"unexpected {value!r}")
        if depth == 0 and value != ROOT:
            raise ProgramError("the root must be 'pair(force_x, force_y)'")
        if kind == "number":
            number = float(value)
            if not math.isfinite(number):
                raise ProgramError(f"constant {value!r} is not finite")
            ops.append(OP_CONST)
            args.append(number)
            return
        if value == ROOT:
            if depth != 0:
                raise ProgramError("'pair' may only be the root")
            opcode, arity = OP_PAIR, 2
        elif value in FUNCTION_OPCODES:
            opcode, arity = FUNCTION_OPCODES[value]
        else:
            if value == NOISE:
                ops.append(OP_NOISE)
                args.append(0.0)
            elif value in feature_index:
                ops.append(OP_FEATURE)
                args.append(float(feature_index[value]))
            else:
                allowed = ", ".join(sorted(feature_index))
                raise ProgramError(f"unknown name {value!r} (functions: {', '.join(FUNCTION_OPCODES)}; "
                                   f"features in this scenario: {allowed})")
            return
        ops.append(opcode)
        args.append(0.0)
        expect("(")
        for index in range(arity):
            if position < len(tokens) and tokens[position] == ("punct", ")"):
                raise ProgramError(f"{value!r} takes {arity} argument{'s' if arity > 1 else ''}, got {index}")
            if index:
                expect(",")
            node(depth + 1)
        if position < len(tokens) and tokens[position] == ("punct", ","):
            raise ProgramError(f"{value!r} takes {arity} arguments, got more")
        expect(")")

    try:
        node(0)
    except RecursionError:
        raise ProgramError("the program is nested too deeply to read") from None
    if position != len(tokens):
        raise ProgramError(f"unexpected {tokens[position][1]!r} after the end of the program")
    ops_array = np.array(ops, dtype=np.int8)
    return Program(text.strip(), ops_array, np.array(args, dtype=np.float64), stack_size(ops_array))


_ARITY = np.zeros(10, dtype=np.int64)
for _opcode, _arity in FUNCTION_OPCODES.values():
    _ARITY[_opcode] = _arity
_ARITY[OP_PAIR] = 2


def stack_size(ops: np.ndarray) -> int:
    """The deepest the evaluation stack gets when `ops` is evaluated right to left."""
    depth = deepest = 0
    for opcode in ops[::-1]:
        depth += 1 - _ARITY[opcode] if _ARITY[opcode] else 1
        deepest = max(deepest, depth)
    return int(deepest)


@rule
def evaluate(ops: np.ndarray, args: np.ndarray, features: np.ndarray, stack: np.ndarray,
             rng_state: np.ndarray) -> tuple[float, float]:
    """The force (fx, fy) the program outputs for `features`.

    `stack` must hold at least the program's stack_size values. Protected division gives 1
    for a zero divisor; qif(a, b, c, d) is c if a <= b else d. The result may be non-finite:
    the caller decides what such a force means.
    """
    top = 0
    for i in range(ops.shape[0] - 1, -1, -1):
        op = ops[i]
        if op == OP_CONST:
            stack[top] = args[i]
            top += 1
        elif op == OP_FEATURE:
            stack[top] = features[int(args[i])]
            top += 1
        elif op == OP_NOISE:
            stack[top] = uniform(rng_state, -NOISE_HALF_WIDTH, NOISE_HALF_WIDTH)
            top += 1
        elif op == OP_NEG:
            stack[top - 1] = -stack[top - 1]
        elif op == OP_QIF:
            a, b, c, d = stack[top - 1], stack[top - 2], stack[top - 3], stack[top - 4]
            top -= 3
            stack[top - 1] = c if a <= b else d
        elif op != OP_PAIR:
            a, b = stack[top - 1], stack[top - 2]
            top -= 1
            if op == OP_ADD:
                stack[top - 1] = a + b
            elif op == OP_SUB:
                stack[top - 1] = a - b
            elif op == OP_MUL:
                stack[top - 1] = a * b
            else:
                stack[top - 1] = a / b if b != 0.0 else 1.0
    return stack[top - 1], stack[top - 2]


@dataclass(frozen=True)
class ProgramBatch:
    """Several programs concatenated for one engine call; program i is ops[starts[i]:starts[i+1]]."""

    ops: np.ndarray
    args: np.ndarray
    starts: np.ndarray  # int64 (n + 1,)
    stack_size: int

    @classmethod
    def of(cls, programs: Sequence[Program]) -> ProgramBatch:
        """Concatenate `programs` (at least one)."""
        lengths = [len(p) for p in programs]
        starts = np.zeros(len(programs) + 1, dtype=np.int64)
        np.cumsum(lengths, out=starts[1:])
        return cls(np.concatenate([p.ops for p in programs]), np.concatenate([p.args for p in programs]),
                   starts, max(p.stack_size for p in programs))
