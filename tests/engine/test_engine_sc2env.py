"""The pysc2 facade: structures, actions, validation, pysc2's own agents and run_loop."""

from __future__ import annotations

import numpy as np
import pytest
from pysc2.agents import random_agent, scripted_agent
from pysc2.env import environment, run_loop, sc2_env
from pysc2.lib import actions, features
from pysc2.tests import dummy_observation

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from sc2hrl.engine import EmbeddedSC2Env, make_env, units

pytestmark = pytest.mark.sc2
F = actions.FUNCTIONS


def test_constructor_takes_sc2env_arguments():
    aif = sc2_env.AgentInterfaceFormat(feature_dimensions=sc2_env.Dimensions(screen=32, minimap=16),
                                       use_feature_units=True)
    env = EmbeddedSC2Env(map_name="DefeatRoaches", players=[sc2_env.Agent(sc2_env.Race.terran)],
                         agent_interface_format=[aif], step_mul=8, game_steps_per_episode=0,
                         random_seed=1, visualize=False)
    ts = env.reset()[0]
    assert ts.observation.feature_screen.shape == (27, 32, 32)
    assert ts.observation.feature_minimap.shape == (11, 16, 16)
    assert ts.observation.feature_units.shape[1] == len(features.FeatureUnit)


def test_unknown_map():
    with pytest.raises(ValueError, match="known maps"):
        make_env("Simple64")


def test_observation_matches_pysc2_decoded_structure():
    env = make_env("CollectMineralShards", screen_size=84, minimap_size=64, random_seed=0,
                   use_feature_units=True)
    obs = env.reset()[0].observation
    feats = features.Features(env._aif, map_size=features.point.Point(64, 64))
    ref = feats.transform_obs(dummy_observation.Builder(feats.observation_spec()).build())
    spec = env.observation_spec()[0]
    assert set(obs) == set(spec)
    for key in spec:
        if key in ("map_name",):
            continue
        a = np.asarray(obs[key])
        assert a.ndim == len(spec[key]), key
        for got, want in zip(a.shape, spec[key]):
            assert want == 0 or got == want, key
        if key in ref:
            assert a.dtype == np.asarray(ref[key]).dtype, key
    assert obs.feature_screen.player_relative.dtype == np.int32
    assert (obs.feature_screen.unit_type == units.GAME_TYPE[units.SHARD]).any()
    assert obs.score_cumulative.score == 0 and obs.game_loop[0] == 0


def test_timesteps_and_episode_end():
    env = make_env("MoveToBeacon", random_seed=0)
    ts = env.reset()[0]
    assert ts.step_type == environment.StepType.FIRST and ts.reward == 0 and ts.discount == 0
    n = 0
    while not ts.last():
        ts = env.step([F.no_op()])[0]
        n += 1
        assert ts.step_type in (environment.StepType.MID, environment.StepType.LAST)
    assert n == 240 and ts.discount == 0 and ts.observation.game_loop[0] == 1920
    assert env.step([F.no_op()])[0].first()  # a step after LAST starts a new episode


def test_shorter_episode_limit_keeps_discount():
    env = make_env("MoveToBeacon", random_seed=0, game_steps_per_episode=80)
    env.reset()
    steps = [env.step([F.no_op()])[0] for _ in range(10)]
    assert steps[-1].last() and steps[-1].discount == 1.0


def test_world_to_screen_mapping_and_available_actions():
    env = make_env("MoveToBeacon", screen_size=64, random_seed=2)
    obs = env.reset()[0].observation
    x, y = env.world.pos[0, 0]
    px, py = int(np.floor((x - 33) * 64 / 24 + 32)), int(np.floor((25 - y) * 64 / 24 + 32))
    assert obs.feature_screen.player_relative[py, px] == 1
    assert obs.feature_screen.unit_type[py, px] == 48
    assert obs.feature_screen.unit_hit_points[py, px] == 45
    assert obs.feature_screen.selected[py, px] == 0
    assert sorted(obs.available_actions) == [0, 1, 2, 3, 4, 7]
    obs = env.step([F.select_army("select")])[0].observation
    assert {12, 13, 274, 331, 332, 333, 334, 451, 452, 453} <= set(obs.available_actions)
    assert obs.feature_screen.selected[py, px] == 1
    assert obs.single_select[0].unit_type == 48 and len(obs.multi_select) == 0


def test_invalid_calls_raise_value_error_and_leave_the_world_alone():
    env = make_env("MoveToBeacon", random_seed=3)
    env.reset()
    pos = env.world.pos.copy()
    for call in (F.Move_screen("now", (3, 3)),  # not available: nothing selected
                 actions.FunctionCall(7, []),  # wrong number of arguments
                 actions.FunctionCall(7, [[5]]),  # out of range
                 actions.FunctionCall(2, [[0], [64, 3]]),  # off the screen
                 actions.FunctionCall(9999, [])):
        with pytest.raises(ValueError):
            env.step([call])
    np.testing.assert_array_equal(pos, env.world.pos)
    assert env.world.game_loop[0] == 0


