"""The rules the four newer SC2LE minigames need: the harvest trip, building and training (times, costs,
supply, the tech requirement), baneling splash, fog of war and the camera; and each map's start."""

from __future__ import annotations

import numpy as np
import pytest
from pysc2.lib import actions as sc_actions
from pysc2.lib.features import FeatureUnit as FU

from sc2hrl.engine import BatchedWorld, camera, economy, make_env, units
from sc2hrl.engine import functions as fn
from sc2hrl.engine.maps.collect_minerals_and_gas import COMMAND_CENTER
from sc2hrl.engine.units import ATTACK_MOVE

F = sc_actions.FUNCTIONS


def world(map_name, seed=0):
    return BatchedWorld(map_name, 1, seed=seed, auto_reset=False)


def slots(w, kind, alliance=None):
    keep = w.alive[0] & (w.kind[0] == kind)
    if alliance is not None:
        keep &= w.alliance[0] == alliance
    return np.flatnonzero(keep)


def only_workers(w, n):
    """World 0 of ``w`` with exactly ``n`` idle SCVs beside its Command Center."""
    for s in slots(w, units.SCV):
        w.remove_unit(0, s)
    return [w.add_unit(0, units.SCV, units.SELF, COMMAND_CENTER[0] - 3.5, COMMAND_CENTER[1] + i % 6 - 2.5)
            for i in range(n)]


def test_a_worker_trip_mines_five_minerals_and_sixteen_on_eight_fields_gather_the_measured_rate():
    w = world("CollectMineralsAndGas")
    scv = only_workers(w, 1)[0]
    field = slots(w, units.MINERAL_FIELD)[2]
    economy.gather(w, 0, [scv], field)
    deposits, carried = [], 0
    for t in range(600):
        w.advance(1)
        if w.carry[0, scv] == 5 and not carried:
            assert w.amount[0, field] == economy.MINERAL_AMOUNT - 5 * (len(deposits) + 1)
        if carried and not w.carry[0, scv]:
            deposits.append(t)
        carried = w.carry[0, scv]
    assert len(deposits) >= 4 and w.collected_minerals[0] == 5 * len(deposits) and w.minerals[0] == 50 + 5 * len(deposits)
    trip = np.diff(deposits).mean()
    assert economy.MINE_LOOPS < trip < 140  # mining, two walks, the hand-in
    w = world("CollectMineralsAndGas")
    fields = slots(w, units.MINERAL_FIELD)[:8]  # the home line
    for i, s in enumerate(only_workers(w, 16)):
        economy.gather(w, 0, [s], fields[i % 8])
    w.advance(16 * 60)
    before = w.collected_minerals[0]
    w.advance(16 * 60 * 2)
    per_minute = (w.collected_minerals[0] - before) / 2
    assert 0.9 * 672 <= per_minute <= 1.1 * 672  # FACTS section 7: 16 SCVs on 8 patches, ~672 a game minute


def facade(map_name, seed=0):
    env = make_env(map_name, random_seed=seed, use_feature_units=True)
    return env, env.reset()[0]


def call(env, function, *args):
    return env.step([sc_actions.FunctionCall(function.id, list(args))])[0]


def pixel(env, s):
    return [int(v) for v in camera.world_to_screen_px(*env.world.pos[0, s], 64, env.world.camera[0])]


def test_building_a_depot_costs_100_takes_480_loops_and_raises_the_supply_cap_by_8():
    env, ts = facade("CollectMineralsAndGas")
    w = env.world
    w.minerals[0] = 300
    scv = slots(w, units.SCV)[0]
    ts = call(env, F.select_point, [0], pixel(env, scv))
    assert fn.BUILD_SUPPLY_DEPOT_SCREEN in ts.observation["available_actions"]
    assert fn.BUILD_BARRACKS_SCREEN not in ts.observation["available_actions"]  # needs a finished depot
    site = camera.world_to_screen_px(36.0, 30.0, 64, w.camera[0])
    ts = call(env, F.Build_SupplyDepot_screen, [0], [int(site[0]), int(site[1])])
    assert w.spent_minerals[0] == 0  # paid when the worker reaches the site
    while not len(slots(w, units.SUPPLY_DEPOT)):  # the worker walks there, the depot appears
        w.advance(1)
    start, depot = int(w.game_loop[0]), slots(w, units.SUPPLY_DEPOT)
    assert w.minerals[0] == 200 and w.spent_minerals[0] == 100 and w.progress[0, depot[0]] == 0
    assert economy.food(w, 0)[1] == 15  # not before it is finished
    while w.progress[0, depot[0]] < 1:
        w.advance(1)
    assert int(w.game_loop[0]) - start == units.BUILD_LOOPS[units.SUPPLY_DEPOT]
    assert economy.food(w, 0)[1] == 23
    ts = call(env, F.select_point, [0], pixel(env, scv))
    assert fn.BUILD_BARRACKS_SCREEN in ts.observation["available_actions"]  # the requirement stands


