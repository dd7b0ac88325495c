"""pysc2 FunctionCalls on one world of the batched core: validation (as pysc2 does it) and effect.

Validation follows ``pysc2.lib.features.Features.transform_action`` message for message (invalid
id, not available, wrong number of arguments or values, out of range). One difference: pysc2's
range check ``not np.all(0 <= a) and np.all(a < s)`` only catches negative values (a known slip);
here any value outside ``[0, size)`` raises its ValueError, so nothing out of range reaches the
world. A call is validated completely before anything changes.

Selection rules (SC2 behaviour, simplified where noted in docs/engine.md): the beacon, the shards and
resources cannot be selected; a click or box that finds no unit leaves the selection as it is; a box
holding units and structures selects the units; select_army selects the army (no workers);
``move_camera`` moves the camera where the map leaves it free. Availability follows the selection as
the game's command card does: a worker gathers, returns its cargo and builds the structures the map's
card offers, when the player can pay and the requirement stands (a Barracks needs a finished Supply
Depot); a finished Command Center trains SCVs (money, supply, a free queue slot) and rallies workers;
a finished Barracks trains Marines.
"""

from __future__ import annotations

import numpy as np
from pysc2.lib import actions as sc_actions

from sc2hrl.engine import camera, economy, fog, units
from sc2hrl.engine import functions as fn
from sc2hrl.engine.functions import ALWAYS, SELECT_ARMY, SELECT_UNIT, UNIT_COMMANDS
from sc2hrl.engine.units import ATTACK_MOVE, ATTACK_UNIT, HOLD, IDLE, MOVE, PATROL

FUNCTIONS = sc_actions.FUNCTIONS
_POINT_ORDERS = {fn.ATTACK_SCREEN: ATTACK_MOVE, fn.ATTACK_MINIMAP: ATTACK_MOVE, fn.MOVE_SCREEN: MOVE,
                 fn.MOVE_MINIMAP: MOVE, fn.PATROL_SCREEN: PATROL, fn.PATROL_MINIMAP: PATROL,
                 fn.SMART_SCREEN: MOVE, fn.SMART_MINIMAP: MOVE}
_SCREEN_ORDERS = (fn.ATTACK_SCREEN, fn.MOVE_SCREEN, fn.PATROL_SCREEN, fn.SMART_SCREEN)
BUILDS = {fn.BUILD_COMMAND_CENTER_SCREEN: units.COMMAND_CENTER, fn.BUILD_SUPPLY_DEPOT_SCREEN: units.SUPPLY_DEPOT,
          fn.BUILD_BARRACKS_SCREEN: units.BARRACKS, fn.BUILD_REFINERY_SCREEN: units.REFINERY}
TRAINS = {fn.TRAIN_SCV_QUICK: (units.COMMAND_CENTER, units.SCV), fn.TRAIN_MARINE_QUICK: (units.BARRACKS, units.MARINE)}
REQUIRES = {units.BARRACKS: units.SUPPLY_DEPOT}  # the tech tree as far as the minigames reach


def available_actions(world, w=0):
    """Function ids available in world ``w`` (FACTS section 3 and 7), sorted."""
    avail = list(ALWAYS)  # move_camera among them: the game lists it with a locked camera too
    sel = world.selected[w] & world.alive[w]
    if sel.sum() > 1:
        avail.append(SELECT_UNIT)
    if world.own_army()[w].any():
        avail.append(SELECT_ARMY)
    if world.map.economy and len(economy.idle_workers(world, w)):
        avail.append(fn.SELECT_IDLE_WORKER)
    if (sel & world.own_mobile()[w]).any():
        avail.extend(UNIT_COMMANDS)
    if world.map.economy:
        avail.extend(_economy_actions(world, w, sel))
    return sorted(set(avail))


