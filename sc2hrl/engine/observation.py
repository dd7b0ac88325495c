"""pysc2 observations of one world, built directly with pysc2's named arrays.

The result has exactly the keys, shapes and dtypes that ``features.Features.transform_obs``
produces for the same agent interface format (without going through protobuf).
"""

from __future__ import annotations

import numpy as np
from pysc2.lib import actions as sc_actions
from pysc2.lib import features, named_array

from sc2hrl.engine import camera, economy, fog, units
from sc2hrl.engine.actions import TRAINS, available_actions
from sc2hrl.engine.render_features import unit_layers

NamedDict, NamedNumpyArray = named_array.NamedDict, named_array.NamedNumpyArray
N_SCREEN, N_MINIMAP = len(features.SCREEN_FEATURES), len(features.MINIMAP_FEATURES)
N_FU = len(features.FeatureUnit)
FU = features.FeatureUnit
# Specific ability ids of orders (what the game reports in unit.orders) -> raw function ids: move,
# attack, attack, patrol, hold, harvest (gather), harvest (return), build (the supply depot's, for any)
_ORDER_ABILITY = {1: 16, 2: 23, 3: 23, 4: 17, 5: 18, 6: 3666, 7: 3667, 8: 319}
_ORDER_FUNC = np.array([0] + [sc_actions.RAW_ABILITY_ID_TO_FUNC_ID.get(_ORDER_ABILITY[k], 0)
                              for k in range(1, 9)], dtype=np.int64)
_TRAIN_ABILITY = {made: int(sc_actions.FUNCTIONS[f].ability_id) for f, (_, made) in TRAINS.items()}
_TRAIN_RAW = {made: int(sc_actions.RAW_ABILITY_ID_TO_FUNC_ID.get(a, 0)) for made, a in _TRAIN_ABILITY.items()}


_INDEX_NAMES = {}


def _named(values, names):
    """``values`` (an ndarray) as a NamedNumpyArray with ``names``, like pysc2's constructor.

    pysc2's constructor re-validates the names on every call; here they are worked out once per
    (shape, names) and the resulting index tables are shared (they are never mutated).
    """
    key = (values.shape, tuple(names) if isinstance(names, list) else names)
    if key not in _INDEX_NAMES:
        _INDEX_NAMES[key] = NamedNumpyArray(np.zeros(values.shape, values.dtype), names=names)._index_names
    out = values.view(NamedNumpyArray)
    out._index_names = _INDEX_NAMES[key]
    return out


def _unit_vec(world, w, slots, kinds=None):
    k = world.kind[w, slots] if kinds is None else np.asarray(kinds, np.int64)
    rows = np.zeros((len(k), len(features.UnitLayer)), dtype=np.int32)
    rows[:, 0] = units.GAME_TYPE[k]
    if kinds is None:
        rows[:, 1] = world.alliance[w, slots]
        rows[:, 2] = world.hp[w, slots]
        rows[:, 6] = np.floor(world.progress[w, slots] * 100)
    else:  # queued units: the player's, full health, not built yet
        rows[:, 1] = units.SELF
        rows[:, 2] = units.HP_MAX[k]
    return _named(rows, [None, features.UnitLayer])


def on_screen(world, w, size):
    """Slots of world ``w``'s units that the screen shows (in its camera's view; a fogged cell hides the
    units of other players)."""
    slots = np.nonzero(world.alive[w])[0]
    x0, y0, x1, y1 = camera.camera_box(world.camera[w])
    r = units.RADIUS[world.kind[w, slots]]
    pos = world.pos[w, slots]
    view = (pos[:, 0] + r > x0) & (pos[:, 0] - r < x1) & (pos[:, 1] + r > y0) & (pos[:, 1] - r < y1)
    return slots[view & fog.seen(world, w, slots)]


