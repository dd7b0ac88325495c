import math

import numpy as np
import pytest
import torch
from torch import nn

from sc2hrl.learning import DQNPolicy, ExponentialEpsilon, ReplayBuffer
from sc2hrl.networks import MLP, ReportConvNet


def test_epsilon_known_values():
    eps = ExponentialEpsilon(start=0.95, end=0.05, decay=80000)
    assert eps(0) == pytest.approx(0.95)
    assert eps(80000) == pytest.approx(0.05 + 0.9 * math.exp(-1))
    assert eps(10**9) == pytest.approx(0.05)
    with pytest.raises(ValueError, match="eps_end"):
        ExponentialEpsilon(start=0.1, end=0.5)


def test_replay_wraps_around_and_keeps_dtype():
    buf = ReplayBuffer(4, (2, 3), obs_dtype="uint8", seed=0)
    assert buf.obs.dtype == torch.uint8 and buf.nbytes() == 4 * 6 * 2 + 4 * (8 + 4 + 4 + 4)
    for i in range(6):
        buf.add(np.full((2, 3), i), action=i % 3, reward=float(i), next_obs=np.full((2, 3), i + 1), terminated=i == 5)
    assert len(buf) == 4 and buf.pos == 2
    assert sorted(buf.reward.tolist()) == [2.0, 3.0, 4.0, 5.0]  # 0 and 1 overwritten
    assert buf.obs[0, 0, 0].item() == 4 and buf.next_obs[1, 0, 0].item() == 6
    batch = buf.sample(32)
    assert batch.obs.dtype == torch.float32 and batch.obs.shape == (32, 2, 3)
    # every sampled transition is consistent: next frame = frame + 1, reward = frame
    assert torch.equal(batch.next_obs[:, 0, 0], batch.obs[:, 0, 0] + 1)
    assert torch.equal(batch.reward, batch.obs[:, 0, 0])


def test_replay_state_round_trip():
    a = ReplayBuffer(8, (3,), seed=1)
    for i in range(5):
        a.add(np.ones(3) * i, 1, 0.5, np.ones(3), False, k=2)
    b = ReplayBuffer(8, (3,), seed=99)
    b.load_state_dict(a.state_dict())
    assert len(b) == 5 and b.pos == 5
    assert torch.equal(a.sample(16).obs, b.sample(16).obs)  # same generator state, same samples


class FixedQ(nn.Module):
    """A 'network' returning fixed Q rows looked up by the first observation feature."""

    def __init__(self, table):
        super().__init__()
        self.table = nn.Parameter(torch.tensor(table, dtype=torch.float32))

    def forward(self, obs):
        return self.table[obs[:, 0].long()]


def make_policy(table, double=False, gamma=0.9):
    return DQNPolicy(FixedQ(table), lambda p: torch.optim.SGD(p, lr=0.1), ReplayBuffer(8, (1,)),
                     gamma=gamma, double_dqn=double)


def test_td_target_terminal_and_not():
    policy = make_policy([[1.0, 3.0], [2.0, -1.0]])
    next_obs = torch.tensor([[0.0], [1.0], [0.0]])
    y = policy.td_target(torch.tensor([1.0, 1.0, 1.0]), next_obs, torch.tensor([0.0, 0.0, 1.0]))
    assert torch.allclose(y, torch.tensor([1 + 0.9 * 3.0, 1 + 0.9 * 2.0, 1.0]))
    # a k-step transition discounts by gamma**k
    y = policy.td_target(torch.tensor([0.5]), next_obs[:1], torch.tensor([0.0]), k=torch.tensor([3.0]))
    assert torch.allclose(y, torch.tensor([0.5 + 0.9**3 * 3.0]))


def test_double_dqn_target_uses_online_argmax_and_target_values():
    policy = make_policy([[1.0, 3.0]], double=True)
    with torch.no_grad():  # online now prefers action 0; target still holds the old table
        policy.network.table.copy_(torch.tensor([[5.0, 0.0]]))
    y = policy.td_target(torch.tensor([0.0]), torch.tensor([[0.0]]), torch.tensor([0.0]))
    assert torch.allclose(y, torch.tensor([0.9 * 1.0]))  # target's value of the online argmax
    plain = make_policy([[1.0, 3.0]], double=False)
    with torch.no_grad():
        plain.network.table.copy_(torch.tensor([[5.0, 0.0]]))
    assert torch.allclose(plain.td_target(torch.tensor([0.0]), torch.tensor([[0.0]]), torch.tensor([0.0])),
                          torch.tensor([0.9 * 3.0]))


