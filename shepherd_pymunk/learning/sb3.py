"""The vector environment as a stable-baselines3 `VecEnv` (the `rl-train` extra).

SB3 has its own vector interface: flat float32 observations and actions, a list of info
dicts, the last observation of an ended episode in its info's `terminal_observation`.
`HerdingSB3VecEnv` adapts `HerdingVectorEnv` to it, by default with `normalised` features
(each mapped from the feature table's bounds to [-1, 1]) so that the policy sees numbers of
order 1, and any reward of the environments; its actions are the dogs' forces, flattened.

    from stable_baselines3 import PPO
    from shepherd_pymunk.learning.sb3 import HerdingSB3VecEnv

    envs = HerdingSB3VecEnv("scenarios/one_dog.yaml", num_envs=64, reward="shaped", gamma=0.99)
    model = PPO("MlpPolicy", envs, gamma=0.99).learn(1_000_000)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv

from .env import DEFAULT_GAMMA, DOG_WEIGHT, HerdingEnvError, HerdingVectorEnv, ScenarioLike
from .policy import policy_input


class HerdingSB3VecEnv(VecEnv):
    """`num_envs` episodes of `scenario` stepped together, as SB3 expects them."""

    def __init__(
        self,
        scenario: ScenarioLike,
        num_envs: int,
        seed: int | None = None,
        observation: str = "normalised",
        reward: str = "captured",
        gamma: float = DEFAULT_GAMMA,
        dog_weight: float = DOG_WEIGHT,
    ) -> None:
        """Episodes from `seed` (default: the scenario's), as HerdingVectorEnv hands them out;
        `observation` features or normalised, `reward`, `gamma` and `dog_weight` as the environments'."""
        if observation == "state":
            raise HerdingEnvError("observation: the SB3 adapter takes features or normalised observations")
        self.vector = HerdingVectorEnv(
            num_envs, scenario, observation, reward=reward, gamma=gamma, dog_weight=dog_weight
        )
        self.observation = observation
        single = self.vector.single_observation_space
        size = int(np.prod(single.shape))
        observation_space = spaces.Box(-np.inf, np.inf, shape=(size,), dtype=np.float32)
        forces = self.vector.single_action_space
        action_space = spaces.Box(forces.low.ravel().astype(np.float32), forces.high.ravel().astype(np.float32))
        super().__init__(num_envs, observation_space, action_space)
        self._seed, self._actions = seed, np.zeros((num_envs, *forces.shape))

    def policy_input(self, observation: np.ndarray) -> np.ndarray:
        """Features (envs, dogs, features) as the policy sees them: flat, float32."""
        return policy_input(observation)

    def reset(self) -> np.ndarray:
        """Start every episode (the first call from the seed given, later ones continuing)."""
        observation, _ = self.vector.reset(seed=self._seed)
        self._seed = None
        return self.policy_input(observation)

    def step_async(self, actions: np.ndarray) -> None:
        """Keep the flat actions for step_wait."""
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self._actions.shape)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """One step of every episode; an ended one restarts, its last observation and captured
        count in its info."""
        observation, rewards, terminated, truncated, infos = self.vector.step(self._actions)
        dones = terminated | truncated
        info_list: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        if dones.any():
            final = self.policy_input(infos["final_obs"])
            for e in np.flatnonzero(dones):
                info_list[e] = {
                    "terminal_observation": final[e],
                    "TimeLimit.truncated": bool(truncated[e]),
                    "captured": int(infos["captured"][e]),
                }
        return self.policy_input(observation), rewards.astype(np.float32), dones, info_list

    def close(self) -> None:
        """Nothing to release."""

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The vector environment's attribute, once per sub-environment asked for."""
        return [getattr(self.vector, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set an attribute of the vector environment."""
        setattr(self.vector, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        """Call a method of the vector environment, once per sub-environment asked for."""
        return [getattr(self.vector, method_name)(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> Sequence[bool]:
        """No sub-environment is wrapped."""
        return [False] * len(list(self._get_indices(indices)))
