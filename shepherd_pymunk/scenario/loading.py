"""Reading and writing scenario files: YAML with unique keys, `extends:` chains, and the
fully resolved form a run folder keeps."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from ..inputs.reading import SCENARIO, InputError, read_text
from .schema import NOT_A_MAPPING, Scenario, ScenarioError, parse_scenario

#: The deepest a scenario's YAML may nest: its own keys nest four deep.
MAX_YAML_DEPTH = 32
#: The most nodes a scenario's YAML may stand for, each alias counted as the nodes it
#: repeats: an alias bomb ("billion laughs") is refused while it is read, before it expands.
MAX_YAML_NODES = 100_000


class _ScenarioLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a mapping that repeats a key (YAML keeps the last
    silently), a key that is not a plain value, and YAML nested deeper than MAX_YAML_DEPTH
    or standing for more than MAX_YAML_NODES nodes."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0
        self._nodes: dict[int, int] = {}  # id(node) -> the nodes it stands for, its aliases expanded

    def compose_node(self, parent: yaml.Node | None, index: object) -> yaml.Node:
        mark = self.peek_event().start_mark
        if self._depth >= MAX_YAML_DEPTH:
            raise yaml.composer.ComposerError(None, None, f"nested more than {MAX_YAML_DEPTH} levels deep", mark)
        alias = self.check_event(yaml.AliasEvent)
        self._depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        if alias:
            if id(node) not in self._nodes:  # still being composed: the alias is inside its anchor
                raise yaml.composer.ComposerError(None, None, "an alias inside the node it names", mark)
            return node
        children = node.value if isinstance(node, yaml.SequenceNode) else ()
        if isinstance(node, yaml.MappingNode):
            children = [child for pair in node.value for child in pair]
        count = self._nodes[id(node)] = 1 + sum(self._nodes[id(child)] for child in children)
        if count > MAX_YAML_NODES:
            raise yaml.composer.ComposerError(
                None, None, f"more than {MAX_YAML_NODES:,} nodes with its aliases expanded", mark
            )
        return node

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen = set()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise yaml.constructor.ConstructorError(
                    None, None, "a key must be a plain value, not a list or mapping", key_node.start_mark
                )
            key = self.construct_object(key_node, deep=deep)
            # `coevolution:` alone would silently mean no coevolution (`extends:` says what it wants itself)
            if _is_empty(value_node) and key != "extends":
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    f"{key}: has no value; give one ({key}: {{}} for a section of defaults), null for none, "
                    "or leave the key out",
                    value_node.start_mark,
                )
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} appears twice in one mapping", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _is_empty(node: yaml.Node) -> bool:
    """Whether a mapping's value is left empty (`key:` and nothing after it), not `null`."""
    return isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:null" and node.value == ""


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
        text = read_text(path, SCENARIO, where)
    except InputError as error:
        raise ScenarioError(str(error)) from None
    try:
        data = yaml.load(text, Loader=_ScenarioLoader)
    except ValueError as error:  # a date out of range, or an integer of more digits than Python reads
        raise ScenarioError(f"{where}: malformed YAML: {str(error).split(';')[0]}") from None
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
