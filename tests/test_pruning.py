"""Approximate pruning (`analysis.pruning`, `explain --prune`): a new program, measured as one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evolution import explain
from evolution.cli import run_command
from shepherd_pymunk.analysis.expression import Forest, to_text
from shepherd_pymunk.analysis.pruning import evaluate_on, observed_features, prune, pruned_node
from shepherd_pymunk.controllers.loading import load_controller, program_from_text, simple_dog_text
from shepherd_pymunk.controllers.program import evaluate
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.schema import Scenario

ONE_DOG = Scenario()
NAMES = ONE_DOG.feature_names()  # dog_x, dog_y, nfs_x, nfs_y
SHORT = ONE_DOG.with_overrides(**{"simulation.steps": 60})


def counted(text: str, rows: list[list[float]]) -> tuple[Forest, object, dict]:
    forest = Forest()
    root = forest.parse(text, ONE_DOG)
    return forest, root, evaluate_on(root, NAMES, np.array(rows, dtype=float)).taken


def test_each_side_of_a_qif_is_counted_only_where_it_is_reached() -> None:
    rows = [[x, 0.0, 0.0, 0.0] for x in (1.0, 2.0, 10.0, 20.0, 30.0)]
    _, root, taken = counted("pair(qif(dog_x, 5.0, qif(dog_x, 1.5, 1.0, 2.0), 3.0), 0.0)", rows)
    outer, inner = root.children[0], root.children[0].children[2]
    assert taken[outer] == (2, 3)  # dog_x <= 5 on two rows
    assert taken[inner] == (1, 1)  # reached on those two only


def test_a_side_taken_on_fewer_than_the_share_of_steps_is_dropped() -> None:
    rows = [[x, 0.0, 0.0, 0.0] for x in (1.0, 2.0, 10.0, 20.0, 30.0)]
    forest, root, taken = counted("pair(qif(dog_x, 5.0, 1.0, 2.0), 0.0)", rows)
    assert to_text(pruned_node(forest, root, taken, 5, 0.5)) == "pair(2.0, 0.0)"  # 2 of 5 steps < 0.5
    assert to_text(pruned_node(forest, root, taken, 5, 0.4)) == "pair(qif(dog_x, 5.0, 1.0, 2.0), 0.0)"


def test_nan_takes_the_else_side_as_in_the_engines() -> None:
    _, root, taken = counted("pair(qif(div(dog_x, 0.0), 1.0, 1.0, 2.0), 0.0)", [[0.0, 0.0, 0.0, 0.0]])
    assert taken[root.children[0]] == (1, 0)  # protected division: 0 / 0 is 1, and 1 <= 1


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(*(st.floats(-200, 200) for _ in range(4))), min_size=1, max_size=20))
def test_the_vectorised_evaluation_is_the_engines_evaluator(rows: list[tuple[float, ...]]) -> None:
    text = simple_dog_text(ONE_DOG)
    program = program_from_text(text, ONE_DOG)
    features = np.array(rows, dtype=float)
    force = evaluate_on(Forest().parse(text, ONE_DOG), NAMES, features).force
    stack, state = np.zeros(program.stack_size), np.zeros(1, dtype=np.uint64)
    for row, (fx, fy) in zip(features, force):
        ex, ey = evaluate(program.code, program.code_args, row, stack, state)
        assert (fx, fy) == (ex if np.isfinite(ex) else 0.0, ey if np.isfinite(ey) else 0.0)


def test_observed_features_are_what_each_dog_read_at_each_step(compiled: None) -> None:
    trajectories = run_episodes(SHORT, load_controller("simple-dog", SHORT), 2, seed=4, trajectories=True).trajectories
    features = observed_features(SHORT, trajectories)
    assert features.shape == (2 * 60, 4)
    np.testing.assert_array_equal(features[61, :2], trajectories.dogs[1, 1, 0])  # episode 1, step 1: dog_x, dog_y


def test_a_pruned_program_that_drops_nothing_is_the_simplified_one(compiled: None) -> None:
    trajectories = run_episodes(SHORT, load_controller("simple-dog", SHORT), 3, seed=4, trajectories=True).trajectories
    kept = prune(simple_dog_text(SHORT), SHORT, trajectories, 0.0)
    assert kept.differs == 0.0 and kept.size <= len(load_controller("simple-dog", SHORT))
    cut = prune(simple_dog_text(SHORT), SHORT, trajectories, 0.2)
    assert cut.size < kept.size and 0.0 <= cut.differs < 1.0


def test_noise_cannot_be_pruned() -> None:
    with pytest.raises(ValueError, match="noise"):
        evaluate_on(Forest().parse("pair(uniform_noise, 0.0)", ONE_DOG), NAMES, np.zeros((1, 4)))


def test_explain_prune_writes_another_program_beside_the_original(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], compiled: None
) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text("simulation: {steps: 60}\n", encoding="utf-8")
    out = tmp_path / "out"
    argv = [str(scenario), "--controller", "simple-dog", "--episodes", "5", "--prune", "0.2", "--out", str(out)]
    with pytest.raises(SystemExit) as exit_:
        run_command(explain.main, argv)
    assert exit_.value.code == 0
    pruned = (out / "pruned.txt").read_text(encoding="utf-8").strip()
    assert program_from_text(pruned, SHORT) and pruned != (out / "simplified.txt").read_text(encoding="utf-8").strip()
    markdown = (out / "explain.md").read_text(encoding="utf-8")
    assert "## Pruned: another program" in markdown and "| original |" in markdown and "| pruned |" in markdown
    assert "Pruned: another program" in capsys.readouterr().out


@pytest.mark.parametrize("share", ["0", "1", "-0.1", "1.5"])
def test_a_share_out_of_range_is_one_line_and_exit_2(
    share: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_:
        run_command(
            explain.main,
            [
                "scenarios/paper/one_dog.yaml",
                "--controller",
                "simple-dog",
                "--prune",
                share,
                "--out",
                str(tmp_path / "out"),
            ],
        )
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and "--prune" in error
    assert not (tmp_path / "out").exists()
