"""Program trees as the simplifier and the readable form see them: interned nodes.

A node is a constant, a feature, the noise leaf, or a function of child nodes (the root
`pair` too). A Forest interns them: structurally equal subtrees are one object, so `x is y`
is structural equality, with constants compared by their bits (0.0 and -0.0 differ). A
node that contains `uniform_noise` draws from the episode's stream whenever it is
evaluated, so two of its occurrences are never the same value: `deterministic` says
whether a node may be dropped, duplicated or compared with another.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..controllers.loading import agent_program_from_text
from ..controllers.program import FUNCTION_OPCODES, OP_CONST, OP_FEATURE, OP_NOISE, OP_PAIR, Program, SheepProgram
from ..scenario.features import Agent, terminal_index
from ..scenario.language import FUNCTIONS, NOISE, ROOT, ROOT_ARITY
from ..scenario.schema import Scenario

CONST, FEATURE = "const", "feature"
_NAME_OF_OPCODE = {opcode: name for name, (opcode, _) in FUNCTION_OPCODES.items()} | {OP_PAIR: ROOT}
_OPCODE_OF_OP = {name: opcode for opcode, name in _NAME_OF_OPCODE.items()} | {
    CONST: OP_CONST,
    FEATURE: OP_FEATURE,
    NOISE: OP_NOISE,
}
_ARITY = FUNCTIONS | {ROOT: ROOT_ARITY}


@dataclass(frozen=True, eq=False)
class Node:
    """One interned subtree; make nodes with a Forest, never directly."""

    op: str  # CONST, FEATURE, NOISE, a function name, or ROOT
    children: tuple[Node, ...]
    value: float  # a constant's value
    name: str  # a feature's name
    size: int  # nodes in the subtree, counted as a tree
    deterministic: bool  # no uniform_noise inside

    def walk(self) -> Iterator[Node]:
        """Every node of the subtree in prefix order (shared subtrees once per occurrence)."""
        yield self
        for child in self.children:
            yield from child.walk()


class Forest:
    """The interning table: each distinct subtree is made once."""

    def __init__(self) -> None:
        self._nodes: dict[tuple[object, ...], Node] = {}

    def _intern(
        self, key: tuple[object, ...], op: str, children: tuple[Node, ...] = (), value: float = 0.0, name: str = ""
    ) -> Node:
        node = self._nodes.get(key)
        if node is None:
            size = 1 + sum(child.size for child in children)
            deterministic = op != NOISE and all(child.deterministic for child in children)
            node = self._nodes[key] = Node(op, children, value, name, size, deterministic)
        return node

    def const(self, value: float) -> Node:
        """The constant `value` (its bits: -0.0 is not 0.0)."""
        return self._intern((CONST, float(value).hex()), CONST, value=float(value))

    def feature(self, name: str) -> Node:
        """The feature leaf `name`."""
        return self._intern((FEATURE, name), FEATURE, name=name)

    def noise(self) -> Node:
        """The `uniform_noise` leaf."""
        return self._intern((NOISE,), NOISE)

    def apply(self, op: str, *children: Node) -> Node:
        """The function `op` (or the root `pair`) of `children`."""
        if len(children) != _ARITY[op]:
            raise ValueError(f"{op} takes {_ARITY[op]} arguments, got {len(children)}")
        return self._intern((op, *map(id, children)), op, tuple(children))

    def from_program(self, program: Program, scenario: Scenario, agent: Agent = "dog") -> Node:
        """The tree of a parsed program whose features index the scenario's layout (of
        `agent`'s terminals)."""
        names = {index: name for name, index in terminal_index(scenario, agent).items()}
        position = 0

        def node() -> Node:
            nonlocal position
            opcode, argument = int(program.ops[position]), float(program.args[position])
            position += 1
            if opcode == OP_CONST:
                return self.const(argument)
            if opcode == OP_FEATURE:
                return self.feature(names[int(argument)])
            if opcode == OP_NOISE:
                return self.noise()
            op = _NAME_OF_OPCODE[opcode]
            return self.apply(op, *(node() for _ in range(_ARITY[op])))

        return node()

    def parse(self, text: str, scenario: Scenario, agent: Agent = "dog") -> Node:
        """The tree of program text (a dog's, or with `agent` "sheep" a sheep program);
        ProgramError if it is not a controller for the scenario."""
        return self.from_program(agent_program_from_text(text, scenario, agent), scenario, agent)


def to_text(node: Node) -> str:
    """The node as program text, constants written exactly (`repr` round-trips a float)."""
    if node.op == CONST:
        return repr(node.value)
    if node.op == FEATURE:
        return node.name
    if node.op == NOISE:
        return NOISE
    return f"{node.op}({', '.join(to_text(child) for child in node.children)})"


def to_program(root: Node, scenario: Scenario, agent: Agent = "dog") -> Program:
    """The tree `root` (whose op is `pair`) as a compiled Program for the scenario (a
    SheepProgram with `agent` "sheep")."""
    layout = terminal_index(scenario, agent)
    nodes = list(root.walk())
    ops = [_OPCODE_OF_OP[n.op] for n in nodes]
    args = [n.value if n.op == CONST else float(layout[n.name]) if n.op == FEATURE else 0.0 for n in nodes]
    kind = SheepProgram if agent == "sheep" else Program
    return kind.of(to_text(root), np.array(ops, dtype=np.int8), np.array(args, dtype=np.float64))


def features_read(node: Node) -> set[str]:
    """The names of the features the subtree reads."""
    return {n.name for n in node.walk() if n.op == FEATURE}
