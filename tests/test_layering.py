"""The rooms' import rule (docs/architecture.md): a room imports only the rooms below it.

Every import statement of every module of the repository counts (both packages, tools/ and
tests/), those inside functions (or under `TYPE_CHECKING`) included, and no modules import each
other, directly or round a loop. The order of each package's rooms is the list below; a
package's top-level modules (its public names, evolution's commands) may import any room, and
tools/ and tests/ may import any module of either package. Only `learning` may import the
learning libraries (the rest reach them through it), but for the test modules of DIRECT, which
say why; and the world knows nothing of evolution.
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


#: The test modules that import a learning library themselves, and why.
DIRECT = {
    "tests.test_env": "Gymnasium's and PettingZoo's own API checkers (check_env, parallel_api_test) judge the envs",
    "tests.test_imitation": "cloning's test builds the PPO network it fits and reads its outputs with torch",
    "tests.test_policy": "a policy file is saved from a PPO model the test builds",
}
#: The folders of the repository's modules besides the packages'.
OTHERS = ("tools", "tests")


def modules() -> list[tuple[str, Path]]:
    """Every module of the repository: its dotted name and file."""
    found = []
    for folder in (*ROOMS, *OTHERS):
        for path in sorted((REPOSITORY / folder).rglob("*.py")):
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
        room = room_of(module)  # None: tools/ and tests/, which may import any room
        for name in sorted(imported(module, path)):
            top = name.split(".")[0]
            if top in CONFINED and not module.startswith(CONFINED[top]) and module not in DIRECT:
                wrong.append(f"{module} imports {name}: only {CONFINED[top]} may")
                continue
            target = room_of(name)
            if target is None or room is None:
                continue
            package, level = room
            target_package, target_level = target
            if package == "shepherd_pymunk" and target_package == "evolution":
                wrong.append(f"{module} imports {name}: the world knows nothing of evolution")
            elif target_package == package and target_level > level and name != package:
                wrong.append(f"{module} imports {name}: above its own room (a higher room or the top level)")
    return wrong


def cycles() -> list[list[str]]:
    """Every group of modules that import each other, directly or round a loop (sorted names)."""
    found = modules()
    known = {module for module, _ in found}
    edges = {module: imported(module, path) & known for module, path in found}
    reach: dict[str, set[str]] = {}
    for start in edges:
        seen, todo = set(), list(edges[start])
        while todo:
            module = todo.pop()
            if module not in seen:
                seen.add(module)
                todo.extend(edges[module])
        reach[start] = seen
    groups = {tuple(sorted(m for m in reach[a] if a in reach[m])) for a in edges if a in reach[a]}
    return sorted(list(group) for group in groups)


def test_every_room_imports_only_the_rooms_below_it() -> None:
    assert violations() == []


def test_the_rule_reads_every_module_of_the_repository() -> None:
    """Both packages, tools/ and tests/: every Python file the repository holds but none elsewhere."""
    read = {path for _, path in modules()}
    # Hidden folders (virtual environments, caches) and a build's copies are not the repository's.
    built = {REPOSITORY / "build", REPOSITORY / "dist"}
    hidden = [
        path
        for path in REPOSITORY.rglob("*.py")
        if any(part.startswith(".") for part in path.relative_to(REPOSITORY).parts) or built & set(path.parents)
    ]
    assert read == set(REPOSITORY.rglob("*.py")) - set(hidden)
    names = {name for name, _ in modules()}
    assert {"evolution.studies.future", "evolution.study", "tools.bench", "tests.test_layering"} <= names


def test_each_direct_import_of_a_learning_library_is_one_a_test_needs() -> None:
    """DIRECT names only test modules that do import a learning library (it cannot go stale)."""
    paths = dict(modules())
    for module in DIRECT:
        assert module.startswith("tests."), module
        names = imported(module, paths[module])
        assert any(name.split(".")[0] in CONFINED for name in names), f"{module} no longer imports one"


def test_no_modules_import_each_other() -> None:
    assert cycles() == []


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


@pytest.mark.parametrize(
    ("probe", "source", "expected"),
    [
        ("tools.probe", "import torch\n", "only shepherd_pymunk.learning may"),
        ("tests.test_probe", "from stable_baselines3 import PPO\n", "only shepherd_pymunk.learning may"),
        ("evolution.studies.probe", "from evolution import explain\n", "above its own room"),
        ("evolution.studies.probe", "from evolution.cli import run_command\n", "above its own room"),
        ("tools.probe", "from evolution.studies.future import study\nfrom evolution.cli import UserError\n", None),
        ("tests.test_probe", "from shepherd_pymunk.learning.env import HerdingEnv\n", None),
    ],
)
def test_tools_tests_and_studies_are_held_to_the_rule(
    probe: str, source: str, expected: str | None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """tools/ and tests/ may import any module of the packages but no learning library; a study
    may not import a command."""
    module = tmp_path / "probe.py"
    module.write_text(source, encoding="utf-8")
    original = modules
    monkeypatch.setattr(f"{__name__}.modules", lambda: [*original(), (probe, module)])
    found = [line for line in violations() if line.startswith(f"{probe} ")]
    assert found == [] if expected is None else found and all(expected in line for line in found)


def test_the_rule_catches_two_modules_of_one_room_importing_each_other(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    first, second = tmp_path / "first.py", tmp_path / "second.py"
    first.write_text("from . import second_probe\n", encoding="utf-8")
    second.write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .first_probe import X\n", encoding="utf-8"
    )
    original = modules
    probes = [("shepherd_pymunk.world.first_probe", first), ("shepherd_pymunk.world.second_probe", second)]
    monkeypatch.setattr(f"{__name__}.modules", lambda: [*original(), *probes])
    assert cycles() == [["shepherd_pymunk.world.first_probe", "shepherd_pymunk.world.second_probe"]]
