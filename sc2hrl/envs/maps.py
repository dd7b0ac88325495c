"""The one table of the minigames the env layer knows: per pysc2 map name, its gymnasium id, the
rule that finds ``info["target_xy"]`` and a skill's objective on it (the engine's own registry,
``sc2hrl.engine.maps.MAPS``, holds the same names; a test keeps the two equal)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Minigame:
    env_id: str  # registered gymnasium id (compass actions, sparse reward, embedded engine)
    target: str  # key of sc2hrl.envs.observations.TARGETS: what info["target_xy"] is
    objective: str | None  # a skill's objective (sc2hrl.envs.objectives); None: several


MINIGAMES: dict[str, Minigame] = {
    "MoveToBeacon": Minigame("sc2hrl/MoveToBeacon-v0", "centroid_neutral", "beacon"),
    "CollectMineralShards": Minigame("sc2hrl/CollectMineralShards-v0", "nearest_neutral", "shards"),
    "DefeatRoaches": Minigame("sc2hrl/DefeatRoaches-v0", "weakest_enemy", "enemies"),
    "ComplexDomain": Minigame("sc2hrl/ComplexDomain-v0", "nearest_other", None),
}


def default_target(map_name: str) -> str:
    """The map's own target rule (``nearest_other`` for maps not in the table)."""
    game = MINIGAMES.get(map_name)
    return game.target if game else "nearest_other"
