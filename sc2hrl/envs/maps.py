"""The minigames the env layer knows: the engine's maps (``sc2hrl.engine.MAP_NAMES``, the one list of
names; ``env.backend=sc2`` maps the same names to the real game's maps), each with its gymnasium id,
the rule that finds ``info["target_xy"]`` and a skill's objective on it."""

from __future__ import annotations

from dataclasses import dataclass

from sc2hrl.engine import MAP_NAMES, camera
from sc2hrl.engine.maps import MAPS
from sc2hrl.envs.observations import ScreenGeometry

# per map, what info["target_xy"] is (a key of sc2hrl.envs.observations.TARGETS) and a skill's
# objective (sc2hrl.envs.objectives; None: several); maps not listed: nearest_other, None
TARGETS = {"MoveToBeacon": "centroid_neutral", "CollectMineralShards": "nearest_neutral",
           "DefeatRoaches": "weakest_enemy"}
OBJECTIVES = {"MoveToBeacon": "beacon", "CollectMineralShards": "shards", "DefeatRoaches": "enemies"}


@dataclass(frozen=True)
class Minigame:
    env_id: str  # registered gymnasium id (compass actions, sparse reward, embedded engine)
    target: str  # key of sc2hrl.envs.observations.TARGETS: what info["target_xy"] is
    objective: str | None  # a skill's objective (sc2hrl.envs.objectives); None: several


MINIGAMES: dict[str, Minigame] = {
    name: Minigame(f"sc2hrl/{name}-v0", TARGETS.get(name, "nearest_other"), OBJECTIVES.get(name))
    for name in MAP_NAMES
}


def default_target(map_name: str | None) -> str:
    """The map's own target rule (``nearest_other`` for maps not in the table)."""
    game = MINIGAMES.get(map_name)
    return game.target if game else "nearest_other"


def geometry(map_name: str | None, size: int) -> ScreenGeometry:
    """The screen geometry of a map at ``size`` pixels: its camera's start (the map scripts pan it there)
    and the part of its playable region that view shows (all of the view where the region is larger,
    FindAndDefeatZerglings'). Maps the engine does not know get the first minigames' geometry."""
    game = MAPS.get(map_name)
    if game is None:
        return ScreenGeometry(int(size))
    vx0, vy0, vx1, vy1 = camera.camera_box(game.camera_start)
    x0, y0, x1, y1 = game.playable
    box = (max(x0, vx0), max(y0, vy0), min(x1, vx1), min(y1, vy1))
    return ScreenGeometry(int(size), playable=tuple(float(v) for v in box),
                          camera=tuple(float(v) for v in game.camera_start))