def test_masked_target_maximises_over_the_allowed_actions_only():
    """next_mask (the options whose initiation set holds in s'): max and the Double-DQN argmax run
    over the allowed actions; a row allowing none allows all."""
    table = [[1.0, 3.0, 2.0]]
    mask = torch.tensor([[True, False, True], [False, False, False], [True, True, True]])
    next_obs, zero = torch.zeros((3, 1)), torch.zeros(3)
    plain = make_policy(table)
    assert torch.allclose(plain.td_target(zero, next_obs, zero, next_mask=mask), 0.9 * torch.tensor([2.0, 3.0, 3.0]))
    double = make_policy(table, double=True)
    with torch.no_grad():  # online ranks 0 > 1 > 2; the target keeps the old table
        double.network.table.copy_(torch.tensor([[5.0, 4.0, 0.0]]))
    masked = torch.tensor([[False, True, True]] * 3)
    assert torch.allclose(double.td_target(zero, next_obs, zero, next_mask=masked), torch.full((3,), 0.9 * 3.0))
    assert torch.allclose(double.td_target(zero, next_obs, torch.ones(3), next_mask=masked), zero)  # no nan


def test_replay_keeps_next_masks_through_sampling_and_state():
    buf = ReplayBuffer(8, (1,), seed=0)
    buf.add(np.zeros(1), 0, 0.0, np.zeros(1), False)  # before any mask: allows all
    assert buf.next_mask is None and buf.sample(4).next_mask is None
    for i in range(1, 6):
        buf.add(np.full(1, i), 0, 0.0, np.zeros(1), False, next_mask=[i % 2 == 0, True, False])
    buf.add_batch(np.full((2, 1), 9), [0, 0], [0.0, 0.0], np.zeros((2, 1)), [False, False])
    assert buf.nbytes() == 8 * (2 * 4 + 8 + 4 + 4 + 4) + 8 * 3
    batch = buf.sample(64)
    for obs, m in zip(batch.obs[:, 0].long().tolist(), batch.next_mask.tolist()):
        assert m == ([True, True, True] if obs in (0, 9) else [obs % 2 == 0, True, False])
    copy = ReplayBuffer(8, (1,), seed=5)
    copy.load_state_dict(buf.state_dict())
    assert torch.equal(copy.next_mask[:len(buf)], buf.next_mask[:len(buf)])
    policy = make_policy([[0.0, 1.0]])
    policy.replay = buf
    policy.store(np.zeros(1), 0, 0.0, np.zeros(1), False, next_mask=[True, False, True])
    assert buf.next_mask[(buf.pos - 1) % 8].tolist() == [True, False, True]


def test_optimise_reduces_td_error_and_target_copy():
    torch.manual_seed(0)
    net = MLP([4], 3, hidden=[16])
    policy = DQNPolicy(net, lambda p: torch.optim.Adam(p, lr=1e-2), ReplayBuffer(64, (4,), seed=0), gamma=0.0)
    for i in range(64):
        policy.store(np.random.rand(4), i % 3, float(i % 3), np.random.rand(4), True)
    batch = policy.sample(64)
    first, _ = policy.optimise(batch)
    for _ in range(200):
        last, _ = policy.optimise(batch)
    assert last.item() < 0.1 * first.item() and policy.updates == 201
    assert not torch.equal(policy.network.net[1].weight, policy.target.net[1].weight)
    policy.update_target()
    assert torch.equal(policy.network.net[1].weight, policy.target.net[1].weight)


def test_unknown_loss():
    with pytest.raises(ValueError, match="agent.policy.loss"):
        DQNPolicy(MLP([2], 2), lambda p: torch.optim.SGD(p, lr=1), ReplayBuffer(2, (2,)), loss="l3")


@pytest.mark.parametrize("shape", [(84, 64), (1, 64, 64), (3, 84, 64)])
def test_report_conv_net_shapes(shape):
    net = ReportConvNet(shape, n_actions=5)
    x = torch.zeros(2, *shape)
    assert net(x).shape == (2, 5)
    soft = ReportConvNet(shape, n_actions=5, softmax_output=True)
    assert torch.allclose(soft(x).sum(1), torch.ones(2))


