"""The result tables are functions of the committed data (evolution/studies/tables.py): their
formatting rules by hand, their reading of sweeps, and that changed data change the page."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from evolution.studies import sweep_table, tables


def test_a_spread_is_the_median_and_range() -> None:
    assert tables.spread([0.9, 0.8, 1.0, 0.85]) == "0.875 (0.800-1.000)"


def test_seeds_are_a_range_when_contiguous() -> None:
    assert tables.seeds_text([3, 1, 2, 0]) == "0-3"
    assert tables.seeds_text([0, 2]) == "0, 2"
    assert tables.seeds_text([4]) == "4"


def test_above_needs_two_standard_errors_of_the_difference() -> None:
    # The difference's standard error is hypot(0.003, 0.004) = 0.005: above means more than 0.010.
    assert not tables.above(0.8499, 0.003, 0.840, 0.004)
    assert tables.above(0.8501, 0.003, 0.840, 0.004)
    assert not tables.above(0.8409, 0.0005, 0.840, 0.0004)  # 0.0009 above, inside its error
    assert tables.count_above([(0.8501, 0.003), (0.8499, 0.003), (0.9, 0.0)], 0.840, 0.004) == 2


def _sweep(folder: Path, rows: list[dict]) -> None:
    folder.mkdir(parents=True)
    (folder / "sweep.json").write_text(json.dumps({"seeds": rows}), encoding="utf-8")


def _row(seed: int, mean: float, status: str = "ok") -> dict:
    return {"seed": seed, "status": status, "mean": mean, "sem": 0.001}


def test_a_sweep_is_read_from_its_seed_folders_in_seed_order(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    _sweep(tmp_path / "s" / "seed-2", [_row(2, 0.5)])
    _sweep(tmp_path / "s" / "seed-0", [_row(0, 0.7)])
    _sweep(tmp_path / "s" / "seed-1", [_row(1, 0.0, "failed: out of memory")])
    seeds = tables.sweep_seeds("s")
    assert [(seed.seed, seed.mean) for seed in seeds] == [(0, 0.7), (2, 0.5)]
    assert seeds[0].readable_mean is None


def test_a_missing_sweep_is_named_not_dropped(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    monkeypatch.setattr(sweep_table, "REPOSITORY", tmp_path)
    with pytest.raises(tables.MissingData, match=r"gone: no sweep\.json"):
        tables.sweep_seeds("gone")


def test_readable_rows_need_the_readable_dogs_fitness(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    _sweep(tmp_path / "r", [_row(0, 0.9)])
    with pytest.raises(tables.MissingData, match=r"seeds \[0\] have no readable dog's fitness"):
        tables._readables("r")


def test_every_searched_sweep_is_committed() -> None:
    folders = [folder for _, folder, _ in tables.SEARCH_SWEEPS]
    folders += [*tables.PAPER_SWEEPS, *tables.SHIPPED_SWEEPS, *tables.READABLE_SWEEPS]
    for folder in folders:
        assert tables.sweep_seeds(folder), folder


def test_the_readme_table_follows_its_data(monkeypatch) -> None:
    """A seed's best changed in the data changes the README's row: the table is computed, not
    copied (tests/test_docs.py then fails on the committed README)."""
    original = tables.sweep_seeds

    def lowered(folder: str) -> list[tables.SeedBest]:
        seeds = original(folder)
        if folder == tables.SHIPPED_SWEEPS[0]:
            seeds = [dataclasses.replace(seed, mean=0.5) for seed in seeds]
        return seeds

    before = tables.readme_results()
    monkeypatch.setattr(tables, "sweep_seeds", lowered)
    after = tables.readme_results()
    changed = [line for line in after.splitlines() if line not in before.splitlines()]
    assert len(changed) == 1 and "0.500 (0.500-0.500); above the paper 0/8, above Strömbom 0/8" in changed[0]


def _run(seed: int, mean: float, cpu: float, **fields: object) -> dict:
    return {"seed": seed, "status": "ok", "mean": mean, "sem": 0.001, "cpu_seconds": cpu, **fields}


def test_a_declared_table_reads_each_cell_from_its_folder_and_seed(tmp_path: Path, monkeypatch) -> None:
    """Seeds as rows: a column's second folder serves a seed its first lacks, a search that did
    not run a seed shows its `missing` text, and the cells format their fields."""
    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    _sweep(tmp_path / "a", [_run(0, 0.91234, 1234.4)])
    _sweep(tmp_path / "tuning" / "a" / "seed-9", [_run(9, 0.5, 99.6)])
    _sweep(tmp_path / "b", [_run(0, 0.25, 10.0), _run(9, 0.75, 20.0, status="failed: killed")])
    table = sweep_table.Table(
        ("seed",),
        (
            sweep_table.Column("a", sweep_table.fitness(4), ("a", "tuning/a")),
            sweep_table.Column("CPU s", sweep_table.cpu, ("a", "tuning/a")),
            sweep_table.Column("b", sweep_table.fitness(bold_below=0.3), ("b",), missing={9: "stopped"}),
        ),
        tuple(sweep_table.Row((str(seed),), seed=seed) for seed in (9, 0)),
    )
    assert table.render() == (
        "| seed | a | CPU s | b |\n| --- | --- | --- | --- |\n| 9 | 0.5000 | 100 | stopped |\n"
        "| 0 | 0.9123 | 1,234 | **0.250** |\n"
    )


def test_a_seed_no_column_accounts_for_is_named(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    _sweep(tmp_path / "a", [_run(0, 0.9, 1.0)])
    table = sweep_table.Table(
        ("seed",), (sweep_table.Column("a", sweep_table.cpu, ("a",), missing={}),), (sweep_table.Row(("3",), seed=3),)
    )
    with pytest.raises(sweep_table.MissingData, match=r"docs/sweeps/a: no seed 3"):
        table.render()


def test_searches_as_rows_and_a_folders_aggregates(tmp_path: Path, monkeypatch) -> None:
    """Searches as rows, seeds as columns; without a seed a cell sees all of the folder's runs."""
    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    _sweep(tmp_path / "s", [_run(1, 0.84, 884.0), _run(2, 0.86, 1015.0), _run(3, 0.95, 960.0)])
    by_seed = sweep_table.Table(
        ("search",),
        tuple(sweep_table.Column(f"seed {seed}", sweep_table.fitness(), seed=seed) for seed in (3, 1)),
        (sweep_table.Row(("mine",), "s"),),
    )
    assert by_seed.render().splitlines()[-1] == "| mine | 0.950 | 0.840 |"
    summary = sweep_table.Table(
        ("search",),
        (
            sweep_table.Column("median", sweep_table.median_of("mean", 3)),
            sweep_table.Column("lowest", sweep_table.extreme(min)),
            sweep_table.Column("at or above 0.85", sweep_table.share_at_least(0.85)),
            sweep_table.Column("CPU s", sweep_table.median_range("cpu_seconds")),
            sweep_table.Column("each", sweep_table.each(sweep_table.value("seed"))),
        ),
        (sweep_table.Row(("mine",), "s"),),
    )
    assert summary.render().splitlines()[-1] == "| mine | 0.860 | 0.840 | 2/3 | 960 (884-1,015) | 1, 2, 3 |"


