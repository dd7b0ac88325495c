"""The economy of the minigames: workers that gather, buildings that are placed, built and produce.

Per game loop (``step``, compiled with numba like :mod:`sc2hrl.engine.kernel`, for the maps with
``economy``):

1. workers with a GATHER order walk to their resource, wait while another worker occupies it, mine
   it (a mineral field for ``MINE_LOOPS``, a refinery for ``GAS_LOOPS``), walk to the nearest finished
   Command Center with 5 minerals or 4 vespene, hand them in (``DROP_LOOPS``) and go back; a RETURN
   order is the walk back with the cargo, then the same cycle. Workers walk straight, through each
   other and through buildings (SC2's workers ignore each other while harvesting; pathing around
   buildings is not modelled);
2. a worker with a BUILD order walks to the site; there, if the footprint is still free and the
   player can pay, the cost is paid and the structure appears, built while the worker stays;
3. each finished structure with a queue trains its first unit, which appears beside it (a new SCV
   of a Command Center rallied onto a mineral field starts gathering it).

The trip times come from the game data and one calibration: a worker occupies a mineral field for
2.786 game seconds (44.6 loops), a refinery for 2.1 (33.7 loops: 3 workers on a geyser give about
114 gas a game minute), and the hand-in at the Command Center (with the turning and the acceleration
of the walks, which straight walking at full speed leaves out) is chosen so that 16 workers on the 8
home mineral fields of CollectMineralsAndGas gather about 672 minerals a game minute, the measured
rate (FACTS section 7; ``tests/engine/test_sc2le_maps.py`` checks it).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import camera, units
from sc2hrl.engine.kernel import _jit
from sc2hrl.engine.units import BUILD, GATHER, IDLE, MOVE, RETURN

MINE_LOOPS = 2.786 * units.LOOPS_PER_SECOND  # a worker on a mineral field
GAS_LOOPS = 2.1 * units.LOOPS_PER_SECOND  # a worker inside a refinery
DROP_LOOPS = 50.0  # the hand-in at the Command Center (calibrated, see the module's docstring)
MINERALS_PER_TRIP, VESPENE_PER_TRIP = 5, 4
REACH = 0.3  # edge distance at which a worker has arrived at a resource or a town hall
QUEUE = 5  # production queue slots per building
MINERAL_AMOUNT, GEYSER_AMOUNT = 1800, 2250  # LotV defaults (the maps set none)
# phases of a GATHER / RETURN order (BatchedWorld.phase)
TO_RESOURCE, WAITING, MINING, TO_BASE, DROPPING = 0, 1, 2, 3, 4
# phases of a BUILD order
TO_SITE, CONSTRUCTING = 0, 1


def alloc(world) -> None:
    """The economy's arrays of ``world`` (every map has them; only economy maps use them)."""
    n, u = world.n_worlds, world.map.max_units
    world.carry = np.zeros((n, u), np.int64)  # minerals or vespene a worker carries
    world.carry_gas = np.zeros((n, u), bool)
    world.phase = np.zeros((n, u), np.int64)
    world.timer = np.zeros((n, u))
    world.occupant = np.full((n, u), -1, np.int64)  # the worker on a resource
    world.amount = np.zeros((n, u), np.int64)  # what a resource (a refinery: its geyser's gas) holds
    world.progress = np.ones((n, u))  # build progress of a structure (1: finished)
    world.builder = np.full((n, u), -1, np.int64)  # the worker building a structure
    world.queue = np.full((n, u, QUEUE), -1, np.int64)  # unit kinds a building trains, first in training
    world.qprog = np.zeros((n, u))  # loops the first of a queue has trained
    world.rally = np.zeros((n, u, 2))
    world.rally_target = np.full((n, u), -1, np.int64)  # a resource a building's new workers gather
    world.has_rally = np.zeros((n, u), bool)
    world.spawned = np.zeros((n, u), bool)  # units a building finished this loop
    world.minerals = np.zeros(n, np.int64)
    world.vespene = np.zeros(n, np.int64)
    world.collected_vespene = np.zeros(n, np.int64)
    world.spent_minerals = np.zeros(n, np.int64)
    world.spent_vespene = np.zeros(n, np.int64)


