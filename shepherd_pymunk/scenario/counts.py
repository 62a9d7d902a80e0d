"""Integer keys that take one count or a range [low, high] of counts (`sheep.count`,
`drawn_obstacles.count`): one check for both, and the bounds it checks, where
`schema.int_bounds` reads them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class CheckedBounds:
    """The bounds of an integer key that its own validator checks (for a count and for each
    end of a range alike), where `int_bounds` reads them; pydantic leaves it alone."""

    ge: int
    le: int


def count_or_range(value: Any, bounds: CheckedBounds) -> int | tuple[int, int]:
    """`value` as a count, a whole number within `bounds`, or a list [low, high] of such
    numbers, low <= high, as a tuple; raise ValueError saying what is wrong."""
    least, most = bounds.ge, bounds.le

    def whole(v: Any) -> bool:
        return isinstance(v, int) and not isinstance(v, bool) and least <= v <= most

    if not isinstance(value, (list, tuple)):  # a tuple: a validated scenario dumped
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"must be a valid integer (got {value!r})")
        if not least <= value <= most:
            raise ValueError(f"must be >= {least}" if value < least else f"must be <= {most}")
        return value
    if len(value) != 2 or not all(whole(v) for v in value):
        raise ValueError(f"a count or [low, high], each a whole number from {least} to {most} (got {value})")
    if value[0] > value[1]:
        raise ValueError(f"the range [{value[0]}, {value[1]}] is reversed")
    return (value[0], value[1])
