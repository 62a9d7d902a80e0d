"""Fingerprints of the world: a hash of every trajectory of a fixed set of configurations.

A refactor that claims bit-identical results runs this before and after and compares:

    python tools/fingerprint.py > before.txt
    ...change...
    python tools/fingerprint.py | diff before.txt -

Each line hashes the positions, dog velocities and capture frames of a few recorded episodes,
plus the captured counts of many unrecorded ones (the kernel's fast path, which stops an
episode once every sheep is penned), for one scenario, controller and engine. Evolved programs
are read from the reproduction's committed results and tools/fingerprint_programs/, so the
lines cover the paper's worlds, the shipped scenarios, Strömbom, three dogs and the pymunk
engine, and some against a sheep program (docs/world.md#sheep-program) or sheep coefficients;
short evolution runs cover the GP library, hashing their logbooks (times left out) and best
programs, and coevolution runs their best pair and CIAO table.
"""

from __future__ import annotations

import argparse
import hashlib
import tempfile
from pathlib import Path

import numpy as np

from evolution import evolve
from shepherd_pymunk import load_controller, load_scenario, run_episodes
from shepherd_pymunk.controllers.kinds import Controller
from shepherd_pymunk.controllers.loading import sheep_program_from_text
from shepherd_pymunk.controllers.sheep_forces import parse_sheep_forces

REPOSITORY = Path(__file__).resolve().parent.parent
REPRODUCTION = REPOSITORY / "docs" / "reproduction"

#: (scenario, controller, engine): a controller is a baseline's name or a program file.
CONFIGURATIONS = (
    ("scenarios/paper/one_dog.yaml", "simple-dog", "kernel"),
    ("scenarios/paper/one_dog.yaml", "rand-dog", "kernel"),
    ("scenarios/paper/one_dog.yaml", "strombom", "kernel"),
    ("scenarios/paper/one_dog.yaml", "docs/reproduction/one_dog_best.txt", "kernel"),
    ("scenarios/paper/three_dogs.yaml", "simple-dog", "kernel"),
    ("scenarios/paper/three_dogs.yaml", "strombom", "kernel"),
    ("scenarios/paper/three_dogs.yaml", "docs/reproduction/three_dogs_best.txt", "kernel"),
    ("scenarios/one_dog.yaml", "docs/reproduction/one_dog_improved_best.txt", "kernel"),
    ("scenarios/three_dogs.yaml", "docs/reproduction/three_dogs_improved_best.txt", "kernel"),
    ("scenarios/four_functions/one_dog.yaml", "docs/reproduction/one_dog_four_functions_best.txt", "kernel"),
    ("scenarios/adaptability/hundred_sheep.yaml", "simple-dog", "kernel"),
    ("scenarios/paper/one_dog.yaml", "simple-dog", "pymunk"),
    ("scenarios/paper/one_dog.yaml", "strombom", "pymunk"),
    ("scenarios/paper/three_dogs.yaml", "docs/reproduction/three_dogs_best.txt", "pymunk"),
    # Fences and obstacles (docs/world.md#fences-and-obstacles): the fence rule at any angle,
    # the path and fence features, Strömbom following the paths, and drawn layouts.
    # A fixed program, not the page's best (which a later sweep may replace): seed 0's of the posts sweep.
    ("scenarios/obstacles/posts_one_dog.yaml", "tools/fingerprint_programs/posts_one_dog.txt", "kernel"),
    ("scenarios/obstacles/posts_one_dog.yaml", "tools/fingerprint_programs/posts_one_dog.txt", "pymunk"),
    ("scenarios/obstacles/corridor_one_dog.yaml", "docs/results/obstacles/corridor_one_dog_best.txt", "kernel"),
    ("scenarios/obstacles/drawn_one_dog.yaml", "docs/results/obstacles/drawn_one_dog_best.txt", "kernel"),
    ("scenarios/obstacles/rooms_one_dog.yaml", "strombom", "kernel"),
    ("scenarios/obstacles/posts_three_dogs.yaml", "strombom", "kernel"),
    ("scenarios/obstacles/gate_three_dogs.yaml", "strombom", "pymunk"),
)


#: A sheep program (docs/world.md#sheep-program) that reads every sheep terminal, nested qifs
#: whose sheep disagree, and forces above and below the cap: (scenario, controller, engine)
#: configurations run against it.
SHEEP_PROGRAM = (
    "pair(qif(ndog_x, 0.0, sub(flock_x, mul(0.2, ndog_x)), qif(sheep_y, 50.0, entrance_x, neg(ndog_y))), "
    "add(div(flock_y, ndog_y), qif(entrance_y, sheep_x, mul(0.01, ndog_y), 3.0)))"
)
SHEEP_CONFIGURATIONS = (
    ("scenarios/one_dog.yaml", "docs/reproduction/one_dog_improved_best.txt", "kernel"),
    ("scenarios/three_dogs.yaml", "docs/reproduction/three_dogs_improved_best.txt", "kernel"),
    ("scenarios/paper/one_dog.yaml", "simple-dog", "pymunk"),
)
#: Sheep coefficients (docs/world.md#sheep-coefficients), every one of the five unlike the
#: paper's, and the configurations run against them.
SHEEP_FORCES = "forces(F_a=0.13, F_r=0.035, d_s=16.0, F_d=6.5, d_d=24.0)"
SHEEP_FORCES_CONFIGURATIONS = (
    ("scenarios/three_dogs.yaml", "docs/reproduction/three_dogs_improved_best.txt", "kernel"),
    ("scenarios/paper/one_dog.yaml", "simple-dog", "pymunk"),
)