def clear(world, w) -> None:
    """World ``w``'s economy at the start of an episode."""
    for a in (world.carry, world.phase, world.timer, world.amount, world.qprog, world.rally):
        a[w] = 0
    world.carry_gas[w] = world.has_rally[w] = world.spawned[w] = False
    world.occupant[w] = world.builder[w] = world.rally_target[w] = -1
    world.queue[w] = -1
    world.progress[w] = 1.0
    world.minerals[w] = world.map.start_minerals
    for a in (world.vespene, world.collected_vespene, world.spent_minerals, world.spent_vespene):
        a[w] = 0


# -- placement -------------------------------------------------------------------------------
def snap(kind: int, point) -> tuple[float, float]:
    """The centre of a footprint of ``kind`` placed at ``point``: odd sizes on cell centres, even sizes
    on cell corners (SC2's placement grid)."""
    fw, fh = units.FOOTPRINT[kind]
    x = np.floor(point[0]) + 0.5 if fw % 2 else np.round(point[0])
    y = np.floor(point[1]) + 0.5 if fh % 2 else np.round(point[1])
    return float(x), float(y)


def footprint_box(kind: int, centre) -> tuple[float, float, float, float]:
    fw, fh = units.FOOTPRINT[kind]
    return centre[0] - fw / 2, centre[1] - fh / 2, centre[0] + fw / 2, centre[1] + fh / 2


def blockers(world, w):
    """Slots of world ``w``'s structures and resources (what a footprint may not overlap)."""
    k = world.kind[w]
    return np.flatnonzero(world.alive[w] & (units.STRUCTURE[k] | units.RESOURCE[k]))


def placement(world, w, kind: int, point) -> tuple[float, float] | None:
    """Where a structure of ``kind`` ordered at world point ``point`` would stand in world ``w``, or None
    where it cannot: a refinery on a geyser without one; anything else inside the playable region, its
    footprint overlapping no structure or resource, a Command Center at least 3 cells from resources."""
    if kind == units.REFINERY:
        geyser = _unit_near(world, w, point, units.VESPENE_GEYSER)
        if geyser < 0:
            return None
        gx, gy = world.pos[w, geyser]
        taken = world.alive[w] & (world.kind[w] == units.REFINERY) & \
            (np.abs(world.pos[w, :, 0] - gx) < 0.1) & (np.abs(world.pos[w, :, 1] - gy) < 0.1)
        return None if taken.any() else (float(gx), float(gy))
    centre = snap(kind, point)
    x0, y0, x1, y1 = footprint_box(kind, centre)
    bx0, by0, bx1, by1 = world.box
    if x0 < bx0 or y0 < by0 or x1 > bx1 or y1 > by1:
        return None
    margin = 3.0 if kind == units.COMMAND_CENTER else 0.0
    for s in blockers(world, w):
        k = int(world.kind[w, s])
        ox0, oy0, ox1, oy1 = footprint_box(k, world.pos[w, s])
        m = margin if units.RESOURCE[k] else 0.0
        if x0 < ox1 + m and ox0 - m < x1 and y0 < oy1 + m and oy0 - m < y1:
            return None
    return centre


def _unit_near(world, w, point, kind: int) -> int:
    d = np.linalg.norm(world.pos[w] - np.asarray(point, float), axis=1)
    ok = world.alive[w] & (world.kind[w] == kind) & (d <= units.RADIUS[kind])
    return int(np.argmin(np.where(ok, d, np.inf))) if ok.any() else -1