def test_report_conv_net_rejects_tiny_input():
    with pytest.raises(ValueError, match="larger input"):
        ReportConvNet((16, 16), n_actions=4)


def test_mlp_shapes():
    assert MLP([6], 3, hidden=[32, 32], activation="tanh")(torch.zeros(5, 6)).shape == (5, 3)
    with pytest.raises(ValueError, match="network.activation"):
        MLP([6], 3, activation="swish")


def test_nstep_returns_exact_and_tails_flushed():
    from sc2hrl.learning.nstep import NStepAccumulator

    acc = NStepAccumulator(n=3, gamma=0.5)
    out = []
    for t, r in enumerate([1.0, 2.0, 4.0, 8.0]):
        out += acc.push(0, obs=t, action=t, reward=r, next_obs=t + 1, terminated=False, truncated=False)
    # two complete 3-step transitions so far: from s0 and s1
    assert [(o.obs, o.reward, o.next_obs, o.k) for o in out] == [(0, 1 + 1 + 1, 3, 3), (1, 2 + 2 + 2, 4, 3)]
    tail = acc.push(0, obs=4, action=0, reward=16.0, next_obs=5, terminated=True, truncated=False)
    # terminal: the rest flushed with k = 3, 2, 1 and no bootstrap
    assert [(o.obs, o.reward, o.k, o.terminated) for o in tail] == [
        (2, 4 + 4 + 4, 3, True), (3, 8 + 8, 2, True), (4, 16, 1, True)]
    trunc = acc.push(0, obs=0, action=0, reward=1.0, next_obs=1, terminated=False, truncated=True)
    assert [(o.reward, o.k, o.terminated, o.next_obs) for o in trunc] == [(1.0, 1, False, 1)]


def test_replay_refuses_what_does_not_fit_before_allocating():
    from sc2hrl.learning.replay import check_fits, transition_bytes

    assert transition_bytes((84, 64), "uint8") == 2 * 84 * 64 + 20
    with pytest.raises(MemoryError, match="replay.capacity=1000000000000"):
        ReplayBuffer(10**12, (84, 64), obs_dtype="float32")
    assert check_fits(1000, (4,), "float32") == 1000 * (2 * 16 + 20)


def test_linear_epsilon():
    from sc2hrl.learning import LinearEpsilon

    eps = LinearEpsilon(start=1.0, end=0.04, decay=1000)
    assert eps(0) == 1.0 and eps(500) == pytest.approx(0.52) and eps(1000) == eps(5000) == pytest.approx(0.04)


def test_replay_marks_expert_transitions_through_sampling_and_state():
    buf = ReplayBuffer(6, (1,), seed=0)
    buf.add_batch(np.zeros((2, 1)), [0, 1], [0.0, 0.0], np.zeros((2, 1)), [False, False])
    assert buf.expert is None and buf.sample(4).expert is None  # nobody marked anything yet
    buf.add_batch(np.ones((3, 1)), [1, 1, 1], [1.0, 1.0, 1.0], np.ones((3, 1)), [False] * 3, expert=True)
    buf.add_batch(np.full((2, 1), 2.0), [0, 0], [2.0, 2.0], np.ones((2, 1)), [False] * 2, expert=None)
    buf.add(np.zeros(1), 0, 3.0, np.zeros(1), False)  # wraps onto slot 1: the learner's own
    assert buf.expert.tolist() == [False, False, True, True, True, False]  # slot 0 holds the reward 2 row
    batch = buf.gather(torch.arange(6))
    assert batch.expert.tolist() == (batch.reward == 1.0).tolist()  # exactly the rows the expert acted in
    clone = ReplayBuffer(6, (1,), seed=0)
    clone.load_state_dict(buf.state_dict())
    assert torch.equal(clone.expert, buf.expert)
    assert buf.nbytes() == 6 * (4 + 4 + 8 + 4 + 4 + 4) + 6  # the bool marks are in the storage


def _rows(buf, values, expert):
    """Write one transition per value (reward and observation = the value), marked ``expert``."""
    v = np.asarray(values, float)
    buf.add_batch(v[:, None], np.zeros(len(v), int), v, v[:, None], np.zeros(len(v), bool), expert=expert)


