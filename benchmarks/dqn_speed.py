"""Our DQN against Stable-Baselines3's DQN, same hyperparameters, side by side.

    pip install -e ".[bench]"
    python benchmarks/dqn_speed.py [--seeds 3] [--envs CartPole-v1,Acrobot-v1] [--scale 1.0] [--threads 1]
    python benchmarks/dqn_speed.py --settings lean --seeds 5

For each env and seed it runs SB3 and us alternately, each in a fresh subprocess, with the same
hyperparameters (network, batch, learning rate, buffer, train frequency, gradient steps, target
period, linear exploration, loss, gradient clipping): ``--settings zoo`` (default) takes
rl-baselines3-zoo's for each env and adds our own best settings (``OURS_BEST``: overrides and a
budget of their own); ``--settings lean`` takes CleanRL's ``dqn.py`` defaults (CartPole-v1, 500k
steps, one update of batch 128 per 10 steps, a [120, 84] MLP, MSE, no clipping), where the cost of
everything outside the gradient step shows. It reports env
steps/s of training, wall seconds and env steps until the rolling mean of 20 episode returns first
reaches the threshold (475 CartPole, -100 Acrobot), and a final greedy evaluation (20 episodes),
and writes ``benchmarks/results/dqn_speed/dqn_speed.md`` (or ``--out``) with ratios ours / SB3 from the same run.
``--scale`` shrinks every budget (0.1 for a quick look; the table says which scale ran).
``--threads N`` gives both peers N torch CPU threads (default 1; ours ``num_threads=N``, SB3's
worker ``torch.set_num_threads(N)``).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "dqn_speed"

# rl-baselines3-zoo's hyperparameters (hyperparams/dqn.yml) for both peers.
ZOO = {
    "CartPole-v1": dict(steps=50_000, lr=2.3e-3, batch=64, buffer=100_000, learning_starts=1000, gamma=0.99,
                        target=10, train_freq=256, gradient_steps=128, expl_fraction=0.16, final_eps=0.04,
                        net=[256, 256], threshold=475.0),
    "Acrobot-v1": dict(steps=100_000, lr=6.3e-4, batch=128, buffer=50_000, learning_starts=0, gamma=0.99,
                       target=250, train_freq=4, gradient_steps=4, expl_fraction=0.12, final_eps=0.1,
                       net=[256, 256], threshold=-100.0),
}
for _hp in ZOO.values():
    _hp.update(loss="huber", grad_clip=10.0)  # SB3's loss and max_grad_norm, which the zoo keeps
# CleanRL's dqn.py defaults (a lean peer): linear epsilon 1 -> 0.05 over half the steps, replay 10k,
# learning from step 10k, one gradient step per 10 env steps, hard target copy every 500 steps, MSE
# on the TD error, no gradient clipping, Adam at 2.5e-4.
LEAN = {
    "CartPole-v1": dict(steps=500_000, lr=2.5e-4, batch=128, buffer=10_000, learning_starts=10_000, gamma=0.99,
                        target=500, train_freq=10, gradient_steps=1, expl_fraction=0.5, final_eps=0.05,
                        net=[120, 84], threshold=475.0, loss="mse", grad_clip=0.0),
}
SETTINGS = {"zoo": ZOO, "lean": LEAN}
# Our best settings for wall time to the threshold, with a budget as a multiple of the zoo's: a
# preset of the package (conf/experiment, which sets everything itself) or overrides on top of the
# zoo's settings (the linear exploration stretches with the budget). CartPole-v1: best_cartpole_v1
# (4 envs, 2 steps of batch 512 per 16 env steps, 3-step returns, a [128, 128] net), 40k steps.
OURS_BEST = {
    "CartPole-v1": {"preset": "best_cartpole_v1", "scale": 0.8},
    "Acrobot-v1": {"overrides": ["env.num_envs=8"], "scale": 1.0},
}


def best_label(env_id: str) -> str:
    best = OURS_BEST[env_id]
    what = f"experiment={best['preset']}" if "preset" in best else " ".join(best["overrides"])
    return f"{env_id}: {what}, {best['scale']:g}x the steps"


def ours_overrides(env_id: str, hp: dict, steps: int, seed: int, threads: int) -> list[str]:
    return [
        "env=gym", f"env.id={env_id}", *budget_overrides(steps, seed, threads), "schedule=linear",
        "schedule.start=1.0", f"schedule.end={hp['final_eps']}", f"schedule.decay={hp['expl_fraction'] * steps}",
        f"agent.batch_size={hp['batch']}", f"replay.capacity={hp['buffer']}",
        f"agent.learning_starts={max(hp['learning_starts'], hp['batch'])}", f"agent.policy.gamma={hp['gamma']}",
        "agent.target_update_unit=steps", f"agent.target_update_period={hp['target']}",
        f"agent.train_frequency={hp['train_freq']}", f"agent.gradient_steps={hp['gradient_steps']}",
        "agent.policy.double_dqn=false", f"agent.policy.loss={hp['loss']}", f"agent.policy.grad_clip={hp['grad_clip']:g}",
        f"optim.lr={hp['lr']}",
        "optim.eps=1e-8", f"network.hidden=[{','.join(map(str, hp['net']))}]",
    ]


def budget_overrides(steps: int, seed: int, threads: int) -> list[str]:
    return [f"seed={seed}", f"num_threads={threads}", f"train.max_steps={steps}", "train.episodes=100000000",
            "train.model_save_period=100000000", "train.progress=false"]


def run_ours(env_id: str, hp: dict, steps: int, seed: int, best: dict | None, work: Path, threads: int = 1,
             episodes: int = 20) -> dict:
    """Our DQN with the zoo's settings (``best=None``), or with ``OURS_BEST``'s preset or overrides."""
    if best is not None and "preset" in best:
        overrides, tag = [f"experiment={best['preset']}", *budget_overrides(steps, seed, threads)], "best"
    else:
        extra = [] if best is None else best["overrides"]
        overrides, tag = [*ours_overrides(env_id, hp, steps, seed, threads), *extra], "best" if best else "zoo"
    run = work / f"ours-{env_id}-{seed}-{tag}"
    subprocess.run([sys.executable, str(ROOT / "train.py"), *overrides, f"hydra.run.dir={run}"], cwd=ROOT, check=True,
                   capture_output=True)
    with open(run / "results" / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    subprocess.run([sys.executable, str(ROOT / "evaluate.py"), f"run={run}", f"episodes={episodes}", "progress=false",
                    f"hydra.run.dir={run}/eval"], cwd=ROOT, check=True, capture_output=True)
    with open(run / "results" / "evaluations.csv", newline="") as f:
        final = float(np.mean([float(r["return"]) for r in csv.DictReader(f)]))
    return {"steps": [int(r["step"]) for r in rows], "returns": [float(r["return"]) for r in rows],
            "wall": [float(r["wall_time"]) for r in rows], "final": final}


# (label, function name, a part of its file's path) of the loop's parts; the first is the whole loop
PROFILE_PARTS = [("the training loop (sc2hrl/loops/train.py:_collect)", "_collect", "loops/train.py"),
                 ("acting: DQNAgent.act_batch (epsilon-greedy, the numpy forward pass)", "act_batch", "agents/dqn.py"),
                 ("the env: SyncVectorEnv.step (CartPole and gymnasium's wrappers)", "step", "envs/vector.py"),
                 ("finished envs: SyncVectorEnv.reset", "reset", "sync_vector_env.py"),
                 ("storing: ReplayBuffer.add_batch", "add_batch", "learning/replay.py"),
                 ("gradient steps: DQNAgent._burst (sampling, targets, the step)", "_burst", "agents/dqn.py"),
                 ("per episode: Trainer._finish_episode (CSV, TensorBoard, counters)", "_finish_episode",
                  "loops/train.py")]


def profile_ours(env_id: str, hp: dict, steps: int, work: Path) -> str:
    """Our DQN with ``hp`` for ``steps`` env steps under cProfile: microseconds per env step of each
    part of the loop (``PROFILE_PARTS``, cumulative times; cProfile's own cost inflates the parts made
    of many small calls, so the shares, not the absolute times, are the result)."""
    import pstats

    out, run = work / "ours.prof", work / "profiled"
    subprocess.run([sys.executable, "-m", "cProfile", "-o", str(out), str(ROOT / "train.py"),
                    *ours_overrides(env_id, hp, steps, 0, 1), f"hydra.run.dir={run}"], cwd=ROOT, check=True,
                   capture_output=True)
    stats = pstats.Stats(str(out)).stats

    def cumulative(name: str, where: str) -> tuple[int, float]:
        got = [(v[1], v[3]) for k, v in stats.items() if k[2] == name and where in k[0]]
        return (sum(n for n, _ in got), sum(t for _, t in got)) if got else (0, 0.0)

    loop = cumulative(*PROFILE_PARTS[0][1:])[1]
    lines = ["| part | calls | us per env step | share of the loop |", "|---|---|---|---|"]
    for label, name, where in PROFILE_PARTS:
        calls, t = cumulative(name, where)
        lines.append(f"| {label} | {calls:,} | {t / steps * 1e6:.1f} | {t / loop:.0%} |")
    return (f"Where our loop's time goes (`--profile {steps}`: {steps:,} env steps of {env_id} at these settings, "
            "seed 0, under cProfile, whose per-call cost inflates the parts made of many small calls; "
            "cumulative times, so the gradient steps include their sampling and storing excludes nothing "
            "else):\n\n" + "\n".join(lines) + "\n")


def sb3_worker(settings: str, env_id: str, steps: int, seed: int, out: Path, threads: int = 1,
               episodes: int = 20) -> None:
    """Runs in its own process: SB3 DQN with ``SETTINGS[settings][env_id]``; writes a JSON result."""
    import gymnasium as gym
    import stable_baselines3.dqn.dqn as sb3_dqn
    import torch
    import torch.nn.functional as F
    from stable_baselines3 import DQN
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.evaluation import evaluate_policy

    torch.set_num_threads(threads)  # the same thread setting as ours
    hp = SETTINGS[settings][env_id]
    if hp["loss"] == "mse":
        # SB3's DQN.train hard-codes the Huber loss (F.smooth_l1_loss, its only use of F there) with no
        # option to change it: swap the name in that one module so both peers minimise the same loss.
        sb3_dqn.F = SimpleNamespace(smooth_l1_loss=F.mse_loss)

    class Record(BaseCallback):
        def __init__(self):
            super().__init__()
            self.rows, self.t0 = [], time.perf_counter()

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    self.rows.append((self.num_timesteps, info["episode"]["r"], time.perf_counter() - self.t0))
            return True

    model = DQN("MlpPolicy", gym.make(env_id), learning_rate=hp["lr"], batch_size=hp["batch"],
                buffer_size=hp["buffer"], learning_starts=hp["learning_starts"], gamma=hp["gamma"],
                target_update_interval=hp["target"], train_freq=hp["train_freq"],
                gradient_steps=hp["gradient_steps"], exploration_fraction=hp["expl_fraction"],
                exploration_final_eps=hp["final_eps"], policy_kwargs={"net_arch": hp["net"]}, seed=seed,
                max_grad_norm=hp["grad_clip"] or float("inf"), device="cpu", verbose=0)
    rec = Record()
    model.learn(total_timesteps=steps, callback=rec)
    final, _ = evaluate_policy(model, gym.make(env_id), n_eval_episodes=episodes, deterministic=True)
    out.write_text(json.dumps({"steps": [r[0] for r in rec.rows], "returns": [float(r[1]) for r in rec.rows],
                               "wall": [r[2] for r in rec.rows], "final": float(final)}))


def run_sb3(settings: str, env_id: str, steps: int, seed: int, work: Path, threads: int = 1,
            episodes: int = 20) -> dict:
    out = work / f"sb3-{env_id}-{seed}.json"
    subprocess.run([sys.executable, __file__, "--worker", settings, env_id, str(steps), str(seed), str(out),
                    str(threads), str(episodes)], cwd=ROOT, check=True)
    return json.loads(out.read_text())


def summarise(result: dict, threshold: float) -> dict:
    steps, returns, wall = (np.asarray(result[k], float) for k in ("steps", "returns", "wall"))
    reached_steps = reached_s = float("nan")
    for i in range(19, len(returns)):
        if returns[i - 19:i + 1].mean() >= threshold:
            reached_steps, reached_s = steps[i], wall[i]
            break
    return {"sps": steps[-1] / wall[-1], "wall": wall[-1], "to_steps": reached_steps, "to_s": reached_s,
            "final": result["final"]}


def fmt(values: list[float], digits: int = 0) -> str:
    v = np.asarray(values, float)
    ok = v[~np.isnan(v)]
    if len(ok) == 0:
        return "not reached"
    text = f"{ok.mean():.{digits}f} +- {ok.std():.{digits}f}"
    return text + (f" ({len(ok)}/{len(v)} reached)" if len(ok) < len(v) else "")


def per_seed(values: list[float]) -> str:
    return ", ".join("-" if np.isnan(v) else f"{v:.1f}" for v in values)


def shown(path: Path) -> str:
    """``path`` relative to the repository where it lies inside it (no machine path in a results file)."""
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--settings", choices=sorted(SETTINGS), default="zoo",
                        help="whose hyperparameters both peers use: rl-zoo's (and our best) or CleanRL's lean ones")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--first-seed", type=int, default=0, help="seeds FIRST ... FIRST + SEEDS - 1")
    parser.add_argument("--envs", default=None, help="comma-separated env ids (default: every env of the settings)")
    parser.add_argument("--scale", type=float, default=1.0, help="budget multiplier")
    parser.add_argument("--episodes", type=int, default=None,
                        help="final greedy test episodes per run (default 20 zoo, 100 lean)")
    parser.add_argument("--out", type=Path, default=None, help="the results table's file (a .json lands beside it)")
    parser.add_argument("--threads", type=int, default=1, help="torch CPU threads of each peer")
    parser.add_argument("--profile", type=int, default=0, metavar="STEPS",
                        help="also profile our loop for STEPS env steps of the first env (cProfile) and add the table")
    parser.add_argument("--worker", nargs=7, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        settings, env_id, steps, seed, out, threads, episodes = args.worker
        sb3_worker(settings, env_id, int(steps), int(seed), Path(out), int(threads), int(episodes))
        return
    table_hp = SETTINGS[args.settings]
    envs = args.envs.split(",") if args.envs else list(table_hp)
    unknown = [e for e in envs if e not in table_hp]
    if unknown:
        parser.error(f"--settings {args.settings} has no {', '.join(unknown)}; it knows {', '.join(table_hp)}")
    episodes = args.episodes or (100 if args.settings == "lean" else 20)
    default_out = OUT / ("dqn_speed.md" if args.settings == "zoo" else f"dqn_speed_{args.settings}.md")
    out = args.out or default_out
    lines = ["| env | peer | env steps/s | wall s | steps to threshold | seconds to threshold | seconds to threshold, "
             "per seed | final greedy | final greedy, per seed | steps/s ratio vs SB3 |", "|" + "---|" * 10]
    record = {"settings": args.settings, "seeds": args.seeds, "first_seed": args.first_seed, "scale": args.scale,
              "episodes": episodes,
              "threads": args.threads, "hyperparameters": {e: table_hp[e] for e in envs}, "runs": {}}
    profile = ""
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for env_id in envs:
            hp = table_hp[env_id]
            steps = int(hp["steps"] * args.scale)
            res = {"SB3 DQN": [], "ours (same hp)": []}
            best = OURS_BEST.get(env_id) if args.settings == "zoo" else None
            if best is not None:
                res["ours (best)"] = []
            seeds = range(args.first_seed, args.first_seed + args.seeds)
            for seed in tqdm(seeds, desc=env_id, unit="seed"):  # alternate peers: noise hits both
                res["SB3 DQN"].append(summarise(run_sb3(args.settings, env_id, steps, seed, work, args.threads,
                                                        episodes), hp["threshold"]))
                res["ours (same hp)"].append(summarise(run_ours(env_id, hp, steps, seed, None, work, args.threads,
                                                                episodes), hp["threshold"]))
                if best is not None:
                    res["ours (best)"].append(summarise(run_ours(env_id, hp, int(steps * best["scale"]), seed, best,
                                                                 work, args.threads, episodes), hp["threshold"]))
            base = np.mean([r["sps"] for r in res["SB3 DQN"]])
            record["runs"][env_id] = {peer: [{"seed": seed, **row} for seed, row in zip(seeds, rows)]
                                      for peer, rows in res.items()}
            if args.profile and env_id == envs[0]:
                profile = profile_ours(env_id, hp, args.profile, work)
            for peer, rows in res.items():
                sps = [r["sps"] for r in rows]
                lines.append(f"| {env_id} | {peer} | {fmt(sps)} | {fmt([r['wall'] for r in rows], 1)} | "
                             f"{fmt([r['to_steps'] for r in rows])} | {fmt([r['to_s'] for r in rows], 1)} | "
                             f"{per_seed([r['to_s'] for r in rows])} | "
                             f"{fmt([r['final'] for r in rows], 1)} | {per_seed([r['final'] for r in rows])} | "
                             f"{np.mean(sps) / base:.2f}x |")
    table = "\n".join(lines)
    print(table)
    command = (f"python benchmarks/dqn_speed.py --settings {args.settings} --seeds {args.seeds}"
               + (f" --first-seed {args.first_seed}" if args.first_seed else "") + f" --envs {','.join(envs)}"
               f" --scale {args.scale:g}" + (f" --episodes {args.episodes}" if args.episodes else "")
               + (f" --threads {args.threads}" if args.threads != 1 else "")
               + (f" --profile {args.profile}" if args.profile else "")
               + ("" if out.resolve() == default_out else f" --out {shown(out)}"))
    whose = ("rl-zoo's" if args.settings == "zoo" else "CleanRL's dqn.py defaults: " + "; ".join(
        f"{e}: {hp['steps']} steps, lr {hp['lr']:g}, replay {hp['buffer']}, batch {hp['batch']}, one update per "
        f"{hp['train_freq']} steps from step {hp['learning_starts']}, target every {hp['target']}, epsilon "
        f"1 -> {hp['final_eps']} over {hp['expl_fraction']:g} of the steps, MLP {hp['net']}, {hp['loss']}, "
        f"{'no clipping' if not hp['grad_clip'] else 'clip ' + str(hp['grad_clip'])}" for e, hp in table_hp.items()
        if e in envs))
    record["command"] = command
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(record, indent=1, default=float))
    best_note = ("'ours (best)' is `OURS_BEST` in the script, with its own budget: "
                 + "; ".join(best_label(e) for e in OURS_BEST if e in envs) + ". ") if args.settings == "zoo" else ""
    out.write_text(
        f"# DQN speed: ours vs Stable-Baselines3 (same hyperparameters, {args.settings})\n\n"
        f"Command: `{command}`; 2-core CPU, "
        f"{'one torch thread' if args.threads == 1 else f'{args.threads} torch threads'} each, runs alternated "
        f"per seed. Hyperparameters: {whose}. Threshold: rolling mean of 20 training episodes "
        f"(475 CartPole, -100 Acrobot). Final greedy: {episodes} deterministic test episodes after training. "
        + best_note + f"Per-seed rows: [`{out.with_suffix('.json').name}`]({out.with_suffix('.json').name}).\n\n"
        + table + "\n" + (f"\n{profile}" if profile else ""))


if __name__ == "__main__":
    main()