def buildable(world, w, shape, cam) -> np.ndarray:
    """The ``buildable`` layer: 1 on the pixels (world cells, ``shape`` (h, w) of the screen at camera
    ``cam``) inside the playable region and outside every footprint."""
    h, wd = shape
    px, py = camera.screen_to_world(np.arange(wd), np.arange(h), (wd, h), cam)
    x0, y0, x1, y1 = world.box
    out = ((py[:, None] >= y0) & (py[:, None] <= y1) & (px[None, :] >= x0) & (px[None, :] <= x1))
    for s in blockers(world, w):
        ox0, oy0, ox1, oy1 = footprint_box(int(world.kind[w, s]), world.pos[w, s])
        out &= ~((py[:, None] >= oy0) & (py[:, None] < oy1) & (px[None, :] >= ox0) & (px[None, :] < ox1))
    return out.astype(np.int32)


# -- the player ------------------------------------------------------------------------------
def food(world, w) -> tuple[int, int, int, int]:
    """(food used, food cap, army food, worker food) of world ``w``: the own units' supply and that of
    the units queued (SC2 reserves it when a unit is queued), the finished structures' supply (<= 200)."""
    own = world.alive[w] & (world.alliance[w] == units.SELF)
    k = world.kind[w]
    queued = world.queue[w][world.queue[w] >= 0]
    used = int(units.FOOD[k[own]].sum() + units.FOOD[queued].sum())
    cap = int(min(200, units.SUPPLY[k[own & (world.progress[w] >= 1)]].sum()))
    workers = int(units.FOOD[k[own & units.WORKER[k]]].sum())
    return used, cap, used - workers, workers


def can_pay(world, w, kind: int) -> bool:
    m, g = units.COST[kind]
    return world.minerals[w] >= m and world.vespene[w] >= g


def pay(world, w, kind: int) -> None:
    m, g = units.COST[kind]
    world.minerals[w] -= m
    world.vespene[w] -= g
    world.spent_minerals[w] += m
    world.spent_vespene[w] += g


def finished(world, w, kind: int) -> bool:
    """Whether world ``w`` has a finished structure of ``kind`` (a tech requirement)."""
    return bool((world.alive[w] & (world.kind[w] == kind) & (world.alliance[w] == units.SELF)
                 & (world.progress[w] >= 1)).any())


def idle_workers(world, w) -> np.ndarray:
    """Slots of world ``w``'s own workers without an order."""
    return np.flatnonzero(world.alive[w] & units.WORKER[world.kind[w]] & (world.alliance[w] == units.SELF)
                          & (world.okind[w, :, 0] == IDLE))


# -- orders ----------------------------------------------------------------------------------
def gather(world, w, workers, resource: int, queued: bool = False) -> None:
    """Order ``workers`` (slots) of world ``w`` to gather ``resource`` (a mineral field or a finished
    refinery); a worker carrying resources hands them in first."""
    for s in np.atleast_1d(workers):
        if not (queued and world.okind[w, s, 0] != IDLE):
            _replace(world, w, s)
        q = _free_slot(world, w, s)
        if q < 0:
            continue
        world.okind[w, s, q] = GATHER
        world.otgt[w, s, q] = resource
        world.otag[w, s, q] = world.tag[w, resource]
        if q == 0:
            world.phase[w, s] = TO_BASE if world.carry[w, s] else TO_RESOURCE


def return_cargo(world, w, workers) -> None:
    """Order the carrying ``workers`` of world ``w`` to hand their cargo in (then to go on gathering
    the resource they came from, if it is there)."""
    for s in np.atleast_1d(workers):
        if not world.carry[w, s]:
            continue
        last = world.otgt[w, s, 0] if world.okind[w, s, 0] in (GATHER, RETURN) else -1
        _replace(world, w, s)
        world.okind[w, s, 0] = RETURN
        world.otgt[w, s, 0] = max(last, 0)
        world.otag[w, s, 0] = world.tag[w, last] if last >= 0 else 0
        world.phase[w, s] = TO_BASE


