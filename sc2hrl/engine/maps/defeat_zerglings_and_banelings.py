"""DefeatZerglingsAndBanelings: 9 marines against 6 zerglings and 4 banelings, in waves.

Rules (map script): a coin flip puts the marines in the left box (x 23.97-27.98, y 25.06-31.05) or
the right one (x 38.02-42.04, y 25.04-31.08) and the enemies in the other. Nine marines stand at one
random point of their box with y offsets 0, +1, -1, ..., +4, -4, selected; the 6 zerglings and 4
banelings are all created on one random point of theirs (the game places them on the free spots
nearest to it: a clump). +5 for every
enemy death (a baneling's own burst included), -1 for every marine lost. When the last enemy of a
wave dies the marines keep their HP but are re-created (no orders, no control groups), 4 new marines
join them, all are re-lined at a new random point by the same rule, 6 + 4 new enemies appear and the
marines are selected. The episode ends when all marines are dead or after 120 game seconds.

The enemy (player 2, no AI) only auto-acquires: a zergling or baneling attacks a marine within 5
(its scan range, an engine assumption) or one that fires at it or at a neighbour (the "help" alert);
a baneling that reaches a marine bursts (``sc2hrl.engine.mechanics.bursts``).

Engine limit: a world holds at most ``MAX_MARINES`` marines (10 waves); beyond that no new marines
join (the real map keeps adding them).
"""

from __future__ import annotations

from sc2hrl.engine import units
from sc2hrl.engine.maps.base import clump, uniform
from sc2hrl.engine.maps.defeat_roaches import MarineWaves

LEFT = (23.9748, 25.0637, 27.9787, 31.0483)
RIGHT = (38.0207, 25.0427, 42.0351, 31.0773)
REGION_CENTER = (33.0, 28.0)
N_MARINES, N_REINFORCE, N_ZERGLINGS, N_BANELINGS = 9, 4, 6, 4
MAX_MARINES = N_MARINES + 10 * N_REINFORCE


def sides(rng):
    """(marine point, enemy point) after the script's coin flip."""
    if rng.integers(1, 3) == 1:
        return uniform(rng, LEFT), uniform(rng, RIGHT)
    return uniform(rng, RIGHT), uniform(rng, LEFT)


def spawn_enemies(world, w, point):
    """6 zerglings and 4 banelings created on one point: a clump around it (the game's placement)."""
    kinds = [units.ZERGLING] * N_ZERGLINGS + [units.BANELING] * N_BANELINGS
    for kind, spot in zip(kinds, clump(point, len(kinds), units.RADIUS[units.ZERGLING])):
        world.add_unit(w, kind, units.ENEMY, *spot)


class DefeatZerglingsAndBanelings(MarineWaves):
    """The DefeatZerglingsAndBanelings minigame: 9 marines, 6 zerglings and 4 banelings a wave, +5 an enemy,
    4 more marines a wave."""

    name = "DefeatZerglingsAndBanelings"
    max_units = MAX_MARINES + N_ZERGLINGS + N_BANELINGS
    splash = True
    n_marines, n_reinforce, max_marines, kill_score = N_MARINES, N_REINFORCE, MAX_MARINES, 5

    def sides(self, rng):
        return sides(rng)

    def spawn_enemies(self, world, w, point):
        spawn_enemies(world, w, point)
