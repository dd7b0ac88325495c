"""The game loop of :mod:`sc2hrl.engine.mechanics`, compiled with numba: the same state, bit for bit.

The numpy loop (``mechanics.advance_loop``) pays numpy's per-call overhead some 150 times per game
loop on arrays of a few dozen units, whatever the number of worlds: a profile of
``experiment=ablations/dqn_fast_dr`` on 16 batched worlds put 11.8 s of a 26 s run in it (47%; the gradient
steps 5.8 s). Here the same phases run as plain loops over worlds and units, compiled once per
machine (numba's on-disk cache), for every map.

The phases, their order and every floating-point operation follow the numpy code, so that both
kernels leave identical state (positions, hit points, cooldowns, orders, targets, damage) after
every loop: ``tests/engine/test_kernel.py`` plays the maps with random commands through both and
compares all arrays after every loop. Where numpy evaluates a phase for all units at once from the
state before it, the loops read copies of that state (positions before the move, for instance);
where numpy sums (``bincount``, ``sum``), the loops add in numpy's order; where numpy clamps or
rewrites units that do not move (every unit in a slot that moves in any world), so do they.

numba is a dependency; without it (``engine_kernel=numpy``, or an install that lacks it) the numpy
loop runs, with the same results.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.engine.units import ATTACK_MOVE, ATTACK_UNIT, HOLD, IDLE, MOVE, PATROL

try:  # numba: https://numba.pydata.org (the engine runs without it, on the numpy loop)
    import numba
except ImportError:  # pragma: no cover - numba is a dependency; this keeps a bare install working
    numba = None

AVAILABLE = numba is not None



def _jit(fn):
    return numba.njit(cache=True, nogil=True)(fn) if AVAILABLE else fn


@_jit
def _pop(okind, opos, otgt, otag, atgt, w, u):
    q = okind.shape[2]
    for k in range(q - 1):
        okind[w, u, k] = okind[w, u, k + 1]
        opos[w, u, k, 0] = opos[w, u, k + 1, 0]
        opos[w, u, k, 1] = opos[w, u, k + 1, 1]
        otgt[w, u, k] = otgt[w, u, k + 1]
        otag[w, u, k] = otag[w, u, k + 1]
    okind[w, u, q - 1] = IDLE
    atgt[w, u] = -1


@_jit
def _finish_walk(okind, opos, otgt, otag, ppos, atgt, w, u):
    """A unit that arrived: a patrol turns round, any other walk pops its order."""
    if okind[w, u, 0] == PATROL:
        for c in range(2):
            start = ppos[w, u, c]
            ppos[w, u, c] = opos[w, u, 0, c]
            opos[w, u, 0, c] = start
    else:
        _pop(okind, opos, otgt, otag, atgt, w, u)


@_jit
def _clamp(x, lo, hi):
    # np.clip(x, lo, hi) is minimum(maximum(x, lo), hi)
    return min(max(x, lo), hi)


@_jit
def _distances(pos, kind, radius_t, w, hi, dist, edge):
    """mechanics._pairwise on world ``w``'s slots below ``hi``: centre and edge-to-edge distances."""
    for i in range(hi):
        for j in range(hi):
            dx = pos[w, j, 0] - pos[w, i, 0]
            dy = pos[w, j, 1] - pos[w, i, 1]
            d = np.sqrt(dx * dx + dy * dy)
            dist[i, j] = d
            edge[i, j] = d - radius_t[kind[w, i]] - radius_t[kind[w, j]]


@_jit
def _retarget(alive, kind, alliance, tag, okind, atgt, atag, w, hi, edge, acquiring, combatant, scan, rng_t,
              leash):
    """Drop the auto-targets that died, were replaced or ran beyond the leash; acquire the nearest
    hostile unit in scan range (each unit reads only its own target, so one pass does both)."""
    for u in range(hi):
        cur = okind[w, u, 0]
        at = atgt[w, u]
        if at >= 0:
            bad = at >= hi  # a target in a slot past the alive ones is dead
            if not bad:
                e_at = edge[u, at]
                bad = (not alive[w, at] or tag[w, at] != atag[w, u] or not acquiring[u]
                       or e_at > scan[u] + leash or (cur == HOLD and e_at > rng_t[kind[w, u]]))
            if bad:
                atgt[w, u] = -1
        if acquiring[u] and atgt[w, u] < 0:
            best, nearest = np.inf, -1  # numpy's argmin: the first of the nearest
            for j in range(hi):
                if (alliance[w, u] != alliance[w, j] and combatant[u] and combatant[j]
                        and edge[u, j] <= scan[u] and edge[u, j] < best):
                    best, nearest = edge[u, j], j
            if nearest >= 0:
                atgt[w, u] = nearest
                atag[w, u] = tag[w, nearest]