def build(world, w, worker: int, kind: int, centre) -> None:
    """Order ``worker`` of world ``w`` to build ``kind`` at ``centre`` (a checked placement)."""
    _replace(world, w, worker)
    world.okind[w, worker, 0] = BUILD
    world.otgt[w, worker, 0] = kind
    world.opos[w, worker, 0] = centre
    world.phase[w, worker] = TO_SITE


def train(world, w, building: int, kind: int) -> bool:
    """Queue ``kind`` at ``building`` (paying for it); False when it cannot (queue full, no money or
    supply, or the building not finished)."""
    free = np.flatnonzero(world.queue[w, building] < 0)
    used, cap, _, _ = food(world, w)
    if (not free.size or world.progress[w, building] < 1 or not can_pay(world, w, kind)
            or used + units.FOOD[kind] > cap):
        return False
    pay(world, w, kind)
    world.queue[w, building, free[0]] = kind
    return True


def stop(world, w, mask) -> None:
    """Units of ``mask`` (bool over world ``w``'s slots) leave their economy orders for a new one: a
    resource they occupied is free again (a cargo stays carried)."""
    for s in np.flatnonzero(mask & np.isin(world.okind[w, :, 0], (GATHER, RETURN, BUILD))):
        _replace(world, w, s)


def _replace(world, w, s) -> None:
    """Drop worker ``s``'s orders (a resource it occupied is free again)."""
    world.occupant[w][world.occupant[w] == s] = -1
    world.okind[w, s] = IDLE
    world.atgt[w, s] = -1


def _free_slot(world, w, s) -> int:
    free = np.flatnonzero(world.okind[w, s] == IDLE)
    return int(free[0]) if free.size else -1


# -- the loop ----------------------------------------------------------------------------------
def busy(world, running) -> bool:
    """Whether anything of the economy changes with time in the ``running`` worlds."""
    r = running[:, None]
    return bool((world.alive & r & (world.queue[:, :, 0] >= 0)).any()
                or (world.alive & r & (world.progress < 1)).any())


def step(world, running) -> None:
    """One game loop of the economy in the ``running`` worlds."""
    _step(world.alive, world.kind, world.alliance, world.pos, world.hp, world.cd, world.tag, world.selected,
          world.groups, world.okind, world.opos, world.otgt, world.otag, world.atgt, world.carry, world.carry_gas,
          world.phase, world.timer, world.occupant, world.amount, world.progress, world.builder, world.queue,
          world.qprog, world.rally, world.rally_target, world.has_rally, world.spawned, world.minerals,
          world.vespene, world.collected_minerals, world.collected_vespene, world._next_tag,
          np.ascontiguousarray(running, dtype=np.bool_), np.asarray(world.box, np.float64), units.SPEED,
          units.RADIUS, units.HP_MAX, units.BUILD_LOOPS, units.STRUCTURE, units.FOOTPRINT, units.SELF,
          units.SCV, units.COMMAND_CENTER, units.MINERAL_FIELD, units.REFINERY, MINE_LOOPS, GAS_LOOPS,
          DROP_LOOPS, REACH, MINERALS_PER_TRIP, VESPENE_PER_TRIP)


@_jit
def _walk(pos, w, u, gx, gy, speed, r, box) -> float:
    """Move unit ``u`` of world ``w`` straight towards (gx, gy) at ``speed``; the distance left before."""
    dx, dy = gx - pos[w, u, 0], gy - pos[w, u, 1]
    d = np.sqrt(dx * dx + dy * dy)
    s = min(speed / max(d, 1e-12), 1.0)
    pos[w, u, 0] = min(max(pos[w, u, 0] + dx * s, box[0] + r), box[2] - r)
    pos[w, u, 1] = min(max(pos[w, u, 1] + dy * s, box[1] + r), box[3] - r)
    return d


@_jit
def _pop(okind, otgt, otag, w, u):
    q = okind.shape[2]
    for k in range(q - 1):
        okind[w, u, k] = okind[w, u, k + 1]
        otgt[w, u, k] = otgt[w, u, k + 1]
        otag[w, u, k] = otag[w, u, k + 1]
    okind[w, u, q - 1] = IDLE


