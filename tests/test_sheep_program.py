"""Sheep programs (docs/world.md#sheep-program): the terminals a sheep reads, the capped force it
adds to the paper's, the kind's dispatch, both engines against hand-computed moves, the
stepped batch (step.world_step) against the kernel, and the programs refused."""

from __future__ import annotations

import math
import random
from pathlib import Path

import numpy as np
import pytest
from helpers import make_scenario, rng

from evolution.gp.operators import grown_tree
from evolution.gp.primitives import encode, language
from shepherd_pymunk.controllers.forces import (
    capped,
    controls_workspace,
    dog_forces,
    sheep_controller_forces,
    sheep_workspace,
)
from shepherd_pymunk.controllers.kinds import PAPER_SHEEP, PROGRAM, SHEEP_PROGRAM, STROMBOM, PaperSheep
from shepherd_pymunk.controllers.loading import (
    load_controller,
    load_sheep,
    program_from_text,
    sheep_from_text,
    sheep_program_from_text,
)
from shepherd_pymunk.controllers.program import ProgramError, SheepProgram, evaluate, evaluate_lanes
from shepherd_pymunk.engines.batch import EpisodeBatch, reset, step
from shepherd_pymunk.engines.simulate import run_episodes, simulate
from shepherd_pymunk.scenario.features import enabled_features, feature_bounds, sheep_feature_names
from shepherd_pymunk.world.geometry import build_world, world_constants
from shepherd_pymunk.world.rng import episode_seeds
from shepherd_pymunk.world.rules import flock_centre, sheep_features

pytestmark = pytest.mark.usefixtures("compiled")

# Three sheep, the last captured (at the pen's corner), and two dogs.
SHEEP = np.array([[60.0, 40.0], [80.0, 40.0], [0.0, 0.0]])
FREE = np.array([True, True, False])
DOGS = np.array([[10.0, 10.0], [50.0, 50.0]])


def test_sheep_terminals_are_named_in_the_feature_table_order() -> None:
    assert sheep_feature_names() == [
        "sheep_x",
        "sheep_y",
        "ndog_x",
        "ndog_y",
        "flock_x",
        "flock_y",
        "entrance_x",
        "entrance_y",
    ]


@pytest.mark.parametrize(
    ("frame", "expected"),
    [
        # own (60, 40); nearest dog (50, 50) at 200 against 3400; free sheep's mean (70, 40);
        # the paper's entrance (12.5, 25)
        ("absolute", [60.0, 40.0, 50.0, 50.0, 70.0, 40.0, 12.5, 25.0]),
        ("relative", [60.0, 40.0, -10.0, 10.0, 10.0, 0.0, -47.5, -15.0]),
    ],
)
def test_sheep_features(frame: str, expected: list[float]) -> None:
    c = world_constants(make_scenario(dogs={"count": 2}, sheep_program={"frame": frame}))
    out = np.full(8, np.nan)
    sheep_features(c, 0, SHEEP, DOGS, flock_centre(SHEEP, FREE), out)
    assert out.tolist() == expected


def test_the_nearest_dog_on_a_tie_is_the_lowest_index() -> None:
    c = world_constants(make_scenario(dogs={"count": 2}, sheep_program={"frame": "absolute"}))
    out = np.empty(8)
    sheep_features(c, 0, np.array([[30.0, 30.0]]), np.array([[20.0, 30.0], [40.0, 30.0]]), (30.0, 30.0), out)
    assert out[2:4].tolist() == [20.0, 30.0]


@pytest.mark.parametrize(
    ("force", "cap", "expected"),
    [
        ((3.0, 4.0), 0.5, (0.3, 0.4)),  # length 5 rescaled to 0.5
        ((0.1, -0.2), 0.5, (0.1, -0.2)),  # under the cap: as it is
        ((math.inf, 0.2), 0.5, (0.0, 0.2)),  # a non-finite component is 0
        ((math.nan, math.nan), 0.5, (0.0, 0.0)),
        ((3.0, 4.0), 0.0, (0.0, 0.0)),  # a cap of 0: the paper's sheep
    ],
)
def test_capped(force: tuple[float, float], cap: float, expected: tuple[float, float]) -> None:
    assert capped(*force, cap) == pytest.approx(expected, abs=1e-15)


