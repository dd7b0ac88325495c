"""action_space.snap_to_enemy: an Attack_screen click lands on the enemy pixel nearest to its cell's centre."""

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from sc2hrl.config.store import register_configs
from sc2hrl.engine import units
from sc2hrl.engine.core import ATTACK_MOVE, ATTACK_UNIT
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.observations import ENEMY, PLAYER_RELATIVE, ScreenGeometry
from sc2hrl.wiring.envs import build_batched_env, build_env
from tests.conftest import ROOT

ROACHES = ("experiment=ablations/skill_roaches_dqfd", "action_space.snap_to_enemy=true")


def compose_train(*overrides):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("train", overrides=list(overrides))


def test_a_click_near_an_enemy_pixel_lands_on_it_and_one_far_from_every_enemy_on_its_cell():
    grid = GridActions(20, 20, function="Attack_screen", snap=True).bind(ScreenGeometry(64))
    plain = GridActions(20, 20, function="Attack_screen").bind(ScreenGeometry(64))
    screen = np.zeros((17, 64, 64), np.int32)
    centre = plain.target(7 * 20 + 9, None)
    ex, ey = centre[0] + 2, centre[1] + 1  # an enemy pixel inside a cell's side of the centre, in another cell
    screen[PLAYER_RELATIVE, ey, ex] = ENEMY
    assert plain.action_for(None, (ex + 0.5, ey + 0.5)) != 7 * 20 + 9
    assert grid.target(7 * 20 + 9, None, None, screen) == (ex, ey)
    assert grid.target(0, None, None, screen) == plain.target(0, None)  # far away: the cell's centre
    assert grid.target(7 * 20 + 9, None) == centre  # no screen: the centre
    assert grid.needs_screen and not plain.needs_screen
    with pytest.raises(ValueError, match="Attack_screen"):
        GridActions(20, 20, function="Move_screen", snap=True)


def test_a_click_beside_a_roach_orders_the_squad_onto_it_on_the_batched_core():
    """Without the snap a click on a cell beside a roach's is an attack-move; with it an order on the roach."""
    for snap, order in ((False, ATTACK_MOVE), (True, ATTACK_UNIT)):
        cfg = compose_train("experiment=ablations/skill_roaches_dqfd", f"action_space.snap_to_enemy={snap}")
        envs = build_batched_env(cfg, 1)
        envs.reset(seed=7)
        base = envs.unwrapped
        grid, world = base.actions, base.world
        enemy = world.alive[0] & (world.alliance[0] == units.ENEMY)
        screen = base.screen(0)
        ys, xs = np.nonzero(screen[PLAYER_RELATIVE] == ENEMY)
        cell = grid.action_for(None, (xs[0] + 0.5, ys[0] + 0.5))
        beside = next(c for c in (cell + 1, cell - 1, cell + 20, cell - 20)
                      if not (screen[PLAYER_RELATIVE][grid.target(c, None)[::-1]] == ENEMY)
                      and grid.snapped(c, screen) is not None)
        envs.step(np.array([beside]))
        marines = world.alive[0] & (world.kind[0] == units.MARINE)
        assert enemy.any() and (world.okind[0, marines, 0] == order).all(), snap


def test_the_facade_and_the_batched_core_play_the_same_snapped_episode():
    cfg = compose_train(*ROACHES, "env.batched=false", "env.num_envs=1")
    one, batched = build_env(cfg), build_batched_env(compose_train(*ROACHES), 1)
    o1, _ = one.reset(seed=20001)
    ob, _ = batched.reset(seed=20001)
    rng = np.random.default_rng(0)
    for t in range(30):
        a = int(rng.integers(400))
        o1, r1, te1, tr1, _ = one.step(a)
        ob, rb, teb, trb, _ = batched.step(np.array([a]))
        assert np.array_equal(o1, ob[0]) and r1 == pytest.approx(float(rb[0])), t
        if te1 or tr1:
            break


def test_a_snapping_skill_clicks_where_its_env_would(tmp_path):
    from sc2hrl.envs.observations import ScreenGeometry as Geometry
    from sc2hrl.wiring.skills import array_skills
    from tests.conftest import SKILL_TINY, run_entry

    run = tmp_path / "roaches"
    run_entry("train.py", *ROACHES, *SKILL_TINY, f"hydra.run.dir={run}")
    skill = array_skills([run], [], "latest", 40, 0.0, Geometry(64), "cpu", 0)[0]
    env = build_env(compose_train(*ROACHES, "env.batched=false", "env.num_envs=1"))
    env.reset(seed=3)
    screen = env.unwrapped.screen()
    index = int(skill.choose(skill.observation({"feature_screen": screen})[None])[0])
    (function, pixel), = skill.act_batch([{"screen": screen, "army_xy": None}])
    assert pixel == env.unwrapped.actions.target(index, None, None, screen)


def test_the_target_channel_follows_the_roach_a_snapped_click_lands_on_alike_on_the_facade_and_the_core():
    """A click on a cell beside a roach's lands on it and the target channel marks it (unsnapped, such a
    click is an attack-move and clears the mark: test_a_click_beside_a_roach_orders_the_squad_onto_it...);
    the façade and a one-world batched core play the same episode, marks included."""
    kite = ("experiment=ablations/dqfd_dr_kite", "action_space.snap_to_enemy=true")
    one = build_env(compose_train(*kite, "env.batched=false", "env.num_envs=1"))
    batched = build_batched_env(compose_train(*kite), 1)
    o1, _ = one.reset(seed=20002)
    ob, _ = batched.reset(seed=20002)
    grid, beside, marked = one.unwrapped.actions, 0, 0
    rng = np.random.default_rng(1)
    for t in range(60):
        screen = one.unwrapped.screen()
        ys, xs = np.nonzero(screen[PLAYER_RELATIVE] == ENEMY)
        a, near = int(rng.integers(400)), False
        if len(xs) and t % 3 == 0:  # beside a roach pixel: a cell next to the one that holds it
            cell = grid.action_for(None, (xs[0] + 0.5, ys[0] + 0.5))
            near = [c for c in (cell + 1, cell - 1, cell + 20, cell - 20, cell + 21, cell - 21, cell + 19, cell - 19)
                    if 0 <= c < 400 and grid.snapped(c, screen) is not None
                    and np.hypot(xs + 0.5 - grid.cell_center(c)[0], ys + 0.5 - grid.cell_center(c)[1]).min() > 2.0]
            a, near = (near[0], True) if near else (a, False)
        o1, r1, te1, tr1, _ = one.step(a)
        ob, rb, _, _, _ = batched.step(np.array([a]))
        assert np.array_equal(o1, ob[0]) and r1 == pytest.approx(float(rb[0])), t
        beside += near
        marked += near and bool(o1[-1].any())
        if te1 or tr1:
            break
    assert beside >= 5 and marked >= beside - 1  # each click beside a roach marked it (one may have killed it)
