"""Behaviour cloning's data and loss: an expert's demonstrations are its own episodes (the
engine's captured counts, and replayed through the environment the same episode), a force
outside the action space is recorded as the action of its effect, returns are discounted
within an episode, cloning fits the PPO network's actor to the expert, and
`python -m evolution.train_ppo --warm-start` measures a cloned policy."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from helpers import SCENARIOS

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.learning.demonstrations import Demonstrations, demonstrate
from shepherd_pymunk.learning.env import HerdingEnv
from shepherd_pymunk.scenario.loading import load_scenario

PAPER = load_scenario(SCENARIOS / "paper" / "one_dog.yaml")
EPISODES, SEED = 6, 3


@pytest.mark.parametrize("expert", ["strombom", "simple-dog", "rand-dog"])
def test_demonstrations_are_the_expert_s_own_episodes(expert: str) -> None:
    controller = load_controller(expert, PAPER)  # rand-dog draws its noise from the episode's stream
    demonstrations = demonstrate(PAPER, controller, EPISODES, SEED)
    expected = run_episodes(PAPER, controller, EPISODES, seed=SEED).captured
    assert demonstrations.captured.tolist() == expected.tolist()
    assert expected.sum() > 0


def test_replaying_strombom_s_recorded_actions_through_the_environment_plays_its_episode() -> None:
    strombom = load_controller("strombom", PAPER)
    demonstrations = demonstrate(PAPER, strombom, EPISODES, SEED)
    expected = run_episodes(PAPER, strombom, EPISODES, seed=SEED).captured
    env = HerdingEnv(PAPER, "normalised")
    for e in range(EPISODES):
        observation, _ = env.reset(seed=SEED if e == 0 else None)
        length = demonstrations.lengths[e]
        for t in range(length):
            assert np.array_equal(observation, demonstrations.observations[e, t])
            observation, _, terminated, truncated, info = env.step(demonstrations.actions[e, t])
            assert (terminated or truncated) == (t == length - 1)
        assert info["captured"] == expected[e] == demonstrations.captured[e]


def test_a_force_outside_the_action_space_is_recorded_as_the_action_of_its_effect() -> None:
    # Chasing the nearest free sheep with 50 times its distance: forces far beyond 2 v_dog = 6.
    chase = program_from_text("pair(mul(sub(nfs_x, dog_x), 50.0), mul(sub(nfs_y, dog_y), 50.0))", PAPER)
    demonstrations = demonstrate(PAPER, chase, EPISODES, SEED)
    first = demonstrations.actions[:, 0, 0]  # from rest (v = 0): v' = 3 toward the sheep, so a = v'
    assert np.hypot(first[:, 0], first[:, 1]) == pytest.approx(np.full(EPISODES, PAPER.dogs.v_max), rel=1e-12)
    assert np.abs(demonstrations.actions).max() <= 2 * PAPER.dogs.v_max
    assert demonstrations.captured.tolist() == run_episodes(PAPER, chase, EPISODES, seed=SEED).captured.tolist()


def test_returns_are_discounted_to_each_episode_s_end_and_samples_skip_the_padding() -> None:
    rewards = np.array([[1.0, 2.0, 3.0, 9.0], [4.0, 8.0, 0.0, 0.0]])
    observations = np.arange(2 * 4 * 1 * 2, dtype=np.float64).reshape(2, 4, 1, 2)
    actions = -observations
    demonstrations = Demonstrations(observations, actions, rewards, np.array([3, 2]), np.array([0, 0]))
    # 1 + 0.5 (2 + 0.5 * 3), 2 + 0.5 * 3, 3; then 4 + 0.5 * 8, 8; the step past each end is padding.
    assert demonstrations.returns(0.5).tolist() == [[2.75, 3.5, 3.0, 0.0], [8.0, 8.0, 0.0, 0.0]]
    inputs, targets, returns = demonstrations.samples(0.5)
    assert inputs.tolist() == [[0, 1], [2, 3], [4, 5], [8, 9], [10, 11]]
    assert targets.tolist() == [[0, -1], [-2, -3], [-4, -5], [-8, -9], [-10, -11]]
    assert returns.tolist() == [2.75, 3.5, 3.0, 8.0, 8.0]


def test_cloning_fits_the_ppo_network_s_actor_and_critic_to_the_expert() -> None:
    pytest.importorskip("stable_baselines3")
    # The network cloning fits, built and read here (tests/test_layering.py's DIRECT).
    import torch
    from stable_baselines3 import PPO

    from shepherd_pymunk.learning.cloning import clone
    from shepherd_pymunk.learning.sb3 import HerdingSB3VecEnv

    scenario = PAPER.with_overrides(**{"simulation.steps": 150})
    # An expert the network can represent: linear in the features it observes, within the action space.
    follow = program_from_text("pair(mul(sub(nfs_x, dog_x), 0.03), mul(sub(nfs_y, dog_y), 0.03))", scenario)
    demonstrations = demonstrate(scenario, follow, 16, SEED, reward="shaped")
    inputs, actions, returns = demonstrations.samples(0.99)
    model = PPO("MlpPolicy", HerdingSB3VecEnv(scenario, 2, seed=1, reward="shaped"), seed=0, device="cpu")

    def errors() -> tuple[float, float]:
        """The actor's deterministic actions' and the critic's mean squared errors."""
        with torch.no_grad():
            mean = model.policy.get_distribution(torch.as_tensor(inputs)).distribution.mean.numpy()
            values = model.policy.predict_values(torch.as_tensor(inputs)).numpy().ravel()
        return float(((mean - actions) ** 2).mean()), float(((values - returns) ** 2).mean())

    before = errors()
    cloned = clone(model, demonstrations, 0.99, epochs=40, batch_size=256, seed=0)
    after = errors()
    assert cloned.samples == demonstrations.lengths.sum() == len(inputs)
    assert after[0] < 0.05 * before[0] and after[1] < 0.3 * before[1]
    assert cloned.actor_loss == pytest.approx(after[0], rel=0.5)
    with torch.no_grad():  # the standard deviation of largest likelihood given the mean: the mean's RMS error
        mean = model.policy.get_distribution(torch.as_tensor(inputs)).distribution.mean.numpy()
    rms = np.sqrt(((mean - actions) ** 2).mean(axis=0))
    assert cloned.std == pytest.approx(rms.tolist(), rel=1e-5)
    assert model.policy.log_std.detach().numpy() == pytest.approx(np.log(rms), rel=1e-5)


