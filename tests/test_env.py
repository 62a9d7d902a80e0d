"""The environments: Gymnasium's checker and PettingZoo's API test pass, a program driven
through them step by step gives the engines' captured counts on the same seeds, and bad
arguments fail with one clear error."""

from __future__ import annotations

import re
import shutil

# Gymnasium's and PettingZoo's own checkers judge the environments, so this test imports them
# itself (tests/test_layering.py's DIRECT); everything else reaches them through learning.
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from helpers import SCENARIOS, make_scenario, python_output
from pettingzoo.test import parallel_api_test

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.controllers.program import Program, evaluate
from shepherd_pymunk.engines.simulate import run_episodes, simulate
from shepherd_pymunk.learning.env import HerdingEnv, HerdingEnvError, HerdingVectorEnv, Layout, parallel_env
from shepherd_pymunk.learning.registration import ENV_ID
from shepherd_pymunk.scenario.features import enabled_features, feature_bounds
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario, ScenarioError
from shepherd_pymunk.world.geometry import build_world
from shepherd_pymunk.world.rng import episode_seeds

ONE_DOG, THREE_DOGS = SCENARIOS / "one_dog.yaml", SCENARIOS / "three_dogs.yaml"


class ProgramPolicy:
    """A program's force for each dog from that dog's observed features, laid out where the
    program reads them (the engines' layout of every feature)."""

    def __init__(self, program: Program, scenario: Scenario) -> None:
        self.program, self.stack, self.rng = program, np.empty(program.stack_size), np.zeros(1, dtype=np.uint64)
        self.selected = Layout(scenario, "features").selected
        self.features = np.zeros(build_world(scenario).feature_count)

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        forces = []
        for row in observation:
            self.features[self.selected] = row
            forces.append(evaluate(self.program.code, self.program.code_args, self.features, self.stack, self.rng))
        return np.array(forces)


def play(env: gym.Env, policy: ProgramPolicy, seed: int, episodes: int) -> tuple[list[int], list[float]]:
    """Captured count and return of `episodes` episodes, the first reset seeded with `seed`."""
    captured, returns = [], []
    for episode in range(episodes):
        observation, info = env.reset(seed=seed if episode == 0 else None)
        total, done = 0.0, False
        while not done:
            observation, reward, terminated, truncated, info = env.step(policy(observation))
            total += reward
            done = terminated or truncated
        captured.append(info["captured"])
        returns.append(total)
    return captured, returns