@_jit
def _fire(kind, alliance, hp, cd, okind, otgt, atgt, damage, w, hi, edge, can, acquiring, combatant, rng_t,
          damage_t, armor_t, cooldown_t, fires_t, self_id, tgt, in_range, attacker):
    """Targets, range and the shots of world ``w``; returns whether anyone fired (``attacker[v]``:
    the last hostile unit, in slot order, that shot ``v``, as numpy's fancy assignment leaves it)."""
    total = np.zeros(hi)
    dealt, taken, fired = 0.0, 0.0, False
    for u in range(hi):
        attacker[u] = -1
    for u in range(hi):
        t = -1
        if can[u]:
            t = otgt[w, u, 0] if okind[w, u, 0] == ATTACK_UNIT else (atgt[w, u] if acquiring[u] else -1)
        tgt[w, u] = t
        in_range[w, u] = t >= 0 and edge[u, t] <= rng_t[kind[w, u]]
        if in_range[w, u] and cd[w, u] <= 0 and fires_t[kind[w, u]]:
            fired = True
            dmg = max(damage_t[kind[w, u]] - armor_t[kind[w, t]], 0.5)
            total[t] += dmg  # summed per victim first, then taken off its hit points (bincount)
            own_victim = alliance[w, t] == self_id
            if alliance[w, u] == self_id and not own_victim:
                dealt += dmg
            if own_victim:
                taken += dmg
            cd[w, u] += cooldown_t[kind[w, u]]
            if alliance[w, u] != alliance[w, t] and combatant[u] and combatant[t]:
                attacker[t] = u
    if fired:
        for v in range(hi):
            hp[w, v] -= total[v]
        damage[w, 0] += dealt
        damage[w, 1] += taken
    return fired


@_jit
def _alert(alliance, tag, okind, atgt, atag, w, hi, dist, acquiring, attacker, alert_radius):
    """Idle victims, and idle allies near a victim, turn on a hostile attacker."""
    for h in range(hi):
        if not (acquiring[h] and okind[w, h, 0] != ATTACK_MOVE and atgt[w, h] < 0):
            continue
        best, victim = np.inf, -1
        for v in range(hi):
            if alliance[w, h] == alliance[w, v] and attacker[v] >= 0 and dist[h, v] <= alert_radius and dist[h, v] < best:
                best, victim = dist[h, v], v
        if victim >= 0:
            a = attacker[victim]
            atgt[w, h] = a
            atag[w, h] = tag[w, a]


@_jit
def _combat(alive, kind, alliance, pos, hp, cd, tag, okind, otgt, atgt, atag, damage, running, hi,
            radius_t, rng_t, can_attack_t, combatant_t, damage_t, armor_t, cooldown_t, fires_t, scan_t, self_id,
            neutral_id, leash, alert_radius, tgt, in_range):
    """mechanics._combat on the slots below ``hi`` of every world; writes ``tgt`` and ``in_range``."""
    dist = np.empty((hi, hi))
    edge = np.empty((hi, hi))
    can = np.empty(hi, np.bool_)
    acquiring = np.empty(hi, np.bool_)
    combatant = np.empty(hi, np.bool_)
    scan = np.empty(hi)
    attacker = np.empty(hi, np.int64)
    for w in range(alive.shape[0]):
        _distances(pos, kind, radius_t, w, hi, dist, edge)
        for u in range(hi):
            k = kind[w, u]
            cur = okind[w, u, 0]
            can[u] = alive[w, u] and can_attack_t[k] and running[w]
            acquiring[u] = can[u] and (cur == IDLE or cur == ATTACK_MOVE or cur == PATROL or cur == HOLD)
            combatant[u] = alive[w, u] and combatant_t[k] and alliance[w, u] != neutral_id
            scan[u] = rng_t[k] if cur == HOLD else scan_t[k]
        _retarget(alive, kind, alliance, tag, okind, atgt, atag, w, hi, edge, acquiring, combatant, scan, rng_t,
                  leash)
        if _fire(kind, alliance, hp, cd, okind, otgt, atgt, damage, w, hi, edge, can, acquiring, combatant, rng_t,
                 damage_t, armor_t, cooldown_t, fires_t, self_id, tgt, in_range, attacker):
            _alert(alliance, tag, okind, atgt, atag, w, hi, dist, acquiring, attacker, alert_radius)
        for u in range(hi):
            if cd[w, u] > 0:
                cd[w, u] = cd[w, u] - 1.0


