"""The scenario schema: the paper's defaults, strict validation with `file: key.path: message`
errors for every class of bad input, YAML loading (with `extends`), dumping and overrides."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
import yaml
from helpers import MULTI_DOG, SCENARIOS

from evolution.cli import EXIT_USAGE, run_command
from evolution.evaluate import main as evaluate_main
from evolution.runs.rundir import SCENARIO, write_scenario
from shepherd_pymunk.scenario import (
    Scenario,
    ScenarioError,
    changed_settings,
    dump_scenario,
    load_scenario,
    parse_scenario,
)
from shepherd_pymunk.world.geometry import world_constants


def rejection(data: Any, source: str = "<scenario>") -> str:
    """The message of the ScenarioError that parsing `data` must raise (checked to be one line)."""
    with pytest.raises(ScenarioError) as caught:
        parse_scenario(data, source=source)
    message = str(caught.value)
    assert "\n" not in message, f"not one line: {message!r}"
    assert message.startswith(f"{source}: ")
    return message


def write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    """Write a scenario file into tmp_path and return its path."""
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


# --- the paper's parameters are the defaults (docs/world.md#parameters) ---


def test_defaults_are_the_papers_parameters() -> None:
    s = Scenario()
    forces = s.forces
    assert (forces.F_a, forces.F_r, forces.F_d, forces.F_f) == (0.1, 0.05, 5.0, 1.0)
    assert (forces.d_s, forces.d_d, forces.d_f) == (20.0, 30.0, 5.0)
    assert (s.sheep.v_max, s.dogs.v_max) == (1.0, 3.0)
    assert (s.simulation.dt, s.simulation.steps, s.simulation.fence_jitter) == (1.0, 500, 0.2)
    assert (s.sheep.count, s.dogs.count) == (20, 1)
    assert (s.field.width, s.field.height) == (100.0, 100.0)
    assert (s.pen.x, s.pen.y, s.pen.size) == (0.0, 0.0, 25.0)
    assert s.features == ["position", "nearest_free_sheep"]
    assert s.feature_names() == ["dog_x", "dog_y", "nfs_x", "nfs_y"]
    assert s.steering_distance == 10.0
    region = s.sheep_spawn  # right half of the field
    assert (region.x.low, region.x.high, region.y.low, region.y.high) == (50.0, 100.0, 0.0, 100.0)
    region = s.dog_spawn  # inside the pen
    assert (region.x.low, region.x.high, region.y.low, region.y.high) == (0.0, 25.0, 0.0, 25.0)


def test_gp_defaults_are_the_papers() -> None:
    gp = Scenario().gp
    assert (gp.population, gp.generations, gp.p_mutation) == (250, 220, 0.05)
    assert (gp.ramp_depth, gp.max_depth, gp.grow_leaf_probability) == (5, 10, 0.5)
    assert (gp.tournament_size, gp.elites, gp.constant_sigma) == (2, 1, 10.0)
    assert gp.functions == ["add", "sub", "mul", "div", "neg", "qif"]


def test_multi_dog_feature_names_in_spec_order() -> None:
    names = parse_scenario(MULTI_DOG).feature_names()
    assert names == [
        "dog_x",
        "dog_y",
        "other1_x",
        "other1_y",
        "other2_x",
        "other2_y",
        "nfs_x",
        "nfs_y",
        "com_x",
        "com_y",
        "steer_x",
        "steer_y",
    ]


# --- every class of bad input, each naming its key path ---

BAD = [
    # unknown keys, top-level and nested
    ({"sheeep": {}}, "sheeep: unknown key"),
    ({"sheep": {"speed": 2.0}}, "sheep.speed: unknown key"),
    ({"sheep": {"spawn": {"x": [50, 100], "y": [0, 100], "z": [0, 1]}}}, "sheep.spawn.z: unknown key"),
    ({"gp": {"populaton": 10}}, "gp.populaton: unknown key"),
    # wrong types
    ({"sheep": {"count": "20"}}, "sheep.count: must be a valid integer (got '20')"),
    ({"sheep": {"count": 2.5}}, "sheep.count: must be a valid integer"),
    ({"dogs": {"count": True}}, "dogs.count: must be a valid integer"),
    ({"forces": {"F_a": "strong"}}, "forces.F_a: must be a valid number (got 'strong')"),
    ({"sheep": 5}, "sheep: must be a valid dictionary"),
    ({"features": "position"}, "features: must be a valid list"),
    ({"features": ["position", "smell"]}, "features.1: must be"),
    ({"engine": "box2d"}, "engine: must be 'kernel' or 'pymunk' (got 'box2d')"),
    ({"sheep": {"spawn": {"x": [50], "y": [0, 100]}}}, "sheep.spawn.x: must be a pair [low, high]"),
    ({"name": "two words"}, "name: "),
    # out of range
    ({"sheep": {"count": 0}}, "sheep.count: must be >= 1"),
    ({"dogs": {"count": 0}}, "dogs.count: must be >= 1"),
    ({"dogs": {"count": 17}}, "dogs.count: must be <= 16"),
    ({"simulation": {"steps": 0}}, "simulation.steps: must be > 0"),
    ({"simulation": {"steps": -5}}, "simulation.steps: must be > 0"),
    ({"simulation": {"dt": 0.0}}, "simulation.dt: must be > 0"),
    ({"forces": {"F_r": -0.05}}, "forces.F_r: must be >= 0"),
    ({"forces": {"d_s": 0}}, "forces.d_s: must be > 0"),
    ({"forces": {"F_d": float("nan")}}, "forces.F_d: must be a finite number"),
    ({"sheep": {"v_max": float("inf")}}, "sheep.v_max: must be a finite number"),
    ({"field": {"width": -100}}, "field.width: must be > 0"),
    ({"pen": {"x": -1}}, "pen.x: must be >= 0"),
    ({"seed": -1}, "seed: must be >= 0"),
    ({"episodes": 0}, "episodes: must be >= 1"),
    ({"gp": {"p_mutation": 1.5}}, "gp.p_mutation: must be <= 1"),
    ({"steering_distance": -1.0}, "steering_distance: must be >= 0"),
    # impossible combinations
    ({"pen": {"x": 80.0}}, "pen: must lie inside the field"),
    ({"field": {"width": 20.0}}, "pen: must lie inside the field"),
    ({"pen": {"size": 120.0}}, "pen: must lie inside the field"),
    ({"pen": {"size": 100.0}}, "pen.entrance: the pen's bottom side lies on the field's fence"),
    ({"pen": {"y": 75.0}}, "pen.entrance: the pen's bottom side lies on the field's fence"),
    ({"sheep": {"spawn": {"x": [50, 120], "y": [0, 100]}}}, "sheep.spawn: must lie inside the field"),
    ({"dogs": {"spawn": {"x": [0, 10], "y": [-5, 10]}}}, "dogs.spawn: must lie inside the field"),
    ({"sheep": {"spawn": {"x": [10, 100], "y": [0, 100]}}}, "sheep.spawn: sheep must not spawn inside the pen"),
    ({"sheep": {"spawn": {"x": [60, 50], "y": [0, 100]}}}, "sheep.spawn.x: high must be >= low"),
    ({"features": ["position", "other_dogs"]}, "features: other_dogs needs at least 2 dogs"),
    ({"features": []}, "features: must list at least one"),
    ({"features": ["position", "position"]}, "features: must not repeat"),
    ({"gp": {"ramp_depth": 11}}, "gp.ramp_depth: must be <= max_depth"),
    # The smallest full trees, by hand: neg chains, 1 + 2 * 5 = 11 nodes at ramp_depth 5;
    # with binary functions only, 1 + 2 * (1 + 2 * 3) = 15 at ramp_depth 3.
    ({"gp": {"max_size": 10}}, "gp.max_size: must be >= 11, the smallest full tree of ramp_depth 5"),
    ({"gp": {"max_size": 14, "ramp_depth": 3, "functions": ["add", "qif"]}}, "gp.max_size: must be >= 15"),
    ({"gp": {"max_size": 2}}, "gp.max_size: must be >= 3"),
    ({"gp": {"functions": []}}, "gp.functions: must name at least one function"),
    ({"gp": {"functions": ["add", "add"]}}, "gp.functions: must not repeat"),
    ({"gp": {"population": 4, "elites": 4}}, "gp.elites: must be < population"),
    ({"gp": {"population": 4, "tournament_size": 5}}, "gp.tournament_size: must be <= the population of an island"),
    ({"parallel": {"backend": "dask"}}, "parallel.address: required when backend is dask"),
    ({"simulation": {"fence_jitter": 20.0}}, "simulation.fence_jitter: must be smaller"),
]


@pytest.mark.parametrize(
    ("data", "expected"), BAD, ids=[expected.split(":")[0] + "-" + str(i) for i, (_, expected) in enumerate(BAD)]
)
def test_bad_input_names_its_key_path(data: dict, expected: str) -> None:
    message = rejection(data)
    assert message.startswith(f"<scenario>: {expected}"), message


@pytest.mark.parametrize("document", [[1, 2], "hello", 42])
def test_non_mapping_document(document: Any) -> None:
    assert "must be a mapping" in rejection(document)


def test_valid_combinations_pass() -> None:
    s = parse_scenario(
        {
            "dogs": {"count": 3},
            "features": ["position", "other_dogs"],
            "parallel": {"backend": "dask", "address": "tcp://localhost:8786"},
            "gp": {"ramp_depth": 10, "max_depth": 10},
            "sheep": {"spawn": {"x": [0, 100], "y": [50, 100]}},
        }
    )
    assert s.dogs.count == 3 and s.parallel.address == "tcp://localhost:8786"
    assert s.sheep_spawn.y.low == 50.0


# --- files ---


@pytest.mark.parametrize(
    ("content", "line"),
    [
        ("seed: 1\nsheep:\n count: 2\n  v_max: 3\n", 4),  # mapping values not allowed here
        ("seed: 1\nname: ok\nsheep: [1, 2\n", 4),  # unclosed flow sequence, found at the end
        ("seed: 1\n\tname: x\n", 2),  # a tab where indentation is expected
    ],
)
def test_malformed_yaml_gives_the_line(tmp_path: Path, content: str, line: int) -> None:
    path = write(tmp_path, "bad.yaml", content)
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: malformed YAML at line {line}"), message
    assert "\n" not in message


def test_file_errors_name_file_and_key(tmp_path: Path) -> None:
    path = write(tmp_path, "one.yaml", "seed: 3\nsheep:\n  count: 0\n")
    with pytest.raises(ScenarioError, match=re.escape(f"{path}: sheep.count: must be >= 1")):
        load_scenario(path)


@pytest.mark.parametrize("content", ["- 1\n- 2\n", "just a string\n"])
def test_non_mapping_file(tmp_path: Path, content: str) -> None:
    path = write(tmp_path, "list.yaml", content)
    with pytest.raises(ScenarioError, match=re.escape(f"{path}: the scenario must be a mapping")):
        load_scenario(path)


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere.yaml"
    with pytest.raises(ScenarioError, match=re.escape(f"{path}: cannot read scenario")):
        load_scenario(path)


def test_non_utf8_file_is_a_scenario_error(tmp_path: Path) -> None:
    """Bad bytes are bad input like any other: a ScenarioError naming the file, not a crash."""
    path = write(tmp_path, "latin1.yaml", "name: caf\xe9\n".encode("latin-1"))
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value).startswith(f"{path}: ")
    assert "\n" not in str(caught.value)


def test_name_defaults_to_the_file_stem(tmp_path: Path) -> None:
    assert load_scenario(write(tmp_path, "my-run.yaml", "seed: 3\n")).name == "my-run"
    assert load_scenario(write(tmp_path, "other.yaml", "name: given\n")).name == "given"


# --- dump, load, overrides ---

ROUND_TRIP = [
    {},
    {**MULTI_DOG, "seed": 12345, "steering_distance": 7.5, "forces": {"d_d": 15.0, "F_a": 0.125}},
    {
        "sheep": {"count": 100, "v_max": 3.0, "spawn": {"x": [0, 100], "y": [50, 100]}},
        "pen": {"x": 10.0, "y": 5.0, "size": 20.0},
        "gp": {"functions": ["add", "sub", "mul", "qif"]},
        "parallel": {"backend": "dask", "address": "tcp://10.0.0.1:8786"},
    },
    {"sheep": {"spawn": {"x": [0, 100], "y": [50, 100]}}, "dogs": {"spawn": {"x": [0, 10], "y": [0, 10]}}},
]


@pytest.mark.parametrize("data", ROUND_TRIP, ids=["defaults", "multi-dog", "custom", "explicit-spawns"])
def test_dump_round_trips_to_an_equal_scenario(tmp_path: Path, data: dict) -> None:
    scenario = parse_scenario(data)
    path = write(tmp_path, "dumped.yaml", dump_scenario(scenario))
    loaded = load_scenario(path)
    assert loaded.resolved() == scenario.resolved()
    assert (world_constants(loaded) == world_constants(scenario)).all()
    # Defaults written out (the spawn regions) come back explicit: equal in every setting,
    # and equal as models once the original's defaults are written out the same way.
    assert loaded == parse_scenario(scenario.resolved())


def test_with_overrides_changes_and_revalidates() -> None:
    base = Scenario()
    changed = base.with_overrides(**{"sheep.count": 5, "forces.d_s": 5.0, "seed": 9})
    assert (changed.sheep.count, changed.forces.d_s, changed.seed) == (5, 5.0, 9)
    assert (base.sheep.count, base.forces.d_s, base.seed) == (20, 20.0, 0)  # the original is untouched
    assert changed.forces.d_d == base.forces.d_d


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({"sheep.count": 0}, "<overrides>: sheep.count: must be >= 1"),
        ({"sheep.speed": 1.0}, "<overrides>: sheep.speed: unknown key"),
        ({"features": ["position", "other_dogs"]}, "<overrides>: features: other_dogs needs at least 2 dogs"),
        ({"gp.ramp_depth": 12}, "<overrides>: gp.ramp_depth: must be <= max_depth"),
        ({"pen.x": 90.0}, "<overrides>: pen: must lie inside the field"),
        # a dotted key through a plain value is a bad key, not a crash
        ({"sheep.count.low": 1}, "<overrides>: sheep.count"),
        ({"seed.value": 1}, "<overrides>: seed"),
    ],
)
def test_with_overrides_rejects_bad_values(changes: dict, expected: str) -> None:
    with pytest.raises(ScenarioError) as caught:
        Scenario().with_overrides(**changes)
    assert str(caught.value).startswith(expected), str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_repeated_key_is_refused_with_its_line(tmp_path: Path) -> None:
    path = write(tmp_path, "twice.yaml", "seed: 1\nforces:\n  d_s: 5\n  d_s: 6\n")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value) == f"{path}: malformed YAML at line 4, column 3: key 'd_s' appears twice in one mapping"


def test_an_empty_file_is_named_after_the_file(tmp_path: Path) -> None:
    assert load_scenario(write(tmp_path, "empty.yaml", "")).name == "empty"


# --- extends ---


def test_extends_lays_the_file_over_its_base(tmp_path: Path) -> None:
    """Mappings merge key by key (gp.generations survives a change of gp.functions), a list
    replaces, and the name is the file's own."""
    write(
        tmp_path,
        "base.yaml",
        "name: base\nseed: 4\nfeatures: [position, centre_of_mass]\ngp:\n  generations: 7\n  population: 30\n",
    )
    variant = load_scenario(
        write(tmp_path, "variant.yaml", "extends: base.yaml\nfeatures: [position]\ngp:\n  functions: [add, qif]\n")
    )
    assert (variant.name, variant.seed, variant.features) == ("variant", 4, ["position"])
    assert (variant.gp.functions, variant.gp.generations, variant.gp.population) == (["add", "qif"], 7, 30)


