"""Summaries read back: a dataclass rebuilt from the plain data `dataclasses.asdict` made of
it (summary.json), so that a finished run's result comes from its own files."""

from __future__ import annotations

import dataclasses
import types
import typing
from typing import Any, TypeVar

T = TypeVar("T")


def from_plain(cls: type[T], data: dict[str, Any]) -> T:
    """`cls` (a dataclass) with the fields of `data`: nested dataclasses rebuilt, lists read
    as the tuples a field (or a dict's values) declares; keys `cls` does not have are left out."""
    hints = typing.get_type_hints(cls)
    names = {field.name for field in dataclasses.fields(cls)}  # type: ignore[arg-type]
    return cls(**{name: _value(hints[name], value) for name, value in data.items() if name in names})


def _value(hint: Any, value: Any) -> Any:
    if value is None:
        return None
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        hint = next(arm for arm in typing.get_args(hint) if arm is not type(None))
    if dataclasses.is_dataclass(hint):
        return from_plain(hint, value)  # type: ignore[arg-type]
    origin, arguments = typing.get_origin(hint), typing.get_args(hint)
    if origin is dict:
        return {key: _value(arguments[1], item) for key, item in value.items()}
    return tuple(value) if origin is tuple else value
