"""FlatMLPBurst (a burst of DQN steps of a ReLU MLP on flat buffers with fused Adam) takes the same
steps as the step-by-step path and autograd, and survives whatever replaces a tensor under it."""

import functools
import io

import numpy as np
import pytest
import torch

from sc2hrl.learning import DQNPolicy, ReplayBuffer
from sc2hrl.networks import MLP


def filled(n=400, seed=0):
    replay = ReplayBuffer(500, (3,), seed=3)
    rng = np.random.default_rng(seed)
    obs = rng.normal(size=(n, 3)).astype(np.float32)
    replay.add_batch(obs, rng.integers(2, size=n), 5.0 * rng.normal(size=n), obs + 0.5, rng.random(n) < 0.1)
    return replay


def make(hidden=(16, 16), loss="huber", double=False, clip=0.5, fused=True, path="flat"):
    torch.manual_seed(1)
    adam = functools.partial(torch.optim.Adam, lr=1e-2, **({"fused": True} if fused else {"foreach": True}))
    policy = DQNPolicy(MLP([3], 2, hidden=list(hidden)), adam, filled(), gamma=0.9, loss=loss, double_dqn=double,
                       grad_clip=clip)
    policy.flat_burst = path == "flat"
    policy.fast_step = path != "autograd"
    return policy


def bursts(policy, n=4, steps=8, batch=16):
    out = []
    for _ in range(n):
        out.append([float(v) for v in policy.optimise_many(steps, batch)])
        policy.update_target()
    return out


def assert_same(a, b, la, lb):
    assert np.allclose(la, lb, rtol=1e-5, atol=1e-5)
    for p, q in zip(a.params, b.params):
        assert torch.allclose(p, q, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("double", [False, True])
@pytest.mark.parametrize("loss", ["huber", "mse"])
@pytest.mark.parametrize("hidden", [(16, 16), (8,), ()])
def test_flat_burst_takes_the_step_by_step_and_autograd_steps(hidden, loss, double):
    flat, steps, autograd = (make(hidden, loss, double, path=p) for p in ("flat", "steps", "autograd"))
    lf, ls, la = bursts(flat), bursts(steps), bursts(autograd)
    assert flat._flat is not None and flat._flat._ptrs is not None  # it ran (from the second burst on)
    assert steps._flat is None and autograd._flat is None
    assert flat.updates == steps.updates == autograd.updates == 32
    assert_same(flat, steps, lf, ls)
    assert_same(flat, autograd, lf, la)
    # Adam's state: the same moments and step counts, under the same parameter objects
    sf, ss = flat.optimizer.state, steps.optimizer.state
    for p, q in zip(flat.params, steps.params):
        assert float(sf[p]["step"]) == float(ss[q]["step"]) == 32
        assert torch.allclose(sf[p]["exp_avg_sq"], ss[q]["exp_avg_sq"], rtol=1e-4, atol=1e-9)


def test_the_clip_binds_in_the_flat_burst():
    """With rewards of scale 5 and a clip of 0.05, every step is clipped: the flat norm still
    scales the steps as clip_grad_norm_ does."""
    flat, steps = make(clip=0.05, path="flat"), make(clip=0.05, path="steps")
    assert_same(flat, steps, bursts(flat), bursts(steps))


def test_flat_parameters_are_views_the_rest_of_the_package_follows():
    policy = make()
    names = list(policy.network.state_dict())
    ids = [id(p) for p in policy.params]
    bursts(policy, n=2)
    flat = policy._flat._flat["param"]
    assert [id(p) for p in policy.params] == ids and list(policy.network.state_dict()) == names
    assert all(p.untyped_storage().data_ptr() == flat.untyped_storage().data_ptr() for p in policy.params)
    # acting through numpy's views and the target copy see the trained weights
    x = np.random.default_rng(0).normal(size=(5, 3)).astype(np.float32)
    assert np.allclose(policy.network.numpy_q(x), policy.network(torch.from_numpy(x)).detach().numpy(), atol=1e-5)
    policy.update_target()
    assert all(torch.equal(a, b) for a, b in zip(policy.params, policy.target.parameters()))


def test_flat_burst_resumes_from_a_checkpoint_as_if_never_stopped():
    """A checkpoint (torch.save of get_state) loaded into a fresh policy, or back into the one that
    wrote it (load_state_dict replaces Adam's moments under its flat buffers), continues with the
    uninterrupted run's steps."""
    whole, first = make(), make()
    lw = bursts(whole, n=2)
    bursts(first, n=1)
    buf = io.BytesIO()
    torch.save({"policy": first.get_state(with_replay=True), "rng": first.replay.generator.get_state()}, buf)
    buf.seek(0)
    saved = torch.load(buf, weights_only=False)  # (loaded twice: load_state_dict keeps Adam's step tensors)
    resumed = make()
    resumed.set_state(saved["policy"])
    resumed.replay.generator.set_state(saved["rng"])
    assert_same(resumed, whole, bursts(resumed, n=1), lw[1:])
    bursts(first, n=1)  # on past the checkpoint, then back to it
    buf.seek(0)
    saved = torch.load(buf, weights_only=False)
    first.set_state(saved["policy"])
    first.replay.generator.set_state(saved["rng"])
    assert_same(first, whole, bursts(first, n=1), lw[1:])


def test_single_steps_between_bursts_keep_the_flat_buffers_honest():
    """optimise() writes fresh gradient tensors over the flat ones: the next burst binds again."""
    flat, steps = make(), make(path="steps")
    for policy in (flat, steps):
        bursts(policy, n=2)
        policy.optimise(policy.sample(16))
        bursts(policy, n=2)
    assert_same(flat, steps, [0.0], [0.0])


def test_flat_burst_stays_off_where_it_cannot_apply():
    foreach = make(fused=False)
    bursts(foreach, n=2)
    assert foreach._flat is not None and foreach._flat._ptrs is None  # tried, refused
    first = make()
    first.optimise_many(4, 16)  # Adam's state is created by the first, plain step
    assert first._flat._ptrs is None
    margin = DQNPolicy(MLP([3], 2, hidden=[8]), functools.partial(torch.optim.Adam, lr=1e-2, fused=True), filled(),
                       margin=0.8)
    margin.replay.expert = torch.ones(500, dtype=torch.bool)
    bursts(margin, n=2)
    assert margin._flat is None
