"""Game mechanics of one game loop, vectorised over worlds and units.

Per loop, in this order (all worlds at once):

1. orders: a finished attack order (its target is gone) is popped;
2. combat (maps with enemies, or wherever a unit has an attack order): auto-targets are dropped when dead or beyond the leash, idle /
   attack-moving / holding / patrolling units acquire the nearest hostile unit within weapon
   range + ``units.SCAN_MARGIN``; units whose target is within weapon range (edge to edge)
   fire when their cooldown is over (damage - armour, at least 0.5); an attacked idle unit and
   its idle allies within ``units.ALERT_RADIUS`` turn on the attacker;
3. movement at the unit's speed towards its chase target or order point; arrival pops the order
   (a patrol turns round), and so does being blocked near the goal by other units;
4. separation: overlapping ground units are pushed apart by half their overlap each; positions
   are clipped to the playable region;
5. deaths: units at 0 HP are removed at once (the scripts remove corpses on death).

Hits land instantly (no projectile travel or attack wind-up); see docs/engine.md.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import camera, fog, kernel, units
from sc2hrl.engine.units import ATTACK_MOVE, ATTACK_UNIT, HOLD, IDLE, MOVE, PATROL

KERNELS = ("auto", "numba", "numpy")
_kernel = {"numba": kernel.AVAILABLE}  # which loop advance_loop runs (set_kernel)

BLOCKED_RADIUS = 1.0  # a unit this close to its goal that cannot move on has arrived


def pop_orders(world, mask):
    """Drop the current order of the units in ``mask`` (n_worlds, n_units)."""
    if not mask.any():
        return
    for arr in (world.okind, world.opos, world.otgt, world.otag):
        arr[mask, :-1] = arr[mask, 1:]
    world.okind[mask, -1] = IDLE
    world.atgt[mask] = -1


class _SlotView:
    """The first ``hi`` unit slots of a world, as writable views of its arrays."""

    def __init__(self, world, hi):
        for name in ("alive", "kind", "alliance", "okind", "otgt", "atgt", "atag", "tag", "cd", "hp",
                     "pos"):
            setattr(self, name, getattr(world, name)[:, :hi])
        self.damage = world.damage  # (n_worlds, 2): the player's damage dealt and taken, per world


_ROWS = {}


def _rows(n):
    if n not in _ROWS:
        _ROWS[n] = np.arange(n)[:, None]
    return _ROWS[n]


def _gather(a, idx):
    """``a[w, idx[w, u]]`` for every (w, u)."""
    return a[_rows(idx.shape[0]), idx]


def _gather_pair(m, idx):
    """``m[w, u, idx[w, u]]`` for every (w, u), for a pairwise matrix m (n, u, u)."""
    return m[_rows(idx.shape[0]), np.arange(idx.shape[1])[None, :], idx]


def _validate_attack_orders(world):
    cur = world.okind[:, :, 0]
    att = cur == ATTACK_UNIT
    if att.any():
        t = world.otgt[:, :, 0]
        gone = att & (~_gather(world.alive, t) | (_gather(world.tag, t) != world.otag[:, :, 0]))
        pop_orders(world, gone)


def _combat(v, running, dist, edge):
    """Target acquisition and firing on the slot view ``v``; returns (target or -1, in_range)."""
    kind, alive, ally = v.kind, v.alive, v.alliance
    cur = v.okind[:, :, 0]
    rng = units.RANGE[kind]
    can = alive & units.CAN_ATTACK[kind] & running[:, None]
    acquiring = can & ((cur == IDLE) | (cur == ATTACK_MOVE) | (cur == PATROL) | (cur == HOLD))
    combatant = alive & units.COMBATANT[kind] & (ally != units.NEUTRAL)
    hostile = (ally[:, :, None] != ally[:, None, :]) & combatant[:, :, None] & combatant[:, None, :]

    # Drop auto-targets that died, were replaced, or ran beyond the leash.
    at = v.atgt
    has = at >= 0
    beyond = at >= at.shape[1]  # a target in a slot past the view is dead
    ats = np.where(has & ~beyond, at, 0)
    e_at = _gather_pair(edge, ats)
    scan = np.where(cur == HOLD, rng, units.SCAN[kind])
    bad = has & (beyond | ~_gather(alive, ats) | (_gather(v.tag, ats) != v.atag) | ~acquiring
                 | (e_at > scan + units.LEASH) | ((cur == HOLD) & (e_at > rng)))
    at[bad] = -1

    # Acquire the nearest hostile unit in scan range.
    cand = np.where(hostile & (edge <= scan[:, :, None]), edge, np.inf)
    nearest = np.argmin(cand, axis=2)
    found = acquiring & (at < 0) & np.isfinite(_gather_min(cand, nearest))
    at[found] = nearest[found]
    v.atag[found] = _gather(v.tag, nearest)[found]

    tgt = np.where(cur == ATTACK_UNIT, v.otgt[:, :, 0], np.where(acquiring, at, -1))
    tgt = np.where(can, tgt, -1)
    has_t = tgt >= 0
    ts = np.where(has_t, tgt, 0)
    e = _gather_pair(edge, ts)
    in_range = has_t & (e <= rng)
    fire = in_range & (v.cd <= 0) & units.FIRES[kind]
    if fire.any():
        wf, uf = np.nonzero(fire)
        vf = ts[wf, uf]
        dmg = units.hit_damage(kind[wf, uf], kind[wf, vf])
        n, u = alive.shape
        v.hp -= np.bincount(wf * u + vf, weights=dmg, minlength=n * u).reshape(n, u)
        # pysc2's score_by_vital life row: damage the player's units dealt to others and took from
        # anyone (overkill included); fire on an own unit (an Attack_screen click on it) is taken, not dealt
        own_victim = ally[wf, vf] == units.SELF
        v.damage[:, 0] += np.bincount(wf, weights=dmg * ((ally[wf, uf] == units.SELF) & ~own_victim), minlength=n)
        v.damage[:, 1] += np.bincount(wf, weights=dmg * own_victim, minlength=n)
        v.cd[wf, uf] += units.COOLDOWN[kind[wf, uf]]
        _alert(v, wf, uf, vf, hostile, dist, acquiring & (cur != ATTACK_MOVE))
    v.cd[...] = np.where(v.cd > 0, v.cd - 1.0, v.cd)
    return tgt, in_range


def _gather_min(cand, idx):
    return _gather_pair(cand, idx)


def _alert(v, wf, uf, vf, hostile, dist, idle):
    """Idle victims, and idle allies near a victim, turn on a hostile attacker."""
    n, u = v.alive.shape
    attacker = np.full((n, u), -1, dtype=np.int64)
    ok = hostile[wf, uf, vf]
    attacker[wf[ok], vf[ok]] = uf[ok]
    attacked = attacker >= 0
    if not attacked.any():
        return
    same = v.alliance[:, :, None] == v.alliance[:, None, :]
    near = same & attacked[:, None, :] & (dist <= units.ALERT_RADIUS)  # (w, helper, victim)
    cand = np.where(near, dist, np.inf)
    victim = np.argmin(cand, axis=2)
    join = idle & (v.atgt < 0) & np.isfinite(_gather_min(cand, victim))
    a = _gather(attacker, victim)
    v.atgt[join] = a[join]
    v.atag[join] = _gather(v.tag, a)[join]


def _move(world, running, tgt, in_range):
    """Move units towards chase targets or order points; pop arrived orders.

    Returns (walking units that have not arrived, their positions before, (slots, goals)) for
    the blocked check, or (None, None, None) when nothing moves.
    """
    cur = world.okind[:, :, 0]
    walking = (cur == MOVE) | (cur == ATTACK_MOVE) | (cur == PATROL)
    if tgt is None:  # no combat this loop: only walks
        mv = walking & world.alive & running[:, None]
        chase = None
    else:
        has_t = tgt >= 0
        chase = has_t & ~in_range & (cur != HOLD)
        walking &= ~has_t
        mv = (chase | walking) & world.alive & running[:, None]
    cols = np.nonzero(mv.any(axis=0))[0]  # compact to the slots that move somewhere
    if cols.size == 0:
        return None, None, None
    mv, walking = mv[:, cols], walking[:, cols]
    pos = world.pos[:, cols]
    goal = world.opos[:, cols, 0]
    if chase is not None and chase.any():
        ts = np.where(chase, tgt, 0)[:, cols]
        tpos = world.pos[_rows(ts.shape[0]), ts]
        goal = np.where(chase[:, cols, None], tpos, goal)
    d = goal - pos
    dist = np.sqrt((d * d).sum(axis=2))
    sp = units.SPEED[world.kind[:, cols]]
    scale = np.where(mv, np.minimum(sp / np.maximum(dist, 1e-12), 1.0), 0.0)
    world.pos[:, cols] = camera.clamp_to_playable(pos + d * scale[:, :, None],
                                                  units.RADIUS[world.kind[:, cols]], world.box)
    walking &= mv
    arrived = walking & (dist <= sp)
    still = np.zeros(world.alive.shape, dtype=bool)
    still[:, cols] = walking & ~arrived
    if arrived.any():
        full = np.zeros(world.alive.shape, dtype=bool)
        full[:, cols] = arrived
        _finish_walks(world, full)
    return still, pos, (cols, goal)


def _finish_walks(world, arrived):
    if not arrived.any():
        return
    cur = world.okind[:, :, 0]
    turn = arrived & (cur == PATROL)
    if turn.any():
        start = world.ppos[turn].copy()
        world.ppos[turn] = world.opos[turn, 0]
        world.opos[turn, 0] = start
    pop_orders(world, arrived & (cur != PATROL))


def _separate(world):
    """Push overlapping ground units apart (half the overlap each)."""
    col = world.alive & units.COLLIDES[world.kind]
    cols = np.nonzero(col.any(axis=0))[0]  # compact to the slots that can collide
    if cols.size < 2:
        return
    col = col[:, cols]
    pos = world.pos[:, cols]
    diff, dist, edge = _pairwise(pos, world.kind[:, cols])
    u = cols.size
    pair = col[:, :, None] & col[:, None, :] & (edge < 0) & ~np.eye(u, dtype=bool)[None]
    if not pair.any():
        return
    # Direction from i to j; coincident units separate along x by slot order.
    safe = np.maximum(dist, 1e-9)[..., None]
    idx = np.arange(u)
    fallback = np.sign(idx[None, :] - idx[:, None])[None, :, :, None] * np.array([1.0, 0.0])
    direction = np.where(dist[..., None] > 1e-9, diff / safe, fallback)
    push = (direction * (np.where(pair, -edge, 0.0) / 2)[..., None]).sum(axis=2)
    world.pos[:, cols] = camera.clamp_to_playable(pos - push, units.RADIUS[world.kind[:, cols]], world.box)


def _pairwise(pos, kind):
    diff = pos[:, None, :, :] - pos[:, :, None, :]  # diff[w, i, j] = pos_j - pos_i
    dist = np.sqrt((diff * diff).sum(axis=3))
    r = units.RADIUS[kind]
    return diff, dist, dist - r[:, :, None] - r[:, None, :]


def is_static(world, running):
    """True when no running world can change without an action: no orders, no combat."""
    return not world.map.has_combat and not (world.okind[running, :, 0] != IDLE).any()


def set_kernel(name: str = "auto") -> str:
    """Which game loop :func:`advance_loop` runs, for the whole process (``engine_kernel=``):
    ``numba`` the compiled one (:mod:`sc2hrl.engine.kernel`), ``numpy`` the loop below, ``auto``
    numba where it is installed. Both leave the same state, bit for bit. Returns the one in use."""
    name = str(getattr(name, "value", name))
    if name not in KERNELS:
        raise ValueError(f"engine_kernel: unknown {name!r}, choose one of {list(KERNELS)}")
    if name == "numba" and not kernel.AVAILABLE:
        raise ValueError("engine_kernel=numba needs numba (pip install numba), or engine_kernel=numpy")
    _kernel["numba"] = kernel.AVAILABLE if name == "auto" else name == "numba"
    return current_kernel()


def current_kernel() -> str:
    """``numba`` or ``numpy``: the loop :func:`advance_loop` runs now."""
    return "numba" if _kernel["numba"] else "numpy"


def advance_loop(world, running):
    """Advance the worlds in ``running`` (bool (n_worlds,)) by one game loop."""
    m = world.map
    cur = world.okind[:, :, 0]
    # Combat runs on maps with enemies, and anywhere a unit was ordered to attack one (a marine
    # can shoot the other marine on CollectMineralShards).
    fighting = m.has_combat or (cur == ATTACK_UNIT).any()
    if _kernel["numba"]:
        if not fighting and world.died.any():  # deaths are reported for the loop they happen in only
            world.died[:] = False
        if kernel.advance(world, running, fighting, BLOCKED_RADIUS) and fighting:
            if m.splash:
                bursts(world, running)
            _deaths(world)
        return
    if fighting:
        _validate_attack_orders(world)
        # Alive units sit in the lowest slots (a new unit takes the first free one): fight on
        # the slots up to the last alive one only.
        n, u = world.alive.shape
        hi = int(np.nonzero(world.alive.any(axis=0))[0].max(initial=-1)) + 1
        view = _SlotView(world, hi)
        _, dist, edge = _pairwise(view.pos, view.kind)
        t, r = _combat(view, running, dist, edge)
        tgt = np.full((n, u), -1, dtype=np.int64)
        in_range = np.zeros((n, u), dtype=bool)
        tgt[:, :hi], in_range[:, :hi] = t, r
    else:
        tgt = in_range = None
        if world.died.any():  # deaths are reported for the loop they happen in only
            world.died[:] = False
    walking, old, goal = _move(world, running, tgt, in_range)
    if walking is None and not fighting:
        return  # nothing moved
    if m.collisions:
        _separate(world)
        if walking is not None and walking.any():
            cols, goal = goal
            moved = np.linalg.norm(world.pos[:, cols] - old, axis=2)
            near = np.linalg.norm(goal - world.pos[:, cols], axis=2) < BLOCKED_RADIUS
            blocked = np.zeros(world.alive.shape, dtype=bool)
            blocked[:, cols] = near & (moved < 0.5 * units.SPEED[world.kind[:, cols]])
            _finish_walks(world, walking & blocked)
    if fighting:
        if m.splash:
            bursts(world, running)
        _deaths(world)


def bursts(world, running):
    """Units with a burst (banelings) that have reached a hostile unit (edge distance within their range)
    burst: every hostile ground unit that is no structure within the burst's radius of its centre takes
    its damage (plus its bonus against Light, less armour), and the burster dies. Several bursts in one
    loop add up; a burster caught in another's burst bursts too, as in SC2."""
    burster = world.alive & running[:, None] & (units.SPLASH[world.kind, 0] > 0)
    if not burster.any():
        return
    hostile = world.alive & units.COMBATANT[world.kind] & (world.alliance != units.NEUTRAL)
    # Who bursts depends on positions and on who is alive only, neither of which a burst changes
    # within the loop: decide it for all bursters at once, then apply the bursts in slot order.
    wi, bi = np.nonzero(burster)
    others = hostile[wi] & (world.alliance[wi] != world.alliance[wi, bi][:, None])
    d = np.linalg.norm(world.pos[wi] - world.pos[wi, bi][:, None], axis=2)
    edge = d - units.RADIUS[world.kind[wi]] - units.RADIUS[world.kind[wi, bi]][:, None]
    fire = (others & (edge <= units.RANGE[world.kind[wi, bi]][:, None])).any(axis=1)
    for k in np.flatnonzero(fire):
        w, b = wi[k], bi[k]
        radius, damage, light = units.SPLASH[world.kind[w, b]]
        hit = others[k] & ~units.STRUCTURE[world.kind[w]] & (d[k] <= radius + units.RADIUS[world.kind[w]])
        dmg = np.maximum(damage + light * units.LIGHT[world.kind[w]] - units.ARMOR[world.kind[w]], 0.5)
        dealt = np.where(hit, dmg, 0.0)
        world.hp[w] -= dealt
        own = world.alliance[w] == units.SELF
        if world.alliance[w, b] == units.SELF:
            world.damage[w, 0] += dealt.sum()
        world.damage[w, 1] += dealt[own].sum()
        world.hp[w, b] = 0.0


