"""The reproduction command end to end, in its quick mode, and its failure handling."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from evolution import paper
from evolution.runs.versions import versions
from evolution.studies import reproduction
from evolution.studies.experiments import Experiment
from evolution.studies.report import CONTROLLERS, FIGURES, VARIANTS

pytestmark = pytest.mark.slow  # every test here runs the reproduction end to end


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One quick reproduction, shared by the tests of this module."""
    out = tmp_path_factory.mktemp("paper") / "report"
    assert paper.main(["--quick", "--out", str(out), "--seed", "3"]) == 0
    return out


def test_quick_run_writes_every_file(quick_report: Path) -> None:
    for name in ("REPORT.md", "results.json", *FIGURES):
        path = quick_report / name
        assert path.is_file() and path.stat().st_size > 0, name
    assert json.loads((quick_report / "results.json").read_text())["versions"] == versions()
    recordings = list((quick_report / "runs").rglob("best.rrd"))
    assert len(recordings) == 7  # split-dog; one dog and three dogs: six functions, four, the improved search


def test_every_table_is_filled(quick_report: Path) -> None:
    report = (quick_report / "REPORT.md").read_text()
    assert "failed" not in report and "FAILED" not in report
    # every evolved program is shown simplified, checked on the report's episodes
    assert report.count("Simplified exactly") == report.count("the two programs on the same episodes: passed") == 7
    rows = [line for line in report.splitlines() if line.startswith("| ") and not line.startswith("| ---")]
    names = {row.split("|")[1].strip() for row in rows}
    assert set(CONTROLLERS) <= names
    for row in rows[1:]:
        cells = [cell.strip() for cell in row.strip("|").split("|")]
        if cells[0] in ("controller", "condition", "search"):
            continue
        if "`docs/sweeps/" in row:  # the seed-spread table of the committed sweeps: median, min, max
            assert all(re.fullmatch(r"\d\.\d{3}", cell) for cell in cells[2:5]), row
            continue
        assert re.search(r"\d\.\d{3} \+- \d\.\d{3}", row), row
    results = json.loads((quick_report / "results.json").read_text())
    assert all(results["experiments"][v.name]["status"] == "ok" for v in VARIANTS)


def test_results_are_reproducible_and_resume_skips_finished(quick_report: Path, monkeypatch) -> None:
    before = json.loads((quick_report / "results.json").read_text())
    ran = []
    monkeypatch.setattr(reproduction.Paper, "baseline", lambda self, experiment: ran.append(experiment) or {})
    assert paper.main(["--quick", "--out", str(quick_report), "--seed", "3", "--resume"]) == 0
    assert ran == []
    after = json.loads((quick_report / "results.json").read_text())
    assert after["experiments"] == before["experiments"]


def test_one_failure_keeps_the_others(tmp_path: Path, monkeypatch) -> None:
    def broken(self, experiment: Experiment) -> dict:
        raise RuntimeError(f"{experiment.name} broke")

    monkeypatch.setattr(reproduction.Paper, "baseline", broken)
    monkeypatch.setattr(
        reproduction,
        "QUICK",
        reproduction.Sizes(episodes=20, one_dog=(6, 2), three_dogs=(6, 1), split_generations=1, validation_episodes=5),
    )
    out = tmp_path / "report"
    assert paper.main(["--quick", "--out", str(out)]) == 1
    results = json.loads((out / "results.json").read_text())["experiments"]
    assert results["rand-dog"]["status"] == "failed" and "rand-dog broke" in results["rand-dog"]["error"]
    assert results["one-dog evolved"]["status"] == "ok"
    assert "failed: RuntimeError: rand-dog broke" in (out / "REPORT.md").read_text()


def test_existing_report_is_not_overwritten(quick_report: Path, capsys) -> None:
    with pytest.raises(SystemExit) as exit_info:
        paper.run_command(paper.main, ["--quick", "--out", str(quick_report)])
    assert exit_info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_resume_with_other_settings_is_refused(quick_report: Path, capsys) -> None:
    with pytest.raises(SystemExit) as exit_info:
        paper.run_command(paper.main, ["--quick", "--out", str(quick_report), "--seed", "4", "--resume"])
    assert exit_info.value.code == 2
    assert "same --seed and --quick" in capsys.readouterr().err