@_jit
def _advance(alive, kind, alliance, pos, hp, cd, tag, okind, opos, otgt, otag, ppos, atgt, atag, damage,
             running, fighting, collisions, rng_t, can_attack_t, combatant_t, damage_t, armor_t, cooldown_t,
             fires_t, scan_t, speed_t, radius_t, collides_t, self_id, neutral_id, leash, alert_radius,
             blocked_radius, box):
    """mechanics.advance_loop up to the deaths; returns False where it returns early (nothing moved)."""
    n, u_n = alive.shape
    tgt = np.full((n, u_n), -1, np.int64)
    in_range = np.zeros((n, u_n), np.bool_)
    if fighting:
        for w in range(n):  # _validate_attack_orders: attacks on units that died or were replaced end
            for u in range(u_n):
                if okind[w, u, 0] == ATTACK_UNIT:
                    t = otgt[w, u, 0]
                    if not alive[w, t] or tag[w, t] != otag[w, u, 0]:
                        _pop(okind, opos, otgt, otag, atgt, w, u)
        hi = 0
        for u in range(u_n):
            for w in range(n):
                if alive[w, u]:
                    hi = u + 1
                    break
        _combat(alive, kind, alliance, pos, hp, cd, tag, okind, otgt, atgt, atag, damage, running, hi,
                radius_t, rng_t, can_attack_t, combatant_t, damage_t, armor_t, cooldown_t, fires_t, scan_t, self_id,
                neutral_id, leash, alert_radius, tgt, in_range)

    still = np.zeros((n, u_n), np.bool_)
    old = pos.copy()
    goal = np.zeros((n, u_n, 2))
    moved = _move(alive, kind, pos, okind, opos, otgt, otag, ppos, atgt, running, fighting, tgt, in_range, speed_t,
                  radius_t, old, goal, still, box)
    if not moved and not fighting:
        return False
    if collisions:
        _separate(alive, kind, pos, collides_t, radius_t, box)
        if moved:
            _finish_blocked(kind, pos, okind, opos, otgt, otag, ppos, atgt, old, goal, still, speed_t, blocked_radius)
    return True


@_jit
def _move(alive, kind, pos, okind, opos, otgt, otag, ppos, atgt, running, fighting, tgt, in_range, speed_t,
          radius_t, old, goal, still, box):
    """mechanics._move: units walk towards their chase targets (at ``old``, the positions before the
    move) or order points; arrived walks finish. Every unit in a slot that moves in any world is
    rewritten and clamped, as numpy's column-wise update does. Returns whether any unit moved;
    ``goal`` gets each unit's goal, ``still`` the walking units that have not arrived."""
    n, u_n = alive.shape
    mv = np.zeros((n, u_n), np.bool_)
    walking = np.zeros((n, u_n), np.bool_)
    cols = np.zeros(u_n, np.bool_)
    for w in range(n):
        for u in range(u_n):
            cur = okind[w, u, 0]
            walk = cur == MOVE or cur == ATTACK_MOVE or cur == PATROL
            if fighting:
                has_t = tgt[w, u] >= 0
                chase = has_t and not in_range[w, u] and cur != HOLD
                walk = walk and not has_t
                m = (chase or walk) and alive[w, u] and running[w]
            else:
                m = walk and alive[w, u] and running[w]
            walking[w, u] = walk
            mv[w, u] = m
            cols[u] = cols[u] or m
    if not cols.any():
        return False
    for w in range(n):
        for u in range(u_n):
            if not cols[u]:
                continue
            k = kind[w, u]
            gx, gy = opos[w, u, 0, 0], opos[w, u, 0, 1]
            t = tgt[w, u]
            if fighting and t >= 0 and not in_range[w, u] and okind[w, u, 0] != HOLD:  # chase
                gx, gy = old[w, t, 0], old[w, t, 1]
            goal[w, u, 0], goal[w, u, 1] = gx, gy
            dx, dy = gx - old[w, u, 0], gy - old[w, u, 1]
            d = np.sqrt(dx * dx + dy * dy)
            sp = speed_t[k]
            scale = min(sp / max(d, 1e-12), 1.0) if mv[w, u] else 0.0
            r = radius_t[k]
            pos[w, u, 0] = _clamp(old[w, u, 0] + dx * scale, box[0] + r, box[2] - r)
            pos[w, u, 1] = _clamp(old[w, u, 1] + dy * scale, box[1] + r, box[3] - r)
            walk = walking[w, u] and mv[w, u]
            if walk and d <= sp:  # arrived (a unit's finish touches its own orders only)
                _finish_walk(okind, opos, otgt, otag, ppos, atgt, w, u)
            elif walk:
                still[w, u] = True
    return True


