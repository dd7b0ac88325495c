"""action_space.per_unit: the own units take turns, one command each, the unit in turn marked."""

import csv

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from sc2hrl.agents.minigame_experts import NearestShardExpert
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.engine import camera, make_env
from sc2hrl.envs import observations as ob
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.objectives import ObjectiveChannels
from sc2hrl.envs.view import see
from sc2hrl.wiring.envs import build_env
from sc2hrl.wiring.skills import minigame_parts, turn_marks
from tests.conftest import ROOT, SKILL_TINY, run_entry

register_configs()
CMS = ["experiment=ablations/best_grid_cms", "action_space.per_unit=true", "env.use_feature_units=true", "env.channels=[turn]"]


def compose_train(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("train", overrides=list(overrides))


def per_unit_grid(noop=False, mask_own_cell=False):
    """The 20 x 20 grid in per-unit mode (action_space.per_unit=true)."""
    grid = GridActions(20, 20, noop=noop)
    grid.per_unit, grid.mask_own_cell = True, mask_own_cell
    return grid


def turn_channel(channels="mark", reach=None):
    """The env.channels entry of the turn channels of ``channels`` (mark or distance)."""
    if channels == "mark":
        return "turn"
    return {"name": "turn_distance", "reach": reach} if reach is not None else "turn_distance"


def with_turns(env, channels="mark", reach=None):
    """``env`` (its action space in per-unit mode) seen through the turn channel, with its mask."""
    view = see(env, [turn_channel(channels, reach)])
    view.marks = view.channels[0].marks
    return view


def batched_cms(n=2, seed=4, noop=False, channels="mark"):
    env = BatchedMinigameEnv("CollectMineralShards", n, action_space=per_unit_grid(noop),
                             observation=ObjectiveChannels("shards", 20, 20), seed=seed, info_scene=True)
    return with_turns(env, channels)


def facade_cms(target="nearest_neutral", channels="mark"):
    env = make_minigame("CollectMineralShards", use_feature_units=True, action_space=per_unit_grid(),
                        observation=ObjectiveChannels("shards", 20, 20), target=target)
    return with_turns(env, channels)


def marines(world, w=0):
    """Slots of world w's marines in the order of their tags."""
    own = np.flatnonzero(world.own_army()[w])
    return own[np.argsort(world.tag[w, own])]


def test_the_marines_take_turns_and_only_the_one_in_turn_is_commanded():
    env = batched_cms(n=1)
    obs, _ = env.reset(seed=4)
    world = env.unwrapped.world
    first, second = marines(world)
    assert obs.shape == (1, 3, 20, 20) and env.observation_space.contains(obs)

    def mark_of(slot):  # the turn channel marks exactly that marine's cell
        px, py = camera.world_to_screen_px(*world.pos[0, slot], 64)
        return env.marks((px + 0.5, py + 0.5))[0]

    assert np.array_equal(obs[0, 2], mark_of(first)) and obs[0, 2].sum() == 1
    for step in range(4):
        mover = (first, second)[step % 2]
        other = (second, first)[step % 2]
        other_order = world.okind[0, other].copy(), world.opos[0, other].copy()
        obs, *_ = env.step(np.array([0 if step < 2 else 399]))  # top-left cell, then bottom-right
        assert world.selected[0].tolist() == [s == mover for s in range(world.selected.shape[1])]
        assert world.okind[0, mover, 0] != 0  # the one in turn got the move
        assert np.array_equal(world.okind[0, other], other_order[0]) and np.array_equal(world.opos[0, other], other_order[1])
        assert np.array_equal(obs[0, 2], mark_of(other))  # and the other one is next
    assert world.game_loop[0] == 4 * (8 + 1)  # each step: select_point (1 loop) and the move (8)


def test_a_world_that_issues_no_command_spends_no_select_loop():
    env = batched_cms(n=2, noop=True)
    env.reset(seed=1)
    env.step(np.array([400, 37]))  # world 0 the no-op, world 1 a move
    assert env.unwrapped.world.game_loop.tolist() == [8, 9]


@pytest.mark.parametrize("channels", ["mark", "distance"])
def test_the_facade_and_the_batched_core_play_the_same_per_unit_episode(channels):
    """Same seed, same actions: the same observations, scores and game loops, step by step."""
    facade, batched = facade_cms(channels=channels), batched_cms(n=1, seed=7, channels=channels)
    obs_f, info_f = facade.reset(seed=7)
    obs_b, info_b = batched.reset(seed=7)
    expert, total = NearestShardExpert(), 0.0
    for _ in range(60):
        assert np.array_equal(obs_f, obs_b[0])
        assert np.allclose(info_f["army_xy"], info_b["army_xy"][0])
        action = expert(obs_f, info_f)
        obs_f, _, _, _, info_f = facade.step(action)
        obs_b, _, _, _, info_b = batched.step(np.array([action]))
        assert info_f["score"] == info_b["score"][0]
        assert info_f["game_loop"] == batched.unwrapped.world.game_loop[0]
        total += info_f["score"]
    assert total > 10  # the expert collects shards with the marines in turn


def test_distance_channels_hold_every_cells_closeness_to_the_unit_in_turn_and_to_the_other():
    env = batched_cms(n=1, channels="distance")
    obs, _ = env.reset(seed=4)
    assert obs.shape == (1, 4, 20, 20) and env.observation_space.contains(obs)
    world = env.unwrapped.world
    first, second = marines(world)
    for step in range(3):
        in_turn, other = (first, second) if step % 2 == 0 else (second, first)
        for channel, slot in ((2, in_turn), (3, other)):
            px, py = camera.world_to_screen_px(*world.pos[0, slot], 64)
            r, c = env.marks.cell((px + 0.5, py + 0.5))
            field = obs[0, channel].astype(float)
            assert field[r, c] == 20 and field.max() == 20  # the unit's own cell: R = 20
            rows, cols = np.indices(field.shape)
            assert np.array_equal(field, np.clip(np.rint(20 - np.hypot(rows - r, cols - c)), 0, 20))
        obs, *_ = env.step(np.array([210]))


def test_a_reach_over_the_diagonal_leaves_no_cell_at_zero():
    env = with_turns(BatchedMinigameEnv("CollectMineralShards", 1, action_space=per_unit_grid(),
                                        observation=ObjectiveChannels("shards", 20, 20)),
                     "distance", reach=29)  # the grid's diagonal is 26.9 cells
    obs, _ = env.reset(seed=4)
    assert obs[0, 2].max() == 29 and obs[0, 2].min() >= 2 and obs[0, 3].min() >= 2
    assert env.observation_space.contains(obs)


def test_turn_channels_need_per_unit_and_a_known_kind():
    for key in ("env.channels=[turn_distance]", "env.channels=[{name:turn_distance,reach:29}]", "env.channels=[turn]"):
        with pytest.raises(ValueError, match="unit in turn of action_space.per_unit=true"):
            build_env(compose_train("experiment=ablations/best_grid_cms", key))
    with pytest.raises(ValueError, match="reach must be in"):
        with_turns(BatchedMinigameEnv("CollectMineralShards", 1, action_space=per_unit_grid()), "distance", reach=0)
    with pytest.raises(ValueError, match="unknown channel 'turn_fields'"):
        see(BatchedMinigameEnv("CollectMineralShards", 1, action_space=per_unit_grid()), ["turn_fields"])
    with pytest.raises(ValueError, match="choose one"):
        see(BatchedMinigameEnv("CollectMineralShards", 1, action_space=per_unit_grid()), ["turn", "turn_distance"])


def test_the_unclaimed_shard_is_left_to_the_marine_nearer_to_it():
    screen = np.zeros((27, 64, 64), np.int32)
    pr = screen[ob.PLAYER_RELATIVE]
    pr[30, 20] = pr[30, 40] = ob.SELF  # marines at x 20 (in turn) and x 40
    pr[30, 35] = ob.NEUTRAL  # shard A: 15 px from the one in turn, 5 from the other
    pr[50, 20] = ob.NEUTRAL  # shard B: 20 px from the one in turn, 28 from the other
    assert np.allclose(ob.target_nearest_neutral(screen, (20.5, 30.5)), (35.5, 30.5))
    assert np.allclose(ob.target_unclaimed_neutral(screen, (20.5, 30.5)), (20.5, 50.5))
    pr[50, 20] = 0  # every shard nearer to the other marine: the nearest one after all
    assert np.allclose(ob.target_unclaimed_neutral(screen, (20.5, 30.5)), (35.5, 30.5))


def test_the_unclaimed_expert_beats_the_one_that_moves_the_army_as_one():
    """NearestShardExpert in per-unit mode, sending the marine in turn to the unclaimed shard,
    against the same expert moving both marines to one cell (16 batched episodes each)."""

    def play(env):
        obs, infos = env.reset(seed=11)
        expert, total, done = NearestShardExpert(), np.zeros(env.num_envs), np.zeros(env.num_envs, bool)
        while not done.all():
            actions = [expert(obs[w], {k: infos[k][w] for k in ("army_xy", "target_xy", "action_space")})
                       for w in range(env.num_envs)]
            obs, _, terminated, truncated, infos = env.step(np.array(actions))
            total += np.where(done, 0, infos["score"])
            done |= terminated | truncated
        return total.mean()

    parts = dict(action_space=GridActions(20, 20), observation=ObjectiveChannels("shards", 20, 20), seed=11,
                 info_scene=True)
    together = play(BatchedMinigameEnv("CollectMineralShards", 16, **parts))
    in_turn = play(with_turns(BatchedMinigameEnv("CollectMineralShards", 16, target="unclaimed_neutral",
                                                 **{**parts, "action_space": per_unit_grid()})))
    assert in_turn > together + 15, (in_turn, together)


def test_feature_units_carry_the_units_tags():
    env = make_env("CollectMineralShards", random_seed=2, use_feature_units=True)
    from pysc2.lib.features import FeatureUnit as FU

    units = np.asarray(env.reset()[0].observation["feature_units"])
    world = env._world
    alive = np.flatnonzero(world.alive[0])
    assert sorted(units[:, FU.tag].tolist()) == sorted(world.tag[0, alive].tolist())
    assert len(set(units[:, FU.tag].tolist())) == len(units) > 2
    env.close()


def test_per_unit_on_the_facade_needs_feature_units():
    env = with_turns(make_minigame("CollectMineralShards", action_space=per_unit_grid(),
                                   observation=ObjectiveChannels("shards", 20, 20)))
    with pytest.raises(ValueError, match="env.use_feature_units=true"):
        env.reset(seed=0)


def test_the_config_builds_the_channel_and_a_skill_reads_it_after_the_observation():
    cfg = compose_train(*CMS)
    assert build_env(cfg).observation_space.shape == (3, 20, 20)
    base = minigame_parts(cfg)  # a skill's parts: the observation without the channel, its turn marks beside
    assert base.observation_space.shape == (2, 20, 20) and turn_marks(cfg, base).n == 1


def test_train_on_the_batched_core_then_evaluate_on_the_facade(tmp_path):
    """The per-unit run trains on the batched core (use_feature_units allowed there) and tests on façades."""
    run = tmp_path / "run"
    run_entry("train.py", *CMS, *SKILL_TINY, "env.num_envs=2", "env.batched=true", "agent.supervised_episodes=2",
              f"hydra.run.dir={run}")
    assert (run / "checkpoints" / "latest.pt").exists()
    run_entry("evaluate.py", f"run={run}", "episodes=1", "progress=false", f"hydra.run.dir={run}/eval")
    with open(run / "results" / "evaluations.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1 and float(rows[0]["score"]) >= 0
    run_entry("evaluate.py", f"run={run}", "episodes=1", "progress=false", "mask_own_cell=true",
              f"hydra.run.dir={run}/eval_mask")  # a run trained without the mask, tested with it
    assert (run / "eval_mask" / "evaluations.csv").exists()
    from sc2hrl.loops.pysc2_agent import TrainedAgent

    with pytest.raises(ConfigError, match="per_unit=true"):  # one pysc2 action a step cannot select and move
        TrainedAgent(run)


@pytest.mark.parametrize("channels", ["mark", "distance"])
def test_the_own_cell_mask_blocks_the_cell_of_the_unit_in_turn(channels):
    """Read from the observation alone, on the batched core and on the façade alike: the action cell the
    unit in turn stands in is never allowed, and at most the cells its observation cell overlaps are not."""
    import torch

    rng = np.random.default_rng(0)
    env = with_turns(BatchedMinigameEnv("CollectMineralShards", 3, action_space=per_unit_grid(mask_own_cell=True),
                                        observation=ObjectiveChannels("shards", 20, 20), seed=2), channels)
    facade = with_turns(make_minigame("CollectMineralShards", use_feature_units=True,
                                      action_space=per_unit_grid(mask_own_cell=True),
                                      observation=ObjectiveChannels("shards", 20, 20)), channels)
    base = env.unwrapped
    obs, _ = env.reset(seed=3)
    f_obs, info = facade.reset(seed=5)
    blocked_counts = set()
    for _ in range(30):
        allowed = env.action_mask(torch.as_tensor(obs).float()).numpy()
        for w, xy in enumerate(base.scene(w)["army_xy"] for w in range(3)):
            assert not allowed[w, base.actions.action_for(None, xy)]
            blocked_counts.add(int(400 - allowed[w].sum()))
        f_allowed = facade.action_mask(torch.as_tensor(f_obs[None]).float())[0].numpy()
        assert not f_allowed[facade.unwrapped.actions.action_for(None, info["army_xy"])]
        obs, *_ = env.step(rng.integers(400, size=3))
        f_obs, _, _, _, info = facade.step(int(rng.integers(400)))
    assert blocked_counts <= {1, 2, 4} and 1 in blocked_counts
    no_unit = np.zeros((1, *env.single_observation_space.shape), np.float32)
    assert env.action_mask(torch.as_tensor(no_unit)).all()  # nobody in turn: every action allowed


def test_the_own_cell_mask_needs_a_grid():
    with pytest.raises(ValueError, match="reads the unit in turn from its channel"):
        build_env(compose_train("experiment=ablations/best_grid_cms", "action_space.per_unit=true", "action_space.mask_own_cell=true"))
    with pytest.raises(ValueError, match="grid and screen actions"):
        build_env(compose_train(*CMS, "action_space=compass", "action_space.per_unit=true",
                                "action_space.mask_own_cell=true"))


def test_the_dqn_agent_keeps_to_the_mask_in_acting_and_in_its_td_targets():
    """The masked cell carries the largest Q value: greedy and random actions avoid it, and the TD
    target maximises over the allowed actions only; PPO refuses the mask."""
    import torch

    from sc2hrl.wiring.agents import build_agent

    cfg = compose_train(*CMS, "action_space.mask_own_cell=true", "agent.supervised_episodes=0")
    env = build_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    mask = agent.action_mask
    assert mask is not None and agent.policy.action_mask is mask
    obs, _ = env.reset(seed=1)
    x = torch.as_tensor(obs[None]).float()
    own = int((~mask(x)[0]).nonzero()[0])
    real_forward = agent.policy.network.forward

    def forward(t):  # Q = 100 at the blocked cell, 1 at cell 7, 0 elsewhere
        q = torch.zeros(len(t), 400)
        q[:, own], q[:, 7 if own != 7 else 8] = 100.0, 1.0
        return q + 0 * real_forward(t).sum()

    agent.policy.network.forward = forward
    agent.policy.target.forward = forward
    agent.eval()
    assert agent.act(obs) == (7 if own != 7 else 8)
    agent.train()
    agent.epsilon = lambda steps: 1.0  # every action random: never the blocked cell
    actions = agent.act_batch(np.repeat(obs[None], 500, axis=0))
    assert own not in set(actions.tolist()) and len(set(actions.tolist())) > 100
    y = agent.policy.td_target(torch.zeros(1), x, torch.zeros(1), next_mask=agent.policy.next_masks(x, None))
    assert y.item() == pytest.approx(agent.policy.gamma * 1.0)  # max over the allowed: 1, not 100
    from sc2hrl.agents.base import AgentSpec
    from sc2hrl.agents.ppo import PPOAgent

    with pytest.raises(ValueError, match="agent=ppo does not mask actions"):
        PPOAgent.from_spec(AgentSpec(obs_shape=(3, 20, 20), n_actions=400, action_mask=mask))