def test_extends_chains_of_two_levels(tmp_path: Path) -> None:
    write(tmp_path, "world.yaml", "name: world\nseed: 1\nsheep:\n  count: 8\n  v_max: 2.0\n")
    (tmp_path / "studies").mkdir()
    write(tmp_path, "studies/base.yaml", "extends: ../world.yaml\nsheep:\n  count: 9\n")
    variant = load_scenario(
        write(tmp_path, "studies/fast.yaml", "extends: base.yaml\nname: quick\nsheep:\n  v_max: 4.0\n")
    )
    assert (variant.name, variant.seed, variant.sheep.count, variant.sheep.v_max) == ("quick", 1, 9, 4.0)
    assert load_scenario(tmp_path / "studies" / "base.yaml").name == "base"  # not the world's name


def test_a_run_directory_stores_the_resolved_variant(tmp_path: Path) -> None:
    variant = load_scenario(SCENARIOS / "adaptability" / "five_sheep.yaml")
    write_scenario(tmp_path, variant)
    stored = yaml.safe_load((tmp_path / SCENARIO).read_text(encoding="utf-8"))
    assert "extends" not in stored and stored == variant.resolved()
    assert load_scenario(tmp_path / SCENARIO).resolved() == variant.resolved()


@pytest.mark.parametrize("data", [{"extends": "one_dog.yaml"}, {"extends": None, "seed": 1}])
def test_extends_is_only_for_files(data: dict) -> None:
    assert rejection(data).startswith("<scenario>: extends: only allowed in a scenario file")
    with pytest.raises(ScenarioError, match=r"^<overrides>: extends: only allowed in a scenario file"):
        Scenario().with_overrides(extends="one_dog.yaml")