def dispatched(kind: int, text: str, max_force: float = 0.5) -> np.ndarray:
    """What sheep_controller_forces of `kind`, with `text`'s code, adds to forces of 1."""
    scenario = make_scenario(dogs={"count": 2}, sheep_program={"max_force": max_force})
    c = world_constants(scenario)
    program = sheep_program_from_text(text, scenario)
    out = np.ones((3, 2))
    workspace = sheep_workspace(3, 8, program.stack_size, len(program.code))
    sheep_controller_forces(kind, c, program.code, program.code_args, SHEEP, FREE, DOGS, rng(1), out, workspace)
    return out


def test_a_sheep_program_adds_its_capped_force_to_each_free_sheep() -> None:
    # ndog - own, relative: (-10, 10) for sheep 0 and (-30, 10) for sheep 1, capped at 0.5
    out = dispatched(SHEEP_PROGRAM, "pair(ndog_x, ndog_y)")
    s0 = 0.5 / math.hypot(-10.0, 10.0)
    s1 = 0.5 / math.hypot(-30.0, 10.0)
    expected = [[1 - 10 * s0, 1 + 10 * s0], [1 - 30 * s1, 1 + 10 * s1], [1.0, 1.0]]  # the captured sheep: nothing
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)
    small = dispatched(SHEEP_PROGRAM, "pair(mul(0.01, flock_x), mul(0.01, entrance_y))")
    np.testing.assert_allclose(small, [[1.1, 0.85], [0.9, 0.85], [1.0, 1.0]], rtol=0, atol=1e-15)


@pytest.mark.parametrize("kind", [PAPER_SHEEP, PROGRAM, STROMBOM])
def test_other_kinds_add_nothing_to_the_sheep(kind: int) -> None:
    assert dispatched(kind, "pair(3.0, 4.0)").tolist() == np.ones((3, 2)).tolist()


# --- both engines, one step against hand-computed moves ---

#: A world where the paper's forces are all zero, so the sheep move by their start velocity
#: and the sheep program's force alone; the flock starts clear of every fence; sheep fast
#: enough that no speed cap applies; a dog that stands still.
QUIET = {
    "forces": {"F_a": 0.0, "F_r": 0.0, "F_d": 0.0, "F_f": 0.0},
    "sheep": {"v_max": 2.0, "spawn": {"x": [40.0, 60.0], "y": [40.0, 60.0]}},
    "simulation": {"steps": 1},
}
STILL_DOG = "pair(0.0, 0.0)"


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
@pytest.mark.parametrize(
    ("text", "length"),
    [
        ("pair(ndog_x, ndog_y)", lambda r: 0.5),  # towards the dog, capped at 0.5
        ("pair(mul(0.001, ndog_x), mul(0.001, ndog_y))", lambda r: 0.001 * r),  # under the cap
    ],
)
def test_one_step_moves_each_sheep_by_its_capped_force(engine: str, text: str, length) -> None:
    scenario = make_scenario(**QUIET)
    dog = program_from_text(STILL_DOG, scenario)
    paper = run_episodes(scenario, dog, 3, seed=5, engine=engine, trajectories=True).trajectories
    evolved = run_episodes(
        scenario, dog, 3, seed=5, engine=engine, trajectories=True, sheep=sheep_program_from_text(text, scenario)
    ).trajectories
    assert paper is not None and evolved is not None
    assert np.array_equal(paper.sheep[:, 0], evolved.sheep[:, 0])  # the same start
    towards = paper.dogs[:, 0, :1] - paper.sheep[:, 0]  # (episodes, sheep, 2), from frame 0
    distance = np.linalg.norm(towards, axis=2, keepdims=True)
    expected = towards / distance * np.vectorize(length)(distance)
    np.testing.assert_allclose(evolved.sheep[:, 1] - paper.sheep[:, 1], expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    "flock_text",
    [
        "pair(qif(ndog_x, 0.0, 0.3, uniform_noise), sub(flock_y, mul(0.1, ndog_y)))",
        "forces(F_a=0.15, F_r=0.04, d_s=25.0, F_d=3.0, d_d=20.0)",  # docs/world.md#sheep-coefficients
    ],
)
def test_the_stepped_batch_plays_the_kernels_episodes_with_a_sheep_controller(flock_text: str) -> None:
    """step.world_step (what the stepped batch runs) and the kernel's written-out loop agree,
    with a sheep program and with sheep forces."""
    scenario = make_scenario(simulation={"steps": 120})
    world = build_world(scenario)
    dog = load_controller("simple-dog", scenario)
    flock = sheep_from_text(flock_text, scenario)
    n = 3
    seeds = episode_seeds(4, n)
    kernel = simulate(scenario, [dog], np.zeros(n, dtype=np.int64), seeds, "kernel", True, [flock])
    assert kernel.trajectories is not None
    batch = EpisodeBatch.allocate(world, n, flock)
    reset(world, batch, np.arange(n), seeds)
    forces = np.empty((n, world.dogs, 2))
    workspace = controls_workspace(world.feature_count, dog.stack_size, world.dogs)
    for frame in range(1, scenario.simulation.steps + 1):
        for e in range(n):
            dog_forces(
                world.constants,
                dog.code,
                dog.code_args,
                batch.dogs[e],
                batch.sheep[e],
                batch.free[e],
                batch.rng_state[e],
                forces[e],
                workspace,
            )
        assert step(world, batch, forces, parallel=False)
        assert np.array_equal(batch.sheep, kernel.trajectories.sheep[:, frame])
        assert np.array_equal(batch.dogs, kernel.trajectories.dogs[:, frame])
    assert batch.captured.tolist() == kernel.captured.tolist()


