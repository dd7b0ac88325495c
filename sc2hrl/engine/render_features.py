"""Feature layers of the batched world: units drawn as discs of their radius.

A unit covers every pixel whose centre lies inside its disc, and always the pixel holding its
centre. Neutral units (resources, beacon, shards) are drawn first, then structures, so units lie on
top. The screen shows each world through its own camera; on maps with fog of war the units of other
players are drawn only on visible cells, and ``visibility_map`` is the world's fog.
"""

from __future__ import annotations

import functools

import numpy as np

from sc2hrl.engine import camera, economy, fog, units

DRAW_ORDER = (units.MINERAL_FIELD, units.VESPENE_GEYSER, units.BEACON, units.SHARD, units.COMMAND_CENTER,
              units.SUPPLY_DEPOT, units.BARRACKS, units.REFINERY, units.ZERGLING, units.BANELING, units.ROACH,
              units.SCV, units.MARINE)
_RANK = np.zeros(len(units.UNITS), dtype=np.int64)
_RANK[list(DRAW_ORDER)] = np.arange(len(DRAW_ORDER))
_OWNER = np.zeros(5, dtype=np.int32)
for _rel, _owner in units.OWNER.items():
    _OWNER[_rel] = _owner


@functools.lru_cache(maxsize=64)
def _stencil(r_px):
    """Pixel offsets (dx, dy) of a square stencil around a unit, their centres, the centre pixel."""
    k = int(np.ceil(r_px)) + 1
    dy, dx = np.mgrid[-k:k + 1, -k:k + 1]
    dx, dy = dx.ravel(), dy.ravel()
    return dx, dy, dx + 0.5, dy + 0.5, (dx == 0) & (dy == 0), k


def _cover(x, y, kind, size, minimap, cam=camera.CAMERA_CENTER):
    """Pixels covered by units at world (x, y) of ``kind`` (1-D arrays, already in draw order), seen by
    the screen's camera at ``cam`` (a pair of numbers or of arrays, one per unit).

    Returns (index into the units, py, px) of every covered pixel.
    """
    sw, sh = camera.wh(size)
    if minimap:
        cx, cy = camera.world_to_minimap(x, y, size)
        sx, sy = sw / camera.MAP_SIZE, sh / camera.MAP_SIZE
    else:
        cx, cy = camera.world_to_screen(x, y, size, cam)
        sx, sy = sw / camera.CAMERA_WIDTH, sh / camera.CAMERA_WIDTH
    r = units.RADIUS[kind]
    rx, ry = r * sx, r * sy  # an ellipse if the layer is stretched
    # One stencil per radius: a command centre's 19 x 19 stencil would otherwise test every SCV.
    radii, group = np.unique(r, return_inverse=True)
    if len(radii) == 1:
        return _cover_group(np.arange(len(kind)), cx, cy, rx, ry, radii[0] * max(sx, sy), sw, sh)
    parts = [_cover_group(np.flatnonzero(group == g), cx, cy, rx, ry, radii[g] * max(sx, sy), sw, sh)
             for g in range(len(radii))]
    j, py, px = (np.concatenate(a) for a in zip(*parts))
    order = np.argsort(j, kind="stable")  # back to draw order; each unit's pixels keep their order
    return j[order], py[order], px[order]


def _cover_group(idx, cx, cy, rx, ry, r_px, sw, sh):
    """:func:`_cover` for the units ``idx`` of one radius (``r_px`` pixels)."""
    cx, cy, rx, ry = cx[idx], cy[idx], rx[idx], ry[idx]
    dx, dy, hx, hy, centre, k = _stencil(round(float(r_px), 6))
    bx, by = np.floor(cx), np.floor(cy)
    fx = ((bx - cx)[:, None] + hx[None, :]) / rx[:, None]
    fy = ((by - cy)[:, None] + hy[None, :]) / ry[:, None]
    inside = fx * fx + fy * fy <= 1.0
    inside |= centre[None, :]
    px = bx.astype(np.int64)[:, None] + dx[None, :]
    py = by.astype(np.int64)[:, None] + dy[None, :]
    if bx.min() < k or by.min() < k or bx.max() + k >= sw or by.max() + k >= sh:
        inside &= (px >= 0) & (px < sw) & (py >= 0) & (py < sh)
    n = inside.sum(axis=1)
    return np.repeat(idx, n), py[inside], px[inside]


