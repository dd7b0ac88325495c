"""MinigameEnv on the embedded engine: check_env, compass distances, selection, episodes, experts."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sc2hrl.agents import minigame_experts as experts
from sc2hrl.envs.action_spaces import CompassActions, GridActions, ScreenActions
from sc2hrl.envs.maps import MINIGAMES
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.observations import Egocentric, UnitChannels

SPEED_PX = 2.25 / 16 * 8 * 64 / 24  # marine speed per agent step at step_mul 8, screen 64: 3 px


def test_the_env_layer_takes_its_maps_from_the_engine_and_its_per_map_rules_name_known_ones():
    from sc2hrl.engine import MAP_NAMES
    from sc2hrl.envs import maps, objectives
    from sc2hrl.envs.observations import TARGETS

    assert list(MINIGAMES) == list(MAP_NAMES)
    assert set(maps.TARGETS) | set(maps.OBJECTIVES) <= set(MAP_NAMES)  # no rule for a map the engine lacks
    assert {g.target for g in MINIGAMES.values()} <= set(TARGETS)
    assert {g.objective for g in MINIGAMES.values()} - {None} <= set(objectives.OBJECTIVES)


@pytest.mark.parametrize("env_id", [g.env_id for g in MINIGAMES.values()])
def test_registered_ids_pass_check_env(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs) and env.observation_space.dtype == np.uint8


def test_multi_channel_observation_passes_check_env():
    check_env(make_minigame("ComplexDomain", observation=UnitChannels(32, 32)), skip_render_check=True)


def test_egocentric_observation_passes_check_env_and_follows_the_marine():
    env = make_minigame("MoveToBeacon", observation=Egocentric(21, 29), action_space=CompassActions(8.0, directions=8))
    check_env(env, skip_render_check=True)
    obs, info = env.reset(seed=4)
    expert = experts.MoveToBeaconExpert()
    for _ in range(30):
        assert obs[0, 10, 14] == 1  # the marine: always the centre cell
        (rows, cols) = np.nonzero(obs[1])  # the beacon, at its offset from the marine (4 x 4 px cells)
        dx, dy = np.subtract(info["target_xy"], info["army_xy"])
        assert abs(cols.mean() - 14.5 - dx / 4) <= 1.5 and abs(rows.mean() - 10.5 - dy / 4) <= 1.5
        obs, _, _, _, info = env.step(expert(obs, info))


def test_first_action_when_unselected_is_valid():
    env = make_minigame("MoveToBeacon", action_space=GridActions(20, 20))
    _, info = env.reset(seed=3)
    assert 331 not in env.sc2_env.reset()[0].observation["available_actions"]  # the marine starts unselected
    _, info = env.reset(seed=3)
    start = np.array(info["army_xy"])
    _, _, _, _, info = env.step(0)  # Move_screen to the top-left cell
    assert info["selected_first"] and info["target_pixel"] == (4, 4)
    assert np.linalg.norm(np.array(info["army_xy"]) - start) > 1.5  # it moved in the same step
    _, _, _, _, info = env.step(0)
    assert not info["selected_first"]


@pytest.mark.parametrize("length,expected", [(2.0, 2.0), (8.0, SPEED_PX)])
def test_compass_moves_the_marine_the_expected_distance(length, expected):
    """A short move arrives (``length`` px per step); a long one is limited by the marine's speed."""
    env = make_minigame("MoveToBeacon", action_space=CompassActions(length))
    _, info = env.reset(seed=1)
    x, y = info["army_xy"]
    action = 1 if x < 32 else 3  # towards the far side: no edge within 4 steps
    env.step(action)  # selection + the first move (accelerating from rest)
    xs = []
    for _ in range(4):
        _, _, _, _, info = env.step(action)
        xs.append(info["army_xy"][0])
        assert abs(info["army_xy"][1] - y) < 0.75  # a horizontal move
    steps = np.abs(np.diff(xs))
    assert steps.mean() == pytest.approx(expected, abs=0.5)


def test_episode_runs_out_of_time_as_truncation():
    env = make_minigame("MoveToBeacon")
    env.reset(seed=0)
    n, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(env.action_space.sample())
        n += 1
    assert truncated and not terminated and n == 240 and info["game_loop"] >= 1920


def test_score_is_reported_apart_from_the_shaped_reward():
    env = make_minigame("MoveToBeacon", action_space=ScreenActions())
    from sc2hrl.envs.rewards import Distance

    env.set_reward(Distance())
    obs, info = env.reset(seed=0)
    expert = experts.MoveToBeaconExpert()
    rewards, scores = [], []
    for _ in range(60):
        obs, r, *_, info = env.step(expert(obs, info))
        rewards.append(r), scores.append(info["score"])
    assert sum(scores) >= 3 and sum(rewards) < sum(scores)  # distance penalties make the return smaller


@pytest.mark.parametrize("map_name,space,expert,minimum", [
    ("MoveToBeacon", CompassActions(8.0), experts.MoveToBeaconExpert(), 15),
    ("MoveToBeacon", CompassActions(8.0, directions=8), experts.MoveToBeaconExpert(), 22),  # measured 24
    ("MoveToBeacon", GridActions(20, 20), experts.MoveToBeaconExpert(), 20),
    ("CollectMineralShards", GridActions(20, 20), experts.NearestShardExpert(), 50),
    ("DefeatRoaches", GridActions(20, 20, "Attack_screen"), experts.FocusFireExpert(), 20),
    ("ComplexDomain", GridActions(20, 20, "Attack_screen"), experts.NearestObjectiveExpert(), 10),
])
def test_scripted_experts_score_well_through_the_action_spaces(map_name, space, expert, minimum):
    env = make_minigame(map_name, action_space=space)
    obs, info = env.reset(seed=0)
    score, done = 0.0, False
    while not done:
        obs, _, terminated, truncated, info = env.step(expert(obs, info))
        score += info["score"]
        done = terminated or truncated
    assert score >= minimum
