"""A run directory is the run's record: kill -9 at random points and resume gives the
uninterrupted run's files, recordings included; a finished run resumed changes nothing; an
edited scenario.yaml, another --out, a user's folder are refused in one line; temporary
files of a killed session are removed; no command writes outside its folder."""

from __future__ import annotations

import csv
import io
import json
import os
import pickle
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from helpers import TINY, failure, make_scenario, rrd_contents, trace, untimed, write_scenario

from evolution import evaluate, explain, render, replay, run, sweep
from evolution.gp.algorithm import Evolution
from evolution.gp.coevolution import CoState
from evolution.runs.rundir import Checkpoint
from evolution.runs.runner import RunInterrupted, evolve
from shepherd_pymunk.outputs import atomic
from shepherd_pymunk.scenario.schema import ScenarioError

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

REPOSITORY = Path(__file__).resolve().parent.parent
# TINY for 6 generations, replaying every second one: evolution.rrd replays 0, 2, 4 and 5.
RECORDED = TINY | {"gp": TINY["gp"] | {"generations": 6}, "recording": {"every": 2, "best_episodes": 1}}
# A coevolution run of TINY's size, its CIAO table of every generation's champions.
COEVOLVING = TINY | {"gp": TINY["gp"] | {"generations": 4}, "coevolution": {"ciao_every": 1, "ciao_episodes": 10}}
TIMES = ("seconds", "evolution_seconds", "final_seconds")


