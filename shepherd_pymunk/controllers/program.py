"""A dog controller as the engines see it: flat arrays of opcodes and arguments.

The text form is DEAP's: `pair(add(dog_x, 3.5), qif(dog_y, nfs_y, 1.0, neg(nfs_x)))`.
A Program holds the tree in that same prefix order, node for node, so that a DEAP tree
maps onto it exactly; and the code the engines run, compiled from it: postfix with jumps,
so that `qif(a, b, c, d)` evaluates a and b and then only the branch it takes (evolved
controllers are mostly nested qifs, and most of their nodes sit in branches not taken).
The semantics of every operator (protected division, qif) live in `evaluate` alone; both
engines call it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..scenario.language import FUNCTIONS, NOISE, NOISE_HALF_WIDTH, ROOT, ROOT_ARITY
from ..world.compiled import rule
from ..world.rng import uniform
from .kinds import PROGRAM, SHEEP_PROGRAM, ControllerError

OP_CONST, OP_FEATURE, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_NEG, OP_QIF, OP_PAIR, OP_NOISE = range(10)
# Only in compiled code: pop b and a, and jump to the argument unless a <= b; jump to the argument.
OP_BRANCH, OP_JUMP = 10, 11

# name -> (opcode, arity) of every function a program may use (the arities: scenario.language).
_OPCODES = {"add": OP_ADD, "sub": OP_SUB, "mul": OP_MUL, "div": OP_DIV, "neg": OP_NEG, "qif": OP_QIF}
FUNCTION_OPCODES: dict[str, tuple[int, int]] = {name: (_OPCODES[name], arity) for name, arity in FUNCTIONS.items()}

_TOKEN = re.compile(
    r"\s*(?:(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<number>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<punct>[(),]))"
)


#: The deepest a program's functions may nest (`pair(neg(x), 0.0)` nests 2 deep): every
#: command refuses a deeper program as it reads it, so that everything that reads programs
#: (the engines, the simplifier, the readable form) takes every program it is given. The
#: evolution's trees are at most gp.max_depth (30) deep.
MAX_PROGRAM_DEPTH = 200


class ProgramError(ControllerError):
    """A program text that cannot be a controller for the scenario; one line, with the reason."""


@dataclass(frozen=True)
class Program:
    """An encoded controller: the tree's prefix opcodes and arguments, and the code compiled
    from them that the engines evaluate, with the stack that code needs."""

    text: str
    ops: np.ndarray  # int8, prefix order, ops[0] is OP_PAIR
    args: np.ndarray  # float64: the constant, or the feature's index in the engines' layout
    code: np.ndarray  # int8, postfix with OP_BRANCH and OP_JUMP; no OP_PAIR
    code_args: np.ndarray  # float64: as `args`, or a jump's target index in `code`
    stack_size: int
    kind: ClassVar[int] = PROGRAM
    terminals: ClassVar[str] = "features in this scenario"  # what an unknown name's error lists

    @classmethod
    def of(cls, text: str, ops: np.ndarray, args: np.ndarray) -> Program:
        """The Program of a well-formed prefix tree (as `parse_program` or the evolution
        builds it), with its code compiled."""
        code, code_args, stack = compile_code(ops, args)
        return cls(text, ops, args, code, code_args, stack)

    def __len__(self) -> int:
        return len(self.ops)

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """The compiled code and its arguments, as `evaluate` reads them."""
        return self.code, self.code_args


class SheepProgram(Program):
    """A sheep program (docs/world.md#sheep-program): a Program over the sheep's terminals,
    whose force every free sheep adds, capped, to the paper's forces."""

    kind: ClassVar[int] = SHEEP_PROGRAM
    terminals: ClassVar[str] = "a sheep program's terminals"


def _tokens(text: str) -> list[tuple[str, str]]:
    tokens, position = [], 0
    text = text.strip()
    while position < len(text):
        match = _TOKEN.match(text, position)
        if not match or match.end() == position:
            raise ProgramError(f"unexpected character {text[position : position + 1]!r} at offset {position}")
        kind = match.lastgroup or ""
        tokens.append((kind, match.group(kind)))
        position = match.end()
        while position < len(text) and text[position].isspace():
            position += 1
    return tokens


def parse_program(text: str, feature_index: dict[str, int], program_class: type[Program] = Program) -> Program:
    """Parse DEAP-style program text into a Program (or a `program_class`, e.g. SheepProgram).

    `feature_index` maps each terminal name the scenario allows to its index in the
    engines' feature layout. Raises ProgramError on an unknown name, a wrong number of
    arguments, a malformed number, or a root other than `pair`.
    """
    tokens = _tokens(text)
    if not tokens:
        raise ProgramError("the program is empty")
    _check_depth(tokens)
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
                raise ProgramError(
                    f"unknown name {value!r} (functions: {', '.join(FUNCTION_OPCODES)}; "
                    f"{program_class.terminals}: {allowed})"
                )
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

    node(0)
    if position != len(tokens):
        raise ProgramError(f"unexpected {tokens[position][1]!r} after the end of the program")
    return program_class.of(text.strip(), np.array(ops, dtype=np.int8), np.array(args, dtype=np.float64))


def _check_depth(tokens: list[tuple[str, str]]) -> None:
    """ProgramError if the tokens' parentheses nest deeper than MAX_PROGRAM_DEPTH (counted
    before the program is read, which recurses once a level)."""
    depth = 0
    for kind, value in tokens:
        if kind == "punct" and value in "()":
            depth += 1 if value == "(" else -1
            if depth > MAX_PROGRAM_DEPTH:
                raise ProgramError(f"the program nests deeper than {MAX_PROGRAM_DEPTH} levels, the most a program may")


_ARITY = {opcode: arity for opcode, arity in FUNCTION_OPCODES.values()} | {OP_PAIR: ROOT_ARITY}


def compile_code(ops: np.ndarray, args: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """The evaluable code of the prefix tree (ops, args), and the deepest its stack gets.

    Children come before their function, first child first. `qif(a, b, c, d)` becomes
    `a b BRANCH(to d) c JUMP(to the end) d`. The root `pair` leaves force x and force y
    at the bottom of the stack. Assumes a well-formed tree.
    """
    code: list[int] = []
    code_args: list[float] = []
    position = 0

    def emit(opcode: int, argument: float = 0.0) -> int:
        code.append(opcode)
        code_args.append(argument)
        return len(code) - 1

    def node() -> int:  # emits the subtree at `position`; returns the stack it needs
        nonlocal position
        opcode, argument = int(ops[position]), float(args[position])
        position += 1
        arity = _ARITY.get(opcode, 0)
        if not arity:
            emit(opcode, argument)
            return 1
        if opcode == OP_QIF:
            needs = [node(), 1 + node()]
            branch = emit(OP_BRANCH)
            needs.append(node())
            jump = emit(OP_JUMP)
            code_args[branch] = len(code)
            needs.append(node())
            code_args[jump] = len(code)
            return max(needs)
        deepest = 0
        for below in range(arity):
            deepest = max(deepest, below + node())
        if opcode != OP_PAIR:
            emit(opcode)
        return deepest

    deepest = node()
    return np.array(code, dtype=np.int8), np.array(code_args, dtype=np.float64), deepest


@rule
def evaluate(
    code: np.ndarray, code_args: np.ndarray, features: np.ndarray, stack: np.ndarray, rng_state: np.ndarray
) -> tuple[float, float]:
    """The force (fx, fy) a program's compiled code outputs for `features`.

    `stack` must hold at least the program's stack_size values. Protected division gives 1
    for a zero divisor; qif(a, b, c, d) is c if a <= b else d (d when either is NaN). The
    result may be non-finite: the caller decides what such a force means.
    """
    top = 0
    at = 0
    while at < code.shape[0]:
        op = code[at]
        if op == OP_FEATURE:
            stack[top] = features[int(code_args[at])]
            top += 1
        elif op == OP_CONST:
            stack[top] = code_args[at]
            top += 1
        elif op == OP_BRANCH:
            top -= 2
            if not stack[top] <= stack[top + 1]:
                at = int(code_args[at])
                continue
        elif op == OP_JUMP:
            at = int(code_args[at])
            continue
        elif op == OP_NEG:
            stack[top - 1] = -stack[top - 1]
        elif op == OP_NOISE:
            stack[top] = uniform(rng_state, -NOISE_HALF_WIDTH, NOISE_HALF_WIDTH)
            top += 1
        else:
            top -= 1
            stack[top - 1] = binary(op, stack[top - 1], stack[top])
        at += 1
    return stack[0], stack[1]


@rule
def binary(op: int, a: float, b: float) -> float:
    """The binary function `op` (add, sub, mul, or protected div: 1 for a zero divisor) of a and b."""
    if op == OP_ADD:
        return a + b
    if op == OP_SUB:
        return a - b
    if op == OP_MUL:
        return a * b
    return a / b if b != 0.0 else 1.0


@rule
def evaluate_lanes(
    code: np.ndarray,
    code_args: np.ndarray,
    features: np.ndarray,
    n: int,
    stack: np.ndarray,
    active: np.ndarray,
    other: np.ndarray,
    saved: np.ndarray,
    marks: np.ndarray,
    rng_state: np.ndarray,
) -> None:
    """The program on `n` inputs at once (lanes): lane l reads `features[l]`, and its force
    lands in stack[0, l], stack[1, l], bit for bit what `evaluate` gives it (docs/world.md#sheep-program).

    Each operation runs once for every lane, so a program's dispatch is paid once for all of
    them. A `qif` runs its c branch for the lanes whose a <= b and its d branch for the
    others, either skipped when no lane takes it: lanes that do not take a branch compute it
    too, on values they then drop (no operation traps). A noise leaf draws, in lane order, for
    the lanes that evaluate it. Scratch: `stack` (stack size, n), and for the qifs nested at
    most L deep (fewer than the code's length), `active` (L + 1, n) bool, `other` (L, n) bool,
    `saved` (L, n) and `marks` (L, 2) int64.
    """
    for lane in range(n):
        active[0, lane] = True
    top = at = level = 0
    while True:
        while level > 0 and at == marks[level - 1, 0]:  # the innermost qif's d branch is done
            level -= 1
            for lane in range(n):  # the lanes that took c get its value back
                if active[level, lane] and not other[level, lane]:
                    stack[top - 1, lane] = saved[level, lane]
        if at >= code.shape[0]:
            break
        op = code[at]
        if op == OP_FEATURE:
            index = int(code_args[at])
            for lane in range(n):
                stack[top, lane] = features[lane, index]
            top += 1
        elif op == OP_CONST:
            value = code_args[at]
            for lane in range(n):
                stack[top, lane] = value
            top += 1
        elif op == OP_BRANCH:  # a qif: a and b are on the stack, c follows, then JUMP, then d
            top -= 2
            d_start = int(code_args[at])
            marks[level, 0], marks[level, 1] = int(code_args[d_start - 1]), d_start
            any_c = False
            for lane in range(n):
                takes_c = active[level, lane] and stack[top, lane] <= stack[top + 1, lane]
                other[level, lane] = active[level, lane] and not takes_c
                active[level + 1, lane] = takes_c
                any_c = any_c or takes_c
            level += 1
            if not any_c:
                for lane in range(n):
                    active[level, lane] = other[level - 1, lane]
                at = d_start
                continue
        elif op == OP_JUMP:  # the innermost qif's c branch is done
            frame = level - 1
            any_d = False
            for lane in range(n):
                saved[frame, lane] = stack[top - 1, lane]
                active[level, lane] = other[frame, lane]
                any_d = any_d or other[frame, lane]
            if any_d:  # d's value goes where c's was
                top -= 1
                at = int(marks[frame, 1])
            else:  # every lane took c: the qif is done
                level -= 1
                at = int(marks[frame, 0])
            continue
        elif op == OP_NEG:
            for lane in range(n):
                stack[top - 1, lane] = -stack[top - 1, lane]
        elif op == OP_NOISE:
            for lane in range(n):
                draws = active[level, lane]
                stack[top, lane] = uniform(rng_state, -NOISE_HALF_WIDTH, NOISE_HALF_WIDTH) if draws else 0.0
            top += 1
        else:
            top -= 1
            for lane in range(n):
                stack[top - 1, lane] = binary(op, stack[top - 1, lane], stack[top, lane])
        at += 1
