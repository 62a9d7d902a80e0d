"""Reading and writing scenario files: YAML with unique keys, `extends:` chains, and the
fully resolved form a run folder keeps."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from .schema import NOT_A_MAPPING, Scenario, ScenarioError, parse_scenario


class _UniqueKeyLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a mapping that repeats a key (YAML keeps the last silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} appears twice in one mapping", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a YAML scenario file; raise ScenarioError with file, line or key path.

    A file may say `extends: PATH` (relative to itself): its keys are then laid over the
    base scenario's, mappings merged key by key, lists and values replaced. Bases may
    extend further bases; each must be a valid scenario itself. `name` is never inherited.
    An error in a base names the chain, `variant.yaml -> base.yaml: message`.
    """
    path = Path(path)
    return parse_scenario(_scenario_data((path,)), source=str(path))


def _scenario_data(chain: tuple[Path, ...]) -> dict[str, Any]:
    """The data of the last file of `chain` (the files that extend it before it), its bases
    merged beneath it, named after the file unless it names itself."""
    path, where = chain[-1], " -> ".join(str(link) for link in chain)
    if any(path.resolve() == earlier.resolve() for earlier in chain[:-1]):
        raise ScenarioError(f"{where}: extends forms a cycle")
    data = _read_mapping(path, where)
    if "extends" in data:
        reference = data.pop("extends")
        if not isinstance(reference, str):
            raise ScenarioError(
                f"{where}: extends: must be the path of a scenario file, relative to this one (got {reference!r})"
            )
        base = _scenario_data((*chain, Path(os.path.normpath(path.parent / reference))))
        del base["name"]
        data = _merged(base, data)
    data.setdefault("name", path.stem)
    if len(chain) > 1:  # a base is a scenario by itself; load_scenario validates the file it loads
        parse_scenario(data, source=where)
    return data


def _read_mapping(path: Path, where: str) -> dict[str, Any]:
    """The YAML mapping in one file (an empty file is an empty mapping); errors name `where`."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ScenarioError(f"{where}: cannot read scenario ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise ScenarioError(f"{where}: not UTF-8 text (byte {error.start})") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(error, "problem", None) or "malformed YAML"
        raise ScenarioError(f"{where}: malformed YAML{at}: {problem}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: {NOT_A_MAPPING}")
    return data


def _merged(base: dict[str, Any], top: dict[str, Any]) -> dict[str, Any]:
    """`top` laid over `base`: mappings in both merge key by key, anything else from `top` replaces."""
    merged = dict(base)
    for key, value in top.items():
        below = merged.get(key)
        merged[key] = _merged(below, value) if isinstance(below, dict) and isinstance(value, dict) else value
    return merged


def changed_settings(scenario: Scenario, base: Scenario) -> dict[str, Any]:
    """The dotted keys in which `scenario`'s resolved settings differ from `base`'s (a list
    counts as one value), mapped to `scenario`'s values; `name` aside."""

    def flat(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
        items: dict[str, Any] = {}
        for key, value in data.items():
            if isinstance(value, dict):
                items.update(flat(value, f"{prefix}{key}."))
            else:
                items[f"{prefix}{key}"] = value
        return items

    mine, theirs = flat(scenario.resolved()), flat(base.resolved())
    return {key: value for key, value in mine.items() if key != "name" and theirs.get(key, object()) != value}


def dump_scenario(scenario: Scenario) -> str:
    """The fully resolved scenario as YAML text, loadable again by load_scenario."""
    return yaml.safe_dump(scenario.resolved(), sort_keys=False)