@pytest.mark.parametrize("observation", ["features", "normalised", "state"])
@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_gymnasium_checker_passes(observation: str, engine: str, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # render_mode rerun writes its recording here
    env = gym.make(ENV_ID, scenario=make_scenario(simulation={"steps": 20}), observation=observation, engine=engine)
    check_env(env.unwrapped)


@pytest.mark.parametrize(
    "scenario",
    [
        {
            "feature_frame": "relative",
            "features": ["position", "nearest_free_sheep", "centre_of_mass", "steering_point"],
        },
        {"dogs": {"count": 2}, "features": ["position", "other_dogs", "rank"], "feature_frame": "relative"},
    ],
)
def test_the_observation_space_holds_every_feature_option(scenario: dict) -> None:
    check_env(HerdingEnv(make_scenario(simulation={"steps": 200}, **scenario)), skip_render_check=True)


@pytest.mark.parametrize(("engine", "episodes"), [("kernel", 4), ("pymunk", 2)])
def test_simple_dog_through_the_environment_is_the_engine(engine: str, episodes: int) -> None:
    env = gym.make(ENV_ID, scenario=ONE_DOG, engine=engine)
    scenario = env.unwrapped.scenario
    program = load_controller("simple-dog", scenario)
    captured, returns = play(env, ProgramPolicy(program, scenario), 3, episodes)
    expected = run_episodes(scenario, program, episodes, seed=3, engine=engine).captured.tolist()
    assert captured == expected
    assert returns == pytest.approx([n / scenario.sheep.count for n in expected], abs=1e-12)


@pytest.mark.parametrize(("engine", "episodes"), [("kernel", 4), ("pymunk", 2)])
def test_the_environment_runs_a_sheep_program_as_the_engine_does(engine: str, episodes: int, tmp_path) -> None:
    flee = tmp_path / "sheep.txt"
    flee.write_text("pair(neg(ndog_x), neg(ndog_y))", encoding="utf-8")
    env = HerdingEnv(ONE_DOG, engine=engine, sheep=str(flee))
    program = load_controller("simple-dog", env.scenario)
    captured, _ = play(env, ProgramPolicy(program, env.scenario), 3, episodes)
    sheep = env.sheep
    expected = run_episodes(env.scenario, program, episodes, seed=3, engine=engine, sheep=sheep).captured.tolist()
    assert captured == expected
    assert expected != run_episodes(env.scenario, program, episodes, seed=3, engine=engine).captured.tolist()


def test_a_sheep_program_that_cannot_be_read_is_refused_in_one_line(tmp_path) -> None:
    bad = tmp_path / "sheep.txt"
    bad.write_text("pair(nfs_x, 1.0)", encoding="utf-8")
    with pytest.raises(HerdingEnvError, match=r"^sheep: .*sheep.txt: unknown name 'nfs_x'"):
        HerdingEnv(ONE_DOG, sheep=str(bad))


def test_the_vector_environment_is_the_engine() -> None:
    n = 6
    envs = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point", scenario=THREE_DOGS)
    scenario = envs.unwrapped.scenario
    program = load_controller("simple-dog", scenario)
    policy = ProgramPolicy(program, scenario)
    observation, _ = envs.reset(seed=3)
    first: dict[int, int] = {}
    for _ in range(scenario.simulation.steps):
        observation, _reward, terminated, truncated, infos = envs.step(np.stack([policy(o) for o in observation]))
        for e in np.flatnonzero(terminated | truncated):
            first.setdefault(int(e), int(infos["captured"][e]))
    assert [first[e] for e in range(n)] == run_episodes(scenario, program, n, seed=3).captured.tolist()


def test_the_vector_environment_restarts_an_ended_episode_with_the_next_seed() -> None:
    steps = 3
    envs = gym.make_vec(
        ENV_ID,
        num_envs=2,
        vectorization_mode="vector_entry_point",
        scenario=make_scenario(simulation={"steps": steps}),
        observation="state",
    )
    envs.reset(seed=8)
    for _step in range(steps):
        observation, _, terminated, truncated, infos = envs.step(np.zeros((2, 1, 2)))
    assert truncated.tolist() == [True, True] and not terminated.any()
    assert infos["_final_obs"].tolist() == [True, True]
    single = HerdingEnv(make_scenario(simulation={"steps": steps}), observation="state")
    start, _ = single.reset(options={"episode_seed": episode_seeds(8, 4)[2]})
    assert np.array_equal(observation["sheep"][0], start["sheep"])


def test_engine_episode_seeds_given_directly_play_the_engine_s_episodes() -> None:
    env = HerdingEnv(ONE_DOG)
    program = load_controller("simple-dog", env.scenario)
    policy, seeds = ProgramPolicy(program, env.scenario), episode_seeds(7, 3, stream=5)
    captured = []
    for seed in seeds:
        observation, _ = env.reset(options={"episode_seed": int(seed)})
        done = False
        while not done:
            observation, _, terminated, truncated, info = env.step(policy(observation))
            done = terminated or truncated
        captured.append(info["captured"])
    assert captured == simulate(env.scenario, [program], np.zeros(3, dtype=np.int64), seeds).captured.tolist()


def test_an_episode_seed_starts_that_episode() -> None:
    env = HerdingEnv(ONE_DOG)
    by_seed, _ = env.reset(seed=11)
    by_episode_seed, info = env.reset(options={"episode_seed": episode_seeds(11, 1)[0]})
    assert np.array_equal(by_seed, by_episode_seed)
    assert info["episode_seed"] == int(episode_seeds(11, 1)[0])


def test_all_sheep_captured_terminates_and_the_step_limit_truncates() -> None:
    one_sheep = make_scenario(
        sheep={"count": 1, "spawn": {"x": [10, 12], "y": [26, 27]}, "v_max": 1.0},
        dogs={"spawn": {"x": [10, 12], "y": [40, 41]}},
        simulation={"steps": 50},
    )
    env = HerdingEnv(one_sheep)
    env.reset(seed=0)
    up = np.array([[0.0, -6.0]])
    for _step in range(50):
        _, reward, terminated, truncated, info = env.step(up)
        if terminated:
            break
    assert terminated and not truncated and reward == 1.0 and info["captured"] == 1
    env = HerdingEnv(make_scenario(simulation={"steps": 50}))  # sheep far from the pen, a dog at rest
    env.reset(seed=0)
    results = [env.step(np.zeros((1, 2)))[2:4] for _ in range(50)]
    assert results[-1] == (False, True) and all(r == (False, False) for r in results[:-1])


def test_pettingzoo_api_test_passes() -> None:
    parallel_api_test(parallel_env(scenario=make_scenario(dogs={"count": 3}, simulation={"steps": 30})), num_cycles=40)


def test_three_simple_dogs_through_pettingzoo_are_the_engine() -> None:
    env = parallel_env(scenario=THREE_DOGS)
    scenario = env.env.scenario
    program = load_controller("simple-dog", scenario)
    policy = ProgramPolicy(program, scenario)
    captured = []
    for episode in range(2):
        observations, _ = env.reset(seed=5 if episode == 0 else None)
        while env.agents:
            forces = policy(np.stack([observations[agent] for agent in env.agents]))
            observations, _rewards, _, _, infos = env.step(dict(zip(env.agents, forces)))
        captured.append(infos["dog_0"]["captured"])
    assert captured == run_episodes(scenario, program, 2, seed=5).captured.tolist()


@pytest.mark.parametrize(
    ("arguments", "error", "message"),
    [
        ({"scenario": {"sheep": {"cout": 3}}}, ScenarioError, r"sheep\.cout: unknown key"),
        (
            {"observation": "pixels"},
            HerdingEnvError,
            r"observation: must be one of features, normalised, state \(got 'pixels'\)",
        ),
        ({"engine": "box2d"}, HerdingEnvError, r"engine: must be one of kernel, pymunk"),
        ({"render_mode": "ansi"}, HerdingEnvError, r"render_mode: must be one of rgb_array, rerun"),
    ],
)
def test_bad_arguments_raise_one_clear_error(arguments: dict, error: type, message: str) -> None:
    with pytest.raises(error, match=message):
        gym.make(ENV_ID, **arguments)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"num_envs": 0}, r"num_envs: must be a positive integer \(got 0\)"),
        ({"num_envs": 2, "engine": "pymunk"}, "engine: the vector environment runs on the kernel engine only"),
    ],
)
def test_bad_vector_arguments_raise_one_clear_error(arguments: dict, message: str) -> None:
    with pytest.raises(HerdingEnvError, match=message):
        gym.make_vec(ENV_ID, vectorization_mode="vector_entry_point", **arguments)


