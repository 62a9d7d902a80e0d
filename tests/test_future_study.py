"""tools/future_study.py's memory of measurements: what it reuses and what it measures again."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest
from helpers import make_scenario

TOOLS = Path(__file__).resolve().parent.parent / "tools"


def _study():
    spec = importlib.util.spec_from_file_location("future_study", TOOLS / "future_study.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.usefixtures("compiled")
def test_a_measurement_is_reused_for_the_same_world_and_made_again_for_another() -> None:
    measure = _study().Measurements(episodes=3, previous={})
    scenario = make_scenario(simulation={"steps": 30})
    first = measure(scenario, "simple-dog")
    # Another name, or a default written out, measures the same thing: the same key.
    assert measure(scenario.with_overrides(name="renamed", **{"gp.max_size": None}), "simple-dog") == first
    assert len(measure.measured) == 1
    measure(scenario.with_overrides(**{"sheep.count": 5}), "simple-dog")
    measure(scenario, "simple-dog", seed=1)
    assert len(measure.measured) == 3
    again = _study().Measurements(episodes=3, previous=measure.measured)
    assert again(scenario, "simple-dog") == first and len(again.measured) == 3
