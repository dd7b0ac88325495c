"""pysc2 FunctionCalls on one world of the batched core: validation (as pysc2 does it) and effect.

Validation follows ``pysc2.lib.features.Features.transform_action`` message for message (invalid
id, not available, wrong number of arguments or values, out of range). One difference: pysc2's
range check ``not np.all(0 <= a) and np.all(a < s)`` only catches negative values (a known slip);
here any value outside ``[0, size)`` raises its ValueError, so nothing out of range reaches the
world. A call is validated completely before anything changes.

Selection rules (SC2 behaviour, simplified where noted in docs/engine.md): the beacon and the
shards cannot be selected; a click or box that finds no unit leaves the selection as it is; the
camera is locked by the map scripts, so ``move_camera`` changes nothing.
"""

from __future__ import annotations

import numpy as np
from pysc2.lib import actions as sc_actions

from sc2hrl.engine import camera, units
from sc2hrl.engine import functions as fn
from sc2hrl.engine.functions import ALWAYS, SELECT_ARMY, SELECT_UNIT, UNIT_COMMANDS
from sc2hrl.engine.units import ATTACK_MOVE, ATTACK_UNIT, HOLD, IDLE, MOVE, PATROL

FUNCTIONS = sc_actions.FUNCTIONS
_POINT_ORDERS = {fn.ATTACK_SCREEN: ATTACK_MOVE, fn.ATTACK_MINIMAP: ATTACK_MOVE, fn.MOVE_SCREEN: MOVE,
                 fn.MOVE_MINIMAP: MOVE, fn.PATROL_SCREEN: PATROL, fn.PATROL_MINIMAP: PATROL,
                 fn.SMART_SCREEN: MOVE, fn.SMART_MINIMAP: MOVE}
_SCREEN_ORDERS = (fn.ATTACK_SCREEN, fn.MOVE_SCREEN, fn.PATROL_SCREEN, fn.SMART_SCREEN)


def available_actions(world, w=0):
    """Function ids available in world ``w`` (FACTS section 3), sorted."""
    avail = list(ALWAYS)
    sel = world.selected[w] & world.alive[w]
    if sel.sum() > 1:
        avail.append(SELECT_UNIT)
    army = world.own_army()[w]
    if army.any():
        avail.append(SELECT_ARMY)
    if (sel & army).any():
        avail.extend(UNIT_COMMANDS)
    return sorted(avail)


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


def apply(world, w, func_id, args, screen_size, minimap_size):
    """Carry out a validated call on world ``w`` (sizes: int or (width, height))."""
    s, m = screen_size, minimap_size
    if func_id in (fn.NO_OP, fn.MOVE_CAMERA):
        return
    if func_id == fn.SELECT_POINT:
        _select_point(world, w, args[0][0], camera.screen_to_world(*args[1], s), s)
    elif func_id == fn.SELECT_RECT:
        _select_rect(world, w, args[0][0], args[1], args[2], s)
    elif func_id == fn.SELECT_CONTROL_GROUP:
        _control_group(world, w, args[0][0], args[1][0])
    elif func_id == SELECT_UNIT:
        _select_unit(world, w, args[0][0], args[1][0])
    elif func_id == SELECT_ARMY:
        world.selected[w] = world.own_army()[w]  # "add" ends up the same: all of the army
    else:
        _command(world, w, func_id, args, s, m)


def _command(world, w, func_id, args, s, m):
    queued = bool(args[0][0])
    sel = world.selected[w] & world.own_army()[w]
    if func_id == fn.HOLD_QUICK:
        return world.issue(w, sel, HOLD, queued=queued)
    if func_id == fn.STOP_QUICK:
        return world.issue(w, sel, IDLE)
    screen = func_id in _SCREEN_ORDERS
    point = camera.screen_to_world(*args[1], s) if screen else camera.minimap_to_world(*args[1], m)
    kind = _POINT_ORDERS[func_id]
    if screen and func_id in (fn.ATTACK_SCREEN, fn.SMART_SCREEN):
        t = world.unit_at(w, point, tolerance=camera.click_tolerance(s))
        attackable = t >= 0 and units.COMBATANT[world.kind[w, t]]
        if attackable and (func_id == fn.ATTACK_SCREEN or world.alliance[w, t] == units.ENEMY):
            sel = sel.copy()
            sel[t] = False  # a unit does not attack itself
            return world.issue(w, sel, ATTACK_UNIT, point, target=t, queued=queued)
    world.issue(w, sel, kind, point, queued=queued)


def _select_point(world, w, act, point, s):
    t = world.unit_at(w, point, tolerance=camera.click_tolerance(s))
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
    x0, y0 = camera.screen_to_world(min(p0[0], p1[0]) - 0.5, max(p0[1], p1[1]) + 0.5, s)
    x1, y1 = camera.screen_to_world(max(p0[0], p1[0]) + 0.5, min(p0[1], p1[1]) - 0.5, s)
    pos, r = world.pos[w], units.RADIUS[world.kind[w]]
    inside = ((pos[:, 0] + r >= x0) & (pos[:, 0] - r <= x1) & (pos[:, 1] + r >= y0)
              & (pos[:, 1] - r <= y1) & world.alive[w] & (world.alliance[w] == units.SELF))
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
