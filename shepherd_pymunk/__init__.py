"""shepherd_pymunk: the paper's shepherding world, on pymunk and on a compiled batch engine.

    from shepherd_pymunk import load_scenario, load_controller, run_episodes

    scenario = load_scenario("scenarios/one_dog.yaml")
    dog = load_controller("simple-dog", scenario)          # or a program file, e.g. best.txt
    result = run_episodes(scenario, dog, episodes=1000, seed=1)
    print(result.mean, result.sem)                        # mean captured fraction +- SE
    result = run_episodes(scenario, dog, episodes=3, engine="pymunk", trajectories=True)
    result.trajectories.sheep.shape                        # (3, steps + 1, sheep, 2)

With Gymnasium installed (the `rl` extra), importing the package registers the environment
`shepherd_pymunk/Herding-v0` (`shepherd_pymunk.learning.env`); and it registers the learned
policy's `.zip` with `load_controller` (`shepherd_pymunk.learning.registration`).
"""

from .controllers.loading import load_controller, program_from_text
from .controllers.program import Program, ProgramError
from .engines.episodes import EpisodeResults, Trajectories
from .engines.simulate import run_episodes, simulate
from .learning.registration import register_environments, register_policy_kind
from .scenario.loading import load_scenario
from .scenario.schema import Scenario, ScenarioError, parse_scenario

register_environments()
register_policy_kind()

__all__ = [
    "EpisodeResults",
    "Program",
    "ProgramError",
    "Scenario",
    "ScenarioError",
    "Trajectories",
    "load_controller",
    "load_scenario",
    "parse_scenario",
    "program_from_text",
    "run_episodes",
    "simulate",
]
