"""action_space=pysc2 (pysc2's full action space over SC2LE's observation), network=sc2le and PPO on it."""

import math

import numpy as np
import pytest
import torch
from pysc2.lib import actions as sc_actions

from sc2hrl.agents.ppo import PPOAgent
from sc2hrl.envs.sc2le import FUNCTIONS, Interface, SC2LEEnv
from sc2hrl.learning.calls import CallDistribution, call_distribution
from sc2hrl.networks.sc2le import MASKED, SC2LEFullyConv

F = sc_actions.FUNCTIONS


def test_a_calls_log_probability_counts_the_function_and_only_the_arguments_it_takes():
    # two functions, two argument heads of 3 and 2 values; function 0 takes argument 0, function 1 both
    logits = torch.tensor([[0.0, math.log(3.0), 0.0, 0.0, math.log(2.0), 0.0, math.log(3.0)]])
    uses = torch.tensor([[True, False], [True, True]])
    dist = CallDistribution(logits, [2, 3, 2], uses)
    # p(f) = (1/4, 3/4); p(a0) = (1/4, 1/4, 2/4); p(a1) = (1/4, 3/4)
    lp0 = dist.log_prob(torch.tensor([[0, 2, 1]]))
    assert lp0.item() == pytest.approx(math.log(1 / 4) + math.log(2 / 4))  # a1 not taken by function 0
    lp1 = dist.log_prob(torch.tensor([[1, 2, 1]]))
    assert lp1.item() == pytest.approx(math.log(3 / 4) + math.log(2 / 4) + math.log(3 / 4))

    def h(p):
        return -sum(x * math.log(x) for x in p)

    assert dist.entropy(torch.tensor([[0, 0, 0]])).item() == pytest.approx(h([1 / 4, 3 / 4]) + h([1 / 4, 1 / 4, 1 / 2]))
    assert dist.entropy(torch.tensor([[1, 0, 0]])).item() == pytest.approx(
        h([1 / 4, 3 / 4]) + h([1 / 4, 1 / 4, 1 / 2]) + h([1 / 4, 3 / 4]))


def test_sampling_never_draws_a_masked_function_and_follows_the_probabilities():
    logits = torch.tensor([[MASKED, 0.0, math.log(3.0), 0.0, 0.0]]).repeat(20000, 1)
    dist = CallDistribution(logits, [3, 2], torch.ones(3, 1, dtype=torch.bool))
    draws = dist.sample(torch.Generator().manual_seed(0))
    assert (draws[:, 0] != 0).all()
    assert (draws[:, 0] == 2).float().mean().item() == pytest.approx(0.75, abs=0.015)
    assert dist.mode()[0].tolist() == [2, 0]


def test_the_interface_maps_actions_to_the_calls_pysc2_expects():
    iface = Interface(16)
    assert iface.nvec[0] == len(F) == 573 and iface.nvec[1:4] == (256, 256, 256)
    a = np.zeros(len(iface.nvec), np.int64)
    a[0], a[1 + 3], a[1 + 0] = int(F.Attack_screen.id), 1, 5 * 16 + 7  # queued, screen (x 7, y 5)
    call = iface.call(a)
    assert call.function == F.Attack_screen.id and call.arguments == [[1], [7, 5]]
    a[0], a[1 + 1] = int(F.move_camera.id), 15 * 16 + 8
    assert iface.call(a, minimap_size=64).arguments == [[32, 60]]  # the minimap pixel scaled to 64
    a[0], a[1 + 10] = int(F.select_idle_worker.id), 2
    assert iface.call(a).arguments == [[2]]
    assert iface.uses[int(F.no_op.id)].sum() == 0 and iface.uses[int(F.select_rect.id)].sum() == 3


def test_the_observation_carries_the_layers_the_player_vector_and_the_available_functions():
    iface = Interface(16, ["player_relative", "unit_type", "unit_hit_points_ratio"], ["camera"])
    from pysc2.lib import features

    screen = np.zeros((1, 27, 16, 16), np.int32)
    names = features.ScreenFeatures._fields
    screen[0, names.index("player_relative"), 3, 4] = 1
    screen[0, names.index("unit_type"), 3, 4] = 48  # a marine
    screen[0, names.index("unit_hit_points_ratio"), 3, 4] = 255
    minimap = np.zeros((1, 11, 64, 64), np.int32)
    minimap[0, features.MinimapFeatures._fields.index("camera"), :32] = 1
    player = np.zeros((1, 11))
    player[0, 1] = 50  # minerals
    obs = iface.encode(screen, minimap, player, [[0, 1, int(F.Attack_screen.id)]])[0]
    assert obs.shape == iface.shape and obs[0, 3, 4] == 1 and obs[:4].sum() == 1  # player_relative one-hot
    assert obs[4 + 0, 3, 4] == 1  # the marine's unit_type channel (kind 0)
    assert obs[4 + iface.screen[1].channels, 3, 4] == pytest.approx(1.0)
    assert obs[iface.n_screen, :8].all() and not obs[iface.n_screen, 8:].any()  # the camera, resampled
    assert obs[iface.player_plane].reshape(-1)[1] == pytest.approx(math.log1p(50))
    available = iface.available(obs[None])[0]
    assert set(np.flatnonzero(available)) == {0, 1, int(F.Attack_screen.id)}