@_jit
def _nearest_base(alive, kind, alliance, pos, progress, w, x, y, cc_kind, self_id) -> int:
    best, out = np.inf, -1
    for b in range(alive.shape[1]):
        if alive[w, b] and kind[w, b] == cc_kind and alliance[w, b] == self_id and progress[w, b] >= 1:
            dx, dy = pos[w, b, 0] - x, pos[w, b, 1] - y
            d = dx * dx + dy * dy
            if d < best:
                best, out = d, b
    return out


@_jit
def _nearest_resource(alive, kind, amount, pos, w, x, y, res_kind, within) -> int:
    best, out = within * within, -1
    for b in range(alive.shape[1]):
        if alive[w, b] and kind[w, b] == res_kind and amount[w, b] > 0:
            dx, dy = pos[w, b, 0] - x, pos[w, b, 1] - y
            d = dx * dx + dy * dy
            if d < best:
                best, out = d, b
    return out


@_jit
def _free_field(alive, kind, amount, pos, occupant, okind, otgt, w, res, field_kind, within) -> int:
    """The nearest field of ``field_kind`` within ``within`` of field ``res`` that nobody mines and fewer
    than two workers head for, or -1."""
    best, out = within * within, -1
    for b in range(alive.shape[1]):
        if b == res or not alive[w, b] or kind[w, b] != field_kind or amount[w, b] <= 0 or occupant[w, b] >= 0:
            continue
        heading = 0
        for s in range(alive.shape[1]):
            if alive[w, s] and okind[w, s, 0] == GATHER and otgt[w, s, 0] == b:
                heading += 1
        if heading >= 2:
            continue
        dx, dy = pos[w, b, 0] - pos[w, res, 0], pos[w, b, 1] - pos[w, res, 1]
        d = dx * dx + dy * dy
        if d < best:
            best, out = d, b
    return out