def _economy_actions(world, w, sel) -> list[int]:
    kinds = world.kind[w]
    own = sel & (world.alliance[w] == units.SELF)
    out = []
    workers = own & units.WORKER[kinds]
    if workers.any():
        out.append(fn.HARVEST_GATHER_SCREEN)
        if (world.carry[w] > 0)[workers].any():
            out.append(fn.HARVEST_RETURN_QUICK)
        for func, kind in BUILDS.items():
            need = REQUIRES.get(kind)
            if kind in world.map.builds and economy.can_pay(world, w, kind) and \
                    (need is None or economy.finished(world, w, need)):
                out.append(func)
    used, cap, _, _ = economy.food(world, w)
    for func, (building, kind) in TRAINS.items():
        ready = own & (kinds == building) & (world.progress[w] >= 1) & (world.queue[w, :, -1] < 0)
        if ready.any() and economy.can_pay(world, w, kind) and used + units.FOOD[kind] <= cap:
            out.append(func)
    if (own & (kinds == units.COMMAND_CENTER) & (world.progress[w] >= 1)).any():
        out.append(fn.RALLY_WORKERS_SCREEN)
    return out


def validate(func_call, available, aif):
    """Raise pysc2's ValueError if ``func_call`` is invalid; return (func, int argument lists)."""
    func_id = func_call.function
    try:
        func = FUNCTIONS[func_id]
        if func.id != func_id or int(func_id) < 0:
            raise KeyError(func_id)
    except (KeyError, IndexError, TypeError):
        raise ValueError(f"Invalid function id: {func_id}.") from None
    if func_id not in available:
        raise ValueError(f"Function {func_id}/{func.name} is currently not available")
    if len(func_call.arguments) != len(func.args):
        raise ValueError(
            f"Wrong number of arguments for function: {func}, got: {func_call.arguments}")
    args = []
    for t, arg in zip(func.args, func_call.arguments):
        if t.name in ("screen", "screen2"):
            sizes = aif.action_dimensions.screen
        elif t.name == "minimap":
            sizes = aif.action_dimensions.minimap
        else:
            sizes = t.sizes
        try:
            values = [int(np.floor(a)) for a in arg]
        except (TypeError, ValueError):
            raise ValueError(
                f"Wrong number of values for argument of {func}, got: {func_call.arguments}") from None
        if len(sizes) != len(values):
            raise ValueError(
                f"Wrong number of values for argument of {func}, got: {func_call.arguments}")
        if not all(0 <= a < s for s, a in zip(sizes, values)):
            raise ValueError(f"Argument is out of range for {func}, got: {func_call.arguments}")
        args.append(values)
    return func, args


def screen_point(world, w, xy, s):
    """The world point at the centre of screen pixel ``xy`` of world ``w`` (its camera)."""
    return camera.screen_to_world(*xy, s, world.camera[w])


def apply(world, w, func_id, args, screen_size, minimap_size):
    """Carry out a validated call on world ``w`` (sizes: int or (width, height))."""
    s, m = screen_size, minimap_size
    if func_id == fn.NO_OP:
        return
    if func_id == fn.MOVE_CAMERA:
        if not world.map.camera_locked:
            point = camera.minimap_to_world(*args[0], m)
            world.camera[w] = camera.clamp_camera(point, world.box)
            world.observe_fog(np.arange(world.n_worlds) == w)
        return
    if func_id == fn.SELECT_POINT:
        _select_point(world, w, args[0][0], screen_point(world, w, args[1], s), s)
    elif func_id == fn.SELECT_RECT:
        _select_rect(world, w, args[0][0], args[1], args[2], s)
    elif func_id == fn.SELECT_CONTROL_GROUP:
        _control_group(world, w, args[0][0], args[1][0])
    elif func_id == SELECT_UNIT:
        _select_unit(world, w, args[0][0], args[1][0])
    elif func_id == SELECT_ARMY:
        world.selected[w] = world.own_army()[w]  # "add" ends up the same: all of the army
    elif func_id == fn.SELECT_IDLE_WORKER:
        _select_idle_worker(world, w, args[0][0])
    elif func_id in BUILDS:
        _build(world, w, BUILDS[func_id], screen_point(world, w, args[1], s))
    elif func_id in TRAINS:
        _train(world, w, *TRAINS[func_id])
    elif func_id == fn.HARVEST_GATHER_SCREEN:
        _gather(world, w, screen_point(world, w, args[1], s), s, bool(args[0][0]))
    elif func_id == fn.HARVEST_RETURN_QUICK:
        economy.return_cargo(world, w, np.flatnonzero(_selected_workers(world, w)))
    elif func_id == fn.RALLY_WORKERS_SCREEN:
        _rally(world, w, screen_point(world, w, args[1], s), s)
    else:
        _command(world, w, func_id, args, s, m)


