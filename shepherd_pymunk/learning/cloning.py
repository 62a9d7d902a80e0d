"""Behaviour cloning into a stable-baselines3 actor-critic policy: the warm start of
`python -m evolution.train_ppo` (the `rl-train` extra; docs/environments.md#a-warm-start-behaviour-cloning).

The network cloned is the one PPO then fine-tunes (`model.policy`): its actor's mean, the
deterministic action, is fitted to the expert's actions by mean squared error, and its
critic to the discounted shaped returns of the expert's episodes, also by mean squared
error, both in one loss, minibatch by minibatch with Adam. Then the actor's log standard
deviation, per action component, is set to its maximum-likelihood value given the fitted
mean: the log of the root-mean-square error of the mean (at least MIN_STD). So PPO starts
from a policy whose random actions spread as far from the mean as the expert's do, not
PPO's default standard deviation of 1, whose noise would bury the cloned behaviour.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import torch
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

from .demonstrations import Demonstrations

#: The smallest standard deviation cloning gives the actor: an expert the network fits
#: exactly would otherwise leave PPO nothing to explore with (a log of minus infinity).
MIN_STD = 0.01


@dataclass(frozen=True)
class Cloned:
    """What cloning did: its samples, and the last epoch's mean losses."""

    samples: int
    epochs: int
    actor_loss: float  # mean squared error of the actor's mean, per action component
    critic_loss: float  # mean squared error of the value
    std: list[float]  # the actor's standard deviation per action component, as set
    seconds: float


def clone(
    model: OnPolicyAlgorithm,
    demonstrations: Demonstrations,
    gamma: float,
    epochs: int,
    batch_size: int = 2048,
    learning_rate: float = 1e-3,
    seed: int = 0,
) -> Cloned:
    """Fit `model.policy`'s actor mean to the demonstrations' actions and its critic to their
    returns discounted by `gamma`, for `epochs` passes over the samples in minibatches of
    `batch_size`, shuffled from `seed`, by Adam at `learning_rate`; then set its log standard
    deviation to the maximum-likelihood value given the mean (the module docstring)."""
    started = time.perf_counter()
    observations, actions, returns = (torch.as_tensor(array) for array in demonstrations.samples(gamma))
    policy = model.policy
    policy.set_training_mode(True)
    optimizer = torch.optim.Adam(policy.parameters(), lr=learning_rate)
    generator = torch.Generator().manual_seed(seed)
    count = observations.shape[0]
    losses: list[tuple[float, float]] = []
    for _ in range(epochs):
        order = torch.randperm(count, generator=generator)
        losses = []  # the epoch's, minibatch by minibatch
        for start in range(0, count, batch_size):
            rows = order[start : start + batch_size]
            mean = policy.get_distribution(observations[rows]).distribution.mean
            actor = torch.nn.functional.mse_loss(mean, actions[rows])
            critic = torch.nn.functional.mse_loss(policy.predict_values(observations[rows]).flatten(), returns[rows])
            optimizer.zero_grad()
            (actor + critic).backward()
            optimizer.step()
            losses.append((actor.item(), critic.item()))
    policy.set_training_mode(False)
    with torch.no_grad():
        residual = policy.get_distribution(observations).distribution.mean - actions
        policy.log_std.copy_(torch.log(residual.pow(2).mean(dim=0).sqrt()).clamp(min=math.log(MIN_STD)))
    actor_loss, critic_loss = np.mean(losses, axis=0)
    std = policy.log_std.exp().tolist()
    return Cloned(count, epochs, float(actor_loss), float(critic_loss), std, time.perf_counter() - started)
