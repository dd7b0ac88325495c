"""gymnasium's ``SyncVectorEnv`` with a leaner ``step`` for the training loop's case.

The loop steps its envs with autoreset disabled (it resets finished envs itself). There,
``SyncVectorEnv.step`` pays for generality on every call: a single-dispatch ``iterate`` over the
actions, ``_add_info`` for empty infos, a dispatched ``concatenate`` and a ``deepcopy`` of the
observation array. On CartPole-v1 that is about 30 us of its ~46 us a step, more than the
environment itself (``benchmarks/update_step.py``'s env rows). :class:`SyncVectorEnv` keeps every
other method and, where the spaces are plain arrays (a ``Box`` observation; a ``Discrete``, ``Box``,
``MultiDiscrete`` or ``MultiBinary`` action), steps with the same calls minus that generality:
the same observations, rewards, flags and infos (tests compare the two step by step). Any other
space or autoreset mode goes through gymnasium's own ``step``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode

ARRAY_ACTIONS = (spaces.Discrete, spaces.Box, spaces.MultiDiscrete, spaces.MultiBinary)


class SyncVectorEnv(gym.vector.SyncVectorEnv):
    """``gym.vector.SyncVectorEnv`` whose ``step`` skips the per-call dispatch where autoreset is
    disabled and the spaces are plain arrays."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._lean = (self.autoreset_mode == AutoresetMode.DISABLED
                      and type(self.single_observation_space) is spaces.Box
                      and isinstance(self.single_action_space, ARRAY_ACTIONS)
                      and isinstance(self._observations, np.ndarray))

    def step(self, actions):
        if not self._lean:
            return super().step(actions)
        infos: dict = {}
        env_obs, rewards, terminations, truncations = (self._env_obs, self._rewards, self._terminations,
                                                       self._truncations)
        for i, env in enumerate(self.envs):
            # as gymnasium asserts: with autoreset disabled, a finished env must be reset first
            assert not self._autoreset_envs[i], f"{self._autoreset_envs=}"
            env_obs[i], rewards[i], terminations[i], truncations[i], info = env.step(actions[i])
            if info:
                infos = self._add_info(infos, info, i)
        if len(env_obs) == 1:  # one env: a row copy, what np.stack does, without its checks and list work
            self._observations[0] = env_obs[0]
        else:
            np.stack(env_obs, axis=0, out=self._observations)
        self._autoreset_envs = np.logical_or(terminations, truncations)
        obs = self._observations.copy() if self.copy else self._observations
        return obs, rewards.copy(), terminations.copy(), truncations.copy(), infos
