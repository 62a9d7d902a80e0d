"""The run's readable dog (`gp.readable`, evolution/gp/readable.py): the smallest program
within one standard error of the best on the validation episodes, a program of its own."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import make_scenario

from evolution import LocalBackend, evolve
from evolution.gp.fitness import final_fractions
from evolution.gp.primitives import Individual, language, tree_from_text
from evolution.gp.readable import SizeArchive, choose_readable
from evolution.runs.errors import RunError
from evolution.runs.runner import reanalyse
from shepherd_pymunk.analysis.simplify import simplify
from shepherd_pymunk.controllers.loading import program_from_text, simple_dog_text

SHORT = make_scenario(simulation={"steps": 60})
SMALL = "pair(nfs_x, nfs_y)"


def individual(text: str, fitness: float) -> Individual:
    tree = tree_from_text(text, language(SHORT))
    tree.fitness.values = (fitness, 0.0)
    return tree


def test_the_archive_keeps_the_fittest_of_each_size_and_its_front_beats_every_smaller() -> None:
    archive = SizeArchive()
    archive.update(
        [
            individual("pair(nfs_x, nfs_y)", 0.2),  # size 3
            individual("pair(dog_x, dog_y)", 0.2),  # size 3, a tie: the first stays
            individual("pair(neg(nfs_x), nfs_y)", 0.1),  # size 4, no better than size 3: off the front
            individual("pair(add(nfs_x, 1.0), nfs_y)", 0.5),  # size 5
        ]
    )
    first = archive.fittest_of_size[3]
    archive.update([individual("pair(sub(nfs_x, 1.0), nfs_y)", 0.7)])  # size 5, fitter
    assert [str(kept) for kept in archive.front()] == ["pair(nfs_x, nfs_y)", "pair(sub(nfs_x, 1.0), nfs_y)"]
    assert archive.fittest_of_size[3] is first and sorted(archive.fittest_of_size) == [3, 4, 5]


def test_the_archive_holds_copies_that_later_generations_cannot_change() -> None:
    population = [individual("pair(nfs_x, nfs_y)", 0.4)]
    archive = SizeArchive()
    archive.update(population)
    population[0].fitness.values = (0.9, 0.0)
    population[0][-1] = population[0][-2]  # both leaves: a variation in place
    kept = archive.front()[0]
    assert kept.fitness.values == (0.4, 0.0) and str(kept) == SMALL != str(population[0])


def fractions(*rows: list[float]) -> np.ndarray:
    return np.array(rows, dtype=float)


@pytest.mark.usefixtures("compiled")
def test_the_smallest_program_within_one_standard_error_of_the_best_is_chosen() -> None:
    backend = LocalBackend(SHORT, threads=1)
    big = simple_dog_text(SHORT)
    # The best (big) captures everything: nothing measured in 60 steps can reach it, so the
    # choice is among the two validated programs, whose fractions are given.
    tied = choose_readable(backend, SHORT, [big, SMALL], fractions([1.0] * 4, [1.0] * 4), [])
    assert (tied.text, tied.size, tied.origin) == (SMALL, 3, "candidate")
    assert (tied.best_validation, tied.best_standard_error) == (1.0, 0.0)
    worse = choose_readable(backend, SHORT, [big, SMALL], fractions([1.0] * 4, [1.0, 1.0, 1.0, 0.0]), [])
    assert worse.text == simplify(big, SHORT).text and worse.origin == "candidate"
    # The best's standard error is the margin: 0.5 +- 0.5 / sqrt(3) ~ 0.289 admits 0.25.
    within = choose_readable(backend, SHORT, [big, SMALL], fractions([1, 0, 1, 0], [0.5, 0, 0.5, 0]), [])
    assert within.text == SMALL and within.best_standard_error == pytest.approx(0.5 / np.sqrt(3))
    assert within.validation == 0.25 and within.candidates >= 2


@pytest.mark.usefixtures("compiled")
def test_candidates_that_simplify_to_one_program_are_measured_together() -> None:
    backend = LocalBackend(SHORT, threads=1)
    big, variant = simple_dog_text(SHORT), "pair(add(nfs_x, 0.0), nfs_y)"  # variant simplifies to SMALL
    assert simplify(variant, SHORT).text == SMALL
    # The best, variant, is SMALL measured again: its 1.0 and SMALL's own 0.5 are one program's
    # eight episodes, 0.75 +- 0.094, which SMALL meets; big (0.875) is larger.
    chosen = choose_readable(backend, SHORT, [SMALL, big, variant], fractions([0.5] * 4, [0.875] * 4, [1.0] * 4), [])
    pooled = np.array([0.5] * 4 + [1.0] * 4)
    assert (chosen.text, chosen.origin, chosen.validation, chosen.best_validation) == (SMALL, "candidate", 0.75, 0.75)
    assert chosen.best_standard_error == pytest.approx(pooled.std(ddof=1) / np.sqrt(8))


@pytest.mark.usefixtures("compiled")
def test_archived_and_pruned_programs_are_measured_before_they_compete() -> None:
    backend = LocalBackend(SHORT, threads=1)
    big = simple_dog_text(SHORT)
    # The best captures nothing: every program measured is within its standard error (0),
    # so the smallest of all wins, here the archive's constant dog.
    chosen = choose_readable(
        backend, SHORT, [big], fractions([0.0] * 4), [individual("pair(0.0, 0.0)", 0.0), individual(SMALL, 0.0)]
    )
    assert (chosen.text, chosen.size, chosen.origin) == ("pair(0.0, 0.0)", 3, "archive")
    assert chosen.validation == 0.0 and chosen.candidates >= 3


@pytest.mark.usefixtures("compiled")
def test_a_readable_run_writes_its_readable_dog_beside_the_best(tmp_path: Path) -> None:
    scenario = make_scenario(
        episodes=4,
        seed=3,
        simulation={"steps": 150},
        gp={
            "population": 20,
            "generations": 3,
            "validation_episodes": 30,
            "final_episodes": 50,
            "selection": "lexicographic",
            "readable": True,
        },
    )
    result = evolve(scenario, tmp_path / "run")
    readable = result.summary.readable
    assert readable is not None
    assert (tmp_path / "run" / "readable.txt").read_text() == readable.program + "\n"
    assert readable.size <= result.summary.best_simplified_size  # the best is a candidate
    assert readable.validation >= readable.best_validation - readable.best_validation_sem
    program = program_from_text(readable.program, scenario)
    measured = final_fractions(LocalBackend(scenario), scenario, program, 50, scenario.seed)
    assert readable.fitness.mean == float(measured.mean()) and readable.fitness.episodes == 50
    plain = evolve(scenario.with_overrides(**{"gp.readable": False}), tmp_path / "plain")
    assert plain.summary.readable is None and not (tmp_path / "plain" / "readable.txt").exists()
    assert plain.best_text == result.best_text  # the readable dog never changes the run
    # Reanalysing the finished run (as after a change of the simplifier or the rule) writes
    # what the run wrote: here nothing changed in between, so the same files.
    written = {name: (tmp_path / "run" / name).read_text() for name in ("readable.txt", "best_simplified.txt")}
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    (tmp_path / "run" / "readable.txt").write_text("pair(0.0, 0.0)\n")
    (tmp_path / "run" / "summary.json").write_text(json.dumps({**summary, "readable": None, "best_simplified_size": 0}))
    assert reanalyse(tmp_path / "run") == summary
    assert {name: (tmp_path / "run" / name).read_text() for name in written} == written


@pytest.mark.usefixtures("compiled")
def test_reanalyse_refuses_a_run_that_is_not_finished(tmp_path: Path) -> None:
    scenario = make_scenario(episodes=2, simulation={"steps": 20}, gp={"population": 6, "generations": 2})
    evolve(scenario, tmp_path / "run")
    (tmp_path / "run" / "summary.json").unlink()
    with pytest.raises(RunError, match="not finished"):
        reanalyse(tmp_path / "run")
    with pytest.raises(RunError):
        reanalyse(tmp_path / "nothing")