def snapshot(folder: Path) -> dict[str, tuple[int, bytes]]:
    """Every file below `folder`: its modification time (ns) and its bytes."""
    return {
        str(path.relative_to(folder)): (path.stat().st_mtime_ns, path.read_bytes())
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


def _untimed_csv(text: str) -> list[dict[str, str]]:
    return untimed(list(csv.DictReader(io.StringIO(text))))


def assert_same_outputs(run_folder: Path, reference: Path) -> None:
    """Every file of `run_folder` equals `reference`'s, but for the times a run measures:
    the recordings hold the same entities with the same data at each step."""
    names = sorted(path.name for path in run_folder.iterdir())
    assert names == sorted(path.name for path in reference.iterdir())
    for name in names:
        mine, theirs = run_folder / name, reference / name
        if name.endswith(".rrd"):
            assert rrd_contents(mine) == rrd_contents(theirs), name
        elif name == "logbook.json":
            assert untimed(json.loads(mine.read_text())) == untimed(json.loads(theirs.read_text()))
        elif name == "logbook.csv":
            assert _untimed_csv(mine.read_text()) == _untimed_csv(theirs.read_text())
        elif name == "summary.json":
            summaries = [json.loads(path.read_text()) for path in (mine, theirs)]
            assert [{k: v for k, v in s.items() if k not in TIMES} for s in summaries[:1]] == [
                {k: v for k, v in summaries[1].items() if k not in TIMES}
            ]
        elif name == "checkpoint.pkl":
            kept: list[Checkpoint] = [pickle.loads(path.read_bytes()) for path in (mine, theirs)]
            assert (kept[0].scenario, kept[0].bests) == (kept[1].scenario, kept[1].bests)
            if isinstance(kept[0].state, CoState):
                assert [untimed(k.state.logbook) for k in kept[:1]] == [untimed(kept[1].state.logbook)]
                assert kept[0].state.champions == kept[1].state.champions
            else:
                assert trace(kept[0].state) == trace(kept[1].state)
        else:
            assert mine.read_bytes() == theirs.read_bytes(), name


def replayed_generations(path: Path) -> set[int]:
    return {int(entity.split("/")[2]) for entity, _, _ in rrd_contents(path) if entity.startswith("/replay/")}


def killed_and_resumed(tmp_path: Path, data: dict, kills: int) -> tuple[Path, Path, list]:
    """The run of `data` killed `kills` times (tests/killing.py) and resumed to its end, an
    uninterrupted one, and how each session ended."""
    scenario = write_scenario(tmp_path, data)
    killed, reference = tmp_path / "killed", tmp_path / "reference"
    killing = [str(REPOSITORY / "tests" / "killing.py"), str(scenario), str(killed), str(reference), str(kills), "4"]
    driver = subprocess.run(
        [sys.executable, *killing],
        cwd=REPOSITORY,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert driver.returncode == 0, driver.stderr
    sessions = json.loads(driver.stdout)
    print(sessions)  # how each session ended, the generation then saved, whether the run had finished
    assert all(ending in ("killed", "0") for ending, _, _ in sessions[:kills])
    assert [ending for ending, _, _ in sessions[kills:]] == ["0", "0"] and sessions[kills][2]
    return killed, reference, sessions


@pytest.mark.slow
def test_kill_9_at_20_random_points_then_resume_gives_the_uninterrupted_runs_files(tmp_path: Path) -> None:
    killed, reference, _ = killed_and_resumed(tmp_path, RECORDED, 20)
    assert replayed_generations(killed / "evolution.rrd") == {0, 2, 4, 5}
    assert_same_outputs(killed, reference)


@pytest.mark.slow
def test_a_coevolution_killed_at_random_points_gives_the_uninterrupted_runs_files(tmp_path: Path) -> None:
    killed, reference, _ = killed_and_resumed(tmp_path, COEVOLVING, 8)
    assert {"ciao.csv", "master.png", "best_sheep.txt"} <= {path.name for path in killed.iterdir()}
    assert_same_outputs(killed, reference)


@pytest.mark.parametrize("coevolving", [False, True], ids=["one-sided", "coevolution"])
def test_a_run_killed_after_every_checkpoint_resumes_to_the_uninterrupted_runs_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, coevolving: bool
) -> None:
    """Each session killed as soon as its next generation's checkpoint is in place, before
    that generation's logbook and halls of fame: the last session, with nothing left to
    evolve, still writes every file an uninterrupted run leaves."""
    data = COEVOLVING if coevolving else RECORDED
    reference, killed = tmp_path / "reference", tmp_path / "killed"
    evolve(make_scenario(**data), reference)
    replace, saved = os.replace, [-1]

    def dying_after_a_new_checkpoint(source: str, target: str) -> None:
        replace(source, target)
        if Path(target).name == "checkpoint.pkl":
            generation = pickle.loads(Path(target).read_bytes()).state.generation
            if generation > saved[0]:
                saved[0] = generation
                raise KeyboardInterrupt  # as a kill here: nothing after it is written

    monkeypatch.setattr(os, "replace", dying_after_a_new_checkpoint)
    for generation in range(data["gp"]["generations"]):
        with pytest.raises(RunInterrupted):
            evolve(make_scenario(**data), killed, resume=generation > 0)
    monkeypatch.setattr(os, "replace", replace)
    assert not (killed / "summary.json").exists()
    evolve(make_scenario(**data), killed, resume=True)
    assert_same_outputs(killed, reference)


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished run of RECORDED."""
    folder = tmp_path_factory.mktemp("finished")
    out = folder / "run"
    assert run.main([str(write_scenario(folder, RECORDED)), "--out", str(out), "--quiet"]) == 0
    return out


def test_resuming_a_finished_run_says_so_and_changes_nothing(
    finished: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = snapshot(finished)
    assert run.main(["--resume", str(finished)]) == 0
    assert "the run there is finished (6 generations); nothing to do" in capsys.readouterr().out
    assert snapshot(finished) == before
    assert replayed_generations(finished / "evolution.rrd") == {0, 2, 4, 5}


def test_a_finished_run_resumed_gives_its_result_as_its_files_hold_it(tmp_path: Path) -> None:
    """Every part of the summary (the readable dog, the validation curve) read back as it was made."""
    options = {"readable": True, "stop_after": 5, "stop_episodes": 4, "restart_after": 2}
    scenario = make_scenario(**TINY | {"gp": TINY["gp"] | options})
    made = evolve(scenario, tmp_path / "run")
    assert made.summary.readable is not None and made.summary.validation_curve is not None
    again = evolve(scenario, tmp_path / "run", resume=True)
    assert again.summary == made.summary and again.logbook == made.logbook and str(again.best) == str(made.best)


def test_a_resumed_run_that_was_killed_keeps_the_replays_it_had_recorded(tmp_path: Path) -> None:
    """Ctrl-C at generation 3, then resume: evolution.rrd replays 0 and 2 of the first session too."""

    def interrupt_at_three(state) -> None:
        if state.generation == 3:
            raise KeyboardInterrupt

    out = tmp_path / "run"
    with pytest.raises(RunInterrupted):
        evolve(make_scenario(**RECORDED), out, on_generation=[interrupt_at_three])
    assert replayed_generations(out / "evolution.rrd") == {0, 2}  # as far as it got
    assert run.main(["--resume", str(out), "--quiet"]) == 0
    assert replayed_generations(out / "evolution.rrd") == {0, 2, 4, 5}


def test_a_checkpoint_of_an_earlier_version_resumes_with_its_scenario_yaml(tmp_path: Path) -> None:
    """The state alone, as an earlier version saved it: scenario.yaml is its scenario, and
    evolution.rrd replays the generations evolved since."""
    out = tmp_path / "run"
    evolve(make_scenario(**RECORDED).with_overrides(**{"gp.generations": 3}), out)
    checkpoint = out / "checkpoint.pkl"
    checkpoint.write_bytes(pickle.dumps(pickle.loads(checkpoint.read_bytes()).state))
    assert run.main(["--resume", str(out), "--generations", "6", "--quiet"]) == 0
    assert replayed_generations(out / "evolution.rrd") == {4, 5}
    assert pickle.loads(checkpoint.read_bytes()).bests[:3] == ("", "", "")


@pytest.mark.parametrize(
    "edit, key",
    [({"seed": 9}, "seed"), ({"sheep": {"count": 3}}, "sheep.count"), ({"name": "other"}, "name")],
)
def test_an_edited_scenario_yaml_is_refused_and_nothing_changes(
    tmp_path: Path, finished: Path, capsys: pytest.CaptureFixture[str], edit: dict, key: str
) -> None:
    out = tmp_path / "run"
    shutil.copytree(finished, out)  # copy2: the times kept, for the snapshot
    data = yaml.safe_load((out / "scenario.yaml").read_text())
    for section, value in edit.items():
        data[section] = data[section] | value if isinstance(value, dict) else value
    (out / "scenario.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    before = snapshot(out)
    error = failure(run.main, ["--resume", str(out), "--generations", "8"], capsys)
    assert f"{out / 'scenario.yaml'}: differs from the scenario its checkpoint.pkl recorded ({key})" in error
    assert snapshot(out) == before


def test_resume_with_another_out_is_refused(tmp_path: Path, finished: Path, capsys: pytest.CaptureFixture[str]) -> None:
    error = failure(run.main, ["--resume", str(finished), "--out", str(tmp_path / "elsewhere")], capsys)
    assert "a resumed run stays in its own folder" in error
    assert not (tmp_path / "elsewhere").exists()


@pytest.mark.parametrize("case", ["a user's best.txt", "a run without its checkpoint"])
def test_a_folder_that_holds_something_else_is_not_written(
    case: str, tmp_path: Path, finished: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "folder"
    if case == "a user's best.txt":
        out.mkdir()
        (out / "best.txt").write_text("add(1.0, 2.0)\n")
    else:
        shutil.copytree(finished, out)
        (out / "checkpoint.pkl").unlink()
    before = snapshot(out)
    error = failure(run.main, [str(write_scenario(tmp_path, TINY)), "--out", str(out), "--quiet"], capsys)
    assert f"{out}: holds files that are not a run's checkpoint (best" in error
    assert snapshot(out) == before


def test_a_run_refused_in_its_first_generation_leaves_no_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def refuse(self: Evolution) -> None:
        raise ScenarioError("<test>: refused in generation 0")

    monkeypatch.setattr(Evolution, "start", refuse)
    failure(run.main, [str(write_scenario(tmp_path, TINY)), "--out", str(tmp_path / "run"), "--quiet"], capsys)
    assert not (tmp_path / "run").exists()


def test_the_temporary_files_of_a_killed_session_are_removed(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path, TINY)
    out = tmp_path / "run"
    out.mkdir()
    (out / ".checkpoint.pkl.k95v7kkw.tmp").write_bytes(b"half a checkpoint")  # killed before it saved
    assert run.main([str(scenario), "--out", str(out), "--quiet", "--generations", "2"]) == 0
    (out / ".evolution.rrd.a1b2c3d4.tmp").write_bytes(b"half a recording")  # killed while it finished
    (out / "summary.json").unlink()
    assert run.main(["--resume", str(out), "--quiet"]) == 0
    assert not [path.name for path in out.iterdir() if path.name.endswith(".tmp")]


def test_no_command_writes_outside_its_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Every file each command writes, in a folder of its own, lies in that folder."""
    scenario = write_scenario(tmp_path, TINY)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)  # where a default would go
    written: list[Path] = []
    real = atomic.os.replace

    def replace(source: str, target: str) -> None:
        written.append(Path(target).absolute())
        real(source, target)

    monkeypatch.setattr(atomic.os, "replace", replace)
    best = str(tmp_path / "best.txt")
    Path(best).write_text("pair(sub(nfs_x, dog_x), sub(nfs_y, dog_y))\n")
    commands = {
        "run": (run.main, [str(scenario), "--out", "out/run", "--quiet"]),
        "sweep": (sweep.main, [str(scenario), "--seeds", "1", "--out", "out/sweep"]),
        "replay": (replay.main, [str(scenario), "--controller", best, "--out", "out/replay/x.rrd"]),
        "render": (render.main, [str(scenario), "--controller", best, "--out", "out/render/x.png"]),
        "explain": (explain.main, [str(scenario), "--controller", best, "--episodes", "20", "--out", "out/explain"]),
        "evaluate": (evaluate.main, [str(scenario), "--controller", best, "--episodes", "2"]),
    }
    around = sorted(path.name for path in tmp_path.iterdir())
    for name, (main, argv) in commands.items():
        written.clear()
        assert main(argv) == 0, name
        folder = (work / "out" / name).absolute()
        outside = [path for path in written if not path.is_relative_to(folder)]
        assert not outside, (name, outside)
        assert [path.name for path in work.iterdir()] == ["out"], name
        assert sorted(path.name for path in tmp_path.iterdir()) == around, name
    capsys.readouterr()
    assert sorted(path.name for path in (work / "out").iterdir()) == sorted(set(commands) - {"evaluate"})