def test_placement_refuses_overlaps_and_the_regions_edge_and_snaps_to_the_grid():
    w = world("CollectMineralsAndGas")
    assert economy.placement(w, 0, units.SUPPLY_DEPOT, (36.3, 29.7)) == (36.0, 30.0)  # even: cell corners
    assert economy.placement(w, 0, units.BARRACKS, (36.3, 29.7)) == (36.5, 29.5)  # odd: cell centres
    assert economy.placement(w, 0, units.SUPPLY_DEPOT, COMMAND_CENTER) is None  # on the Command Center
    assert economy.placement(w, 0, units.SUPPLY_DEPOT, (23.0, 26.5)) is None  # on a mineral field
    assert economy.placement(w, 0, units.SUPPLY_DEPOT, (20.2, 30.0)) is None  # over the region's edge
    assert economy.placement(w, 0, units.REFINERY, (26.6, 20.4)) == (26.5, 20.5)  # a geyser's own spot
    assert economy.placement(w, 0, units.REFINERY, (36.0, 30.0)) is None  # no geyser there


def test_training_costs_its_price_takes_its_time_and_is_capped_by_supply():
    w = world("BuildMarines")
    cc = slots(w, units.COMMAND_CENTER)[0]
    w.minerals[0] = 1000
    assert economy.train(w, 0, cc, units.SCV) and w.minerals[0] == 950
    assert economy.food(w, 0)[0] == 13  # the queued SCV's supply is taken
    n = len(slots(w, units.SCV))
    w.advance(units.BUILD_LOOPS[units.SCV] - 1)
    assert len(slots(w, units.SCV)) == n
    w.advance(1)
    new = [s for s in slots(w, units.SCV) if w.spawned[0, s] or w.okind[0, s, 0] == units.GATHER]
    assert len(slots(w, units.SCV)) == n + 1 and new  # rallied onto the field: it gathers
    for _ in range(2):
        assert economy.train(w, 0, cc, units.SCV)
    # supply: 12 + 1 + 2 = 15 of 15: nothing more
    assert economy.food(w, 0)[:2] == (15, 15) and not economy.train(w, 0, cc, units.SCV)
    w.minerals[0] = 0
    w.queue[0, cc] = -1
    assert not economy.train(w, 0, cc, units.SCV)  # no money


def test_a_baneling_bursts_on_contact_hurting_every_marine_in_its_radius_and_dies():
    w = world("DefeatZerglingsAndBanelings")
    for s in np.flatnonzero(w.alive[0]):
        w.remove_unit(0, s)
    near = [w.add_unit(0, units.MARINE, units.SELF, 30.0, 28.0 + dy) for dy in (0.0, 0.8, -0.8)]
    far = w.add_unit(0, units.MARINE, units.SELF, 30.0, 31.5)  # 3.5 away: outside the 2.2 burst
    bane = w.add_unit(0, units.BANELING, units.ENEMY, 31.2, 28.0)
    w.issue(0, w.own_army()[0], units.HOLD)  # the marines hold fire only in range; the baneling closes in
    w.hp[0, near + [far]] = 45.0
    for _ in range(16):
        w.advance(1)
        if w.died[0, bane]:  # (the wave it ended makes a new one at once)
            break
    assert w.died[0, bane] and w.died_kind[0, bane] == units.BANELING
    damage = 16 + 19 - 0  # 16 (+19 vs Light), marine armour 0
    hurt = [45.0 - w.hp[0, s] for s in near]
    assert all(h == pytest.approx(damage) for h in hurt)
    assert w.hp[0, far] == 45.0
    assert w.score[0] == 5  # the baneling's own burst is an enemy death


