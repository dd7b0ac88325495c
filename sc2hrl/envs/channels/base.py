"""The Channel protocol, the one wrapper that stacks channels onto observations, and the registry.

A channel is what the agent sees beyond the observation part: one or more (H, W) planes per world,
drawn after every reset and step and appended to the observation (``env.channels=[order, target]``).
An action space says what an action does to the game; a channel says what the agent sees.

A channel is built once per env over its base (``MinigameEnv`` or ``BatchedMinigameEnv``, which
serve the same per-world accessors: ``screen(w)``, ``feature_units(w)``, ``scene(w)``) and keeps the
state of every world itself. Per world it is told of a reset and of the action about to be taken,
and draws its planes (it may add entries to that world's info, e.g. ``info["units"]``).
:class:`AgentView` serves the single env and the vector env alike.

Adding a channel: one file with a :class:`Channel` subclass, one line in ``sc2hrl.envs.channels.CHANNELS``.
"""

from __future__ import annotations

from collections.abc import Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sc2hrl.envs.observations import resize_max


class Channel:
    """Base of the observation channels.

    Args:
        base: the env's base (``env.unwrapped``): its observation and action parts, its accessors.
        num_worlds: the worlds it draws (1 for a single env).

    Class attributes: ``n`` (planes), ``high`` (largest value of a plane).
    """

    n = 1
    high = 1

    def __init__(self, base, num_worlds: int):
        self.base, self.num_worlds = base, int(num_worlds)

    @property
    def shape(self) -> tuple[int, int]:
        """(H, W) of a plane: the observation part's."""
        part = self.base.observation
        return part.height, part.width

    def reset(self, w: int) -> None:
        """World ``w`` starts a new episode."""

    def before_step(self, w: int, action: int) -> None:
        """World ``w`` is about to take ``action`` (its latest observation still in place)."""

    def draw(self, w: int, info: dict) -> np.ndarray:
        """(n, H, W) planes of world ``w`` after its latest reset or step; ``info``: entries to add to
        that world's step info."""
        raise NotImplementedError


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


class _Stack:
    """What the agent sees and may do, over one env or a vector env: the observation with the
    channels' planes after it, and ``action_mask`` (the allowed actions as a function of that
    observation, or None). The logic of :class:`AgentView` and :class:`VectorAgentView`."""

    def _setup(self, env, channels: Sequence[Channel], mask) -> None:
        self.vector = isinstance(env, gym.vector.VectorEnv)
        self.channels = list(channels)
        self.action_mask = mask
        single = env.single_observation_space if self.vector else env.observation_space
        for channel in self.channels:
            single = with_channels(single, channel.n, channel.high)
        if self.vector:
            self.single_observation_space = single
            self.observation_space = gym.vector.utils.batch_space(single, env.num_envs)
        else:
            self.observation_space = single
        self.num_worlds = env.num_envs if self.vector else 1

    def channel_index(self, channel: Channel) -> int:
        """The observation index of ``channel``'s first plane."""
        single = self.single_observation_space if self.vector else self.observation_space
        first = single.shape[0] - sum(c.n for c in self.channels)
        for c in self.channels:
            if c is channel:
                return first
            first += c.n
        raise ValueError(f"{type(channel).__name__} is not a channel of this view")

    def _reset_worlds(self, worlds) -> None:
        for channel in self.channels:
            for w in worlds:
                channel.reset(int(w))

    def _before(self, actions) -> None:
        actions = np.asarray(actions).reshape(-1)
        for channel in self.channels:
            for w in range(self.num_worlds):
                channel.before_step(w, int(actions[w]))

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        if not self.channels:
            return obs
        batch = obs if self.vector else obs[None]
        extra = [dict() for _ in range(self.num_worlds)]
        planes = np.stack([np.concatenate([c.draw(w, extra[w]) for c in self.channels]) for w in range(self.num_worlds)])
        out = np.concatenate([batch, planes.astype(batch.dtype, copy=False)], axis=1)
        for key in extra[0]:
            info[key] = [e[key] for e in extra] if self.vector else extra[0][key]
        return out if self.vector else out[0]


class AgentView(_Stack, gym.Wrapper):
    """One env whose observations end with the planes of ``channels`` (and whose ``action_mask``
    is ``mask``)."""

    def __init__(self, env: gym.Env, channels: Sequence[Channel] = (), mask=None):
        gym.Wrapper.__init__(self, env)
        self._setup(env, channels, mask)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._reset_worlds([0])
        return self._stack(obs, info), info

    def step(self, action):
        self._before([action])
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._stack(obs, info), reward, terminated, truncated, info


class VectorAgentView(_Stack, gym.vector.VectorWrapper):
    """The same for a vector env (the batched engine core): every world's planes, and a
    ``reset(options={"reset_mask": m})`` resets the channels of the worlds it resets only."""

    def __init__(self, envs: gym.vector.VectorEnv, channels: Sequence[Channel] = (), mask=None):
        gym.vector.VectorWrapper.__init__(self, envs)
        self._setup(envs, channels, mask)

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        mask = (options or {}).get("reset_mask")
        self._reset_worlds(range(self.num_worlds) if mask is None else np.flatnonzero(mask))
        return self._stack(obs, info), info

    def step(self, actions):
        self._before(actions)
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        return self._stack(obs, info), rewards, terminated, truncated, info


def agent_view(env, channels: Sequence[Channel] = (), mask=None):
    """``env`` (one env or a vector env) seen through ``channels`` with ``mask``."""
    cls = VectorAgentView if isinstance(env, gym.vector.VectorEnv) else AgentView
    return cls(env, channels, mask)
