"""Micro-benchmark of the DQN hot path: one gradient step and one env step of the loop, variants
timed in the same process, alternating round by round, reported as ratios to the old code.

    python benchmarks/update_step.py [--rounds 15] [--steps 128] [--compile]

The gradient step uses rl-zoo's CartPole hyperparameters (MLP [256, 256], batch 64, Huber loss,
grad clip 10, Adam) and bursts of 128 steps as ``train_freq=256, gradient_steps=128`` runs them.
"before" is a copy of the update as it was (a ``sample`` + ``optimise`` per step, foreach Adam,
``clip_grad_norm_``, ``load_state_dict`` target copies, the MLP through ``nn.Sequential`` and
autograd); the other rows change one thing at a time up to the package's current path
(``optimise_many``, which also zeroes grads without ``zero_grad``'s hooks and sums Q once per burst,
then the ReLU MLP's step written out and its functional forward, then ``FlatMLPBurst``'s flat
parameter, gradient and moment buffers). The env-step rows time
``act_batch`` + ``env.step`` + ``observe_batch`` below ``learning_starts`` (no updates); the last
rows one episode's TensorBoard scalars. The script holds torch to one thread and leaves numpy's
BLAS on its default (a thread per core); the "now" rows hold that to one thread too, as a run's
``set_threads`` does.
Writes ``benchmarks/results/dqn_speed/update_step.md``. Absolute times depend on the machine and its load;
only the ratios of one run are meant to be compared.
"""

from __future__ import annotations

import argparse
import functools
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from threadpoolctl import threadpool_limits
from torch import nn

import sc2hrl  # noqa: F401 - the pysc2 protobuf setting, as in train.py (it makes TensorBoard slower)
from sc2hrl.agents.dqn import DQNAgent
from sc2hrl.envs.vector import SyncVectorEnv
from sc2hrl.learning import DQNPolicy, LinearEpsilon, ReplayBuffer
from sc2hrl.learning.optim import clip_grad_norm
from sc2hrl.networks import MLP

OUT = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "dqn_speed" / "update_step.md"
BATCH, BURST, OBS, ACTIONS = 64, 128, 4, 2


class SequentialMLP(MLP):
    """The MLP as it was before the fast paths: forward through ``nn.Sequential`` and, with no
    ``relu_linears``, autograd for the gradient step and torch for acting."""

    def relu_linears(self):
        return None


def make_policy(optim: dict, double: bool = False, seed: int = 0, net_cls: type = SequentialMLP) -> DQNPolicy:
    torch.manual_seed(seed)
    replay = ReplayBuffer(100_000, (OBS,), seed=seed)
    rng = np.random.default_rng(seed)
    n = 20_000
    replay.add_batch(rng.normal(size=(n, OBS)), rng.integers(ACTIONS, size=n), np.ones(n), rng.normal(size=(n, OBS)),
                     rng.random(n) < 0.02)
    return DQNPolicy(net_cls([OBS], ACTIONS, hidden=[256, 256]), functools.partial(torch.optim.Adam, lr=2.3e-3, **optim),
                     replay, gamma=0.99, loss="huber", double_dqn=double, grad_clip=10.0)


def old_step(policy: DQNPolicy, lean_clip: bool = False, direct_adam: bool = False) -> None:
    """The update as it was before this benchmark: sample, forward, target forward, clip_grad_norm_."""
    batch = policy.sample(BATCH)
    q = policy.network(batch.obs).gather(1, batch.action.unsqueeze(1)).squeeze(1)
    y = policy.td_target(batch.reward, batch.next_obs, batch.terminated, batch.k)
    loss = policy.loss_fn(q, y)
    policy.optimizer.zero_grad(set_to_none=True)
    loss.backward()
    if lean_clip:
        clip_grad_norm([p.grad for p in policy.params], policy.grad_clip)
    else:
        nn.utils.clip_grad_norm_(policy.network.parameters(), policy.grad_clip, foreach=True)
    if direct_adam:
        policy._optimizer_step()
    else:
        policy.optimizer.step()


def burst_old(policy: DQNPolicy, steps: int, lean_clip: bool = False, old_target: bool = True,
              direct_adam: bool = False) -> None:
    for s in range(steps):
        old_step(policy, lean_clip, direct_adam)
        if s % BURST == BURST - 1:  # a target copy per burst (zoo: every 10 env steps, 25 per burst)
            for _ in range(25):
                if old_target:
                    policy.target.load_state_dict(policy.network.state_dict())
                else:
                    policy.update_target()


def burst_new(policy: DQNPolicy, steps: int) -> None:
    for s in range(0, steps, BURST):
        policy.optimise_many(min(BURST, steps - s), BATCH)
        for _ in range(25):
            policy.update_target()


