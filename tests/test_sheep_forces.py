"""Sheep forces (docs/world.md#sheep-coefficients): the text reads back exactly, bad texts are
refused in one line, each engine plays sheep forces as the scenario with those coefficients,
the paper's coefficients are the paper's sheep, and the coevolution breeds genomes within
their ranges, determined by the seed."""

from __future__ import annotations

import json
import math
import random
from pathlib import Path

import numpy as np
import pytest
from helpers import TINY, failure, make_scenario, untimed, write_scenario
from hypothesis import given
from hypothesis import strategies as st

from evolution import evaluate, evolve, run
from evolution.gp.coevolution import Coevolution
from evolution.gp.fitness import LocalBackend
from evolution.gp.force_genomes import ForceGenome, blend, breed_genomes, force_bounds, initial_genomes, mutated
from shepherd_pymunk.controllers.kinds import ControllerError, PaperSheep
from shepherd_pymunk.controllers.loading import load_controller, load_sheep
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.controllers.sheep_forces import FORCE_KEYS, SheepForces, parse_sheep_forces
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.schema import parse_scenario

pytestmark = pytest.mark.usefixtures("compiled")

#: Sheep that fear the dogs less and from nearer, and keep further apart: the paper's
#: F_d 5 and d_d 30 halved, F_a 0.1 and d_s 20 raised by half.
TIMID = {"F_a": 0.15, "F_r": 0.05, "d_s": 30.0, "F_d": 2.5, "d_d": 15.0}
COEVOLVING_FORCES = {
    **TINY,
    "coevolution": {"sheep_genome": "forces", "ciao_every": 1, "ciao_episodes": 20},
}

coefficient = st.floats(min_value=0.0, max_value=1e6, allow_nan=False, allow_infinity=False)
reach = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False, allow_infinity=False)


