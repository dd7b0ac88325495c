"""Fog of war: which cells of the 64 x 64 map the player sees (pysc2's ``visibility_map``).

A cell is visible (2) where an own unit's sight reaches its centre, explored (1) where one did
before in the episode, hidden (0) elsewhere. On maps with ``fog`` the units of other players are
drawn, listed in ``feature_units`` and found by clicks only on visible cells. The map is brought up to
date once per agent step, when the observation is made (SC2 does it every loop; within the 8 loops
of a step a unit moves at most 1.2 cells: docs/engine.md lists it).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.engine.kernel import _jit

HIDDEN, EXPLORED, VISIBLE = 0, 1, 2


def update(world, worlds) -> None:
    """Recompute the visibility of the worlds in ``worlds`` (bool (n_worlds,))."""
    _update(world.visibility, world.alive, world.alliance, world.pos, world.kind, units.SIGHT,
            np.ascontiguousarray(worlds, dtype=np.bool_), units.SELF)


@_jit
def _update(vis, alive, alliance, pos, kind, sight_t, worlds, self_id):
    n, h, wd = vis.shape
    for w in range(n):
        if not worlds[w]:
            continue
        for y in range(h):
            for x in range(wd):
                if vis[w, y, x] == 2:
                    vis[w, y, x] = 1
        for u in range(alive.shape[1]):
            if not alive[w, u] or alliance[w, u] != self_id:
                continue
            r = sight_t[kind[w, u]]
            ux, uy = pos[w, u, 0], pos[w, u, 1]
            for y in range(max(0, int(uy - r) - 1), min(h, int(uy + r) + 2)):
                for x in range(max(0, int(ux - r) - 1), min(wd, int(ux + r) + 2)):
                    dx, dy = x + 0.5 - ux, y + 0.5 - uy
                    if dx * dx + dy * dy <= r * r:
                        vis[w, y, x] = 2


def seen(world, w, slots) -> np.ndarray:
    """bool per slot of world ``w``: the unit is the player's own or stands on a visible cell (always
    True on maps without fog)."""
    slots = np.asarray(slots, np.int64)
    if not world.map.fog:
        return np.ones(len(slots), bool)
    x = np.clip(world.pos[w, slots, 0].astype(np.int64), 0, world.visibility.shape[2] - 1)
    y = np.clip(world.pos[w, slots, 1].astype(np.int64), 0, world.visibility.shape[1] - 1)
    return (world.alliance[w, slots] == units.SELF) | (world.visibility[w, y, x] == VISIBLE)


def seen_all(world) -> np.ndarray:
    """bool (n_worlds, n_units): :func:`seen` of every slot of every world."""
    if not world.map.fog:
        return np.ones(world.alive.shape, bool)
    x = np.clip(world.pos[:, :, 0].astype(np.int64), 0, world.visibility.shape[2] - 1)
    y = np.clip(world.pos[:, :, 1].astype(np.int64), 0, world.visibility.shape[1] - 1)
    vis = np.take_along_axis(world.visibility.reshape(world.n_worlds, -1), y * world.visibility.shape[2] + x, axis=1)
    return (world.alliance == units.SELF) | (vis == VISIBLE)
