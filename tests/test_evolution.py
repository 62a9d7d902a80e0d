"""The generational loop and the run command: determinism whatever runs the episodes
(threads, a Dask cluster), the elite carried and re-measured, resume after a kill or a
Ctrl-C equal to an uninterrupted run, the run directory's files, bad input refused."""

from __future__ import annotations

import csv
import json
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers import TINY, make_scenario, trace, untimed, write_scenario

from evolution import sweep
from evolution.cli import EXIT_INTERRUPTED, run_command
from evolution.gp.algorithm import COLUMNS, Evolution, State
from evolution.gp.coevolution import CoState
from evolution.gp.fitness import DaskBackend, LocalBackend, generation_fitness, validation_fitness
from evolution.gp.primitives import encode
from evolution.gp.streams import generation_stream
from evolution.run import main
from evolution.runs.errors import RunError
from evolution.runs.rundir import load_checkpoint
from evolution.runs.runner import RunInterrupted
from evolution.runs.runner import evolve as evolve_run
from evolution.runs.versions import PACKAGES, versions
from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.simulate import simulate
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.rng import episode_seeds

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

SMALL = {
    "simulation": {"steps": 100},
    "episodes": 2,
    "seed": 7,
    "gp": {"population": 16, "generations": 4, "final_episodes": 50, "validation_episodes": 20},
}
# A run that cannot finish before it is stopped (about 0.1 s a generation); a stopped one is
# resumed for a few generations more than it saved and compared with an uninterrupted run
# of that length, so the tests do not depend on when the signal lands.
ENDLESS = {
    "name": "endless",
    "episodes": 4,
    "seed": 3,
    "gp": {"population": 30, "generations": 100_000, "final_episodes": 50, "validation_episodes": 20},
}
# The same endless run coevolving dogs and sheep programs (docs/world.md#coevolution).
ENDLESS_COEVOLUTION = {**ENDLESS, "name": "endless_coevolution", "coevolution": {"ciao_every": 4, "ciao_episodes": 10}}
# What a stopped and resumed run must share with an uninterrupted one, of each kind: the
# scenario, the files that must be equal, the summary's final measure and the checkpoint's class.
KINDS = {
    "one-sided": (ENDLESS, ("best.txt", "halloffame.txt"), "best_fitness", State),
    "coevolution": (
        ENDLESS_COEVOLUTION,
        ("best_dog.txt", "best_sheep.txt", "halloffame_dog.txt", "halloffame_sheep.txt", "ciao.csv", "master.csv"),
        "dog_vs_best_sheep",
        CoState,
    ),
}
REPOSITORY = Path(__file__).resolve().parent.parent


def evolve(scenario: Scenario, backend: object) -> State:
    """A whole run of `scenario` through `backend`."""
    return Evolution(scenario, backend).run()  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def small() -> Scenario:
    return make_scenario(**SMALL)


@pytest.fixture(scope="module")
def reference(small: Scenario) -> State:
    """The small run on the local backend, all threads."""
    return evolve(small, LocalBackend(small))


@pytest.fixture(scope="module")
def reference_best(small: Scenario, reference: State) -> str:
    """The small run's best program."""
    return str(Evolution(small, LocalBackend(small)).best_of_run(reference).best)


def test_runs_do_not_depend_on_the_number_of_threads(small: Scenario, reference: State) -> None:
    assert trace(evolve(small, LocalBackend(small, threads=1))) == trace(reference)
    assert len(reference.logbook) == 4 and reference.population[0].fitness.valid


@pytest.mark.slow
def test_a_dask_cluster_gives_the_local_result(
    small: Scenario, reference: State, reference_best: str, tmp_path: Path
) -> None:
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            assert trace(evolve(small, DaskBackend(small, client))) == trace(reference)
        run = tmp_path / "run"
        assert (
            main(
                [
                    str(write_scenario(tmp_path, SMALL)),
                    "--out",
                    str(run),
                    "--quiet",
                    "--dask",
                    cluster.scheduler_address,
                ]
            )
            == 0
        )
    assert (run / "best.txt").read_text().strip() == reference_best
    assert yaml.safe_load((run / "scenario.yaml").read_text())["parallel"]["backend"] == "dask"


