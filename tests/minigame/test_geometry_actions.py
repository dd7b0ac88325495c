"""Screen geometry, observation reductions and action spaces (no env needed)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from sc2hrl.envs import observations as ob
from sc2hrl.envs.action_spaces import CompassActions, GridActions, ScreenActions


def test_playable_pixels_follow_the_world_to_screen_formula():
    g = ob.ScreenGeometry(64)
    assert g.to_pixel(33.0, 25.0) == (32, 32)  # camera centre -> screen centre
    assert g.to_pixel(22.0, 36.0) == (2, 2)  # floor(2.67)
    assert g.pixel_box == (3, 3, 60, 44)  # pixels whose centres are inside (22,20)-(44,36)
    assert g.shape == (42, 58)
    g84 = ob.ScreenGeometry(84)
    assert g84.pixel_box == (3, 3, 80, 59) and g84.shape == (57, 78)


def test_crop_and_resize_keep_one_pixel_units():
    g = ob.ScreenGeometry(64)
    screen = np.zeros((27, 64, 64), np.int32)
    screen[ob.PLAYER_RELATIVE, 10, 20] = ob.NEUTRAL  # one shard pixel (y=10, x=20)
    screen[ob.PLAYER_RELATIVE, 0, 0] = ob.SELF  # outside the playable area: cropped away
    for h, w in ((64, 64), (64, 84), (20, 20)):
        o = ob.UnitLayer(h, w).bind(g)({"feature_screen": screen})
        assert o.shape == (1, h, w) and o.dtype == np.uint8
        assert (o == ob.NEUTRAL).sum() >= 1 and (o == ob.SELF).sum() == 0
    ch = ob.UnitChannels(20, 20).bind(g)({"feature_screen": screen})
    assert ch.shape == (6, 20, 20) and ch[2].sum() == 1 and ch[0].sum() == 0


def test_resize_max_shrinks_by_block_maximum_and_grows_by_nearest():
    a = np.arange(16, dtype=np.uint8).reshape(4, 4)
    assert ob.resize_max(a, 2, 2).tolist() == [[5, 7], [13, 15]]
    assert ob.resize_max(a[:2, :2], 4, 4)[::2, ::2].tolist() == [[0, 1], [4, 5]]


@pytest.mark.parametrize("size", [64, 84])
def test_no_action_targets_outside_the_playable_area(size):
    g = ob.ScreenGeometry(size)
    x_min, y_min, x_max, y_max = g.pixel_box
    rng = np.random.default_rng(0)
    armies = [None, (0.0, 0.0), (size + 5.0, size + 5.0)] + [tuple(rng.uniform(-5, size + 5, 2)) for _ in range(200)]
    for space in (CompassActions(8.0), CompassActions(40.0), GridActions(20, 20), GridActions(64, 84), ScreenActions()):
        space.bind(g)
        for a, army in itertools.product(range(space.n), armies if isinstance(space, CompassActions) else [None]):
            t = space.target(a, army)
            if t is None:
                assert army is None and isinstance(space, CompassActions)
                continue
            assert x_min <= t[0] <= x_max and y_min <= t[1] <= y_max, (type(space).__name__, a, army, t)


def test_grid_cells_map_to_the_right_pixels():
    g = ob.ScreenGeometry(64)  # playable pixels x 3..60 (58), y 3..44 (42)
    grid = GridActions(20, 20).bind(g)
    assert grid.target(0, None) == (4, 4)  # 3 + floor(0.5 * 58 / 20), 3 + floor(0.5 * 42 / 20)
    assert grid.target(19, None) == (59, 4)  # top right: 3 + floor(19.5 * 2.9)
    assert grid.target(380, None) == (4, 43)  # bottom left
    assert grid.target(399, None) == (59, 43)
    screen = ScreenActions().bind(g)
    assert (screen.rows, screen.cols, screen.n) == (42, 58, 2436)
    for i in (0, 57, 58, 1000, 2435):
        assert screen.target(i, None) == (3 + i % 58, 3 + i // 58)
    full = GridActions(64, 84).bind(g)
    for i in range(full.n):  # the expert's inverse finds the cell of each cell's centre
        assert full.action_for(None, full.cell_center(i)) == i


def test_grid_noop_is_one_more_action_with_no_target():
    grid = GridActions(20, 20, "Attack_screen", noop=True).bind(ob.ScreenGeometry(64))
    assert grid.n == 401 and grid.target(400, (30, 30)) is None and grid.target(399, None) == (59, 43)
    assert GridActions(20, 20).n == 400


def test_compass_moves_from_the_army_and_is_clamped():
    c = CompassActions(8.0).bind(ob.ScreenGeometry(64))
    assert [c.target(a, (30.5, 20.5)) for a in range(4)] == [(30, 12), (38, 20), (30, 28), (22, 20)]
    assert c.target(0, (30.5, 5.5)) == (30, 3)  # up, clamped to the top playable row
    assert c.target(3, (4.5, 20.5)) == (3, 20)
    assert [c.action_for((30, 20), goal) for goal in ((30, 0), (50, 21), (31, 40), (0, 19))] == [0, 1, 2, 3]


def test_unknown_function_is_refused():
    with pytest.raises(ValueError, match="action_space.function"):
        GridActions(2, 2, function="Move_minimap")


def test_targets_on_a_hand_made_screen():
    screen = np.zeros((27, 64, 64), np.int32)
    pr, hp = screen[ob.PLAYER_RELATIVE], screen[8]
    pr[20, 10:12] = ob.SELF  # army centre (11, 20.5)
    pr[20:22, 30:32] = ob.NEUTRAL  # a 2x2 shard centred at (31, 21)
    pr[40, 50] = ob.NEUTRAL  # a far one
    pr[10:12, 40] = ob.ENEMY  # roach A, 145 HP
    hp[10:12, 40] = 145
    pr[30, 5] = ob.ENEMY  # roach B, wounded: the focus-fire target
    hp[30, 5] = 60
    army = ob.army_position(screen)
    assert tuple(army) == (11.0, 20.5)
    assert tuple(ob.target_nearest_neutral(screen, army)) == (31.0, 21.0)
    assert tuple(ob.target_weakest_enemy(screen, army)) == (5.5, 30.5)
    assert tuple(ob.target_nearest_other(screen, army)) == (5.5, 30.5)
    assert ob.target_nearest_neutral(np.zeros_like(screen), None) is None
    assert ob.target_nearest_other(screen, None) is not None  # no army: nearest to the centroid


def test_compass_with_8_directions_adds_diagonals_of_the_same_length():
    c = CompassActions(8.0, directions=8).bind(ob.ScreenGeometry(64))
    assert c.n == 8
    four = CompassActions(8.0).bind(ob.ScreenGeometry(64))
    assert [c.target(a, (30.5, 20.5)) for a in range(4)] == [four.target(a, (30.5, 20.5)) for a in range(4)]
    # diagonals: 8 / sqrt(2) = 5.66 px along each axis
    assert [c.target(a, (30.5, 20.5)) for a in range(4, 8)] == [(36, 14), (36, 26), (24, 26), (24, 14)]
    for dx, dy in c.directions:
        assert np.hypot(dx, dy) == pytest.approx(1.0)
    goals = [(30, 0), (50, 20), (30, 40), (0, 20), (50, 0), (50, 40), (10, 40), (10, 0)]
    assert [c.action_for((30, 20), g) for g in goals] == list(range(8))
    assert [c.action_for((30, 20), g) for g in ((35, 1), (40, 1), (31, 40))] == [0, 4, 2]  # within 22.5 degrees
    assert [four.action_for((30, 20), g) for g in goals[4:]] == [0, 1, 2, 0]  # ties: the first
    with pytest.raises(ValueError, match="directions"):
        CompassActions(8.0, directions=6)


def _screen_with(self_xy, neutral_xy=None):
    screen = np.zeros((27, 64, 64), np.int32)
    x, y = self_xy
    screen[ob.PLAYER_RELATIVE, y:y + 2, x:x + 2] = ob.SELF  # a 2 x 2 marine: centre (x + 1, y + 1)
    if neutral_xy is not None:
        screen[ob.PLAYER_RELATIVE, neutral_xy[1], neutral_xy[0]] = ob.NEUTRAL
    return screen


@pytest.mark.parametrize("self_xy", [(3, 3), (59, 43), (30, 20), (4, 40)])
def test_egocentric_puts_the_army_at_the_centre_cell(self_xy):
    ego = ob.Egocentric(21, 29).bind(ob.ScreenGeometry(64))
    obs = ego({"feature_screen": _screen_with(self_xy)})
    assert obs.shape == (3, 21, 29) and obs.dtype == np.uint8 and ego.space.contains(obs)
    assert obs[0, 10, 14] == 1 and obs[0].sum() <= 4  # self, centred; 2 x 2 px within 4 x 4 px cells
    assert obs[1:].sum() == 0


@pytest.mark.parametrize("offset", [(0, 0), (8, 0), (-8, 4), (20, -12), (-40, 30), (56, -40)])
def test_egocentric_keeps_the_targets_offset_up_to_the_cell(offset):
    ego = ob.Egocentric(21, 29, channels=["neutral", "self"]).bind(ob.ScreenGeometry(64))
    cell_w, cell_h = 2 * 58 / 29, 2 * 42 / 21  # 4 x 4 px
    for army in ((30, 20), (10, 30), (50, 8)):
        beacon = (army[0] + 1 + offset[0], army[1] + 1 + offset[1])  # pixel at that offset from the centre
        if not ob.ScreenGeometry(64).contains(*beacon):
            continue
        obs = ego({"feature_screen": _screen_with(army, beacon)})
        (row,), (col,) = np.nonzero(obs[0])
        assert (col, row) == (int(np.floor((offset[0] + 0.5) / cell_w + 14.5)),
                              int(np.floor((offset[1] + 0.5) / cell_h + 10.5)))


def test_egocentric_window_holds_every_playable_pixel_and_marks_walls():
    g = ob.ScreenGeometry(64)
    ego = ob.Egocentric(21, 29, channels=["playable"]).bind(g)
    for army in ((3, 3), (59, 43), (3, 43), (59, 3)):
        obs = ego({"feature_screen": _screen_with(army)})
        assert obs[0].sum() >= (42 // 4) * (58 // 4)  # the whole playable area stays in the window
    centre = ego({"feature_screen": _screen_with((30, 22))})[0]
    assert not centre[10].all() and centre[10, 14] == 1  # walls left and right of the centre
    with pytest.raises(ValueError, match="channels"):
        ob.Egocentric(channels=["walls"])
    empty = ob.Egocentric().bind(g)({"feature_screen": np.zeros((27, 64, 64), np.int32)})
    assert empty.sum() == 0  # no army: centred on the playable area, nothing to show


def test_egocentric_hp_channel_keeps_the_highest_level():
    screen = _screen_with((30, 20), (40, 20))
    screen[ob.HP_RATIO, 20, 40] = 255
    screen[ob.HP_RATIO, 20, 41] = 128  # same 4 x 4 px cell
    ego = ob.Egocentric(channels=["neutral", "hp"], hp_levels=4).bind(ob.ScreenGeometry(64))
    obs = ego({"feature_screen": screen})
    assert obs[1].max() == 4 and ego.space.high.max() == 4 and ego.space.contains(obs)