def compiled_step_variant(steps_per_round: int):
    """``torch.compile`` of the whole old update (compile time reported separately)."""
    policy = make_policy({"fused": True})

    def step(obs, action, reward, next_obs, terminated):
        q = policy.network(obs).gather(1, action.unsqueeze(1)).squeeze(1)
        with torch.no_grad():
            y = reward + 0.99 * (1.0 - terminated) * policy.target(next_obs).max(dim=1).values
        loss = policy.loss_fn(q, y)
        loss.backward()
        return loss.detach()

    compiled = torch.compile(step)

    def run(steps: int) -> None:
        for _ in range(steps):
            b = policy.sample(BATCH)
            policy.optimizer.zero_grad(set_to_none=True)
            compiled(b.obs, b.action, b.reward, b.next_obs, b.terminated)
            nn.utils.clip_grad_norm_(policy.params, 10.0, foreach=True)
            policy.optimizer.step()
    t0 = time.perf_counter()
    run(3)
    return run, time.perf_counter() - t0


# -- env step of the loop ----------------------------------------------------------------------
def old_add_batch(replay: ReplayBuffer, obs, action, reward, next_obs, terminated) -> None:
    """ReplayBuffer.add_batch as it was: torch index writes of every field."""
    obs = torch.as_tensor(np.asarray(obs))
    n = obs.shape[0]
    idx = (torch.arange(n) + replay.pos) % replay.capacity
    replay.obs[idx] = obs.to(replay.obs.dtype)
    replay.next_obs[idx] = torch.as_tensor(np.asarray(next_obs)).to(replay.obs.dtype)
    replay.action[idx] = torch.as_tensor(np.asarray(action)).long()
    replay.reward[idx] = torch.as_tensor(np.asarray(reward, dtype=np.float32))
    replay.terminated[idx] = torch.as_tensor(np.asarray(terminated, dtype=np.float32))
    replay.k[idx] = 1.0
    replay.pos = (replay.pos + n) % replay.capacity
    replay.size = min(replay.size + n, replay.capacity)


def env_variant(old: bool, num_envs: int = 1, net_cls: type = MLP, vector: type = gym.vector.SyncVectorEnv,
                blas_threads: int | None = None):
    """``blas_threads``: numpy's BLAS held to that many threads while the variant runs (as
    ``set_threads`` does for a run; None: numpy's default, a thread per core)."""
    policy = make_policy({"fused": True}, net_cls=SequentialMLP if old else net_cls)
    agent = DQNAgent(policy, ACTIONS, LinearEpsilon(0.04, 0.04, 1), batch_size=BATCH, learning_starts=10**12,
                     seed=0)
    env = vector([lambda: gym.make("CartPole-v1") for _ in range(num_envs)],
                 autoreset_mode=gym.vector.AutoresetMode.DISABLED)
    state = {"obs": env.reset(seed=0)[0]}

    @torch.no_grad()
    def old_greedy(obs):
        return agent.policy(agent.to_tensor(obs)).argmax(dim=1).cpu().numpy()

    def run(steps: int) -> None:
        with threadpool_limits(limits=blas_threads, user_api="blas"):
            loop(steps)

    def loop(steps: int) -> None:
        obs = state["obs"]
        for _ in range(steps):
            if old:
                explore = agent.rng.random(num_envs) < agent.epsilon(agent.steps)
                randoms = agent.rng.integers(ACTIONS, size=num_envs)
                actions = randoms if explore.all() else np.where(explore, randoms, old_greedy(obs))
            else:
                actions = agent.act_batch(obs)
            next_obs, rewards, terminated, truncated, _ = env.step(actions)
            if old:
                old_add_batch(policy.replay, obs, actions, rewards, next_obs, terminated)
                agent.advance(num_envs)
            else:
                agent.observe_batch(obs, actions, rewards, next_obs, terminated, truncated)
            finished = terminated | truncated
            obs = env.reset(options={"reset_mask": finished})[0] if finished.any() else next_obs
        state["obs"] = obs
    return run


def tb_variant(combined: bool, tmp: str, writers: list):
    from torch.utils.tensorboard import SummaryWriter

    from sc2hrl.loops.train import add_scalars

    tb = SummaryWriter(tempfile.mkdtemp(dir=tmp))
    writers.append(tb)
    values = {"episode/return": 20.0, "episode/score": 20.0, "episode/length": 20, "train/epsilon": 0.5,
              "train/loss": 0.1, "train/mean_q": 3.0, "train/steps_per_s": 900.0}
    step = [0]

    def run(episodes: int) -> None:
        for _ in range(episodes):
            step[0] += 1
            if combined:
                add_scalars(tb, values, step[0])
            else:
                for k, v in values.items():
                    tb.add_scalar(k, v, step[0])
    return run


