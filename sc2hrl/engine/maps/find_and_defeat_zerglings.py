"""FindAndDefeatZerglings: 3 marines hunt 25 zerglings on a map larger than the screen, under fog.

Rules (map script): the playable region is (10, 12)-(54, 44) (44 x 32 world units, wider and taller
than the 24-unit screen); the camera starts on its centre moved 3 units south, (32, 25), and is free
(``move_camera``); the fog of war is on (only what the marines see is shown). Three marines stand 1
unit from the centre (32, 28) at 210, 330 and 90 degrees, selected. The first zergling stands 8-9
units from the centre at a random angle; the second in the annulus of radii 7.5-9.5 around it; the
other 23 in (11, 13)-(53, 43) outside the disc of radius 10.5 around it; every zergling at least 5
from the others (drawn again until it is). +1 for every zergling killed, -1 for every marine lost.
When all zerglings are dead, 25 new ones appear anywhere in the region, at least 9 from every marine
and 5 from each other. The episode ends when all marines are dead or after 180 game seconds
(2880 game loops, 360 agent steps at step_mul 8).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.engine.maps.base import MinigameMap, uniform

PLAYABLE = (10.0, 12.0, 54.0, 44.0)
CENTER = np.array([32.0, 28.0])
OUTER = (11.0, 13.0, 53.0, 43.0)  # the script's region 3, less the disc of radius 10.5
N_MARINES, N_ZERGLINGS = 3, 25


def polar(point, r, degrees):
    """Galaxy's PointWithOffsetPolar: 0 degrees is east, angles grow counter-clockwise (y up)."""
    a = np.deg2rad(degrees)
    return np.asarray(point, float) + r * np.array([np.cos(a), np.sin(a)])


def annulus(rng, r0, r1):
    """A uniform point of the annulus of radii r0-r1 around the centre (the script's region 4)."""
    while True:
        p = uniform(rng, (CENTER[0] - r1, CENTER[1] - r1, CENTER[0] + r1, CENTER[1] + r1))
        if r0 <= np.hypot(*(p - CENTER)) <= r1:
            return p


def outer(rng):
    """A uniform point of the script's region 3."""
    while True:
        p = uniform(rng, OUTER)
        if np.hypot(*(p - CENTER)) > 10.5:
            return p


def far_enough(point, others, distance):
    return not len(others) or np.min(np.hypot(*(np.asarray(others) - point).T)) >= distance


class FindAndDefeatZerglings(MinigameMap):
    """The FindAndDefeatZerglings minigame."""

    name = "FindAndDefeatZerglings"
    max_units = N_MARINES + N_ZERGLINGS
    has_combat = True
    can_end = True
    collisions = True
    playable = PLAYABLE
    camera_start = (32.0, 25.0)
    camera_locked = False
    fog = True
    episode_loops = 2880

    def spawn(self, world, w):
        rng = world.rngs[w]
        marines = [world.add_unit(w, units.MARINE, units.SELF, *polar(CENTER, 1.0, 120 * i + 90))
                   for i in range(1, N_MARINES + 1)]
        world.selected[w, marines] = True
        lings = [polar(CENTER, rng.uniform(8.0, 9.0), rng.uniform(0.0, 360.0))]
        while len(lings) < 2:
            p = annulus(rng, 7.5, 9.5)
            if far_enough(p, lings, 5.0):
                lings.append(p)
        while len(lings) < N_ZERGLINGS:
            p = outer(rng)
            if far_enough(p, lings, 5.0):
                lings.append(p)
        for p in lings:
            world.add_unit(w, units.ZERGLING, units.ENEMY, *p)

    def respawn(self, world, w):
        """All zerglings dead: 25 anywhere in the region, >= 9 from every marine and >= 5 apart."""
        rng = world.rngs[w]
        marines = world.pos[w, world.alive[w] & (world.alliance[w] == units.SELF)]
        lings = []
        while len(lings) < N_ZERGLINGS:
            p = uniform(rng, self.playable)
            if far_enough(p, marines, 9.0) and far_enough(p, lings, 5.0):
                lings.append(p)
        for p in lings:
            world.add_unit(w, units.ZERGLING, units.ENEMY, *p)

    def on_loop(self, world, running):
        if not world.died.any():
            return
        died = world.died & running[:, None]
        lings = (died & (world.died_alliance == units.ENEMY)).sum(axis=1)
        marines = (died & (world.died_alliance == units.SELF)).sum(axis=1)
        world.score += lings - marines
        left = (world.alive & (world.alliance == units.ENEMY)).sum(axis=1)
        alive = (world.alive & (world.alliance == units.SELF)).any(axis=1)
        for w in np.nonzero(running & (lings > 0) & (left == 0) & alive)[0]:
            self.respawn(world, w)

    def trigger_margin(self, world):
        return np.full(world.n_worlds, np.inf)

    def is_over(self, world):
        return ~(world.alive & (world.alliance == units.SELF)).any(axis=1)
