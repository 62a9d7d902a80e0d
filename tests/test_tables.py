"""The result tables are functions of the committed data (evolution/studies/tables.py): their
formatting rules by hand, their reading of sweeps, and that changed data change the page."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from evolution.studies import tables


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
    monkeypatch.setattr(tables, "SWEEPS", tmp_path)
    _sweep(tmp_path / "s" / "seed-2", [_row(2, 0.5)])
    _sweep(tmp_path / "s" / "seed-0", [_row(0, 0.7)])
    _sweep(tmp_path / "s" / "seed-1", [_row(1, 0.0, "failed: out of memory")])
    seeds = tables.sweep_seeds("s")
    assert [(seed.seed, seed.mean) for seed in seeds] == [(0, 0.7), (2, 0.5)]
    assert seeds[0].readable_mean is None


def test_a_missing_sweep_is_named_not_dropped(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(tables, "SWEEPS", tmp_path)
    monkeypatch.setattr(tables, "REPOSITORY", tmp_path)
    with pytest.raises(tables.MissingData, match=r"gone: no sweep\.json"):
        tables.sweep_seeds("gone")


def test_readable_rows_need_the_readable_dogs_fitness(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(tables, "SWEEPS", tmp_path)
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
