"""The stop-rule study (`python -m evolution.study stop-rule`): the stop rule tried on a finished
run says exactly where a run with the rule stops, and bad input is one line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import make_scenario

from evolution import evolve
from evolution.studies import stop_rule
from evolution.studies.sweeps import run_sweep

ROOT = Path(__file__).resolve().parent.parent
ENVIRONMENT = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout's package, installed or not
# A small search whose curve moves (test_search.py's stop test).
MOVING = {
    "episodes": 4,
    "seed": 3,
    "simulation": {"steps": 400},
    "gp": {
        "population": 40,
        "generations": 14,
        "final_episodes": 20,
        "validation_episodes": 10,
        "shared_episodes": True,
        "tournament_size": 3,
        "stop_episodes": 12,
    },
}


def run(*arguments: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "evolution.study", "stop-rule", *map(str, arguments)]
    return subprocess.run(command, capture_output=True, text=True, check=False, cwd=cwd, env=ENVIRONMENT)


@pytest.mark.usefixtures("compiled")
def test_the_rule_tried_on_a_finished_run_stops_where_a_run_with_it_stops(tmp_path: Path) -> None:
    plain = make_scenario(**MOVING)
    run_sweep(plain, [3], tmp_path / "plain")
    curve = stop_rule.measure_run(tmp_path / "plain" / "seed-3")
    assert len(curve["curve"]) == len(curve["cpu"]) == 14 and curve["seed"] == 3
    stopping = plain.with_overrides(**{"gp.stop_after": 4, "gp.stop_min_delta": 0.01})
    summary = evolve(stopping, tmp_path / "stopping").summary
    stopped = summary.validation_curve
    assert stopped is not None and stopped.stopped_early
    assert curve["curve"][: summary.generations] == stopped.values
    [line] = stop_rule.grid([curve], [0.01], [4])
    assert f"seed 3: after {summary.generations - 1}, {stopped.best:.3f}" in line
    out = tmp_path / "curves.json"
    result = run(tmp_path / "plain" / "seed-3", "--out", out, "--min-delta", "0.01", "--after", "4")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == line and json.loads(out.read_text()) == [curve]
    again = run("--curves", out, "--min-delta", "0.01", "--after", "4")
    assert again.returncode == 0 and again.stdout.strip() == line
    alone = stop_rule.measure_run(evolve(plain, tmp_path / "alone").run)  # a run folder of evolution.run
    assert alone["curve"] == curve["curve"] and len(alone["cpu"]) == 14
    assert all(later > earlier for earlier, later in zip(alone["cpu"], alone["cpu"][1:]))


@pytest.mark.parametrize(
    ("arguments", "expected"),
    [
        ((), "give run folders or --curves"),
        (("--curves", "missing.json"), "missing.json: not the curves"),
        (("--curves", "broken.json"), "broken.json: not the curves"),
        (("nowhere",), "nowhere"),
        (("--curves", "broken.json", "--after", "a"), "not a comma-separated list of ints"),
    ],
)
def test_bad_input_is_one_line(tmp_path: Path, arguments: tuple[str, ...], expected: str) -> None:
    (tmp_path / "broken.json").write_text(json.dumps([{"seed": 0, "curve": [0.1], "cpu": []}]), encoding="utf-8")
    result = run(*arguments, cwd=tmp_path)
    assert result.returncode == 2 and expected in result.stderr and result.stderr.strip().count("\n") <= 1
    assert "Traceback" not in result.stderr
