"""``action_space.order_channel=true``: the army's standing order as one more observation channel.

A click of ``Attack_screen`` on a roach focuses the squad's fire on it until the next click, and a
grid action space with ``noop=true`` lets the agent keep that order. But the feature screen does
not show which unit the order is on, so ``Q(s, no-op)`` cannot tell a good order from a bad one
(docs/minigames.md, DefeatRoaches). This wrapper appends a 0/1 channel that marks where the last
command was sent: the observation cell of the last action's target pixel, kept through no-ops,
cleared by a reset. It is the agent's own previous action, so it means the same on the embedded
engine and on the real game (an agent that feeds its last action back, as IMPALA and R2D2 do).

The mark is drawn exactly as a unit on that pixel would be: one pixel on the (S, S) screen, cropped
and resized by the env's own observation part. Only action spaces whose targets do not depend on
where the army stands (``needs_army`` false: the grid, the screen) have a fixed cell per index.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sc2hrl.envs.observations import resize_max


class OrderMarks:
    """The observation-sized 0/1 mark of each action's target pixel (None: a no-op), cached."""

    def __init__(self, base):
        actions = base.actions
        if getattr(actions, "needs_army", True):
            raise ValueError(f"action_space.order_channel needs an action space with fixed targets (grid, "
                             f"screen), not {type(actions).__name__}: a compass target moves with the army")
        self.base = base
        self._cache: dict[int, np.ndarray | None] = {}

    @property
    def shape(self) -> tuple[int, int]:
        part = self.base.observation
        return part.height, part.width

    def __call__(self, index: int) -> np.ndarray | None:
        index = int(index)
        if index not in self._cache:
            self._cache[index] = self._draw(self.base.actions.target(index, None))
        return self._cache[index]

    def _draw(self, pixel) -> np.ndarray | None:
        return None if pixel is None else draw_pixel(self.base.observation, pixel)


def draw_pixel(part, pixel) -> np.ndarray:
    """The (H, W) 0/1 observation of one screen pixel ``(x, y)`` as observation ``part`` draws a unit
    there: cropped to the playable area and resized by block maximum (all zeros outside it)."""
    screen = np.zeros((part.geometry.size, part.geometry.size), np.uint8)
    screen[int(pixel[1]), int(pixel[0])] = 1  # arrays are (y, x), pixels (x, y)
    return resize_max(part.geometry.crop(screen), part.height, part.width)


def with_channels(space: spaces.Box, n: int, high: int) -> spaces.Box:
    """The observation space with ``n`` more channels in ``[0, high]`` at the end."""
    c, h, w = space.shape
    low = np.concatenate([np.broadcast_to(space.low, space.shape), np.zeros((n, h, w), space.dtype)])
    top = np.concatenate([np.broadcast_to(space.high, space.shape), np.full((n, h, w), high, space.dtype)])
    return spaces.Box(low, top, (c + n, h, w), space.dtype)


class StackedChannels(gym.Wrapper):
    """Base of the one-env wrappers whose observations end with channels built from each step's
    observation and info (:meth:`_stack`): the turn channels, the weapon-ready channel."""

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return self._stack(obs, info), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._stack(obs, info), reward, terminated, truncated, info

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        raise NotImplementedError


class VectorStackedChannels(gym.vector.VectorWrapper):
    """The same base for vector envs (the batched engine core): :meth:`_stack` gets the batch."""

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        return self._stack(obs, info), info

    def step(self, actions):
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        return self._stack(obs, info), rewards, terminated, truncated, info

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        raise NotImplementedError


def with_order_channel(space: spaces.Box) -> spaces.Box:
    """The observation space with one more 0/1 channel at the end."""
    return with_channels(space, 1, 1)


class OrderChannel(gym.Wrapper):
    """One MinigameEnv whose observations end with the mark of the last command sent."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.marks = OrderMarks(env.unwrapped)
        self.observation_space = with_order_channel(env.observation_space)
        self.order = np.zeros(self.marks.shape, np.uint8)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.order = np.zeros(self.marks.shape, np.uint8)
        return self._stack(obs), info

    def step(self, action):
        mark = self.marks(action)
        if mark is not None:  # a no-op keeps the standing order, and its mark
            self.order = mark
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._stack(obs), reward, terminated, truncated, info

    def _stack(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, self.order[None]], axis=0)


class VectorOrderChannel(gym.vector.VectorWrapper):
    """The same channel for a vector env (the batched engine core): one mark per world, and a
    ``reset(options={"reset_mask": m})`` clears only the worlds it resets."""

    def __init__(self, envs: gym.vector.VectorEnv):
        super().__init__(envs)
        self.marks = OrderMarks(envs.unwrapped)
        self.single_observation_space = with_order_channel(envs.single_observation_space)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.orders = np.zeros((self.num_envs, *self.marks.shape), np.uint8)

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        mask = (options or {}).get("reset_mask")
        self.orders[slice(None) if mask is None else np.asarray(mask, bool)] = 0
        return self._stack(obs), info

    def step(self, actions):
        for w, a in enumerate(np.asarray(actions).reshape(-1)):
            mark = self.marks(a)
            if mark is not None:
                self.orders[w] = mark
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        return self._stack(obs), rewards, terminated, truncated, info

    def _stack(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, self.orders[:, None]], axis=1)


def add_order_channel(env):
    """Wrap ``env`` (one env or a vector env) with its order channel."""
    return VectorOrderChannel(env) if isinstance(env, gym.vector.VectorEnv) else OrderChannel(env)
