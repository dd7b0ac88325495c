"""CollectMineralsAndGas: 12 SCVs, a Command Center, 16 mineral fields and 4 geysers; score = what is gathered.

Rules (map script): the region is (19.94, 19)-(45.94, 37), revealed, the camera locked on its centre
moved 3 units south. A Command Center stands at (29.83, 28.01) (snapped to the placement grid:
(29.5, 28.5)); 12 idle, unselected SCVs stand beside it, 6 at x offsets 4.5 and 6 at 3.5 (both either
to the right or, after a coin flip, to the left) with y offsets 2.5, 1.5, ..., -2.5. The player has
50 minerals, 0 vespene and supply 12 / 15. Eight mineral fields stand west of the Command Center
(the home line), eight east of it (an expansion's), geysers at (26.5, 20.5), (26.5, 34.5),
(39.5, 20.5), (39.5, 34.5); the fields hold 1800 minerals, the geysers 2250 vespene (the game's
defaults: the map sets none). Every loop the score is set to the minerals plus the vespene collected
(spending does not lower it). The episode lasts 420 game seconds (6720 loops, 840 agent steps at
step_mul 8: the script's timer; pysc2's docs say 300 s, the real-time length at Faster).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import economy, units
from sc2hrl.engine.maps.base import MinigameMap

PLAYABLE = (19.9362, 18.998, 45.936, 36.998)
COMMAND_CENTER = (29.8251, 28.0083)
HOME_MINERALS = ((23, 28.5), (24, 29.5), (23, 26.5), (25, 22.5), (25, 32.5), (24, 23.5), (24, 31.5), (24, 25.5))
EXPANSION_MINERALS = ((41, 22.5), (42, 25.5), (42, 23.5), (41, 32.5), (43, 26.5), (43, 28.5), (42, 29.5), (42, 31.5))
GEYSERS = ((39.5, 20.5), (26.5, 34.5), (39.5, 34.5), (26.5, 20.5))
SCV_OFFSETS = [(dx, dy) for dy in (2.5, 1.5, 0.5, -0.5, -1.5, -2.5) for dx in (4.5, 3.5)]


def spawn_base(world, w, minerals, geysers) -> tuple[int, list[int]]:
    """The Command Center, the 12 SCVs (the script's coin flip for their side), the fields and geysers;
    returns (the Command Center's slot, the SCVs' slots)."""
    for x, y in minerals:
        world.add_unit(w, units.MINERAL_FIELD, units.NEUTRAL, x, y)
    for x, y in geysers:
        world.add_unit(w, units.VESPENE_GEYSER, units.NEUTRAL, x, y)
    cc = world.add_unit(w, units.COMMAND_CENTER, units.SELF, *economy.snap(units.COMMAND_CENTER, COMMAND_CENTER))
    side = 1 if world.rngs[w].integers(1, 3) == 1 else -1
    scvs = [world.add_unit(w, units.SCV, units.SELF, COMMAND_CENTER[0] + side * dx, COMMAND_CENTER[1] + dy)
            for dx, dy in SCV_OFFSETS]
    return cc, scvs


class CollectMineralsAndGas(MinigameMap):
    """The CollectMineralsAndGas minigame."""

    name = "CollectMineralsAndGas"
    max_units = 100  # 16 fields, 4 geysers, buildings, SCVs up to the supply a few depots give
    playable = PLAYABLE
    camera_start = (32.936, 24.998)  # the region's centre, 3 units south
    economy = True
    builds = (units.SUPPLY_DEPOT, units.REFINERY, units.COMMAND_CENTER, units.BARRACKS)
    start_minerals = 50
    episode_loops = 6720

    def spawn(self, world, w):
        spawn_base(world, w, HOME_MINERALS + EXPANSION_MINERALS, GEYSERS)

    def on_loop(self, world, running):
        world.score[running] = (world.collected_minerals + world.collected_vespene)[running]

    def trigger_margin(self, world):
        return np.zeros(world.n_worlds)
