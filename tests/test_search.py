"""The search options beyond the paper's algorithm (docs/world.md#search-options): what each
does, that the paper's configuration stays exactly the paper's, and that every option
keeps runs deterministic whatever the number of threads, and resumable exactly."""

from __future__ import annotations

import json
import math
import random
from pathlib import Path

import numpy as np
import pytest
from deap import tools
from helpers import SCENARIOS, make_scenario, trace, untimed
from hypothesis import given, settings
from hypothesis import strategies as st

from evolution import Evolution, LocalBackend, evolve
from evolution.gp.algorithm import last_rise, stop_generation
from evolution.gp.fitness import (
    DaskBackend,
    captured_counts,
    captured_fractions,
    generation_fractions,
    generation_frames,
    pen_time,
)
from evolution.gp.operators import breed, full_tree, initial_population, mutate_constant
from evolution.gp.primitives import Individual, constant_node, encode, language, tree_from_text
from evolution.gp.selection import EpsilonLexicase, double_tournament, lexicographic_tournament, tournament
from evolution.gp.streams import STOP_STREAM, race_stream
from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import GP, ScenarioError

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

# Every option at once, small.
SEARCH = {
    "episodes": 4,
    "seed": 11,
    "simulation": {"steps": 120},
    "gp": {
        "population": 24,
        "generations": 5,
        "final_episodes": 40,
        "validation_episodes": 20,
        "shared_episodes": True,
        "selection": "lexicase",
        "p_constant_mutation": 0.2,
        "islands": 3,
        "migration_interval": 2,
        "migrants": 2,
        "tournament_size": 3,
    },
}
# The options against bloat and luck: lexicographic tournaments, a size limit, the run's
# readable dog, racing, restarts, early stopping, the tie-break on pen time, screening.
READABLE = SEARCH | {
    "gp": SEARCH["gp"]
    | {
        "selection": "lexicographic",
        "tie_break": "pen_time",
        "screen_episodes": 2,
        "screen_share": 0.3,
        "max_size": 40,
        "readable": True,
        "race": 4,
        "race_episodes": 6,
        "restart_after": 1,
        "stop_after": 3,
        "stop_episodes": 10,
    }
}


# --- the paper's configuration is today's, bit for bit ---


def test_the_paper_scenarios_give_the_paper_algorithms_logbooks() -> None:
    """Short runs of scenarios/paper/, against logbooks recorded before the search options
    existed (same seeds, same sizes)."""
    expected = {
        "one_dog.yaml": (
            {"gp.population": 20, "gp.generations": 3, "seed": 5},
            [
                (0.05499999999999999, 0.007250000000000001, 58.75),
                (0.085, 0.015000000000000003, 65.7),
                (0.035, 0.00575, 67.45),
            ],
        ),
        "three_dogs.yaml": (
            {"gp.population": 12, "gp.generations": 2, "seed": 6},
            [
                (0.06000000000000001, 0.014583333333333335, 43.0),
                (0.05500000000000001, 0.011250000000000001, 23.166666666666668),
            ],
        ),
    }
    for name, (overrides, rows) in expected.items():
        scenario = load_scenario(SCENARIOS / "paper" / name).with_overrides(**overrides)
        state = Evolution(scenario, LocalBackend(scenario)).run()
        assert [(row["max"], row["mean"], row["size_mean"]) for row in state.logbook] == rows, name
        assert [row["evaluations"] for row in state.logbook] == [scenario.gp.population] * len(rows)


def test_the_paper_scenarios_use_the_paper_settings() -> None:
    for name in ("one_dog.yaml", "three_dogs.yaml"):
        gp = load_scenario(SCENARIOS / "paper" / name).gp
        paper = GP(generations=gp.generations)
        assert gp == paper and gp.tournament_size == 2 and not gp.shared_episodes and gp.islands == 1


# --- shared episodes and the cache ---