def test_when_a_run_beat_a_level() -> None:
    run = {"beat_paper": 117, "cpu_to_paper": 448.8, "beat_strombom": None, "cpu_to_strombom": None}
    assert sweep_table.beat("paper")([run]) == "449 (generation 117)"
    assert sweep_table.beat("paper", generation_first=True)([run]) == "generation 117 (449)"
    assert sweep_table.beat("strombom")([run]) == "never"


def test_the_stop_rule_table_stops_where_the_rule_does(tmp_path: Path, monkeypatch) -> None:
    """A curve that last rises (by 0.09) at generation 2 and then stays: a rule of patience 30
    stops it after generation 32, with the curve at its highest then, in bold below Strömbom's
    0.950, and the CPU seconds of that generation; a rule whose min_delta no rise exceeds stops
    after 30, and one of patience 60 never."""
    from evolution.studies import search_tables

    monkeypatch.setattr(sweep_table, "SWEEPS", tmp_path)
    curve = [0.8, 0.85, 0.94] + [0.94] * 47
    curves = tmp_path / search_tables.STOP_CURVES
    curves.parent.mkdir(parents=True)
    curves.write_text(json.dumps([{"run": "r", "seed": 9, "curve": curve, "cpu": list(range(50))}]))
    _sweep(tmp_path / search_tables.TUNING / search_tables.SHIPPED_THREE, [_run(9, 0.9612, 1077.6, curve=curve)])
    monkeypatch.setattr(search_tables, "STOP_RULES", ((0.01, 30), (0.2, 30), (0.01, 60)))
    lines = search_tables.stop_rules().splitlines()
    assert lines[2] == "| never (200 generations; the 10,000-episode fitness) | 49 | 0.961 | 1,078 | 1,078 |"
    assert lines[3:] == [
        "| **0.01, 30 (chosen)** | 32 | **0.940** | 32 | **32** |",
        "| 0.2, 30 | 30 | **0.940** | 30 | 30 |",
        "| 0.01, 60 | never | **0.940** | 49 | 49 |",
    ]


