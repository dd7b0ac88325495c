"""sc2hrl.envs.channels: the Channel protocol, the one wrapper for single and vector envs, the registry,
and the upgrade of run directories written when channels were action-space flags."""

import numpy as np
import pytest
from omegaconf import OmegaConf

from sc2hrl.config.run_config import load_run_config
from sc2hrl.envs import channels as ch
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.objectives import ObjectiveChannels
from sc2hrl.envs.view import see
from sc2hrl.wiring.envs import build_env
from tests.test_config import compose_train


class SelectedCount(ch.Channel):
    """A channel written for this test: one plane holding the number of selected pixels (clipped)."""

    high = 255

    def __init__(self, base, num_worlds, clip=255):
        super().__init__(base, num_worlds)
        self.clip, self.resets, self.actions = clip, [], []

    def reset(self, w):
        self.resets.append(w)

    def before_step(self, w, action):
        self.actions.append((w, action))

    def draw(self, w, info):
        info["selected_pixels"] = int((self.base.screen(w)[7] > 0).sum())
        return np.full((1, *self.shape), min(info["selected_pixels"], self.clip), np.uint8)


@pytest.fixture
def registered(monkeypatch):
    monkeypatch.setitem(ch.CHANNELS, "selected_count", SelectedCount)


def test_a_new_channel_is_one_class_and_one_registry_line_for_both_envs(registered):
    grid = GridActions(20, 20)
    single = see(make_minigame("MoveToBeacon", action_space=grid, observation=ObjectiveChannels("beacon", 20, 20)),
                 [{"name": "selected_count", "clip": 9}])
    vector = see(BatchedMinigameEnv("MoveToBeacon", 3, action_space=GridActions(20, 20),
                                    observation=ObjectiveChannels("beacon", 20, 20), seed=0), ["selected_count"])
    obs, info = single.reset(seed=0)
    assert obs.shape == (3, 20, 20) and single.observation_space.contains(obs) and single.channels[0].clip == 9
    assert obs[2].max() == min(info["selected_pixels"], 9)
    obs, _, _, _, info = single.step(5)
    assert single.channels[0].actions == [(0, 5)] and "selected_pixels" in info
    obs, infos = vector.reset(seed=0)
    assert obs.shape == (3, 3, 20, 20) and vector.single_observation_space.shape == (3, 20, 20)
    assert len(infos["selected_pixels"]) == 3  # one entry per world
    vector.step(np.array([1, 2, 3]))
    assert vector.channels[0].actions == [(0, 1), (1, 2), (2, 3)]
    vector.reset(options={"reset_mask": np.array([False, True, False])})
    assert vector.channels[0].resets == [0, 1, 2, 1]  # a partial reset resets its worlds' channels only


def test_entries_are_checked_by_name_option_and_combination():
    env = make_minigame("DefeatRoaches", action_space=GridActions(20, 20, "Attack_screen"),
                        observation=ObjectiveChannels("enemies", 20, 20))
    with pytest.raises(ValueError, match="unknown channel 'ordr'"):
        see(env, ["ordr"])
    with pytest.raises(ValueError, match="names 'order' twice"):
        see(env, ["order", "order"])
    with pytest.raises(ValueError, match="order: .*unexpected keyword"):
        see(env, [{"name": "order", "reach": 3}])
    view = see(env, ["order", "weapon", "target"])  # stacked in the order listed
    assert [type(c).__name__ for c in view.channels] == ["OrderChannel", "WeaponChannel", "TargetChannel"]
    assert [view.channel_index(c) for c in view.channels] == [2, 3, 4]
    with pytest.raises(ValueError, match="needs a minigame env"):
        build_env(compose_train("env=cartpole", "+env.channels=[order]"))


OLD_RUN = """
seed: 0
env:
  _target_: sc2hrl.envs.minigame.make_minigame
  map_name: CollectMineralShards
  use_feature_units: true
  target: unclaimed_neutral
  observation: {_target_: sc2hrl.envs.objectives.ObjectiveChannels, objective: shards, height: 20, width: 20}
action_space:
  _target_: sc2hrl.envs.action_spaces.grid
  _partial_: true
  rows: 20
  cols: 20
  order_channel: true
  per_unit: true
  turn_channels: distance
  turn_reach: 12
  mask_own_cell: true
  weapon_channel: false
  target_channel: false
reward: {_target_: sc2hrl.envs.parts.identity, _partial_: true}
agent:
  _target_: sc2hrl.agents.hdrln.HDRLNAgent.from_spec
  skills: {_target_: sc2hrl.build.skills.build_skills, _partial_: true, kind: array, runs: []}
"""


def test_a_run_directory_of_the_flag_layout_loads_as_channels(tmp_path):
    """A saved config of the old layout (the sc2hrl.build package, the options beside the action-space
    classes, observation channels as action-space flags) loads as today's: the same channels in the order
    the old options stacked them, and the same observation."""
    (tmp_path / ".hydra").mkdir()
    (tmp_path / ".hydra" / "config.yaml").write_text(OLD_RUN)
    _, cfg = load_run_config(tmp_path)
    assert cfg.agent.skills._target_ == "sc2hrl.wiring.skills.build_skills"
    assert cfg.action_space._target_ == "sc2hrl.envs.options.grid"
    assert OmegaConf.to_container(cfg.env.channels) == ["order", {"name": "turn_distance", "reach": 12}]
    assert not {"order_channel", "turn_channels", "turn_reach", "weapon_channel", "target_channel"} & set(cfg.action_space)
    env = build_env(cfg)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (2 + 1 + 2, 20, 20)  # objective channels, the order mark, the two turn planes
    assert obs[3].max() == 12 and env.action_mask is not None  # the reach kept; the mask reads plane 3
    assert env.action_mask.channel == 3
