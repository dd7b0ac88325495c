"""The fast paths of the DQN update, the replay writes and the TensorBoard logging do what the plain ones did."""

import functools

import numpy as np
import pytest
import torch
from torch import nn

from sc2hrl.learning import DQNPolicy, FrameReplayBuffer, ReplayBuffer
from sc2hrl.learning.optim import OptimizerStep, clip_grad_norm, make_optimizer
from sc2hrl.networks import MLP


def filled(replay, n=300, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n // 10):
        obs = rng.integers(0, 5, size=(10, 3)).astype(np.float32)
        replay.add_batch(obs, rng.integers(2, size=10), rng.normal(size=10), obs + 1, rng.random(10) < 0.1,
                         k=rng.integers(1, 4, size=10), streams=np.arange(10))
    return replay


def policy(double, replay_cls=ReplayBuffer):
    torch.manual_seed(0)
    replay = filled(replay_cls(500, (3,), seed=3) if replay_cls is ReplayBuffer else
                    replay_cls(500, (3,), "float32", seed=3, streams=10))
    return DQNPolicy(MLP([3], 2, hidden=[16, 16]), functools.partial(torch.optim.Adam, lr=1e-2, foreach=True), replay,
                     gamma=0.9, double_dqn=double, grad_clip=0.5)


@pytest.mark.parametrize("replay_cls", [ReplayBuffer, FrameReplayBuffer])
@pytest.mark.parametrize("double", [False, True])
def test_optimise_many_matches_single_steps(double, replay_cls):
    plain, burst = policy(double, replay_cls), policy(double, replay_cls)
    losses = [plain.optimise(plain.sample(8))[0] for _ in range(40)]
    loss_sum, _ = burst.optimise_many(40, 8)
    assert burst.updates == plain.updates == 40
    assert torch.allclose(loss_sum, torch.stack(losses).sum(), rtol=1e-4)
    for a, b in zip(plain.network.parameters(), burst.network.parameters()):
        assert torch.allclose(a, b, atol=1e-5)
    assert torch.equal(plain.replay.generator.get_state(), burst.replay.generator.get_state())


def test_lean_clip_equals_clip_grad_norm():
    params = [nn.Parameter(torch.zeros(5, 4)), nn.Parameter(torch.zeros(4))]
    for p in params:
        p.grad = torch.randn_like(p)
    grads = [p.grad.clone() for p in params]
    nn.utils.clip_grad_norm_(params, 0.3, foreach=True)
    clip_grad_norm(grads, 0.3)
    assert all(torch.equal(g, p.grad) for g, p in zip(grads, params))
    assert torch.linalg.vector_norm(torch.cat([g.flatten() for g in grads])).item() == pytest.approx(0.3, rel=1e-4)


def test_fused_optimizer_falls_back_where_unsupported():
    calls = []

    def adam(params, **kw):
        calls.append(kw)
        if kw.get("fused"):
            raise RuntimeError("`fused=True` requires all the params to be floating point Tensors of supported devices")
        return torch.optim.Adam(params, **kw)

    opt = make_optimizer(functools.partial(adam, lr=1e-3, fused=True), [nn.Parameter(torch.zeros(2))])
    assert isinstance(opt, torch.optim.Adam) and calls[-1]["foreach"] and not calls[-1]["fused"]


@pytest.mark.parametrize("kw", [dict(), dict(weight_decay=0.1, maximize=True)])
def test_direct_fused_adam_step_is_bitwise_adam_step(kw):
    def run(direct, hook=False):
        torch.manual_seed(0)
        net = MLP([3], 2, hidden=[8])
        opt = torch.optim.Adam(net.parameters(), lr=1e-2, fused=True, **kw)
        if hook:
            calls = []
            opt.register_step_post_hook(lambda *a: calls.append(1))
        step = OptimizerStep(opt) if direct else opt.step
        for i in range(5):
            net.zero_grad(set_to_none=True)
            net(torch.randn(4, 3)).square().sum().backward()
            step()
            if i == 2:  # a checkpoint reload swaps the state tensors
                opt.load_state_dict(opt.state_dict())
        if hook:
            assert len(calls) == 5  # hooks make it take the plain path
        elif direct:
            assert step.direct and step._direct_args() is not None  # it did take the direct path
        return [p.detach().clone() for p in net.parameters()], opt.state_dict()

    (plain, plain_state), (direct, direct_state) = run(False), run(True)
    assert all(torch.equal(a, b) for a, b in zip(plain, direct))
    for a, b in zip(plain_state["state"].values(), direct_state["state"].values()):
        assert all(torch.equal(a[k], b[k]) for k in ("step", "exp_avg", "exp_avg_sq"))
    hooked, _ = run(True, hook=True)
    assert all(torch.equal(a, b) for a, b in zip(plain, hooked))


def test_add_batch_wraps_like_single_adds():
    a, b = ReplayBuffer(7, (2,), obs_dtype="uint8"), ReplayBuffer(7, (2,), obs_dtype="uint8")
    for start in range(0, 12, 4):
        obs = np.arange(start, start + 4)[:, None].repeat(2, 1).astype(np.float64)
        a.add_batch(obs, np.arange(4), obs[:, 0] / 2, obs + 1, obs[:, 0] > 9, k=[1, 2, 3, 4])
        for i in range(4):
            b.add(obs[i], i, obs[i, 0] / 2, obs[i] + 1, obs[i, 0] > 9, k=i + 1)
    assert a.pos == b.pos and len(a) == len(b)
    for name in ("obs", "next_obs", "action", "reward", "terminated", "k"):
        assert torch.equal(getattr(a, name), getattr(b, name)), name


def test_update_target_copies_parameters_and_buffers():
    net = nn.Sequential(nn.Linear(3, 4), nn.BatchNorm1d(4))
    p = DQNPolicy(net, lambda ps: torch.optim.SGD(ps, lr=0.1), ReplayBuffer(4, (3,)))
    with torch.no_grad():
        net[0].weight.add_(1.0)
    net[1].running_mean.add_(2.0)
    p.update_target()
    for a, b in zip(p.network.state_dict().values(), p.target.state_dict().values()):
        assert torch.equal(a, b)


def test_add_scalars_writes_one_event_tensorboard_reads_as_scalars(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
    from torch.utils.tensorboard import SummaryWriter

    from sc2hrl.loops.train import add_scalars

    tb = SummaryWriter(str(tmp_path))
    add_scalars(tb, {"episode/return": 3.0, "train/loss": 0.5}, 7)
    add_scalars(tb, {"episode/return": 4.0}, 9)
    tb.close()
    events = EventAccumulator(str(tmp_path))
    events.Reload()
    assert set(events.Tags()["scalars"]) == {"episode/return", "train/loss"}
    assert [(e.step, e.value) for e in events.Scalars("episode/return")] == [(7, 3.0), (9, 4.0)]


@pytest.mark.parametrize("loss", ["huber", "mse"])
@pytest.mark.parametrize("hidden", [[16, 16], [8], []])
def test_written_out_mlp_step_is_autograds_step(loss, hidden):
    """relu_mlp_q_grads (the DQN step of a ReLU MLP without autograd) gives autograd's losses and
    weights, step after step (Adam, grad clipping and large TD errors, on both sides of Huber's 1)."""
    def make():
        torch.manual_seed(1)
        replay = filled(ReplayBuffer(500, (3,), seed=3))
        replay.reward *= 5.0
        return DQNPolicy(MLP([3], 2, hidden=hidden), functools.partial(torch.optim.Adam, lr=1e-2, fused=True),
                         replay, gamma=0.9, loss=loss, grad_clip=0.5)
    autograd, written = make(), make()
    autograd.fast_step = False
    written.flat_burst = False  # the step by step path (test_flat_step.py: the flat burst)
    assert written._relu_linears() is not None and autograd._relu_linears() is None
    for _ in range(5):
        la, qa = autograd.optimise_many(8, 16)
        lw, qw = written.optimise_many(8, 16)
        autograd.update_target()
        written.update_target()
        assert torch.allclose(la, lw, rtol=1e-6) and torch.allclose(qa, qw, rtol=1e-6)
    for a, b in zip(autograd.params, written.params):
        assert torch.allclose(a, b, rtol=1e-5, atol=1e-7)


def test_written_out_step_leaves_other_nets_and_the_margin_to_autograd():
    def make(net, **kw):
        return DQNPolicy(net, functools.partial(torch.optim.Adam, lr=1e-2), filled(ReplayBuffer(500, (3,), seed=3)),
                         **kw)
    assert make(MLP([3], 2, hidden=[8], activation="tanh"))._relu_linears() is None
    assert make(nn.Sequential(nn.Linear(3, 8), nn.ReLU(), nn.Linear(8, 2)))._relu_linears() is None
    frozen = make(MLP([3], 2, hidden=[8]))
    frozen.network.net[1].bias.requires_grad_(False)
    assert frozen._relu_linears() is None
    hooked = make(MLP([3], 2, hidden=[8]))
    hooked.params[0].register_hook(lambda g: g)
    assert hooked._relu_linears() is None
    # the margin loss goes through autograd: it still moves the weights when TD alone would not
    margin = make(MLP([3], 2, hidden=[8]), margin=0.8)
    margin.replay.expert = torch.ones(500, dtype=torch.bool)
    margin.replay.reward.zero_()
    before = [p.clone() for p in margin.params]
    margin.optimise_many(3, 16)
    assert any(not torch.equal(a, b) for a, b in zip(before, margin.params))


def test_mlp_forward_is_the_sequential_and_hooks_still_fire():
    torch.manual_seed(0)
    net = MLP([2, 3], 4, hidden=[16, 8])
    x = torch.randn(5, 2, 3)
    assert torch.equal(net(x), net.net(x))
    seen = []
    net.net[1].register_forward_hook(lambda m, i, o: seen.append(o.shape))
    assert net.relu_linears() is None
    assert torch.equal(net(x), net.net(x)) and seen == [(5, 16), (5, 16)]


def test_numpy_forward_matches_torch_and_follows_the_optimiser():
    torch.manual_seed(0)
    net = MLP([2, 3], 4, hidden=[32, 16])
    x = np.random.default_rng(0).normal(size=(6, 2, 3)).astype(np.float32)
    assert np.allclose(net.numpy_q(x), net(torch.from_numpy(x)).detach().numpy(), atol=1e-5)
    opt = torch.optim.Adam(net.parameters(), lr=0.1)
    net(torch.from_numpy(x)).sum().backward()
    opt.step()
    net.load_state_dict({k: v * 2 for k, v in net.state_dict().items()})  # in place, as a checkpoint restore
    assert np.allclose(net.numpy_q(x), net(torch.from_numpy(x)).detach().numpy(), atol=1e-4)
    net.net[3].weight.data = torch.zeros(16, 32)  # new storage (what .to() does): the views are rebuilt
    assert np.allclose(net.numpy_q(x), net(torch.from_numpy(x)).detach().numpy(), atol=1e-5)
    net.net[1].bias = torch.nn.Parameter(torch.ones(32))  # a new Parameter object: the views follow it
    assert np.allclose(net.numpy_q(x), net(torch.from_numpy(x)).detach().numpy(), atol=1e-5)
    net.net[5] = torch.nn.Linear(16, 4)  # a replaced layer
    assert np.allclose(net.numpy_q(x), net(torch.from_numpy(x)).detach().numpy(), atol=1e-5)
    handle = net.net[2].register_forward_hook(lambda *a: None)  # a hook added after the views were made
    assert net.numpy_q(x) is None
    handle.remove()
    assert np.allclose(net.numpy_q(x), net(torch.from_numpy(x)).detach().numpy(), atol=1e-5)
    assert MLP([3], 2, activation="tanh").numpy_q(np.zeros((1, 3), np.float32)) is None
    net.double()
    assert net.numpy_q(x) is None


def test_agent_greedy_through_numpy_is_the_torch_argmax():
    from sc2hrl.agents.dqn import NUMPY_ACTING_ROWS, DQNAgent
    from sc2hrl.learning import LinearEpsilon

    torch.manual_seed(0)
    pol = DQNPolicy(MLP([4], 3, hidden=[32, 32]), functools.partial(torch.optim.Adam, lr=1e-3), ReplayBuffer(10, (4,)))
    agent = DQNAgent(pol, 3, LinearEpsilon(0.1, 0.1, 1), batch_size=4, learning_starts=10, seed=0)
    assert agent._numpy_q is not None
    obs = np.random.default_rng(1).normal(size=(NUMPY_ACTING_ROWS + 3, 4)).astype(np.float32)
    with torch.no_grad():
        expected = pol(torch.from_numpy(obs)).argmax(1).numpy()
    assert np.array_equal(agent.greedy(obs), expected)  # above the row limit: torch
    for i in range(NUMPY_ACTING_ROWS):
        assert agent.greedy(obs[i]).tolist() == [expected[i]]  # one unbatched observation
    assert np.array_equal(agent.greedy(obs[:NUMPY_ACTING_ROWS]), expected[:NUMPY_ACTING_ROWS])


def test_keep_freed_memory_applies_once_on_linux():
    import sys

    from sc2hrl.wiring.runtime import keep_freed_memory

    assert keep_freed_memory() is keep_freed_memory()
    assert keep_freed_memory() == sys.platform.startswith("linux")


def test_set_threads_limits_numpy_blas_too():
    """num_threads=N holds numpy's BLAS (OpenBLAS in numpy's wheels) to N threads, as torch."""
    import torch
    from threadpoolctl import threadpool_info, threadpool_limits

    from sc2hrl.wiring.runtime import set_threads

    blas = [d for d in threadpool_info() if d["user_api"] == "blas"]
    if not blas:
        pytest.skip("numpy is linked to no BLAS threadpoolctl knows")
    before = torch.get_num_threads()
    with threadpool_limits(limits=None):  # restores numpy's BLAS threads afterwards
        try:
            set_threads(1)
            assert torch.get_num_threads() == 1
            assert all(d["num_threads"] == 1 for d in threadpool_info() if d["user_api"] == "blas")
            with pytest.raises(ValueError, match="num_threads must be >= 0"):
                set_threads(-1)
        finally:
            torch.set_num_threads(before)
