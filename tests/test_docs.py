"""The generated documentation is what tools/docs.py writes now: the command reference, the
scenario reference and docs/world.md's table of the paper's parameters cannot drift from the
parsers and the schema. And the hand-written pages' examples still fit the code."""

from __future__ import annotations

import importlib
import importlib.util
import re
from pathlib import Path

import pytest

from shepherd_pymunk.scenario import Scenario, load_scenario

REPOSITORY = Path(__file__).resolve().parent.parent


def _generator():
    spec = importlib.util.spec_from_file_location("tools_docs", REPOSITORY / "tools" / "docs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


docs = _generator()


@pytest.mark.parametrize("name", sorted(docs.generated_pages()))
def test_a_generated_page_is_up_to_date(name: str) -> None:
    expected = docs.generated_pages()[name]
    path = REPOSITORY / name
    actual = path.read_text(encoding="utf-8") if path.is_file() else ""
    assert actual == expected, f"{name} is stale: run `python tools/docs.py` and commit the result"


def test_the_check_mode_names_a_stale_page(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys) -> None:
    """`--check` writes nothing, names each stale file and exits 1; 0 when every file is current."""
    for name, text in docs.generated_pages().items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text, encoding="utf-8")
    monkeypatch.setattr(docs, "REPOSITORY", tmp_path)
    assert docs.main(["--check"]) == 0
    (tmp_path / "docs" / "commands.md").write_text("old\n", encoding="utf-8")
    capsys.readouterr()
    assert docs.main(["--check"]) == 1
    assert capsys.readouterr().out == "docs/commands.md: stale; run `python tools/docs.py`\n"
    assert (tmp_path / "docs" / "commands.md").read_text(encoding="utf-8") == "old\n"


def test_every_command_module_is_documented() -> None:
    """The list of commands is the evolution package's command modules, each with a build_parser,
    and every study of `python -m evolution.study`."""
    modules = {path.stem for path in (REPOSITORY / "evolution").glob("*.py")} - {"__init__", "cli", "console"}
    assert set(docs.COMMANDS) == modules
    studies = {f"study {name}" for name in importlib.import_module("evolution.study").STUDIES}
    assert set(docs.EXAMPLES) == modules | studies == set(docs.command_names())


@pytest.mark.parametrize("name", docs.command_names())
def test_a_command_example_parses_and_names_existing_files(name: str) -> None:
    arguments = docs.example_arguments(name)
    docs.parser_of(name).parse_args(arguments)
    for word in arguments:
        if word.startswith(("scenarios/", "docs/")):
            assert (REPOSITORY / word).exists(), word


def test_every_scenario_key_is_described() -> None:
    keys = {key for _, key, _ in docs.schema_keys()}
    assert "forces.F_a" in keys and "gp.population" in keys
    missing = keys - set(docs.DESCRIPTIONS)
    assert not missing, f"keys without a description in tools/docs.py: {sorted(missing)}"


def _world_parameter_rows() -> dict[str, str]:
    """docs/world.md's parameter table as `key -> default`, as written on the page."""
    text = (REPOSITORY / "docs" / "world.md").read_text(encoding="utf-8")
    block = text.split("<!-- generated: paper-parameters -->", 1)[1].split(docs.END_BLOCK, 1)[0]
    rows = {}
    for line in block.splitlines()[2:]:
        cells = [cell.strip() for cell in line.strip("|").split("|")]
        keys = re.findall(r"`([\w.]+)`", cells[1])
        defaults = [value.strip().strip("`") for value in cells[2].split(", ")] if len(keys) > 1 else [cells[2]]
        rows.update(zip(keys, defaults))
    return rows


def test_the_world_pages_defaults_are_the_schemas() -> None:
    """Beyond the staleness test: each default docs/world.md states is the schema's value."""
    resolved = Scenario().model_dump(mode="json")
    rows = _world_parameter_rows()
    assert len(rows) == sum(len(keys) for _, keys, _ in docs.PAPER_PARAMETERS)
    for key, written in rows.items():
        value = resolved
        for part in key.split("."):
            value = value[part]
        if value is None:
            continue  # a region left out: the page says which one in words
        assert written.strip("`") == docs.plain(value), key


def test_the_scenarios_pages_variant_example_is_a_shipped_file() -> None:
    """docs/scenarios.md shows the five-sheep variant as it is shipped."""
    text = (REPOSITORY / "docs" / "scenarios.md").read_text(encoding="utf-8")
    shipped = (REPOSITORY / "scenarios" / "adaptability" / "five_sheep.yaml").read_text(encoding="utf-8")
    assert f"```yaml\n{shipped}```" in text


def test_the_scenarios_pages_examples_are_valid(tmp_path: Path) -> None:
    """Every other ```yaml block of docs/scenarios.md is a valid scenario by itself."""
    text = (REPOSITORY / "docs" / "scenarios.md").read_text(encoding="utf-8")
    blocks = [block for block in re.findall(r"```yaml\n(.*?)```", text, flags=re.DOTALL) if "extends:" not in block]
    assert blocks
    for index, block in enumerate(blocks):
        path = tmp_path / f"example{index}.yaml"
        path.write_text(block, encoding="utf-8")
        load_scenario(path)
