"""Evolution against learning: `python -m evolution.train_ppo --checkpoints` saves the clone and the policy
along the way with the training's clocks, and the learning study hands in, at each CPU
budget, the best so far by validation, measuring each handed-in controller once."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from helpers import SCENARIOS

from shepherd_pymunk.engines.episodes import EpisodeResults
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.learning.policy import load_policy
from shepherd_pymunk.scenario.loading import load_scenario


def _study():
    from evolution.studies import learning

    return learning


def _results(fraction: float, episodes: int) -> EpisodeResults:
    """`episodes` episodes of 20 sheep each capturing `fraction` of them (at the first step)."""
    captured = round(20 * fraction)
    captured_at = np.tile(np.where(np.arange(20) < captured, 1, -1), (episodes, 1))
    return EpisodeResults(np.full(episodes, captured, dtype=np.int64), "kernel", 0.0, captured_at=captured_at)


def test_the_study_hands_in_the_best_so_far_by_validation_and_measures_each_once() -> None:
    study = _study()
    validation = [0.10, 0.30, 0.20, 0.50, 0.45]
    evaluation = [0.05, 0.25, 0.90, 0.40, 1.00]  # what the evaluation episodes would say
    calls: list[tuple[int, int]] = []

    def measure(index: int):
        def run(episodes: int, seed: int) -> EpisodeResults:
            calls.append((index, episodes))
            chosen = validation if seed == study.VALIDATION_SEED else evaluation
            return _results(chosen[index], episodes)

        return run

    points = [study.Point(10.0 * i, 11.0 * i, f"generation {i}", measure(i)) for i in range(5)]
    # The grid: the last point within 15 CPU s (10 s), within 30 (30 s), and the last (40 s).
    assert study.budget_grid(points) == [1, 3, 4]
    rows = study.best_so_far(points, evaluation_seed=0)
    assert [row["point"] for row in rows] == ["generation 1", "generation 3", "generation 4"]
    assert [row["handed_in"] for row in rows] == ["generation 1", "generation 3", "generation 3"]
    assert [row["mean"] for row in rows] == pytest.approx([0.25, 0.40, 0.40])
    assert [row["cpu_seconds"] for row in rows] == [10.0, 30.0, 40.0]
    measured = [index for index, episodes in calls if episodes == study.EVALUATION_EPISODES]
    assert measured == [1, 3]  # the others' evaluation scores are never looked at
    assert study.at_budget(rows, 35.0) == pytest.approx(0.40) and study.at_budget(rows, 5.0) is None


def test_train_ppo_checkpoints_are_the_clone_and_every_rollout_past_each_multiple(tmp_path) -> None:
    pytest.importorskip("stable_baselines3")
    scenario_file = tmp_path / "short.yaml"
    scenario_file.write_text(f"extends: {SCENARIOS / 'paper' / 'one_dog.yaml'}\nsimulation:\n  steps: 60\n", "utf-8")
    folder, out = tmp_path / "points", tmp_path / "final.zip"
    arguments = ["--warm-start", "simple-dog", "--imitation-episodes", "4", "--imitation-epochs", "1"]
    training = ["--envs", "4", "--steps", "2048", "--checkpoint-steps", "1024", "--episodes", "8"]
    outputs = ["--checkpoints", folder, "--out", out]
    result = subprocess.run(
        [sys.executable, "-m", "evolution.train_ppo", scenario_file, *arguments, *training, *outputs],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    points = json.loads((folder / "checkpoints.json").read_text())
    assert [point["steps"] for point in points] == [0, 1024, 2048]  # rollouts of 256 steps x 4 episodes
    clocks = [point["cpu_seconds"] for point in points]
    assert clocks == sorted(clocks) and clocks[0] > 0
    scenario = load_scenario(scenario_file)
    last = run_episodes(scenario, load_policy(folder / points[-1]["file"], scenario), 8)
    assert last.captured.tolist() == run_episodes(scenario, load_policy(out, scenario), 8).captured.tolist()


def test_train_ppo_refuses_a_checkpoint_interval_of_zero(tmp_path) -> None:
    pytest.importorskip("stable_baselines3")
    command = [sys.executable, "-m", "evolution.train_ppo", SCENARIOS / "paper" / "one_dog.yaml"]
    result = subprocess.run(
        [*command, "--checkpoint-steps", "0", "--out", tmp_path / "p.zip"], capture_output=True, text=True
    )
    assert result.returncode == 2 and result.stderr.strip() == "error: --checkpoint-steps must be positive"
    assert not (tmp_path / "p.zip").exists()