def fingerprint(
    scenario_path: str, controller: str, engine: str, recorded: int, counted: int, sheep: Controller | None = None
) -> str:
    """The hash of `recorded` recorded episodes and `counted` counted ones of one configuration
    (against `sheep`, default the paper's)."""
    scenario = load_scenario(REPOSITORY / scenario_path)
    spec = str(REPOSITORY / controller) if controller.endswith(".txt") else controller
    program = load_controller(spec, scenario)
    digest = hashlib.sha256()
    result = run_episodes(scenario, program, recorded, seed=11, engine=engine, trajectories=True, sheep=sheep)
    tracks = result.trajectories
    for array in (tracks.sheep, tracks.dogs, tracks.dog_velocity, tracks.captured_at, result.captured):
        digest.update(np.ascontiguousarray(array).tobytes())
    if engine == "kernel":
        counts = run_episodes(scenario, program, counted, seed=12, engine=engine, sheep=sheep).captured
        digest.update(counts.tobytes())
    return digest.hexdigest()[:24]


#: (scenario, generations, population): short evolution runs, whose logbook and best program are hashed.
EVOLUTIONS = (
    ("scenarios/paper/one_dog.yaml", 3, 40),
    ("scenarios/one_dog.yaml", 3, 40),
    ("scenarios/three_dogs.yaml", 2, 30),
    ("scenarios/coevolution/one_dog.yaml", 3, 20),
    ("scenarios/coevolution/forces/three_dogs.yaml", 2, 20),
)


def evolution_fingerprint(scenario_path: str, generations: int, population: int, out: Path) -> str:
    """The hash of a short run's logbook and best program (its timings left out). A coevolution
    runs `population` programs a side, so that its line does not follow the scenario's budget."""
    scenario = load_scenario(REPOSITORY / scenario_path)
    sides = {"coevolution.sheep_population": population} if scenario.coevolution is not None else {}
    scenario = scenario.with_overrides(**{"gp.generations": generations, "gp.population": population, **sides})
    result = evolve(scenario, out)
    if scenario.coevolution is not None:  # a CoRunResult: its best pair and its CIAO table
        digest = hashlib.sha256(f"{result.summary.best_dog} {result.summary.best_sheep}".encode())
        digest.update(result.ciao.tobytes())
        for row in result.logbook:
            digest.update(repr(sorted((key, value) for key, value in row.items() if "second" not in key)).encode())
        digest.update(repr(result.summary.dog_vs_best_sheep).encode())
        return digest.hexdigest()[:24]
    digest = hashlib.sha256(result.best_text.encode())
    for row in result.logbook:
        digest.update(repr(sorted((key, value) for key, value in row.items() if "second" not in key)).encode())
    digest.update(repr((result.fitness.mean, result.fitness.sem)).encode())
    return digest.hexdigest()[:24]


def main() -> None:
    """Print one line per configuration: its hash, scenario, controller and engine."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--recorded", type=int, default=3, help="recorded episodes per configuration (default 3)")
    parser.add_argument("--counted", type=int, default=500, help="counted kernel episodes (default 500)")
    args = parser.parse_args()
    for scenario, controller, engine in CONFIGURATIONS:
        print(fingerprint(scenario, controller, engine, args.recorded, args.counted), scenario, controller, engine)
    for scenario, controller, engine in SHEEP_CONFIGURATIONS:
        sheep = sheep_program_from_text(SHEEP_PROGRAM, load_scenario(REPOSITORY / scenario))
        digest = fingerprint(scenario, controller, engine, args.recorded, args.counted, sheep)
        print(digest, scenario, controller, engine, "against the SHEEP_PROGRAM")
    for scenario, controller, engine in SHEEP_FORCES_CONFIGURATIONS:
        digest = fingerprint(
            scenario, controller, engine, args.recorded, args.counted, parse_sheep_forces(SHEEP_FORCES)
        )
        print(digest, scenario, controller, engine, "against the SHEEP_FORCES")
    with tempfile.TemporaryDirectory() as folder:
        for index, (scenario, generations, population) in enumerate(EVOLUTIONS):
            digest = evolution_fingerprint(scenario, generations, population, Path(folder) / str(index))
            print(digest, scenario, f"evolve {generations} generations of {population}")


if __name__ == "__main__":
    main()
