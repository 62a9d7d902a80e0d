"""What CI installs: constraints.txt pins every package the test extra needs, within the
ranges pyproject.toml allows, and Dask stays out of the core dependencies; and the console
scripts pyproject.toml declares run the commands."""

from __future__ import annotations

import importlib
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

REPOSITORY = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((REPOSITORY / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def pins() -> dict[str, str]:
    """constraints.txt as {canonical name: version}."""
    lines = (REPOSITORY / "constraints.txt").read_text(encoding="utf-8").splitlines()
    pairs = (line.split("==") for line in lines if line.strip() and not line.startswith("#"))
    return {canonicalize_name(name): version.strip() for name, version in pairs}


def test_the_test_extra_is_pinned_within_its_ranges() -> None:
    """Every requirement of the core and of the test extra (its extras followed) is pinned within its range."""
    pinned, seen, todo = pins(), set(), [*PROJECT["dependencies"], *PROJECT["optional-dependencies"]["test"]]
    while todo:
        requirement = Requirement(todo.pop())
        name = canonicalize_name(requirement.name)
        if name == canonicalize_name(PROJECT["name"]):
            todo += [text for own in requirement.extras for text in PROJECT["optional-dependencies"][own]]
            continue
        seen.add(name)
        assert name in pinned, f"constraints.txt does not pin {name}: regenerate it with tools/lock.sh"
        assert requirement.specifier.contains(pinned[name]), f"{name}=={pinned[name]} is outside {requirement}"
    assert {"dask", "ruff", "pytest", "gymnasium"} <= seen


def test_dask_is_the_cluster_extra() -> None:
    assert not any(Requirement(text).name == "dask" for text in PROJECT["dependencies"])
    assert [Requirement(text).name for text in PROJECT["optional-dependencies"]["cluster"]] == ["dask"]


def test_every_command_is_a_console_script_that_runs_it(monkeypatch: pytest.MonkeyPatch, capsys) -> None:
    """Each of [project.scripts] resolves to a function that runs its command (`--help` shows the
    command's own usage and exits 0), and every command module has one."""
    scripts = PROJECT["scripts"]
    commands = {path.stem for path in (REPOSITORY / "evolution").glob("*.py")} - {"__init__", "cli", "console"}
    assert {f"shepherd-{name.replace('_', '-')}" for name in commands} == set(scripts)
    for name, target in scripts.items():
        module, _, function = target.partition(":")
        script = getattr(importlib.import_module(module), function)
        command = name.removeprefix("shepherd-").replace("-", "_")
        monkeypatch.setattr(sys, "argv", [name, "--help"])
        with pytest.raises(SystemExit) as stopped:
            script()
        assert stopped.value.code == 0
        assert capsys.readouterr().out.startswith(f"usage: python -m evolution.{command} "), name
