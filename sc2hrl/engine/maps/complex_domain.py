"""ComplexDomain: the 2019 report's designed (never built) multi-objective map.

Design (report): marines in the middle; a beacon, mineral shards and roaches in three of four
outer areas (one stays empty), the areas re-drawn each cycle; a new cycle once all three
objectives are done. Scoring as in the minigames.

Numbers chosen here (learnable, and documented in docs/engine.md):

- 5 marines, selected at the start, lined up at the centre (33, 28) with y offsets 0, +1, -1,
  +2, -2.
- Four areas, the quadrants of the region: NW (23, 29)-(31, 35), NE (35, 29)-(43, 35),
  SW (23, 21)-(31, 27), SE (35, 21)-(43, 27). Each cycle a random permutation gives the beacon,
  the shards and the roaches one area each; the fourth stays empty.
- Beacon: one, at a random point of its area; +1 when a marine's centre comes within 1.25, then
  it is gone for this cycle.
- Shards: 6 at random points of their area; +1 each on pick-up (discs touch).
- Roaches: 2 at a random point of their area with y offsets +0.5, -0.5; idle until attacked or
  approached (then they defend themselves and each other); +10 per roach killed.
- -1 per marine lost.
- Cycle done (beacon taken, no shards, no roaches): surviving marines keep their HP, are
  re-lined at the centre and selected, the squad is topped up to 5 with new marines, and new
  areas are drawn. At most 27 points per cycle.
- Episode: 120 game seconds (1920 loops) or until all marines are dead.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.engine.maps.base import MinigameMap, reach_margin, uniform
from sc2hrl.engine.maps.collect_mineral_shards import PICKUP, pick_up, spawn_shards
from sc2hrl.engine.maps.defeat_roaches import count_deaths, line_up, renew_marines, spawn_roaches

AREAS = ((23.0, 29.0, 31.0, 35.0), (35.0, 29.0, 43.0, 35.0),
         (23.0, 21.0, 31.0, 27.0), (35.0, 21.0, 43.0, 27.0))
CENTER = (33.0, 28.0)
N_MARINES, N_SHARDS = 5, 6
ROACH_OFFSETS = (0.5, -0.5)
BEACON_RADIUS = 1.25


def _shrink(box, r):
    return (box[0] + r, box[1] + r, box[2] - r, box[3] - r)


class ComplexDomain(MinigameMap):
    """The report's complex domain (beacon + shards + roaches per cycle)."""

    name = "ComplexDomain"
    max_units = N_MARINES + 1 + N_SHARDS + len(ROACH_OFFSETS)
    has_combat = True
    can_end = True
    collisions = True

    def alloc_state(self, n_worlds):
        # beacon slot (-1 when taken) and area assignment (beacon, shards, roaches, empty)
        return {"beacon": np.full(n_worlds, -1, dtype=np.int64),
                "areas": np.zeros((n_worlds, 4), dtype=np.int64),
                "cycle": np.zeros(n_worlds, dtype=np.int64)}

    def spawn(self, world, w):
        marines = [world.add_unit(w, units.MARINE, units.SELF, *CENTER) for _ in range(N_MARINES)]
        world.map_state["cycle"][w] = 0
        self._new_cycle(world, w, marines)

    def _new_cycle(self, world, w, marines):
        rng = world.rngs[w]
        st = world.map_state
        st["cycle"][w] += 1
        areas = rng.permutation(4)
        st["areas"][w] = areas
        line_up(world, w, marines, CENTER)
        bp = uniform(rng, _shrink(AREAS[areas[0]], BEACON_RADIUS))
        st["beacon"][w] = world.add_unit(w, units.BEACON, units.NEUTRAL, *bp)
        spawn_shards(world, w, N_SHARDS, _shrink(AREAS[areas[1]], 0.5), marines)
        spawn_roaches(world, w, uniform(rng, _shrink(AREAS[areas[2]], 1.5)), ROACH_OFFSETS)
        world.selected[w] = False
        world.selected[w, marines] = True

    def on_loop(self, world, running):
        st = world.map_state
        changed = np.zeros(world.n_worlds, dtype=bool)
        n = pick_up(world, running)
        world.score += n
        world.collected_minerals += 100 * n
        changed |= n > 0
        b = st["beacon"]
        has_b = running & (b >= 0)
        if has_b.any():
            bpos = world.pos[np.arange(world.n_worlds), np.maximum(b, 0)]
            marine = world.alive & (world.alliance == units.SELF)
            d = np.linalg.norm(world.pos - bpos[:, None, :], axis=2)
            reached = has_b & (marine & (d <= BEACON_RADIUS)).any(axis=1)
            for w in np.nonzero(reached)[0]:
                world.remove_unit(w, b[w])
                b[w] = -1
                world.score[w] += 1
            changed |= reached
        if world.died.any():
            roaches, lost = count_deaths(world, running)
            world.score += 10 * roaches - lost
            changed |= roaches > 0
        left = (world.alive & (world.alliance != units.SELF)).sum(axis=1)
        for w in np.nonzero(running & changed & (left == 0))[0]:
            self._next_cycle(world, w)

    def _next_cycle(self, world, w):
        marines = renew_marines(world, w)
        if not marines:
            return
        while len(marines) < N_MARINES:
            marines.append(world.add_unit(w, units.MARINE, units.SELF, *CENTER))
        self._new_cycle(world, w, marines)

    def trigger_margin(self, world):
        return reach_margin(world, {units.BEACON: BEACON_RADIUS, units.SHARD: PICKUP})

    def is_over(self, world):
        return ~(world.alive & (world.alliance == units.SELF)).any(axis=1)

