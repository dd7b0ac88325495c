"""Many embedded minigame worlds as one gymnasium vector env, stepped by the batched core.

``env.num_envs=16 env.batched=true`` (embedded backend only) trains on one
:class:`~sc2hrl.engine.BatchedWorld` holding all worlds instead of 16 separate pysc2 façades.
The MinigameEnv parts are reused unchanged (observation reduction, action space, reward,
target rule) on each world's feature screen; what the façade would do through pysc2 calls is
done with core commands: the army is selected before every step (``auto_select``; on the façade
the env issues ``select_army`` itself when needed), an action's target pixel becomes
``CMD_MOVE`` (``CMD_ATTACK`` for ``Attack_screen``) and no army on screen a no-op.
Autoreset is disabled, as for the training loop's other vector envs: a finished world keeps its
last screen until ``reset(options={"reset_mask": ...})``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from pysc2.lib import features  # noqa: E402

from sc2hrl import pysc2_compat  # noqa: F401 - before pysc2
from sc2hrl.engine import (
    BatchedWorld,  # noqa: E402
    core,  # noqa: E402
)
from sc2hrl.engine.render_features import unit_layers  # noqa: E402
from sc2hrl.envs import observations as ob  # noqa: E402
from sc2hrl.envs.action_spaces import ActionSpace, CompassActions  # noqa: E402
from sc2hrl.envs.maps import default_target  # noqa: E402
from sc2hrl.envs.rewards import Reward, Sparse  # noqa: E402

SCREEN_NAMES = features.ScreenFeatures._fields
COMMANDS = {"Move_screen": core.CMD_MOVE, "Attack_screen": core.CMD_ATTACK, "Smart_screen": core.CMD_MOVE}


class BatchedMinigameEnv(gym.vector.VectorEnv):
    """``num_envs`` worlds of one embedded map with the MinigameEnv parts, as a VectorEnv."""

    def __init__(self, map_name: str, num_envs: int, screen_size: int = 64, step_mul: int = 8,
                 game_steps_per_episode: int | None = None, observation: ob.Observation | None = None,
                 action_space: ActionSpace | None = None, reward: Reward | None = None,
                 target: str | None = None, seed: int | None = None):
        self.map_name, self.num_envs = map_name, int(num_envs)
        self.world = BatchedWorld(map_name, n_worlds=self.num_envs, seed=seed, screen_size=screen_size,
                                  step_mul=step_mul, episode_loops=game_steps_per_episode or None,
                                  auto_reset=False, auto_select=True)
        self.geometry = ob.ScreenGeometry(int(screen_size))
        self.target_rule = ob.TARGETS[getattr(target, "value", target) or default_target(map_name)]
        self._screens = np.zeros((self.num_envs, len(SCREEN_NAMES), screen_size, screen_size), np.int32)
        self.set_observation(observation or ob.UnitLayer())
        self.set_action_space(action_space or CompassActions())
        self.set_reward(reward or Sparse())
        self._scenes = [{"army_xy": None, "target_xy": None} for _ in range(self.num_envs)]

    # -- parts (the same setters as MinigameEnv, so action_space= / reward= options apply) ----
    def set_observation(self, part: ob.Observation) -> None:
        self.observation = part.bind(self.geometry)
        self.single_observation_space = part.space
        self.observation_space = gym.vector.utils.batch_space(part.space, self.num_envs)

    def set_action_space(self, part: ActionSpace) -> None:
        if part.function not in COMMANDS:
            raise ValueError(f"env.batched supports {sorted(COMMANDS)}, not action_space.function={part.function}")
        self.actions = part.bind(self.geometry)
        self.single_action_space = gym.spaces.Discrete(part.n)
        self.action_space = gym.spaces.MultiDiscrete([part.n] * self.num_envs)

    def set_reward(self, part: Reward) -> None:
        self.reward = part

    # -- vector env API ------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        mask = (options or {}).get("reset_mask")
        if seed is not None:
            self.world.rngs = [np.random.default_rng([int(seed), i]) for i in range(self.num_envs)]
        worlds = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        self.world.reset(worlds)
        for w in worlds:
            self._render(int(w))
        return self._observations(), {"score": np.zeros(self.num_envs)}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.int64)
        commands = np.zeros((self.num_envs, 3), np.int64)
        code = COMMANDS[self.actions.function]
        for w, a in enumerate(actions):
            target = self.actions.target(int(a), self._scenes[w]["army_xy"])
            if target is not None:
                commands[w] = (code, *target)
        before = list(self._scenes)
        scores, dones = self.world.step(commands)
        rewards = np.zeros(self.num_envs, np.float32)
        terminated = np.zeros(self.num_envs, bool)
        for w in range(self.num_envs):
            self._render(w)
            rewards[w] = self.reward(float(scores[w]), before[w], self._scenes[w], self.geometry.diagonal)
            terminated[w] = dones[w] and self._scenes[w]["army_xy"] is None  # all own units dead
        truncated = dones & ~terminated
        return self._observations(), rewards, terminated, truncated, {"score": scores.astype(np.float64)}

    def close_extras(self, **kwargs):
        pass

    # -- helpers -------------------------------------------------------------------------
    def _render(self, w: int) -> None:
        screen = self._screens[w]
        screen[:] = 0
        unit_layers(self.world, w, self.geometry.size, screen, SCREEN_NAMES)
        army = ob.army_position(screen)
        target = self.target_rule(screen, army)
        self._scenes[w] = {"army_xy": None if army is None else tuple(map(float, army)),
                           "target_xy": None if target is None else tuple(map(float, target))}

    def _observations(self) -> np.ndarray:
        return np.stack([self.observation({"feature_screen": s}) for s in self._screens])
