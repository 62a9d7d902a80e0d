"""Bad input files and numbers, as a new user gives them (issue 35): every input file read by
one reader (shepherd_pymunk/inputs), YAML that explodes, programs nested too deep, counts
without a bound, searches that cannot draw their trees, and the smaller ones. Each ends in
one line naming what and where, exit status 2 from a command, and nothing allocated or
read beyond its limit."""

from __future__ import annotations

import math
import os
import random
import types
import typing
from pathlib import Path
from typing import Any

import pytest
import yaml
from helpers import SCENARIOS, TINY, write_scenario
from hypothesis import example, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel

from evolution import evaluate, explain, render, replay, run, sweep
from evolution.cli import USER_ERRORS, checked_seed, run_command
from evolution.gp.operators import full_tree, initial_population
from evolution.gp.primitives import language
from shepherd_pymunk.analysis.expression import Forest
from shepherd_pymunk.analysis.readable import decision_tree
from shepherd_pymunk.analysis.readable import render as render_tree
from shepherd_pymunk.analysis.simplify import simplify
from shepherd_pymunk.controllers.loading import load_controller, load_sheep
from shepherd_pymunk.controllers.loading import program_from_text as load_controller_text
from shepherd_pymunk.controllers.program import MAX_PROGRAM_DEPTH, ProgramError
from shepherd_pymunk.inputs.reading import PROGRAM, SCENARIO, InputError, read_text
from shepherd_pymunk.scenario import trees
from shepherd_pymunk.scenario.loading import MAX_YAML_DEPTH, MAX_YAML_NODES, load_scenario
from shepherd_pymunk.scenario.schema import MAX_VALUES, SEED_LIMIT, Scenario, ScenarioError, int_bounds, parse_scenario

ONE_DOG = SCENARIOS / "one_dog.yaml"


def one_line(error: Exception) -> str:
    """The error's message, checked to be one line."""
    message = str(error)
    assert "\n" not in message
    return message


