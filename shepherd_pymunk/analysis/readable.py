"""A program as a person reads it: nested `if a <= b:` blocks over plain arithmetic.

The qifs of both force components are lifted out of the arithmetic into one decision
tree, first the x component's in evaluation order, then the y component's; a comparison
already made on the way is not made again. Each leaf, a *case*, is numbered and says the
force as arithmetic. A qif whose comparison draws noise stays inline, and so do the rest
when lifting them all would make more than MAX_CASES cases. Constants are rounded for
reading; the exact program is the program text.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..controllers.program import NOISE, ROOT, Program, evaluate
from ..scenario.features import Agent
from ..scenario.schema import Scenario
from .expression import CONST, FEATURE, Forest, Node, to_program

MAX_CASES = 24
_MAX_LIFTS = 12  # lifts along one path: at most 2**12 cases to count
SIGNIFICANT = 4  # digits of a constant as read
INDENT = "    "
_PRECEDENCE = {"add": 1, "sub": 1, "mul": 2, "div": 2, "neg": 3}


@dataclass(frozen=True)
class Case:
    """A leaf of the decision tree: the force of every input that reaches it."""

    number: int
    force: tuple[Node, Node]


@dataclass(frozen=True)
class Branch:
    """`if a <= b: then else: otherwise` (otherwise too when a or b is NaN)."""

    a: Node
    b: Node
    then: Case | Branch
    otherwise: Case | Branch
    comparison: Program  # `pair(a, b)`, compiled

    def holds(self, features: np.ndarray) -> bool:
        """Whether a <= b for these feature values (in the engines' layout), as the evaluator says."""
        code, code_args, stack = self.comparison.code, self.comparison.code_args, self.comparison.stack_size
        a, b = evaluate(code, code_args, features, np.zeros(stack), np.zeros(1, dtype=np.uint64))
        return bool(a <= b)


Tree = Case | Branch


def decision_tree(root: Node, forest: Forest, scenario: Scenario, agent: Agent = "dog") -> Tree:
    """The decision tree of the program `root` (a `pair` for `scenario`, a dog's or with
    `agent` "sheep" a sheep program): as many qifs lifted along each path as keeps it within
    MAX_CASES cases."""
    build = _Builder(forest, scenario, agent)
    best: Tree = build(root.children, 0, [0])
    for lifts in range(1, _MAX_LIFTS + 1):
        counter = [0]
        tree = build(root.children, lifts, counter)
        if counter[0] > MAX_CASES:
            break
        best = tree
        if all(_first_liftable(case.force) is None for case in cases(tree)):
            break
    return best


def cases(tree: Tree) -> list[Case]:
    """The tree's cases in order."""
    return [tree] if isinstance(tree, Case) else cases(tree.then) + cases(tree.otherwise)


def case_of(tree: Tree, features: np.ndarray) -> int:
    """The number of the case these feature values reach."""
    while isinstance(tree, Branch):
        tree = tree.then if tree.holds(features) else tree.otherwise
    return tree.number


def render(tree: Tree, depth: int = 0) -> list[str]:
    """The tree as indented lines of Python-like text."""
    pad = INDENT * depth
    if isinstance(tree, Case):
        return [f"{pad}force = ({expression(tree.force[0])}, {expression(tree.force[1])})  # case {tree.number}"]
    return [
        f"{pad}if {expression(tree.a)} <= {expression(tree.b)}:",
        *render(tree.then, depth + 1),
        f"{pad}else:",
        *render(tree.otherwise, depth + 1),
    ]


def expression(node: Node) -> str:
    """A subtree as infix arithmetic, constants rounded; an inline qif as `(c if a <= b else d)`."""
    return _infix(node)[0]


def number(value: float) -> str:
    """A constant rounded for reading."""
    text = f"{value:.{SIGNIFICANT}g}"
    return text if any(mark in text for mark in ".en") else f"{text}.0"


def _infix(node: Node) -> tuple[str, int]:
    """The text of `node` and its precedence (4: needs no parentheses anywhere)."""
    op = node.op
    if op == CONST:
        return number(node.value), (4 if node.value >= 0 else 3)
    if op == FEATURE:
        return node.name, 4
    if op == NOISE:
        return f"{NOISE}()", 4
    if op == "qif":
        a, b, c, d = (expression(child) for child in node.children)
        return f"({c} if {a} <= {b} else {d})", 4
    if op == "neg":
        text, inner = _infix(node.children[0])
        return f"-{text if inner >= 3 and not text.startswith('-') else f'({text})'}", 3
    precedence = _PRECEDENCE[op]
    left, right = node.children
    left_text = _operand(left, precedence, False)
    negated = _negated(right, precedence) if op in ("add", "sub") else None
    if negated is not None:  # x + -y reads x - y (the same, bit for bit), x - -2 reads x + 2
        return f"{left_text} {'-' if op == 'add' else '+'} {negated}", precedence
    symbol = {"add": "+", "sub": "-", "mul": "*", "div": "/"}[op]
    return f"{left_text} {symbol} {_operand(right, precedence, True)}", precedence


def _negated(node: Node, precedence: int) -> str | None:
    """The text of -node as the right operand of + or -, when node is a negative constant or a neg."""
    if node.op == CONST and node.value < 0:
        return number(-node.value)
    if node.op == "neg":
        return _operand(node.children[0], precedence, True)
    return None


def _operand(node: Node, precedence: int, right: bool) -> str:
    text, inner = _infix(node)
    # On the right, an operator of equal precedence needs parentheses: a - (b - c), a / (b * c).
    return f"({text})" if inner < precedence or (right and inner == precedence) else text


class _Builder:
    """Builds decision trees of one scenario's programs."""

    def __init__(self, forest: Forest, scenario: Scenario, agent: Agent = "dog") -> None:
        self.forest, self.scenario, self.agent = forest, scenario, agent

    def __call__(self, force: tuple[Node, ...], lifts: int, counter: list[int]) -> Tree:
        """The tree of `force` with at most `lifts` qifs lifted along each path; `counter`
        counts the cases made."""
        qif = _first_liftable(force) if lifts else None
        if qif is None:
            counter[0] += 1
            return Case(counter[0], (force[0], force[1]))
        a, b = qif.children[:2]
        then = self(tuple(_resolve(self.forest, n, a, b, True) for n in force), lifts - 1, counter)
        otherwise = self(tuple(_resolve(self.forest, n, a, b, False) for n in force), lifts - 1, counter)
        return Branch(a, b, then, otherwise, to_program(self.forest.apply(ROOT, a, b), self.scenario, self.agent))


def _first_liftable(force: tuple[Node, ...]) -> Node | None:
    """The first qif in evaluation order whose comparison draws no noise, outside comparisons."""
    for node in force:
        if node.op == "qif":
            if node.children[0].deterministic and node.children[1].deterministic:
                return node
            continue  # its branches run only when taken: they stay inside it
        found = _first_liftable(node.children)
        if found is not None:
            return found
    return None


def _resolve(forest: Forest, node: Node, a: Node, b: Node, holds: bool) -> Node:
    """`node` with every qif comparing a <= b replaced by the branch `holds` picks."""
    if node.op == "qif" and node.children[0] is a and node.children[1] is b:
        return _resolve(forest, node.children[2 if holds else 3], a, b, holds)
    if not node.children:
        return node
    return forest.apply(node.op, *(_resolve(forest, child, a, b, holds) for child in node.children))