def test_shared_episodes_give_every_program_the_same_starts() -> None:
    scenario = make_scenario(episodes=5, seed=2, gp={"shared_episodes": True})
    simple = load_controller("simple-dog", scenario)
    other = program_from_text("pair(nfs_x, nfs_y)", scenario)
    fractions = generation_fractions(LocalBackend(scenario), scenario, [simple, other, simple], scenario.seed, 4)
    np.testing.assert_array_equal(fractions[0], fractions[2])  # same program, same starts: same fractions
    alone = generation_fractions(LocalBackend(scenario), scenario, [simple], scenario.seed, 4)
    np.testing.assert_array_equal(alone[0], fractions[0])  # the starts do not depend on who else runs
    independent = generation_fractions(
        LocalBackend(scenario), make_scenario(episodes=5, seed=2), [simple, simple], scenario.seed, 4
    )
    assert not np.array_equal(independent[0], independent[1])  # the paper's way: starts of its own


def test_identical_programs_are_evaluated_once() -> None:
    scenario = make_scenario(**SEARCH)
    evolution = Evolution(scenario, LocalBackend(scenario))
    state = evolution.start()
    state.population[5] = Individual(state.population[0])  # a clone, as crossover often makes
    evolution._evaluate(state, 0.0)
    distinct = {str(individual) for individual in state.population}
    assert state.logbook[-1]["evaluations"] == len(distinct) < len(state.population)
    assert state.population[5].fitness.values == state.population[0].fitness.values
    np.testing.assert_array_equal(state.population[5].cases, state.population[0].cases)


# --- the tie-break on pen time ---


def test_pen_time_counts_each_penned_sheep_from_its_frame_to_the_end() -> None:
    frames = np.array([[1, -1], [500, 3], [-1, -1]])  # 3 episodes of 2 sheep, 500 steps
    np.testing.assert_allclose(pen_time(frames, 500), [500 / 1000, (1 + 498) / 1000, 0.0])


def test_the_capture_frames_give_each_engines_captured_count() -> None:
    scenario = make_scenario(simulation={"steps": 300})
    dog = load_controller("simple-dog", scenario)
    for engine, episodes in (("kernel", 200), ("pymunk", 3)):
        result = run_episodes(scenario, dog, episodes, seed=4, engine=engine)
        assert result.captured.sum() > 0, engine
        np.testing.assert_array_equal(captured_counts(result.captured_at), result.captured)


def test_the_tie_break_is_each_programs_mean_pen_time_and_leaves_the_fraction_alone() -> None:
    plain = make_scenario(**SEARCH)
    timed = plain.with_overrides(**{"gp.tie_break": "pen_time"})
    untied = Evolution(plain, LocalBackend(plain)).start()
    tied = Evolution(timed, LocalBackend(timed)).start()
    programs = [encode(individual, language(timed)) for individual in tied.population]
    frames = generation_frames(LocalBackend(timed), timed, programs, timed.seed, 0)
    expected = pen_time(frames, timed.simulation.steps).mean(axis=1)
    assert len(set(expected)) > 2  # the population's dogs differ in pen time
    assert [i.fitness.values[0] for i in tied.population] == [i.fitness.values[0] for i in untied.population]
    assert [i.fitness.values[1] for i in tied.population] == expected.tolist()
    assert all(individual.fitness.values[1] == 0.0 for individual in untied.population)


def test_of_two_dogs_that_pen_as_many_sheep_the_sooner_wins_everywhere_fitnesses_compare() -> None:
    lang = language(make_scenario())
    small, large = tree_from_text("pair(dog_x, nfs_y)", lang), tree_from_text("pair(add(dog_x, 3.5), nfs_y)", lang)
    small.fitness.values, large.fitness.values = (0.5, 0.2), (0.5, 0.3)
    population = [small, large]
    rng = random.Random(0)
    assert tournament(population, 12, rng) is large  # drawing only `small` 12 times: 1 in 4096
    assert lexicographic_tournament(population, 12, rng) is large  # pen time before size
    assert tools.selBest(population, 1)[0] is large
    hall = tools.HallOfFame(1)
    hall.update(population)
    assert str(hall[0]) == str(large)
    large.fitness.values = (0.5, 0.2)  # no tie-break left: the smaller wins the lexicographic one
    assert lexicographic_tournament(population, 12, rng) is small


def test_the_tie_break_is_checked() -> None:
    with pytest.raises(ScenarioError, match=r"gp\.tie_break"):
        make_scenario(gp={"tie_break": "fastest"})