def rasterize(world, size, worlds=None, minimap=False):
    """Pixels covered by the alive units: arrays (w, u, py, px), in draw order.

    Screen layers use pysc2's camera; ``minimap=True`` maps the whole 64 x 64 map instead.
    ``worlds`` (bool (n_worlds,)) restricts the worlds drawn.
    """
    alive = world.alive if worlds is None else world.alive & worlds[:, None]
    if world.map.fog:
        alive = alive & fog.seen_all(world)
    wi, ui = np.nonzero(alive)
    if wi.size == 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e, e, e
    kind = world.kind[wi, ui]
    order = np.argsort(_RANK[kind], kind="stable")
    wi, ui, kind = wi[order], ui[order], kind[order]
    cam = (world.camera[wi, 0], world.camera[wi, 1])
    j, py, px = _cover(world.pos[wi, ui, 0], world.pos[wi, ui, 1], kind, size, minimap, cam)
    return wi[j], ui[j], py, px


def rasterize_world(world, w, size, minimap=False):
    """Like :func:`rasterize` for the one world ``w``: arrays (u, py, px)."""
    ui = np.nonzero(world.alive[w])[0]
    ui = ui[fog.seen(world, w, ui)]
    if ui.size == 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e, e
    kind = world.kind[w, ui]
    order = np.argsort(_RANK[kind], kind="stable")
    ui, kind = ui[order], kind[order]
    j, py, px = _cover(world.pos[w, ui, 0], world.pos[w, ui, 1], kind, size, minimap, world.camera[w])
    return ui[j], py, px


def player_relative_screens(world, size):
    """(n_worlds, S, S) uint8 player_relative screens of all worlds."""
    out = np.zeros((world.n_worlds, size, size), dtype=np.uint8)
    w, u, py, px = rasterize(world, size)
    out[w, py, px] = world.alliance[w, u]
    return out


@functools.lru_cache(maxsize=64)
def static_layers(size, minimap, box=camera.PLAYABLE, cam=camera.CAMERA_CENTER):
    """(height_map, visibility_map, pathable) of the playable region ``box`` at ``size`` pixels (the
    screen: seen by the camera at ``cam``)."""
    sw, sh = camera.wh(size)
    if minimap:
        x, y = camera.minimap_to_world(np.arange(sw), np.arange(sh), size)
    else:
        x, y = camera.screen_to_world(np.arange(sw), np.arange(sh), size, cam)
    x0, y0, x1, y1 = box
    inside = ((y[:, None] >= y0) & (y[:, None] <= y1)) & ((x[None, :] >= x0) & (x[None, :] <= x1))
    height = np.where(inside, 127, 0).astype(np.int32)  # the minigames are flat
    vis = np.where(inside, 2, 0).astype(np.int32)  # the scripts reveal the region: visible
    return height, vis, inside.astype(np.int32)


@functools.lru_cache(maxsize=64)
def _cells(size, minimap, cam):
    """(row, col) indices into the 64 x 64 world grid of each pixel's centre."""
    sw, sh = camera.wh(size)
    if minimap:
        x, y = camera.minimap_to_world(np.arange(sw), np.arange(sh), size)
    else:
        x, y = camera.screen_to_world(np.arange(sw), np.arange(sh), size, cam)
    cx = np.clip(np.floor(x).astype(np.int64), 0, camera.MAP_SIZE - 1)
    cy = np.clip(np.floor(y).astype(np.int64), 0, camera.MAP_SIZE - 1)
    return cy[:, None], cx[None, :]


@functools.lru_cache(maxsize=8)
def _layer_index(names):
    return {n: i for i, n in enumerate(names)}


def unit_layers(world, w, size, layers, names, minimap=False):
    """Fill the layers of world ``w`` into ``layers`` (n_layers, height, width) int32.

    ``names`` is pysc2's ScreenFeatures or MinimapFeatures field tuple (layer order); ``layers``
    arrives zeroed (the observation builds a fresh array per step), so only the static layers and
    the covered pixels are written.
    """
    _static(layers[None], names, size, minimap, world, [w], [0])
    u, py, px = rasterize_world(world, w, size, minimap)
    if u.size:
        _scatter(world, np.full(u.size, w), u, py, px, np.zeros(u.size, np.int64), layers[None], names, size,
                 minimap)


