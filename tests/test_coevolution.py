"""Coevolution (docs/world.md#coevolution): the pairings measure what the engines measure,
sheep score one minus the dogs', the opponents are the champions and the hall of fame, a run
is determined by its seed whether resumed or run on other thread counts, it writes its
measures, and bad input is one line and exit 2."""

from __future__ import annotations

import csv
import json
import random
from collections.abc import Iterator
from pathlib import Path

import numba
import numpy as np
import pytest
from helpers import TINY, untimed, write_scenario

from evolution import evolve, run, sweep
from evolution.cli import run_command
from evolution.gp.coevolution import Coevolution, episode_plan, pairing_fractions
from evolution.gp.fitness import DaskBackend, LocalBackend
from evolution.gp.streams import generation_stream
from shepherd_pymunk.controllers.kinds import PaperSheep
from shepherd_pymunk.controllers.loading import load_controller, sheep_program_from_text
from shepherd_pymunk.engines.simulate import run_episodes, simulate
from shepherd_pymunk.scenario.schema import Scenario, parse_scenario
from shepherd_pymunk.world.rng import episode_seeds

pytestmark = pytest.mark.usefixtures("compiled")

#: helpers.TINY (a run of seconds) with a coevolution section, its CIAO table small.
COEVOLVING = {**TINY, "coevolution": {"ciao_every": 1, "ciao_episodes": 20}}
ONE_SIDED = {**TINY, "coevolution": {"mode": "sheep", "dog": "simple-dog", "dog_opponents": 1, "ciao_episodes": 20}}


def scenario_of(data: dict) -> Scenario:
    return parse_scenario(data, source="<test>")


def co_trace(result) -> tuple[list, str, str, list]:
    """What a coevolution run computed: its logbook without timings, its best pair and the
    final measures of summary.json."""
    summary = json.loads((result.run / "summary.json").read_text(encoding="utf-8"))
    return untimed(result.logbook), summary["best_dog"], summary["best_sheep"], summary["dog_vs_best_sheep"]


@pytest.fixture()
def all_threads() -> Iterator[None]:
    """Give numba back all its threads after the test (`workers` sets them)."""
    yield
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)


def test_pairing_fractions_are_the_engines_episodes() -> None:
    scenario = scenario_of({**TINY, "simulation": {"steps": 300}})
    dog = load_controller("simple-dog", scenario)
    flee = sheep_program_from_text("pair(neg(ndog_x), neg(ndog_y))", scenario)
    seeds = episode_seeds(3, 6)
    fractions = pairing_fractions(
        LocalBackend(scenario), scenario, [dog], [PaperSheep(), flee], [(0, 1), (0, 0)], seeds
    )
    for row, sheep in zip(fractions, (flee, PaperSheep())):
        alone = run_episodes(scenario, dog, 6, seed=3, sheep=sheep)
        assert row.tolist() == alone.fractions.tolist()


def test_each_individual_meets_its_opponents_in_turn_on_the_shared_starts() -> None:
    seeds = np.array([11, 12, 13, 14, 15], dtype=np.uint64)
    individual, opponent, starts = episode_plan(2, 2, seeds)
    assert individual.tolist() == [0] * 5 + [1] * 5
    assert opponent.tolist() == [0, 1, 0, 1, 0] * 2
    assert starts.tolist() == [11, 12, 13, 14, 15] * 2


def test_fitness_is_the_mean_over_the_plans_episodes(tmp_path: Path) -> None:
    """A generation's fitnesses, recomputed from the engine episode by episode."""
    scenario = scenario_of({**ONE_SIDED, "gp": {**TINY["gp"], "generations": 1}})
    coevolution = Coevolution(scenario, LocalBackend(scenario))
    state = coevolution.start()
    dog = load_controller("simple-dog", scenario)
    seeds = episode_seeds(scenario.seed, scenario.episodes, generation_stream(0))
    for individual in state.sheep[:3]:
        sheep = coevolution.programs([str(individual)], "sheep")[0]
        captured = [run_episodes_from(scenario, dog, sheep, seed) for seed in seeds]
        assert individual.fitness.values[0] == pytest.approx(1 - np.mean(captured) / scenario.sheep.count, abs=1e-12)


def run_episodes_from(scenario: Scenario, dog, sheep, seed: np.uint64) -> int:
    """Sheep captured in the one episode of `seed`."""
    return int(simulate(scenario, [dog], np.zeros(1, dtype=np.int64), np.array([seed]), sheep=[sheep]).captured[0])