def test_the_network_masks_the_functions_that_are_not_available():
    iface = Interface(16)
    net = SC2LEFullyConv(iface.shape, iface.n_functions, iface)
    obs = torch.zeros((2, *iface.shape))
    mask = obs[:, iface.mask_plane:].reshape(2, -1)
    mask[0, [0, 7]] = 1.0
    mask[1, [0, 2, 3]] = 1.0
    logits, value = net(obs)
    assert logits.shape == (2, sum(iface.nvec)) and value.shape == (2,)
    fn = logits[:, :iface.n_functions]
    assert set(torch.nonzero(fn[0] > MASKED / 2).flatten().tolist()) == {0, 7}
    assert set(torch.nonzero(fn[1] > MASKED / 2).flatten().tolist()) == {0, 2, 3}


def _tiny_agent(seed=0, precision="float32"):
    iface = Interface(8, ["player_relative"], ["camera"])
    torch.manual_seed(seed)
    net = SC2LEFullyConv(iface.shape, iface.n_functions, iface, embed=2, channels=[4], kernels=[3], fc=16, fc_pool=2)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    agent = PPOAgent(net, opt, iface.n_functions, iface.shape, num_envs=2, rollout_steps=2, epochs=1, minibatches=1,
                     seed=seed, make_dist=call_distribution(iface), action_shape=(len(iface.nvec),),
                     precision=precision)
    return iface, net, agent


def _tiny_obs(iface, steps=3):
    obs = np.random.default_rng(0).random((steps, 2, *iface.shape)).astype(np.float32)
    obs[:, :, iface.mask_plane:] = 0
    flat = obs[:, :, iface.mask_plane:].reshape(steps, 2, -1)
    flat[:, :, [0, 1, 7, 12]] = 1.0  # no_op, move_camera, select_army-like ids available
    return obs


def test_bfloat16_precision_runs_the_forward_passes_in_bfloat16_and_keeps_the_weights_float32():
    iface, net32, a32 = _tiny_agent()
    _, net16, a16 = _tiny_agent(precision="bfloat16")
    obs = torch.as_tensor(_tiny_obs(iface)[0])
    seen = []
    hook = net16.fc.register_forward_hook(lambda module, inputs, output: seen.append(output.dtype))
    logits16, value16 = a16.forward(obs)
    hook.remove()
    logits32, value32 = a32.forward(obs)
    assert seen == [torch.bfloat16] and logits16.dtype == value16.dtype == torch.float32
    finite = logits32 > -1e8  # the masked functions are -1e9 in both
    assert torch.equal(finite, logits16 > -1e8)
    assert not torch.equal(logits16[finite], logits32[finite])  # rounded ...
    assert torch.allclose(logits16[finite], logits32[finite], atol=0.05)  # ... to bfloat16's 3 digits
    assert torch.allclose(value16, value32, atol=0.05)
    before = torch.cat([p.detach().flatten() for p in net32.parameters()])
    for t, o in enumerate(_tiny_obs(iface)[:2]):  # one rollout, one update, as in float32
        for agent in (a32, a16):
            actions = agent.act_batch(o)
            agent.observe_batch(o, actions, np.array([1.0, 0.0]), o, np.array([False, t == 1]), np.zeros(2, bool))
        assert torch.equal(a16.actions[t], a32.actions[t])  # the same draws from the same generator
    assert a16.updates == a32.updates == 1 and all(p.dtype == torch.float32 for p in net16.parameters())
    step16 = torch.cat([p.detach().flatten() for p in net16.parameters()]) - before
    step32 = torch.cat([p.detach().flatten() for p in net32.parameters()]) - before
    assert step32.abs().max() > 5e-4  # Adam moved the weights by about its lr ...
    assert torch.cosine_similarity(step16, step32, dim=0) > 0.9, "bfloat16's update is not float32's"
    with pytest.raises(ValueError, match="agent.precision must be one of"):
        _tiny_agent(precision="float16")