@pytest.mark.parametrize("command", [main, sweep.main], ids=["run", "sweep"])
def test_dask_without_the_cluster_extra_is_one_line(
    command, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # `import distributed` raises ImportError
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as exit_:
        run_command(command, [str(write_scenario(tmp_path, TINY)), "--out", str(out), "--dask", "tcp://nowhere:8786"])
    error = capsys.readouterr().err
    assert exit_.value.code == 2
    assert error == 'error: --dask needs the cluster extra: pip install "shepherd-gp[cluster]"\n'
    assert not out.exists()


def test_the_elite_is_carried_and_measured_again(small: Scenario) -> None:
    evolution = Evolution(small, LocalBackend(small))
    state = evolution.start()
    best = str(state.best)
    evolution.advance(state)
    elite = state.population[0]
    assert str(elite) == best
    programs = [encode(individual, evolution.language) for individual in state.population]
    assert elite.fitness.values[0] == generation_fitness(evolution.backend, small, programs, small.seed, 1)[0]


def test_the_best_of_a_run_is_the_best_candidate_on_validation_episodes(small: Scenario, reference: State) -> None:
    evolution = Evolution(small, LocalBackend(small))
    pool = evolution.candidates(reference)
    texts = [str(individual) for individual in pool]
    assert len(set(texts)) == len(texts)
    assert {str(individual) for individual in reference.hall_of_fame} <= set(texts)
    assert str(reference.best) in texts
    chosen = evolution.best_of_run(reference)
    programs = [encode(individual, evolution.language) for individual in pool]
    fitness = validation_fitness(evolution.backend, small, programs, small.gp.validation_episodes, small.seed)
    assert (str(chosen.best), chosen.validation) == (texts[int(np.argmax(fitness))], fitness.max())
    assert [str(individual) for individual in chosen.candidates] == texts
    assert chosen.fractions is not None and np.array_equal(chosen.fractions.mean(axis=1), fitness)
    unvalidated = Evolution(small.with_overrides(**{"gp.validation_episodes": 0}), LocalBackend(small)).best_of_run(
        reference
    )
    assert (unvalidated.best, unvalidated.validation, unvalidated.fractions) == (reference.hall_of_fame[0], None, None)


def test_fitness_is_the_mean_captured_fraction_on_fresh_starts() -> None:
    scenario = make_scenario(episodes=3, seed=5)
    programs = [load_controller("simple-dog", scenario), program_from_text("pair(nfs_x, nfs_y)", scenario)]
    fitness = generation_fitness(LocalBackend(scenario), scenario, programs, scenario.seed, 2)
    # Episode e runs program e mod 2 from the e-th seed of the generation's own stream.
    seeds = episode_seeds(scenario.seed, 6, generation_stream(2))
    for index, program in enumerate(programs):
        alone = simulate(scenario, [program], np.zeros(3, dtype=np.int64), seeds[index::2])
        assert fitness[index] == alone.mean
    assert fitness[0] > 0


def test_the_run_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str], reference_best: str) -> None:
    scenario = write_scenario(tmp_path, SMALL)
    run = tmp_path / "run"
    assert main([str(scenario), "--out", str(run), "--workers", "1"]) == 0
    names = {
        "scenario.yaml",
        "logbook.csv",
        "logbook.json",
        "best.txt",
        "best_simplified.txt",
        "halloffame.txt",
        "fitness.png",
        "checkpoint.pkl",
        "summary.json",
    }
    assert names <= {path.name for path in run.iterdir()}
    with open(run / "logbook.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == COLUMNS and [int(row["generation"]) for row in rows] == [0, 1, 2, 3]
    assert [list(row) for row in json.loads((run / "logbook.json").read_text())] == [list(COLUMNS)] * 4
    summary = json.loads((run / "summary.json").read_text())
    assert summary["seed"] == 7 and summary["best_fitness"]["episodes"] == 50
    assert summary["versions"] == versions() and set(summary["versions"]) == {"python", *PACKAGES}
    simplified = (run / "best_simplified.txt").read_text().strip()
    # checked on as many episodes as the final measure's 50 (at most 1,000)
    assert summary["best_simplified_program"] == simplified and summary["best_simplified_verified"] == 50
    assert summary["best_simplified_size"] == len(program_from_text(simplified, loaded_scenario(run)))
    assert summary["best_simplified_size"] <= summary["best_size"]
    assert summary["best_program"] == (run / "best.txt").read_text().strip() == reference_best
    loaded = loaded_scenario(run)
    for line in (run / "halloffame.txt").read_text().splitlines():
        program_from_text(line, loaded)
    assert (run / "fitness.png").read_bytes()[:4] == b"\x89PNG"
    output = capsys.readouterr().out
    assert "generation 4/4" in output and "best" in output  # plain lines when not a terminal


def loaded_scenario(run: Path) -> Scenario:
    """The scenario a run directory holds."""
    return make_scenario(**yaml.safe_load((run / "scenario.yaml").read_text()))


def command(*args: str) -> list[str]:
    return [sys.executable, "-m", "evolution.run", *args]


def run_the_command(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """`python -m evolution.run args...` to its end, its output captured."""
    return subprocess.run(command(*args), cwd=REPOSITORY, capture_output=True, text=True, timeout=120, env=env)


def stop_midway(
    arguments: list[str], run: Path, signal_number: int, kind: type = State
) -> tuple[subprocess.CompletedProcess, int]:
    """Start the command on an endless run, send `signal_number` once a checkpoint exists,
    wait, and return the process and the latest generation its checkpoint (a `kind`) holds."""
    process = subprocess.Popen(
        command(*arguments),
        cwd=REPOSITORY,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # A shell's background job ignores SIGINT, and so would the command it starts: give
        # the command the default, as a terminal's Ctrl-C finds it.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    while not (run / "checkpoint.pkl").exists():
        assert process.poll() is None, process.communicate()
        time.sleep(0.005)
    process.send_signal(signal_number)
    stdout, stderr = process.communicate(timeout=300)
    assert not (run / "summary.json").exists()
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, stderr), load_checkpoint(
        run, kind
    ).state.generation


def uninterrupted(folder: Path, generations: int, data: dict = ENDLESS) -> Path:
    """The endless run (of `data`)'s first `generations` generations, run without a stop, in `folder`."""
    scenario = make_scenario(**data).with_overrides(**{"gp.generations": generations})
    return evolve_run(scenario, folder / f"uninterrupted-{generations}").run


def assert_same_run(run: Path, reference: Path, kind: str = "one-sided") -> None:
    _, names, measure, _ = KINDS[kind]
    for name in names:
        assert (run / name).read_text() == (reference / name).read_text()
    rows, expected = (untimed(json.loads((path / "logbook.json").read_text())) for path in (run, reference))
    assert rows == expected
    summary, reference_summary = (json.loads((path / "summary.json").read_text()) for path in (run, reference))
    assert summary[measure] == reference_summary[measure]


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
def test_resume_after_a_kill_equals_an_uninterrupted_run(tmp_path: Path, kind: str) -> None:
    data, _, _, state = KINDS[kind]
    run = tmp_path / "run"
    arguments = [str(write_scenario(tmp_path, data)), "--out", str(run), "--quiet"]
    _, saved = stop_midway(arguments, run, signal.SIGKILL, state)
    generations = saved + 3
    assert main(["--resume", str(run), "--generations", str(generations), "--quiet"]) == 0
    assert_same_run(run, uninterrupted(tmp_path, generations, data), kind)


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
def test_ctrl_c_saves_and_says_how_to_resume(tmp_path: Path, kind: str) -> None:
    data, _, _, state = KINDS[kind]
    run = tmp_path / "run"
    scenario = write_scenario(tmp_path, data)
    stopped, saved = stop_midway([str(scenario), "--out", str(run)], run, signal.SIGINT, state)
    assert stopped.returncode == EXIT_INTERRUPTED
    assert f"--resume {run}" in stopped.stderr and "Traceback" not in stopped.stderr
    generations = saved + 2
    assert main([str(scenario), "--out", str(run), "--resume", "--generations", str(generations), "--quiet"]) == 0
    assert_same_run(run, uninterrupted(tmp_path, generations, data), kind)


def test_an_interrupted_run_keeps_what_it_saved(tmp_path: Path) -> None:
    """Ctrl-C inside a generation's callbacks: RunInterrupted names the saved generation."""

    def interrupt_at_two(state: State) -> None:
        if state.generation == 2:
            raise KeyboardInterrupt

    scenario = make_scenario(**ENDLESS)
    with pytest.raises(RunInterrupted) as stopped:
        evolve_run(scenario, tmp_path / "run", on_generation=[interrupt_at_two])
    assert (stopped.value.generation, stopped.value.run) == (2, tmp_path / "run")
    assert load_checkpoint(tmp_path / "run").state.generation == 2 and not (tmp_path / "run" / "summary.json").exists()


def test_a_finished_run_can_be_extended(tmp_path: Path) -> None:
    run = tmp_path / "run"
    short = make_scenario(**ENDLESS).with_overrides(**{"gp.generations": 3})
    evolve_run(short, run)
    extended = evolve_run(short.with_overrides(**{"gp.generations": 5}), run, resume=True)
    assert len(extended.logbook) == 5 and extended.summary.generations == 5
    assert_same_run(run, uninterrupted(tmp_path, 5))
    with pytest.raises(RunError, match="has 5 generations already"):
        evolve_run(short, run, resume=True)


def test_a_bad_gp_section_is_refused_in_one_line(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path, {"name": "bad", "gp": {"population": 1}})
    result = run_the_command(str(scenario), "--out", str(tmp_path / "run"))
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("error: ") and "gp.population" in result.stderr
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    "data, arguments, words",
    [
        ({"gp": {"functions": ["add", "pow"]}}, [], "gp.functions"),
        ({"gp": {"ramp_depth": 12}}, [], "gp.ramp_depth"),
        ({"gp": {"p_mutation": 1.5}}, [], "gp.p_mutation"),
        ({"gp": {"max_depht": 5}}, [], "gp.max_depht: unknown key"),
        ({}, ["--generations", "0"], "gp.generations"),
        ({}, ["--workers", "99"], "workers: must be between 1 and"),
        ({}, ["--resume"], "no checkpoint.pkl here"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], data: dict, arguments: list[str], words: str
) -> None:
    scenario = write_scenario(tmp_path, {"name": "bad", **data})
    with pytest.raises(SystemExit) as exit_:
        run_command(main, [str(scenario), "--out", str(tmp_path / "run"), *arguments])
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and words in error, error


def test_a_run_directory_is_not_overwritten_nor_resumed_with_other_settings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = write_scenario(tmp_path, SMALL)
    assert main([str(scenario), "--out", str(tmp_path / "run"), "--quiet"]) == 0
    for arguments in (
        [str(scenario), "--out", str(tmp_path / "run")],
        ["--resume", str(tmp_path / "run"), "--seed", "4"],
    ):
        with pytest.raises(SystemExit) as exit_:
            run_command(main, arguments)
        assert exit_.value.code == 2
    errors = capsys.readouterr().err.splitlines()
    assert "already holds a run" in errors[0] and "other settings (seed)" in errors[1]


def test_a_checkpoint_of_an_earlier_version_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = write_scenario(tmp_path, SMALL | {"gp": SMALL["gp"] | {"generations": 2}})
    assert main([str(scenario), "--out", str(tmp_path / "run"), "--quiet"]) == 0
    checkpoint = tmp_path / "run" / "checkpoint.pkl"
    state = pickle.loads(checkpoint.read_bytes()).state  # an earlier version's checkpoint: the state alone
    state.population[0].fitness.wvalues = state.population[0].fitness.wvalues[:1]  # as before gp.tie_break
    checkpoint.write_bytes(pickle.dumps(state))
    with pytest.raises(SystemExit) as exit_:
        run_command(main, ["--resume", str(tmp_path / "run"), "--generations", "3"])
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and "written by an earlier version" in error, error


def test_help() -> None:
    result = run_the_command("--help", env={**os.environ, "COLUMNS": "120"})
    for option in (
        "--out",
        "--generations",
        "--population",
        "--seed",
        "--engine",
        "--workers",
        "--resume",
        "--quiet",
        "--dask",
    ):
        assert option in result.stdout