def unit_layers_batch(world, size, layers, names, worlds=None, minimap=False):
    """Fill the screen (or ``minimap``) layers of many worlds at once: ``layers`` (n_worlds, n_layers,
    S, S) int32, the values :func:`unit_layers` writes world by world (one rasterisation and one
    scatter per layer for all worlds). ``worlds`` (bool (n_worlds,)) restricts the worlds drawn; the
    others keep their layers. The minimap's camera layer is the observation's (not drawn here)."""
    sel = np.ones(world.n_worlds, bool) if worlds is None else np.asarray(worlds, bool)
    layers[sel] = 0
    _static(layers, names, size, minimap, world, np.flatnonzero(sel), np.flatnonzero(sel))
    w, u, py, px = rasterize(world, size, sel, minimap=minimap)
    if w.size:
        _scatter(world, w, u, py, px, w, layers, names, size, minimap, sel)


def _static(layers, names, size, minimap, world, worlds, slots) -> None:
    """The layers that units do not draw, for ``worlds`` (indices) into ``layers[slots]`` ((slots,
    n_layers, H, W), zeroed): height, visibility (the world's fog where the map has it), pathable and,
    on economy maps, buildable (the screen's)."""
    idx = _layer_index(names)
    worlds, slots = np.asarray(worlds, np.int64), np.asarray(slots, np.int64)
    cams = {tuple(world.camera[w]) for w in worlds}
    if len(cams) == 1 and not world.map.fog:  # one camera for all (the locked ones): one table for all
        tables = static_layers(size, minimap, world.box, cams.pop())
        for name, layer in zip(("height_map", "visibility_map", "pathable"), tables):
            layers[slots, idx[name]] = layer
    else:
        for w, slot in zip(worlds, slots):
            cam = tuple(world.camera[w])
            height, vis, path = static_layers(size, minimap, world.box, cam)
            layers[slot, idx["height_map"]] = height
            layers[slot, idx["pathable"]] = path
            layers[slot, idx["visibility_map"]] = (world.visibility[w][_cells(size, minimap, cam)]
                                                   if world.map.fog else vis)
    if world.map.economy and not minimap and "buildable" in idx:
        for w, slot in zip(worlds, slots):
            layers[slot, idx["buildable"]] = economy.buildable(world, w, layers.shape[2:], tuple(world.camera[w]))


def _scatter(world, w, u, py, px, slot, layers, names, size, minimap, rows=slice(None)) -> None:
    """Write the covered pixels (world ``w``, unit ``u``, ``py``, ``px``; in draw order, so later
    writes win) into ``layers[slot]`` ((slots, n_layers, H, W), zeroed), and the density layers
    of ``layers[rows]`` (screen only)."""
    idx = _layer_index(names)
    sw, sh = camera.wh(size)
    flat = layers.reshape(layers.shape[0], len(names), sw * sh)  # a view: 1-D scatters are the cheapest
    pix = py * sw + px
    kind = world.kind[w, u]
    ally = world.alliance[w, u]
    flat[slot, idx["player_id"], pix] = _OWNER[ally]
    flat[slot, idx["player_relative"], pix] = ally
    flat[slot, idx["unit_type"], pix] = units.GAME_TYPE[kind]
    flat[slot, idx["selected"], pix] = world.selected[w, u]
    if minimap:
        return
    if world.map.economy and "build_progress" in idx:
        flat[slot, idx["build_progress"], pix] = np.where(units.STRUCTURE[kind],
                                                          np.floor(world.progress[w, u] * 100), 0)
    hp = world.hp[w, u]
    hmax = units.HP_MAX[kind]
    flat[slot, idx["unit_hit_points"], pix] = hp
    flat[slot, idx["unit_hit_points_ratio"], pix] = np.where(hmax > 0, hp / np.maximum(hmax, 1) * 255, 0)
    dens = np.bincount(slot * (sw * sh) + pix, minlength=layers.shape[0] * sw * sh).reshape(layers.shape[0], sw * sh)
    flat[rows, idx["unit_density"]] = dens[rows]
    flat[rows, idx["unit_density_aa"]] = np.minimum(dens[rows] * 255, 255)