@pytest.mark.parametrize(
    ("action", "message"),
    [
        (np.zeros(2), r"action: must have shape \(1, 2\) \(a force \(fx, fy\) per dog\), got \(2,\)"),
        (np.array([[np.nan, 0.0]]), "action: every force component must be finite"),
        ([["a", 1]], "action: must be an array of numbers"),
    ],
)
def test_bad_actions_raise_one_clear_error(action: object, message: str) -> None:
    env = HerdingEnv(ONE_DOG)
    env.reset(seed=0)
    with pytest.raises(HerdingEnvError, match=message):
        env.step(action)


def test_rgb_array_renders_a_frame_and_rerun_writes_the_episodes(tmp_path) -> None:
    short = make_scenario(simulation={"steps": 5})
    frame_env = HerdingEnv(short, render_mode="rgb_array")
    frame_env.reset(seed=0)
    frame_env.step(np.zeros((1, 2)))
    frame = frame_env.render()
    assert frame.shape == (600, 600, 3) and frame.dtype == np.uint8 and frame.std() > 0
    path = tmp_path / "env.rrd"
    rerun_env = HerdingEnv(short, render_mode="rerun", recording=path)
    for episode in range(2):
        rerun_env.reset(seed=0 if episode == 0 else None)
        for _ in range(3):
            rerun_env.step(np.zeros((1, 2)))
    rerun_env.close()
    assert path.stat().st_size > 0


def test_the_package_imports_without_gymnasium() -> None:
    code = "import sys; sys.modules['gymnasium'] = None; import shepherd_pymunk; print('ok')"
    assert python_output(code) == "ok\n"


def test_the_environments_page_examples_run(tmp_path, monkeypatch) -> None:
    """The examples of docs/environments.md above its PPO section run as written."""
    text = (SCENARIOS.parent / "docs" / "environments.md").read_text(encoding="utf-8")
    section = text[: text.index("## A learned dog")]
    examples = re.findall(r"```python\n(.*?)```", section, flags=re.DOTALL)
    assert len(examples) == 3
    shutil.copytree(SCENARIOS, tmp_path / "scenarios")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for example in examples:  # each goes on from the one before, as a reader would
        exec(compile(example, "docs/environments.md", "exec"), namespace)
    assert namespace["observations"]["dog_0"].shape == (len(namespace["dogs"].env.layout.feature_names),)