# --- screening ---


def test_screening_gives_the_fittest_share_every_episode_and_the_rest_the_first_ones() -> None:
    plain = make_scenario(**SEARCH).with_overrides(**{"gp.selection": "tournament", "simulation.steps": 400})
    scenario = plain.with_overrides(**{"gp.screen_episodes": 2, "gp.screen_share": 0.05, "gp.tie_break": "pen_time"})
    state = Evolution(scenario, LocalBackend(scenario)).start()
    lang, steps = language(scenario), scenario.simulation.steps
    distinct = list({str(individual): individual for individual in state.population}.values())
    programs = [encode(individual, lang) for individual in distinct]
    frames = generation_frames(LocalBackend(plain), plain, programs, plain.seed, 0)  # all 4 episodes each
    first = captured_counts(frames[:, :2]).mean(axis=1) / scenario.sheep.count
    cut = sorted(first, reverse=True)[math.ceil(0.05 * len(programs)) - 1]
    kept = {index for index, value in enumerate(first) if value >= cut}  # the fittest 5%, ties at the cut too
    assert math.ceil(0.05 * len(programs)) < len(kept) < len(programs)  # this population has ties at the cut
    for index, individual in enumerate(distinct):
        met = frames[index] if index in kept else frames[index, :2]
        fractions = captured_counts(met) / scenario.sheep.count
        assert individual.fitness.values == (fractions.mean(), pen_time(met, steps).mean()), index
        np.testing.assert_array_equal(individual.cases, captured_counts(frames[index, :2]) / scenario.sheep.count)
    assert state.logbook[-1]["evaluations"] == len(programs)


