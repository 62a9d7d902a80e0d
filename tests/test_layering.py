"""The rooms' import rule (docs/architecture.md): a room imports only the rooms below it.

Every import statement of every module counts, those inside functions included. The order
of each package's rooms is the list below; a package's top-level modules (its public names,
evolution's commands) may import any room. Only `learning` may import the learning
libraries, and the world knows nothing of evolution.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parent.parent

#: Each package's rooms, lowest first.
ROOMS = {
    "shepherd_pymunk": (
        "inputs",
        "outputs",
        "scenario",
        "world",
        "controllers",
        "engines",
        "analysis",
        "pictures",
        "learning",
    ),
    "evolution": ("gp", "runs", "studies"),
}
#: Third-party packages only one room may import.
CONFINED = {
    "gymnasium": "shepherd_pymunk.learning",
    "pettingzoo": "shepherd_pymunk.learning",
    "stable_baselines3": "shepherd_pymunk.learning",
    "torch": "shepherd_pymunk.learning",
}


def modules() -> list[tuple[str, Path]]:
    """Every module of both packages: its dotted name and file."""
    found = []
    for package in ROOMS:
        for path in sorted((REPOSITORY / package).rglob("*.py")):
            parts = list(path.relative_to(REPOSITORY).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found.append((".".join(parts), path))
    return found


def imported(module: str, path: Path) -> set[str]:
    """The absolute names of the modules that `module` imports."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names.add(target)
            names.update(f"{target}.{alias.name}" for alias in node.names)  # `from . import ranges`
    return names


def room_of(name: str) -> tuple[str, int] | None:
    """The package and room index of a module name (index -1: the package's top level)."""
    parts = name.split(".")
    if parts[0] not in ROOMS:
        return None
    rooms = ROOMS[parts[0]]
    if len(parts) > 1 and parts[1] in rooms:
        return parts[0], rooms.index(parts[1])
    return parts[0], len(rooms)  # a top-level module: above every room


def violations() -> list[str]:
    """Every import that breaks the rule, as `module imports name`."""
    wrong = []
    for module, path in modules():
        package, level = room_of(module)  # type: ignore[misc]
        for name in sorted(imported(module, path)):
            top = name.split(".")[0]
            if top in CONFINED and not module.startswith(CONFINED[top]):
                wrong.append(f"{module} imports {name}: only {CONFINED[top]} may")
                continue
            target = room_of(name)
            if target is None:
                continue
            target_package, target_level = target
            if package == "shepherd_pymunk" and target_package == "evolution":
                wrong.append(f"{module} imports {name}: the world knows nothing of evolution")
            elif target_package == package and target_level > level and name != package:
                wrong.append(f"{module} imports {name}: above its own room (a higher room or the top level)")
    return wrong


def test_every_room_imports_only_the_rooms_below_it() -> None:
    assert violations() == []


def test_every_room_says_what_it_holds_and_may_import() -> None:
    for package, rooms in ROOMS.items():
        for room in rooms:
            docstring = ast.get_docstring(ast.parse((REPOSITORY / package / room / "__init__.py").read_text()))
            assert docstring and "import" in docstring.lower(), f"{package}/{room}/__init__.py"


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("from ..engines.simulate import run_episodes\n", "above its own room"),
        ("import gymnasium\n", "only shepherd_pymunk.learning may"),
        ("from evolution.gp.primitives import language\n", "knows nothing of evolution"),
        ("from .. import run_episodes\n", "above its own room"),
    ],
)
def test_the_rule_catches_each_kind_of_wrong_import(
    source: str, expected: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    module = tmp_path / "rules.py"
    module.write_text(source, encoding="utf-8")
    original = modules
    monkeypatch.setattr(f"{__name__}.modules", lambda: [*original(), ("shepherd_pymunk.world.rules_probe", module)])
    assert any(expected in line for line in violations() if line.startswith("shepherd_pymunk.world.rules_probe"))