def shaped_episode(env: HerdingEnv, policy: ProgramPolicy, seed: int) -> tuple[list[dict], list[float], bool]:
    """The infos (reset's first) and rewards of one episode, and whether it terminated."""
    observation, info = env.reset(seed=seed)
    infos, rewards, terminated, truncated = [info], [], False, False
    while not (terminated or truncated):
        observation, reward, terminated, truncated, info = env.step(policy(observation))
        infos.append(info)
        rewards.append(reward)
    return infos, rewards, terminated


@pytest.mark.parametrize("dog_weight", [0.0, 1.0])
@pytest.mark.parametrize(("engine", "seed"), [("kernel", 3), ("pymunk", 4)])
def test_shaping_terms_telescope_over_an_episode(engine: str, seed: int, dog_weight: float) -> None:
    """With gamma = 1 the shaping terms of an episode add up to Phi(last) - Phi(first), and
    the last potential of an episode that ends with every sheep penned is 0, with the dog
    term or without it."""
    scenario = load_scenario(ONE_DOG).with_overrides(**{"sheep.count": 4})  # simple-dog pens all 4 on these seeds
    env = HerdingEnv(scenario, engine=engine, reward="shaped", gamma=1.0, dog_weight=dog_weight)
    policy = ProgramPolicy(load_controller("simple-dog", scenario), scenario)
    infos, rewards, terminated = shaped_episode(env, policy, seed)
    assert terminated and infos[-1]["potential"] == 0.0 and infos[0]["potential"] < 0.0
    captured = np.diff([info["captured"] for info in infos]) / scenario.sheep.count
    shaping = np.array(rewards) - captured
    assert shaping.sum() == pytest.approx(infos[-1]["potential"] - infos[0]["potential"], abs=1e-12)
    assert infos[-1]["captured_fraction"] == 1.0


@pytest.mark.parametrize("dog_weight", [0.0, 1.0])
def test_shaping_is_gamma_phi_next_minus_phi_and_leaves_the_episode_unchanged(dog_weight: float) -> None:
    scenario = load_scenario(ONE_DOG)
    program = load_controller("simple-dog", scenario)
    shaped = HerdingEnv(scenario, reward="shaped", gamma=0.9, dog_weight=dog_weight)
    infos, rewards, _ = shaped_episode(shaped, ProgramPolicy(program, scenario), 5)
    potential = np.array([info["potential"] for info in infos])
    captured = np.diff([info["captured"] for info in infos]) / scenario.sheep.count
    assert np.array(rewards) == pytest.approx(captured + 0.9 * potential[1:] - potential[:-1], abs=1e-15)
    assert infos[-1]["captured"] == run_episodes(scenario, program, 1, seed=5).captured[0]


def dogs_to_steering_points(scenario: Scenario, dogs: np.ndarray, free: np.ndarray) -> float:
    """The sum over the dogs of each one's distance to the point steering_distance beyond its
    nearest free sheep on the ray from the pen entrance's midpoint, computed afresh."""
    entrance = np.array(scenario.pen.entrance_midpoint)
    total = 0.0
    for dog in dogs:
        nearest = free[np.argmin(np.linalg.norm(free - dog, axis=1))]
        ray = nearest - entrance
        steer = nearest + scenario.steering_distance * ray / np.linalg.norm(ray)
        total += float(np.linalg.norm(steer - dog))
    return total


LEFT_FENCE_PEN = {"x": 0.0, "y": 37.5, "entrance": "right"}


