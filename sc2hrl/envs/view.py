"""What the agent sees and may do: the observation part, then the planes of ``env.channels``, and
the action space's mask read from that observation (``sc2hrl.envs.masks``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym

from sc2hrl.envs import channels as ch
from sc2hrl.envs.masks import view_mask


def see(env, channels: Sequence[Any] | None = ()):
    """``env`` (one env or a vector env) with the ``env.channels`` entries ``channels`` stacked onto its
    observations and its action space's mask as ``action_mask``; ``env`` itself where it has neither."""
    base = env.unwrapped
    if not hasattr(base, "actions"):  # a toy problem or a plain gymnasium env
        if channels:
            raise ValueError(f"env.channels needs a minigame env, not {type(base).__name__}")
        return env
    num_worlds = env.num_envs if isinstance(env, gym.vector.VectorEnv) else 1
    view = ch.agent_view(env, ch.build(channels, base, num_worlds))
    view.action_mask = view_mask(view, base)
    return view if view.channels or view.action_mask is not None else env