@pytest.mark.parametrize(
    ("gp", "episodes", "message"),
    [
        ({"screen_episodes": 2}, 4, r"gp\.screen_episodes: screening compares programs on the same starts"),
        ({"screen_episodes": 4, "shared_episodes": True}, 4, r"gp\.screen_episodes: must be < episodes \(4\)"),
        ({"screen_share": 0.0, "shared_episodes": True}, 4, r"gp\.screen_share"),
    ],
)
def test_screening_settings_are_checked(gp: dict, episodes: int, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        make_scenario(episodes=episodes, gp=gp)


# --- racing ---


def test_racing_measures_the_fittest_again_and_averages_all_their_episodes() -> None:
    plain = make_scenario(**SEARCH)
    raced = plain.with_overrides(**{"gp.race": 3, "gp.race_episodes": 5})
    before = Evolution(plain, LocalBackend(plain)).start()
    evolution = Evolution(raced, LocalBackend(raced))
    after = evolution.start()
    assert [str(i) for i in after.population] == [str(i) for i in before.population]  # racing draws nothing
    old = np.array([individual.fitness.values[0] for individual in before.population])
    new = np.array([individual.fitness.values[0] for individual in after.population])
    texts = [str(individual) for individual in before.population]
    fittest = list(dict.fromkeys(texts[i] for i in np.argsort(-old, kind="stable")))[:3]
    programs = [program_from_text(text, raced) for text in fittest]
    more = captured_fractions(evolution.backend, raced, programs, 5, raced.seed, race_stream(0), shared=True)
    expected = {text: (old[texts.index(text)] * 4 + row.sum()) / 9 for text, row in zip(fittest, more)}
    for text, value, was in zip(texts, new, old):
        assert value == expected.get(text, was)


def test_a_stalled_population_starts_again_and_the_hall_of_fame_keeps_its_best() -> None:
    scenario = make_scenario(**SEARCH).with_overrides(**{"gp.restart_after": 1, "gp.generations": 6})
    evolution = Evolution(scenario, LocalBackend(scenario))
    state = evolution.start()
    while state.generation + 1 < scenario.gp.generations:
        stalled = state.generation - state.lineage_gain >= 1
        best_before = state.hall_of_fame[0].fitness.values[0]
        rng = random.Random()
        rng.setstate(state.rng_state)
        fresh = [str(individual) for individual in initial_population(evolution.language, scenario.gp, rng)]
        evolution.advance(state)
        assert (state.generation in state.restarts) == stalled
        if stalled:  # a new initial population, drawn from the run's generator
            assert [str(individual) for individual in state.population] == fresh
            assert state.lineage_gain == state.generation
        assert state.hall_of_fame[0].fitness.values[0] >= best_before  # the best of every start is kept
    assert state.restarts, "a population of 24 stalls within 6 generations at restart_after 1"
    never = Evolution(scenario.with_overrides(**{"gp.restart_after": 0}), LocalBackend(scenario)).run()
    assert never.restarts == ()


@pytest.mark.parametrize("min_delta", [0.0, 0.01])
def test_a_stalled_validation_curve_stops_the_run_where_the_rule_says(min_delta: float) -> None:
    scenario = make_scenario(**SEARCH).with_overrides(
        **{
            "seed": 3,
            "simulation.steps": 400,
            "gp.population": 40,
            "gp.islands": 1,
            "gp.generations": 40,
            "gp.stop_after": 6,
            "gp.stop_episodes": 12,
            "gp.stop_min_delta": min_delta,
        }
    )
    evolution = Evolution(scenario, LocalBackend(scenario))
    bests: list[str] = []
    state = evolution.run(on_generation=[lambda current: bests.append(str(current.best))])
    programs = [program_from_text(text, scenario) for text in bests]
    # Each generation's best on the same 12 starts of the stop stream, measured here at once.
    expected = captured_fractions(evolution.backend, scenario, programs, 12, scenario.seed, STOP_STREAM, shared=True)
    assert state.curve == tuple(expected.mean(axis=1)) and len(set(state.curve)) > 3, "a curve that moves"
    assert stop_generation(state.curve, 6, min_delta) == state.generation < 39
    top = int(np.argmax(state.curve))  # the first generation at the highest point
    assert str(state.curve_leader) == bests[top]
    assert str(state.curve_leader) in [str(individual) for individual in evolution.candidates(state)]
    # Stopping changes nothing before it: the run equals a run of its length that never stops.
    never = scenario.with_overrides(**{"gp.stop_after": 0, "gp.generations": state.generation + 1})
    whole = Evolution(never, LocalBackend(scenario)).run()
    assert untimed(state.logbook) == untimed(whole.logbook)
    assert whole.curve == () and whole.curve_leader is None


def test_the_stop_rule_is_kerass_early_stopping_by_hand() -> None:
    curve = (0.1, 0.2, 0.205, 0.215, 0.3, 0.3, 0.3)
    assert [last_rise(curve[: g + 1], 0.0) for g in range(7)] == [0, 1, 2, 3, 4, 4, 4]
    assert [last_rise(curve[: g + 1], 0.01) for g in range(7)] == [0, 1, 1, 3, 4, 4, 4]  # 0.205 is no rise
    assert stop_generation(curve, 2, 0.0) == 6 and stop_generation(curve, 2, 0.01) == 6
    assert stop_generation(curve[:4], 2, 0.0) is None and stop_generation(curve[:4], 2, 0.06) == 3
    assert stop_generation((0.5, 0.5, 0.5), 1, 0.0) == 1  # equal is no rise


def test_a_run_that_stopped_early_says_so(tmp_path: Path) -> None:
    scenario = make_scenario(**SEARCH).with_overrides(
        **{"gp.stop_after": 2, "gp.stop_episodes": 8, "gp.generations": 40}
    )
    result = evolve(scenario, tmp_path / "run")
    curve = result.summary.validation_curve
    assert curve is not None and curve.stopped_early and curve.episodes == 8
    assert result.summary.generations == len(curve.values) == len(result.logbook) < 40
    assert len(curve.values) - 1 - curve.last_rise == 2 and curve.best == max(curve.values)
    assert curve.values.index(curve.best) == curve.best_generation
    stored = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert stored["validation_curve"]["values"] == curve.values
    again = evolve(scenario, tmp_path / "run", resume=True)  # a stopped run is finished: resuming re-finishes it
    assert again.summary.generations == result.summary.generations and again.best_text == result.best_text


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ({"stop_after": 5}, r"gp\.stop_after: coevolution has no validation curve"),
        ({"race": 4}, r"gp\.race: coevolution does not race its fittest on more episodes: give 0"),
        ({"restart_after": 40}, r"gp\.restart_after: coevolution does not restart a stalled population: give 0"),
        ({"readable": True}, r"gp\.readable: coevolution does not choose a readable dog: give false"),
        ({"tie_break": "pen_time"}, r"gp\.tie_break: coevolution does not break ties in fitness: give none"),
        ({"screen_episodes": 2, "shared_episodes": True}, r"gp\.screen_episodes: coevolution does not screen"),
    ],
)
def test_coevolution_refuses_the_one_sided_options(setting: dict, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        make_scenario(coevolution={"mode": "both"}, gp=setting)


# --- selection ---


def population_with_cases(cases: list[list[float]]) -> list[Individual]:
    lang = language(make_scenario())
    population = []
    for row in cases:
        individual = full_tree(lang, random.Random(len(population)), 1)
        individual.cases = np.array(row)
        individual.fitness.values = (float(np.mean(row)), 0.0)
        population.append(individual)
    return population


def test_lexicase_picks_specialists_a_mean_would_not() -> None:
    # Individual 3 has the best mean but is best on no episode; 0, 1 and 2 are each best on
    # one. Most of the population captures nothing, so every epsilon is 0.
    population = population_with_cases(
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.7], [0.6, 0.6, 0.6], *[[0.0, 0.0, 0.0]] * 3]
    )
    select = EpsilonLexicase(population, random.Random(0))
    assert not select.epsilon.any()
    chosen = {id(select()) for _ in range(300)}
    assert chosen == {id(population[0]), id(population[1]), id(population[2])}


