"""The language of the evolved dogs as DEAP sees it, and its translation for the engines.

An individual is a DEAP `PrimitiveTree` whose root is `pair(force_x, force_y)`. The set
is strongly typed: `pair` is the only primitive returning `Pair` and nothing takes a
`Pair`, so the root can be neither moved nor replaced by a variation. Below the root every
node is a float: the scenario's features (the set's arguments), constants, and the
functions of `scenario.gp.functions`. A constant is a plain DEAP `Terminal` holding a
Python float, exactly what `PrimitiveTree.from_string` makes of a number, so that a tree
read back from its text is the tree that was written.

`encode` turns a tree into the world's flat `Program` node by node: both are prefix lists
(see `shepherd_pymunk.controllers.program`).
"""

from __future__ import annotations

import operator
import random
from dataclasses import dataclass

import numpy as np
from deap import base, gp

from shepherd_pymunk.controllers.program import (
    FUNCTION_OPCODES,
    OP_CONST,
    OP_FEATURE,
    OP_PAIR,
    ROOT,
    Program,
    ProgramError,
    SheepProgram,
)
from shepherd_pymunk.scenario.features import Agent, terminal_index
from shepherd_pymunk.scenario.schema import Scenario


class Pair:
    """The type of the root: a dog's force (force_x, force_y)."""


class Fitness(base.Fitness):
    """The fitness to maximise, compared lexicographically as DEAP compares fitnesses: the mean
    captured fraction, then the mean pen time (`fitness.pen_time`) with `gp.tie_break:
    pen_time`, otherwise 0 (so that the captured fraction alone decides)."""

    weights = (1.0, 1.0)


class Individual(gp.PrimitiveTree):
    """A dog controller under evolution: a typed prefix tree with its fitness.

    Defined here rather than with `deap.creator` so that it unpickles in any process that
    can import this module (checkpoints, Dask workers).
    """

    def __init__(self, content: list) -> None:
        super().__init__(content)
        self.fitness = Fitness()
        self.cases: np.ndarray | None = None  # per-episode fractions, with shared episodes


def pair(force_x: float, force_y: float) -> tuple[float, float]:
    """The root: the dog's force."""
    return force_x, force_y


def div(a: float, b: float) -> float:
    """Protected division: 1 when the divisor is 0 (docs/world.md#genetic-program)."""
    return a / b if b != 0.0 else 1.0


def qif(a: float, b: float, c: float, d: float) -> float:
    """Quaternary if: c if a <= b else d (NaN compares false, so d)."""
    return c if a <= b else d


# name -> the Python function DEAP compiles a tree with (the engines use program.evaluate).
PYTHON_FUNCTIONS = {
    "add": operator.add,
    "sub": operator.sub,
    "mul": operator.mul,
    "div": div,
    "neg": operator.neg,
    "qif": qif,
}
CONSTANT = "constant"


@dataclass(frozen=True)
class NormalConstant:
    """The ephemeral constant: a draw from normal(0, sigma).

    A module-level class, so it pickles (DEAP pickles an ephemeral with its generator).
    Calling it draws from the global `random`, as DEAP's own generators expect; evolution
    calls `draw` with the run's private generator.
    """

    sigma: float

    def draw(self, rng: random.Random) -> float:
        """A constant drawn from `rng`."""
        return rng.gauss(0.0, self.sigma)

    def __call__(self) -> float:
        return self.draw(random)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Language:
    """A scenario's primitive set with what the operators and the encoder need of it.

    `functions` are the primitives allowed below the root; `leaves` are the feature
    terminals followed by the constant's ephemeral class, drawn uniformly (docs/world.md#genetic-program: each
    feature and "a constant" equally likely).
    """

    pset: gp.PrimitiveSetTyped
    root: gp.Primitive
    functions: tuple[gp.Primitive, ...]
    leaves: tuple[object, ...]
    constant: NormalConstant
    codes: dict[str, tuple[int, float]]  # node name -> (opcode, argument) for the encoder
    program_class: type[Program] = Program  # what `encode` makes: a dog's Program or a SheepProgram

    def is_constant_leaf(self, leaf: object) -> bool:
        """Whether `leaf`, drawn from `leaves`, stands for a fresh constant."""
        return leaf is self.leaves[-1]

    def is_constant(self, node: gp.Primitive | gp.Terminal) -> bool:
        """Whether a node of a tree is a constant (what `encode` writes as OP_CONST)."""
        return node.arity == 0 and node.name not in self.codes