@_jit
def _step(alive, kind, alliance, pos, hp, cd, tag, selected, groups, okind, opos, otgt, otag, atgt, carry,
          carry_gas, phase, timer, occupant, amount, progress, builder, queue, qprog, rally, rally_target,
          has_rally, spawned, minerals, vespene, collected_minerals, collected_vespene, next_tag, running, box,
          speed_t, radius_t, hp_t, build_t, structure_t, footprint_t, self_id, scv, cc_kind, mineral_kind,
          refinery_kind, mine_loops, gas_loops, drop_loops, reach, minerals_per_trip, vespene_per_trip):
    n, u_n = alive.shape
    for w in range(n):
        if not running[w]:
            continue
        for u in range(u_n):
            spawned[w, u] = False
        for u in range(u_n):  # 1. workers
            if not alive[w, u] or kind[w, u] != scv:
                continue
            order = okind[w, u, 0]
            k, r_w = kind[w, u], radius_t[kind[w, u]]
            if order == GATHER or order == RETURN:
                res = otgt[w, u, 0]
                res_ok = alive[w, res] and tag[w, res] == otag[w, u, 0]
                ph = phase[w, u]
                if ph == TO_RESOURCE or ph == WAITING:
                    if not res_ok:
                        if carry[w, u] > 0:
                            phase[w, u] = TO_BASE
                        else:
                            _pop(okind, otgt, otag, w, u)
                        continue
                    if ph == TO_RESOURCE:
                        _walk(pos, w, u, pos[w, res, 0], pos[w, res, 1], speed_t[k], r_w, box)
                        dx, dy = pos[w, res, 0] - pos[w, u, 0], pos[w, res, 1] - pos[w, u, 1]
                        if np.sqrt(dx * dx + dy * dy) - radius_t[kind[w, res]] - r_w <= reach:
                            phase[w, u] = WAITING
                            if occupant[w, res] >= 0 and kind[w, res] == mineral_kind:
                                # SC2's workers move on to a free field nearby rather than wait
                                other = _free_field(alive, kind, amount, pos, occupant, okind, otgt, w, res,
                                                    mineral_kind, 6.0)
                                if other >= 0:
                                    otgt[w, u, 0], otag[w, u, 0] = other, tag[w, other]
                                    phase[w, u] = TO_RESOURCE
                                    continue
                    if phase[w, u] == WAITING and occupant[w, res] < 0 and \
                            (kind[w, res] != refinery_kind or progress[w, res] >= 1):
                        occupant[w, res] = u
                        phase[w, u] = MINING
                        timer[w, u] = gas_loops if kind[w, res] == refinery_kind else mine_loops
                elif ph == MINING:
                    timer[w, u] -= 1.0
                    if timer[w, u] <= 0:
                        occupant[w, res] = -1
                        gas = kind[w, res] == refinery_kind
                        take = min(vespene_per_trip if gas else minerals_per_trip, amount[w, res])
                        carry[w, u], carry_gas[w, u] = take, gas
                        amount[w, res] -= take
                        if amount[w, res] <= 0 and kind[w, res] == mineral_kind:
                            alive[w, res] = False  # a mined-out mineral field is gone
                        phase[w, u] = TO_BASE
                elif ph == TO_BASE:
                    base = _nearest_base(alive, kind, alliance, pos, progress, w, pos[w, u, 0], pos[w, u, 1],
                                         cc_kind, self_id)
                    if base < 0:
                        _pop(okind, otgt, otag, w, u)
                        continue
                    _walk(pos, w, u, pos[w, base, 0], pos[w, base, 1], speed_t[k], r_w, box)
                    dx, dy = pos[w, base, 0] - pos[w, u, 0], pos[w, base, 1] - pos[w, u, 1]
                    if np.sqrt(dx * dx + dy * dy) - radius_t[cc_kind] - r_w <= reach:
                        phase[w, u] = DROPPING
                        timer[w, u] = drop_loops
                elif ph == DROPPING:
                    timer[w, u] -= 1.0
                    if timer[w, u] <= 0:
                        if carry_gas[w, u]:
                            vespene[w] += carry[w, u]
                            collected_vespene[w] += carry[w, u]
                        else:
                            minerals[w] += carry[w, u]
                            collected_minerals[w] += carry[w, u]
                        carry[w, u] = 0
                        if not res_ok and kind[w, res] == mineral_kind:  # the next field of the line
                            nxt = _nearest_resource(alive, kind, amount, pos, w, pos[w, res, 0], pos[w, res, 1],
                                                    mineral_kind, 8.0)
                            if nxt >= 0:
                                otgt[w, u, 0], otag[w, u, 0], res_ok = nxt, tag[w, nxt], True
                        if res_ok:
                            okind[w, u, 0] = GATHER
                            phase[w, u] = TO_RESOURCE
                        else:
                            _pop(okind, otgt, otag, w, u)
            elif order == BUILD and phase[w, u] == TO_SITE:
                b_kind = otgt[w, u, 0]
                gx, gy = opos[w, u, 0, 0], opos[w, u, 0, 1]
                d = _walk(pos, w, u, gx, gy, speed_t[k], r_w, box)
                half = 0.5 * max(footprint_t[b_kind, 0], footprint_t[b_kind, 1])
                if d - speed_t[k] <= half + r_w:
                    phase[w, u] = CONSTRUCTING  # the placement and payment happen in python (place_arrived)
        # 2. construction
        for b in range(u_n):
            if alive[w, b] and structure_t[kind[w, b]] and progress[w, b] < 1:
                s = builder[w, b]
                if s >= 0 and alive[w, s] and okind[w, s, 0] == BUILD:
                    progress[w, b] = progress[w, b] + 1.0 / build_t[kind[w, b]]
                    if progress[w, b] >= 1.0 - 1e-9:  # the sum of build_t steps of 1 / build_t
                        progress[w, b] = 1.0
                    hp[w, b] = max(hp[w, b], progress[w, b] * hp_t[kind[w, b]])
                    if progress[w, b] >= 1:
                        builder[w, b] = -1
                        _pop(okind, otgt, otag, w, s)
        # 3. production
        for b in range(u_n):
            if not alive[w, b] or queue[w, b, 0] < 0 or progress[w, b] < 1:
                continue
            made = queue[w, b, 0]
            qprog[w, b] += 1.0
            if qprog[w, b] < build_t[made]:
                continue
            slot = -1
            for s in range(u_n):
                if not alive[w, s]:
                    slot = s
                    break
            if slot < 0:
                continue  # no free unit slot: it waits, finished
            qprog[w, b] = 0.0
            for q in range(queue.shape[2] - 1):
                queue[w, b, q] = queue[w, b, q + 1]
            queue[w, b, queue.shape[2] - 1] = -1
            r = radius_t[kind[w, b]] + radius_t[made] + 0.1
            alive[w, slot], kind[w, slot], alliance[w, slot] = True, made, alliance[w, b]
            pos[w, slot, 0] = min(max(pos[w, b, 0], box[0] + radius_t[made]), box[2] - radius_t[made])
            pos[w, slot, 1] = min(max(pos[w, b, 1] - r, box[1] + radius_t[made]), box[3] - radius_t[made])
            hp[w, slot], cd[w, slot], tag[w, slot] = hp_t[made], 0.0, next_tag[w]
            next_tag[w] += 1
            selected[w, slot] = False
            for g in range(groups.shape[1]):
                groups[w, g, slot] = False
            for q in range(okind.shape[2]):
                okind[w, slot, q] = IDLE
            atgt[w, slot] = -1
            carry[w, slot], phase[w, slot], progress[w, slot], builder[w, slot] = 0, 0, 1.0, -1
            for q in range(queue.shape[2]):
                queue[w, slot, q] = -1
            qprog[w, slot], has_rally[w, slot], rally_target[w, slot] = 0.0, False, -1
            spawned[w, slot] = True
            t = rally_target[w, b]
            if made == scv and t >= 0 and alive[w, t]:
                okind[w, slot, 0], otgt[w, slot, 0], otag[w, slot, 0] = GATHER, t, tag[w, t]
                phase[w, slot] = TO_RESOURCE
            elif has_rally[w, b]:
                okind[w, slot, 0] = MOVE
                opos[w, slot, 0, 0], opos[w, slot, 0, 1] = rally[w, b, 0], rally[w, b, 1]


