import numpy as np
import pytest
import torch

from sc2hrl.agents.dqn import DQNAgent
from sc2hrl.learning import DQNPolicy, ExponentialEpsilon, ReplayBuffer
from sc2hrl.learning.nstep import NStepAccumulator
from sc2hrl.networks import MLP
from sc2hrl.runs import checkpoints as ckpt


def make_agent(n_step=1, **kw):
    torch.manual_seed(0)
    policy = DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p, lr=1e-3),
                       ReplayBuffer(100, (3,), seed=0))
    defaults = dict(batch_size=4, learning_starts=5, target_update_period=2, seed=0)
    nstep = NStepAccumulator(n_step, policy.gamma, 1) if n_step > 1 else None
    return DQNAgent(policy, 2, ExponentialEpsilon(1.0, 0.0, 1e9), nstep=nstep, **{**defaults, **kw})


def feed(agent, n, terminated=False):
    for _ in range(n):
        agent.observe(np.ones(3), 1, 1.0, np.ones(3), terminated)


def test_updates_start_after_learning_starts_and_follow_frequency():
    agent = make_agent(learning_starts=5, train_frequency=2, gradient_steps=3)
    feed(agent, 4)
    assert agent.policy.updates == 0
    feed(agent, 6)  # steps 5..10: updates at 6, 8, 10, three gradient steps each
    assert agent.steps == 10 and agent.policy.updates == 9
    stats = agent.pop_stats()
    assert np.isfinite(stats["train/loss"]) and np.isfinite(stats["train/mean_q"])
    assert stats["train/epsilon"] == pytest.approx(1.0)
    assert np.isnan(agent.pop_stats()["train/loss"])  # stats were reset


def test_target_update_every_n_episodes():
    agent = make_agent(learning_starts=1)
    feed(agent, 20)
    assert not torch.equal(agent.policy.network.net[1].weight, agent.policy.target.net[1].weight)
    agent.end_episode()
    assert not torch.equal(agent.policy.network.net[1].weight, agent.policy.target.net[1].weight)
    agent.end_episode()  # second episode: period 2
    assert torch.equal(agent.policy.network.net[1].weight, agent.policy.target.net[1].weight)


def test_target_update_every_n_steps():
    agent = make_agent(learning_starts=1, target_update_unit="steps", target_update_period=3)
    feed(agent, 3)
    assert torch.equal(agent.policy.network.net[1].weight, agent.policy.target.net[1].weight)
    feed(agent, 1)
    assert not torch.equal(agent.policy.network.net[1].weight, agent.policy.target.net[1].weight)


def test_epsilon_one_is_uniform_and_test_mode_is_greedy_without_updates():
    agent = make_agent()
    actions = [agent.act(np.zeros(3)) for _ in range(400)]
    assert 150 < sum(actions) < 250  # eps = 1: uniform over 2 actions
    agent.eval()
    greedy = agent.greedy(np.zeros((1, 3)))[0]
    assert all(agent.act(np.zeros(3)) == greedy for _ in range(20))
    feed(agent, 10)
    agent.end_episode()
    assert agent.steps == 0 and agent.episodes == 0 and len(agent.policy.replay) == 0
    assert agent.current_epsilon == 0.0


def test_supervised_episodes_use_expert():
    calls = []
    agent = make_agent(expert=lambda obs, info: calls.append(1) or 1, supervised_episodes=1)
    assert all(agent.act(np.zeros(3)) == 1 for _ in range(30)) and len(calls) == 30
    agent.end_episode()
    assert not agent.supervised
    with pytest.raises(ValueError, match="expert"):
        make_agent(supervised_episodes=2)


