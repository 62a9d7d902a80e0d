"""The time-to-quality study (`python -m evolution.study time-to-quality`): the figure of sweeps
side by side, and its refusals."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ENVIRONMENT = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout's package, installed or not


def write_sweep(folder: Path, name: str, seeds: list[dict]) -> None:
    folder.mkdir(parents=True)
    summary = {"scenario": name, "paper": 0.743, "simple_dog": 0.64, "strombom": 0.84}
    (folder / "sweep.json").write_text(json.dumps({"summary": summary, "seeds": seeds}), encoding="utf-8")


def seed(number: int, curve: list[float], cpu: list[float] | None) -> dict:
    return {"seed": number, "mean": curve[-1], "curve": curve, "curve_cpu": cpu}


def run(*arguments: object) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "evolution.study", "time-to-quality", *map(str, arguments)]
    return subprocess.run(command, capture_output=True, text=True, check=False, env=ENVIRONMENT)


def test_a_sweep_and_a_folder_of_seed_sweeps_make_one_figure(tmp_path: Path) -> None:
    write_sweep(tmp_path / "paper", "paper_one_dog", [seed(0, [0.1, 0.5], [1.0, 2.0]), seed(1, [0.2, 0.3], [1.5, 3.0])])
    write_sweep(tmp_path / "shipped" / "seed-0", "one_dog", [seed(0, [0.6, 0.9], [1.2, 2.2])])
    write_sweep(tmp_path / "shipped" / "seed-1", "one_dog", [seed(1, [0.7, 0.8], [1.1, 2.5])])
    out = tmp_path / "figure.png"
    result = run(tmp_path / "paper", tmp_path / "shipped", "--out", out)
    assert result.returncode == 0, result.stderr
    assert out.read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize(
    ("make", "expected"),
    [
        (lambda folder: folder.mkdir(), "no sweep.json, and no seed-<N>/sweep.json in it"),
        (lambda folder: write_sweep(folder, "old", [seed(0, [0.1, 0.2], None)]), "no finished seed has a curve"),
        (
            lambda folder: write_sweep(folder, "failed", [{**seed(0, [0.1, 0.2], [1.0, 2.0]), "mean": None}]),
            "no finished seed has a curve",
        ),
        (
            lambda folder: (folder.mkdir(), (folder / "sweep.json").write_text("{", encoding="utf-8")),
            "not a sweep.json",
        ),
    ],
    ids=["no sweep", "no CPU seconds", "only a failed seed", "malformed"],
)
def test_bad_sweeps_are_refused_with_one_line(tmp_path: Path, make, expected: str) -> None:
    make(tmp_path / "sweep")
    out = tmp_path / "figure.png"
    result = run(tmp_path / "sweep", "--out", out)
    assert result.returncode == 2 and expected in result.stderr, result.stderr
    assert result.stderr.count("\n") == 1 and not out.exists()