def language(scenario: Scenario, agent: Agent = "dog") -> Language:
    """The typed primitive set of `scenario`: its features (with `agent` "sheep": the sheep
    program's terminals, docs/world.md#sheep-program), its gp.functions, normal(0, sigma).

    Safe to call many times in one process and in many processes: each call builds an
    independent set (DEAP 1.4 keeps ephemeral classes per set).
    """
    index = terminal_index(scenario, agent)
    names = list(index)
    pset = gp.PrimitiveSetTyped(
        scenario.name if agent == "dog" else f"{scenario.name}-sheep", [float] * len(names), Pair
    )
    pset.renameArguments(**{f"ARG{i}": name for i, name in enumerate(names)})
    for name in names:
        pset.mapping[name].name = name  # renameArguments renames the value, not the node's name
    pset.addPrimitive(pair, [float, float], Pair, name=ROOT)
    for name in scenario.gp.functions:
        _, arity = FUNCTION_OPCODES[name]
        pset.addPrimitive(PYTHON_FUNCTIONS[name], [float] * arity, float, name=name)
    constant = NormalConstant(scenario.gp.constant_sigma)
    pset.addEphemeralConstant(CONSTANT, constant, float)
    features = tuple(pset.mapping[name] for name in names)
    codes: dict[str, tuple[int, float]] = {ROOT: (OP_PAIR, 0.0)}
    codes.update({name: (FUNCTION_OPCODES[name][0], 0.0) for name in scenario.gp.functions})
    codes.update({name: (OP_FEATURE, float(at)) for name, at in index.items()})
    return Language(
        pset,
        pset.mapping[ROOT],
        tuple(pset.mapping[name] for name in scenario.gp.functions),
        (*features, pset.mapping[CONSTANT]),
        constant,
        codes,
        SheepProgram if agent == "sheep" else Program,
    )


def constant_node(value: float) -> gp.Terminal:
    """A constant leaf holding `value`, printed as repr(value) so that it parses back exactly."""
    return gp.Terminal(float(value), False, float)


def encode(tree: gp.PrimitiveTree, lang: Language) -> Program:
    """The engines' Program for `tree`: the same prefix order, node for node, and the same
    text as `str(tree)`.

    Assumes `tree` uses only `lang`'s primitives and features; any other leaf is a constant.
    One pass right to left builds the opcodes and the text together: a generation encodes
    every individual, and DEAP's `str(tree)` alone would cost more than breeding.
    """
    codes = lang.codes
    ops, args, texts = [], [], []
    for node in reversed(tree):
        arity = node.arity
        code = codes.get(node.name)
        if code is None:
            ops.append(OP_CONST)
            args.append(node.value)
        else:
            ops.append(code[0])
            args.append(code[1])
        if arity:
            operands = texts[: -arity - 1 : -1]
            del texts[-arity:]
            texts.append(f"{node.name}({', '.join(operands)})")
        else:
            texts.append(node.format())
    return lang.program_class.of(texts[0], np.array(ops[::-1], dtype=np.int8), np.array(args[::-1], dtype=np.float64))


def tree_from_text(text: str, lang: Language) -> Individual:
    """Read program text (as `str(tree)` writes it) back into an Individual.

    Raises ProgramError if the text names something `lang` does not have.
    """
    try:
        return Individual(gp.PrimitiveTree.from_string(text, lang.pset))
    except TypeError as error:
        raise ProgramError(str(error)) from None
