"""env.channels=[order]: the mark of the last command as one more observation channel."""

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir

from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.envs.action_spaces import CompassActions, GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.channels import OrderChannel
from sc2hrl.envs.objectives import ObjectiveChannels
from sc2hrl.envs.view import see
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_env, build_vector_env
from sc2hrl.wiring.skills import minigame_parts
from tests.conftest import ROOT

register_configs()
DR = ["experiment=ablations/best_grid_dr", "action_space.noop=true", "env.channels=[order]"]


def compose_train(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("train", overrides=list(overrides))


def batched_dr(n=3, seed=3):
    env = BatchedMinigameEnv("DefeatRoaches", n, action_space=GridActions(20, 20, "Attack_screen", noop=True),
                             observation=ObjectiveChannels("enemies", 20, 20), seed=seed)
    return see(env, ["order"])


def test_the_mark_is_the_clicked_cell_and_no_ops_keep_it():
    env = batched_dr()
    obs, _ = env.reset(seed=3)
    assert obs.shape == (3, 3, 20, 20) and env.observation_space.contains(obs)
    assert env.single_observation_space.shape == (3, 20, 20) and not obs[:, 2].any()
    clicks = np.array([0, 21 * 9, 399])  # (row, col) (0, 0), (9, 9), (19, 19)
    obs, *_ = env.step(clicks)
    for w, (r, c) in enumerate([(0, 0), (9, 9), (19, 19)]):
        assert obs[w, 2].sum() == 1 and obs[w, 2, r, c] == 1
    noop = np.full(3, 400)
    for _ in range(3):
        obs, *_ = env.step(noop)
    assert [tuple(np.argwhere(obs[w, 2])[0]) for w in range(3)] == [(0, 0), (9, 9), (19, 19)]
    obs, *_ = env.step(np.array([400, 5, 400]))  # a new click moves the mark of its world only
    assert obs[1, 2, 0, 5] == 1 and obs[1, 2].sum() == 1 and obs[0, 2, 0, 0] == 1
    obs, _ = env.reset(options={"reset_mask": np.array([True, False, False])})
    assert not obs[0, 2].any() and obs[1, 2, 0, 5] == 1 and obs[2, 2, 19, 19] == 1
    assert np.array_equal(obs[:, :2], env.env._observations()[:, :2])  # the part's own channels unchanged


def test_single_and_batched_envs_mark_the_same_cell():
    env = build_env(compose_train(*DR))
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3, 20, 20) and not obs[2].any()
    marks, last = batched_dr(1).channels[0].mark, None
    for a in (0, 137, 400, 399):
        obs, *_ = env.step(a)
        last = last if a == 400 else a  # the no-op keeps the last click's mark
        assert obs[2].sum() == 1 and np.array_equal(obs[2], marks(last)), a


def test_a_batched_run_builds_the_agent_on_the_wider_observation_and_acts():
    cfg = compose_train(*DR, "env.num_envs=4", "env.batched=true", "replay.capacity=1000")
    envs = build_vector_env(cfg)
    agent = build_agent(cfg, envs, torch.device("cpu"))
    obs, info = envs.reset(seed=0)
    actions = agent.act_batch(obs, info) if hasattr(agent, "act_batch") else [agent.act(o, {}) for o in obs]
    obs, *_ = envs.step(np.asarray(actions))
    assert obs.shape == (4, 3, 20, 20) and (obs[:, 2].reshape(4, -1).sum(axis=1) <= 1).all()


def test_a_compass_action_space_is_refused():
    env = BatchedMinigameEnv("MoveToBeacon", 2, action_space=CompassActions(8.0), seed=0)
    with pytest.raises(ValueError, match="order needs an action space with fixed targets"):
        see(env, ["order"])
    assert issubclass(OrderChannel, object)


def test_a_skill_with_the_order_channel_is_refused():
    with pytest.raises(ConfigError, match=r"env.channels \['order'\]"):
        minigame_parts(compose_train(*DR))


@pytest.mark.sc2
def test_a_trained_order_channel_run_plays_through_pysc2_run_loop(tmp_path):
    """train.py with the option, then the run as a pysc2 agent: it stacks the same mark itself."""
    from pysc2.env import run_loop

    from sc2hrl.engine import make_env
    from sc2hrl.loops.pysc2_agent import TrainedAgent
    from tests.conftest import SKILL_TINY, run_entry

    run = tmp_path / "run"
    run_entry("train.py", *DR, *SKILL_TINY, f"hydra.run.dir={run}")
    agent = TrainedAgent(run, checkpoint="latest")
    script = {0: 137, 5: 250}  # two clicks, no-ops between and after them
    seen = []
    act = agent.actor.act_batch

    def scripted(obs, *args, **kwargs):
        act(obs, *args, **kwargs)  # the trained network takes the wider observation
        seen.append(obs[0, 2].copy())
        return np.array([script.get(len(seen) - 1, 400)])

    agent.actor.act_batch = scripted
    env = make_env("DefeatRoaches", random_seed=1, game_steps_per_episode=400)
    run_loop.run_loop([agent], env, max_episodes=1)
    env.close()
    marks = agent.channels[0].mark
    assert len(seen) >= 10 and not seen[0].any()  # the first observation has no order yet
    assert all(np.array_equal(s, marks(137)) for s in seen[1:6])
    assert all(np.array_equal(s, marks(250)) for s in seen[6:])