def test_with_paper_sheep_every_dog_also_meets_the_papers_sheep_last() -> None:
    """With one sheep opponent (the champion of the generation before) and the paper's sheep,
    a dog's two episodes are against the champion, then the paper's sheep."""
    section = {**COEVOLVING["coevolution"], "sheep_opponents": 1, "paper_sheep": True}
    scenario = scenario_of({**COEVOLVING, "coevolution": section})
    coevolution = Coevolution(scenario, LocalBackend(scenario))
    state = coevolution.start()
    champion = coevolution.programs([state.champions["sheep"][0]], "sheep")[0]
    coevolution.advance(state)
    seeds = episode_seeds(scenario.seed, scenario.episodes, generation_stream(1))
    for individual in state.dogs:
        dog = coevolution.programs([str(individual)], "dog")[0]
        captured = [
            run_episodes_from(scenario, dog, sheep, seed) for sheep, seed in zip((champion, PaperSheep()), seeds)
        ]
        assert individual.fitness.values[0] == pytest.approx(np.mean(captured) / scenario.sheep.count, abs=1e-12)


def test_sheep_score_one_minus_the_fixed_dogs_captures(tmp_path: Path) -> None:
    result = evolve(scenario_of(ONE_SIDED), tmp_path / "run")
    for row in result.logbook:
        assert row["dog_mean"] == pytest.approx(1.0 - row["sheep_mean"], abs=1e-12)
    assert (tmp_path / "run" / "best_dog.txt").read_text(encoding="utf-8") == (
        load_controller("simple-dog", scenario_of(ONE_SIDED)).text + "\n"
    )


def test_the_opponents_are_the_champion_and_hall_of_fame_members() -> None:
    scenario = scenario_of({**COEVOLVING, "episodes": 3, "coevolution": {"sheep_opponents": 3, "hall_of_fame": 4}})
    coevolution = Coevolution(scenario, LocalBackend(scenario))
    state = coevolution.start()
    for _ in range(5):
        coevolution.advance(state)
    rng = random.Random(1)
    chosen = coevolution.opponents(state, "sheep", state.sheep, rng)
    assert chosen[0] == state.champions["sheep"][-1]
    hall = state.hall_of_fame("sheep", 4)
    assert set(chosen[1:]) <= set(hall) - {chosen[0]} and len(set(chosen)) == len(chosen)
    assert len(chosen) == min(3, len(hall) + (chosen[0] not in hall))


def test_the_sheep_population_has_its_own_size_and_its_default_is_the_dogs() -> None:
    """`coevolution.sheep_population` sizes the sheep side alone, and given as gp.population it
    is the run left without it, generation by generation."""

    def run_of(section: dict) -> Coevolution:
        scenario = scenario_of({**COEVOLVING, "coevolution": {**COEVOLVING["coevolution"], **section}})
        coevolution = Coevolution(scenario, LocalBackend(scenario))
        states = [coevolution.start()]
        for _ in range(2):
            coevolution.advance(states[-1])
        return states[-1]

    small = run_of({"sheep_population": 5})
    assert (len(small.dogs), len(small.sheep)) == (8, 5)
    assert all(individual.fitness.valid for individual in small.sheep)
    default, given = run_of({}), run_of({"sheep_population": 8})
    assert untimed(default.logbook) == untimed(given.logbook)
    assert default.champions == given.champions


