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


#: The pages whose tables hold measured numbers.
RESULT_PAGES = ["README.md", *sorted(f"docs/results/{p.name}" for p in (REPOSITORY / "docs" / "results").glob("*.md"))]
_RESTARTS = "the generations a run restarted at are in its logbook only; no committed file holds them"
_ORIGIN = (
    "where the readable dog came from (candidate, archive, pruned at a share) is in the run's folder only, "
    "and the tuning sweeps' sweep.json predate the readable dog's fitness"
)
#: The tables that keep a measured number by hand, by page and header row, each with why its
#: numbers can be neither read from committed data nor measured again in minutes.
HAND_WRITTEN = {
    (
        "docs/results/parity.md",
        "| world | kernel | pymunk, rests 0.79 from a fence (the default) | pymunk, 40 substeps only "
        "| pymunk, rests 0.39 | pymunk, rests 0.09 |",
    ): "the cause experiment: evaluations with pymunk's fence radii changed by hand, not a shipped study; "
    "its json is not committed",
    (
        "docs/results/parity.md",
        "| world | kernel, clamp 1 (2,000 episodes) | kernel, clamp 0.2 (2,000) | pymunk, clamp 0.2 (400) |",
    ): "an experiment on a code change that is not shipped (Strömbom's field clamp at 0.2)",
    (
        "docs/results/search.md",
        "| seed | best: fitness | best: size | readable dog: fitness | readable dog: size | its lines "
        "| where it came from | evolution's CPU s |",
    ): _ORIGIN + "; evolution's CPU seconds without the readable dog's choice are not committed",
    (
        "docs/results/search.md",
        "| seed | best: fitness | best: size (simplified) | readable dog: fitness | its size | its lines "
        "| where it came from | evolution's CPU s |",
    ): _ORIGIN + "; evolution's CPU seconds without the readable dog's choice are not committed",
    (
        "docs/results/search.md",
        "| search | seed 8: best | seed 8: readable dog | seed 9: best | seed 9: readable dog |",
    ): "the tuning readable dogs' fitness, size and lines are in no committed sweep.json",
    (
        "docs/results/search.md",
        "| seed | `search/one_dog_relative_features.yaml`'s best (shipped then) | best: fitness | best: size "
        "| readable dog: fitness | its size | its lines | where it came from | CPU s |",
    ): _ORIGIN,
    (
        "docs/results/search.md",
        "| tuning seed | the size limit alone: readable dog | with racing and restarts: best | its size (simplified) "
        "| readable dog: fitness | its size | its lines | restarts at | CPU s "
        "| `search/one_dog_race_restarts.yaml`'s best (shipped then) |",
    ): _RESTARTS,
    (
        "docs/results/search.md",
        "| seed | the size limit alone: readable dog | with racing and restarts: best | its size (simplified) "
        "| readable dog: fitness | its size | its lines | restarts at | CPU s "
        "| `search/one_dog_race_restarts.yaml`'s best (shipped then) |",
    ): _RESTARTS,
    (
        "docs/results/search.md",
        "| seed | before (`one_dog_relative_features.yaml`) "
        "| racing and restarts (`search/one_dog_race_restarts.yaml`, shipped then) | restarts at generation "
        "| best's size (simplified) | CPU s | CPU s until it beat Strömbom |",
    ): _RESTARTS,
    (
        "docs/results/search.md",
        "| seed | `search/one_dog_race_restarts.yaml` (population 250, shipped then) | population 200 "
        "| its restarts at | CPU s |",
    ): _RESTARTS,
    (
        "docs/results/search.md",
        "| seed | `search/three_dogs_relative_rank.yaml` (shipped then) | best: fitness | its size (simplified) "
        "| readable dog: fitness | its size | its lines | where it came from | beat Strömbom's 0.950 | CPU s |",
    ): _ORIGIN,
    (
        "docs/results/performance.md",
        "| the kernel's loop | simple-dog | evolved one-dog | Strömbom | evolved three-dog |",
    ): "the loops it compares were written for the measurement and are in no revision of the code",
}


def hand_written_tables(text: str) -> list[str]:
    """The header rows of the markdown tables outside generated blocks that hold a digit (a
    separator row does not count)."""
    headers, in_block, header, has_digit = [], False, None, False
    for line in [*text.splitlines(), ""]:
        in_block = (in_block or line.startswith("<!-- generated:")) and not line.startswith("<!-- end generated")
        if line.startswith("|") and not in_block:
            header = header or line
            has_digit = has_digit or (re.search(r"\d", line) is not None and not line.startswith("| ---"))
            continue
        if header and has_digit:
            headers.append(header)
        header, has_digit = None, False
    return headers


def test_a_table_outside_a_generated_block_is_found_only_with_a_digit() -> None:
    page = (
        "| a | b |\n| --- | --- |\n| x | 0.5 |\n\n"
        "<!-- generated: t -->\n| c |\n| --- |\n| 7 |\n<!-- end generated -->\n"
        "| words | only |\n| --- | --- |\n| yes | no |\n\n"
        "| seed 8 |\n| --- |\n| no |"
    )
    assert hand_written_tables(page) == ["| a | b |", "| seed 8 |"]


def test_no_measured_number_is_copied_into_a_table_by_hand() -> None:
    """Every table of the README and docs/results/ that holds a number is generated from the
    committed data (evolution/studies/tables.py), except the few listed with their reason; a
    listed table that is gone or generated now must leave the list."""
    found = {
        (page, header)
        for page in RESULT_PAGES
        for header in hand_written_tables((REPOSITORY / page).read_text(encoding="utf-8"))
    }
    assert sorted(found - set(HAND_WRITTEN)) == [], "generate these tables (evolution/studies/tables.py)"
    assert sorted(set(HAND_WRITTEN) - found) == [], "these tables are no longer hand-written: unlist them"