def place_arrived(world, running) -> None:
    """Workers that reached their site (phase CONSTRUCTING, no structure yet): the structure appears
    where its footprint is still free and the player can pay; otherwise the order ends."""
    order = world.okind[:, :, 0]
    arrived = world.alive & running[:, None] & (order == BUILD) & (world.phase == CONSTRUCTING)
    if not arrived.any():
        return
    for w, s in zip(*np.nonzero(arrived)):
        if (world.builder[w] == s).any():
            continue  # already building
        kind = int(world.otgt[w, s, 0])
        centre = tuple(world.opos[w, s, 0])
        ok = placement(world, w, kind, centre) is not None and can_pay(world, w, kind)
        if kind == units.BARRACKS:
            ok = ok and finished(world, w, units.SUPPLY_DEPOT)
        if not ok:
            world.okind[w, s, :-1] = world.okind[w, s, 1:]
            world.okind[w, s, -1] = IDLE
            continue
        pay(world, w, kind)
        b = world.add_unit(w, kind, units.SELF, *centre, hp=0.1 * units.HP_MAX[kind])
        world.progress[w, b] = 0.0
        world.builder[w, b] = s
        if kind == units.REFINERY:
            geyser = _unit_near(world, w, centre, units.VESPENE_GEYSER)
            world.amount[w, b] = world.amount[w, geyser] if geyser >= 0 else GEYSER_AMOUNT