def measure(variants: dict, rounds: int, per_round: int) -> dict[str, float]:
    """Best (minimum) seconds per unit of each variant over rounds timed round-robin: on a shared
    machine other processes only ever add time, so the minimum is the least disturbed estimate."""
    times = {name: [] for name in variants}
    for fn in variants.values():  # warm-up
        fn(max(1, per_round // 8))
    for r in range(rounds):
        order = list(variants) if r % 2 == 0 else list(reversed(variants))
        for name in order:
            t0 = time.perf_counter()
            variants[name](per_round)
            times[name].append((time.perf_counter() - t0) / per_round)
    return {name: float(np.min(t)) for name, t in times.items()}


def table(title: str, unit: str, best: dict[str, float], base: str) -> list[str]:
    lines = [f"| {title} | {unit} (best round) | speed-up over `{base}` |", "|---|---|---|"]
    for name, t in best.items():
        lines.append(f"| {name} | {t * 1e6:.0f} us | {best[base] / t:.2f}x |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--steps", type=int, default=128, help="gradient steps per variant and round")
    parser.add_argument("--compile", action="store_true", help="add a torch.compile row (slow to compile)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    p = {name: make_policy(o, d) for name, o, d in [("before", {"foreach": True}, False),
                                                    ("fused", {"fused": True}, False),
                                                    ("lean", {"fused": True}, False),
                                                    ("direct", {"fused": True}, False),
                                                    ("many", {"fused": True}, False),
                                                    ("before_dd", {"foreach": True}, True)]}
    p["written"] = make_policy({"fused": True}, False, net_cls=MLP)
    p["written"].flat_burst = False
    p["new"] = make_policy({"fused": True}, False, net_cls=MLP)
    p["new_dd"] = make_policy({"fused": True}, True, net_cls=MLP)
    grad = {
        "before (foreach Adam, clip_grad_norm_)": lambda n: burst_old(p["before"], n),
        "+ fused Adam": lambda n: burst_old(p["fused"], n),
        "+ lean clip, foreach target copy": lambda n: burst_old(p["lean"], n, lean_clip=True, old_target=False),
        "+ direct fused-Adam kernel call": lambda n: burst_old(p["direct"], n, lean_clip=True, old_target=False,
                                                               direct_adam=True),
        "+ optimise_many (one sample, one target forward per burst)": lambda n: burst_new(p["many"], n),
        "+ written-out ReLU-MLP step (relu_mlp_q_grads), functional forward": lambda n: burst_new(p["written"], n),
        "now: + flat buffers, one norm and one Adam kernel per step (FlatMLPBurst)": lambda n: burst_new(p["new"], n),
        "Double DQN before": lambda n: burst_old(p["before_dd"], n),
        "Double DQN now": lambda n: burst_new(p["new_dd"], n),
    }
    lines = [f"# DQN hot path, variants side by side (`python benchmarks/update_step.py --rounds {args.rounds} "
             f"--steps {args.steps}{' --compile' if args.compile else ''}`)", "",
             f"torch {torch.__version__}, 1 thread, CartPole MLP [256, 256], batch {BATCH}, bursts of {BURST}; "
             "best of alternating rounds in one process. Ratios, not absolute claims: the machine is shared.", ""]
    if args.compile:
        run, compile_s = compiled_step_variant(args.steps)
        grad["torch.compile(loss+backward), fused Adam"] = run
        lines += [f"torch.compile: first 3 steps (compilation) took {compile_s:.1f} s.", ""]
    med = measure(grad, args.rounds, args.steps)
    lines += table("gradient step", "time per step", med, "before (foreach Adam, clip_grad_norm_)")
    lines.append(f"| Double DQN: now over before | | {med['Double DQN before'] / med['Double DQN now']:.2f}x |")
    with tempfile.TemporaryDirectory() as tmp:
        env = {"env step before (no_grad greedy, torch add_batch)": env_variant(True),
               "+ inference_mode torch greedy, numpy add_batch": env_variant(False, net_cls=SequentialMLP),
               "+ numpy greedy (matrix-vector on one row), one draw per epsilon decision": env_variant(False),
               "+ the lean vector step of sc2hrl.envs.vector": env_variant(False, vector=SyncVectorEnv),
               "env step now (+ numpy's BLAS on one thread, set_threads)": env_variant(False, vector=SyncVectorEnv,
                                                                                      blas_threads=1),
               "8 envs before, per env step": env_variant(True, 8),
               "8 envs now, per env step": env_variant(False, 8, vector=SyncVectorEnv, blas_threads=1)}
        env_med = measure(env, args.rounds, 500)
        for k in ("8 envs before, per env step", "8 envs now, per env step"):
            env_med[k] /= 8
        writers = []
        tb = {"TB: 7 add_scalar per episode": tb_variant(False, tmp, writers),
              "TB: add_scalars, one event of 7 values": tb_variant(True, tmp, writers)}
        tb_med = measure(tb, args.rounds, 200)
        for w in writers:
            w.close()
    lines += [""] + table("env step of the loop (eps 0.04, no updates)", "time per env step", env_med,
                          "env step before (no_grad greedy, torch add_batch)")
    lines += [""] + table("TensorBoard per episode (pure-python protobuf)", "time per episode", tb_med,
                          "TB: 7 add_scalar per episode")
    text = "\n".join(lines) + "\n"
    print(text)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text)


if __name__ == "__main__":
    main()
