"""`--sheep PROGRAM` in the commands: evaluate measures the dog against those sheep, explain
explains a sheep program, replay records its force, and a sheep program that does not fit
is one line and exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from rerun.chunk import RrdReader

from evolution import evaluate, explain, replay
from evolution.cli import run_command
from shepherd_pymunk.analysis.simplify import simplify
from shepherd_pymunk.controllers.loading import load_controller, sheep_program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.loading import load_scenario

pytestmark = pytest.mark.usefixtures("compiled")

SHORT_YAML = "simulation: {steps: 300}\n"
#: Away from the nearest dog unless it is to the sheep's right, where the flock's centre pulls.
SHEEP = "pair(qif(ndog_x, 0.0, add(neg(ndog_x), mul(0.0, flock_x)), flock_x), sub(flock_y, mul(0.1, ndog_y)))"


def arguments(scenario: Path, sheep: Path, *more: str) -> list[str]:
    """SCENARIO --controller simple-dog --sheep SHEEP, then `more`."""
    return [str(scenario), "--controller", "simple-dog", "--sheep", str(sheep), *more]


def run(main, argv: list[str]) -> int:
    with pytest.raises(SystemExit) as exit_:
        run_command(main, argv)
    return exit_.value.code


@pytest.fixture()
def files(tmp_path: Path) -> tuple[Path, Path]:
    scenario, sheep = tmp_path / "short.yaml", tmp_path / "sheep.txt"
    scenario.write_text(SHORT_YAML, encoding="utf-8")
    sheep.write_text(SHEEP + "\n", encoding="utf-8")
    return scenario, sheep


def test_evaluate_runs_the_dog_against_the_sheep(files: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    scenario_path, sheep = files
    argv = arguments(scenario_path, sheep, "--episodes", "40", "--json")
    assert run(evaluate.main, argv) == 0
    report = json.loads(capsys.readouterr().out)
    scenario = load_scenario(scenario_path)
    expected = run_episodes(
        scenario, load_controller("simple-dog", scenario), 40, sheep=sheep_program_from_text(SHEEP, scenario)
    )
    assert report["sheep"] == str(sheep)
    assert report["mean"] == expected.mean
    assert expected.mean != run_episodes(scenario, load_controller("simple-dog", scenario), 40).mean


def test_explain_explains_a_sheep_program(
    files: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario_path, sheep = files
    out = tmp_path / "out"
    argv = arguments(scenario_path, sheep, "--episodes", "20", "--out", str(out))
    assert run(explain.main, argv) == 0
    printed = capsys.readouterr().out
    result = simplify(SHEEP, load_scenario(scenario_path), "sheep")
    assert result.size_after < result.size_before  # neg(x) + 0.0 * y is 0.0 * y - x
    assert f"{result.size_before} nodes -> {result.size_after} nodes" in printed
    assert "verification: passed: 20 episodes" in printed and "if ndog_x <= 0.0:" in printed
    assert "never reads: sheep_x, sheep_y, entrance_x, entrance_y" in printed
    assert sorted(p.name for p in out.iterdir()) == ["explain.md", "simplified.txt"]
    assert (out / "simplified.txt").read_text(encoding="utf-8") == result.text + "\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("pair(nfs_x, 1.0)", "unknown name 'nfs_x'"),  # a dog's terminal
        ("pair(ndog_x, 1.0, 2.0)", "'pair' takes 2 arguments, got more"),
    ],
)
@pytest.mark.parametrize("main", [evaluate.main, explain.main])
def test_a_sheep_program_that_does_not_fit_is_one_line_and_exit_2(
    files: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, message: str, main
) -> None:
    scenario_path, sheep = files
    sheep.write_text(text, encoding="utf-8")
    argv = arguments(scenario_path, sheep, "--episodes", "5")
    assert run(main, [*argv, "--out", str(tmp_path / "out")] if main is explain.main else argv) == 2
    error = capsys.readouterr().err
    assert error.startswith(f"error: {sheep}: {message}") and error.count("\n") == 1, error
    assert not (tmp_path / "out").exists()


def test_replay_records_the_sheep_programs_force(files: tuple[Path, Path], tmp_path: Path) -> None:
    scenario_path, sheep = files
    out = tmp_path / "pair.rrd"
    argv = arguments(scenario_path, sheep, "--episodes", "1", "--out", str(out))
    assert run(replay.main, argv) == 0
    entities = {chunk.entity_path for chunk in RrdReader(out).stream().to_chunks()}
    assert "/episode/0/sheep/program_force" in entities