def test_the_paper_sheep_are_the_default_and_the_sheep_matter() -> None:
    scenario = make_scenario()
    dog = load_controller("simple-dog", scenario)
    default = run_episodes(scenario, dog, 100, seed=2)
    paper = run_episodes(scenario, dog, 100, seed=2, sheep=PaperSheep())
    flee = sheep_program_from_text("pair(neg(ndog_x), neg(ndog_y))", scenario)
    fleeing = run_episodes(scenario, dog, 100, seed=2, sheep=flee)
    assert default.captured.tolist() == paper.captured.tolist()
    assert fleeing.mean < default.mean - 5 * math.hypot(fleeing.sem, default.sem)  # about 0.28 against 0.66


def test_several_sheep_programs_in_one_call_are_each_its_own_run() -> None:
    scenario = make_scenario(simulation={"steps": 150})
    dog = load_controller("simple-dog", scenario)
    flocks = [PaperSheep(), sheep_program_from_text("pair(neg(ndog_x), neg(ndog_y))", scenario)]
    seeds = episode_seeds(9, 8)
    dogs = np.zeros(8, dtype=np.int64)
    together = simulate(scenario, [dog], dogs, seeds, sheep=flocks, episode_sheep=np.arange(8) % 2)
    for q, flock in enumerate(flocks):
        alone = simulate(scenario, [dog], np.zeros(4, dtype=np.int64), seeds[q::2], sheep=[flock])
        assert together.captured[q::2].tolist() == alone.captured.tolist()


# --- the feature table's ranges, and what is refused ---


@pytest.mark.parametrize(("frame", "low"), [("relative", -100.0), ("absolute", 0.0)])
def test_sheep_feature_ranges(frame: str, low: float) -> None:
    scenario = make_scenario(sheep_program={"frame": frame})
    bounds = {feature.name: feature_bounds(feature, scenario) for feature in enabled_features(scenario, "sheep")}
    assert bounds["sheep_x"] == (0.0, 100.0)
    assert bounds["ndog_x"] == bounds["flock_y"] == bounds["entrance_x"] == (low, 100.0)


def test_load_sheep(tmp_path: Path) -> None:
    path = tmp_path / "sheep.txt"
    path.write_text("pair(ndog_x, 1.0)\n", encoding="utf-8")
    assert isinstance(load_sheep(str(path), make_scenario()), SheepProgram)
    assert isinstance(load_sheep("paper", make_scenario()), PaperSheep)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("pair(nfs_x, 1.0)", r"unknown name 'nfs_x' .*a sheep program's terminals: entrance_x"),
        ("pair(ndog_x)", r"'pair' takes 2 arguments, got 1"),
    ],
)
def test_a_sheep_program_with_a_dogs_terminal_is_refused(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "sheep.txt"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ProgramError, match=f"^{path}: {message}"):
        load_sheep(str(path), make_scenario())


def test_a_dog_program_with_a_sheep_terminal_is_refused() -> None:
    with pytest.raises(ProgramError, match=r"unknown name 'ndog_x' .*features in this scenario: dog_x"):
        program_from_text("pair(ndog_x, 1.0)", make_scenario())


