"""The regeneration commands the results pages name still regenerate them: every
`python -m evolution.study NAME ...` of docs/results/*.md and docs/dogs/README.md names a
study and parses, the paths it names exist, and each study whose inputs are committed runs
in its dry mode (`--check`, the gallery's `--table`) on the committed data, which fails
(RunError) when a rerun would drop a row or a sweep it reads is missing.
"""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest

from evolution.runs.errors import RunError
from evolution.studies import future, learning, sheep_caps
from evolution.study import STUDIES, study_module

REPOSITORY = Path(__file__).resolve().parent.parent
PAGES = [*sorted((REPOSITORY / "docs" / "results").glob("*.md")), REPOSITORY / "docs" / "dogs" / "README.md"]
PREFIX = "python -m evolution.study"
#: How each study is run without its cost: the arguments added (a dry mode reads the committed
#: data and says what it would write).
DRY = {
    "baselines": ["--check"],
    "parity": ["--check"],
    "obstacles": ["--check"],
    "coevolution": ["--check"],
    "future": ["--check"],
    "learning": ["--check"],
    "sheep-caps": ["--check"],
    "time-to-quality": ["--check"],
    "prune": ["--check"],
    "gallery": ["--table"],
    "generalisation": ["--check"],
    "tune-strombom": ["--check"],
}
#: The studies whose inputs are not committed (run folders of their time), and the learning
#: study's training: parsed, never run.
NOT_RUN = {"stop-rule", "reanalyse", "learning run"}


def named_commands() -> list[tuple[str, list[str]]]:
    """Every study command of the pages, as (where, its words after the prefix): code lines
    (up to a `#` comment) and inline code spans (which may wrap a line)."""
    found = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        spans = re.findall(rf"`({re.escape(PREFIX)}[^`]*)`", text)
        lines = [line.split("#")[0] for line in text.splitlines() if line.strip().startswith(PREFIX)]
        for command in spans + lines:
            found.append((page.name, shlex.split(command)[len(PREFIX.split()) :]))
    return found


COMMANDS = named_commands()


def is_template(words: list[str]) -> bool:
    """Whether the command is not one to run as written: it has placeholders (`SCENARIO`,
    `<seed>`), or it is only the study's name and the study needs arguments (a mention)."""
    if any("<" in word or re.fullmatch(r"[A-Z]+", word) for word in words):
        return True
    if len(words) > 1:
        return False
    try:
        study_module(words[0]).build_parser().parse_args([])
    except SystemExit:
        return True
    return False


def test_the_pages_name_the_studies_they_were_made_with() -> None:
    assert {words[0] for _, words in COMMANDS} >= {"future", "learning", "sheep-caps", "time-to-quality", "gallery"}


@pytest.mark.parametrize(("page", "words"), COMMANDS, ids=[" ".join(words) for _, words in COMMANDS])
def test_a_named_command_parses_and_its_paths_exist(page: str, words: list[str]) -> None:
    assert words[0] in STUDIES, f"{page}: no study {words[0]}"
    if is_template(words):
        return
    study_module(words[0]).build_parser().parse_args(words[1:])
    for word in words[1:]:
        if word.startswith(("docs/sweeps/", "scenarios/")):
            assert (REPOSITORY / word).exists(), f"{page}: {' '.join(words)} names {word}, which does not exist"


RUN = sorted(
    {
        tuple(words)
        for _, words in COMMANDS
        if not is_template(words) and words[0] not in NOT_RUN and " ".join(words[:2]) not in NOT_RUN
    }
)


@pytest.mark.usefixtures("compiled")
@pytest.mark.parametrize("words", RUN, ids=[" ".join(words) for words in RUN])
def test_a_named_command_runs_dry_on_the_committed_data(
    words: tuple[str, ...], monkeypatch: pytest.MonkeyPatch, capsys
) -> None:
    """Without writing: the committed data are as the page left them (git sees no change)."""
    monkeypatch.chdir(REPOSITORY)  # the pages' paths are the repository's
    dry = [word for word in words[1:] if word not in DRY[words[0]]]
    assert study_module(words[0]).main([*dry, *DRY[words[0]]]) == 0
    assert capsys.readouterr().out.strip()


def test_the_future_study_refuses_a_missing_sweep_instead_of_dropping_its_rows(monkeypatch) -> None:
    """The three-dog corner under the sweep name it had before (`three_dogs`): the rows are not
    left out, the study stops and names it."""
    monkeypatch.setitem(future.CORNERS, "three_dogs", "three_dogs.yaml")
    with pytest.raises(RunError, match=r"^three_dogs: no sweep of it: none of .*three_dogs/sweep.json"):
        future.main(["--check"])


def test_the_future_study_s_check_names_a_row_a_rerun_would_drop(tmp_path: Path) -> None:
    committed = json.loads((REPOSITORY / "docs" / "results" / "future" / "future.json").read_text(encoding="utf-8"))
    committed["vision"]["70 / one dog"] = committed["vision"]["50 / one dog"]
    (tmp_path / "future.json").write_text(json.dumps(committed), encoding="utf-8")
    with pytest.raises(RunError, match=r"would drop 1 row\(s\) of future.json: vision: 70 / one dog$"):
        future.main(["--check", "--out", str(tmp_path)])


def test_the_learning_study_s_check_names_a_missing_seed(tmp_path: Path) -> None:
    committed = json.loads((REPOSITORY / "docs" / "results" / "learning" / "one_dog.json").read_text(encoding="utf-8"))
    label = learning.WORLDS["one_dog"].methods[1].label
    del committed["methods"][label]["runs"]["2"]
    (tmp_path / "one_dog.json").write_text(json.dumps(committed), encoding="utf-8")
    with pytest.raises(RunError, match=rf"{re.escape(label)}: no run of seed\(s\) 2$"):
        learning.main(["measure", "one_dog", "--check", "--results", str(tmp_path)])


def test_the_sheep_caps_check_names_the_rows_fewer_caps_would_drop(monkeypatch) -> None:
    monkeypatch.chdir(REPOSITORY)
    with pytest.raises(RunError, match=r"would drop its row\(s\) cap 0.02 seed 0, cap 0.05 seed 0, cap 0.5 seed 0$"):
        sheep_caps.main(["--caps", "0.005,0.01", "--seeds", "0", "--check"])
