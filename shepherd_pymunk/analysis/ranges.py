"""What values a program's subexpression can take: intervals with NaN and signed-zero flags.

A Range bounds the values an expression can have for any feature values the world can
produce (docs/world.md#feature-ranges): every non-NaN value lies in [lo, hi], is +0.0 only
if `pos_zero`, is -0.0 only if `neg_zero`, and the value may be NaN only if `nan`. The
transfer functions follow the evaluator's arithmetic (`program.evaluate`: IEEE doubles,
round to nearest, protected division). Their bounds are computed with that same rounding,
which is monotone, so they bound the rounded results exactly: no outward rounding is needed.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from ..scenario.features import WHOLE_NUMBER_REACHES, Agent, enabled_features, feature_bounds
from ..scenario.language import NOISE_HALF_WIDTH
from ..scenario.schema import Scenario

INF = math.inf
TINY = 5e-324  # the least positive double: a nonzero divisor is at least this far from 0
# Feature bounds are widened by this fraction of the field: a spawn draw, a centre of mass
# (a rounded mean) or a steering point can exceed its exact bound by a few ulps.
SLACK = 1e-9


@dataclass(frozen=True)
class Range:
    """A bound on the values of an expression (see the module's docstring); lo > hi means
    no value but NaN."""

    lo: float
    hi: float
    nan: bool = False
    pos_zero: bool = False
    neg_zero: bool = False

    def __post_init__(self) -> None:
        if not self.lo <= 0.0 <= self.hi:  # a zero flag means nothing outside the interval
            object.__setattr__(self, "pos_zero", False)
            object.__setattr__(self, "neg_zero", False)

    @property
    def empty(self) -> bool:
        """No value but (perhaps) NaN."""
        return self.lo > self.hi

    @property
    def may_be_zero(self) -> bool:
        """Some value may be +0.0 or -0.0."""
        return self.pos_zero or self.neg_zero

    @property
    def may_be_infinite(self) -> bool:
        """Some value may be +inf or -inf."""
        return not self.empty and (self.lo == -INF or self.hi == INF)

    @property
    def finite(self) -> bool:
        """Every value is finite (no NaN, no infinity)."""
        return not self.nan and not self.may_be_infinite

    @property
    def never_finite(self) -> bool:
        """No value is finite: each is NaN, +inf or -inf."""
        return self.empty or (self.lo == self.hi and math.isinf(self.lo))

    @property
    def point(self) -> float | None:
        """The one value of the expression, when the range pins it down to a finite number
        (and, for zero, its sign); else None."""
        if self.nan or self.empty or self.lo != self.hi or math.isinf(self.lo):
            return None
        if self.lo != 0.0:
            return self.lo
        if self.pos_zero != self.neg_zero:
            return 0.0 if self.pos_zero else -0.0
        return None

    def contains(self, value: float) -> bool:
        """Whether `value` is one this range allows."""
        if math.isnan(value):
            return self.nan
        if value == 0.0:
            return self.neg_zero if math.copysign(1.0, value) < 0 else self.pos_zero
        return self.lo <= value <= self.hi

    def _negative_signed(self) -> bool:
        return self.lo < 0.0 or self.neg_zero

    def _positive_signed(self) -> bool:
        return self.hi > 0.0 or self.pos_zero


def constant(value: float) -> Range:
    """The range of the single value `value` (which may be NaN or infinite)."""
    if math.isnan(value):
        return Range(INF, -INF, nan=True)
    negative = math.copysign(1.0, value) < 0
    return Range(value, value, pos_zero=not negative, neg_zero=negative)


def between(lo: float, hi: float) -> Range:
    """Any value in [lo, hi], with +0.0 if 0 is inside; never -0.0 nor NaN."""
    return Range(lo, hi, pos_zero=True)


NOISE = between(-NOISE_HALF_WIDTH, NOISE_HALF_WIDTH)  # -0.5 + U[0, 1): never -0.0


def feature_ranges(scenario: Scenario, agent: Agent = "dog") -> dict[str, Range]:
    """The range of every feature the scenario's dogs read (with `agent` "sheep": a sheep
    program's terminals, points in the field, or relative to the sheep in [-W, W] x [-H, H]).

    Positions (own, other dogs', the nearest free sheep's, the free sheep's centre of mass)
    lie in [0, W] x [0, H]; the steering point, steering_distance s beyond the nearest free
    sheep, in [-s, W + s] x [-s, H + s]; all finite (docs/world.md#feature-ranges, which
    also says by how little rounding can pass those bounds: each is widened by SLACK).
    No feature is -0.0. A float sum is -0.0 only if both its terms are, and every
    coordinate of the batch engine comes from a sum or a draw that is not: a spawn draw
    lo + (hi - lo) u with u >= 0, a move p + v dt, a fence reset at - U[0, j) or at + U[0, j)
    with `at` > 0, an outer reset U[0, j) or W - U[0, j); the nearest sheep is such a
    position or (W, H), the centre of mass a sum started at +0.0 over a count, the steering
    point the nearest sheep plus an offset. In the pymunk engine positions stay strictly
    inside the field. The rank is 0 to dogs - 1, `sees` 0 or 1, `seen` 0 to N_s, whole
    numbers. With `feature_frame: relative` a point is its position p minus the dog's d, in
    [lo - extent, hi], and with dogs.vision R a point from the sheep the dog sees within
    [-R, R] (widened by s for the steering point); p - d is -0.0 only if p is -0.0, which it
    never is (a dog that sees no sheep reads its own position: d - d = +0.0).
    """
    pad = SLACK * (max(scenario.field.width, scenario.field.height) + scenario.steering_distance)
    ranges: dict[str, Range] = {}
    for feature in enabled_features(scenario, agent):
        low, high = feature_bounds(feature, scenario)
        if feature.reach in WHOLE_NUMBER_REACHES:
            ranges[feature.name] = between(low, high)
        else:
            ranges[feature.name] = between(low - pad if low else low, high + pad)
    return ranges


def union(ranges: Iterable[Range]) -> Range:
    """A range holding every value of each of `ranges`."""
    items = list(ranges)
    return Range(
        min(r.lo for r in items),
        max(r.hi for r in items),
        any(r.nan for r in items),
        any(r.pos_zero for r in items),
        any(r.neg_zero for r in items),
    )


def intersection(a: Range, b: Range) -> Range:
    """A range holding the values both `a` and `b` allow."""
    return Range(
        max(a.lo, b.lo), min(a.hi, b.hi), a.nan and b.nan, a.pos_zero and b.pos_zero, a.neg_zero and b.neg_zero
    )


def at_most(a: Range, bound: float, strictly: bool = False) -> Range:
    """`a` restricted to the non-NaN values <= `bound` (< if `strictly`)."""
    return intersection(a, Range(-INF, math.nextafter(bound, -INF) if strictly else bound, False, True, True))


def at_least(a: Range, bound: float, strictly: bool = False) -> Range:
    """`a` restricted to the non-NaN values >= `bound` (> if `strictly`)."""
    return intersection(a, Range(math.nextafter(bound, INF) if strictly else bound, INF, False, True, True))


def neg(a: Range) -> Range:
    """The range of -a."""
    return Range(-a.hi, -a.lo, a.nan, a.neg_zero, a.pos_zero)


def add(a: Range, b: Range) -> Range:
    """The range of a + b. A sum is -0.0 only if both terms are; inf + -inf is NaN."""
    nan = a.nan or b.nan or (a.hi == INF and b.lo == -INF) or (a.lo == -INF and b.hi == INF)
    if a.empty or b.empty:
        return Range(INF, -INF, nan=True)
    for this, other in ((a, b), (b, a)):
        if this.lo == this.hi and math.isinf(this.lo):  # inf + anything but -inf is inf
            reached = other.lo != -this.lo or other.hi != -this.lo
            return Range(this.lo, this.lo, nan) if reached else Range(INF, -INF, nan=True)
    lo, hi = a.lo + b.lo, a.hi + b.hi
    lo, hi = (-INF if math.isnan(lo) else lo), (INF if math.isnan(hi) else hi)
    return Range(lo, hi, nan, pos_zero=True, neg_zero=a.neg_zero and b.neg_zero)


def sub(a: Range, b: Range) -> Range:
    """The range of a - b, which IEEE defines as a + (-b), bit for bit."""
    return add(a, neg(b))


def _product_like(a: Range, b: Range, corners: list[float], nan: bool) -> Range:
    """The range of a product or quotient of a and b with these corner values: a NaN corner
    (0 * inf, inf / inf) counts as 0, which the values near it reach or the other corners
    bound; a zero result takes the sign of the operands' signs' product."""
    if a.empty or b.empty:
        return Range(INF, -INF, nan=True)
    values = [0.0 if math.isnan(v) else v for v in corners]
    negative = (a._negative_signed() and b._positive_signed()) or (a._positive_signed() and b._negative_signed())
    positive = (a._positive_signed() and b._positive_signed()) or (a._negative_signed() and b._negative_signed())
    return Range(min(values), max(values), nan, pos_zero=positive, neg_zero=negative)


def mul(a: Range, b: Range) -> Range:
    """The range of a * b; 0 * inf is NaN."""
    nan = a.nan or b.nan or (a.may_be_zero and b.may_be_infinite) or (a.may_be_infinite and b.may_be_zero)
    return _product_like(a, b, [x * y for x in (a.lo, a.hi) for y in (b.lo, b.hi)], nan)


def div(a: Range, b: Range) -> Range:
    """The range of the protected a / b: 1.0 when b is a zero, else IEEE division (inf / inf
    is NaN, a / NaN is NaN). b's nonzero values are split by sign, each part at least TINY
    away from 0."""
    parts = [constant(1.0)] if b.may_be_zero else []
    divisors = [Range(lo, hi) for lo, hi in ((b.lo, min(b.hi, -TINY)), (max(b.lo, TINY), b.hi)) if lo <= hi]
    nan = b.nan or (bool(divisors) and (a.nan or (a.may_be_infinite and b.may_be_infinite)))
    parts.append(Range(INF, -INF, nan=nan))
    for part in divisors:
        corners = [x / y for x in (a.lo, a.hi) for y in (part.lo, part.hi)]
        parts.append(_product_like(a, part, corners, nan))
    return union(parts)
