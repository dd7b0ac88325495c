"""PPO: GAE and the clipped loss on hand-made numbers, the agent's rollout bookkeeping, and the
agent through the train loop (smoke, determinism, exact resume, learning beyond random)."""

import csv
import math

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir

from sc2hrl.agents.ppo import PPOAgent
from sc2hrl.config.store import register_configs
from sc2hrl.learning.ppo import clipped_loss, explained_variance, gae
from sc2hrl.loops.rollout import rollout
from sc2hrl.loops.train import Trainer
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_env, build_vector_env
from sc2hrl.wiring.runtime import seed_everything
from tests.conftest import ROOT, run_entry

register_configs()


def column(values):
    return torch.tensor(values, dtype=torch.float32)[:, None]  # (T, N=1)


REWARDS, VALUES = column([1, 2, 3, 4]), column([0.5, 1.0, 1.5, 2.0])
NEXT = column([1.0, 1.5, 9.0, 2.5])  # V(s_{t+1}) of the state each step reached


@pytest.mark.parametrize("end,expected", [
    (None, [9.654944, 11.4652, 12.66, 4.25]),  # delta_t = r + 0.9 V' - V, A_t = delta_t + 0.72 A_{t+1}
    ("terminated", [2.12, 1.0, 12.66, 4.25]),  # step 1 terminal: no bootstrap, the recursion stops
    ("truncated", [3.092, 2.35, 12.66, 4.25]),  # step 1 a time limit: bootstraps from V', the recursion stops
])
def test_gae_exact_numbers_on_a_hand_made_trajectory(end, expected):
    terminated, truncated = torch.zeros(4, 1, dtype=torch.bool), torch.zeros(4, 1, dtype=torch.bool)
    if end:
        {"terminated": terminated, "truncated": truncated}[end][1] = True
    adv, ret = gae(REWARDS, VALUES, NEXT, terminated, truncated, gamma=0.9, lam=0.8)
    assert torch.allclose(adv[:, 0], torch.tensor(expected), atol=1e-5)
    assert torch.allclose(ret, adv + VALUES)


def test_clipped_loss_exact_numbers():
    ratio_log = torch.log(torch.tensor([1.5, 1.5]))
    loss, stats = clipped_loss(ratio_log, torch.zeros(2), torch.tensor([1.0, -1.0]), torch.tensor([1.0, 3.0]),
                               torch.tensor([0.5, 0.5]), torch.tensor([1.0, 0.0]), torch.ones(2),
                               clip=0.2, value_coef=0.5, entropy_coef=0.01, clip_value=True)
    # policy: A=+1 keeps the clipped -1.2, A=-1 the unclipped 1.5 -> 0.15; value: 0.5 * mean(max(0, 0.09),
    # max(9, 0.49)) = 2.2725; loss = 0.15 + 0.5 * 2.2725 - 0.01 * 1
    assert stats["policy_loss"].item() == pytest.approx(0.15, abs=1e-6)
    assert stats["value_loss"].item() == pytest.approx(2.2725, abs=1e-6)
    assert loss.item() == pytest.approx(1.27625, abs=1e-6)
    assert stats["clip_fraction"].item() == 1.0
    assert stats["approx_kl"].item() == pytest.approx(0.5 - math.log(1.5), abs=1e-6)
    _, unclipped = clipped_loss(ratio_log, torch.zeros(2), torch.tensor([1.0, -1.0]), torch.tensor([1.0, 3.0]),
                                torch.tensor([0.5, 0.5]), torch.tensor([1.0, 0.0]), torch.ones(2), clip_value=False)
    assert unclipped["value_loss"].item() == pytest.approx(0.5 * (0 + 9) / 2, abs=1e-6)
    assert explained_variance(torch.tensor([1.0, 2.0, 3.0]), torch.tensor([1.0, 2.0, 3.0])) == 1.0