@given(st.tuples(coefficient, coefficient, reach, coefficient, reach))
def test_the_text_reads_back_as_the_same_sheep(values: tuple[float, ...]) -> None:
    sheep = SheepForces(values)
    assert parse_sheep_forces(sheep.text) == sheep
    assert str(ForceGenome(values)) == sheep.text


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("forces(F_a=0.1, F_r=0.05, d_s=20, F_d=5)", "expected forces(F_a=..., F_r=..., d_s=..., F_d=..., d_d=...)"),
        ("forces(F_r=0.05, F_a=0.1, d_s=20, F_d=5, d_d=30)", "every key once in this order"),
        ("forces(F_a=0.1, F_r=0.05, d_s=20, F_d=5, d_d=30, F_f=1)", "expected forces("),
        ("forces(F_a=-0.1, F_r=0.05, d_s=20, F_d=5, d_d=30)", "F_a must be a finite number at least 0, got -0.1"),
        ("forces(F_a=0.1, F_r=0.05, d_s=0, F_d=5, d_d=30)", "d_s must be a finite number above 0, got 0.0"),
        ("forces(F_a=0.1, F_r=0.05, d_s=20, F_d=nan, d_d=30)", "F_d must be a finite number at least 0, got nan"),
        ("forces(F_a=0.1, F_r=0.05, d_s=20, F_d=5, d_d=inf)", "d_d must be a finite number above 0, got inf"),
    ],
)
def test_a_bad_sheep_forces_file_is_refused_naming_it(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "sheep.txt"
    path.write_text(text + "\n", encoding="utf-8")
    with pytest.raises(ProgramError) as caught:
        load_sheep(str(path), make_scenario())
    assert str(caught.value).startswith(f"{path}: sheep forces: ") and message in str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_sheep_forces_file_loads() -> None:
    sheep = SheepForces.of(make_scenario(forces=TIMID).forces)
    assert sheep.values == (0.15, 0.05, 30.0, 2.5, 15.0)
    assert sheep.text == "forces(F_a=0.15, F_r=0.05, d_s=30.0, F_d=2.5, d_d=15.0)"


def test_the_command_takes_a_sheep_forces_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "sheep.txt"
    path.write_text(SheepForces.of(make_scenario(forces=TIMID).forces).text + "\n", encoding="utf-8")
    scenario = write_scenario(tmp_path, {"name": "paper", "simulation": {"steps": 150}})
    timid = write_scenario(tmp_path, {"name": "timid", "simulation": {"steps": 150}, "forces": TIMID})

    def measured(*argv: str) -> dict:
        assert evaluate.main([*argv, "--controller", "simple-dog", "--episodes", "40", "--json"]) == 0
        return json.loads(capsys.readouterr().out)

    given_sheep, with_forces = measured(str(scenario), "--sheep", str(path)), measured(str(timid))
    assert given_sheep["mean"] == with_forces["mean"] and given_sheep["sheep"] == str(path)


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
@pytest.mark.parametrize("data", [{}, {"dogs": {"count": 2}, "sheep": {"count": [5, 12]}}])
def test_each_engine_plays_sheep_forces_as_the_scenario_with_those_coefficients(engine: str, data: dict) -> None:
    base = {**data, "simulation": {"steps": 120}}
    scenario, timid = make_scenario(**base), make_scenario(**base, forces=TIMID)
    dog = load_controller("simple-dog", scenario)
    sheep = SheepForces.of(timid.forces)
    given_sheep = run_episodes(scenario, dog, 3, seed=4, engine=engine, trajectories=True, sheep=sheep)
    with_forces = run_episodes(timid, dog, 3, seed=4, engine=engine, trajectories=True)
    paper = run_episodes(scenario, dog, 3, seed=4, engine=engine, trajectories=True)
    for track in ("sheep", "dogs"):
        mine, theirs = getattr(given_sheep.trajectories, track), getattr(with_forces.trajectories, track)
        assert np.array_equal(mine, theirs), track
    assert not np.array_equal(given_sheep.trajectories.sheep, paper.trajectories.sheep)  # the coefficients matter


def test_the_papers_coefficients_are_the_papers_sheep() -> None:
    scenario = make_scenario(simulation={"steps": 200})
    dog = load_controller("simple-dog", scenario)
    paper = run_episodes(scenario, dog, 50, seed=3, sheep=PaperSheep())
    as_forces = run_episodes(scenario, dog, 50, seed=3, sheep=SheepForces.of(scenario.forces))
    assert as_forces.captured.tolist() == paper.captured.tolist()


def test_sheep_that_fear_dogs_less_are_captured_less() -> None:
    scenario = make_scenario()
    dog = load_controller("simple-dog", scenario)
    paper = run_episodes(scenario, dog, 200, seed=2)
    timid = run_episodes(scenario, dog, 200, seed=2, sheep=SheepForces.of(make_scenario(forces=TIMID).forces))
    assert timid.mean < paper.mean - 5 * math.hypot(timid.sem, paper.sem)


# --- the genomes ---

RANGES = (np.array([0.05, 0.025, 10.0, 2.5, 15.0]), np.array([0.15, 0.075, 30.0, 7.5, 45.0]))
genome = st.tuples(*(st.floats(min_value=lo, max_value=hi) for lo, hi in zip(*RANGES)))


def test_the_ranges_are_the_scenarios_coefficients_times_one_plus_or_minus_the_spread() -> None:
    low, high = force_bounds(parse_scenario({"coevolution": {"sheep_genome": "forces"}}))
    np.testing.assert_allclose(low, RANGES[0])
    np.testing.assert_allclose(high, RANGES[1])
    data = {"forces": {"F_d": 4.0}, "coevolution": {"sheep_genome": "forces", "forces_spread": 0.25}}
    low, high = force_bounds(parse_scenario(data))
    assert (low[FORCE_KEYS.index("F_d")], high[FORCE_KEYS.index("F_d")]) == (3.0, 5.0)


@given(genome, genome, st.integers(0, 2**32))
def test_blend_and_mutation_stay_within_the_ranges(first: tuple, second: tuple, seed: int) -> None:
    rng = random.Random(seed)
    children = [*blend(first, second, *RANGES, rng), mutated(first, *RANGES, rng)]
    for child in children:
        assert all(lo <= value <= hi for value, lo, hi in zip(child, *RANGES)), child


def test_blend_lies_on_the_parents_line_within_half_their_distance_beyond() -> None:
    first, second = [0.1, 0.05, 20.0, 5.0, 30.0], [0.12, 0.03, 25.0, 4.0, 35.0]
    wide = (np.full(5, -1e9), np.full(5, 1e9))
    for seed in range(50):
        one, two = blend(first, second, *wide, random.Random(seed))
        np.testing.assert_allclose(np.add(one, two), np.add(first, second))  # gamma and 1 - gamma
        span = np.abs(np.subtract(second, first))
        assert np.all(np.abs(np.subtract(one, first)) <= 1.5 * span + 1e-12)


def test_a_mutation_moves_about_one_gene_by_a_tenth_of_its_range() -> None:
    centre = [0.1, 0.05, 20.0, 5.0, 30.0]
    moved = np.array([np.subtract(mutated(centre, *RANGES, random.Random(seed)), centre) for seed in range(4000)])
    changed = moved != 0
    assert changed.mean() == pytest.approx(1 / 5, abs=0.02)
    ranges = RANGES[1] - RANGES[0]
    steps = np.abs(moved[changed]) / np.broadcast_to(ranges, moved.shape)[changed]
    assert np.median(steps) == pytest.approx(0.1 * 0.6745, rel=0.1)  # a half-normal's median, sigma 0.1


def test_breeding_is_the_seeds_and_keeps_every_genome_in_range() -> None:
    settings = parse_scenario({}).gp
    population = initial_genomes(20, *RANGES, random.Random(1))
    for index, individual in enumerate(population):
        individual.fitness.values = (index / 20, 0.0)
    bred = [breed_genomes(population, 19, *RANGES, settings, random.Random(7)) for _ in range(2)]
    assert [list(g) for g in bred[0][0]] == [list(g) for g in bred[1][0]] and len(bred[0][0]) == 19
    report = bred[0][1]
    assert report.mutations + report.crossovers > 0 and report.discarded == 0
    for individual in [*population, *bred[0][0]]:
        assert all(lo <= value <= hi for value, lo, hi in zip(individual, *RANGES))


def test_a_coevolution_of_sheep_forces_is_its_seeds_and_resumes_exactly(tmp_path: Path) -> None:
    scenario = parse_scenario(COEVOLVING_FORCES)
    whole = evolve(scenario, tmp_path / "whole")
    evolve(scenario.with_overrides(**{"gp.generations": 2}), tmp_path / "resumed")
    resumed = evolve(scenario, tmp_path / "resumed", resume=True)
    assert untimed(resumed.logbook) == untimed(whole.logbook)
    assert resumed.summary.best_sheep == whole.summary.best_sheep
    best = parse_sheep_forces(whole.summary.best_sheep)
    low, high = force_bounds(scenario)
    assert all(lo <= value <= hi for value, lo, hi in zip(best.values, low, high))
    assert load_sheep(str(whole.run / "best_sheep.txt"), scenario) == best
    state = Coevolution(scenario, LocalBackend(scenario)).run()
    assert all(isinstance(individual, ForceGenome) for individual in state.sheep)
    assert all(row["sheep_size_mean"] == len(FORCE_KEYS) for row in state.logbook)


@pytest.mark.parametrize(
    ("section", "message"),
    [
        ({"sheep_genome": "tree"}, "coevolution.sheep_genome: must be 'program' or 'forces' (got 'tree')"),
        ({"sheep_genome": "forces", "forces_spread": 0}, "coevolution.forces_spread: must be > 0"),
        ({"sheep_genome": "forces", "forces_spread": 1}, "coevolution.forces_spread: must be < 1"),
        ({"sheep_genome": "forces", "forces_spread": float("nan")}, "coevolution.forces_spread: "),
        ({"sheep_immigrants": 1}, "coevolution.sheep_immigrants: must be < 1"),
        ({"sheep_immigrants": -0.1}, "coevolution.sheep_immigrants: must be >= 0"),
    ],
)
def test_bad_sheep_genome_settings_are_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], section: dict, message: str
) -> None:
    path = write_scenario(tmp_path, {**TINY, "coevolution": section})
    error = failure(run.main, [str(path), "--out", str(tmp_path / "out"), "--quiet"], capsys)
    assert message in error, error
    assert not (tmp_path / "out").exists()


