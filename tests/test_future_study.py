"""The future study's memory of measurements (evolution.studies.future): what it reuses,
what it measures again, and what a dry run only counts."""

from __future__ import annotations

import math

import pytest
from helpers import make_scenario

from evolution.studies import future


@pytest.mark.usefixtures("compiled")
def test_a_measurement_is_reused_for_the_same_world_and_made_again_for_another() -> None:
    measure = future.Measurements(episodes=3, previous={})
    scenario = make_scenario(simulation={"steps": 30})
    first = measure(scenario, "simple-dog")
    # Another name, or a default written out, measures the same thing: the same key.
    assert measure(scenario.with_overrides(name="renamed", **{"gp.max_size": None}), "simple-dog") == first
    assert len(measure.measured) == 1
    measure(scenario.with_overrides(**{"sheep.count": 5}), "simple-dog")
    measure(scenario, "simple-dog", seed=1)
    assert len(measure.measured) == 3
    again = future.Measurements(episodes=3, previous=measure.measured)
    assert again(scenario, "simple-dog") == first and len(again.measured) == 3


@pytest.mark.usefixtures("compiled")
def test_a_dry_run_measures_nothing_and_counts_what_it_would_measure() -> None:
    scenario = make_scenario(simulation={"steps": 30})
    kept = future.Measurements(episodes=3, previous={})
    first = kept(scenario, "simple-dog")
    dry = future.Measurements(episodes=3, previous=kept.measured, dry=True)
    assert dry(scenario, "simple-dog") == first
    assert math.isnan(dry(scenario, "strombom")["mean"])
    assert (len(dry.reused), len(dry.to_make)) == (1, 1)
    assert dry.measured == kept.measured  # nothing added: a dry run writes nothing