def unit_at(world, w, point, s, own_only=False):
    """The unit under a click at world ``point`` (one a fogged cell hides is not found)."""
    t = world.unit_at(w, point, own_only=own_only, tolerance=camera.click_tolerance(s))
    return t if t < 0 or fog.seen(world, w, [t])[0] else -1


def _selected_workers(world, w):
    return world.selected[w] & world.alive[w] & units.WORKER[world.kind[w]] & (world.alliance[w] == units.SELF)


def _resource_at(world, w, point, s) -> int:
    """A mineral field, or a finished own refinery, under a click at ``point`` (-1: none)."""
    d = np.linalg.norm(world.pos[w] - np.asarray(point, float), axis=1)
    k = world.kind[w]
    ok = world.alive[w] & ((k == units.MINERAL_FIELD) | ((k == units.REFINERY) & (world.alliance[w] == units.SELF)))
    ok &= d <= units.RADIUS[k] + camera.click_tolerance(s)
    return int(np.argmin(np.where(ok, d, np.inf))) if ok.any() else -1


def _gather(world, w, point, s, queued):
    workers = np.flatnonzero(_selected_workers(world, w))
    resource = _resource_at(world, w, point, s)
    if resource >= 0 and len(workers):
        economy.gather(world, w, workers, resource, queued)


def _build(world, w, kind, point):
    """One selected worker (the nearest to the site) is ordered to build; an invalid placement or a
    structure the player cannot pay for is refused (the game's error), nothing changes."""
    workers = np.flatnonzero(_selected_workers(world, w))
    centre = economy.placement(world, w, kind, point)
    if not len(workers) or centre is None or not economy.can_pay(world, w, kind):
        return
    d = np.linalg.norm(world.pos[w, workers] - np.asarray(centre), axis=1)
    economy.build(world, w, int(workers[np.argmin(d)]), kind, centre)


def _train(world, w, building, kind):
    """The selected finished building of ``building``'s kind with the shortest queue trains ``kind``."""
    own = world.selected[w] & world.alive[w] & (world.kind[w] == building) & (world.progress[w] >= 1)
    slots = np.flatnonzero(own)
    if len(slots):
        filled = (world.queue[w, slots] >= 0).sum(axis=1)
        economy.train(world, w, int(slots[np.argmin(filled)]), kind)


def _rally(world, w, point, s):
    ccs = world.selected[w] & world.alive[w] & (world.kind[w] == units.COMMAND_CENTER)
    resource = _resource_at(world, w, point, s)
    world.rally[w, ccs] = point
    world.has_rally[w, ccs] = True
    world.rally_target[w, ccs] = resource


def _select_idle_worker(world, w, mode):
    """select_worker: 0 one idle worker alone, 1 add one, 2 all idle workers alone, 3 add all."""
    idle = economy.idle_workers(world, w)
    if not len(idle):
        return
    sel = world.selected[w]
    if mode in (0, 2):
        sel[:] = False
    chosen = idle if mode in (2, 3) else idle[:1]
    if mode == 1:  # one more: the first idle worker not selected yet
        rest = idle[~sel[idle]]
        chosen = rest[:1] if len(rest) else idle[:1]
    sel[chosen] = True