def test_checkpoint_round_trip_gives_identical_predictions(tmp_path):
    agent = make_agent(learning_starts=1)
    feed(agent, 30)
    agent.end_episode()
    ckpt.save_atomic({"agent": agent.get_state(with_replay=True)}, tmp_path / "c.pt")
    assert not (tmp_path / "c.pt.tmp").exists()
    other = make_agent(learning_starts=1)
    other.set_state(ckpt.load(tmp_path / "c.pt")["agent"])
    x = torch.randn(16, 3)
    assert torch.equal(agent.policy(x), other.policy(x))
    assert torch.equal(agent.policy.target(x), other.policy.target(x))
    assert (other.steps, other.episodes, len(other.policy.replay)) == (30, 1, 30)
    assert agent.act(np.zeros(3)) == other.act(np.zeros(3))  # same exploration rng
    # the optimiser state came along: one more identical step gives identical weights
    feed(agent, 1)
    feed(other, 1)
    assert torch.equal(agent.policy(x), other.policy(x))


def test_checkpoint_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        ckpt.load(tmp_path / "missing.pt")
    (tmp_path / "bad.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="cannot read"):
        ckpt.load(tmp_path / "bad.pt")
    for ep in (10, 20, 30):
        ckpt.save_atomic({}, tmp_path / f"ep_{ep:06d}.pt")
    ckpt.prune(tmp_path, keep=2)
    assert [e for e, _ in ckpt.periodic(tmp_path)] == [20, 30]


def test_batched_observe_matches_update_schedule_of_single_steps():
    single, batched = make_agent(learning_starts=5, train_frequency=2), make_agent(learning_starts=5, train_frequency=2)
    feed(single, 12)
    for _ in range(3):
        batched.observe_batch(np.ones((4, 3)), [1] * 4, [1.0] * 4, np.ones((4, 3)), [False] * 4)
    assert single.steps == batched.steps == 12
    assert single.policy.updates == batched.policy.updates == 4  # updates at steps 6, 8, 10, 12
    assert len(batched.policy.replay) == 12


def test_act_batch_explores_per_env():
    agent = make_agent()
    actions = agent.act_batch(np.zeros((500, 3)))
    assert actions.shape == (500,) and 180 < actions.sum() < 320


def test_n_step_agent_stores_k_step_transitions():
    agent = make_agent(n_step=3, learning_starts=1000)
    agent.policy.gamma = 0.5
    agent.nstep.gamma = 0.5
    for t in range(4):
        agent.observe_batch(np.full((1, 3), t), [0], [1.0], np.full((1, 3), t + 1), [False], [t == 3])
    replay = agent.policy.replay
    assert len(replay) == 4  # two full 3-step transitions, then the truncated tail of two
    assert replay.k[:4].tolist() == [3.0, 3.0, 2.0, 1.0]
    assert replay.reward[:4].tolist() == [1.75, 1.75, 1.5, 1.0]
    assert replay.next_obs[:4, 0].tolist() == [3.0, 4.0, 4.0, 4.0]
    assert replay.terminated[:4].tolist() == [0.0] * 4


def test_supervised_transitions_are_marked_for_the_margin_loss():
    torch.manual_seed(0)
    policy = DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p, lr=1e-3), ReplayBuffer(100, (3,), seed=0),
                       margin=0.8)
    agent = DQNAgent(policy, 2, ExponentialEpsilon(1.0, 0.0, 1e9), batch_size=4, learning_starts=5,
                     target_update_period=2, seed=0, expert=lambda obs, info: 1, supervised_episodes=1)
    feed(agent, 6)
    agent.end_episode()
    feed(agent, 4)
    assert policy.replay.expert[:10].tolist() == [True] * 6 + [False] * 4 and policy.updates > 0