def test_lexicase_epsilon_is_the_median_absolute_deviation() -> None:
    population = population_with_cases([[0.0, 1.0], [0.5, 1.0], [1.0, 1.0], [0.8, 0.2]])
    select = EpsilonLexicase(population, random.Random(0))
    np.testing.assert_allclose(select.epsilon, [0.25, 0.0])


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_double_tournament_prefers_the_smaller_winner(seed: int) -> None:
    lang = language(make_scenario())
    small, large = full_tree(lang, random.Random(1), 1), full_tree(lang, random.Random(2), 3)
    for individual in (small, large):
        individual.fitness.values = (0.5, 0.0)
    rng, replay = random.Random(seed), random.Random(seed)
    for _ in range(20):
        # Equal fitness: each fitness tournament returns its first draw. With parsimony_size
        # 2 the smaller of the two winners always wins.
        winners = [replay.choice([small, large]) for _ in range(4)][::2]
        replay.random()
        expected = small if small in winners else large
        assert double_tournament([small, large], 2, 2.0, rng) is expected


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), fitness=st.lists(st.sampled_from([0.25, 0.5]), min_size=4, max_size=4))
def test_lexicographic_tournament_breaks_fitness_ties_by_size(seed: int, fitness: list[float]) -> None:
    lang = language(make_scenario())
    population = [full_tree(lang, random.Random(i), 1 + i % 2) for i in range(4)]  # sizes 3, 7, 3, 7
    for individual, value in zip(population, fitness):
        individual.fitness.values = (value, 0.0)
    rng, replay = random.Random(seed), random.Random(seed)
    for _ in range(20):
        drawn = [replay.choice(population) for _ in range(3)]
        best = max(individual.fitness.values[0] for individual in drawn)
        fittest = [individual for individual in drawn if individual.fitness.values[0] == best]
        smallest = min(len(individual) for individual in fittest)
        expected = next(individual for individual in fittest if len(individual) == smallest)
        assert lexicographic_tournament(population, 3, rng) is expected


def test_constant_mutation_redraws_one_constant() -> None:
    scenario = make_scenario()
    lang = language(scenario)
    tree = tree_from_text("pair(add(dog_x, 3.5), mul(nfs_y, -2.0))", lang)
    mutated = mutate_constant(Individual(tree), lang, random.Random(4))
    changed = [i for i, (a, b) in enumerate(zip(tree, mutated)) if a.name != b.name]
    assert len(mutated) == len(tree) and len(changed) == 1 and lang.is_constant(mutated[changed[0]])
    no_constants = tree_from_text("pair(dog_x, nfs_y)", lang)
    assert str(mutate_constant(Individual(no_constants), lang, random.Random(4))) == str(no_constants)
    assert lang.is_constant(constant_node(1.0)) and not lang.is_constant(tree[2])


