"""Minigame maps, one file each, registered by their pysc2 map names."""

from __future__ import annotations

from sc2hrl.engine.maps.base import MinigameMap
from sc2hrl.engine.maps.build_marines import BuildMarines
from sc2hrl.engine.maps.collect_mineral_shards import CollectMineralShards
from sc2hrl.engine.maps.collect_minerals_and_gas import CollectMineralsAndGas
from sc2hrl.engine.maps.complex_domain import ComplexDomain
from sc2hrl.engine.maps.defeat_roaches import DefeatRoaches
from sc2hrl.engine.maps.defeat_zerglings_and_banelings import DefeatZerglingsAndBanelings
from sc2hrl.engine.maps.find_and_defeat_zerglings import FindAndDefeatZerglings
from sc2hrl.engine.maps.move_to_beacon import MoveToBeacon

# the seven SC2LE minigames in the SC2LE paper's order, then our complex domain
MAPS: dict[str, type[MinigameMap]] = {
    m.name: m for m in (MoveToBeacon, CollectMineralShards, FindAndDefeatZerglings, DefeatRoaches,
                        DefeatZerglingsAndBanelings, CollectMineralsAndGas, BuildMarines, ComplexDomain)
}
SC2LE = tuple(MAPS)[:7]


def get_map(name: str) -> MinigameMap:
    """A new instance of the map registered as ``name``; ValueError listing the known maps."""
    try:
        return MAPS[name]()
    except KeyError:
        raise ValueError(
            f"Unknown map {name!r} for the embedded engine; known maps: {sorted(MAPS)}") from None


__all__ = ["MAPS", "MinigameMap", "get_map"]