BENCH_RUN = """worlds: CPU ms per episode, 1 thread, 400 episodes a call, median of 7, interleaved
  rand-dog  paper                              0.400 ms/episode  x1.00   0.800 ms/1000 steps  x1.00
  rand-dog  centre_open_up_one_dog             0.480 ms/episode  x{ratio}   0.960 ms/1000 steps  x1.20
sheep: CPU ms per episode, 1 thread, 400 episodes a call, median of 7, interleaved
  the sheep program: 48 nodes
  rand-dog   paper sheep    0.430 ms/episode  x1.00
  rand-dog   sheep program  0.946 ms/episode  x{sheep}
"""


def test_the_benchmarks_figures_are_read_with_their_range_over_runs() -> None:
    from evolution.studies import bench_tables

    worlds, sheep = bench_tables.parse(
        [BENCH_RUN.format(ratio="1.20", sheep="2.20"), BENCH_RUN.format(ratio="1.13", sheep="2.32")]
    )
    assert worlds["rand-dog", "centre_open_up_one_dog", "ratio"] == [1.20, 1.13]
    assert worlds["rand-dog", "paper", "per_steps"] == [0.8, 0.8]
    assert sheep["rand-dog", "sheep program", "ratio"] == [2.20, 2.32]
    assert bench_tables.span([1.20, 1.13, 1.17], 2) == "1.13-1.20"
    assert bench_tables.span([0.8, 0.8], 3) == "0.800"


