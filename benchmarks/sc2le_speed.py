"""Training speed of the generic agent (``experiment=sc2le``) on every SC2LE map, and its update's FLOP rate.

    python benchmarks/sc2le_speed.py [--worlds 1,16,64] [--maps m2b,cms,...] [--rollouts 3]
    python benchmarks/sc2le_speed.py --experiment sc2le_a2c      # the same agent learned by A2C
    python benchmarks/sc2le_speed.py --precision bfloat16       # float32 against agent.precision=bfloat16

For each map and number of batched worlds it builds the preset's env and agent in this process, runs
one warm-up rollout and then ``--rollouts`` rollouts (acting, stepping the batched core, PPO's update),
and reports env steps per CPU second (``time.process_time``: other jobs on a shared machine do not
count), learning included. Then, on 64 worlds of MoveToBeacon: a profile of where the time goes
(acting, env, update) and the update's FLOP rate (``torch.utils.flop_counter`` counts one minibatch's
forward and backward) beside this core's peak, a large float32 matrix product timed in the same process.
With ``--precision bfloat16`` every cell runs twice in this process, float32 then bfloat16 (the
network's forward passes under autocast), and the table gives both and their ratio; the FLOP rate is
bfloat16's beside a bfloat16 matrix product. Writes benchmarks/results/sc2le_speed/README.md
(``--experiment sc2le``), ``<experiment>.md``, or ``<experiment>_bfloat16.md``.
"""

from __future__ import annotations

import argparse
import datetime
import platform
import time
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir
from torch.utils.flop_counter import FlopCounterMode

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from sc2hrl.agents.ppo import PRECISIONS
from sc2hrl.config.store import register_configs
from sc2hrl.learning.ppo import clipped_loss, gae
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_vector_env
from sc2hrl.wiring.runtime import set_threads

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "sc2le_speed" / "README.md"
MAPS = {"m2b": "move2beacon", "cms": "collect_mineral_shards", "fadz": "find_and_defeat_zerglings",
        "dr": "defeat_roaches", "dzb": "defeat_zerglings_and_banelings", "cmag": "collect_minerals_and_gas",
        "bm": "build_marines"}


def setup(env_name: str, worlds: int, experiment: str = "sc2le", precision: str = "float32"):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=[f"experiment={experiment}", f"env={env_name}", f"env.num_envs={worlds}",
                                          f"agent.precision={precision}"])
    set_threads(cfg.num_threads)
    env = build_vector_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    return cfg, env, agent


def rollouts(env, agent, n: int, obs=None, clock=None):
    """``n`` rollouts of ``agent.T`` steps; returns the last observation (and fills ``clock``: seconds
    spent acting, stepping the env, observing/updating)."""
    if obs is None:
        obs, _ = env.reset(seed=0)
    for _ in range(n * agent.T):
        t0 = time.process_time()
        a = agent.act_batch(obs)
        t1 = time.process_time()
        nxt, r, term, trunc, _ = env.step(a)
        t2 = time.process_time()
        agent.observe_batch(obs, a, r, nxt, term, trunc)
        t3 = time.process_time()
        done = term | trunc
        if done.any():
            nxt, _ = env.reset(options={"reset_mask": done})
        t4 = time.process_time()
        obs = nxt
        if clock is not None:
            clock["act"] += t1 - t0
            clock["env"] += (t2 - t1) + (t4 - t3)
            clock["update"] += t3 - t2
    return obs


def rate(env_name: str, worlds: int, n: int, experiment: str = "sc2le", precision: str = "float32") -> float:
    _, env, agent = setup(env_name, worlds, experiment, precision)
    obs = rollouts(env, agent, 1)
    t = time.process_time()
    rollouts(env, agent, n, obs)
    return n * agent.T * worlds / (time.process_time() - t)


def peak_gflops(size: int = 1024, repeat: int = 10, dtype: torch.dtype = torch.float32) -> float:
    a, b = torch.randn(size, size, dtype=dtype), torch.randn(size, size, dtype=dtype)
    a @ b
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        a @ b
        best = min(best, time.perf_counter() - t)
    return 2 * size ** 3 / best / 1e9


def update_flops(agent) -> tuple[float, float]:
    """(GFLOP of one minibatch's forward + backward, its GFLOP/s) on the agent's network."""
    b = agent.T * agent.num_envs // agent.minibatches
    obs = torch.rand((b, *agent.obs_shape))
    actions = torch.zeros((b, *agent.action_shape), dtype=torch.int64)

    def step():
        logits, values = agent.forward(obs)
        dist = agent.make_dist(logits)
        loss = -(dist.log_prob(actions).mean() + dist.entropy(actions).mean()) + values.pow(2).mean()
        agent.optimizer.zero_grad(set_to_none=True)
        loss.backward()

    step()
    with FlopCounterMode(display=False) as counter:
        step()
    flops = counter.get_total_flops()
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        step()
        best = min(best, time.perf_counter() - t)
    return flops / 1e9, flops / best / 1e9


