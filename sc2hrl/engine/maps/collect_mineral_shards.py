"""CollectMineralShards: two marines, 20 mineral shards; +1 per shard picked up.

Rules (map script): both marines spawn at random points of the playable region, not selected;
20 shards (neutral ``NaturalMinerals``) at random points of (23, 21)-(43, 35), each >= 2.0 from
the nearest marine. A marine picks a shard up when their discs touch (see units.py). A new set
of 20 appears only when all are gone. 120 game seconds.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import kernel, mechanics, units
from sc2hrl.engine.maps.base import MinigameMap, reach_margin, uniform

SHARD_BOX = (23.0, 21.0, 43.0, 35.0)
N_SHARDS = 20
N_MARINES = 2
MIN_DISTANCE = 2.0
PICKUP = units.RADIUS[units.MARINE] + units.RADIUS[units.SHARD]


def spawn_shards(world, w, n, box, marines):
    """Create ``n`` shards in ``box``, each >= 2.0 from the nearest of ``marines`` (slots)."""
    rng = world.rngs[w]
    placed = 0
    while placed < n:
        p = uniform(rng, box)
        mp = world.pos[w, marines]
        if len(marines) and np.min(np.linalg.norm(mp - p, axis=1)) < MIN_DISTANCE:
            continue
        world.add_unit(w, units.SHARD, units.NEUTRAL, *p)
        placed += 1


def pick_up(world, running):
    """Marines touching shards pick them up: returns the pickups per world (n_worlds,)."""
    if mechanics.current_kernel() == "numba":
        return kernel.pick_up(world, running, PICKUP)
    marine = world.alive & (world.kind == units.MARINE) & (world.alliance == units.SELF)
    shard = world.alive & (world.kind == units.SHARD)
    mc, sc = np.nonzero(marine.any(axis=0))[0], np.nonzero(shard.any(axis=0))[0]
    if mc.size == 0 or sc.size == 0:
        return np.zeros(world.n_worlds, dtype=np.int64)
    d = world.pos[:, mc, None, :] - world.pos[:, None, sc, :]
    d = (d * d).sum(axis=3)
    touch = marine[:, mc, None] & shard[:, None, sc] & (d <= PICKUP * PICKUP) & running[:, None, None]
    taken = touch.any(axis=1)
    if taken.any():
        world.alive[:, sc] &= ~taken
    return taken.sum(axis=1)


class CollectMineralShards(MinigameMap):
    """The CollectMineralShards minigame (slots 0-1 marines, 2-21 shards)."""

    name = "CollectMineralShards"
    max_units = N_MARINES + N_SHARDS
    collisions = True

    def spawn(self, world, w):
        rng = world.rngs[w]
        marines = [world.add_unit(w, units.MARINE, units.SELF, *uniform(rng, self.playable))
                   for _ in range(N_MARINES)]
        spawn_shards(world, w, N_SHARDS, SHARD_BOX, marines)

    def on_loop(self, world, running):
        n = pick_up(world, running)
        if not n.any():
            return
        world.score += n
        world.collected_minerals += 100 * n
        left = (world.alive & (world.kind == units.SHARD)).sum(axis=1)
        for w in np.nonzero(running & (n > 0) & (left == 0))[0]:
            marines = np.nonzero(world.alive[w] & (world.kind[w] == units.MARINE))[0]
            spawn_shards(world, w, N_SHARDS, SHARD_BOX, marines)

    def trigger_margin(self, world):
        return reach_margin(world, {units.SHARD: PICKUP})
