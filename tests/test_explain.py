"""The readable form of a program, and `python -m evolution.explain` end to end."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import SCENARIOS
from PIL import Image

from evolution import explain
from evolution.cli import run_command
from shepherd_pymunk.analysis.expression import Forest
from shepherd_pymunk.analysis.readable import case_of, cases, decision_tree, expression, render
from shepherd_pymunk.analysis.simplify import Simplified, simplify
from shepherd_pymunk.controllers.program import NOISE
from shepherd_pymunk.engines.episodes import Trajectories
from shepherd_pymunk.pictures.policy import running_frames
from shepherd_pymunk.scenario.features import feature_index
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario

ONE_DOG = Scenario()
REPRODUCTION = Path(__file__).resolve().parent.parent / "docs" / "reproduction"
SHORT_YAML = "simulation: {steps: 60}\n"


def readable(text: str, scenario: Scenario = ONE_DOG) -> list[str]:
    forest = Forest()
    return render(decision_tree(forest.parse(text, scenario), forest, scenario))


def test_qifs_become_nested_ifs_over_plain_arithmetic() -> None:
    assert readable("pair(qif(dog_y, nfs_y, sub(dog_x, 3.2), 1.0), mul(nfs_y, 0.5))") == [
        "if dog_y <= nfs_y:",
        "    force = (dog_x - 3.2, nfs_y * 0.5)  # case 1",
        "else:",
        "    force = (1.0, nfs_y * 0.5)  # case 2",
    ]


def test_a_comparison_made_on_the_way_is_not_made_again() -> None:
    lines = readable("pair(qif(dog_x, 25.0, 1.0, 2.0), add(nfs_x, qif(dog_x, 25.0, 3.0, 4.0)))")
    assert lines == [
        "if dog_x <= 25.0:",
        "    force = (1.0, nfs_x + 3.0)  # case 1",
        "else:",
        "    force = (2.0, nfs_x + 4.0)  # case 2",
    ]


@pytest.mark.parametrize(
    "text, shown",
    [
        ("sub(dog_x, sub(nfs_x, dog_y))", "dog_x - (nfs_x - dog_y)"),
        ("sub(sub(dog_x, nfs_x), dog_y)", "dog_x - nfs_x - dog_y"),
        ("mul(add(dog_x, 1.0), nfs_x)", "(dog_x + 1.0) * nfs_x"),
        ("div(dog_x, mul(nfs_x, 2.0))", "dog_x / (nfs_x * 2.0)"),
        ("neg(add(dog_x, nfs_x))", "-(dog_x + nfs_x)"),
        ("add(dog_x, -2.0)", "dog_x - 2.0"),
        ("sub(dog_x, -2.0)", "dog_x + 2.0"),
        ("add(dog_x, neg(nfs_x))", "dog_x - nfs_x"),
        ("mul(dog_x, -1.5)", "dog_x * -1.5"),
        ("neg(-3.25)", "-(-3.25)"),
        ("mul(dog_x, 3.605459415604846)", "dog_x * 3.605"),
        ("add(dog_x, 12345678.9)", "dog_x + 1.235e+07"),
        (f"qif({NOISE}, 0.0, dog_x, nfs_x)", f"(dog_x if {NOISE}() <= 0.0 else nfs_x)"),
    ],
)
def test_expressions_read_as_arithmetic(text: str, shown: str) -> None:
    assert expression(Forest().parse(f"pair({text}, 0.0)", ONE_DOG).children[0]) == shown


def test_a_case_is_found_as_the_evaluator_decides() -> None:
    forest = Forest()
    tree = decision_tree(
        forest.parse("pair(qif(dog_x, 25.0, 1.0, qif(nfs_y, dog_y, 2.0, 3.0)), 0.0)", ONE_DOG), forest, ONE_DOG
    )
    assert [case.number for case in cases(tree)] == [1, 2, 3]
    layout = feature_index(ONE_DOG)

    def features(**values: float) -> np.ndarray:
        out = np.zeros(len(layout))
        for name, value in values.items():
            out[layout[name]] = value
        return out

    assert case_of(tree, features(dog_x=25.0, dog_y=1.0, nfs_y=2.0)) == 1
    assert case_of(tree, features(dog_x=26.0, dog_y=5.0, nfs_y=2.0)) == 2
    assert case_of(tree, features(dog_x=26.0, dog_y=1.0, nfs_y=2.0)) == 3


def test_many_qifs_stay_within_the_case_limit() -> None:
    text = (REPRODUCTION / "three_dogs_four_functions_best.txt").read_text(encoding="utf-8")
    scenario = load_scenario(SCENARIOS / "paper" / "three_dogs.yaml")
    forest = Forest()
    tree = decision_tree(forest.parse(simplify(text, scenario).text, scenario), forest, scenario)
    assert 2 <= len(cases(tree)) <= 24


def run_explain(argv: list[str]) -> int:
    with pytest.raises(SystemExit) as exit_:
        run_command(explain.main, argv)
    return exit_.value.code


@pytest.fixture()
def short_scenario(tmp_path: Path) -> Path:
    path = tmp_path / "short.yaml"
    path.write_text(SHORT_YAML, encoding="utf-8")
    return path


def test_explain_writes_its_files(
    tmp_path: Path, short_scenario: Path, capsys: pytest.CaptureFixture[str], compiled: None
) -> None:
    program = tmp_path / "best.txt"
    program.write_text((REPRODUCTION / "one_dog_best.txt").read_text(encoding="utf-8"), encoding="utf-8")
    out = tmp_path / "out"
    assert run_explain([str(short_scenario), "--controller", str(program), "--episodes", "30", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    result = simplify(program.read_text(encoding="utf-8"), Scenario())
    assert f"{result.size_before} nodes -> {result.size_after} nodes" in printed
    assert "verification: passed: 30 episodes" in printed and "if " in printed and "# case 1" in printed
    assert sorted(p.name for p in out.iterdir()) == ["behaviour.png", "explain.md", "policy.png", "simplified.txt"]
    assert (out / "simplified.txt").read_text(encoding="utf-8") == result.text + "\n"
    markdown = (out / "explain.md").read_text(encoding="utf-8")
    for part in (
        f"from {result.size_before} to {result.size_after} nodes",
        "Verification: passed",
        "```python",
        "# case 1",
        result.text,
        "Never read: none",
        "policy.png",
        "behaviour.png",
    ):
        assert part in markdown
    for picture in ("policy.png", "behaviour.png"):
        with Image.open(out / picture) as image:
            assert image.format == "PNG"
            assert len(np.unique(np.asarray(image.convert("RGB")).reshape(-1, 3), axis=0)) > 20, "not blank"


def test_explain_defaults_to_a_folder_named_after_the_program(
    tmp_path: Path, short_scenario: Path, monkeypatch: pytest.MonkeyPatch, compiled: None
) -> None:
    monkeypatch.chdir(tmp_path)
    assert run_explain([str(short_scenario), "--controller", "simple-dog", "--episodes", "5"]) == 0
    assert (tmp_path / "explain-simple-dog" / "explain.md").is_file()


def test_a_failed_verification_exits_1_and_says_so(
    tmp_path: Path,
    short_scenario: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    compiled: None,
) -> None:
    def wrong(text: str, scenario: Scenario) -> Simplified:
        return Simplified(text, "pair(0.0, 0.0)", 1, 1, (), tuple(scenario.feature_names()))

    monkeypatch.setattr(explain, "simplify", wrong)
    out = tmp_path / "out"
    assert run_explain([str(short_scenario), "--controller", "simple-dog", "--episodes", "5", "--out", str(out)]) == 1
    assert "FAILED" in capsys.readouterr().out
    assert "FAILED" in (out / "explain.md").read_text(encoding="utf-8")


@pytest.mark.parametrize(
    "case",
    [
        "unknown scenario key",
        "missing program",
        "malformed program",
        "out is a file",
        "out under a file",
        "no episodes",
        "negative seed",
        "not a program tree",
    ],
)
def test_explain_bad_input_is_one_line_and_exit_2(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text("sheep: {colour: white}\n" if case == "unknown scenario key" else SHORT_YAML, encoding="utf-8")
    program = tmp_path / "best.txt"
    program.write_text("pair(add(dog_x), 1.0)" if case == "malformed program" else "pair(dog_x, 1.0)", encoding="utf-8")
    a_file = tmp_path / "a-file"
    a_file.write_text("", encoding="utf-8")
    out = {"out is a file": a_file, "out under a file": a_file / "out"}.get(case, tmp_path / "out")
    controller = {"missing program": str(tmp_path / "missing.txt"), "not a program tree": "strombom"}.get(
        case, str(program)
    )
    argv = [
        str(scenario),
        "--controller",
        controller,
        "--out",
        str(out),
        "--episodes",
        "0" if case == "no episodes" else "5",
    ]
    if case == "negative seed":
        argv += ["--seed", "-1"]
    assert run_explain(argv) == 2
    error = capsys.readouterr().err
    assert error.startswith("error: ") and error.count("\n") == 1, error
    assert not (tmp_path / "out").exists(), "nothing written"
    assert a_file.read_text(encoding="utf-8") == ""


def test_the_behaviour_picture_counts_only_the_frames_an_episode_runs() -> None:
    trajectories = Trajectories.allocate(2, 2, 5, 2, 1)
    trajectories.captured_at[:] = [[1, 3], [-1, 2]]  # every sheep penned by frame 3; one stays free
    np.testing.assert_array_equal(
        running_frames(trajectories), [[True, True, True, True, False], [True, True, True, True, True]]
    )
