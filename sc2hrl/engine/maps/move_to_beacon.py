"""MoveToBeacon: one marine, one beacon; +1 each time the marine reaches the beacon.

Rules (map script): the marine spawns at a random point of the playable region, not selected;
the beacon (neutral ``Beacon_Terran``) at a random point of (23.5, 21.5)-(42.5, 34.5) outside a
radius-4 disc around (33, 28), redrawn until it is >= 5.0 from the marine. Every game loop, if
the marine's centre is within 1.25 of the beacon, the score goes up by 1 and the beacon moves by
the same rule. The episode lasts 120 game seconds (1920 loops).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.engine.maps.base import MinigameMap, reach_margin, uniform

BEACON_BOX = (23.5, 21.5, 42.5, 34.5)
BEACON_HOLE = ((33.0, 28.0), 4.0)
BEACON_RADIUS = 1.25
MIN_DISTANCE = 5.0


def beacon_point(rng, away_from):
    """A beacon position by the script's rule, >= 5.0 from ``away_from``."""
    while True:
        p = uniform(rng, BEACON_BOX)
        if np.hypot(*(p - BEACON_HOLE[0])) < BEACON_HOLE[1]:
            continue
        if np.hypot(*(p - away_from)) >= MIN_DISTANCE:
            return p


class MoveToBeacon(MinigameMap):
    """The MoveToBeacon minigame (slot 0 the marine, slot 1 the beacon)."""

    name = "MoveToBeacon"
    max_units = 2

    def spawn(self, world, w):
        rng = world.rngs[w]
        m = world.add_unit(w, units.MARINE, units.SELF, *uniform(rng, self.playable))
        world.add_unit(w, units.BEACON, units.NEUTRAL, *beacon_point(rng, world.pos[w, m]))

    def on_loop(self, world, running):
        d = world.pos[:, 0] - world.pos[:, 1]
        hit = running & ((d * d).sum(axis=1) <= BEACON_RADIUS * BEACON_RADIUS)
        if not hit.any():
            return
        for w in np.nonzero(hit)[0]:
            world.score[w] += 1
            world.pos[w, 1] = beacon_point(world.rngs[w], world.pos[w, 0])

    def trigger_margin(self, world):
        return reach_margin(world, {units.BEACON: BEACON_RADIUS})
