"""What a minigame map provides to the batched world."""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import camera, units


class MinigameMap:
    """Base class of the minigame maps (spawn rules, per-loop triggers, end condition).

    Class attributes:
      name: the pysc2 map name.
      max_units: unit slots per world.
      has_combat: whether the combat step is needed.
      collisions: whether separation is needed (more than one ground unit).
      episode_loops: the map's episode timer (120 game seconds = 1920 loops).
      can_end: whether :meth:`is_over` can end an episode before the timer.
      playable: the playable region (x0, y0, x1, y1), the script's Region 1.
      camera_start: where the script pans the camera (the region's centre, 3 units south).
      camera_locked: whether the camera stays there (``move_camera`` changes nothing).
      fog: fog of war (units of other players drawn only where the own units see).
      economy: workers, resources, buildings and production (``sc2hrl.engine.economy``).
      splash: units that burst on contact (banelings) fight here.
      builds: the structures a worker may build (its command card on this map).
      start_minerals: the player's minerals at the start.
    """

    name = "base"
    max_units = 1
    has_combat = False
    collisions = False
    episode_loops = 1920
    can_end = False  # whether is_over can end an episode before the timer
    playable = camera.PLAYABLE
    camera_start = camera.CAMERA_CENTER
    camera_locked = True
    fog = False
    economy = False
    splash = False
    builds: tuple[int, ...] = ()
    start_minerals = 0

    def alloc_state(self, n_worlds):
        """Per-world map state (a dict of arrays) kept in ``world.map_state``."""
        return {}

    def spawn(self, world, w):
        """Create the units of world ``w`` at the start of an episode."""
        raise NotImplementedError

    def on_loop(self, world, running):
        """The map's triggers after each game loop (scoring, respawns, waves)."""

    def trigger_margin(self, world):
        """float (n_worlds,): how far own units must still travel before a trigger can fire.

        Used to advance straight-line stretches in one go (:mod:`sc2hrl.engine.fastforward`);
        0 (the default) disables that.
        """
        return np.zeros(world.n_worlds)

    def is_over(self, world):
        """bool (n_worlds,): the map ended the episode (besides the timer)."""
        return np.zeros(world.n_worlds, dtype=bool)


def uniform(rng, box):
    """A uniform random point of ``box`` = (x0, y0, x1, y1), like ``RegionRandomPoint``."""
    x0, y0, x1, y1 = box
    return np.array([rng.uniform(x0, x1), rng.uniform(y0, y1)])


def line_offsets(n):
    """The scripts' y offsets 0, +1, -1, +2, -2, ... for ``n`` units: ``(i // 2) * (1 - 2 * (i % 2))``."""
    return [(i // 2) * (1 - 2 * (i % 2)) for i in range(1, n + 1)]


def reach_margin(world, kinds_reach):
    """min over own units u and alive units t of a kind in ``kinds_reach`` of |u - t| - reach.

    ``kinds_reach`` maps unit kinds to the distance at which an own unit triggers them.
    """
    own = world.alive & (world.alliance == units.SELF)
    out = np.full(world.n_worlds, np.inf)
    oc = np.nonzero(own.any(axis=0))[0]
    for kind, reach in kinds_reach.items():
        tgt = world.alive & (world.kind == kind)
        tc = np.nonzero(tgt.any(axis=0))[0]
        if oc.size == 0 or tc.size == 0:
            continue
        d = world.pos[:, oc, None, :] - world.pos[:, None, tc, :]
        d = np.sqrt((d * d).sum(axis=3)) - reach
        ok = own[:, oc, None] & tgt[:, None, tc]
        out = np.minimum(out, np.where(ok, d, np.inf).min(axis=(1, 2)))
    return out


def clump(point, n, radius):
    """Where SC2 puts ``n`` units of ``radius`` created on one ``point``: each on the free spot nearest to
    it (here: the point, then hexagonal rings of spacing ``2 * radius`` around it, nearest first), so
    the group stands as a clump, not on one spot that separation would spread into a line."""
    spots = [np.asarray(point, float)]
    ring = 1
    while len(spots) < n:
        for i in range(6 * ring):
            a = 2 * np.pi * i / (6 * ring)
            spots.append(np.asarray(point, float) + 2 * radius * ring * np.array([np.cos(a), np.sin(a)]))
        ring += 1
    return spots[:n]