def command_status(main: Any, argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """A command's exit status and its stderr, run as `python -m` runs it; stderr is one line."""
    with pytest.raises(SystemExit) as exit_:
        run_command(main, argv)
    error = capsys.readouterr().err
    assert len(error.splitlines()) <= 1, error
    return exit_.value.code, error


# -- One reader for every input file (class 5; files without a limit, class 8) ----------------

#: Bytes that are not text: not UTF-8, or holding a NUL character.
NOT_TEXT = st.one_of(
    st.tuples(
        st.binary(max_size=40), st.sampled_from([b"\xff", b"\xc3(", b"\x80", b"\xed\xa0\x80"]), st.binary(max_size=40)
    ),
    st.tuples(st.text(max_size=40).map(str.encode), st.just(b"\0"), st.text(max_size=40).map(str.encode)),
).map(b"".join)


@settings(max_examples=40, deadline=None)
@given(data=NOT_TEXT)
def test_every_input_file_that_is_not_text_is_refused_in_one_line_naming_it(data: bytes, tmp_path_factory) -> None:
    folder = tmp_path_factory.mktemp("binary")
    path = folder / "input.txt"
    path.write_bytes(data)
    scenario = Scenario()
    base = folder / "variant.yaml"
    base.write_text(f"extends: {path.name}\n", encoding="utf-8")
    for read, refused in (
        (lambda: load_controller(str(path), scenario), ProgramError),
        (lambda: load_sheep(str(path), Scenario()), ProgramError),
        (lambda: load_scenario(path), ScenarioError),
        (lambda: load_scenario(base), ScenarioError),
    ):
        with pytest.raises(refused) as error:
            read()
        assert str(path) in one_line(error.value) and "text" in str(error.value)


def test_a_folder_a_missing_file_a_device_and_a_pipe_are_refused_without_reading_them(tmp_path: Path) -> None:
    pipe = tmp_path / "pipe"
    os.mkfifo(pipe)  # nobody writes to it: opening it to read would wait for ever
    cases = {
        str(tmp_path): "a folder, not a file",
        str(tmp_path / "missing.txt"): "No such file or directory",
        "/dev/zero": "not a regular file",
        str(pipe): "not a regular file",
    }
    for path, reason in cases.items():
        for read in (
            lambda: load_controller(path, Scenario()),
            lambda: load_sheep(path, Scenario()),
            lambda: load_scenario(path),
        ):
            with pytest.raises((ProgramError, ScenarioError)) as error:
                read()
            assert one_line(error.value).startswith(f"{path}: cannot read") and reason in str(error.value)


@pytest.mark.parametrize("kind", [PROGRAM, SCENARIO])
def test_a_file_one_byte_over_its_limit_is_refused_and_one_at_it_is_read(kind, tmp_path: Path) -> None:
    over = tmp_path / "over.txt"
    with open(over, "wb") as handle:  # sparse: no disk needed for its bytes
        handle.truncate(kind.limit + 1)
    with pytest.raises(InputError, match=f"larger than {kind.limit:,} bytes, the limit of a {kind.name} file"):
        read_text(over, kind)
    at = tmp_path / "at.txt"
    at.write_bytes(b"#" + b"x" * (kind.limit - 2) + b"\n")
    assert len(read_text(at, kind)) == kind.limit


def test_commands_refuse_an_unreadable_input_with_exit_2_and_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    binary = tmp_path / "best.txt"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\0\0")
    for argv in (
        [str(ONE_DOG), "--controller", str(binary), "--episodes", "2"],
        [str(ONE_DOG), "--controller", "simple-dog", "--sheep", "/dev/zero", "--episodes", "2"],
        ["/dev/zero", "--controller", "simple-dog", "--episodes", "2"],
        [str(tmp_path), "--controller", "simple-dog", "--episodes", "2"],
    ):
        status, error = command_status(evaluate.main, argv, capsys)
        assert status == 2 and error.startswith("error: ") and ("text" in error or "cannot read" in error)


# -- YAML that explodes (class 7) ---------------------------------------------------------------


def billion_laughs(levels: int, width: int, key: str = "name") -> str:
    """An alias bomb: each level a list of `width` aliases of the one before, under `key`."""
    lines = [f"a0: &a0 [{', '.join(['lol'] * width)}]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]" for i in range(1, levels)]
    return "\n".join([*lines, f"{key}: *a{levels - 1}", ""])


@pytest.mark.parametrize("key", ["name", "seed", "gp"])
def test_a_billion_laughs_is_refused_while_it_is_read_without_expanding_it(key: str, tmp_path: Path) -> None:
    path = tmp_path / "bomb.yaml"
    path.write_text(billion_laughs(9, 9, key), encoding="utf-8")  # 9^9 = 387 million strings
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    message = one_line(error.value)
    assert f"more than {MAX_YAML_NODES:,} nodes with its aliases expanded" in message and len(message) < 200


@settings(max_examples=30, deadline=None)
@given(width=st.integers(2, 12), levels=st.integers(1, 12))
@example(width=8, levels=5)  # 80,253 nodes: read (and then refused for its name)
@example(width=6, levels=6)  # 123,177 nodes: refused as it is read
def test_aliases_are_refused_exactly_when_they_stand_for_too_many_nodes(
    width: int, levels: int, tmp_path_factory
) -> None:
    path = tmp_path_factory.mktemp("aliases") / "aliases.yaml"
    path.write_text(billion_laughs(levels, width), encoding="utf-8")
    # The nodes: the top mapping, its levels + 1 keys, each level's list (1 + width + width^2 + ...
    # with its aliases expanded), and the last list once more under `name`.
    expanded = [sum(width**j for j in range(i + 2)) for i in range(levels)]
    nodes = 1 + (levels + 1) + sum(expanded) + expanded[-1]
    with pytest.raises(ScenarioError) as error:  # refused either way: `name` must be a string
        load_scenario(path)
    assert ("nodes with its aliases expanded" in str(error.value)) == (nodes > MAX_YAML_NODES)


@settings(max_examples=30, deadline=None)
@given(depth=st.integers(1, 3000), brackets=st.lists(st.sampled_from(["[", "{a: "]), min_size=1, max_size=3))
def test_nested_flow_collections_are_refused_beyond_the_depth_limit(
    depth: int, brackets: list[str], tmp_path_factory
) -> None:
    opening = [brackets[i % len(brackets)] for i in range(depth)]
    closing = ["]" if bracket == "[" else "}" for bracket in reversed(opening)]
    path = tmp_path_factory.mktemp("deep") / "deep.yaml"
    path.write_text(f"seed: {''.join(opening)}1{''.join(closing)}\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as error:  # refused either way: a seed is an integer
        load_scenario(path)
    nested = f"nested more than {MAX_YAML_DEPTH} levels deep" in one_line(error.value)
    assert nested == (depth + 2 > MAX_YAML_DEPTH)  # the top mapping and the scalar inside are levels too


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("? [a, b]\n: 1\n", "a key must be a plain value"),
        ("{[1]: 2}\n", "a key must be a plain value"),
        ("{{seed: 1}: 2}\n", "a key must be a plain value"),
        ("seed: &a [*a]\n", "an alias inside the node it names"),
        (f"seed: {'9' * 5000}\n", "malformed YAML: Exceeds the limit (4300 digits)"),
        ("seed: 2026-13-45\n", "malformed YAML: month must be in 1..12"),
    ],
)
def test_complex_keys_recursive_aliases_and_unreadable_values_are_refused_in_one_line(
    text: str, message: str, tmp_path: Path
) -> None:
    path = tmp_path / "odd.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    assert one_line(error.value).startswith(f"{path}: ") and message in str(error.value)


