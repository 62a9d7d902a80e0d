"""The coevolution study's arithmetic (evolution/studies/coevolution.py): which flocks a dog
never met, the cross table's medians, what a fixed dog lost, and a run's contested generations."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from evolution.runs.errors import RunError
from evolution.studies import coevolution


def cell(dog: str, sheep: str, mean: float) -> dict:
    return {"dog": dog, "sheep": sheep, "mean": mean, "sem": 0.001}


ROWS = [
    cell("coevolved, seed 0", "paper", 0.9),
    cell("coevolved, seed 0", "seed 0", 0.1),  # its own run's flock: met
    cell("coevolved, seed 0", "seed 1", 0.5),
    cell("coevolved, seed 0", "seed 2", 0.7),
    cell("strombom", "paper", 0.8),
    cell("strombom", "seed 0", 0.2),
    cell("strombom", "seed 1", 0.3),
    cell("strombom", "seed 2", 0.4),
]


def test_a_coevolved_dog_never_met_the_other_runs_flocks_a_fixed_dog_never_met_any() -> None:
    assert coevolution.never_met(ROWS, "coevolved, seed 0") == [0.5, 0.7]
    assert coevolution.never_met(ROWS, "strombom") == [0.2, 0.3, 0.4]


def test_the_cross_table_gives_each_dog_its_median_over_the_flocks_it_never_met() -> None:
    table = coevolution.cross_table({"groups": {"one_dog": {"cross": ROWS}}}, "one_dog").splitlines()
    assert (
        table[0]
        == "| dog | paper's sheep | sheep of seed 0 | sheep of seed 1 | sheep of seed 2 | median, sheep never met |"
    )
    assert table[2].endswith("| 0.600 |") and table[3].endswith("| 0.300 |")


BORROWED = [
    *ROWS,
    cell("coevolved, seed 0", "seed 0, not seeded", 0.2),  # another group's runs: never met
    cell("coevolved, seed 0", "seed 1, not seeded", 0.4),
    cell("strombom", "seed 0, not seeded", 0.6),
    cell("strombom", "seed 1, not seeded", 0.8),
]


def test_another_groups_flocks_are_kept_apart_from_the_groups_own() -> None:
    assert coevolution.never_met(BORROWED, "coevolved, seed 0") == [0.5, 0.7]
    assert coevolution.other_groups_flocks(BORROWED, "coevolved, seed 0") == [0.2, 0.4]
    table = coevolution.cross_table({"groups": {"three_dogs_seeded": {"cross": BORROWED}}}, "three_dogs_seeded")
    lines = table.splitlines()
    assert lines[0].endswith(
        "| sheep of seed 0, not seeded | sheep of seed 1, not seeded | median, sheep never met "
        "| median, the not seeded runs' sheep |"
    )
    assert lines[2].endswith("| 0.600 | 0.300 |") and lines[3].endswith("| 0.300 | 0.700 |")


def test_a_group_that_shares_another_groups_world_has_no_fixed_part_of_its_own() -> None:
    data = {"groups": {group: {"cross": []} for group in coevolution.GROUPS}}
    missing = coevolution.uncovered(data)
    assert missing == [f"{group} fixed" for group in coevolution.FIXED_GROUPS]


def test_a_fixed_dog_loses_the_difference_between_the_paper_s_sheep_and_its_evolved_ones() -> None:
    row = {"dog": "strombom", "cap": 0.01, "seed": 2, "paper_sheep": {"mean": 0.8, "sem": 0.01}}
    row["evolved_sheep"] = {"mean": 0.55, "sem": 0.01}
    table = coevolution.fixed_table({"groups": {"one_dog": {"fixed": [row]}}}, "one_dog")
    assert table.splitlines()[2] == "| strombom | 0.01 | 2 | 0.800 +- 0.010 | 0.550 +- 0.010 | 0.250 |"


def test_sheep_coefficients_vary_their_spread_where_sheep_programs_vary_their_cap() -> None:
    runs = coevolution.fixed_runs("three_dogs_forces", [0, 1])
    assert {run.dog for run in runs} == {"shipped", "strombom", "seeded coevolution"}
    assert [(run.knob.key, run.value, run.seed) for run in runs if run.dog == "strombom"] == [
        ("coevolution.forces_spread", 0.5, 0),
        ("coevolution.forces_spread", 0.5, 1),
        ("coevolution.forces_spread", 0.25, 0),
        ("coevolution.forces_spread", 0.75, 0),
    ]
    assert [run.value for run in coevolution.fixed_runs("three_dogs", [2]) if run.dog == "shipped"] == [
        0.01,
        0.005,
        0.02,
    ]
    row = {"dog": "strombom", "spread": 0.25, "seed": 0, "paper_sheep": {"mean": 0.9, "sem": 0.01}}
    row["evolved_sheep"] = {"mean": 0.6, "sem": 0.01}
    table = coevolution.fixed_table({"groups": {"three_dogs_forces": {"fixed": [row]}}}, "three_dogs_forces")
    assert table.splitlines()[0].startswith("| dog | spread | seed |")


def test_a_coevolution_groups_fixed_dog_is_its_run_best_on_the_papers_sheep() -> None:
    path = Path(coevolution.fixed_dog_file("three_dogs_forces", "seeded coevolution"))
    scores = {
        seed: json.loads((coevolution.run_folder("three_dogs_seeded", seed) / "summary.json").read_text())[
            "dog_vs_paper_sheep"
        ][0]
        for seed in coevolution.coevolution_seeds("three_dogs_seeded")
    }
    assert path == coevolution.run_folder("three_dogs_seeded", max(scores, key=scores.get)) / "best_dog.txt"
    shipped = coevolution.fixed_dog_file("three_dogs_forces", "shipped")
    assert shipped == coevolution.fixed_dog_file("three_dogs", "shipped")  # the same file, not a copy


def test_a_generation_is_contested_when_both_sides_best_lie_inside_the_bounds(tmp_path: Path) -> None:
    lines = ["generation,dog_max,sheep_max"] + [
        f"{g},{dog},{sheep}"
        for g, (dog, sheep) in enumerate([(0.0, 1.0), (0.3, 0.96), (0.3, 0.7), (0.05, 0.5), (0.6, 0.6)])
    ]
    (tmp_path / "logbook.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    count, dogs, sheep = coevolution.contested(tmp_path)
    assert count == 2 and dogs[0] == 0.0 and sheep[-1] == 0.6  # generations 2 and 4; the bounds are open


def test_gathering_copies_each_finished_runs_files_and_passes_over_its_log(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(coevolution, "STUDY", tmp_path / "study")
    run = tmp_path / "runs" / "one_dog" / "seed-3"
    run.mkdir(parents=True)
    for name in coevolution.RUN_FILES:
        (run / name).write_text(name, encoding="utf-8")
    (run.parent / "seed-3.log").write_text("the run's output, beside it", encoding="utf-8")
    coevolution.gather(tmp_path / "runs", ["one_dog"])
    kept = tmp_path / "study" / "one_dog" / "seed-3"
    assert sorted(path.name for path in kept.iterdir()) == sorted(coevolution.RUN_FILES)
    (run / "ciao.png").unlink()
    with pytest.raises(RunError, match=r"seed-3: not a finished coevolution run \(no ciao.png\)"):
        coevolution.gather(tmp_path / "runs", ["one_dog"])