def test_a_missing_sheep_file_is_refused(tmp_path: Path) -> None:
    expected = r"cannot read program .*expected a sheep-program or sheep-forces file, or 'paper'"
    with pytest.raises(ProgramError, match=expected):
        load_sheep(str(tmp_path / "none.txt"), make_scenario())


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"sheep_program": {"max_force": -1.0}}, r"sheep_program.max_force: must be > 0"),
        ({"sheep_program": {"frame": "dog"}}, r"sheep_program.frame: must be 'absolute' or 'relative'"),
        ({"sheep_program": {"cap": 1.0}}, r"sheep_program.cap: unknown key"),
        ({"sheep_program": {"max_force": 0.0}}, r"sheep_program.max_force: must be > 0"),
        ({"sheep_program": {"max_force": float("inf")}}, r"sheep_program.max_force: .*finite"),
        ({"sheep_program": {"max_force": float("nan")}}, r"sheep_program.max_force: .*finite"),
        ({"sheep_program": {"senses": ["smell"]}}, r"sheep_program.senses.0: must be 'sheep_position'"),
        ({"sheep_program": {"senses": ["flock_centre", "flock_centre"]}}, r"senses: each group at most once"),
    ],
)
def test_bad_sheep_program_settings_are_refused(data: dict, message: str) -> None:
    from shepherd_pymunk.scenario.schema import ScenarioError

    with pytest.raises(ScenarioError, match=message):
        make_scenario(**data)


@pytest.mark.parametrize("seed", range(6))
def test_the_lanes_evaluate_each_sheep_as_the_program_does(seed: int) -> None:
    """evaluate_lanes, every sheep at once, gives each lane what `evaluate` gives it alone,
    bit for bit, for random programs of the sheep's language (qifs nested, lanes disagreeing)."""
    scenario = make_scenario()
    lang = language(scenario, "sheep")
    draw = random.Random(seed)
    values = np.random.default_rng(seed)
    for _ in range(20):
        program = encode(grown_tree(lang, draw, 8, 0.3), lang)
        n = 20
        features = values.uniform(-100.0, 100.0, (n, 8))
        features[::3, 2] = features[::3, 3]  # some comparisons tie
        workspace = sheep_workspace(n, 8, program.stack_size, len(program.code))
        lanes = workspace[0]
        lanes[:] = features
        _, stack, active, other, saved, marks, _ = workspace
        evaluate_lanes(program.code, program.code_args, lanes, n, stack, active, other, saved, marks, rng(1))
        alone = np.empty(program.stack_size)
        for lane in range(n):
            expected = evaluate(program.code, program.code_args, features[lane], alone, rng(1))
            assert np.array_equal([stack[0, lane], stack[1, lane]], expected, equal_nan=True), program.text


def test_sheep_sense_every_group_but_under_coevolution_not_the_pen() -> None:
    """Issue 18's decision: sheep evolved in a coevolution do not know where the pen is,
    unless the scenario lists `entrance` (the escape game)."""
    assert make_scenario().sheep_senses == ["sheep_position", "nearest_dog", "flock_centre", "entrance"]
    assert make_scenario(coevolution={}).sheep_senses == ["sheep_position", "nearest_dog", "flock_centre"]
    escape = make_scenario(coevolution={}, sheep_program={"senses": ["nearest_dog", "entrance"]})
    assert escape.sheep_senses == ["nearest_dog", "entrance"]
    # The resolved scenario keeps the rule, not its value, so that it reloads as the same scenario.
    resolved = make_scenario(coevolution={}).resolved()
    assert resolved["sheep_program"]["senses"] is None
    assert make_scenario(**resolved).sheep_senses == ["sheep_position", "nearest_dog", "flock_centre"]


def test_a_sheep_program_reads_only_what_its_sheep_sense(tmp_path: Path) -> None:
    scenario = make_scenario(coevolution={})
    reads_the_pen = "pair(entrance_x, ndog_y)"
    with pytest.raises(ProgramError, match=r"reads entrance_x, which sheep_program.senses does not give"):
        sheep_program_from_text(reads_the_pen, scenario)
    path = tmp_path / "sheep.txt"
    path.write_text(reads_the_pen, encoding="utf-8")
    with pytest.raises(ProgramError, match=rf"{path}: the sheep program reads entrance_x"):
        load_sheep(str(path), scenario)
    # The same program where the sheep sense the pen, and its layout is the same: entrance_x
    # has the same index whether or not it is sensed.
    assert isinstance(sheep_program_from_text(reads_the_pen, make_scenario()), SheepProgram)
    sensed = sheep_program_from_text("pair(flock_x, ndog_y)", scenario)
    assert np.array_equal(sensed.args, sheep_program_from_text("pair(flock_x, ndog_y)", make_scenario()).args)
