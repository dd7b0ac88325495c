"""Stutter-stepping on DefeatRoaches: the grid's retreat, the weapon-ready channel and KiteExpert."""

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from sc2hrl.agents.minigame_experts import KiteExpert
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.engine.units import SELF
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.channels import weapon as wc
from sc2hrl.envs.observations import ScreenGeometry
from sc2hrl.envs.view import see
from sc2hrl.loops.rollout import split_infos
from sc2hrl.wiring.envs import build_env, build_vector_env
from sc2hrl.wiring.skills import minigame_parts
from tests.conftest import ROOT

register_configs()
KITE = ["experiment=ablations/dqn_fast_dr", "reward=combat", "env.step_mul=2", "action_space.noop=true",
        "action_space.retreat=true", "env.channels=[weapon]", "env.use_feature_units=true",
        "env.expert._target_=sc2hrl.agents.minigame_experts.KiteExpert"]


def compose_train(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("train", overrides=list(overrides))


def kite_grid():
    return GridActions(20, 20, "Attack_screen", noop=True, retreat=True).bind(ScreenGeometry(64))


def test_the_retreat_is_the_last_action_a_move_away_from_the_enemies():
    grid = kite_grid()
    assert grid.n == 402 and grid.retreat_index == 401 and grid.needs_enemies and not grid.needs_army
    assert grid.function_of(401) == SCREEN_FUNCTIONS["Move_screen"] and grid.function_of(0) == SCREEN_FUNCTIONS["Attack_screen"]
    assert grid.target(400, (32.0, 30.0)) is None  # the no-op
    assert grid.target(401, (32.0, 30.0), (42.0, 30.0)) == (24, 30)  # 8 pixels straight away
    assert grid.target(401, (32.0, 30.0), (32.0, 20.0)) == (32, 38)
    assert grid.target(401, (32.0, 30.0)) is None and grid.target(401, None, (1.0, 1.0)) is None
    # at the left wall the step back slides along it, towards the area's centre (screen y grows down)
    x0, y0, x1, y1 = grid.geometry.edges
    x, y = grid.target(401, (x0 + 2.0, 22.0), (x0 + 12.0, 22.0))
    assert x == int(x0 + 2.0) and y == 30 and grid.geometry.contains(x, y)
    assert GridActions(20, 20).n == 400 and GridActions(20, 20).retreat_index is None
    with pytest.raises(ValueError, match="retreat_length"):
        GridActions(20, 20, retreat=True, retreat_length=0)


def test_the_batched_core_retreats_its_squad_and_the_channel_shows_the_weapons_cooling():
    env = see(BatchedMinigameEnv("DefeatRoaches", 2, seed=5, step_mul=2, action_space=kite_grid()), ["weapon"])
    obs, info = env.reset(seed=5)
    assert obs.shape == (2, 2, 64, 64) and env.single_observation_space.shape == (2, 64, 64)
    assert (obs[:, 1] == wc.LEVELS).all()  # every weapon ready at the start
    for w, units in enumerate(info["units"]):
        full = env.unwrapped.feature_units(w)
        assert units.shape == (len(full), 5) and np.array_equal(units[:, wc.ALLIANCE], full[:, 1])
    world = env.unwrapped.world

    def centres():
        own = [world.pos[w, world.own_army()[w], :2].mean(axis=0) for w in range(2)]
        enemy = [world.pos[w, (world.alliance[w] == 4) & world.alive[w], :2].mean(axis=0) for w in range(2)]
        return np.array(own), np.array(enemy)

    own0, enemy0 = centres()
    for _ in range(6):  # 12 game loops: 1.7 world units at the marines' speed
        obs, *_ = env.step(np.full(2, 401))
    own1, enemy1 = centres()
    assert np.allclose(enemy0, enemy1)  # the roaches stand
    assert (np.linalg.norm(own1 - own0, axis=1) > 1.0).all()  # the squad walks (along the wall, it starts at one)
    assert (np.linalg.norm(own1 - enemy1, axis=1) >= np.linalg.norm(own0 - enemy0, axis=1)).all()  # not closer
    levels = set()
    for _ in range(40):  # attack the roaches' centre: volleys, then cooling weapons
        obs, _, _, _, info = env.step(np.full(2, 210))
        assert (obs[:, 1] == obs[:, 1, :1, :1]).all()  # one value over the whole screen
        levels |= set(obs[:, 1, 0, 0].tolist())
    assert levels > {wc.LEVELS} and min(levels) < wc.LEVELS


def test_one_env_reads_the_cooldowns_from_feature_units_as_the_batched_core_builds_them():
    cfg = compose_train(*KITE)
    env = build_env(cfg)
    obs, info = env.reset(seed=0)
    assert obs.shape[0] == env.observation_space.shape[0] and (obs[-1] == wc.LEVELS).all()
    assert info["units"].shape[1] == 5 and (info["units"][:, wc.ALLIANCE] == SELF).sum() == 9
    for _ in range(30):
        obs, _, _, _, info = env.step(int(env.unwrapped.actions.action_for(None, info["enemy_xy"])))
    own = info["units"][info["units"][:, wc.ALLIANCE] == SELF]
    assert obs[-1, 0, 0] == wc.ready_level(info["units"]) == np.floor(4 * np.mean(own[:, wc.COOLDOWN] <= 0))
    with pytest.raises(ValueError, match="use_feature_units"):
        build_env(compose_train(*KITE, "env.use_feature_units=false")).reset(seed=0)


def test_the_level_is_the_floor_so_half_the_weapons_ready_is_a_level_of_its_own():
    def units(ready, cooling):
        return np.array([[1, 0, 0, 45, 0]] * ready + [[1, 0, 0, 45, 7]] * cooling + [[4, 9, 9, 145, 3]], float)

    assert [wc.ready_level(units(k, 9 - k)) for k in range(10)] == [0, 0, 0, 1, 1, 2, 2, 3, 3, 4]
    assert wc.ready_level(units(4, 5)) < 2 <= wc.ready_level(units(5, 4))  # KiteExpert's threshold: half
    assert wc.ready_level(units(7, 7)) == 2 and wc.ready_level(units(0, 0)) == 0


def test_kite_expert_steps_back_while_most_weapons_cool_with_a_roach_near_else_attacks_the_soonest_kill():
    grid, expert = kite_grid(), KiteExpert()
    per = 64 / 24  # pixels per world unit
    marines = [[1, 20 + i, 30, 45, 0] for i in range(4)]
    roaches = [[4, 20 + 5 * per, 30, 145, 0], [4, 40, 40, 10, 0]]  # one 5 world units away, one far and weak
    info = {"action_space": grid, "units": np.array(marines + roaches, float), "army_xy": (21.5, 30.5)}
    weak_far = grid.action_for(None, (40.5, 40.5))
    assert expert(None, info) == weak_far  # all weapons ready: attack (the far one dies soonest: 10 hp / 0.5)
    info["units"][:3, wc.COOLDOWN] = 5  # 3 of 4 weapons cooling, a roach within 5.5: step back
    assert expert(None, info) == grid.retreat_index
    assert expert.choices(info) == (grid.retreat_index, weak_far)  # the click it would make, kept apart
    info["units"][4, :3] = [4, 60, 60]
    info["units"][5, :3] = [4, 60, 62]
    info["units"][4:, wc.HEALTH] = [100, 120]  # no roach near: keep attacking, the weaker one
    assert expert(None, info) == grid.action_for(None, (60.5, 60.5))
    info["units"][4, :3] = [4, 20 + 5 * per, 30]  # near and full: the soonest kill now (4 marines in range)
    info["units"][4:, wc.HEALTH] = [40, 30]
    info["units"][:4, wc.COOLDOWN] = 0  # every weapon ready again
    assert expert(None, info) == grid.action_for(None, (20 + 5 * per + 0.5, 30.5))
    assert KiteExpert(target="weakest")(None, info) == grid.action_for(None, (60.5, 62.5))  # the fewest hp
    with pytest.raises(ValueError, match="unknown target"):
        KiteExpert(target="nearest")
    with pytest.raises(ValueError, match="retreat=true"):
        expert(None, {"action_space": GridActions(20, 20), "units": info["units"]})


def test_a_batched_kite_run_composes_with_two_extra_q_values_and_its_expert_plays():
    cfg = compose_train(*KITE, "env.num_envs=4", "replay.capacity=1000", "agent.supervised_episodes=4")
    assert cfg.network.extra_actions == 2
    assert compose_train("experiment=ablations/dqn_fast_dr", "action_space.noop=true").network.extra_actions == 1
    envs = build_vector_env(cfg)
    obs, info = envs.reset(seed=0)
    assert obs.shape == (4, 3, 20, 20)  # the enemies' and own channels, the weapons
    expert = KiteExpert()
    acts = [expert(o, i) for o, i in zip(obs, split_infos(info, 4))]
    assert all(0 <= a < 402 for a in acts)
    with pytest.raises(ConfigError, match="weapon"):
        minigame_parts(cfg)
