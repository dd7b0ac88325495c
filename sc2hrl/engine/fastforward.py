"""Closed-form advance over stretches of game loops in which nothing but straight walking happens.

Loop by loop, a walking unit moves ``speed`` towards its goal. While no unit arrives, no two
ground units come to overlap, no hostile pair comes within scan range, nobody has a target and
no map trigger can fire, k loops of that are the same as one move of ``k * speed`` (up to float
rounding). :func:`can_jump` checks those conditions for a given k (pairs exactly, along their
straight paths; map triggers conservatively, every unit closing at full speed); :func:`jump`
applies it. Tests check that results match loop-by-loop stepping.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.engine.units import ATTACK_MOVE, ATTACK_UNIT, MOVE, PATROL


def _walkers(world, running):
    alive = world.alive & running[:, None]
    cur = world.okind[:, :, 0]
    return alive, alive & ((cur == MOVE) | (cur == ATTACK_MOVE) | (cur == PATROL))


def _min_gaps(world, cols, vel, k):
    """Smallest edge distance (n, c, c) of slot pairs ``cols`` along their paths over k loops."""
    pos = world.pos[:, cols]
    dp = pos[:, None, :, :] - pos[:, :, None, :]
    dv = vel[:, None, :, :] - vel[:, :, None, :]
    vv = (dv * dv).sum(axis=3)
    t = np.clip(-(dp * dv).sum(axis=3) / np.maximum(vv, 1e-18), 0.0, k)
    closest = dp + dv * t[..., None]
    r = units.RADIUS[world.kind[:, cols]]
    return np.sqrt((closest * closest).sum(axis=3)) - r[:, :, None] - r[:, None, :]


def can_jump(world, running, k):
    """Whether the ``running`` worlds can be advanced ``k`` loops in closed form."""
    alive, walking = _walkers(world, running)
    if not walking.any():
        return False  # nothing walks: the static shortcut handles that
    cur = world.okind[:, :, 0]
    if (alive & (cur == ATTACK_UNIT)).any() or (alive & (world.atgt >= 0)).any():
        return False
    sp = np.where(walking, units.SPEED[world.kind], 0.0)
    d = world.opos[:, :, 0] - world.pos
    dist = np.sqrt((d * d).sum(axis=2))
    if (walking & (dist <= k * sp)).any():
        return False  # someone arrives (or turns round) within the stretch
    if (world.map.trigger_margin(world)[running] <= k * sp.max()).any():
        return False
    vel = np.where(walking[:, :, None], d * (sp / np.maximum(dist, 1e-12))[:, :, None], 0.0)
    col = alive & units.COLLIDES[world.kind]
    cols = np.nonzero(col.any(axis=0))[0]
    if cols.size > 1:
        c = col[:, cols]
        pair = c[:, :, None] & c[:, None, :] & ~np.eye(cols.size, dtype=bool)[None]
        if (pair & (_min_gaps(world, cols, vel[:, cols], k) <= 0)).any():
            return False
    if world.map.has_combat:
        fighter = alive & units.COMBATANT[world.kind] & (world.alliance != units.NEUTRAL)
        cols = np.nonzero(fighter.any(axis=0))[0]
        ally, f = world.alliance[:, cols], fighter[:, cols]
        hostile = (ally[:, :, None] != ally[:, None, :]) & f[:, :, None] & f[:, None, :]
        scan = units.RANGE.max() + units.SCAN_MARGIN
        if hostile.any() and (hostile & (_min_gaps(world, cols, vel[:, cols], k) <= scan)).any():
            return False
    return True


def jump(world, running, k):
    """Advance ``running`` worlds by ``k`` loops of straight walking (see :func:`can_jump`)."""
    _, walking = _walkers(world, running)
    wc = np.nonzero(walking.any(axis=0))[0]
    d = world.opos[:, wc, 0] - world.pos[:, wc]
    dist = np.sqrt((d * d).sum(axis=2))
    step = k * units.SPEED[world.kind[:, wc]] / np.maximum(dist, 1e-12)
    world.pos[:, wc] += np.where(walking[:, wc], step, 0.0)[:, :, None] * d
    if world.map.has_combat:  # weapon cooldowns tick down as in k single loops
        cd = world.cd
        ticks = np.minimum(k, np.ceil(np.maximum(cd, 0.0)))
        world.cd = np.where(running[:, None] & (cd > 0), cd - ticks, cd)
    world.died[:] = False
    world.game_loop[running] += k
