"""Gymnasium environments: toy problems (and, on top of the engine, the minigames).

Importing the package registers sc2hrl's gymnasium ids (``sc2hrl/Toy*-v0``, ``sc2hrl/<Map>-v0``).
"""

from __future__ import annotations

from sc2hrl.envs.minigame import register_minigames
from sc2hrl.envs.toy import TOY_IDS, register_toys


def register_envs() -> None:
    """Register sc2hrl's gymnasium ids (idempotent)."""
    register_toys()
    register_minigames()


register_envs()

__all__ = ["register_envs", "TOY_IDS"]
