"""A run's recordings: evolution.rrd follows the logbook, best.rrd replays best.txt."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from test_recording import read_rrd, temporal

from evolution import run
from evolution.gp.streams import REPLAY_STREAM
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.pictures.recording import drawn_sheep
from shepherd_pymunk.scenario.loading import load_scenario

SCENARIO = """\
name: recorded
simulation: {steps: 60}
gp: {population: 12, generations: 4, final_episodes: 50, validation_episodes: 20}
recording: {every: 2, best_episodes: 2}
"""


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("run")
    (folder / "recorded.yaml").write_text(SCENARIO)
    assert run.main([str(folder / "recorded.yaml"), "--out", str(folder / "out"), "--quiet", "--seed", "4"]) == 0
    return folder / "out"


def test_evolution_recording_follows_the_logbook(recorded_run: Path) -> None:
    logbook = json.loads((recorded_run / "logbook.json").read_text())
    chunks = read_rrd(recorded_run / "evolution.rrd")
    generations, maxima = temporal(chunks, "/evolution/fitness/max", "Scalars:scalars", "generation")
    assert list(generations) == [row["generation"] for row in logbook] == [0, 1, 2, 3]
    assert [m[0] for m in maxima] == pytest.approx([row["max"] for row in logbook])
    # replays every 2 generations, and of the last one
    assert {entity.split("/")[2] for entity in chunks if entity.startswith("/replay/")} == {"0", "2", "3"}


def test_best_recording_replays_the_best_program(recorded_run: Path) -> None:
    scenario = load_scenario(recorded_run / "scenario.yaml")
    best = load_controller(str(recorded_run / "best.txt"), scenario)
    expected = run_episodes(scenario, best, 2, stream=REPLAY_STREAM, trajectories=True)
    chunks = read_rrd(recorded_run / "best.rrd")
    for episode in range(2):
        steps, positions = temporal(chunks, f"/episode/{episode}/sheep", "Points2D:positions")
        assert list(steps) == list(range(61))
        drawn = drawn_sheep(scenario, expected.trajectories, episode)  # type: ignore[arg-type]
        np.testing.assert_allclose(positions[-1], drawn[-1], atol=0.01)
        _, captured = temporal(chunks, f"/episode/{episode}/captured", "Scalars:scalars")
        assert captured[-1][0] == expected.captured[episode]


def test_a_run_with_rerun_logging_off_says_so_in_one_line(tmp_path: Path) -> None:
    """RERUN=off makes Rerun drop every log call, so no recording can be written: the run
    stops with one line and exit status 2, not a traceback."""
    import os
    import subprocess
    import sys

    (tmp_path / "recorded.yaml").write_text(SCENARIO)
    command = [sys.executable, "-m", "evolution.run", str(tmp_path / "recorded.yaml"), "--out", str(tmp_path / "out")]
    done = subprocess.run(command, capture_output=True, text=True, env={**os.environ, "RERUN": "off"}, timeout=600)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "RERUN=off" in lines[0] and "Traceback" not in done.stderr