def _command(world, w, func_id, args, s, m):
    queued = bool(args[0][0])
    sel = world.selected[w] & world.own_mobile()[w]
    if func_id == fn.HOLD_QUICK:
        return world.issue(w, sel, HOLD, queued=queued)
    if func_id == fn.STOP_QUICK:
        economy.stop(world, w, sel)
        return world.issue(w, sel, IDLE)
    screen = func_id in _SCREEN_ORDERS
    point = screen_point(world, w, args[1], s) if screen else camera.minimap_to_world(*args[1], m)
    kind = _POINT_ORDERS[func_id]
    if screen and func_id == fn.SMART_SCREEN and world.map.economy:
        workers = sel & units.WORKER[world.kind[w]]
        resource = _resource_at(world, w, point, s)
        if workers.any() and resource >= 0:  # a right-click of workers on a resource: gather it
            economy.gather(world, w, np.flatnonzero(workers), resource, queued)
            sel = sel & ~workers
            if not sel.any():
                return
    if screen and func_id in (fn.ATTACK_SCREEN, fn.SMART_SCREEN):
        t = unit_at(world, w, point, s)
        attackable = t >= 0 and units.COMBATANT[world.kind[w, t]]
        if attackable and (func_id == fn.ATTACK_SCREEN or world.alliance[w, t] == units.ENEMY):
            sel = sel.copy()
            sel[t] = False  # a unit does not attack itself
            economy.stop(world, w, sel)
            return world.issue(w, sel, ATTACK_UNIT, point, target=t, queued=queued)
    if not queued:
        economy.stop(world, w, sel)
    world.issue(w, sel, kind, point, queued=queued)


def _select_point(world, w, act, point, s):
    t = unit_at(world, w, point, s)
    if t < 0:
        return
    sel = world.selected[w]
    if world.alliance[w, t] != units.SELF:  # an enemy: select it alone, whatever the mode
        sel[:] = False
        sel[t] = True
        return
    sel &= world.alliance[w] == units.SELF  # own units never share a selection with enemies
    same = world.alive[w] & (world.kind[w] == world.kind[w, t]) & (world.alliance[w] == units.SELF)
    if act == 0:
        sel[:] = False
        sel[t] = True
    elif act == 1:
        sel[t] = not sel[t]
    elif act == 2:
        sel[:] = same
    else:
        sel |= same


def _select_rect(world, w, add, p0, p1, s):
    cam = world.camera[w]
    x0, y0 = camera.screen_to_world(min(p0[0], p1[0]) - 0.5, max(p0[1], p1[1]) + 0.5, s, cam)
    x1, y1 = camera.screen_to_world(max(p0[0], p1[0]) + 0.5, min(p0[1], p1[1]) - 0.5, s, cam)
    pos, r = world.pos[w], units.RADIUS[world.kind[w]]
    inside = ((pos[:, 0] + r >= x0) & (pos[:, 0] - r <= x1) & (pos[:, 1] + r >= y0)
              & (pos[:, 1] - r <= y1) & world.alive[w] & (world.alliance[w] == units.SELF))
    mobile = inside & (units.SPEED[world.kind[w]] > 0)
    if mobile.any():  # a box of units and structures selects the units
        inside = mobile
    if not inside.any():
        return
    if add and (world.alliance[w][world.selected[w]] == units.SELF).all():
        world.selected[w] |= inside
    else:
        world.selected[w] = inside


def _control_group(world, w, act, gid):
    g, sel = world.groups[w], world.selected[w]
    own_sel = sel & (world.alliance[w] == units.SELF)
    if act == 0:  # recall
        if g[gid].any():
            sel[:] = g[gid] & world.alive[w]
        return
    if act in (3, 4):  # steal from the other groups
        g[:, own_sel] = False
    if act in (1, 3):
        g[gid] = own_sel
    else:
        g[gid] |= own_sel


def _select_unit(world, w, act, index):
    slots = np.nonzero(world.selected[w] & world.alive[w])[0]
    if index >= len(slots):
        return
    t = slots[index]
    sel = world.selected[w]
    same = sel & (world.kind[w] == world.kind[w, t])
    if act == 0:
        sel[:] = False
        sel[t] = True
    elif act == 1:
        sel[t] = False
    elif act == 2:
        sel &= same
    else:
        sel &= ~same