@_jit
def _finish_blocked(kind, pos, okind, opos, otgt, otag, ppos, atgt, old, goal, still, speed_t, blocked_radius):
    """A walking unit near its goal that the separation kept from moving on has arrived."""
    n, u_n = still.shape
    for w in range(n):
        for u in range(u_n):
            if not still[w, u]:
                continue
            mx, my = pos[w, u, 0] - old[w, u, 0], pos[w, u, 1] - old[w, u, 1]
            nx, ny = goal[w, u, 0] - pos[w, u, 0], goal[w, u, 1] - pos[w, u, 1]
            near = np.sqrt(nx * nx + ny * ny) < blocked_radius
            if near and np.sqrt(mx * mx + my * my) < 0.5 * speed_t[kind[w, u]]:
                _finish_walk(okind, opos, otgt, otag, ppos, atgt, w, u)


@_jit
def _separate(alive, kind, pos, collides_t, radius_t, box):
    """mechanics._separate: overlapping ground units pushed apart by half their overlap each."""
    n, u_n = alive.shape
    slots = np.empty(u_n, np.int64)
    c = 0
    for u in range(u_n):
        for w in range(n):
            if alive[w, u] and collides_t[kind[w, u]]:
                slots[c] = u
                c += 1
                break
    if c < 2:
        return
    push = np.zeros((n, c, 2))
    any_pair = False
    for w in range(n):
        for a in range(c):
            i = slots[a]
            col_i = alive[w, i] and collides_t[kind[w, i]]
            px, py = 0.0, 0.0
            for b in range(c):
                j = slots[b]
                dx = pos[w, j, 0] - pos[w, i, 0]
                dy = pos[w, j, 1] - pos[w, i, 1]
                d = np.sqrt(dx * dx + dy * dy)
                e = d - radius_t[kind[w, i]] - radius_t[kind[w, j]]
                pair = col_i and alive[w, j] and collides_t[kind[w, j]] and e < 0 and a != b
                if d > 1e-9:  # numpy divides by max(d, 1e-9), which is d here
                    ux, uy = dx / d, dy / d
                else:  # coincident units separate along x by slot order
                    ux, uy = (1.0 if b > a else (-1.0 if b < a else 0.0)), 0.0
                half = (-e if pair else 0.0) / 2
                any_pair = any_pair or pair
                if b == 0:
                    px, py = ux * half, uy * half
                else:
                    px += ux * half
                    py += uy * half
            push[w, a, 0], push[w, a, 1] = px, py
    if not any_pair:
        return
    for w in range(n):
        for a in range(c):
            i = slots[a]
            r = radius_t[kind[w, i]]
            pos[w, i, 0] = _clamp(pos[w, i, 0] - push[w, a, 0], box[0] + r, box[2] - r)
            pos[w, i, 1] = _clamp(pos[w, i, 1] - push[w, a, 1], box[1] + r, box[3] - r)


@_jit
def _pick_up(alive, kind, alliance, pos, running, reach2, marine_kind, shard_kind, self_id):
    """collect_mineral_shards.pick_up: shards touched by a marine are removed; pickups per world."""
    n, u_n = alive.shape
    taken = np.zeros(n, np.int64)
    for w in range(n):
        if not running[w]:
            continue
        for s in range(u_n):
            if not (alive[w, s] and kind[w, s] == shard_kind):
                continue
            for m in range(u_n):
                if alive[w, m] and kind[w, m] == marine_kind and alliance[w, m] == self_id:
                    dx = pos[w, m, 0] - pos[w, s, 0]
                    dy = pos[w, m, 1] - pos[w, s, 1]
                    if dx * dx + dy * dy <= reach2:
                        alive[w, s] = False
                        taken[w] += 1
                        break
    return taken


def pick_up(world, running, reach: float):
    """The compiled ``collect_mineral_shards.pick_up`` (marines touching shards within ``reach``)."""
    return _pick_up(world.alive, world.kind, world.alliance, world.pos, np.ascontiguousarray(running, dtype=np.bool_),
                    reach * reach, units.MARINE, units.SHARD, units.SELF)


def advance(world, running, fighting: bool, blocked_radius: float) -> bool:
    """``mechanics.advance_loop``'s phases before the deaths, on ``world`` (``fighting``: combat runs
    this loop); False where nothing moved and nothing fights (the numpy loop returns there too)."""
    m = world.map
    return _advance(world.alive, world.kind, world.alliance, world.pos, world.hp, world.cd, world.tag,
                    world.okind, world.opos, world.otgt, world.otag, world.ppos, world.atgt, world.atag,
                    world.damage, np.ascontiguousarray(running, dtype=np.bool_), bool(fighting), bool(m.collisions),
                    units.RANGE, units.CAN_ATTACK, units.COMBATANT, units.DAMAGE, units.ARMOR, units.COOLDOWN,
                    units.FIRES, units.SCAN, units.SPEED, units.RADIUS, units.COLLIDES, units.SELF, units.NEUTRAL,
                    units.LEASH, units.ALERT_RADIUS, blocked_radius, np.asarray(world.box, np.float64))