def train_ppo(*arguments: object) -> subprocess.CompletedProcess:
    """`python -m evolution.train_ppo arguments...`, run to its end."""
    command = [sys.executable, "-m", "evolution.train_ppo", *map(str, arguments)]
    return subprocess.run(command, capture_output=True, text=True)


def test_train_ppo_measures_the_cloned_policy_alone_with_steps_0(tmp_path) -> None:
    pytest.importorskip("stable_baselines3")
    scenario = tmp_path / "short.yaml"
    scenario.write_text(f"extends: {SCENARIOS / 'paper' / 'one_dog.yaml'}\nsimulation:\n  steps: 100\n", "utf-8")
    out = tmp_path / "bc.zip"
    arguments = ["--warm-start", "simple-dog", "--steps", "0", "--episodes", "20", "--imitation-episodes", "8"]
    result = train_ppo(scenario, *arguments, "--imitation-epochs", "2", "--out", out)
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.splitlines()[-1])
    assert summary["steps"] == 0 and summary["episodes"] == 20 and out.stat().st_size > 0
    assert summary["warm_start"]["expert"] == "simple-dog" and summary["warm_start"]["epochs"] == 2
    assert len(summary["warm_start"]["std"]) == 2
    assert 0 < summary["warm_start"]["samples"] <= 8 * 100


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--steps", "0"], "--steps 0 trains nothing without --warm-start"),
        (["--warm-start", "missing.txt"], "missing.txt"),
        (["--warm-start", "strombom", "--imitation-epochs", "0"], "--imitation-epochs must be positive"),
    ],
)
def test_bad_warm_start_arguments_exit_2_with_one_line(arguments: list, message: str, tmp_path) -> None:
    pytest.importorskip("stable_baselines3")
    result = train_ppo(SCENARIOS / "paper" / "one_dog.yaml", *arguments, "--out", tmp_path / "p.zip")
    assert result.returncode == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1
