"""``action_space.per_unit=true``: the own units take turns, one command each, marked on the screen.

A grid agent that moves the whole army to one cell sends both CollectMineralShards marines to the
same shard: the scripted experts that beat it command each marine alone (pysc2's
``CollectMineralShardsFeatureUnits``: select one marine, move it, select the other). In per-unit
mode every step selects the own unit whose turn it is (pysc2's ``select_point``, ``select_step_mul``
game loops, the same on the façade and in the batched core) and sends the action's command to it
alone; the units take turns in the order of their tags. The observation gains one 0/1 channel that
marks the unit whose turn is next (its pixel, cropped and resized by the env's observation part as a
unit there would be), so the network knows whom its Q values command. ``info["army_xy"]`` is that
unit's pixel centre, so the scripted experts steer it (NearestShardExpert: to the shard nearest to it).

On the façade and the real game the units' pixels and tags come from ``feature_units``
(``env.use_feature_units=true``); the batched core reads its own unit arrays.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from sc2hrl.envs.observations import resize_max
from sc2hrl.envs.order_channel import with_order_channel


class TurnMarks:
    """The observation-sized 0/1 mark of a screen pixel (the unit in turn), cached per pixel."""

    def __init__(self, base):
        self.base = base
        self._cache: dict[tuple[int, int], np.ndarray] = {}

    @property
    def shape(self) -> tuple[int, int]:
        part = self.base.observation
        return part.height, part.width

    def __call__(self, xy) -> np.ndarray:
        if xy is None:
            return np.zeros(self.shape, np.uint8)
        part = self.base.observation
        size = part.geometry.size
        pixel = (min(size - 1, max(0, int(xy[0]))), min(size - 1, max(0, int(xy[1]))))
        if pixel not in self._cache:
            screen = np.zeros((size, size), np.uint8)
            screen[pixel[1], pixel[0]] = 1  # arrays are (y, x), pixels (x, y)
            self._cache[pixel] = resize_max(part.geometry.crop(screen), part.height, part.width)
        return self._cache[pixel]


class TurnChannel(gym.Wrapper):
    """One MinigameEnv in per-unit mode whose observations end with the mark of the unit in turn."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        base = env.unwrapped
        base.set_per_unit(True)
        self.marks = TurnMarks(base)
        self.observation_space = with_order_channel(env.observation_space)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return self._stack(obs, info), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._stack(obs, info), reward, terminated, truncated, info

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        return np.concatenate([obs, self.marks(info["army_xy"])[None]], axis=0)


class VectorTurnChannel(gym.vector.VectorWrapper):
    """The same for the batched engine core: every world's unit in turn, one mark per world."""

    def __init__(self, envs: gym.vector.VectorEnv):
        super().__init__(envs)
        base = envs.unwrapped
        if not hasattr(base, "set_per_unit"):
            raise ValueError(f"action_space.per_unit=true needs minigame envs (env.batched=true or one "
                             f"env), not {type(base).__name__}")
        base.set_per_unit(True)
        self.marks = TurnMarks(base)
        self.single_observation_space = with_order_channel(envs.single_observation_space)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        return self._stack(obs), info

    def step(self, actions):
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        return self._stack(obs), rewards, terminated, truncated, info

    def _stack(self, obs: np.ndarray) -> np.ndarray:
        turn = self.env.unwrapped.army_pixels()
        return np.concatenate([obs, np.stack([self.marks(xy) for xy in turn])[:, None]], axis=1)


def add_per_unit(env):
    """Put the MinigameEnv (or the batched core) under ``env`` in per-unit mode, with its turn channel."""
    if isinstance(env, gym.vector.VectorEnv):
        return VectorTurnChannel(env)
    if not hasattr(env.unwrapped, "set_per_unit"):
        raise ValueError(f"action_space.per_unit=true needs a minigame env (env=collect_mineral_shards, ...), "
                         f"not {type(env.unwrapped).__name__}")
    return TurnChannel(env)
