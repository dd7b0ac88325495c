"""Unit tests of the batched core's mechanics and map rules (no pysc2 structures needed)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sc2hrl.engine import units
from sc2hrl.engine.core import ATTACK_UNIT, HOLD, MOVE, BatchedWorld
from sc2hrl.engine.maps import get_map
from sc2hrl.engine.maps.collect_mineral_shards import N_SHARDS
from sc2hrl.engine.maps.move_to_beacon import BEACON_BOX, BEACON_HOLE


def empty_world(map_name="DefeatRoaches", seed=0):
    """A one-world BatchedWorld with every unit removed."""
    w = BatchedWorld(map_name, 1, seed=seed, auto_reset=False)
    w.alive[:] = False
    w.selected[:] = False
    return w


def test_unknown_map_lists_known_maps():
    with pytest.raises(ValueError, match="MoveToBeacon.*|.*DefeatRoaches"):
        get_map("NoSuchMap")


def test_speed_is_normal_speed_per_loop():
    assert units.SPEED[units.MARINE] == pytest.approx(2.25 / 16)  # 0.1406, not Faster's 3.15
    assert units.COOLDOWN[units.MARINE] == pytest.approx(0.8608 * 16)


def test_marine_crosses_the_map_in_the_loops_its_speed_implies():
    w = empty_world()
    m = w.add_unit(0, units.MARINE, units.SELF, 24.0, 28.0)
    w.issue(0, np.arange(w.map.max_units) == m, MOVE, (42.0, 28.0))
    loops = math.ceil(18.0 / (2.25 / 16))  # 128
    w.advance(loops - 1)
    assert w.pos[0, m, 0] < 42.0
    w.advance(1)
    assert w.pos[0, m] == pytest.approx([42.0, 28.0])
    assert w.okind[0, m, 0] == 0  # the order is done


def test_queued_moves_visit_both_points():
    w = empty_world()
    m = w.add_unit(0, units.MARINE, units.SELF, 25.0, 25.0)
    mask = np.arange(w.map.max_units) == m
    w.issue(0, mask, MOVE, (30.0, 25.0))
    w.issue(0, mask, MOVE, (30.0, 30.0), queued=True)
    w.advance(36)  # 5 / 0.1406 = 35.6 loops to the first point
    assert w.pos[0, m] == pytest.approx([30.0, 25.0])
    w.advance(36)
    assert w.pos[0, m] == pytest.approx([30.0, 30.0])


def test_marine_kills_a_roach_in_the_shots_damage_armour_and_hp_imply():
    w = empty_world()
    m = w.add_unit(0, units.MARINE, units.SELF, 30.0, 28.0)
    # 5.3 apart: edge distance 4.425, inside the marine's range 5, outside the roach's 4.
    r = w.add_unit(0, units.ROACH, units.ENEMY, 35.3, 28.0)
    w.okind[0, r, 0] = HOLD  # the roach may not close in
    w.issue(0, np.arange(w.map.max_units) == m, ATTACK_UNIT, target=r)
    hits, loops = [], 0
    while loops < 1000:
        before = w.hp[0, r]
        w.advance(1)
        loops += 1
        if w.died[0, r] or w.hp[0, r] < before:
            hits.append((loops, before if w.died[0, r] else before - w.hp[0, r]))
        if w.died[0, r]:  # (the map then starts a new wave in the freed slots)
            break
    shots = math.ceil(145 / (6 - 1))  # 29
    assert len(hits) == shots
    assert all(d == pytest.approx(5.0) for _, d in hits)
    span = hits[-1][0] - hits[0][0]
    assert abs(span - (shots - 1) * 0.8608 * 16) <= 1.0
    assert w.score[0] == 10
    assert tuple(w.damage[0]) == (shots * 5.0, 0.0)  # score_by_vital: dealt, taken (the roach held fire)


def test_roaches_defend_themselves_and_their_group():
    w = empty_world()
    m = w.add_unit(0, units.MARINE, units.SELF, 28.0, 28.0)
    r1 = w.add_unit(0, units.ROACH, units.ENEMY, 33.0, 28.0)  # edge 4.125: out of roach range
    r2 = w.add_unit(0, units.ROACH, units.ENEMY, 35.0, 31.0)
    w.issue(0, np.arange(w.map.max_units) == m, ATTACK_UNIT, target=r1)
    w.advance(3)
    assert w.atgt[0, r1] == m and w.atgt[0, r2] == m
    w.advance(200)
    assert not w.alive[0, m]  # two roaches beat one marine
    dealt, taken = w.damage[0]
    assert taken >= 45 and taken % 16 == 0  # 16 per roach hit (marine armour 0), overkill included
    assert dealt > 0 and dealt % 5 == 0 and dealt < 290  # 6 - 1 armour per hit, both roaches alive


def test_fire_on_an_own_unit_is_damage_taken_never_dealt():
    """An Attack_screen click on an own marine makes the others shoot it (as in the game); the
    score_by_vital counters must not pay that as damage dealt (a combat reward would then pay
    for friendly fire)."""
    w = empty_world()
    m1 = w.add_unit(0, units.MARINE, units.SELF, 28.0, 28.0)
    m2 = w.add_unit(0, units.MARINE, units.SELF, 31.0, 28.0)
    w.issue(0, np.arange(w.map.max_units) == m1, ATTACK_UNIT, target=m2)
    w.advance(40)
    assert w.hp[0, m2] < 45
    assert w.damage[0, 0] == 0.0 and w.damage[0, 1] == 45 - w.hp[0, m2]


def test_separation_keeps_units_apart():
    w = empty_world()
    a = w.add_unit(0, units.MARINE, units.SELF, 25.0, 25.0)
    b = w.add_unit(0, units.MARINE, units.SELF, 35.0, 25.0)
    mask = np.isin(np.arange(w.map.max_units), [a, b])
    w.issue(0, mask, MOVE, (30.0, 30.0))
    w.advance(100)
    d = np.linalg.norm(w.pos[0, a] - w.pos[0, b])
    assert d >= 2 * units.RADIUS[units.MARINE] - 0.05
    assert w.okind[0, a, 0] == 0 and w.okind[0, b, 0] == 0  # both count as arrived


def test_beacon_respawns_at_least_five_from_the_marine():
    w = BatchedWorld("MoveToBeacon", 1, seed=3, auto_reset=False)
    for i in range(200):
        w.pos[0, 0] = w.pos[0, 1]  # put the marine on the beacon
        w.advance(1)
        assert w.score[0] == i + 1
        b = w.pos[0, 1]
        assert np.linalg.norm(b - w.pos[0, 0]) >= 5.0
        assert BEACON_BOX[0] <= b[0] <= BEACON_BOX[2] and BEACON_BOX[1] <= b[1] <= BEACON_BOX[3]
        assert np.linalg.norm(b - np.array(BEACON_HOLE[0])) >= BEACON_HOLE[1]


def test_shards_respawn_only_when_all_are_gone():
    w = BatchedWorld("CollectMineralShards", 1, seed=4, auto_reset=False)
    shard = lambda: np.nonzero(w.alive[0] & (w.kind[0] == units.SHARD))[0]  # noqa: E731
    left = N_SHARDS
    while left > 0:
        s = shard()
        assert len(s) == left  # no new shards while some are left
        w.pos[0, 0] = w.pos[0, s[0]]
        w.pos[0, 1] = (22.5, 20.5)  # out of the way
        w.advance(1)
        taken = left - len(shard()) if w.score[0] < N_SHARDS else left
        assert taken >= 1
        left -= taken
    assert w.score[0] == N_SHARDS
    s = shard()
    assert len(s) == N_SHARDS  # a fresh set, and only now
    marines = w.pos[0, :2]
    for p in w.pos[0, s]:
        assert np.min(np.linalg.norm(marines - p, axis=1)) >= 2.0


def test_defeat_roaches_start_and_waves():
    w = BatchedWorld("DefeatRoaches", 1, seed=5, auto_reset=False)
    own = lambda: np.nonzero(w.alive[0] & (w.alliance[0] == units.SELF))[0]  # noqa: E731
    enemy = lambda: np.nonzero(w.alive[0] & (w.alliance[0] == units.ENEMY))[0]  # noqa: E731
    assert len(own()) == 9 and len(enemy()) == 4 and w.selected[0, own()].all()
    ys = sorted(w.pos[0, own(), 1] - w.pos[0, own()[0], 1])
    assert ys == pytest.approx(list(range(-4, 5)))
    w.hp[0, own()[0]] = 20.0
    hp_before = w.hp[0, own()].copy()
    w.hp[0, enemy()] = 0.0  # all four die in the next loop
    w.advance(1)
    assert w.score[0] == 40
    assert len(own()) == 14 and len(enemy()) == 4
    assert sorted(w.hp[0, own()])[:9] == pytest.approx(sorted(hp_before))
    assert w.selected[0, own()].all()
    w.hp[0, own()[:2]] = 0.0
    w.advance(1)
    assert w.score[0] == 38
    w.hp[0, own()] = 0.0
    w.advance(1)
    assert w.done[0] and w.map_ended[0] and w.score[0] == 26


def test_episode_ends_after_1920_loops():
    w = BatchedWorld("MoveToBeacon", 2, seed=0, auto_reset=False)
    for _ in range(239):
        _, d = w.step(np.zeros((2, 3), dtype=np.int64))
        assert not d.any()
    _, d = w.step(np.zeros((2, 3), dtype=np.int64))
    assert d.all() and (w.game_loop == 1920).all()


def _random_run(map_name, n, seed, steps=60):
    w = BatchedWorld(map_name, n, seed=seed, auto_select=True)
    rng = np.random.default_rng(99)
    trace = []
    for _ in range(steps):
        c = np.stack([rng.integers(0, 6, n), rng.integers(0, 64, n), rng.integers(0, 64, n)], axis=1)
        r, d = w.step(c)
        trace.append((r.copy(), d.copy(), w.pos.copy(), w.hp.copy(), w.screens()))
    return trace


@pytest.mark.parametrize("map_name", ["MoveToBeacon", "CollectMineralShards", "DefeatRoaches",
                                      "ComplexDomain"])
def test_batched_world_is_deterministic(map_name):
    a, b = _random_run(map_name, 3, 11), _random_run(map_name, 3, 11)
    for x, y in zip(a, b):
        for u, v in zip(x, y):
            np.testing.assert_array_equal(u, v)


def test_world_episodes_do_not_depend_on_the_batch_size():
    one = BatchedWorld("DefeatRoaches", 1, seed=7)
    four = BatchedWorld("DefeatRoaches", 4, seed=7)
    np.testing.assert_array_equal(one.pos[0], four.pos[0])


def test_batched_step_rewards_and_screens():
    w = BatchedWorld("MoveToBeacon", 8, seed=1, auto_select=True)
    total = np.zeros(8)
    for _ in range(240):
        s = w.screens()
        assert s.shape == (8, 64, 64) and s.dtype == np.uint8
        c = np.zeros((8, 3), dtype=np.int64)
        for i in range(8):  # a greedy mover on the screens
            ys, xs = np.nonzero(s[i] == 3)
            if len(xs):
                c[i] = (1, round(xs.mean()), round(ys.mean()))
        r, d = w.step(c)
        total += r
    assert total.mean() > 15  # the scripted policy scores ~25 per episode


def test_complex_domain_cycle():
    w = BatchedWorld("ComplexDomain", 1, seed=2, auto_reset=False)
    st = w.map_state
    assert (w.alive[0] & (w.alliance[0] == units.SELF)).sum() == 5
    assert (w.alive[0] & (w.kind[0] == units.SHARD)).sum() == 6
    assert (w.alive[0] & (w.kind[0] == units.ROACH)).sum() == 2
    assert len(set(st["areas"][0])) == 4
    w.pos[0, 0] = w.pos[0, st["beacon"][0]]
    w.advance(1)
    assert w.score[0] == 1 and st["beacon"][0] == -1
    for s in np.nonzero(w.alive[0] & (w.kind[0] == units.SHARD))[0]:
        w.pos[0, 0] = w.pos[0, s]
        w.advance(1)
    assert w.score[0] == 7
    w.hp[0, w.alive[0] & (w.kind[0] == units.ROACH)] = 0
    w.advance(1)
    assert w.score[0] == 27 and st["cycle"][0] == 2
    assert (w.alive[0] & (w.kind[0] == units.ROACH)).sum() == 2


@pytest.mark.parametrize("map_name", ["MoveToBeacon", "CollectMineralShards", "DefeatRoaches",
                                      "ComplexDomain"])
def test_fast_forward_matches_single_loops(map_name):
    runs = []
    for ff in (True, False):
        w = BatchedWorld(map_name, 2, seed=8, auto_select=True, fast_forward=ff)
        rng = np.random.default_rng(5)
        trace = []
        for _ in range(120):
            c = np.stack([rng.choice([0, 1, 1, 2, 4]), rng.integers(0, 64), rng.integers(0, 64)])
            r, d = w.step(np.stack([c, c[::-1] % 6]))
            trace.append((r, d, w.pos.copy(), w.hp.copy(), w.alive.copy(), w.damage.copy()))
        runs.append(trace)
    for (r1, d1, p1, h1, a1, g1), (r2, d2, p2, h2, a2, g2) in zip(*runs):
        np.testing.assert_array_equal(g1, g2)
        np.testing.assert_array_equal(r1, r2)
        np.testing.assert_array_equal(d1, d2)
        np.testing.assert_array_equal(a1, a2)
        np.testing.assert_allclose(p1[a1], p2[a2], atol=1e-9)
        np.testing.assert_allclose(h1[a1], h2[a2])


def test_patrol_turns_round_and_stop_clears_the_queue():
    from sc2hrl.engine.core import IDLE, PATROL

    w = empty_world()
    m = w.add_unit(0, units.MARINE, units.SELF, 25.0, 25.0)
    mask = np.arange(w.map.max_units) == m
    w.issue(0, mask, PATROL, (30.0, 25.0))
    w.advance(36)
    assert w.pos[0, m] == pytest.approx([30.0, 25.0])
    w.advance(36)
    assert w.pos[0, m] == pytest.approx([25.0, 25.0])  # back at the start, still patrolling
    assert w.okind[0, m, 0] == PATROL
    w.issue(0, mask, MOVE, (40.0, 25.0), queued=True)
    w.issue(0, mask, IDLE)
    assert (w.okind[0, m] == IDLE).all()


def test_hold_position_fires_in_range_but_does_not_chase():
    w = empty_world()
    m = w.add_unit(0, units.MARINE, units.SELF, 30.0, 28.0)
    w.add_unit(0, units.ROACH, units.ENEMY, 38.0, 28.0)  # edge 7.125: out of reach
    w.issue(0, np.arange(w.map.max_units) == m, HOLD)
    w.advance(50)
    assert w.pos[0, m] == pytest.approx([30.0, 28.0]) and (w.hp[0, :2] == [45, 145]).all()


def test_an_attack_click_finds_the_same_roach_on_the_facade_and_on_the_batched_core():
    """A click whose pixel centre lies just outside a roach's disc, within the click tolerance:
    pysc2's Attack_screen (the façade) and CMD_ATTACK (the batched core) both order an attack on
    that roach, not an attack-move (the batched core once used no tolerance)."""
    from sc2hrl.engine import actions, camera, mechanics
    from sc2hrl.engine.core import ATTACK_MOVE

    size, roach_xy = 64, (36.0, 28.0)
    tol = camera.click_tolerance(size)
    ring = [(px, py) for px in range(64) for py in range(64)
            if units.RADIUS[units.ROACH] < math.dist(camera.screen_to_world(px, py, size), roach_xy)
            <= units.RADIUS[units.ROACH] + tol]
    far = [(px, py) for px in range(64) for py in range(64)
           if 1.5 < math.dist(camera.screen_to_world(px, py, size), roach_xy) < 2.0]
    assert ring and far
    for pixel, want in ((ring[0], ATTACK_UNIT), (far[0], ATTACK_MOVE)):
        orders = []
        for path in ("facade", "batched"):
            w = empty_world()
            m = w.add_unit(0, units.MARINE, units.SELF, 30.0, 28.0)
            r = w.add_unit(0, units.ROACH, units.ENEMY, *roach_xy)
            w.selected[0, m] = True
            if path == "facade":
                actions.apply(w, 0, 12, [[0], list(pixel)], size, size)
            else:
                mechanics.apply_commands(w, np.array([[2, *pixel]]))
            orders.append((int(w.okind[0, m, 0]), int(w.otgt[0, m, 0]) if w.okind[0, m, 0] == ATTACK_UNIT else None))
        assert orders[0] == orders[1] and orders[0][0] == want, (pixel, orders)
        assert want != ATTACK_UNIT or orders[0][1] == r
