"""Composable env parts selected by the ``action_space`` and ``reward`` config groups."""

from __future__ import annotations

import gymnasium as gym


def identity(env: gym.Env) -> gym.Env:
    """Keep the env's own actions or reward (the ``native`` options)."""
    return env


def install_part(env: gym.Env, setter: str, group: str, part) -> gym.Env:
    """Hand ``part`` to the MinigameEnv under ``env`` (wrappers included) through its ``setter``
    (``set_action_space``, ``set_reward``); a clear error when the env is no minigame."""
    base = env.unwrapped
    if not hasattr(base, setter):
        raise ValueError(f"{group}={type(part).__name__} needs a minigame env (env=move2beacon, ...), "
                         f"got {type(base).__name__}")
    getattr(base, setter)(part)
    return env
