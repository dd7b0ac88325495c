"""Composable env parts selected by the ``action_space`` and ``reward`` config groups."""

from __future__ import annotations

import gymnasium as gym


def identity(env: gym.Env) -> gym.Env:
    """Keep the env's own actions or reward (the ``native`` options)."""
    return env