def test_a_sheep_forces_controller_refuses_a_wrong_count() -> None:
    with pytest.raises(ControllerError, match="sheep forces: 5 coefficients, got 4"):
        SheepForces((0.1, 0.05, 20.0, 5.0))


@pytest.mark.parametrize("share", [0.0, 0.25])
def test_immigrants_are_fresh_sheep_in_the_last_places(share: float) -> None:
    """Bred from a population converged on one genome, the offspring keep most of its genes
    (a blend of equal parents is the parent, a mutation moves a gene in five); the immigrants,
    drawn uniform in the ranges, keep none, and come after the offspring."""
    section = {**COEVOLVING_FORCES["coevolution"], "sheep_immigrants": share}
    scenario = parse_scenario({**COEVOLVING_FORCES, "gp": {**TINY["gp"], "population": 41}, "coevolution": section})
    coevolution = Coevolution(scenario, LocalBackend(scenario))
    state = coevolution.start()
    converged = [ForceGenome(state.sheep[0]) for _ in state.sheep]
    for individual in converged:
        individual.fitness.values = (0.5, 0.0)
    bred = coevolution._bred(converged, "sheep", state, random.Random(3))
    fresh = [all(value != kept for value, kept in zip(individual, converged[0])) for individual in bred]
    immigrants = round(share * (41 - scenario.gp.elites))
    assert len(bred) == 41 and fresh == [False] * (41 - immigrants) + [True] * immigrants
