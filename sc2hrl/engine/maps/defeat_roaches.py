"""DefeatRoaches: 9 marines against 4 roaches, in waves; +10 per roach, -1 per marine lost.

Rules (map script): a coin flip puts the marines in the left box (x 23.97-27.98, y 25.06-31.05)
or the right one (x 38.02-42.04, same y) and the roaches in the other. Nine marines stand at one
random point of their box with y offsets 0, +1, -1, ..., +4, -4, selected; four roaches at one
random point of theirs with y offsets +0.5, +1.5, -0.5, -1.5. When the last roach of a wave dies
the marines keep their HP but are re-created (no orders, no control groups), 5 new marines join
them, all are re-lined at a new random point by the same rule, 4 new roaches appear and the
marines are selected. Corpses are removed at once. The episode ends when all marines are dead or
after 120 game seconds.

Engine limit: a world holds at most ``MAX_MARINES`` marines (10 waves); beyond that no new
marines join (the real map keeps adding them).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import camera, units
from sc2hrl.engine.maps.base import MinigameMap, line_offsets, uniform

LEFT = (23.97, 25.06, 27.98, 31.05)
RIGHT = (38.02, 25.06, 42.04, 31.05)
REGION_CENTER = (33.0, 28.0)
N_MARINES, N_REINFORCE = 9, 5
ROACH_OFFSETS = (0.5, 1.5, -0.5, -1.5)
MAX_MARINES = N_MARINES + 10 * N_REINFORCE


def sides(rng):
    """(marine point, roach point) after the script's coin flip."""
    if rng.integers(1, 3) == 1:
        return uniform(rng, LEFT), uniform(rng, RIGHT)
    return uniform(rng, RIGHT), uniform(rng, LEFT)


def spawn_roaches(world, w, point, offsets=ROACH_OFFSETS):
    """Create roaches at ``point`` with the given y offsets."""
    for dy in offsets:
        world.add_unit(w, units.ROACH, units.ENEMY, point[0], point[1] + dy)


def line_up(world, w, slots, point):
    """Place the units ``slots`` at ``point`` with the scripts' y offsets 0, +1, -1, ..."""
    for s, dy in zip(slots, line_offsets(len(slots))):
        world.pos[w, s] = camera.clamp_to_playable(np.array([point[0], point[1] + dy]),
                                                   units.RADIUS[world.kind[w, s]], world.box)


def count_deaths(world, running):
    """(roaches killed, marines lost) in the last loop, per world."""
    died = world.died & running[:, None]
    roaches = (died & (world.died_alliance == units.ENEMY)).sum(axis=1)
    marines = (died & (world.died_alliance == units.SELF) & (world.died_kind == units.MARINE)).sum(axis=1)
    return roaches, marines


def renew_marines(world, w) -> list:
    """Re-create world ``w``'s living own units for the next wave / cycle (they keep their HP);
    returns their slots (empty when all died)."""
    marines = list(np.nonzero(world.alive[w] & (world.alliance[w] == units.SELF))[0])
    for s in marines:
        world.renew_unit(w, s)
    return marines


class MarineWaves(MinigameMap):
    """A squad of marines against waves of enemies (DefeatRoaches, DefeatZerglingsAndBanelings): the squad
    and the first wave on opposite sides (:meth:`sides`), ``kill_score`` per enemy death, -1 per marine
    lost; a cleared wave re-creates the marines (HP kept), adds ``n_reinforce``, re-lines them and spawns
    the next wave; the episode ends when all marines are dead."""

    has_combat = True
    can_end = True
    collisions = True
    n_marines, n_reinforce, max_marines, kill_score = N_MARINES, N_REINFORCE, MAX_MARINES, 10

    def sides(self, rng):
        """(marine point, enemy point)."""
        raise NotImplementedError

    def spawn_enemies(self, world, w, point):
        raise NotImplementedError

    def spawn(self, world, w):
        mp, ep = self.sides(world.rngs[w])
        marines = [world.add_unit(w, units.MARINE, units.SELF, *mp) for _ in range(self.n_marines)]
        line_up(world, w, marines, mp)
        self.spawn_enemies(world, w, ep)
        world.selected[w, marines] = True

    def on_loop(self, world, running):
        if not world.died.any():
            return
        kills, marines = count_deaths(world, running)
        world.score += self.kill_score * kills - marines
        enemies = (world.alive & (world.alliance == units.ENEMY)).sum(axis=1)
        for w in np.nonzero(running & (kills > 0) & (enemies == 0))[0]:
            self.next_wave(world, w)

    def next_wave(self, world, w):
        """Wave cleared: re-create and re-line the marines, add ``n_reinforce``, spawn the next wave."""
        marines = renew_marines(world, w)
        if not marines:
            return
        for _ in range(min(self.n_reinforce, self.max_marines - len(marines))):
            marines.append(world.add_unit(w, units.MARINE, units.SELF, *REGION_CENTER))
        mp, ep = self.sides(world.rngs[w])
        line_up(world, w, marines, mp)
        self.spawn_enemies(world, w, ep)
        world.selected[w] = False
        world.selected[w, marines] = True

    def trigger_margin(self, world):
        return np.full(world.n_worlds, np.inf)  # its triggers are deaths only

    def is_over(self, world):
        return ~(world.alive & (world.alliance == units.SELF)).any(axis=1)


class DefeatRoaches(MarineWaves):
    """The DefeatRoaches minigame: 9 marines, 4 roaches a wave, +10 a roach, 5 more marines a wave."""

    name = "DefeatRoaches"
    max_units = MAX_MARINES + len(ROACH_OFFSETS)

    def sides(self, rng):
        return sides(rng)

    def spawn_enemies(self, world, w, point):
        spawn_roaches(world, w, point)