def test_pretraining_runs_once_when_the_supervised_episodes_end_and_learns_the_experts_action():
    torch.manual_seed(0)
    policy = DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p, lr=1e-2), ReplayBuffer(100, (3,), seed=0),
                       margin=0.8)
    copies = []
    update_target = policy.update_target
    policy.update_target = lambda: copies.append(policy.updates) or update_target()
    agent = DQNAgent(policy, 2, ExponentialEpsilon(1.0, 0.0, 1e9), batch_size=4, learning_starts=1000,
                     train_frequency=4, target_update_period=40, target_update_unit="steps", seed=0,
                     expert=lambda obs, info: 0, supervised_episodes=2, pretrain_steps=25)  # acts unused here
    obs = np.ones((1, 3))
    want = 1 - int(agent.greedy(obs)[0])  # the expert's action: the one the fresh network does not prefer
    for _ in range(6):
        agent.observe_batch(obs, [want], [0.0], obs, [False])
    agent.end_episode()
    assert policy.updates == 0 and copies == []  # one supervised episode of two: nothing yet
    agent.end_episode()
    # 25 steps in bursts of 40 * 1 / 4 = 10 updates, the target copied before and after each burst
    assert policy.updates == 25 and copies == [0, 10, 20, 25]
    assert policy.replay.expert[:6].all() and agent.greedy(obs)[0] == want  # the margin made it the greedy one
    assert np.isfinite(agent.pop_stats()["train/loss"])
    agent.end_episode()
    assert policy.updates == 25  # once only
    with pytest.raises(ValueError, match="pretrain_steps"):
        make_agent(pretrain_steps=5)
    empty = DQNAgent(DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p), ReplayBuffer(100, (3,))), 2,
                     ExponentialEpsilon(1.0, 0.0, 1e9), batch_size=4, expert=lambda o, i: 0, supervised_episodes=1,
                     pretrain_steps=5)
    with pytest.raises(RuntimeError, match="fewer than one batch"):
        empty.end_episode()


def test_a_replay_that_keeps_demonstrations_gets_them_marked_without_a_margin():
    policy = DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p, lr=1e-3),
                       ReplayBuffer(8, (3,), seed=0, keep_expert=True))
    agent = DQNAgent(policy, 2, ExponentialEpsilon(1.0, 0.0, 1e9), batch_size=4, learning_starts=5,
                     target_update_period=2, seed=0, expert=lambda obs, info: 1, supervised_episodes=1)
    feed(agent, 3)
    agent.end_episode()
    feed(agent, 12)
    assert policy.replay.floor == 3 and policy.replay.expert[:3].all() and not policy.replay.expert[3:].any()


def test_a_margin_without_demonstrations_is_refused_and_with_n_step_returns_builds():
    from hydra import compose, initialize_config_dir

    from sc2hrl.config.errors import ConfigError
    from sc2hrl.config.store import register_configs
    from sc2hrl.config.validate import validate_train
    from sc2hrl.wiring.agents import build_agent
    from sc2hrl.wiring.envs import build_env
    from tests.conftest import ROOT

    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        alone = compose("train", overrides=["agent.policy.margin=0.8"])
        pretrain_alone = compose("train", overrides=["agent.pretrain_steps=10"])
        nstep = compose("train", overrides=["env=move2beacon", "agent=compass", "agent.policy.margin=0.8",
                                            "agent.supervised_episodes=1", "agent.n_step=3", "replay.capacity=1000"])
    with pytest.raises(ConfigError, match="supervised_episodes"):
        validate_train(alone)
    with pytest.raises(ConfigError, match="pretrain_steps > 0 needs agent.supervised_episodes"):
        validate_train(pretrain_alone)
    validate_train(nstep)
    agent = build_agent(nstep, build_env(nstep), torch.device("cpu"))
    assert agent.n_step == 3 and agent.policy.margin == 0.8