def test_replay_keeps_the_demonstrations_written_first_and_cycles_over_the_rest():
    kept, plain = ReplayBuffer(6, (1,), seed=0, keep_expert=True), ReplayBuffer(6, (1,), seed=0)
    for buf in (kept, plain):
        _rows(buf, [1, 2], True)  # the supervised episodes
        _rows(buf, [3, 10, 11], [True, False, False])  # the last demonstration, then the learner's own
        for v in range(12, 20):
            _rows(buf, [v], False)
    assert (kept.floor, kept.sealed) == (3, True)
    assert kept.reward.tolist() == [1, 2, 3, 19, 17, 18] and kept.pos == 4  # the FIFO cycled over slots 3-5 only
    assert sorted(plain.reward.tolist()) == [14, 15, 16, 17, 18, 19]  # a plain FIFO evicted them
    assert kept.expert.tolist() == [True] * 3 + [False] * 3
    assert kept.gather(torch.arange(6)).reward.tolist() == [1, 2, 3, 17, 18, 19]  # kept ones oldest, then FIFO order
    _rows(kept, [20, 21, 22], False)  # a write across the end wraps to slot 3, not 0
    assert kept.reward.tolist() == [1, 2, 3, 22, 20, 21] and kept.pos == 4
    assert kept.gather(torch.arange(6)).reward.tolist() == [1, 2, 3, 20, 21, 22]
    with pytest.raises(ValueError, match="3 kept demonstrations"):
        _rows(kept, [23, 24, 25, 26], False)  # more than the FIFO's slots at once
    later = ReplayBuffer(6, (1,), seed=0, keep_expert=True)
    _rows(later, [5], False)  # demonstrations after the learner's own are not set apart
    _rows(later, [6], True)
    assert later.floor == 0 and later.sealed


def test_one_transition_at_a_time_keeps_the_demonstrations_like_a_batch():
    one, many = ReplayBuffer(5, (1,), seed=0, keep_expert=True), ReplayBuffer(5, (1,), seed=0, keep_expert=True)
    marks = [True, True, False, False, False, False, False, True]
    for v, e in enumerate(marks):
        one.add(np.full(1, v), 0, float(v), np.full(1, v), False, expert=e)
    _rows(many, [0, 1], True)
    _rows(many, [2, 3, 4], marks[2:5])
    _rows(many, [5, 6, 7], marks[5:])
    assert one.reward.tolist() == many.reward.tolist() == [0, 1, 5, 6, 7]
    assert (one.pos, one.floor, one.expert.tolist()) == (many.pos, many.floor, many.expert.tolist())
    clone = ReplayBuffer(5, (1,), seed=0, keep_expert=True)
    clone.load_state_dict(one.state_dict())
    for buf in (one, clone):
        _rows(buf, [8], False)
    assert clone.reward.tolist() == one.reward.tolist() == [0, 1, 8, 6, 7]  # the cursor resumed past the kept ones


def test_expert_fraction_draws_that_share_of_every_batch_from_the_kept_demonstrations():
    buf = ReplayBuffer(100, (1,), seed=0, keep_expert=True, expert_fraction=0.25)
    _rows(buf, [1.0] * 10, True)
    assert buf.sample(8).expert.all()  # before the seal every row is a demonstration
    _rows(buf, [0.0] * 90, False)
    batches = buf.sample_many(8, 50)
    per_batch = batches.expert.view(50, 8).sum(1)
    assert per_batch.eq(2).all()  # round(0.25 * 8) in each batch, not 10% of the buffer on average
    assert torch.equal(batches.expert, batches.reward == 1.0)
    distinct = ReplayBuffer(100, (1,), seed=0, keep_expert=True, expert_fraction=0.25)
    _rows(distinct, list(range(1, 11)), True)
    _rows(distinct, list(range(100, 190)), False)
    state = distinct.generator.get_state()
    one_by_one = torch.cat([distinct.sample(8).reward for _ in range(3)])
    distinct.generator.set_state(state)
    assert torch.equal(distinct.sample_many(8, 3).reward, one_by_one)  # the same rows as 3 sample calls
    plain = ReplayBuffer(100, (1,), seed=0, keep_expert=True)
    _rows(plain, [1.0] * 10, True)
    _rows(plain, [0.0] * 90, False)
    assert plain.sample(4000).expert.float().mean().item() == pytest.approx(0.1, abs=0.02)
    with pytest.raises(ValueError, match="keep_expert=true"):
        ReplayBuffer(10, (1,), expert_fraction=0.5)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        ReplayBuffer(10, (1,), keep_expert=True, expert_fraction=1.5)


