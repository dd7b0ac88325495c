"""BuildMarines: 12 SCVs and a Command Center; +1 for every Marine made.

Rules (map script): the layout of CollectMineralsAndGas with the eight home mineral fields only and
no geysers. The 12 SCVs start gathering the field at (23, 26.5) and the Command Center is rallied
onto it. The player has 50 minerals. The map's unit data strips the command cards: an SCV gathers,
returns its cargo and builds Supply Depots and Barracks; the Command Center trains SCVs and rallies;
the Barracks trains Marines (it needs a finished Supply Depot, the tech tree's rule). +1 for every
Marine created; Marine deaths do not count. The episode lasts 900 game seconds (14400 loops, 1800
agent steps at step_mul 8).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import economy, units
from sc2hrl.engine.maps.base import MinigameMap
from sc2hrl.engine.maps.collect_minerals_and_gas import HOME_MINERALS, PLAYABLE, spawn_base

RALLY_FIELD = HOME_MINERALS.index((23, 26.5))


class BuildMarines(MinigameMap):
    """The BuildMarines minigame."""

    name = "BuildMarines"
    max_units = 160  # 8 fields, buildings, SCVs, marines up to the supply of many depots
    playable = PLAYABLE
    camera_start = (32.936, 24.998)
    economy = True
    builds = (units.SUPPLY_DEPOT, units.BARRACKS)
    start_minerals = 50
    episode_loops = 14400

    def spawn(self, world, w):
        cc, scvs = spawn_base(world, w, HOME_MINERALS, ())
        field = int(np.flatnonzero(world.alive[w] & (world.kind[w] == units.MINERAL_FIELD))[RALLY_FIELD])
        economy.gather(world, w, scvs, field)
        world.rally[w, cc] = world.pos[w, field]
        world.has_rally[w, cc] = True
        world.rally_target[w, cc] = field

    def on_loop(self, world, running):
        made = (world.spawned & (world.kind == units.MARINE)).sum(axis=1)
        world.score += np.where(running, made, 0)

    def trigger_margin(self, world):
        return np.zeros(world.n_worlds)