def _deaths(world):
    died = world.alive & units.COMBATANT[world.kind] & (world.hp <= 0)
    world.died = died
    if died.any():
        world.died_kind = world.kind.copy()
        world.died_alliance = world.alliance.copy()
        world.alive[died] = False
        world.selected[died] = False
        world.groups &= ~died[:, None, :]
        world.okind[died] = IDLE
        world.atgt[died] = -1


def apply_commands(world, commands):
    """Apply simple per-world commands (see :meth:`BatchedWorld.step`) to the selected units."""
    cmd = commands[:, 0]
    live = ~world.done
    sel = world.selected & world.own_army() & live[:, None]
    s = world.screen_size
    wx, wy = camera.screen_to_world(commands[:, 1], commands[:, 2], s, (world.camera[:, 0], world.camera[:, 1]))
    clicked = np.stack([wx, wy], axis=1)
    point = camera.clamp_to_playable(clicked.copy(), units.RADIUS[units.MARINE], world.box)
    army = cmd == 3
    if army.any():
        world.select_army_all(army & live)
        sel = world.selected & world.own_army() & live[:, None]
    for code, kind in ((1, MOVE), (2, ATTACK_MOVE), (4, IDLE), (5, HOLD)):
        m = sel & (cmd == code)[:, None]
        if not m.any():
            continue
        world.okind[m] = IDLE
        world.atgt[m] = -1
        world.okind[m, 0] = kind
        world.opos[m, 0] = np.broadcast_to(point[:, None, :], world.pos.shape)[m]
    att = (cmd == 2) & live
    if att.any():
        _attack_units_under(world, att, clicked, sel, camera.click_tolerance(s))


def _attack_units_under(world, att, point, sel, tolerance):
    """Turn attack-moves at a pixel holding a unit into attacks on that unit: the unit whose disc,
    widened by ``tolerance``, holds the clicked point (the façade's ``Attack_screen`` lookup)."""
    d = np.linalg.norm(world.pos - point[:, None, :], axis=2)
    ok = world.alive & units.COMBATANT[world.kind] & (d <= units.RADIUS[world.kind] + tolerance)
    ok &= fog.seen_all(world)  # a unit the fog hides is not found under the cursor
    cand = np.where(ok, d, np.inf)
    tgt = np.argmin(cand, axis=1)
    hit = att & np.isfinite(cand[np.arange(len(tgt)), tgt])
    m = sel & hit[:, None] & (np.arange(world.alive.shape[1])[None, :] != tgt[:, None])
    if m.any():  # (a unit does not attack itself)
        world.okind[m, 0] = ATTACK_UNIT
        t = np.broadcast_to(tgt[:, None], world.alive.shape)
        world.otgt[m, 0] = t[m]
        world.otag[m, 0] = _gather(world.tag, t)[m]