def feature_units(world, w, size):
    """The ``feature_units`` array (n, 46) int64 of world ``w``, pysc2's columns: the units on its screen."""
    slots = on_screen(world, w, size)
    k = world.kind[w, slots]
    out = np.zeros((len(slots), N_FU), dtype=np.int64)
    hp, hmax = world.hp[w, slots], units.HP_MAX[k]
    px, py = camera.world_to_screen_px(world.pos[w, slots, 0], world.pos[w, slots, 1], size, world.camera[w])
    ok = world.okind[w, slots]
    out[:, FU.unit_type] = units.GAME_TYPE[k]
    out[:, FU.alliance] = world.alliance[w, slots]
    out[:, FU.health] = hp
    out[:, FU.build_progress] = np.floor(world.progress[w, slots] * 100)
    out[:, FU.health_ratio] = np.where(hmax > 0, hp / np.maximum(hmax, 1) * 255, 0)
    out[:, FU.display_type] = 1
    out[:, FU.owner] = [units.OWNER[a] for a in world.alliance[w, slots]]
    out[:, FU.x], out[:, FU.y] = px, py
    out[:, FU.radius] = units.RADIUS[k] * camera.wh(size)[0] / camera.CAMERA_WIDTH  # pysc2: x scale
    out[:, FU.cloak] = 3
    out[:, FU.is_selected] = world.selected[w, slots]
    own = world.alliance[w, slots] == units.SELF
    out[:, FU.weapon_cooldown] = np.where(own, np.ceil(world.cd[w, slots]), 0)
    out[:, FU.order_length] = np.where(own, (ok != 0).sum(axis=1), 0)
    out[:, FU.mineral_contents] = np.where(k == units.MINERAL_FIELD, world.amount[w, slots], 0)
    out[:, FU.vespene_contents] = np.where((k == units.VESPENE_GEYSER) | (k == units.REFINERY),
                                           world.amount[w, slots], 0)
    out[:, FU.assigned_harvesters] = [int(((world.okind[w, :, 0] == units.GATHER) & world.alive[w]
                                           & (world.otgt[w, :, 0] == s)).sum()) if units.RESOURCE[k[i]]
                                      or k[i] == units.REFINERY else 0 for i, s in enumerate(slots)]
    for i, col in enumerate((FU.order_id_0, FU.order_id_1, FU.order_id_2, FU.order_id_3)):
        out[:, col] = np.where(own, _ORDER_FUNC[ok[:, i]], 0)
    queue = world.queue[w, slots]
    training = queue[:, 0] >= 0
    if training.any():  # a structure's orders are its production queue, as the game reports them
        out[training, FU.order_length] = (queue[training] >= 0).sum(axis=1)
        for i, col in enumerate((FU.order_id_0, FU.order_id_1, FU.order_id_2, FU.order_id_3)):
            out[training, col] = [_TRAIN_RAW.get(int(q), 0) for q in queue[training, i]]
        made = queue[training, 0]
        out[training, FU.order_progress_0] = np.floor(100 * world.qprog[w, slots[training]]
                                                      / np.maximum(units.BUILD_LOOPS[made], 1))
    out[:, FU.is_on_screen] = 1
    out[:, FU.tag] = world.tag[w, slots]
    return _named(out, [None, FU])


def _queues(world, w, sel):
    """(build_queue, production_queue) of a selection holding one production structure."""
    empty = np.zeros((0, len(features.UnitLayer)), dtype=np.int32)
    prod = np.zeros((0, len(features.ProductionQueue)), dtype=np.int32)
    if len(sel) != 1 or not units.STRUCTURE[world.kind[w, sel[0]]]:
        return empty, prod
    b = sel[0]
    kinds = [int(k) for k in world.queue[w, b] if k >= 0]
    if not kinds:
        return empty, prod
    prod = np.zeros((len(kinds), len(features.ProductionQueue)), dtype=np.int32)
    prod[:, 0] = [_TRAIN_ABILITY.get(k, 0) for k in kinds]
    prod[0, 1] = int(100 * world.qprog[w, b] / max(units.BUILD_LOOPS[kinds[0]], 1))
    return _unit_vec(world, w, [], kinds), prod


def player_vector(world, w):
    """pysc2's ``player`` of world ``w`` (int32 (11,), ``features.Player`` order)."""
    army = np.nonzero(world.own_army()[w])[0]
    if world.map.economy:
        used, cap, food_army, food_workers = economy.food(world, w)
        idle = len(economy.idle_workers(world, w))
    else:  # the combat maps: the army's supply, counted as the economy does
        used = food_army = int(units.FOOD[world.kind[w, army]].sum())
        cap, food_workers, idle = 0, 0, 0
    minerals = world.minerals[w] if world.map.economy else world.collected_minerals[w]
    return np.array((1, minerals, world.vespene[w], used, cap, food_army, food_workers, idle, len(army), 0, 0),
                    dtype=np.int32)


