"""The vision curve with memory (evolution/studies/vision_memory.py), from hand-made run
summaries: medians, ranges, the seeds that beat Strömbom on their own episodes, the dogs
evolved without memory beside them, and the refusal of missing runs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from evolution.studies import vision_memory
from evolution.studies.future import RADII
from evolution.studies.sweep_table import MissingData


def write_runs(folder: Path, radius: int, group: str, runs: list[tuple[float, float, bool]]) -> None:
    """Seeds 0.. of `group` at `radius`: each (best's mean, Strömbom's mean, beaten)."""
    for seed, (mean, strombom, beaten) in enumerate(runs):
        path = folder / str(radius) / group / f"seed-{seed}" / "summary.json"
        path.parent.mkdir(parents=True)
        baseline = {"controller": "strombom", "mean": strombom, "sem": 0.001, "beaten": beaten}
        path.write_text(json.dumps({"best_fitness": {"mean": mean}, "baseline": baseline}), encoding="utf-8")


def future() -> dict:
    rows = {}
    for label in ("one dog", "three dogs"):
        for radius in RADII:
            rows[f"{radius} / {label}"] = {"evolved": {"means": [0.1, 0.3]}, "strombom": {"mean": 0.5}}
        rows[f"whole field / {label}"] = {"evolved": {"means": [0.9, 0.7, 0.8]}, "strombom": {"mean": 0.85}}
    return {"vision": rows}


def test_the_curve_gives_each_radius_medians_ranges_and_the_seeds_above_strombom(tmp_path: Path) -> None:
    for group in ("one_dog", "three_dogs"):
        for radius in RADII:
            write_runs(tmp_path, radius, group, [(0.6, 0.5, True), (0.9, 0.52, True), (0.4, 0.51, False)])
    lines = vision_memory.curve_table(future(), tmp_path).splitlines()
    assert len(lines) == 2 + 2 * (len(RADII) + 1)
    assert lines[2] == (
        "| 10 | one dog | 0.600 (0.400-0.900) | 2 of 3 | 0.510 (0.500-0.520) | yes | 0.200 (0.100-0.300) | 0.500 | no |"
    )
    # the whole field: no memory runs, future.md's dogs against Strömbom (median 0.8 < 0.85)
    assert lines[2 + len(RADII)] == (
        "| whole field | one dog | (sees the flock: no memory needed) | | | | 0.800 (0.700-0.900) | 0.850 | no |"
    )


def test_a_median_below_strombom_is_no(tmp_path: Path) -> None:
    for group in ("one_dog", "three_dogs"):
        for radius in RADII:
            write_runs(tmp_path, radius, group, [(0.50, 0.52, False), (0.49, 0.53, False)])
    assert (
        vision_memory.curve_table(future(), tmp_path)
        .splitlines()[2]
        .endswith("| 0 of 2 | 0.525 (0.520-0.530) | no | 0.200 (0.100-0.300) | 0.500 | no |")
    )


def test_medians_skip_radii_without_runs(tmp_path: Path) -> None:
    write_runs(tmp_path, 30, "one_dog", [(0.2, 0.1, True), (0.6, 0.1, True), (0.4, 0.1, True)])
    assert vision_memory.medians("one_dog", tmp_path) == {30: 0.4}


def test_a_missing_radius_or_baseline_is_named(tmp_path: Path) -> None:
    with pytest.raises(MissingData, match=re.escape("10/one_dog: no seed-S/summary.json")):
        vision_memory.summaries(10, "one_dog", tmp_path)
    path = tmp_path / "10" / "one_dog" / "seed-0" / "summary.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"best_fitness": {"mean": 0.5}, "baseline": None}), encoding="utf-8")
    with pytest.raises(MissingData, match="seed-0: no baseline"):
        vision_memory.summaries(10, "one_dog", tmp_path)