class ValueOfObs(torch.nn.Module):
    """logits 0, value = obs[0] * 10: the bootstrap value is visible."""

    def __init__(self):
        super().__init__()
        self.w = torch.nn.Parameter(torch.zeros(1))

    def forward(self, x):
        return torch.zeros(len(x), 2) + self.w, x[:, 0] * 10.0


def test_a_truncated_step_stores_the_value_of_the_final_state_and_the_rollout_triggers_an_update():
    net = ValueOfObs()
    agent = PPOAgent(net, torch.optim.SGD(net.parameters(), lr=0.0), 2, (1,), num_envs=2, rollout_steps=2,
                     epochs=1, minibatches=2)
    obs = np.array([[0.1], [0.2]], np.float32)
    actions = agent.act_batch(obs)
    agent.observe_batch(obs, actions, [1.0, 1.0], np.array([[0.7], [0.3]], np.float32), [False, False], [True, False])
    assert agent.boot[0].tolist() == pytest.approx([7.0, 0.0]) and agent.t == 1 and agent.updates == 0
    agent.observe_batch(obs, agent.act_batch(obs), [0.0, 0.0], obs, [False, False], [False, False])
    assert agent.updates == 1 and agent.t == 0 and agent.steps == 4
    stats = agent.pop_stats()
    assert math.isfinite(stats["train/loss"]) and "train/approx_kl" in stats


def compose_ppo(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("train", overrides=["agent=ppo", "train.progress=false", *overrides])


def train_in_process(cfg, run):
    seed_everything(cfg.seed)  # as train.py does: the network's initialisation
    env = build_vector_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    Trainer(agent, env, lambda: build_env(cfg), cfg, run).run()
    return agent


def rows(run):
    with open(run / "results" / "episodes.csv", newline="") as f:
        return [{k: v for k, v in r.items() if k != "wall_time"} for r in csv.DictReader(f)]


def test_ppo_trains_through_the_loop_and_is_deterministic(tmp_path):
    cfg = compose_ppo("train.episodes=12", "agent.rollout_steps=32", "env.num_envs=2", "seed=4")
    a = train_in_process(cfg, tmp_path / "a")
    train_in_process(cfg, tmp_path / "b")
    assert a.updates > 0 and (tmp_path / "a" / "checkpoints" / "latest.pt").is_file()
    assert rows(tmp_path / "a") == rows(tmp_path / "b")  # same seed: same returns, same losses
    assert any(r["loss"] != "nan" for r in rows(tmp_path / "a"))


def test_ppo_resume_continues_exactly(tmp_path):
    common = ["agent=ppo", "agent.rollout_steps=32", "train.save_replay=true", "seed=3", "train.progress=false",
              "train.model_save_period=100"]
    run_entry("train.py", *common, "train.episodes=16", f"hydra.run.dir={tmp_path / 'straight'}")
    run_entry("train.py", *common, "train.episodes=7", f"hydra.run.dir={tmp_path / 'split'}")  # mid-rollout
    run_entry("train.py", f"resume={tmp_path / 'split'}", "train.episodes=16")
    assert rows(tmp_path / "split") == rows(tmp_path / "straight")


@pytest.mark.parametrize("precision", ["float32", "bfloat16"])
def test_ppo_learns_cartpole_far_beyond_a_random_policy(tmp_path, precision):
    cfg = compose_ppo("env=gym", "env.id=CartPole-v1", "env.num_envs=4", "train.max_steps=40000",
                      "train.episodes=100000", "seed=0", f"agent.precision={precision}")
    agent = train_in_process(cfg, tmp_path / "run")
    agent.eval()
    learned = rollout(agent, lambda: build_env(cfg), episodes=10, num_envs=5, seed=100).mean

    class Uniform:
        learning, needs_infos = False, False
        rng = np.random.default_rng(0)

        def train(self):
            return self

        eval = train

        def reset_streams(self, streams):
            pass

        def act_batch(self, obs, infos=None, streams=None):
            return self.rng.integers(2, size=len(obs))

    random = rollout(Uniform(), lambda: build_env(cfg), episodes=10, num_envs=5, seed=100).mean
    assert learned > 3 * random, (learned, random)


def test_separate_critic_trunk_keeps_the_value_loss_off_the_policy_features():
    from sc2hrl.networks.actor_critic import ActorCritic

    torch.manual_seed(0)
    net = ActorCritic((4,), 2, hidden=(8, 8), shared=False)
    obs = torch.randn(5, 4)
    logits, value = net(obs)
    assert logits.shape == (5, 2) and value.shape == (5,)
    value.sum().backward()  # a pure value loss
    assert all(p.grad is None or not p.grad.any() for p in [*net.trunk.parameters(), *net.policy.parameters()])
    assert any(p.grad is not None and p.grad.any() for p in net.value.parameters())
    with pytest.raises(ValueError, match="shared=false"):
        ActorCritic((2, 8, 8), 64, kind="fully_conv", grid=[8, 8], shared=False)


class TinyActorCritic(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.pi, self.v = torch.nn.Linear(2, 3), torch.nn.Linear(2, 1)

    def forward(self, x):
        return self.pi(x), self.v(x).squeeze(-1)


def a2c_preset():
    """The agent=a2c group's values, read from its yaml (what a user gets)."""
    from omegaconf import OmegaConf

    return OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "agent" / "a2c.yaml").agent)