#: (files by stem, the error loading a.yaml gives; {stem} stands for the file's path)
EXTENDS_ERRORS = {
    "missing base": ({"a": "extends: b.yaml\n"}, "{a} -> {b}: cannot read scenario (No such file or directory)"),
    "missing base of a base": (
        {"a": "extends: b.yaml\n", "b": "extends: c.yaml\n"},
        "{a} -> {b} -> {c}: cannot read scenario (No such file or directory)",
    ),
    "cycle": (
        {"a": "extends: b.yaml\n", "b": "seed: 1\nextends: a.yaml\n"},
        "{a} -> {b} -> {a}: extends forms a cycle",
    ),
    "extends itself": ({"a": "extends: ./a.yaml\n"}, "{a} -> {a}: extends forms a cycle"),
    "malformed base": (
        {"a": "extends: b.yaml\n", "b": "seed: 1\nsheep: [1, 2\n"},
        "{a} -> {b}: malformed YAML at line 3",
    ),
    "base not a mapping": (
        {"a": "extends: b.yaml\n", "b": "- 1\n- 2\n"},
        "{a} -> {b}: the scenario must be a mapping of keys to values",
    ),
    "base with a bad key": ({"a": "extends: b.yaml\n", "b": "sheeep: {}\n"}, "{a} -> {b}: sheeep: unknown key"),
    "base with a bad value": (
        {"a": "extends: b.yaml\nsheep:\n  count: 5\n", "b": "sheep:\n  count: 0\n"},
        "{a} -> {b}: sheep.count: must be >= 1",
    ),
    "extends a list": (
        {"a": "extends: [b.yaml]\n", "b": ""},
        "{a}: extends: must be the path of a scenario file, relative to this one (got ['b.yaml'])",
    ),
    "extends nothing": ({"a": "extends:\n"}, "{a}: extends: must be the path of a scenario file"),
    "merged key unknown": (
        {"a": "extends: b.yaml\nsheep:\n  speed: 2\n", "b": "seed: 1\n"},
        "{a}: sheep.speed: unknown key",
    ),
    "merged world impossible": (
        {"a": "extends: b.yaml\ndogs:\n  count: 1\n", "b": "dogs:\n  count: 2\nfeatures: [position, other_dogs]\n"},
        "{a}: features: other_dogs needs at least 2 dogs",
    ),
}