def test_the_future_targets_are_judged_from_their_numbers() -> None:
    """Two pens, one that meets Strömbom and one that does not; a vision radius that ran fewer
    generations than the paper's search says so; the cost target reads the dearest world."""
    from evolution.studies import future_targets

    def evolved(median: float, generations: int = 220, low: float = 0.1, high: float = 0.9) -> dict:
        return {"median": median, "minimum": low, "maximum": high, "generations": generations}

    def pen(median: float, strombom: float) -> dict:
        return {"evolved": evolved(median, 100), "strombom": {"mean": strombom, "sem": 0.001}}

    results = {
        "pens": {
            "corner (the paper's) / one dog": {"evolved": evolved(0.9), "strombom": {"mean": 0.84, "sem": 0.001}},
            "corner (the paper's) / three dogs": pen(0.97, 0.95),
            "left fence, open right / three dogs": pen(0.85, 0.988),
        },
        "generalist": {
            "tests": {
                "corner (the paper's)": {
                    "generalist": [0.7, 0.8, 0.1],
                    "specialist_median": 0.9,
                    "strombom": {"mean": 0.8},
                },
                "bottom fence, open up": {
                    "generalist": [0.2, 0.3, 0.4],
                    "specialist_median": None,
                    "strombom": {"mean": 0.6},
                },
            }
        },
        "vision": {
            "10 / one dog": {"evolved": evolved(0.177, 60), "strombom": {"mean": 0.299}},
            "50 / one dog": {"evolved": evolved(0.873, 220), "strombom": {"mean": 0.852}},
            "30 / three dogs": {"evolved": evolved(0.751, 100, 0.305, 0.828), "strombom": {"mean": 0.96}},
        },
    }
    rows = future_targets.targets_table(results, {"a": 1.05, "b": 1.12}).splitlines()
    assert (
        rows[3]
        == "| in each fixed pen, the evolved median at least Strömbom's, one dog | yes | corner 0.900 against 0.840 |"
    )
    assert rows[4] == (
        "| the same, three dogs | no: only in the corner | corner 0.970 against 0.950, left fence 0.850 against 0.988 |"
    )
    assert rows[5] == "| the generalist within 0.05 of each specialist | no | 0.20 to 0.20 below |"
    assert rows[6] == "| the generalist above Strömbom on the one unseen placement | no | 0.300 against 0.600 |"
    assert rows[7] == (
        "| evolved at least Strömbom's local version at every R, one dog | no: only at R = 50 | "
        "R = 10: 0.177 (60 generations) against 0.299; R = 50: 0.873 against 0.852 |"
    )
    assert rows[9] == "| three dogs keep at least 0.80 at R = 30 | no | median 0.751 (0.305-0.828) |"
    assert "| yes | at most 1.12 times, rand-dog's episodes" in rows[11]


ENGINES_RUN = (
    "kernel engine: 4000 episodes a call, median of 5; wall (CPU per thread)\n"
    "  simple-dog       2.353 (0.433) ms/episode on 1 thread, 2.281 (0.216) ms/episode on 2 threads "
    "(x1.03 with 2 threads)  [139 nodes]\n"
    """pymunk engine: 20 episodes a call, median of 5
  simple-dog       75.70 ms/episode (x40 the kernel on one thread)
generation: population 250 x 10 episodes, median of 5 generations (1 to 5)
  4.19 s per generation -> 15.4 min for 220 generations; 98% of it in the engine, the rest breeding and encoding
recording: median of 5
  best.rrd (3 episodes x 500 steps): 0.320 s
  evolution.rrd: 0.00 ms per generation's statistics, 34.2 ms per replayed episode (every 10 generations)
env: median (range) of 5, the rewards taking turns; a dog at rest, 500 steps an episode
  one environment, steps/s:
  captured   39,133 (16,717 to 55,571); 103,803 per CPU second
  shaped     22,419 (13,937 to 39,186); 104,461 per CPU second; x0.579 of captured (wall), x0.990 (CPU)
  vector, 256 episodes, 2 thread(s), episode-steps/s:
  captured   149,523 (138,921 to 171,059); 651,254 per CPU second
"""
)


def test_the_engines_benchmark_is_read_figure_by_figure() -> None:
    """Each printed figure lands under its section and row; the environments' rates lose their
    thousands separators, and the two vector sections are told apart by their threads."""
    from evolution.studies import bench_engines

    figures = bench_engines.parse([ENGINES_RUN])
    assert figures["kernel", "simple-dog", "wall_n"] == [2.281]
    assert figures["kernel", "simple-dog", "cpu_1"] == [0.433]
    assert figures["pymunk", "simple-dog", "times"] == [40.0]
    assert figures["generation", "", "engine"] == [98.0]
    assert figures["recording", "", "replay"] == [34.2]
    assert figures["env", "captured", "wall"] == [39133.0]
    assert figures["env", "shaped", "cpu_ratio"] == [0.99]
    assert figures["vector 2", "captured", "cpu"] == [651254.0]
    assert ("vector 2", "shaped", "wall") not in figures
