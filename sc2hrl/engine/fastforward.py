"""Closed-form advance over stretches of game loops in which nothing but straight walking happens.

Loop by loop, a walking unit moves ``speed`` towards its goal. While no unit arrives, no two
ground units come to overlap, no hostile pair comes within scan range, nobody has a target and
no map trigger can fire, k loops of that are the same as one move of ``k * speed`` (up to float
rounding). :func:`safe_loops` finds the largest such k from conservative bounds (every unit
closing at full speed); :func:`jump` applies it. The batched world falls back to single loops
whenever k < 2. Tests check that results match loop-by-loop stepping.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units

IDLE, MOVE, ATTACK_MOVE, ATTACK_UNIT, PATROL, HOLD = 0, 1, 2, 3, 4, 5


def _loops_below(gap, closing):
    """Largest k with ``k * closing < gap`` (loops that keep the gap open); inf if not closing."""
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.ceil(gap / closing) - 1
    return np.where(closing > 0, k, np.inf)


def _edges(world, cols):
    """Edge-to-edge distances (n_worlds, c, c) between the unit slots ``cols``."""
    pos = world.pos[:, cols]
    diff = pos[:, None, :, :] - pos[:, :, None, :]
    r = units.RADIUS[world.kind[:, cols]]
    return np.sqrt((diff * diff).sum(axis=3)) - r[:, :, None] - r[:, None, :]


def safe_loops(world, running):
    """How many loops all ``running`` worlds can be advanced in closed form (0 or more)."""
    alive = world.alive & running[:, None]
    cur = world.okind[:, :, 0]
    if (alive & (cur == ATTACK_UNIT)).any() or (alive & (world.atgt >= 0)).any():
        return 0
    walking = alive & ((cur == MOVE) | (cur == ATTACK_MOVE) | (cur == PATROL))
    sp = np.where(walking, units.SPEED[world.kind], 0.0)
    k = np.inf
    wc = np.nonzero(walking.any(axis=0))[0]
    if wc.size:
        d = world.opos[:, wc, 0] - world.pos[:, wc]
        dist = np.sqrt((d * d).sum(axis=2))
        k = min(k, np.where(walking[:, wc], _loops_below(dist, sp[:, wc]), np.inf).min())
    vmax = float(sp.max(initial=0.0))
    if vmax == 0.0 or k < 2:
        return 0  # nothing walks (the static shortcut handles that), or an arrival is due
    margin = world.map.trigger_margin(world)[running]
    k = min(k, _loops_below(margin, vmax).min() if margin.size else np.inf)
    if k < 2:
        return 0
    col = alive & units.COLLIDES[world.kind]
    cols = np.nonzero(col.any(axis=0))[0]
    if cols.size > 1:
        edge = _edges(world, cols)
        c = col[:, cols]
        s = sp[:, cols]
        pair = c[:, :, None] & c[:, None, :] & ~np.eye(cols.size, dtype=bool)[None]
        k = min(k, np.where(pair, _loops_below(edge, s[:, :, None] + s[:, None, :]), np.inf).min())
    if world.map.has_combat and k >= 2:
        fighter = alive & units.COMBATANT[world.kind] & (world.alliance != units.NEUTRAL)
        cols = np.nonzero(fighter.any(axis=0))[0]
        edge = _edges(world, cols)
        ally, f, s = world.alliance[:, cols], fighter[:, cols], sp[:, cols]
        hostile = (ally[:, :, None] != ally[:, None, :]) & f[:, :, None] & f[:, None, :]
        if hostile.any():
            scan = units.RANGE.max() + units.SCAN_MARGIN
            closing = s[:, :, None] + s[:, None, :]
            k = min(k, np.where(hostile, _loops_below(edge - scan, closing), np.inf).min())
    return int(max(0, min(k, 1 << 20)))


def jump(world, running, k):
    """Advance ``running`` worlds by ``k`` loops of straight walking (see :func:`safe_loops`)."""
    alive = world.alive & running[:, None]
    cur = world.okind[:, :, 0]
    walking = alive & ((cur == MOVE) | (cur == ATTACK_MOVE) | (cur == PATROL))
    wc = np.nonzero(walking.any(axis=0))[0]
    if wc.size:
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