@pytest.mark.parametrize("frames", [False, True])
def test_n_step_transitions_carry_the_expert_mark_of_their_first_step(frames):
    from sc2hrl.learning.frame_replay import FrameReplayBuffer

    torch.manual_seed(0)
    replay = (FrameReplayBuffer(100, (3,), obs_dtype="float32", seed=0, lookback=3) if frames
              else ReplayBuffer(100, (3,), seed=0))
    policy = DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p, lr=1e-3), replay, margin=0.8)
    agent = DQNAgent(policy, 2, ExponentialEpsilon(1.0, 0.0, 1e9), batch_size=4, learning_starts=5,
                     target_update_period=2, seed=0, expert=lambda obs, info: 1, supervised_episodes=1,
                     nstep=NStepAccumulator(3, policy.gamma, 1))
    feed(agent, 3)
    feed(agent, 1, terminated=True)  # the expert's episode: 1 full 3-step transition, then 3 flushed tails
    agent.end_episode()
    feed(agent, 4)  # the learner's: 2 complete 3-step transitions, their tails still queued
    batch = policy.replay.gather(torch.arange(6))
    assert len(policy.replay) == 6
    assert batch.expert.tolist() == [True] * 4 + [False] * 2
    assert batch.k.tolist() == [3.0, 3.0, 2.0, 1.0, 3.0, 3.0]


@pytest.mark.parametrize("marked", [False, True])
def test_n_step_transitions_of_several_envs_are_written_together_as_one_at_a_time(marked):
    """With several envs the plain replay takes a step's finished n-step transitions in one
    add_batch: the same rows in the same order as storing them one by one (forced here through a
    subclass, which the batched write leaves alone)."""
    class OneByOne(ReplayBuffer):
        pass

    def run(replay_cls):
        torch.manual_seed(0)
        policy = DQNPolicy(MLP([3], 2, hidden=[8]), lambda p: torch.optim.Adam(p, lr=1e-3),
                           replay_cls(200, (3,), seed=0), margin=0.8 if marked else 0.0)
        agent = DQNAgent(policy, 2, ExponentialEpsilon(1.0, 0.0, 1e9), batch_size=4, learning_starts=10**6, seed=0,
                         expert=lambda obs, info: 1, supervised_episodes=1 if marked else 0,
                         nstep=NStepAccumulator(3, policy.gamma, 4))
        rng = np.random.default_rng(5)
        for t in range(40):
            obs = rng.normal(size=(4, 3)).astype(np.float32)
            done = rng.random(4) < 0.15
            agent.observe_batch(obs, rng.integers(2, size=4), rng.normal(size=4), obs + 1, done & (rng.random(4) < 0.5),
                                done)
            if t == 20:
                agent.end_episode()
        return policy.replay

    together, alone = run(ReplayBuffer), run(OneByOne)
    assert len(together) == len(alone) > 100
    a, b = together.gather(torch.arange(len(alone))), alone.gather(torch.arange(len(alone)))
    for x, y in zip(a, b):
        assert (x is None and y is None) or torch.equal(x, y)
    assert a.k.unique().tolist() == [1.0, 2.0, 3.0]
    if marked:
        assert a.expert.any() and not a.expert.all()


def test_test_epsilon_replaces_the_actors_action_with_that_probability():
    from sc2hrl.agents.greedy import TestEpsilon

    class Fixed:  # an actor that always answers action 3 and counts what it saw
        learning, needs_infos, seen = False, False, 0

        def eval(self):
            return self

        def reset_streams(self, streams):
            pass

        def act_batch(self, obs, infos=None, streams=None):
            Fixed.seen += len(obs)
            return np.full(len(obs), 3)

    obs = np.zeros((20000, 2))
    assert (TestEpsilon(Fixed(), 0.0, 5).act_batch(obs) == 3).all()
    actions = TestEpsilon(Fixed(), 0.25, 5, seed=1).act_batch(obs)
    changed = (actions != 3).mean()  # a uniform draw lands on 3 one time in five
    assert abs(changed - 0.25 * 4 / 5) < 0.01 and set(np.unique(actions)) == {0, 1, 2, 3, 4}
    assert Fixed.seen == 40000  # the actor sees every observation, explored or not
    with pytest.raises(ValueError, match=r"epsilon must be in \[0, 1\]"):
        TestEpsilon(Fixed(), 1.5, 5)