# -- Deep programs (class 6) --------------------------------------------------------------------


def nested(depth: int, shape: str) -> str:
    """A dog's program whose functions nest `depth` deep (`pair` the first level)."""
    inner = depth - 1
    opening, leaf, closing = {
        "neg": ("neg(", "dog_x", ")"),
        "add": ("add(dog_x, ", "1.5", ")"),
        "sub": ("sub(", "dog_x", ", 1.5)"),
        "mul": ("mul(nfs_y, ", "dog_x", ")"),
        "qif then": ("qif(dog_x, nfs_x, ", "dog_y", ", 1.0)"),
        "qif condition": ("qif(", "dog_x", ", nfs_x, 1.0, 2.0)"),
    }[shape]
    return f"pair({opening * inner}{leaf}{closing * inner}, 0.0)"


SHAPES = ["neg", "add", "sub", "mul", "qif then", "qif condition"]


#: What the simplifier makes of two of the shapes, by hand: 199 negations are one, and a qif
#: in the branch of the same comparison takes that branch.
SIMPLIFIED = {"neg": "pair(neg(dog_x), 0.0)", "qif then": "pair(qif(dog_x, nfs_x, dog_y, 1.0), 0.0)"}


@pytest.mark.parametrize("shape", SHAPES)
def test_every_program_a_command_accepts_is_simplified_and_made_readable(shape: str) -> None:
    scenario = Scenario()
    text = nested(MAX_PROGRAM_DEPTH, shape)
    result = simplify(text, scenario)
    assert result.size_before == len(load_controller_text(text, scenario))
    assert result.text == SIMPLIFIED.get(shape, result.text)
    forest = Forest()
    assert render_tree(decision_tree(forest.parse(result.text, scenario), forest, scenario))


@pytest.mark.parametrize("depth", [MAX_PROGRAM_DEPTH + 1, 300, 3000])
def test_a_program_deeper_than_the_limit_is_refused_as_it_is_read(depth: int, tmp_path: Path) -> None:
    path = tmp_path / "deep.txt"
    path.write_text(nested(depth, "qif then"), encoding="utf-8")
    sheep = tmp_path / "deep_sheep.txt"
    sheep.write_text(nested(depth, "neg").replace("dog_x", "own_x"), encoding="utf-8")
    for read in (lambda: load_controller(str(path), Scenario()), lambda: load_sheep(str(sheep), Scenario())):
        with pytest.raises(ProgramError) as error:
            read()
        assert f"nests deeper than {MAX_PROGRAM_DEPTH} levels" in one_line(error.value)


def test_explain_explains_a_program_at_the_depth_limit(tmp_path: Path, capsys, compiled: None) -> None:
    path = tmp_path / "deep.txt"
    path.write_text(nested(MAX_PROGRAM_DEPTH, "qif then"), encoding="utf-8")
    scenario = write_scenario(tmp_path, {"name": "short", "simulation": {"steps": 30}})
    argv = [str(scenario), "--controller", str(path), "--episodes", "3", "--out", str(tmp_path / "out")]
    status, _ = command_status(explain.main, argv, capsys)
    assert status == 0 and (tmp_path / "out" / "simplified.txt").is_file()


# -- Bounds on every count a command takes (class 8; evaluate's --seed, 12c) ----------------------

HUGE = str(10**15)