def test_one_update_is_the_clipped_ppo_step_of_the_calls_log_probabilities():
    """A tape of one rollout: the agent's update equals the same loss computed by hand on the tape."""
    iface, net, agent = _tiny_agent()
    obs = _tiny_obs(iface)
    reference = SC2LEFullyConv(iface.shape, iface.n_functions, iface, embed=2, channels=[4], kernels=[3], fc=16,
                               fc_pool=2)
    reference.load_state_dict(net.state_dict())
    tape = []
    for t in range(2):
        a = agent.act_batch(obs[t])
        tape.append((obs[t], a, agent._pending[1].clone(), agent._pending[2].clone()))
        agent.observe_batch(obs[t], a, np.array([1.0, 0.0]), obs[t + 1], np.array([False, t == 1]), np.zeros(2, bool))
    # the same update by hand
    dist_of = call_distribution(iface)
    o = torch.as_tensor(np.stack([x[0] for x in tape]))
    acts = torch.as_tensor(np.stack([x[1] for x in tape]))
    old_lp, old_v = torch.stack([x[2] for x in tape]), torch.stack([x[3] for x in tape])
    with torch.no_grad():
        last = reference(torch.as_tensor(obs[2]))[1]
    rewards = torch.tensor([[1.0, 0.0], [1.0, 0.0]])
    term = torch.tensor([[False, False], [False, True]])
    nxt = torch.cat([old_v[1:], last[None]])
    from sc2hrl.learning.ppo import clipped_loss, gae

    adv, ret = gae(rewards, old_v, nxt, term, torch.zeros_like(term), agent.gamma, agent.lam)
    gen = torch.Generator().manual_seed(0)
    gen.set_state(agent.gen.get_state())  # the agent drew its minibatch order from its generator
    opt = torch.optim.Adam(reference.parameters(), lr=1e-3)
    logits, values = reference(o.reshape(4, *iface.shape))
    dist = dist_of(logits)
    a4 = acts.reshape(4, -1)
    adv4 = adv.reshape(4)
    adv4 = (adv4 - adv4.mean()) / (adv4.std() + 1e-8)
    loss, _ = clipped_loss(dist.log_prob(a4), old_lp.reshape(4), adv4, values, old_v.reshape(4), ret.reshape(4),
                           dist.entropy(a4), agent.clip, agent.value_coef, agent.entropy_coef, agent.clip_value)
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(list(reference.parameters()), agent.max_grad_norm)
    opt.step()
    for (name, p), q in zip(net.named_parameters(), reference.parameters()):
        assert torch.allclose(p, q, atol=1e-6), name  # one minibatch: the order does not matter


def test_the_facade_and_the_batched_core_give_the_same_observations_and_rewards():
    from sc2hrl.engine import BatchedWorld, make_env
    from sc2hrl.envs.sc2le import BatchedSC2LEEnv

    for map_name in ("CollectMineralShards", "FindAndDefeatZerglings", "BuildMarines"):
        iface = Interface(16)
        facade = SC2LEEnv(lambda seed, m=map_name: make_env(m, screen_size=16, minimap_size=64, random_seed=seed), iface)
        batched = BatchedSC2LEEnv(BatchedWorld(map_name, 2, seed=5, screen_size=16), iface, minimap_size=64)
        o1, _ = facade.reset(seed=5)
        o2, _ = batched.reset(seed=5)
        assert np.array_equal(o1, o2[0]), map_name
        rng = np.random.default_rng(0)
        for step in range(40):
            available = np.flatnonzero(iface.available(o1[None])[0])
            a = np.array([rng.integers(n) for n in iface.nvec])
            a[0] = rng.choice(available)
            o1, r1, t1, u1, _ = facade.step(a)
            o2, r2, t2, u2, _ = batched.step(np.stack([a, a]))
            assert np.array_equal(o1, o2[0]) and r1 == r2[0] and t1 == t2[0], (map_name, step, FUNCTIONS[a[0]].name)


def test_dqn_refuses_the_call_action_space_with_a_clear_error(tmp_path):
    from tests.conftest import run_entry

    proc = run_entry("train.py", "env=move2beacon", "action_space=pysc2", f"hydra.run.dir={tmp_path / 'r'}",
                     check=False)
    assert proc.returncode == 2 and "agent=ppo network=sc2le" in proc.stderr


def test_experiment_sc2le_trains_and_evaluates_on_a_map(tmp_path):
    from tests.conftest import run_entry

    run = tmp_path / "run"
    run_entry("train.py", "experiment=sc2le", "env=build_marines", "env.num_envs=4", "agent.rollout_steps=8",
              "train.max_steps=96", "eval.every_episodes=0", "train.progress=false", f"hydra.run.dir={run}")
    run_entry("evaluate.py", f"run={run}", "episodes=1", "progress=false", "batched=true")
    assert (run / "results" / "evaluations.csv").exists()
    refused = run_entry("evaluate.py", f"run={run}", "episodes=1", "progress=false", "epsilon=0.05", check=False)
    assert refused.returncode == 2 and "epsilon= draws a uniform action of a discrete action space" in refused.stderr
    run_entry("train.py", "experiment=sc2le", "env=move2beacon", "env.num_envs=2", "env.batched=false",
              "agent.rollout_steps=8", "train.max_steps=32", "eval.every_episodes=0", "train.progress=false",
              f"hydra.run.dir={tmp_path / 'facades'}")  # the façades (pysc2 calls through EmbeddedSC2Env)
    run_entry("evaluate.py", f"run={tmp_path / 'facades'}", "episodes=1", "num_envs=1", "progress=false", "gif=1")