def test_fog_hides_zerglings_the_marines_do_not_see_and_the_camera_moves():
    env, ts = facade("FindAndDefeatZerglings")
    w = env.world
    vis = np.asarray(ts.observation["feature_minimap"][1])  # visibility_map
    assert set(np.unique(vis)) <= {0, 1, 2} and (vis == 2).any() and (vis == 0).any()
    lings, marines = slots(w, units.ZERGLING), slots(w, units.MARINE)
    shown = {int(t) for t in np.asarray(ts.observation["feature_units"])[:, FU.tag]}
    x0, y0, x1, y1 = camera.camera_box(w.camera[0])
    for s in lings:
        cell = np.floor(w.pos[0, s]) + 0.5  # a unit is seen where its cell's centre is in a marine's sight
        seen = (np.linalg.norm(w.pos[0, marines] - cell, axis=1) <= units.SIGHT[units.MARINE]).any()
        in_view = x0 < w.pos[0, s, 0] + 0.375 and w.pos[0, s, 0] - 0.375 < x1 and y0 < w.pos[0, s, 1] + 0.375 \
            and w.pos[0, s, 1] - 0.375 < y1
        assert (int(w.tag[0, s]) in shown) == (seen and in_view)
    assert 0 < len(shown & {int(w.tag[0, s]) for s in lings}) < len(lings)  # some seen, some hidden
    cam = np.asarray(ts.observation["feature_minimap"][3])  # the camera layer
    ts = call(env, F.move_camera, [50, 20])  # minimap (x, y): world (50.5, 43.5), clamped into the region
    assert tuple(w.camera[0]) == camera.clamp_camera(camera.minimap_to_world(50, 20, 64), w.box)
    assert not np.array_equal(np.asarray(ts.observation["feature_minimap"][3]), cam)
    assert w.camera[0, 0] > 40


def test_a_locked_camera_does_not_move():
    env, ts = facade("CollectMineralsAndGas")
    start = tuple(env.world.camera[0])
    call(env, F.move_camera, [5, 5])
    assert tuple(env.world.camera[0]) == start


@pytest.mark.parametrize("map_name, own, enemies, steps", [
    ("FindAndDefeatZerglings", 3, 25, 360), ("DefeatZerglingsAndBanelings", 9, 10, 240),
    ("CollectMineralsAndGas", 13, 0, 840), ("BuildMarines", 13, 0, 1800)])
def test_each_map_starts_as_its_script_says(map_name, own, enemies, steps):
    w = world(map_name)
    assert (w.alive[0] & (w.alliance[0] == units.SELF)).sum() == own  # BuildMarines, CMAG: 12 SCVs + the CC
    assert (w.alive[0] & (w.alliance[0] == units.ENEMY)).sum() == enemies
    assert w.map.episode_loops == 8 * steps
    if map_name == "DefeatZerglingsAndBanelings":
        e = w.pos[0, w.alive[0] & (w.alliance[0] == units.ENEMY)]
        assert np.ptp(e[:, 0]) < 3.0 and np.ptp(e[:, 1]) < 3.0  # one clump, not a line
    if map_name == "FindAndDefeatZerglings":
        lings = w.pos[0, slots(w, units.ZERGLING)]
        gaps = np.linalg.norm(lings[:, None] - lings[None], axis=2) + np.eye(len(lings)) * 99
        assert gaps.min() >= 5.0 and w.map.fog and not w.map.camera_locked
    if map_name == "BuildMarines":
        assert (w.okind[0, slots(w, units.SCV), 0] == units.GATHER).all()


def test_select_idle_worker_and_select_army_follow_the_roles():
    env, ts = facade("CollectMineralsAndGas")
    avail = ts.observation["available_actions"]
    assert fn.SELECT_IDLE_WORKER in avail and fn.SELECT_ARMY not in avail  # workers are no army
    assert ts.observation["player"].idle_worker_count == 12
    ts = call(env, F.select_idle_worker, [2])  # all of them
    assert len(ts.observation["multi_select"]) == 12 and fn.HARVEST_GATHER_SCREEN in ts.observation["available_actions"]
    field = slots(env.world, units.MINERAL_FIELD)[0]
    ts = call(env, F.Harvest_Gather_screen, [0], pixel(env, field))
    assert ts.observation["player"].idle_worker_count == 0
    assert fn.SELECT_IDLE_WORKER not in ts.observation["available_actions"]


def test_an_attack_move_of_marines_into_zerglings_kills_them():
    w = world("FindAndDefeatZerglings")
    lings = slots(w, units.ZERGLING)
    target = w.pos[0, lings[0]]
    w.issue(0, w.own_army()[0], ATTACK_MOVE, target)
    w.advance(16 * 30)
    assert w.score[0] >= 1
