"""Minigame maps, one file each, registered by their pysc2 map names."""

from __future__ import annotations

from sc2hrl.engine.maps.base import MinigameMap
from sc2hrl.engine.maps.collect_mineral_shards import CollectMineralShards
from sc2hrl.engine.maps.complex_domain import ComplexDomain
from sc2hrl.engine.maps.defeat_roaches import DefeatRoaches
from sc2hrl.engine.maps.move_to_beacon import MoveToBeacon

MAPS: dict[str, type[MinigameMap]] = {
    m.name: m for m in (MoveToBeacon, CollectMineralShards, DefeatRoaches, ComplexDomain)
}


def get_map(name: str) -> MinigameMap:
    """A new instance of the map registered as ``name``; ValueError listing the known maps."""
    try:
        return MAPS[name]()
    except KeyError:
        raise ValueError(
            f"Unknown map {name!r} for the embedded engine; known maps: {sorted(MAPS)}") from None


__all__ = ["MAPS", "MinigameMap", "get_map"]
