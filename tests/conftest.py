"""Shared fixtures of the world's test suite: scenarios, their constant arrays, and one
session-wide warm-up of the compiled kernel (numba compile time is the largest single
cost of the suite, so it is paid once; a test file whose tests all run it says
`pytestmark = pytest.mark.usefixtures("compiled")`). Helpers that are not fixtures live in
helpers.py."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from helpers import SCENARIOS, TINY, write_scenario

from evolution.studies import suite_cache
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.geometry import fence_rows, world_constants


@pytest.fixture(autouse=True)
def kept_suite_scores(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Each test keeps the suite command's scores in a folder of its own, not the user's cache."""
    folder = tmp_path / "kept-suite-scores"
    monkeypatch.setattr(suite_cache, "FOLDER", folder)
    return folder


@pytest.fixture(scope="session")
def compiled() -> None:
    """Compile (or load from numba's cache) the kernel and every rule it calls, once.

    Both the batch kernel and the rule functions called from Python reuse these
    compilations, so every test that touches compiled code depends on this fixture.
    """
    scenario = Scenario()
    for name in ("simple-dog", "rand-dog"):
        run_episodes(scenario, load_controller(name, scenario), 2, seed=0, trajectories=True)


@pytest.fixture(scope="session")
def scenario() -> Scenario:
    """The paper's one-dog scenario (all defaults)."""
    return Scenario()


@pytest.fixture(scope="session")
def multi_dog() -> Scenario:
    """The paper's three-dog scenario with every feature group (scenarios/paper/three_dogs.yaml)."""
    return load_scenario(SCENARIOS / "paper" / "three_dogs.yaml")


@pytest.fixture(scope="session")
def c(scenario: Scenario, compiled: None) -> np.ndarray:
    """World constants of the default scenario (the rules' `c`)."""
    return world_constants(scenario)


@pytest.fixture(scope="session")
def fences(scenario: Scenario) -> np.ndarray:
    """Inner (pen) fences of the default scenario."""
    return fence_rows(scenario)


@pytest.fixture(scope="session")
def world_of() -> Callable[[Scenario], tuple[np.ndarray, np.ndarray]]:
    """A function giving (constants, inner fences) of any scenario."""

    def world(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
        return world_constants(scenario), fence_rows(scenario)

    return world


@pytest.fixture
def tiny_file(tmp_path: Path) -> Path:
    """helpers.TINY as a scenario file in the test's folder."""
    return write_scenario(tmp_path, TINY)