def test_select_point_modes_and_control_groups():
    env = make_env("DefeatRoaches", random_seed=4, use_feature_units=True)
    obs = env.reset()[0].observation
    assert len(obs.multi_select) == 9
    mar = [u for u in obs.feature_units if u.alliance == 1]
    obs = env.step([F.select_point("select", (mar[0].x, mar[0].y))])[0].observation
    assert len(obs.single_select) == 1
    obs = env.step([F.select_point("toggle", (mar[1].x, mar[1].y))])[0].observation
    assert len(obs.multi_select) == 2
    obs = env.step([F.select_control_group("set", 3)])[0].observation
    assert tuple(obs.control_groups[3]) == (48, 2)
    obs = env.step([F.select_point("select_all_type", (mar[0].x, mar[0].y))])[0].observation
    assert len(obs.multi_select) == 9
    obs = env.step([F.select_control_group("recall", 3)])[0].observation
    assert len(obs.multi_select) == 2
    obs = env.step([F.select_unit("deselect", 0)])[0].observation
    assert len(obs.single_select) == 1
    obs = env.step([F.select_rect("select", (0, 0), (63, 63))])[0].observation
    assert len(obs.multi_select) == 9


def test_attack_screen_on_a_friend_attacks_it():
    env = make_env("CollectMineralShards", random_seed=5, use_feature_units=True)
    obs = env.reset()[0].observation
    a, b = [u for u in obs.feature_units if u.alliance == 1]
    env.step([F.select_point("select", (a.x, a.y))])
    for _ in range(30):
        obs = env.step([F.Attack_screen("now", (b.x, b.y))])[0].observation
        b = [u for u in obs.feature_units if u.alliance == 1][-1]
        if b.health < 45:
            break
    assert min(u.health for u in obs.feature_units if u.alliance == 1) < 45


def test_same_seed_same_episode():
    def run():
        env = make_env("CollectMineralShards", random_seed=42)
        agent = scripted_agent.CollectMineralShards()
        agent.setup(env.observation_spec()[0], env.action_spec()[0])
        ts, frames = env.reset()[0], []
        for _ in range(60):
            frames.append(ts.observation.feature_screen.copy())
            ts = env.step([agent.step(ts)])[0]
        return np.stack(frames)

    np.testing.assert_array_equal(run(), run())


@pytest.mark.parametrize("map_name,agent_cls,min_score,feature_units", [
    ("MoveToBeacon", scripted_agent.MoveToBeacon, 15, False),
    ("CollectMineralShards", scripted_agent.CollectMineralShards, 50, False),
    ("CollectMineralShards", scripted_agent.CollectMineralShardsFeatureUnits, 50, True),
    ("DefeatRoaches", scripted_agent.DefeatRoaches, 0, False),
])
def test_pysc2_scripted_agents_run_unmodified(map_name, agent_cls, min_score, feature_units):
    env = make_env(map_name, random_seed=0, use_feature_units=feature_units)
    agent = agent_cls()
    run_loop.run_loop([agent], env, max_episodes=1)
    assert agent.episodes == 1 and agent.reward >= min_score


@pytest.mark.parametrize("map_name", ["MoveToBeacon", "CollectMineralShards", "DefeatRoaches",
                                      "ComplexDomain"])
def test_pysc2_random_agent_runs(map_name):
    np.random.seed(0)
    env = make_env(map_name, random_seed=0, use_feature_units=True)
    agent = random_agent.RandomAgent()
    run_loop.run_loop([agent], env, max_frames=150)
    assert agent.steps == 150


def test_render_rgb_and_gif(tmp_path):
    from sc2hrl.engine.render import save_gif

    env = make_env("DefeatRoaches", random_seed=0)
    env.reset()
    frames = [env.render_rgb(96) for _ in range(3) if env.step([F.no_op()])]
    assert frames[0].shape == (96, 96, 3) and frames[0].dtype == np.uint8
    path = save_gif(frames, tmp_path / "ep.gif")
    assert path.stat().st_size > 0


def test_non_square_screen_84x64():
    aif = sc2_env.AgentInterfaceFormat(feature_dimensions=sc2_env.Dimensions(screen=(84, 64), minimap=64),
                                       use_feature_units=True)
    env = EmbeddedSC2Env(map_name="MoveToBeacon", agent_interface_format=aif, random_seed=1)
    obs = env.reset()[0].observation
    assert obs.feature_screen.shape == (27, 64, 84)
    x, y = env.world.pos[0, 0]
    px, py = int(np.floor((x - 33) * 84 / 24 + 42)), int(np.floor((25 - y) * 64 / 24 + 32))
    assert obs.feature_screen.player_relative[py, px] == 1
    marine = [u for u in obs.feature_units if u.alliance == 1][0]
    assert (marine.x, marine.y) == (px, py)
    env.step([F.select_army("select")])
    env.step([F.Move_screen("now", (83, 0))])
    with pytest.raises(ValueError):
        env.step([F.Move_screen("now", (84, 0))])
