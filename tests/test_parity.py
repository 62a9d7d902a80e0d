"""The parity study (evolution/studies/parity.py): which worlds share a baseline, which best
program each scenario gets, its arithmetic, table and check; and, slow, the engines agreeing
once pymunk's fences are as thin as the kernel's rule (docs/world.md#the-pymunk-engine)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from evolution.runs.errors import RunError
from evolution.studies import divergence, parity
from shepherd_pymunk import load_controller, load_scenario, run_episodes

REPOSITORY = Path(__file__).resolve().parent.parent


def scenario(path: str):
    return load_scenario(REPOSITORY / path)


def test_scenarios_that_differ_only_in_search_or_view_share_a_world() -> None:
    paper = parity.world_key(scenario("scenarios/paper/one_dog.yaml"))
    assert parity.world_key(scenario("scenarios/one_dog.yaml")) == paper  # racing, restarts, relative features
    # The coevolution scenario's world is the placements' (issue 18's decision: the pen drawn per
    # episode); its sheep program settings are unused by the baselines.
    placements = parity.world_key(scenario("scenarios/future/placements/placements_one_dog.yaml"))
    assert parity.world_key(scenario("scenarios/coevolution/one_dog.yaml")) == placements != paper
    assert parity.world_key(scenario("scenarios/future/vision/vision_20_one_dog.yaml")) != paper
    assert parity.world_key(scenario("scenarios/future/pens/top_fence_open_down_one_dog.yaml")) != paper
    assert parity.world_key(scenario("scenarios/paper/three_dogs.yaml")) != paper


def test_a_scenario_gets_the_reproductions_program_or_its_sweeps_best_seed() -> None:
    paths = ["scenarios/paper/one_dog.yaml", "scenarios/future/vision/vision_20_one_dog.yaml"]
    programs = parity.best_programs({path: scenario(path) for path in paths})
    text, where = programs["scenarios/paper/one_dog.yaml"]
    assert where == "docs/reproduction/one_dog_best.txt"
    assert text == (REPOSITORY / where).read_text(encoding="utf-8").strip()
    # The sweep's seeds have means 0.320, 0.615, 0.270, 0.607: seed 1 is its best.
    _, where = programs["scenarios/future/vision/vision_20_one_dog.yaml"]
    assert where == "docs/sweeps/future/vision_20_one_dog/sweep.json seed 1"


def test_apart_is_the_difference_over_the_combined_standard_error() -> None:
    assert parity.apart({"mean": 0.5, "sem": 0.03}, {"mean": 0.6, "sem": 0.04}) == pytest.approx(2.0)
    assert parity.apart({"mean": 0.6, "sem": 0.04}, {"mean": 0.5, "sem": 0.03}) == pytest.approx(-2.0)
    assert parity.apart({"mean": 1.0, "sem": 0.0}, {"mean": 1.0, "sem": 0.0}) == 0.0


def _row(scenarios: list[str], controller: str, kernel: float, pymunk: float, thin: float | None) -> dict:
    estimate = {"mean": kernel, "sem": 0.003, "seconds": 1.0}
    measured = {"mean": pymunk, "sem": 0.004, "seconds": 9.0}
    row = {"scenarios": scenarios, "controller": controller, "source": "baseline", "program": None}
    row |= {"kernel": estimate, "pymunk": measured, "apart": parity.apart(estimate, measured)}
    row["thin_fences"] = None if thin is None else {"mean": thin, "sem": 0.004, "seconds": 30.0}
    if thin is not None:
        row["thin_fences"]["apart"] = parity.apart(estimate, row["thin_fences"])
    row["cause"] = parity.FENCE_THICKNESS if thin is not None and abs(row["thin_fences"]["apart"]) <= 3 else None
    return row


def _data(rows: list[dict], skipped: list[dict] | None = None) -> dict:
    return {"episodes": 400, "seed": 0, "flagged": 3.0, "cells": rows, "skipped": skipped or []}


def test_the_table_shows_each_cell_its_gap_and_the_cause_the_experiment_names() -> None:
    rows = [
        _row(["a.yaml", "b.yaml"], "strombom", 0.947, 0.977, 0.950),  # 0.03 over 0.005: +6 SE; thin -> +0.6
        _row(["c.yaml"], "simple-dog", 0.60, 0.62, None),
        _row(["d.yaml"], "strombom", 0.50, 0.60, 0.58),  # thin still +16 SE: not named
    ]
    table = parity.parity_table(_data(rows, [{"scenario": "e.yaml", "controller": "simple-dog", "reason": "why"}]))
    lines = table.splitlines()
    assert lines[0] == "400 episodes per engine and cell, seed 0; a cause is looked for beyond 3 SE."
    assert lines[4] == (
        "| a.yaml (+1) | strombom | 0.9470 ± 0.0030 | 0.9770 ± 0.0040 | +6.0 | fence thickness "
        "(thin fences: pymunk 0.9500 ± 0.0040, +0.6 SE from the kernel) |"
    )
    assert lines[5] == "| c.yaml | simple-dog | 0.6000 ± 0.0030 | 0.6200 ± 0.0040 | +4.0 |  |"
    assert lines[6].endswith("| +20.0 | not named (thin fences: pymunk 0.5800 ± 0.0040, +16.0 SE from the kernel) |")
    assert "- a.yaml, b.yaml" in lines
    assert lines[-1] == "- e.yaml, simple-dog: why"


def test_check_names_the_shipped_scenarios_the_json_leaves_out(tmp_path: Path, capsys) -> None:
    shipped = parity.shipped_scenarios()
    assert "scenarios/paper/one_dog.yaml" in shipped and len(shipped) > 50
    data = _data([_row(shipped[:-1], "strombom", 0.9, 0.9, None)])
    assert parity.uncovered(data) == shipped[-1:]
    path = tmp_path / "parity.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    assert parity.check(path) == 1
    assert shipped[-1] in capsys.readouterr().out
    data["skipped"] = [{"scenario": shipped[-1], "controller": "strombom", "reason": "why"}]
    assert parity.uncovered(data) == []


def test_bad_input_is_one_line_naming_it(tmp_path: Path) -> None:
    with pytest.raises(RunError, match="--episodes: must be >= 1"):
        parity.main(["--episodes", "0", "--out", str(tmp_path / "p.json")])
    wrong = tmp_path / "wrong.json"
    wrong.write_text("[1, 2]", encoding="utf-8")
    with pytest.raises(RunError, match="not the parity study's json"):
        parity.main(["--check", "--out", str(wrong)])
    assert not (tmp_path / "p.json").exists()


def test_the_committed_json_covers_every_shipped_scenario_and_the_page_shows_it() -> None:
    assert parity.check(parity.DATA) == 0


# Fence-heavy worlds, with episodes enough that the present gap between the kernel and pymunk
# with its default fences fails 3 SE, while with thin fences the engines agree (seed 31: three
# Strömbom dogs +6.2 SE by default, -2.4 thin; vision 20 +4.3, +0.0; three dogs in pens moved
# per episode, the placements, +5.8, +0.1; docs/results/parity.md).
FENCE_HEAVY = (
    ("scenarios/paper/three_dogs.yaml", 200),
    ("scenarios/future/vision/vision_20_one_dog.yaml", 300),
    ("scenarios/future/placements/placements_three_dogs.yaml", 300),
)


@pytest.mark.slow
@pytest.mark.parametrize(("path", "episodes"), FENCE_HEAVY)
def test_strombom_herds_alike_in_both_engines_once_pymunk_fences_are_thin(path: str, episodes: int) -> None:
    world = scenario(path)
    thin = world.with_overrides(**parity.THIN_FENCES)
    kernel = run_episodes(world, load_controller("strombom", world), episodes, seed=31, engine="kernel")
    pymunk = run_episodes(thin, load_controller("strombom", thin), episodes, seed=31, engine="pymunk")
    measured = ({"mean": kernel.mean, "sem": kernel.sem}, {"mean": pymunk.mean, "sem": pymunk.sem})
    assert abs(parity.apart(*measured)) < parity.FLAGGED, measured


def test_fence_distance_counts_the_field_sides_and_the_pen_fence_as_a_segment() -> None:
    paper = scenario("scenarios/paper/one_dog.yaml")  # its one inner fence: x = 25 for y < 25
    assert divergence.fence_distance(paper, np.array([3.0, 50.0])) == pytest.approx(3.0)
    assert divergence.fence_distance(paper, np.array([26.0, 10.0])) == pytest.approx(1.0)
    assert divergence.fence_distance(paper, np.array([25.3, 25.4])) == pytest.approx(0.5)  # past its end
    assert divergence.fence_distance(paper, np.array([40.0, 60.0])) == pytest.approx(math.hypot(15.0, 35.0))  # its end


def test_the_engines_play_alike_until_pymunk_meets_a_fence() -> None:
    # Every rule but fence contact is shared: each episode parts where pymunk could touch a fence.
    paper = scenario("scenarios/paper/three_dogs.yaml")
    found = divergence.partings(paper, "strombom", 4, seed=5)
    assert all(p is not None and p.frame >= 1 and p.fence <= p.reach for p in found), found


@pytest.mark.parametrize(
    ("pymunk", "thin_mean", "cause"),
    [
        (0.905, None, None),  # 1 SE apart: no third measurement
        (0.95, 0.902, parity.FENCE_THICKNESS),  # 10 SE apart, thin fences 0.4 SE: the cause is named
        (0.95, 0.95, None),  # thin fences do not close it: no cause named
    ],
)
def test_a_cell_beyond_three_se_is_measured_with_thin_fences(
    pymunk: float, thin_mean: float | None, cause: str | None, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls = []

    def measured(_scenario, _cell, engine: str, _episodes: int, thin: bool = False) -> dict:
        calls.append((engine, thin))
        mean = 0.9 if engine == "kernel" else thin_mean if thin else pymunk
        return {"mean": mean, "sem": 0.003 if engine == "kernel" else 0.004, "seconds": 1.0}

    monkeypatch.setattr(parity, "_measure", measured)
    row = parity.measure_cell(parity.Cell(("scenarios/paper/one_dog.yaml",), "strombom", "baseline"), 10)
    assert calls == [("kernel", False), ("pymunk", False)] + ([("pymunk", True)] if thin_mean is not None else [])
    assert row["apart"] == pytest.approx((pymunk - 0.9) / 0.005)
    assert row["cause"] == cause
    assert (row["thin_fences"] is None) == (thin_mean is None)


def test_the_departure_table_lists_the_cells_beyond_the_flag() -> None:
    rows = [_row(["a.yaml"], "strombom", 0.947, 0.977, 0.950), _row(["c.yaml"], "simple-dog", 0.60, 0.61, None)]
    lines = parity.departure_table(_data(rows)).splitlines()
    assert lines[2:] == ["| a.yaml | strombom | 0.947 | 0.977 | +0.030 | +6.0 | +0.6 |"]


def test_missing_names_a_new_scenario_that_shares_a_kept_row_s_world() -> None:
    """`--missing` measures nothing for a scenario whose world a kept row already measured
    (only what its dogs see differs), and the row then names it: the json covers it."""
    kept = {"controller": "strombom", "scenarios": ["scenarios/one_dog.yaml"], "kernel": {}}
    plan = [
        parity.Cell(("scenarios/one_dog.yaml", "scenarios/general/frame/paper_one_dog.yaml"), "strombom", "baseline"),
        parity.Cell(("scenarios/one_dog.yaml",), "simple-dog", "baseline"),
    ]
    row = parity._with_its_world(kept, plan)
    assert row["scenarios"] == ["scenarios/one_dog.yaml", "scenarios/general/frame/paper_one_dog.yaml"]
    assert parity._with_its_world({**kept, "controller": "rand-dog"}, plan)["scenarios"] == ["scenarios/one_dog.yaml"]


def test_missing_measures_again_a_best_program_that_is_no_longer_its_scenario_s_best() -> None:
    """A sweep evolved again has another best: `--missing` drops the kept row of the old one
    (and so measures the new), and keeps a baseline's row and a best program's that still is."""
    kept = {"controller": "best program", "scenarios": ["scenarios/x.yaml"], "program": "pair(dog_x, dog_y)"}
    same = parity.Cell(("scenarios/x.yaml",), "best program", "sweep.json seed 0", "pair(dog_x, dog_y)")
    other = parity.Cell(("scenarios/x.yaml",), "best program", "sweep.json seed 1", "pair(dog_y, dog_x)")
    assert parity._still_current(kept, [same])
    assert not parity._still_current(kept, [other])
    assert not parity._still_current(kept, [])  # the sweep is gone
    assert parity._still_current({"controller": "strombom", "scenarios": ["scenarios/x.yaml"]}, [other])


def test_missing_measures_a_best_program_of_a_scenario_whose_baselines_are_kept() -> None:
    """A sweep committed after its scenario's baselines were measured: its best's cell is new."""
    baseline = {"controller": "strombom", "scenarios": ["scenarios/x.yaml", "scenarios/y.yaml"]}
    best = parity.Cell(("scenarios/y.yaml",), "best program", "docs/sweeps/y/sweep.json seed 2", "pair(1.0, 0.0)")
    assert not parity._measured(best, [baseline])
    assert parity._measured(best, [{"controller": "best program", "scenarios": ["scenarios/y.yaml"]}])
    assert parity._measured(parity.Cell(("scenarios/y.yaml",), "strombom", "baseline"), [baseline])
    assert not parity._measured(parity.Cell(("scenarios/z.yaml",), "strombom", "baseline"), [baseline])
