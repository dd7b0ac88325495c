"""Build a gymnasium env from its config (``conf/env/*.yaml``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym


def make_env(id: str, kwargs: Mapping[str, Any] | None = None, max_episode_steps: int | None = None,
             render_mode: str | None = None) -> gym.Env:  # noqa: A002 - gymnasium's own name
    """``gymnasium.make`` with a clear one-line error for an unknown id.

    Args:
        id: a registered gymnasium id, e.g. ``sc2hrl/ToyCartPole-v0`` or ``CartPole-v1``.
        kwargs: constructor arguments of the env.
        max_episode_steps: overrides the registered time limit when given.
        render_mode: gymnasium render mode (``rgb_array`` for GIFs).
    """
    import sc2hrl.envs  # noqa: F401 - registers the ids

    if id not in gym.registry:
        close = sorted(k for k in gym.registry if k.split("/")[-1].lower()[:4] == id.split("/")[-1].lower()[:4])
        hint = f" (did you mean {', '.join(close[:5])}?)" if close else ""
        raise ValueError(f"env.id: unknown gymnasium id {id!r}{hint}")
    extra = {"max_episode_steps": max_episode_steps} if max_episode_steps else {}
    if render_mode:
        extra["render_mode"] = render_mode
    return gym.make(id, **dict(kwargs or {}), **extra)