def build(world, w, aif, map_name, last_actions=()):
    """The observation NamedDict of world ``w`` for agent interface format ``aif``."""
    empty = np.zeros((0, len(features.UnitLayer)), dtype=np.int32)
    sel = np.nonzero(world.selected[w] & world.alive[w])[0]
    groups = np.zeros((10, 2), dtype=np.int32)
    for g in np.nonzero(world.groups[w].any(axis=1))[0]:
        members = np.nonzero(world.groups[w, g] & world.alive[w])[0]
        groups[g] = (units.GAME_TYPE[world.kind[w, members[0]]], len(members))
    score = np.zeros(len(features.ScoreCumulative), dtype=np.int32)
    score[0] = world.score[w]
    score[7] = world.collected_minerals[w]  # ScoreCumulative.collected_minerals
    score[8] = world.collected_vespene[w]
    score[11], score[12] = world.spent_minerals[w], world.spent_vespene[w]
    vital = np.zeros((len(features.ScoreByVital), len(features.ScoreVitals)), np.int32)
    vital[:2, 0] = world.damage[w]  # total_damage_dealt / total_damage_taken, life
    player = player_vector(world, w)
    build_queue, production_queue = _queues(world, w, sel)
    out = NamedDict({
        "action_result": np.zeros(0, dtype=np.int32),
        "alerts": np.zeros(0, dtype=np.int32),
        "build_queue": build_queue, "cargo": empty,
        "cargo_slots_available": np.array([0], dtype=np.int32),
        "control_groups": groups,
        "game_loop": np.array([world.game_loop[w]], dtype=np.int32),
        "last_actions": np.array(list(last_actions), dtype=np.int32),
        "map_name": map_name,
        "multi_select": _unit_vec(world, w, sel) if len(sel) > 1 else empty,
        "single_select": _unit_vec(world, w, sel) if len(sel) == 1 else empty,
        "player": _named(player, features.Player),
        "production_queue": production_queue,
        "score_cumulative": _named(score, features.ScoreCumulative),
        "score_by_category": _named(
            np.zeros((len(features.ScoreByCategory), len(features.ScoreCategories)), np.int32),
            [features.ScoreByCategory, features.ScoreCategories]),
        "score_by_vital": _named(vital, [features.ScoreByVital, features.ScoreVitals]),
        "upgrades": np.zeros(0, dtype=np.int32),
        "home_race_requested": np.array([0], dtype=np.int32),
        "away_race_requested": np.array([0], dtype=np.int32),
        "available_actions": np.array(available_actions(world, w), dtype=np.int32),
    })
    dims = aif.feature_dimensions
    if dims:
        s, m = (int(dims.screen.x), int(dims.screen.y)), (int(dims.minimap.x), int(dims.minimap.y))
        screen = np.zeros((N_SCREEN, s[1], s[0]), dtype=np.int32)
        unit_layers(world, w, s, screen, features.ScreenFeatures._fields)
        out["feature_screen"] = _named(screen, [features.ScreenFeatures, None, None])
        mini = np.zeros((N_MINIMAP, m[1], m[0]), dtype=np.int32)
        unit_layers(world, w, m, mini, features.MinimapFeatures._fields, minimap=True)
        mini[features.MinimapFeatures._fields.index("camera")] = camera_layer(m, tuple(world.camera[w]))
        out["feature_minimap"] = _named(mini, [features.MinimapFeatures, None, None])
    if aif.rgb_dimensions:  # not rendered by the engine: zeros of the right shape
        rs, rm = aif.rgb_dimensions.screen, aif.rgb_dimensions.minimap
        out["rgb_screen"] = np.zeros((rs.y, rs.x, 3), dtype=np.int32)
        out["rgb_minimap"] = np.zeros((rm.y, rm.x, 3), dtype=np.int32)
    if aif.use_feature_units:
        out["feature_units"] = feature_units(world, w, (int(dims.screen.x), int(dims.screen.y)))
        out["feature_effects"] = np.zeros((0, len(features.EffectPos)), dtype=np.int32)
    if aif.use_raw_units:
        out["raw_units"] = np.zeros((0, N_FU), dtype=np.int64)
        out["raw_effects"] = np.zeros((0, len(features.EffectPos)), dtype=np.int32)
    if aif.use_feature_units or aif.use_raw_units:
        out["radar"] = np.zeros((0, len(features.Radar)), dtype=np.int32)
    if aif.use_unit_counts:
        out["unit_counts"] = np.zeros((0, len(features.UnitCounts)), dtype=np.int32)
    if aif.use_camera_position:
        cx, cy = camera.world_to_minimap(*world.camera[w], int(dims.minimap.x))
        out["camera_position"] = np.array([int(cx), int(cy)], dtype=np.int32)
        size = camera.CAMERA_WIDTH * int(dims.minimap.x) / camera.MAP_SIZE
        out["camera_size"] = np.array([int(size), int(size)], dtype=np.int32)
    return out


_CAMERA = {}


def camera_layer(m, cam):
    """The minimap's camera layer: 1 on the pixels the camera centred at ``cam`` shows."""
    key = (m, cam)
    if key not in _CAMERA:
        if len(_CAMERA) > 256:
            _CAMERA.clear()
        mw, mh = camera.wh(m)
        x, y = camera.minimap_to_world(np.arange(mw), np.arange(mh), m)
        h = camera.CAMERA_WIDTH / 2
        cx, cy = cam
        _CAMERA[key] = ((np.abs(y[:, None] - cy) <= h) & (np.abs(x[None, :] - cx) <= h)).astype(np.int32)
    return _CAMERA[key]
