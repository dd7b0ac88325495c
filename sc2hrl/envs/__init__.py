"""Gymnasium environments: toy problems (and, on top of the engine, the minigames)."""

from __future__ import annotations

import gymnasium as gym

from sc2hrl.envs.toy import MAX_EPISODE_STEPS, TOY_IDS


def register_envs() -> None:
    """Register sc2hrl's gymnasium ids (idempotent)."""
    for env_id, cls in TOY_IDS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=f"{cls.__module__}:{cls.__name__}",
                max_episode_steps=MAX_EPISODE_STEPS,
            )
    from sc2hrl.envs.minigame import register_minigames

    register_minigames()


register_envs()

from sc2hrl.envs.factory import make_env  # noqa: E402

__all__ = ["make_env", "register_envs", "TOY_IDS"]
