"""evolution: the paper's genetic program on DEAP, and the commands around it.

    from shepherd_pymunk import load_scenario
    from evolution import evolve

    scenario = load_scenario("scenarios/one_dog.yaml").with_overrides(**{"gp.generations": 20})
    result = evolve(scenario, "runs/mine")          # or evolve(scenario): runs/<name>-<timestamp>
    print(result.best_text, result.fitness.mean, result.fitness.sem)
    result.logbook[-1]["max"]                       # the logbook, one row per generation

A scenario with a `coevolution:` section evolves dogs and sheep programs together; `evolve`
then returns a CoRunResult (`summary.best_dog`, `summary.best_sheep`, `ciao`).

The commands (`python -m evolution.run`, `sweep`, `evaluate`, `replay`, `render`, `explain`,
`paper`, `study`, `train_ppo`) are thin layers over these functions and over `shepherd_pymunk`.
"""

from .gp.algorithm import COLUMNS, Evolution, State
from .gp.coevolution import Coevolution, CoState
from .gp.fitness import Backend, DaskBackend, LocalBackend
from .runs.coevolve import CoRunResult, CoSummary
from .runs.errors import RunError
from .runs.runner import Measurement, RunInterrupted, RunResult, RunSummary, Validation, evolve

__all__ = [
    "COLUMNS",
    "Backend",
    "CoRunResult",
    "CoState",
    "CoSummary",
    "Coevolution",
    "DaskBackend",
    "Evolution",
    "LocalBackend",
    "Measurement",
    "RunError",
    "RunInterrupted",
    "RunResult",
    "RunSummary",
    "State",
    "Validation",
    "evolve",
]