def test_demonstrations_that_fill_the_replay_are_refused_with_the_keys_to_change():
    from sc2hrl.learning.frame_replay import FrameReplayBuffer

    buf = ReplayBuffer(3, (1,), keep_expert=True)
    _rows(buf, [1, 2, 3], True)
    with pytest.raises(ValueError, match="replay.capacity"):
        _rows(buf, [4], False)
    with pytest.raises(ValueError, match="replay.capacity"):
        _rows(ReplayBuffer(3, (1,), keep_expert=True), [1, 2, 3, 4], True)
    with pytest.raises(ValueError, match="replay=uniform"):
        FrameReplayBuffer(8, (1,), keep_expert=True)


def test_margin_loss_exact_value():
    policy = DQNPolicy(MLP([1], 3, hidden=[4]), lambda p: torch.optim.SGD(p, lr=0.1), ReplayBuffer(8, (1,)),
                       margin=0.8)
    q = torch.tensor([[1.0, 2.0, 0.0], [0.0, 0.0, 5.0], [9.0, 0.0, 0.0]])
    action = torch.tensor([0, 2, 1])
    # row 0: max(1, 2.8, 0.8) - 1 = 1.8; row 1: the expert's action is best by > margin: 0; row 2 not an expert's
    loss = policy.margin_loss(q, action, torch.tensor([True, True, False]))
    assert loss.item() == pytest.approx((1.8 + 0.0) / 2)
    assert policy.margin_loss(q, action, torch.zeros(3, dtype=torch.bool)).item() == 0.0
    with pytest.raises(ValueError, match="margin"):
        DQNPolicy(MLP([1], 3, hidden=[4]), lambda p: torch.optim.SGD(p, lr=0.1), None, margin=-1.0)


def test_the_margin_makes_the_greedy_action_the_experts_where_td_alone_does_not():
    """Demonstrations with zero reward everywhere: the TD loss alone leaves the argmax arbitrary,
    the margin loss makes it the expert's (a function of the state) on most states."""
    def agreement(margin: float) -> float:
        torch.manual_seed(0)
        rng = np.random.default_rng(0)
        buf = ReplayBuffer(512, (4,), seed=0)
        obs = rng.normal(size=(512, 4)).astype(np.float32)
        expert_action = (obs[:, 0] > 0).astype(np.int64) + 2 * (obs[:, 1] > 0)  # 4 actions
        buf.add_batch(obs, expert_action, np.zeros(512), obs, np.ones(512, bool), expert=True)
        policy = DQNPolicy(MLP([4], 4, hidden=[32]), lambda p: torch.optim.Adam(p, lr=3e-3), buf, margin=margin)
        for _ in range(300):
            policy.optimise(policy.sample(64))
        with torch.no_grad():
            return float((policy(torch.as_tensor(obs)).argmax(1).numpy() == expert_action).mean())

    assert agreement(0.8) >= 0.9 and agreement(0.0) <= 0.5


def test_sampling_into_kept_buffers_draws_the_same_rows_into_the_same_tensors():
    buf = ReplayBuffer(100, (3,), seed=0)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(60, 3)).astype(np.float32)
    buf.add_batch(obs, rng.integers(0, 2, 60), rng.normal(size=60), obs[::-1].copy(), rng.random(60) < 0.1)
    state = buf.generator.get_state()
    fresh = [buf.sample_many(8, 2) for _ in range(3)]
    buf.generator.set_state(state)
    kept = []
    for want in fresh:
        got = buf.sample_many(8, 2, reuse=True)
        for field in ("obs", "action", "reward", "next_obs", "terminated", "k"):
            assert torch.equal(getattr(got, field), getattr(want, field)), field
        kept.append(got)
    # the same tensors each call (the last draw overwrote the first's), another shape gets its own
    assert kept[0].obs is kept[2].obs and kept[0].reward.data_ptr() == kept[2].reward.data_ptr()
    assert torch.equal(kept[0].obs, fresh[2].obs)
    assert buf.sample_many(8, 3, reuse=True).obs.data_ptr() != kept[0].obs.data_ptr()