def test_breeding_counts_constant_mutations() -> None:
    scenario = make_scenario(gp={"p_mutation": 0.0, "p_constant_mutation": 1.0})
    lang = language(scenario)
    population = [full_tree(lang, random.Random(i), 2) for i in range(6)]
    for individual in population:
        individual.fitness.values = (0.1, 0.0)
    offspring, report = breed(population, 6, lang, scenario.gp, random.Random(0))
    assert (report.constant_mutations, report.mutations, report.crossovers) == (6, 0, 0)
    sizes = {len(parent) for parent in population}
    assert all(len(child) in sizes for child in offspring)  # a constant changed, nothing grown


# --- islands ---


def test_islands_migrate_their_best_in_a_ring() -> None:
    scenario = make_scenario(**SEARCH)
    evolution = Evolution(scenario, LocalBackend(scenario))
    state = evolution.start()
    islands = evolution._islands(state.population)
    assert [len(island) for island in islands] == [8, 8, 8]
    best = [tools.selBest(island, 2) for island in islands]
    worst = [tools.selWorst(island, 2) for island in islands]
    evolution.migrate(islands, 0)
    for source, target in ((0, 1), (1, 2), (2, 0)):
        ids = [id(individual) for individual in islands[target]]
        assert all(id(migrant) in ids for migrant in best[source])  # the fittest of the island before
        assert len(islands[target]) == 8
        assert sum(id(gone) in ids for gone in worst[target]) <= sum(gone in best[source] for gone in worst[target])
    unchanged = evolution._islands(state.population)
    evolution.migrate(unchanged, 1)  # not a migration generation
    assert [list(map(id, island)) for island in unchanged] == [
        list(map(id, island)) for island in evolution._islands(state.population)
    ]


def test_island_settings_are_checked() -> None:
    for gp, words in (
        ({"population": 10, "islands": 3}, "gp.islands: must divide the population"),
        ({"population": 12, "islands": 4, "migrants": 3}, "gp.migrants: must be <"),
        ({"selection": "lexicase"}, "gp.selection: lexicase compares episodes"),
        ({"p_mutation": 0.6, "p_constant_mutation": 0.5}, "gp.p_constant_mutation"),
        ({"readable": True, "validation_episodes": 0}, "gp.readable: choosing the readable dog needs"),
    ):
        with pytest.raises(ScenarioError, match=words):
            make_scenario(gp=gp)


# --- every option keeps the project's guarantees ---


@pytest.mark.parametrize("options", [SEARCH, READABLE], ids=["lexicase", "readable"])
def test_every_option_is_deterministic_whatever_the_threads(options: dict) -> None:
    scenario = make_scenario(**options)
    one = Evolution(scenario, LocalBackend(scenario, threads=1)).run()
    every = Evolution(scenario, LocalBackend(scenario)).run()
    assert trace(one) == trace(every)
    assert any(row["evaluations"] < scenario.gp.population for row in one.logbook)  # the cache hits


@pytest.mark.slow
def test_every_option_gives_the_local_run_on_dask() -> None:
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None)
    with cluster, Client(cluster) as client:
        for options in (SEARCH, READABLE):
            scenario = make_scenario(**options)
            local = Evolution(scenario, LocalBackend(scenario)).run()
            remote = Evolution(scenario, DaskBackend(scenario, client)).run()
            assert trace(remote) == trace(local) and remote.curve == local.curve


@pytest.mark.parametrize("options", [SEARCH, READABLE], ids=["lexicase", "readable"])
def test_every_option_resumes_exactly(tmp_path: Path, options: dict) -> None:
    scenario = make_scenario(**options)
    whole = evolve(scenario, tmp_path / "whole")
    evolve(scenario.with_overrides(**{"gp.generations": 2}), tmp_path / "parts")
    resumed = evolve(scenario, tmp_path / "parts", resume=True)
    assert resumed.logbook == [row | {"seconds": resumed.logbook[i]["seconds"]} for i, row in enumerate(whole.logbook)]
    assert resumed.best_text == whole.best_text and resumed.fitness == whole.fitness
    assert resumed.summary.readable == whole.summary.readable