def act_flops(agent, n: int = 64) -> float:
    """GFLOP of one observation's forward pass (acting), from a batch of ``n``."""
    obs = torch.rand((n, *agent.obs_shape))
    with torch.no_grad(), FlopCounterMode(display=False) as counter:
        agent.forward(obs)
    return counter.get_total_flops() / n / 1e9


def agreement(env, agent, precision: str) -> dict:
    """How closely ``precision``'s learning step follows float32's on the agent's own rollout: one rollout
    of ``agent.T`` steps acted in float32 (no update), then on it the max |log-probability difference|
    of the actions taken (the first epoch's ratio is 1 exactly in float32) and the cosine between the
    two precisions' gradients of the PPO loss (real GAE advantages and returns), overall and per tensor."""
    wanted = PRECISIONS[precision]
    agent._autocast = None
    obs, _ = env.reset(seed=1)
    steps = []
    for _ in range(agent.T):
        o = agent._tensor(obs)
        with torch.inference_mode():
            logits, value = agent.forward(o)
        dist = agent.make_dist(logits)
        action = dist.sample(agent.gen)
        obs, r, term, trunc, _ = env.step(action.numpy())
        steps.append((o, action, dist.log_prob(action), value, torch.as_tensor(r, dtype=torch.float32),
                      torch.as_tensor(term), torch.as_tensor(trunc)))
        if (term | trunc).any():
            obs, _ = env.reset(options={"reset_mask": term | trunc})
    o, a, old_lp, v, r, te, tr = (torch.stack(x) for x in zip(*steps))
    with torch.inference_mode():
        last = agent.forward(agent._tensor(obs))[1]
    adv, ret = gae(r, v, torch.cat([v[1:], last[None]]), te, tr, agent.gamma, agent.lam)
    flat = [x.reshape(agent.T * agent.num_envs, *x.shape[2:]) for x in (o, a, old_lp, adv, ret, v)]

    def grad(autocast):
        agent._autocast = autocast
        logits, values = agent.forward(flat[0])
        dist = agent.make_dist(logits)
        logprob = dist.log_prob(flat[1])
        loss, _ = clipped_loss(logprob, flat[2], flat[3], values, flat[5], flat[4], dist.entropy(flat[1]),
                               agent.clip, agent.value_coef, agent.entropy_coef, agent.clip_value)
        agent.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        return logprob.detach(), {n: p.grad.flatten().clone() for n, p in agent.network.named_parameters()}

    lp32, g32 = grad(None)
    lp, g = grad(wanted)
    agent._autocast = wanted
    cos = {n: float(torch.cosine_similarity(g[n], g32[n], dim=0)) for n in g}
    worst = min(cos, key=cos.get)
    total = float(torch.cosine_similarity(torch.cat(list(g.values())), torch.cat(list(g32.values())), dim=0))
    return {"logprob": float((lp - flat[2]).abs().max()), "logprob32": float((lp32 - flat[2]).abs().max()),
            "cosine": total, "worst": worst, "worst_cosine": cos[worst],
            "worst_norms": float(g[worst].norm() / g32[worst].norm()),
            "second": min((c, n) for n, c in cos.items() if n != worst)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--worlds", default="1,16,64")
    parser.add_argument("--maps", default=",".join(MAPS))
    parser.add_argument("--rollouts", type=int, default=3)
    parser.add_argument("--experiment", default="sc2le", help="the preset: sc2le (PPO) or sc2le_a2c")
    parser.add_argument("--precision", default="float32", choices=["float32", "bfloat16"],
                        help="bfloat16: each cell in float32 and in bfloat16, and their ratio")
    args = parser.parse_args()
    algo = "A2C" if args.experiment.endswith("a2c") else "PPO"
    register_configs()
    worlds = [int(w) for w in args.worlds.split(",")]
    mixed = args.precision != "float32"
    if mixed:
        head = [f"{w} world{'s' if w > 1 else ''}: float32 / bfloat16 (env steps/s), ratio" for w in worlds]
    else:
        head = [f"{w} world{'s' if w > 1 else ''} (env steps/s)" for w in worlds]
    lines = ["| map | " + " | ".join(head) + " |", "|---|" + "---|" * len(worlds)]
    for key in args.maps.split(","):
        cells = []
        for w in worlds:
            base = rate(MAPS[key], w, args.rollouts, args.experiment)
            if mixed:
                fast = rate(MAPS[key], w, args.rollouts, args.experiment, args.precision)
                cells.append(f"{base:.0f} / {fast:.0f}, {fast / base:.2f}x")
            else:
                cells.append(f"{base:.0f}")
        lines.append(f"| {MAPS[key]} | " + " | ".join(cells) + " |")
        print(lines[-1], flush=True)
    cfg, env, agent = setup("move2beacon", 64, args.experiment, args.precision)
    obs = rollouts(env, agent, 1)
    clock = {"act": 0.0, "env": 0.0, "update": 0.0}
    rollouts(env, agent, args.rollouts, obs, clock)
    total = sum(clock.values())
    gflop, gflops = update_flops(agent)
    dtype = torch.bfloat16 if mixed else torch.float32
    peak = peak_gflops(dtype=dtype)
    per_obs = gflop / (agent.T * agent.num_envs // agent.minibatches)
    per_step = act_flops(agent) + agent.epochs * per_obs  # GFLOP the network costs per env step
    ceiling = peak / per_step
    params = sum(p.numel() for p in agent.network.parameters())
    fidelity = ""
    if mixed:
        got = agreement(env, agent, args.precision)
        fidelity = (
            f"\n\nDoes {args.precision} learn the same step? On one rollout of this agent ({agent.T} steps x "
            f"{agent.num_envs} worlds, acted in float32 after the rollouts above): the actions' log-probabilities "
            f"differ from the acting pass's by at most {got['logprob']:.1e} ({got['logprob32']:.1e} in float32), "
            f"and the gradient of the PPO loss (this rollout's GAE advantages) points where float32's does: cosine "
            f"{got['cosine']:.5f} over all weights, at least {got['second'][0]:.4f} per tensor but one: "
            f"`{got['worst']}` ({got['worst_cosine']:.2f}, norm {got['worst_norms']:.0f}x float32's)"
            + (", whose exact gradient is zero (a softmax over pixels ignores a shift of all its logits), so "
               "float32's is rounding noise too." if got["worst"] == "spatial.bias" else "."))
    text = (
        f"# The generic agent's training speed (experiment={args.experiment})\n\n"
        f"`python benchmarks/sc2le_speed.py --worlds {args.worlds} --rollouts {args.rollouts}"
        + (f" --experiment {args.experiment}" if args.experiment != "sc2le" else "")
        + (f" --precision {args.precision}" if mixed else "") + f"` on {platform.machine()}, "
        f"torch {torch.__version__}, {torch.get_num_threads()} torch thread(s), {datetime.date.today().isoformat()}. "
        f"Env steps per CPU second of this process, learning included (acting, the batched core, {algo}'s update: "
        f"{agent.T}-step rollouts, {agent.epochs} epoch{'s' if agent.epochs > 1 else ''} of {agent.minibatches} minibatch{'es' if agent.minibatches > 1 else ''}), after one warm-up "
        "rollout." + (f" Each cell in float32, then with `agent.precision={args.precision}` (the network's forward "
                      "passes under autocast; weights, optimiser and losses float32), in this process."
                      " The profile and FLOP rate below are the latter's." if mixed else "")
        + "\n\n" + "\n".join(lines) + "\n\n"
        f"Where the time goes (MoveToBeacon, 64 worlds): acting {clock['act'] / total:.0%}, the env (the batched "
        f"core and its observations) {clock['env'] / total:.0%}, the update {clock['update'] / total:.0%}.\n\n"
        f"The update: one minibatch of {agent.T * agent.num_envs // agent.minibatches} observations "
        f"({list(agent.obs_shape)}), forward and backward, is {gflop:.1f} GFLOP "
        f"(`torch.utils.flop_counter`; the network has {params:,} parameters) and runs at {gflops:.1f} GFLOP/s; "
        f"a 1024 x 1024 {str(dtype).removeprefix('torch.')} matrix product in the same process runs at {peak:.1f} GFLOP/s (this core's "
        f"practical peak): the update is at {gflops / peak:.0%} of it.\n\n"
        f"The ceiling: an env step costs the network {per_step * 1e3:.1f} MFLOP (one forward pass to act, "
        f"{agent.epochs} forward and backward pass{'es' if agent.epochs > 1 else ''} to learn), so at this core's peak the network alone allows "
        f"at most {ceiling:,.0f} env steps per CPU second whatever the env and the loop do; at the update's own "
        f"rate, {gflops / per_step:,.0f}." + fidelity + "\n")
    out = OUT if args.experiment == "sc2le" else OUT.with_name(f"{args.experiment}.md")
    if mixed:
        out = OUT.with_name(f"{args.experiment}_{args.precision}.md")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
