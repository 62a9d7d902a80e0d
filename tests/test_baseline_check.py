"""A run's verdict on its own seed (evolution/runs/baseline.py): Strömbom on the episodes the
best was re-measured on, in summary.json, so that a failed seed says so."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import make_scenario

from evolution import LocalBackend, evolve
from evolution.gp.streams import FINAL_STREAM
from evolution.runs.baseline import baseline_check
from evolution.runs.errors import RunError
from evolution.runs.runner import reanalyse
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.episodes import standard_error
from shepherd_pymunk.engines.simulate import run_episodes

SHORT = make_scenario(simulation={"steps": 300}, gp={"population": 12, "generations": 2, "final_episodes": 40})


@pytest.mark.usefixtures("compiled")
def test_strombom_runs_the_bests_final_episodes_and_the_difference_is_episode_by_episode() -> None:
    episodes = 40
    strombom = run_episodes(SHORT, load_controller("strombom", SHORT), episodes, stream=FINAL_STREAM).fractions
    best = np.linspace(0.0, 1.0, episodes)  # stands for the best's final measure
    check = baseline_check(LocalBackend(SHORT), SHORT, best, SHORT.seed)
    assert check.controller == "strombom"
    assert check.mean == float(strombom.mean()) and check.sem == standard_error(strombom)
    assert check.difference == pytest.approx(best.mean() - strombom.mean(), abs=1e-12)
    assert check.difference_sem == standard_error(best - strombom)
    assert check.beaten == (check.difference > 0)


@pytest.mark.usefixtures("compiled")
def test_a_best_below_strombom_is_a_failed_seed_and_one_above_it_is_not() -> None:
    backend = LocalBackend(SHORT)
    below = baseline_check(backend, SHORT, np.zeros(40), SHORT.seed)
    above = baseline_check(backend, SHORT, np.ones(40), SHORT.seed)
    assert below.mean > 0  # Strömbom captures some sheep in 300 steps: otherwise the test says nothing
    assert not below.beaten and "this seed failed, run another" in below.verdict()
    assert above.beaten and "beats strombom's" in above.verdict()
    assert below.mean == above.mean  # the same episodes whatever the best did


@pytest.mark.usefixtures("compiled")
def test_a_run_writes_its_verdict_and_prints_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    result = evolve(SHORT, tmp_path / "run", quiet=False)
    check = result.summary.baseline
    assert check is not None
    measured = run_episodes(SHORT, load_controller("strombom", SHORT), 40, stream=FINAL_STREAM)
    assert check.mean == measured.mean
    assert check.difference == pytest.approx(result.fitness.mean - measured.mean, abs=1e-12)
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["baseline"]["beaten"] == check.beaten
    assert check.verdict() in " ".join(capsys.readouterr().out.split())  # the console wraps lines
    assert evolve(SHORT, tmp_path / "run", resume=True).summary.baseline == check  # read back from its files


@pytest.mark.usefixtures("compiled")
def test_reanalyse_gives_an_older_run_its_verdict(tmp_path: Path) -> None:
    result = evolve(SHORT, tmp_path / "run")
    summary_file = tmp_path / "run" / "summary.json"
    written = json.loads(summary_file.read_text())
    summary_file.write_text(json.dumps({key: value for key, value in written.items() if key != "baseline"}))
    assert reanalyse(tmp_path / "run")["baseline"] == written["baseline"]
    assert json.loads(summary_file.read_text()) == written
    # A summary whose best measured otherwise is of another version's world: refused, not overwritten.
    other = json.dumps({**written, "best_fitness": {**written["best_fitness"], "mean": 2.0}})
    summary_file.write_text(other)
    with pytest.raises(RunError, match=r"measures .* with this version"):
        reanalyse(tmp_path / "run")
    assert summary_file.read_text() == other and result.summary.baseline is not None