@pytest.mark.parametrize(
    ("main", "scenario", "argv"),
    [
        (evaluate.main, {"sheep": {"count": 1000}}, ["--episodes", "1000000"]),
        (replay.main, {"sheep": {"count": 100}, "simulation": {"steps": 100_000}}, ["--episodes", "100", "--out"]),
        (explain.main, {"sheep": {"count": 100}, "simulation": {"steps": 100_000}}, ["--episodes", "300", "--out"]),
    ],
)
def test_counts_within_their_bounds_whose_product_is_too_large_are_refused(
    main: Any, scenario: dict[str, Any], argv: list[str], capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write_scenario(tmp_path, scenario)
    argv = [
        str(path),
        "--controller",
        "simple-dog",
        *argv,
        *([str(tmp_path / "x.rrd")] if argv[-1] == "--out" else []),
    ]
    status, error = command_status(main, argv, capsys)
    assert status == 2 and f"numbers in memory, more than {MAX_VALUES:,}" in error
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


@pytest.mark.parametrize(
    ("data", "key"),
    [
        ({"sheep": {"count": 10_000}, "simulation": {"steps": 1_000_000}}, "recording.best_episodes"),
        ({"gp": {"population": 1_000_000}, "episodes": 100_000}, "gp.population: a generation, 1,000,000 programs"),
        ({"gp": {"final_episodes": 1_000_000}, "sheep": {"count": 1000}}, "gp.final_episodes"),
    ],
)
def test_a_scenario_whose_counts_multiply_beyond_memory_is_refused(data: dict[str, Any], key: str) -> None:
    with pytest.raises(ScenarioError, match=f"{key}.* numbers in memory, more than {MAX_VALUES:,}"):
        parse_scenario(data)


@pytest.mark.parametrize(
    ("main", "argv", "message"),
    [
        (
            evaluate.main,
            [str(ONE_DOG), "--controller", "simple-dog", "--episodes", HUGE],
            "--episodes: must be 1 to 1,000,000",
        ),
        (
            explain.main,
            [str(ONE_DOG), "--controller", "simple-dog", "--episodes", HUGE],
            "--episodes: must be 1 to 1,000,000",
        ),
        (
            replay.main,
            [str(ONE_DOG), "--controller", "simple-dog", "--episodes", "101"],
            "--episodes: must be 1 to 100",
        ),
        (
            render.main,
            [str(ONE_DOG), "--controller", "simple-dog", "--fps", HUGE, "--out", "x.gif"],
            "--fps: must be 1 to 100",
        ),
        (
            render.main,
            [str(ONE_DOG), "--controller", "simple-dog", "--stride", HUGE, "--out", "x.gif"],
            "--stride: must be 1 to 1,000,000",
        ),
        (run.main, [str(ONE_DOG), "--generations", HUGE], "--generations (gp.generations): must be 1 to 100,000"),
        (run.main, [str(ONE_DOG), "--population", HUGE], "--population (gp.population): must be 2 to 1,000,000"),
        (run.main, [str(ONE_DOG), "--seed", str(SEED_LIMIT)], f"--seed: must be 0 to {SEED_LIMIT - 1:,}"),
        (
            evaluate.main,
            [str(ONE_DOG), "--controller", "simple-dog", "--seed", str(SEED_LIMIT)],
            f"--seed: must be 0 to {SEED_LIMIT - 1:,}",
        ),
        (sweep.main, [str(ONE_DOG), "--seeds", f"0-{HUGE}"], "--seeds: the number of seeds: must be 1 to 1,000"),
        (sweep.main, [str(ONE_DOG), "--seeds", f"3,{SEED_LIMIT}"], f"--seeds: must be 0 to {SEED_LIMIT - 1:,}"),
        (sweep.main, [str(ONE_DOG), "--seeds", "9" * 40], "--seeds: expected seeds like 0-7"),
    ],
)
def test_a_count_beyond_its_bound_is_refused_with_the_bound(
    main: Any, argv: list[str], message: str, capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch
) -> None:
    monkeypatch.chdir(tmp_path)  # nothing is written, and if it were, not into the repository
    status, error = command_status(main, argv, capsys)
    assert status == 2 and message in error
    assert list(tmp_path.iterdir()) == []


@settings(max_examples=200)
@given(seed=st.integers(-(2**70), 2**70) | st.sampled_from([-1, 0, SEED_LIMIT - 1, SEED_LIMIT]))
def test_evaluate_takes_exactly_the_seeds_run_takes(seed: int) -> None:
    try:
        parse_scenario({"seed": seed})
        run_takes = True
    except ScenarioError:
        run_takes = False
    try:
        checked_seed(seed)
        evaluate_takes = True
    except USER_ERRORS:
        evaluate_takes = False
    assert evaluate_takes == run_takes


def test_evaluate_runs_from_the_greatest_seed(capsys: pytest.CaptureFixture[str], compiled: None) -> None:
    argv = [str(ONE_DOG), "--controller", "simple-dog", "--episodes", "2", "--seed", str(SEED_LIMIT - 1), "--json"]
    status, _ = command_status(evaluate.main, argv, capsys)
    assert status == 0


def scenario_keys(model: type[BaseModel], prefix: str = "") -> list[tuple[str, type]]:
    """Every dotted key of `model` whose value is a number (int or float), with its type; the
    sections inside it followed, lists left out."""
    found = []
    for name, info in model.model_fields.items():
        kinds = [info.annotation]
        while any(typing.get_origin(kind) in (typing.Union, types.UnionType) for kind in kinds):
            kinds = [arg for kind in kinds for arg in (typing.get_args(kind) or (kind,))]
        for kind in kinds:
            if kind in (int, float):
                found.append((f"{prefix}{name}", kind))
            elif isinstance(kind, type) and issubclass(kind, BaseModel):
                found.extend(scenario_keys(kind, f"{prefix}{name}."))
    return found


#: Valid sections the keys inside them need (a region needs its intervals).
SECTIONS = {
    "sheep.spawn": {"x": {"low": 50.0, "high": 100.0}, "y": {"low": 0.0, "high": 100.0}},
    "dogs.spawn": {"x": {"low": 0.0, "high": 25.0}, "y": {"low": 0.0, "high": 25.0}},
    "coevolution": {},
}


def with_value(key: str, value: object) -> dict[str, Any]:
    """Scenario data that gives `key` the value `value`, inside the sections it needs."""
    data: dict[str, Any] = {}
    for section, content in SECTIONS.items():
        if key.startswith(section + "."):
            target = data
            for part in section.split("."):
                target = target.setdefault(part, {})
            target.update(yaml.safe_load(yaml.safe_dump(content)))
    target = data
    *parents, leaf = key.split(".")
    for part in parents:
        target = target.setdefault(part, {})
    target[leaf] = value
    return data


NUMBER_KEYS = scenario_keys(Scenario)


@pytest.mark.parametrize(("key", "kind"), NUMBER_KEYS, ids=[key for key, _ in NUMBER_KEYS])
def test_every_number_key_refuses_nan_infinities_and_huge_integers_saying_why(key: str, kind: type) -> None:
    if kind is float:
        for value in (math.nan, math.inf, -math.inf):
            with pytest.raises(ScenarioError, match=f"{key}: must be a finite number"):
                parse_scenario(with_value(key, value))
    else:
        least, most = int_bounds(_model_of(key), key.rsplit(".", 1)[-1])
        with pytest.raises(ScenarioError, match=f"{key}: must be (<= {most}|< {most + 1})"):
            parse_scenario(with_value(key, 10**30))
        with pytest.raises(ScenarioError, match=f"{key}: must be a valid integer"):
            parse_scenario(with_value(key, least + 0.5))


def _model_of(key: str) -> type[BaseModel]:
    """The section model that holds the dotted key."""
    model: type[BaseModel] = Scenario
    for part in key.split(".")[:-1]:
        annotation = model.model_fields[part].annotation
        model = next(arg for arg in (typing.get_args(annotation) or (annotation,)) if isinstance(arg, type))
    return model


# -- A search that cannot hang (class 10) ---------------------------------------------------------


@pytest.mark.parametrize("max_size", [11, 12, 15, 20])
def test_a_size_limit_the_old_message_allowed_but_the_search_cannot_meet_is_refused(max_size: int) -> None:
    # "must be >= 11, the smallest full tree of ramp_depth 5": those are the values it allowed.
    with pytest.raises(
        ScenarioError, match=f"gp.max_size: only .* of the full trees of ramp_depth 5 have at most {max_size} nodes"
    ):
        parse_scenario({"gp": {"max_size": max_size}})


def test_the_smallest_size_limit_allowed_is_drawn_quickly() -> None:
    allowed = next(size for size in range(11, 100) if _loads({"gp": {"max_size": size, "population": 20}}))
    scenario = parse_scenario({"gp": {"max_size": allowed, "population": 20}})
    trees_drawn = initial_population(language(scenario), scenario.gp, random.Random(1))
    assert len(trees_drawn) == 20 and max(map(len, trees_drawn)) <= allowed


def _loads(data: dict[str, Any]) -> bool:
    try:
        parse_scenario(data)
    except ScenarioError:
        return False
    return True


@pytest.mark.parametrize(
    ("gp", "message"),
    [
        ({"ramp_depth": 30, "max_depth": 30}, "gp.ramp_depth: the full trees of ramp_depth 30 average"),
        ({"max_depth": 30, "grow_leaf_probability": 0.1}, "gp.max_depth: the grown trees of max_depth 30"),
    ],
)
def test_initial_trees_too_large_to_draw_are_refused(gp: dict[str, Any], message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        parse_scenario({"gp": gp})


def test_tree_sizes_by_hand() -> None:
    # pair(add(l, l), add(l, l)): always 7 nodes.
    full_2 = trees.leaf_chances(2, 0.0)
    assert trees.mean_size(["add"], full_2) == 7 and trees.smallest_size(["add"], full_2) == 7
    shares = [trees.share_within(("add",), tuple(full_2), most) for most in (6, 7)]
    assert shares == pytest.approx([0, 1], abs=1e-12)  # the convolutions round by about 1e-16
    # Each side neg(l) (2 nodes) or qif(l, l, l, l) (5), half and half: 5, 8 or 11 nodes with 1/4, 1/2, 1/4.
    sides = ("neg", "qif")
    assert trees.mean_size(list(sides), full_2) == 8
    shares = [trees.share_within(sides, tuple(full_2), most) for most in (4, 5, 7, 8, 10, 11)]
    assert shares == pytest.approx([0, 0.25, 0.25, 0.75, 0.75, 1], abs=1e-12)
    # Grown to depth 2 with leaves at 1/2: each side a leaf (1/2), neg(l) or qif(l, l, l, l) (1/4 each).
    grown = tuple(trees.leaf_chances(2, 0.5))
    assert trees.mean_size(list(sides), list(grown)) == pytest.approx(1 + 2 * (0.5 + 0.25 * 2 + 0.25 * 5))
    assert trees.share_within(sides, grown, 3) == pytest.approx(0.25)  # both sides leaves


def test_the_share_within_a_size_limit_is_what_the_search_draws() -> None:
    scenario = parse_scenario({"gp": {"ramp_depth": 4}})
    lang, rng, most, draws = language(scenario), random.Random(7), 25, 4000
    within = sum(len(full_tree(lang, rng, 4)) <= most for _ in range(draws))
    share = trees.share_within(tuple(scenario.gp.functions), tuple(trees.leaf_chances(4, 0.0)), most)
    assert 0.05 < share < 0.95  # a share the draws can tell from its neighbours
    assert abs(within - draws * share) < 5 * math.sqrt(draws * share * (1 - share))


# -- The smaller ones (12d, 12e) --------------------------------------------------------------------


def test_an_empty_coevolution_section_is_refused_and_an_explicit_one_is_read(tmp_path: Path) -> None:
    path = tmp_path / "coevolution.yaml"
    path.write_text("coevolution:\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match="coevolution: has no value; give one"):
        load_scenario(path)
    path.write_text("coevolution: {}\n", encoding="utf-8")
    assert load_scenario(path).coevolution.mode == "both"
    path.write_text("coevolution: null\n", encoding="utf-8")
    assert load_scenario(path).coevolution is None


def test_a_run_refuses_an_empty_coevolution_section(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY) + "coevolution:\n", encoding="utf-8")
    status, error = command_status(run.main, [str(path), "--out", str(tmp_path / "run"), "--quiet"], capsys)
    assert status == 2 and "coevolution: has no value" in error and not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("gp: {screen_share: .nan}\n", "gp.screen_share: must be a finite number (got nan)"),
        ("gp: {screen_share: -.inf}\n", "gp.screen_share: must be a finite number (got -inf)"),
        ("field: {width: 1.0e300}\n", "field.width: must be a valid number (got '1.0e300'): YAML reads this as text"),
        ("field: {width: 1e3}\n", "write 1000.0"),
        ("field: {width: 2.5e20}\n", "write 2.5e+20"),
    ],
)
def test_misleading_number_messages_say_what_is_wrong(text: str, message: str, tmp_path: Path) -> None:
    path = tmp_path / "numbers.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    assert message in one_line(error.value)


def test_the_number_the_message_suggests_is_read() -> None:
    with pytest.raises(ScenarioError) as error:
        parse_scenario(yaml.safe_load("field: {width: 1.0e300}"))
    suggested = str(error.value).rsplit("write ", 1)[1]
    assert yaml.safe_load(f"width: {suggested}") == {"width": 1e300}