def test_a_run_writes_its_measures(tmp_path: Path) -> None:
    result = evolve(scenario_of(COEVOLVING), tmp_path / "run")
    folder = tmp_path / "run"
    names = ("best_dog.txt", "best_sheep.txt", "ciao.csv", "ciao.png", "master.csv", "master.png", "best.rrd")
    for name in (*names, "summary.json", "halloffame_dog.txt", "halloffame_sheep.txt"):
        assert (folder / name).is_file(), name
    with open(folder / "ciao.csv", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == ["dog \\ sheep", "0", "1", "2"] and len(rows) == 4
    table = np.array([[float(value) for value in row[1:]] for row in rows[1:]])
    np.testing.assert_allclose(table, result.ciao, atol=1e-6)
    with open(folder / "master.csv", encoding="utf-8") as handle:
        master = list(csv.DictReader(handle))
    np.testing.assert_allclose([float(row["dog"]) for row in master], result.ciao.mean(axis=1), atol=1e-6)
    np.testing.assert_allclose([float(row["sheep"]) for row in master], 1 - result.ciao.mean(axis=0), atol=1e-6)
    # generations 0, 1, 2: the first quarter is generation 0, the last generation 2
    quarters = json.loads((folder / "summary.json").read_text(encoding="utf-8"))["master_quarters"]
    assert quarters["dog"] == pytest.approx([result.ciao[0].mean(), result.ciao[2].mean()])
    assert quarters["sheep"] == pytest.approx([1 - result.ciao[:, 0].mean(), 1 - result.ciao[:, 2].mean()])


@pytest.mark.usefixtures("all_threads")
def test_the_seed_decides_and_resume_and_workers_do_not(tmp_path: Path) -> None:
    scenario = scenario_of(COEVOLVING)
    whole = evolve(scenario, tmp_path / "whole")
    again = evolve(scenario, tmp_path / "again", workers=1)
    stopped = scenario.with_overrides(**{"gp.generations": 2})
    evolve(stopped, tmp_path / "resumed")
    resumed = evolve(scenario, tmp_path / "resumed", resume=True, workers=2)
    assert co_trace(again) == co_trace(whole) == co_trace(resumed)
    np.testing.assert_array_equal(resumed.ciao, whole.ciao)
    kept = {path.name: (path.stat().st_mtime_ns, path.read_bytes()) for path in resumed.run.iterdir()}
    finished = evolve(scenario, resumed.run, resume=True)  # finished: read back, nothing written
    assert finished.summary == resumed.summary and finished.logbook == resumed.logbook
    np.testing.assert_allclose(finished.ciao, resumed.ciao, atol=5e-7)  # as ciao.csv rounds it
    assert kept == {path.name: (path.stat().st_mtime_ns, path.read_bytes()) for path in resumed.run.iterdir()}
    other = evolve(scenario.with_overrides(seed=1), tmp_path / "other")
    assert co_trace(other) != co_trace(whole)


@pytest.mark.slow
def test_a_dask_cluster_gives_the_local_coevolution() -> None:
    from dask.distributed import Client, LocalCluster

    scenario = scenario_of(COEVOLVING)
    local = Coevolution(scenario, LocalBackend(scenario)).run()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None)
    with cluster, Client(cluster) as client:
        remote = Coevolution(scenario, DaskBackend(scenario, client)).run()
    assert untimed(remote.logbook) == untimed(local.logbook) and remote.champions == local.champions


@pytest.mark.parametrize(
    ("section", "message"),
    [
        ({"mode": "sheep"}, "coevolution.dog: required with mode: sheep"),
        ({"sheep_opponents": 0}, "coevolution.sheep_opponents: must be >= 1"),
        ({"dog_opponents": 51}, "coevolution.dog_opponents: must be <= 50"),
        ({"sheep_opponents": 3}, "coevolution.sheep_opponents: must be at most the sheep's population and episodes"),
        ({"dog_opponents": 3}, "coevolution.dog_opponents: must be at most gp.population and episodes (2)"),
        (
            {"paper_sheep": True},
            "sheep_opponents: must be at most the sheep's population and episodes less the paper's sheep (1)",
        ),
        ({"paper_sheep": "yes please"}, "coevolution.paper_sheep: must be a valid boolean"),
        ({"sheep_population": 1}, "coevolution.sheep_population: must be >= 2"),
        ({"sheep_population": 2}, "sheep_population: must be above gp.elites (1) and at least gp.tournament_size (3)"),
        ({"mode": "sheep", "dog": "missing.txt", "dog_opponents": 1}, "missing.txt: cannot read program"),
        ({"mode": "both", "dog": "simple-dog"}, "coevolution.dog: only with mode: sheep"),
        ({"opponents": 2}, "coevolution.opponents: unknown key"),
    ],
)
def test_bad_coevolution_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], section: dict, message: str
) -> None:
    path = write_scenario(tmp_path, {**TINY, "coevolution": section})
    with pytest.raises(SystemExit) as caught:
        run_command(run.main, [str(path), "--out", str(tmp_path / "out"), "--quiet"])
    assert caught.value.code == 2
    error = capsys.readouterr().err
    assert error.startswith("error: ") and message in error and error.count("\n") == 1, error
    assert not (tmp_path / "out").exists()


def test_a_sweep_of_a_coevolution_scenario_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_scenario(tmp_path, COEVOLVING)
    with pytest.raises(SystemExit) as caught:
        run_command(sweep.main, [str(path), "--seeds", "0-1", "--out", str(tmp_path / "out")])
    assert caught.value.code == 2
    error = capsys.readouterr().err
    assert error.startswith("error: tiny: a coevolution scenario is not swept yet") and error.count("\n") == 1
    assert not (tmp_path / "out").exists()
