"""Exact simplification of evolved programs, and its check on episodes.

    from shepherd_pymunk.analysis.simplify import simplify, verify

    result = simplify(text, scenario)          # Simplified: .text, .size_before, .size_after, ...
    check = verify(scenario, text, result.text, episodes=10_000)
    check.identical                            # True: same captures and trajectories, bit for bit

`simplify` rewrites a program into one that gives the same force, bit for bit after the
engines' rule that a non-finite component counts as 0, for every feature values the world
can produce: the ranges of docs/world.md#feature-ranges, in which no feature is NaN,
infinite or -0.0. It bounds every subexpression with a Range (ranges.py: interval, may be
NaN, may be +0.0 or -0.0), refined on each qif branch by the comparison that leads there,
and

- folds constant subexpressions with the evaluator itself (`program.evaluate`);
- replaces a subexpression whose range is one finite value by that constant;
- drops every qif branch no reachable input takes: by the comparison's ranges, by a
  comparison already decided on the path, by monotonicity (x <= x + y when y >= 0,
  so that, say, (x + y) - y >= 0), or by offsets from a common base with their rounding
  errors bounded ((x - 1.5) + 9.25 is x + 7.75 give or take two roundings, so x is below
  it; (x - 16.25) - x is near -16.25), and a qif whose branches are equal;
- applies identities only where they hold bit for bit: neg(neg(x)) is x; x - x is +0.0
  only for finite x; x + 0.0 is x only if x is never -0.0 (-0.0 + 0.0 is +0.0); x / x
  is 1.0 only if x is never infinite or NaN (the protected 0 / 0 is 1); qif(a, a, c, d)
  is c only if a is never NaN; and the sign rules a + -b = a - b, -(c * x) = (-c) * x.

A subtree that contains uniform_noise draws from the episode's stream each time it is
evaluated: it is never dropped, duplicated or moved past another such subtree, and never
taken as equal to anything (a qif branch no input takes is replaced by 0.0 even then, as it
is never evaluated). Unused subtrees disappear with the branches that held them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..controllers.kinds import Controller
from ..controllers.loading import agent_program_from_text
from ..controllers.program import FUNCTION_OPCODES, NOISE, OP_CONST, OP_PAIR, ROOT, compile_code, evaluate
from ..engines.simulate import simulate
from ..scenario.features import Agent, terminal_index
from ..scenario.schema import Scenario
from ..world.rng import episode_seeds
from . import ranges as R
from .expression import CONST, FEATURE, Forest, Node, features_read, to_text
from .ranges import Range

_TRANSFER: dict[str, Callable[..., Range]] = {"add": R.add, "sub": R.sub, "mul": R.mul, "div": R.div, "neg": R.neg}


@dataclass(frozen=True)
class Simplified:
    """A program and its simplified form, which gives the same force for every reachable input."""

    original: str  # the program as parsed, written out again (constants by `repr`)
    text: str  # the simplified program, parseable by `program_from_text`
    size_before: int  # nodes, `pair` included (len of the parsed Program)
    size_after: int
    features_read: tuple[str, ...]  # in the scenario's order
    features_unread: tuple[str, ...]  # the scenario's features the simplified program never reads


def simplify(text: str, scenario: Scenario, agent: Agent = "dog") -> Simplified:
    """Simplify program text for `scenario` (a dog's, or with `agent` "sheep" a sheep
    program): the result gives the same force for every input the scenario's world can
    produce. ProgramError if the text is not a program for it."""
    forest = Forest()
    root = forest.parse(text, scenario, agent)
    simplified = _Simplifier(forest, R.feature_ranges(scenario, agent)).root(root)
    read = features_read(simplified)
    names = list(terminal_index(scenario, agent))
    return Simplified(
        to_text(root),
        to_text(simplified),
        root.size,
        simplified.size,
        tuple(n for n in names if n in read),
        tuple(n for n in names if n not in read),
    )


@dataclass(frozen=True)
class Verification:
    """Two programs run on the same episodes: how many episodes came out differently."""

    episodes: int
    seed: int
    engine: str
    mismatched: int  # episodes whose captures or any frame of any agent differ
    mean_fraction: float  # the original's mean captured fraction

    @property
    def identical(self) -> bool:
        """Every episode the same: captures, and every position and velocity, bit for bit."""
        return self.mismatched == 0

    def describe(self) -> str:
        """One line: passed or failed, on how many episodes."""
        verdict = "passed" if self.identical else f"FAILED in {self.mismatched} episode(s)"
        return (
            f"{verdict}: {self.episodes} episodes (seed {self.seed}, {self.engine} engine), "
            f"captured fraction {self.mean_fraction:.3f}"
        )


# Episodes are run in chunks of at most this many recorded float64 values per program.
_CHUNK_VALUES = 1 << 22


def verify(
    scenario: Scenario,
    original: str,
    simplified: str,
    episodes: int = 10_000,
    seed: int | None = None,
    engine: str | None = None,
    agent: Agent = "dog",
    opponent: Controller | None = None,
) -> Verification:
    """Run both programs on the same `episodes` episodes (starts from `seed`, default the
    scenario's) and compare their captured counts and every recorded frame: every sheep's and
    dog's position, every dog's velocity, and when each sheep was captured, bit for bit.

    The programs are dogs', against the sheep `opponent` (default: the paper's sheep), or with
    `agent` "sheep" sheep programs, against the dog `opponent` (required)."""
    seed = scenario.seed if seed is None else seed
    programs = [agent_program_from_text(text, scenario, agent) for text in (original, simplified)]
    if agent == "sheep" and opponent is None:
        raise ValueError("a sheep program is verified against a dog: give opponent")
    seeds = episode_seeds(seed, episodes)
    per_episode = (scenario.simulation.steps + 1) * (scenario.sheep.most + 2 * scenario.dogs.count) * 2
    chunk = max(1, _CHUNK_VALUES // per_episode)
    mismatched, captured, flocks, engine_name = 0, 0, 0, engine or scenario.engine
    for start in range(0, episodes, chunk):
        part = seeds[start : start + chunk]
        n = len(part)
        which, starts = np.repeat([0, 1], n), np.concatenate([part, part])
        if agent == "sheep":
            assert opponent is not None
            dogs = np.zeros(2 * n, dtype=np.int64)
            results = simulate(scenario, [opponent], dogs, starts, engine, True, programs, which)
        else:
            flock = None if opponent is None else [opponent]
            results = simulate(scenario, programs, which, starts, engine, True, flock)
        assert results.trajectories is not None
        differs = results.captured[:n] != results.captured[n:]
        for track in (
            results.trajectories.sheep,
            results.trajectories.dogs,
            results.trajectories.dog_velocity,
            results.trajectories.captured_at,
        ):
            bits = track.view(np.int64).reshape(2, n, -1)
            differs |= (bits[0] != bits[1]).any(axis=1)
        mismatched += int(differs.sum())
        captured += int(results.captured[:n].sum())
        flocks += int(results.flocks[:n].sum())
    return Verification(episodes, seed, engine_name, mismatched, captured / flocks)


@dataclass(frozen=True)
class _Path:
    """What is known on the way to a subexpression: refined ranges of deterministic nodes,
    and comparisons `a <= b` already decided (True or False)."""

    ranges: dict[Node, Range]
    decided: dict[tuple[Node, Node], bool]
    found: dict[Node, Range] = field(default_factory=dict)  # the range of each node simplified on this path

    def refine(self, node: Node, found: Range) -> Range:
        """`found`, narrowed by what the path knows of `node`."""
        known = self.ranges.get(node)
        return found if known is None else R.intersection(found, known)

    def after(self, a: Node, ra: Range, b: Node, rb: Range, holds: bool) -> _Path:
        """The path extended by the outcome `holds` of the deterministic comparison a <= b."""
        narrowed = dict(self.ranges)
        if holds:  # a <= b: neither is NaN
            narrowed[a], narrowed[b] = R.at_most(ra, rb.hi), R.at_least(rb, ra.lo)
        elif not (ra.nan or rb.nan):  # a > b
            narrowed[a], narrowed[b] = R.at_least(ra, rb.lo, strictly=True), R.at_most(rb, ra.hi, strictly=True)
        return _Path(narrowed, {**self.decided, (a, b): holds}, dict(self.found))

    def decide(self, a: Node, ra: Range, b: Node, rb: Range) -> bool | None:
        """Whether a <= b holds on every input reaching here (None: it depends)."""
        if a.deterministic and b.deterministic:
            if (a, b) in self.decided:
                return self.decided[a, b]
            if self.decided.get((b, a)) is False and not (ra.nan or rb.nan):
                return True  # b > a
            if a is b and not ra.nan:
                return True
            if self.proves_at_most(a, b):
                return True
            if self.proves_above(a, b):
                return False
        if ra.empty or rb.empty or ra.lo > rb.hi:
            return False
        if not (ra.nan or rb.nan) and ra.hi <= rb.lo:
            return True
        return None

    def proves_at_most(self, x: Node, y: Node) -> bool:
        """Whether x <= y (neither NaN) holds on this path, by the ranges and by monotonicity
        of rounded sums: p + q >= p when q >= 0, p - q >= p when q <= 0, and conversely."""
        rx, ry = self.found.get(x), self.found.get(y)
        if rx is None or ry is None or rx.nan or ry.nan or not (x.deterministic and y.deterministic):
            return False
        if x is y or rx.hi <= ry.lo:
            return True
        below, above = self.offsets(x), self.offsets(y)  # y - x >= 0 by their offsets from a common base
        if any(above[base][0] >= below[base][1] for base in below.keys() & above.keys()):
            return True
        for bigger, smaller_side in ((y, False), (x, True)):
            if bigger.op not in ("add", "sub"):
                continue
            p, q = bigger.children
            rp, rq = self.found.get(p), self.found.get(q)
            if rp is None or rq is None:
                continue
            # bigger = p + q or p - q; is it beyond p (or, for a sum, beyond q) on the right side?
            grows = (rq.lo >= 0.0) if bigger.op == "add" else (rq.hi <= 0.0)
            shrinks = (rq.hi <= 0.0) if bigger.op == "add" else (rq.lo >= 0.0)
            candidates = [(p, shrinks if smaller_side else grows)]
            if bigger.op == "add":
                candidates.append((q, (rp.hi <= 0.0) if smaller_side else (rp.lo >= 0.0)))
            for term, moves in candidates:
                if moves and (self.proves_at_most(term, y) if smaller_side else self.proves_at_most(x, term)):
                    return True
        return False

    def proves_above(self, x: Node, y: Node) -> bool:
        """Whether x > y (neither NaN) holds on this path, by their offsets from a common base:
        x >= base + lo_x > base + hi_y >= y in real numbers."""
        above, below = self.offsets(x), self.offsets(y)
        return any(above[base][0] > below[base][1] for base in above.keys() & below.keys())

    def difference(self, a: Node, b: Node) -> Range | None:
        """Bounds on the rounded a - b from the offsets of a and b from a common base (None if
        they have none): rounding is monotone, so it stays within the exact difference's bounds."""
        above, below = self.offsets(a), self.offsets(b)
        common = above.keys() & below.keys()
        if not common:
            return None
        lo = max(_down(above[base][0] - below[base][1]) for base in common)
        hi = min(_up(above[base][1] - below[base][0]) for base in common)
        return R.Range(lo, hi, False, True, True)

    def offsets(self, node: Node) -> dict[Node, tuple[float, float]]:
        """Each node `base` that `node` is, up to added and subtracted finite amounts, with
        bounds (lo, hi) such that base + lo <= node <= base + hi in real numbers on this path:
        (x + c1) - c2 is x plus [c1 - c2 - e, c1 - c2 + e], where e bounds the two roundings.
        A rounding moves a finite result by at most 2^-52 of its magnitude (and the least
        subnormal); every bound is rounded outwards."""
        r = self.found.get(node)
        if r is None or not r.finite or r.empty or not node.deterministic:
            return {}
        found = {node: (0.0, 0.0)}
        if node.op not in ("add", "sub"):
            return found
        error = max(-r.lo, r.hi) * 2.0**-52 + R.TINY
        p, q = node.children
        for inner, amount in ((p, q), (q, p)) if node.op == "add" else ((p, q),):
            ra = self.found.get(amount)
            if ra is None or not ra.finite or ra.empty:
                continue
            lo_amount, hi_amount = (ra.lo, ra.hi) if node.op == "add" else (-ra.hi, -ra.lo)
            for base, (lo, hi) in self.offsets(inner).items():
                bounds = (_down(_down(lo + lo_amount) - error), _up(_up(hi + hi_amount) + error))
                if base in found:
                    bounds = (max(bounds[0], found[base][0]), min(bounds[1], found[base][1]))
                found[base] = bounds
        return found


