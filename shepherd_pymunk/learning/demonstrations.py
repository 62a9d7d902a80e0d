"""An expert's episodes recorded through the vector environment: what a learner would have
observed at each step, and the expert's action there (the data of behaviour cloning,
docs/environments.md#a-warm-start-behaviour-cloning).

The expert is any compiled controller (Strömbom's heuristic, simple-dog, a program file). At
each step `engines.batch.controller_forces_of` computes, from the world state the
environment is in, the force the controller would apply, as the kernel does (a program's
noise drawn from the episode's own stream), and the action of the same effect within the
environment's action space: (v' - v) / dt, v' the dog's velocity after the force's
acceleration and speed cap. The environment is stepped with that action, so the recorded
episodes are the expert's own: episode e of `demonstrate(..., seed=s)` is episode e of
`run_episodes(scenario, expert, n, seed=s)`, and a noise-free expert's recorded actions
replayed through `HerdingEnv.reset(seed=s)` play it again (tests/test_imitation.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..controllers.kinds import Controller
from ..engines.batch import controller_forces_of
from .env import DEFAULT_GAMMA, DOG_WEIGHT, HerdingVectorEnv, ScenarioLike
from .policy import policy_input


@dataclass(frozen=True)
class Demonstrations:
    """`episodes` episodes of an expert, step t of episode e at [e, t] (valid for t below
    lengths[e]; later rows are padding)."""

    observations: np.ndarray  # (episodes, steps, dogs, features): observed before step t
    actions: np.ndarray  # (episodes, steps, dogs, 2): the expert's action at step t
    rewards: np.ndarray  # (episodes, steps): the environment's reward for it
    lengths: np.ndarray  # int64 (episodes,): steps to the episode's termination or truncation
    captured: np.ndarray  # int64 (episodes,): sheep captured by its end

    def returns(self, gamma: float) -> np.ndarray:
        """(episodes, steps): each step's discounted return to its episode's end, the sum
        over k >= 0 of gamma^k r_{t+k} (0 past the end; a truncated episode's tail is not
        bootstrapped)."""
        steps = self.rewards.shape[1]
        valid = np.arange(steps) < self.lengths[:, None]
        rewards = np.where(valid, self.rewards, 0.0)
        returns = np.zeros_like(rewards)
        following = np.zeros(rewards.shape[0])
        for t in range(steps - 1, -1, -1):  # one vector operation a step, over every episode
            following = rewards[:, t] + gamma * following
            returns[:, t] = following
        return returns

    def samples(self, gamma: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every valid step as a policy network reads it: observations (samples, dogs x
        features) and actions (samples, dogs x 2) flat float32, and returns (samples,)
        float32 with discount `gamma`; episode by episode, in step order."""
        valid = np.arange(self.rewards.shape[1]) < self.lengths[:, None]
        observations = policy_input(self.observations[valid])
        actions = self.actions[valid].reshape(observations.shape[0], -1).astype(np.float32)
        return observations, actions, self.returns(gamma)[valid].astype(np.float32)


def demonstrate(
    scenario: ScenarioLike,
    expert: Controller,
    episodes: int,
    seed: int,
    observation: str = "normalised",
    reward: str = "shaped",
    gamma: float = DEFAULT_GAMMA,
    dog_weight: float = DOG_WEIGHT,
) -> Demonstrations:
    """`episodes` episodes of `expert` from `seed` (those of `run_episodes(scenario, expert,
    episodes, seed)`), stepped together through `HerdingVectorEnv` with `observation`
    observations and `reward` (its `gamma` and `dog_weight`) as the learner will see them."""
    env = HerdingVectorEnv(episodes, scenario, observation, reward=reward, gamma=gamma, dog_weight=dog_weight)
    steps, dogs = env.scenario.simulation.steps, env.scenario.dogs.count
    bound = env.single_action_space.high[0]  # (2,): a force within it is an action as it is
    observed, _ = env.reset(seed=seed)
    observations = np.zeros((episodes, steps, *observed.shape[1:]))
    actions = np.zeros((episodes, steps, dogs, 2))
    rewards = np.zeros((episodes, steps))
    lengths = np.full(episodes, steps, dtype=np.int64)
    captured = np.zeros(episodes, dtype=np.int64)
    running = np.ones(episodes, dtype=np.bool_)
    for t in range(steps):
        forces, same_effect = controller_forces_of(env.world, env.batch, expert)
        action = np.where((np.abs(forces) <= bound).all(axis=-1, keepdims=True), forces, same_effect)
        observations[:, t], actions[:, t] = observed, action
        observed, rewards[:, t], terminated, truncated, infos = env.step(action)
        ended = running & (terminated | truncated)  # an ended episode restarts: its next rows are padding
        lengths[ended], captured[ended] = t + 1, infos["captured"][ended]
        running &= ~ended
        if not running.any():
            break
    return Demonstrations(observations, actions, rewards, lengths, captured)