def test_a2c_preset_is_one_a2c_step_the_policy_gradient_on_n_step_returns():
    """agent=a2c is PPOAgent with one pass of one minibatch: its update must equal, to float precision,
    a hand-written A2C step: -mean(log pi(a) * (R - V)) + value_coef * 0.5 * mean((V - R)^2) - beta * mean(H),
    R the n-step discounted return bootstrapped from V at the rollout's end (Mnih et al. 2016)."""
    hp = a2c_preset()
    assert hp["epochs"] == 1 and hp["minibatches"] == 1 and hp["gae_lambda"] == 1.0
    torch.manual_seed(0)
    net = TinyActorCritic()
    before = TinyActorCritic()
    before.load_state_dict(net.state_dict())
    hp["rollout_steps"] = 3
    agent = PPOAgent(net, torch.optim.SGD(net.parameters(), lr=1.0), 3, (2,), num_envs=2, **hp)
    gen = np.random.default_rng(1)
    obs_seq = [gen.normal(size=(2, 2)).astype(np.float32) for _ in range(4)]
    rewards = [[1.0, 0.0], [0.0, 2.0], [0.5, -1.0]]
    actions = []
    for t in range(3):
        a = agent.act_batch(obs_seq[t])
        actions.append(a)
        agent.observe_batch(obs_seq[t], a, rewards[t], obs_seq[t + 1], [False, False], [False, False])
    assert agent.updates == 1

    obs = torch.as_tensor(np.stack(obs_seq[:3]))  # (T, N, 2)
    logits, values = before(obs.reshape(6, 2))
    with torch.no_grad():
        ret = before(torch.as_tensor(obs_seq[3]))[1]  # bootstrap V(s_T)
        returns = torch.zeros(3, 2)
        for t in (2, 1, 0):
            ret = torch.tensor(rewards[t]) + 0.99 * ret  # the schema's gamma, which a2c keeps
            returns[t] = ret
        returns = returns.reshape(6)
        adv = returns - values.detach()
    dist = torch.distributions.Categorical(logits=logits)
    taken = torch.as_tensor(np.stack(actions)).reshape(6)
    loss = (-(dist.log_prob(taken) * adv).mean() + hp["value_coef"] * 0.5 * ((values - returns) ** 2).mean()
            - hp["entropy_coef"] * dist.entropy().mean())
    grads = torch.autograd.grad(loss, list(before.parameters()))
    assert torch.sqrt(sum((g ** 2).sum() for g in grads)) < hp["max_grad_norm"]  # no clipping in this step
    for p_new, p_old, g in zip(net.parameters(), before.parameters(), grads):
        assert torch.allclose(p_new.detach(), p_old.detach() - g, atol=1e-6), (p_new, p_old - g)