class _Simplifier:
    def __init__(self, forest: Forest, features: dict[str, Range]) -> None:
        self.forest, self.features = forest, features
        self.zero, self.one = forest.const(0.0), forest.const(1.0)

    def root(self, root: Node) -> Node:
        path = _Path({}, {})
        outputs = []
        for child in root.children:
            node, found = self.visit(child, path)
            # The engines take a non-finite component as 0.
            outputs.append(self.zero if found.never_finite and node.deterministic else node)
        return self.forest.apply(ROOT, *outputs)

    def visit(self, node: Node, path: _Path) -> tuple[Node, Range]:
        """The simplified node and the range of its value on `path`."""
        simplified, found = self._visit(node, path)
        path.found[simplified] = found
        return simplified, found

    def _visit(self, node: Node, path: _Path) -> tuple[Node, Range]:
        if node.op == CONST:
            return node, R.constant(node.value)
        if node.op == NOISE:
            return node, R.NOISE
        if node.op == FEATURE:
            return node, path.refine(node, self.features[node.name])
        if node.op == "qif":
            return self.qif(node, path)
        children = [self.visit(child, path) for child in node.children]
        return self.function(node.op, children, path)

    def function(self, op: str, children: list[tuple[Node, Range]], path: _Path) -> tuple[Node, Range]:
        """Simplify op(children) given its simplified children and their ranges."""
        nodes = [node for node, _ in children]
        if all(node.op == CONST for node in nodes):
            value = _fold(op, [node.value for node in nodes])
            found = R.constant(value)
            return (self.forest.const(value) if found.point is not None else self.forest.apply(op, *nodes)), found
        found = _TRANSFER[op](*(r for _, r in children))
        if op == "sub" and path.proves_at_most(nodes[1], nodes[0]):
            found = R.intersection(found, R.Range(0.0, R.INF, True, True, True))  # a >= b: a - b >= 0
        if op == "sub" and (gap := path.difference(*nodes)) is not None:
            found = R.intersection(found, gap)  # (x + 3) - x is 3, give or take the roundings
        rewritten = self.identity(op, children)
        if rewritten is not None:
            node, again = self.visit(rewritten, path)
            found = R.intersection(found, again)
        else:
            node = self.forest.apply(op, *nodes)
        if node.deterministic:
            found = path.refine(node, found)
            if found.point is not None:
                return self.forest.const(found.point), found
        return node, found

    def identity(self, op: str, children: list[tuple[Node, Range]]) -> Node | None:
        """A smaller node with the same value bit for bit, by one identity; None if none applies."""
        f = self.forest
        (x, rx), *rest = children
        if op == "neg":
            if x.op == "neg":
                return x.children[0]
            if x.op == "mul":
                left, right = x.children
                if left.op == CONST:
                    return f.apply("mul", f.const(-left.value), right)
                if right.op == CONST:
                    return f.apply("mul", left, f.const(-right.value))
            if x.op == "sub" and not rx.may_be_zero and _may_reorder(*x.children):
                return f.apply("sub", x.children[1], x.children[0])  # -(a - b) is b - a unless it is 0
            return None
        y, ry = rest[0]
        same = x is y and x.deterministic
        if op == "add":
            for this, other, r_other in ((x, y, ry), (y, x, rx)):
                if _is_const(this, -0.0) or (_is_const(this, 0.0) and not r_other.neg_zero):
                    return other
            if y.op == "neg":
                return f.apply("sub", x, y.children[0])
            if x.op == "neg" and _may_reorder(x, y):
                return f.apply("sub", y, x.children[0])
        elif op == "sub":
            if _is_const(y, 0.0) or (_is_const(y, -0.0) and not rx.neg_zero):
                return x
            if _is_const(x, -0.0) or (_is_const(x, 0.0) and not ry.pos_zero):
                return f.apply("neg", y)
            if same and rx.finite:
                return self.zero
            if y.op == "neg":
                return f.apply("add", x, y.children[0])
        elif op == "mul":
            for this, other in ((x, y), (y, x)):
                if _is_const(this, 1.0):
                    return other
                if _is_const(this, -1.0):
                    return f.apply("neg", other)
            if x.op == "neg" and y.op == "neg":
                return f.apply("mul", x.children[0], y.children[0])
            if x.op == CONST and y.op == "neg":
                return f.apply("mul", f.const(-x.value), y.children[0])
            if x.op == "neg" and y.op == CONST:
                return f.apply("mul", x.children[0], f.const(-y.value))
        elif op == "div":
            if _is_const(y, 1.0):
                return x
            if _is_const(y, -1.0):
                return f.apply("neg", x)
            if same and rx.finite:
                return self.one  # x / x, and the protected 0 / 0
            if x.op == "neg" and y.op == "neg":
                return f.apply("div", x.children[0], y.children[0])
        return None

    def qif(self, node: Node, path: _Path) -> tuple[Node, Range]:
        """Simplify qif(a, b, c, d): c if a <= b else d (d when either is NaN)."""
        a, ra = self.visit(node.children[0], path)
        b, rb = self.visit(node.children[1], path)
        c, d = node.children[2:]
        comparable = a.deterministic and b.deterministic
        holds = path.decide(a, ra, b, rb)
        if holds is not None:
            taken = c if holds else d
            if comparable:
                return self.visit(taken, path.after(a, ra, b, rb, holds))
            branch, found = self.visit(taken, path)  # a and b draw noise: they stay, the other branch goes
            return self.forest.apply("qif", a, b, *((branch, self.zero) if holds else (self.zero, branch))), found
        then_path = path.after(a, ra, b, rb, True) if comparable else path
        else_path = path.after(a, ra, b, rb, False) if comparable else path
        (c, rc), (d, rd) = self.visit(c, then_path), self.visit(d, else_path)
        found = R.union([rc, rd])
        if comparable and c is d:
            return c, found
        qif = self.forest.apply("qif", a, b, c, d)
        if qif.deterministic:
            found = path.refine(qif, found)
            if found.point is not None:
                return self.forest.const(found.point), found
        return qif, found


def _down(value: float) -> float:
    """The next double below `value`: a rounded sum moved to bound the exact one from below."""
    return math.nextafter(value, -math.inf)


def _up(value: float) -> float:
    """The next double above `value`."""
    return math.nextafter(value, math.inf)


def _is_const(node: Node, value: float) -> bool:
    """Whether `node` is the constant `value`, bit for bit (-0.0 is not 0.0)."""
    return node.op == CONST and node.value.hex() == value.hex()


def _may_reorder(first: Node, second: Node) -> bool:
    """Whether two subtrees may be evaluated in the other order: not both draw noise."""
    return first.deterministic or second.deterministic


def _fold(op: str, values: list[float]) -> float:
    """op(values) as the evaluator computes it: the program `pair(op(values...), 0.0)`."""
    ops = np.array([OP_PAIR, FUNCTION_OPCODES[op][0], *[OP_CONST] * len(values), OP_CONST], dtype=np.int8)
    args = np.array([0.0, 0.0, *values, 0.0], dtype=np.float64)
    code, code_args, stack = compile_code(ops, args)
    force, _ = evaluate(code, code_args, np.zeros(0), np.zeros(stack), np.zeros(1, dtype=np.uint64))
    return float(force)