def extends_error(tmp_path: Path, case: str) -> tuple[Path, str]:
    """Write one EXTENDS_ERRORS case into tmp_path: the file to load and the error's start."""
    files, expected = EXTENDS_ERRORS[case]
    for stem, content in files.items():
        write(tmp_path, f"{stem}.yaml", content)
    return tmp_path / "a.yaml", expected.format(**{stem: tmp_path / f"{stem}.yaml" for stem in "abc"})


@pytest.mark.parametrize("case", EXTENDS_ERRORS)
def test_extends_errors_are_one_line_naming_the_chain(tmp_path: Path, case: str) -> None:
    path, expected = extends_error(tmp_path, case)
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    message = str(caught.value)
    assert message.startswith(expected) and "\n" not in message, message


@pytest.mark.parametrize("case", EXTENDS_ERRORS)
def test_extends_errors_end_a_command_with_status_2(
    tmp_path: Path, case: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path, expected = extends_error(tmp_path, case)
    with pytest.raises(SystemExit) as caught:
        run_command(evaluate_main, [str(path), "--controller", "simple-dog", "--episodes", "1"])
    assert caught.value.code == EXIT_USAGE
    err = capsys.readouterr().err
    assert err.startswith(f"error: {expected}") and err.count("\n") == 1, err


# --- the shipped scenarios ---

SHIPPED_VARIANTS = sorted(
    path for path in SCENARIOS.rglob("*.yaml") if "extends" in yaml.safe_load(path.read_text(encoding="utf-8"))
)
_CHANGES = re.compile(r"^# changes: (.+)$", re.MULTILINE)


@pytest.mark.parametrize("path", sorted(SCENARIOS.rglob("*.yaml")), ids=lambda p: str(p.relative_to(SCENARIOS)))
def test_every_shipped_scenario_is_valid(path: Path) -> None:
    assert load_scenario(path).name


@pytest.mark.parametrize("path", SHIPPED_VARIANTS, ids=lambda p: str(p.relative_to(SCENARIOS)))
def test_each_variant_changes_what_its_comment_lists(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    listed = _CHANGES.findall(text)
    assert len(listed) == 1, f"{path}: needs one '# changes: a.b, c' line"
    base = load_scenario(path.parent / yaml.safe_load(text)["extends"])
    changed = set(changed_settings(load_scenario(path), base))
    assert changed == {key.strip() for key in listed[0].split(",")}


def test_the_four_function_variant_keeps_the_rest_of_its_base() -> None:
    variant = load_scenario(SCENARIOS / "four_functions" / "three_dogs.yaml")
    assert variant.gp.functions == ["add", "sub", "mul", "qif"]
    assert (variant.gp.generations, variant.dogs.count) == (100, 3)  # three_dogs.yaml's, not the defaults