@pytest.mark.parametrize("frame", ["absolute", "relative"])
@pytest.mark.parametrize(
    ("scenario_file", "dog_weight", "pen"),
    [(ONE_DOG, 0.0, None), (ONE_DOG, 0.5, None), (THREE_DOGS, 2.0, None), (ONE_DOG, 0.5, LEFT_FENCE_PEN)],
)
def test_the_potential_is_minus_the_sheep_s_distances_to_the_entrance_their_spread_and_the_dogs_term(
    scenario_file: str, dog_weight: float, pen: dict | None, frame: str
) -> None:
    """Phi = -(goal + spread) / (N D) - dog_weight * (sum of the dogs' distances to their
    steering points) / (dogs D), in either feature frame (the dog term reads the features),
    the goal the pen entrance's midpoint: (12.5, 25) for the paper's pen, (25, 50) for a pen
    on the left fence open right."""
    scenario = load_scenario(scenario_file).with_overrides(feature_frame=frame)
    if pen is not None:
        scenario = scenario.with_overrides(pen=pen)
    env = HerdingEnv(scenario, observation="state", reward="shaped", dog_weight=dog_weight)
    field = scenario.field
    entrance = np.array([12.5, 25.0] if pen is None else [25.0, 50.0])
    diagonal = np.hypot(field.width, field.height)
    observation, info = env.reset(seed=2)
    force = np.tile([[0.0, -2.0]], (scenario.dogs.count, 1))
    for _ in range(300):
        free = observation["sheep"][observation["captured"] == 0]
        if len(free):
            goal = np.linalg.norm(free - entrance, axis=1).sum()
            spread = len(free) * np.sqrt((np.linalg.norm(free - free.mean(axis=0), axis=1) ** 2).mean())
            dogs = dogs_to_steering_points(scenario, observation["dogs"], free) / (scenario.dogs.count * diagonal)
            expected = -(goal + spread) / (scenario.sheep.count * diagonal) - dog_weight * dogs
            assert info["potential"] == pytest.approx(expected, rel=1e-12)
        else:
            assert info["potential"] == 0.0
        observation, _, _, _, info = env.step(force)


def test_the_vector_environment_shapes_as_one_environment() -> None:
    scenario = load_scenario(ONE_DOG).with_overrides(**{"simulation.steps": 40})
    envs = HerdingVectorEnv(3, scenario, reward="shaped")
    single = HerdingEnv(scenario, reward="shaped")
    envs.reset(seed=4)
    single.reset(seed=4)
    force = np.array([[0.5, -1.0]])
    for _ in range(40):
        _, rewards, _, truncated, _ = envs.step(np.tile(force, (3, 1, 1)))
        _, reward, _, single_truncated, _ = single.step(force)
        assert rewards[0] == reward
    assert truncated.all() and single_truncated


def test_normalised_features_map_the_feature_table_s_bounds_to_minus_one_one() -> None:
    scenario = make_scenario(
        feature_frame="relative", features=["position", "nearest_free_sheep", "centre_of_mass", "steering_point"]
    )
    plain, normalised = HerdingEnv(scenario), HerdingEnv(scenario, observation="normalised")
    bounds = np.array([feature_bounds(feature, scenario) for feature in enabled_features(scenario)])
    observation, _ = plain.reset(seed=1)
    scaled, _ = normalised.reset(seed=1)
    for _ in range(100):
        expected = 2 * (observation - bounds[:, 0]) / (bounds[:, 1] - bounds[:, 0]) - 1
        assert scaled == pytest.approx(expected, abs=1e-12)
        assert normalised.observation_space.contains(scaled) and np.abs(scaled).max() <= 1 + 1e-9
        observation, *_ = plain.step(np.array([[2.0, 1.0]]))
        scaled, *_ = normalised.step(np.array([[2.0, 1.0]]))


def test_a_lone_dog_s_rank_normalises_to_zero() -> None:
    env = HerdingEnv(make_scenario(features=["position", "rank"]), observation="normalised")
    observation, _ = env.reset(seed=0)
    assert observation[0, -1] == 0.0 and env.observation_space.contains(observation)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"reward": "dense"}, r"reward: must be one of captured, shaped \(got 'dense'\)"),
        ({"reward": "shaped", "gamma": 1.5}, r"gamma: must be a number in \(0, 1\] \(got 1.5\)"),
        ({"reward": "shaped", "dog_weight": -1.0}, r"dog_weight: must be a finite number >= 0 \(got -1.0\)"),
    ],
)
def test_bad_reward_arguments_raise_one_clear_error(arguments: dict, message: str) -> None:
    with pytest.raises(HerdingEnvError, match=message):
        HerdingEnv(ONE_DOG, **arguments)


def test_the_pettingzoo_environment_passes_its_api_test_among_drawn_obstacles() -> None:
    scenario = load_scenario(SCENARIOS / "obstacles" / "drawn_three_dogs.yaml")
    parallel_api_test(parallel_env(scenario.with_overrides(**{"simulation.steps": 30})), num_cycles=40)
