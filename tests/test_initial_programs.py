"""A warm start (`gp.initial_programs`, docs/world.md#search-options): the programs take the
places of the initial population's first draws, everything else drawn as without them; a
run starts from them and a restart does too; every bad entry is refused in one line, exit
status 2, before anything is written."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import yaml
from helpers import SCENARIOS, TINY, make_scenario, write_scenario
from test_coevolution import COEVOLVING, ONE_SIDED
from test_inputs import command_status

from evolution import LocalBackend, run, sweep
from evolution.gp.algorithm import Evolution
from evolution.gp.coevolution import Coevolution
from evolution.gp.operators import initial_population, seeded_trees
from evolution.gp.primitives import language
from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario

FOLLOWER = "pair(sub(nfs_x, dog_x), sub(nfs_y, dog_y))"
STILL = "pair(0.0, 0.0)"
GP = {"population": 12, "generations": 2, "max_depth": 6, "ramp_depth": 3}


def test_the_programs_take_the_first_places_and_the_draws_stay_what_they_were() -> None:
    scenario = make_scenario(gp={**GP, "initial_programs": [FOLLOWER, STILL]})
    lang = language(scenario)
    plain_rng, seeded_rng = random.Random(5), random.Random(5)
    plain = initial_population(lang, scenario.gp, plain_rng)
    seeded = initial_population(lang, scenario.gp, seeded_rng, seeded_trees(lang, scenario))
    assert [str(tree) for tree in seeded[:2]] == [FOLLOWER, STILL]
    assert [str(tree) for tree in seeded[2:]] == [str(tree) for tree in plain[2:]]
    assert seeded_rng.getstate() == plain_rng.getstate()


@pytest.mark.usefixtures("compiled")
def test_a_run_starts_from_them_and_a_restart_too(monkeypatch: pytest.MonkeyPatch) -> None:
    scenario = make_scenario(simulation={"steps": 200}, gp={**GP, "initial_programs": [FOLLOWER]})
    evolution = Evolution(scenario, LocalBackend(scenario))
    state = evolution.start()
    assert str(state.population[0]) == FOLLOWER
    assert FOLLOWER not in [str(tree) for tree in state.population[1:]]  # drawn, not copied
    monkeypatch.setattr(Evolution, "stalled", lambda self, state: True)
    evolution.advance(state)
    assert state.restarts == (1,) and str(state.population[0]) == FOLLOWER
    state.population[0][1] = state.population[1][1]  # the run's trees are its own copies
    assert str(evolution.seeded[0]) == FOLLOWER


@pytest.mark.parametrize(
    ("programs", "message"),
    [
        (["pair(sub(nope_x, dog_x), 0.0)"], "gp.initial_programs[0]: unknown name 'nope_x'"),
        ([STILL, "pair(com_x, 0.0)"], "gp.initial_programs[1]: unknown name 'com_x'"),  # not read here
        (["add(dog_x, 1.0)"], "gp.initial_programs[0]: the root must be 'pair(force_x, force_y)'"),
        (["pair(" + "neg(" * 6 + "dog_x" + ")" * 6 + ", 0.0)"], "gp.initial_programs[0]: depth 7, deeper than"),
        ([""], "gp.initial_programs.0: String should have at least 1 character"),
        ([STILL] * 13, "gp.initial_programs: 13 programs, more than the population"),
    ],
)
@pytest.mark.parametrize("command", ["run", "sweep"])
def test_a_bad_program_is_refused_in_one_line_naming_the_file_and_nothing_is_written(
    programs: list[str], message: str, command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_scenario(tmp_path, {"name": "seeded", "gp": {**GP, "initial_programs": programs}})
    main, options = (run.main, ["--quiet"]) if command == "run" else (sweep.main, ["--seeds", "0-1"])
    status, error = command_status(main, [str(path), *options, "--out", str(tmp_path / "out")], capsys)
    assert status == 2 and error.startswith(f"error: {path}") and message in error, error
    assert not (tmp_path / "out").exists()


@pytest.mark.usefixtures("compiled")
def test_coevolving_dogs_start_from_them_and_a_fixed_dog_refuses_them() -> None:
    coevolving = make_scenario(**{**COEVOLVING, "gp": {**TINY["gp"], "initial_programs": [FOLLOWER]}})
    state = Coevolution(coevolving, LocalBackend(coevolving)).start()
    assert str(state.dogs[0]) == FOLLOWER
    fixed = make_scenario(**{**ONE_SIDED, "gp": {**TINY["gp"], "initial_programs": [FOLLOWER]}})
    with pytest.raises(ProgramError, match=r"^gp.initial_programs: the dogs do not evolve here"):
        Coevolution(fixed, LocalBackend(fixed))


WARM_STARTS = sorted(
    path
    for path in SCENARIOS.rglob("*.yaml")
    if (yaml.safe_load(path.read_text(encoding="utf-8")).get("gp") or {}).get("initial_programs")
)


@pytest.mark.usefixtures("compiled")
@pytest.mark.parametrize("path", WARM_STARTS, ids=lambda p: str(p.relative_to(SCENARIOS)))
def test_every_shipped_warm_start_herds_as_the_heuristic_it_follows(path: Path) -> None:
    """Each shipped warm start steers at Strömbom's target (its file says so), so it must herd
    about as Strömbom does. A program written in the wrong frame (an offset taken twice in a
    relative frame) captures nothing, and a run started from it is not started from Strömbom."""
    scenario = load_scenario(path)
    episodes = 200
    strombom = run_episodes(scenario, load_controller("strombom", scenario), episodes).mean
    for text in scenario.gp.initial_programs:
        warm = run_episodes(scenario, program_from_text(text, scenario), episodes).mean
        assert warm >= 0.9 * strombom, (text, warm, strombom)
