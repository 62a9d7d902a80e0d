"""The seed study: one run per seed, its files, resume, a failed seed, bad input."""

from __future__ import annotations

import csv
import json
import statistics
from pathlib import Path

import pytest
from helpers import TINY, make_scenario

from evolution import evolve, sweep
from evolution.cli import run_command
from evolution.gp.fitness import LocalBackend, validation_fitness
from evolution.runs.versions import versions
from evolution.studies import sweeps
from evolution.sweep import parse_seeds
from shepherd_pymunk.controllers.loading import load_controller

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code


@pytest.mark.parametrize("text, seeds", [("0-3", [0, 1, 2, 3]), ("5", [5]), ("0,2, 7-8", [0, 2, 7, 8])])
def test_seeds(text: str, seeds: list[int]) -> None:
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["3-1", "a", "1,1", "-2", ""])
def test_bad_seeds_are_one_line(text: str, tiny_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        run_command(sweep.main, [str(tiny_file), "--seeds", text, "--out", str(tmp_path / "s")])
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and "--seeds" in error


def test_a_sweep_is_each_seeds_run(tiny_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sweep"
    assert sweep.main([str(tiny_file), "--seeds", "1-2", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [int(row["seed"]) for row in rows] == [1, 2] and all(row["status"] == "ok" for row in rows)
    data = json.loads((out / "sweep.json").read_text())
    for row, entry in zip(rows, data["seeds"]):
        alone = evolve(make_scenario(**TINY).with_overrides(seed=int(row["seed"])), tmp_path / f"alone-{row['seed']}")
        assert float(row["mean"]) == alone.fitness.mean and row["best_program"] == alone.best_text
        assert len(entry["curve"]) == 3 and float(row["cpu_seconds"]) > 0 and int(row["generations"]) == 3
        assert len(entry["curve_cpu"]) == 3 and entry["curve_cpu"] == sorted(entry["curve_cpu"])
        for target in sweeps.TARGETS:  # the time to quality is the curve's first generation above the level
            generation = entry[f"beat_{target}"]
            expected = None if generation is None else entry["curve_cpu"][generation]
            assert entry[f"cpu_to_{target}"] == expected
            assert (entry[f"wall_to_{target}"] is None) == (generation is None)
    assert data["versions"] == versions() and data["versions"]["numba"]
    assert data["summary"]["median"] == statistics.median(float(row["mean"]) for row in rows)
    assert set(data["summary"]["time_to"]) == {"simple_dog", "paper", "strombom"}
    tiny = make_scenario(**TINY)
    strombom = validation_fitness(
        LocalBackend(tiny), tiny, [load_controller("strombom", tiny)], tiny.gp.final_episodes, tiny.seed
    )
    assert data["summary"]["strombom"] == float(strombom[0])
    assert (out / "sweep.png").read_bytes()[:4] == b"\x89PNG"
    assert "median" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_:  # not again without --resume
        run_command(sweep.main, [str(tiny_file), "--seeds", "1-2", "--out", str(out)])
    assert exit_.value.code == 2


def test_a_sweep_of_pen_placements_has_no_simple_dog_level(tmp_path: Path) -> None:
    # simple-dog is written for one pen and refuses placements: the sweep still runs, without its level.
    placed = {**TINY, "pen": {"placements": [{"x": 0.0, "y": 0.0}, {"x": 0.0, "y": 37.5, "entrance": "right"}]}}
    outcome = sweeps.run_sweep(make_scenario(**placed), [0], tmp_path / "sweep")
    assert outcome.failed == [] and outcome.simple_dog is None
    data = json.loads((tmp_path / "sweep" / "sweep.json").read_text())
    assert data["summary"]["simple_dog"] is None and data["summary"]["beat_simple_dog"] is None
    assert data["summary"]["strombom"] is not None and data["seeds"][0]["beat_simple_dog"] is None
    assert "simple-dog" not in outcome.line


def test_resume_finishes_what_is_missing_and_a_failed_seed_keeps_the_others(
    tiny_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "sweep"
    real = sweeps.run_seed

    def broken(scenario_, seed, out_, workers):
        if seed == 4:
            raise RuntimeError("seed 4 broke")
        return real(scenario_, seed, out_, workers)

    monkeypatch.setattr(sweeps, "run_seed", broken)
    assert sweep.main([str(tiny_file), "--seeds", "3-4", "--out", str(out)]) == 1
    first = json.loads((out / "sweep.json").read_text())
    assert [entry["status"] for entry in first["seeds"]] == ["ok", "failed: RuntimeError: seed 4 broke"]
    assert first["summary"]["failed"] == [4]
    monkeypatch.setattr(sweeps, "run_seed", real)
    assert sweep.main([str(tiny_file), "--seeds", "3-4", "--out", str(out), "--resume"]) == 0
    second = json.loads((out / "sweep.json").read_text())
    assert second["seeds"][0]["best_program"] == first["seeds"][0]["best_program"]
    assert second["seeds"][1]["status"] == "ok"


def test_a_sweep_on_dask_is_the_local_sweep(tiny_file: Path, tmp_path: Path) -> None:
    from distributed import LocalCluster

    local, remote = tmp_path / "local", tmp_path / "dask"
    assert sweep.main([str(tiny_file), "--seeds", "5", "--out", str(local)]) == 0
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        assert (
            sweep.main([str(tiny_file), "--seeds", "5", "--out", str(remote), "--dask", cluster.scheduler_address]) == 0
        )
    here, there = (json.loads((out / "sweep.json").read_text())["seeds"] for out in (local, remote))
    assert [entry["best_program"] for entry in there] == [entry["best_program"] for entry in here]
    assert [entry["curve"] for entry in there] == [entry["curve"] for entry in here]


@pytest.mark.parametrize("name", ["..", ".", "a/b", "../up"])
def test_a_name_that_is_not_a_plain_file_name_is_refused(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The name names the sweep's folder (sweeps/<name>) and its runs': it may not lead out of them."""
    scenario = tmp_path / "named.yaml"
    scenario.write_text(f"name: {json.dumps(name)}\n", encoding="utf-8")
    work = tmp_path / "work"
    work.mkdir()
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(work)
        with pytest.raises(SystemExit) as exit_:
            run_command(sweep.main, [str(scenario), "--seeds", "0"])
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and "name: must be a plain file name" in error
    assert sorted(path.name for path in tmp_path.rglob("*")) == ["named.yaml", "work"]


def test_resume_with_another_scenario_is_refused_and_touches_nothing(
    tiny_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "sweep"
    assert sweep.main([str(tiny_file), "--seeds", "1", "--out", str(out)]) == 0
    capsys.readouterr()
    before = {str(path): (path.stat().st_mtime_ns, path.read_bytes()) for path in out.rglob("*") if path.is_file()}
    other = tmp_path / "other.yaml"
    other.write_text(tiny_file.read_text().replace("steps: 60", "steps: 70"), encoding="utf-8")
    with pytest.raises(SystemExit) as exit_:
        run_command(sweep.main, [str(other), "--seeds", "1-2", "--out", str(out), "--resume"])
    printed = capsys.readouterr()
    assert exit_.value.code == 2 and printed.out == "" and printed.err.count("\n") == 1
    assert f"{out / 'seed-1'} runs another scenario (it differs in simulation.steps)" in printed.err
    assert before == {str(p): (p.stat().st_mtime_ns, p.read_bytes()) for p in out.rglob("*") if p.is_file()}
