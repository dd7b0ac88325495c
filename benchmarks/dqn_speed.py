"""Our DQN against Stable-Baselines3's DQN, same hyperparameters, side by side.

    pip install -e ".[bench]"
    python benchmarks/dqn_speed.py [--seeds 3] [--envs CartPole-v1,Acrobot-v1] [--scale 1.0] [--threads 1]

For each env and seed it runs SB3 and us alternately, each in a fresh subprocess, with the
rl-zoo hyperparameters of that env (network, batch, learning rate, buffer, train frequency,
gradient steps, target period, linear exploration), then our own best settings (``OURS_BEST``:
overrides and a budget of their own). It reports env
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

import numpy as np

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
        "agent.policy.double_dqn=false", "agent.policy.loss=huber", "agent.policy.grad_clip=10", f"optim.lr={hp['lr']}",
        "optim.eps=1e-8", f"network.hidden=[{','.join(map(str, hp['net']))}]",
    ]


def budget_overrides(steps: int, seed: int, threads: int) -> list[str]:
    return [f"seed={seed}", f"num_threads={threads}", f"train.max_steps={steps}", "train.episodes=100000000",
            "train.model_save_period=100000000", "train.progress=false"]


def run_ours(env_id: str, hp: dict, steps: int, seed: int, best: dict | None, work: Path, threads: int = 1) -> dict:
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
    subprocess.run([sys.executable, str(ROOT / "evaluate.py"), f"run={run}", "episodes=20", "progress=false",
                    f"hydra.run.dir={run}/eval"], cwd=ROOT, check=True, capture_output=True)
    with open(run / "results" / "evaluations.csv", newline="") as f:
        final = float(np.mean([float(r["return"]) for r in csv.DictReader(f)]))
    return {"steps": [int(r["step"]) for r in rows], "returns": [float(r["return"]) for r in rows],
            "wall": [float(r["wall_time"]) for r in rows], "final": final}


def sb3_worker(env_id: str, steps: int, seed: int, out: Path, threads: int = 1) -> None:
    """Runs in its own process: SB3 DQN with the zoo hyperparameters; writes a JSON result."""
    import gymnasium as gym
    import torch
    from stable_baselines3 import DQN
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.evaluation import evaluate_policy

    torch.set_num_threads(threads)  # the same thread setting as ours
    hp = ZOO[env_id]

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
                device="cpu", verbose=0)
    rec = Record()
    model.learn(total_timesteps=steps, callback=rec)
    final, _ = evaluate_policy(model, gym.make(env_id), n_eval_episodes=20, deterministic=True)
    out.write_text(json.dumps({"steps": [r[0] for r in rec.rows], "returns": [float(r[1]) for r in rec.rows],
                               "wall": [r[2] for r in rec.rows], "final": float(final)}))


def run_sb3(env_id: str, steps: int, seed: int, work: Path, threads: int = 1) -> dict:
    out = work / f"sb3-{env_id}-{seed}.json"
    subprocess.run([sys.executable, __file__, "--worker", env_id, str(steps), str(seed), str(out),
                    str(threads)], cwd=ROOT,
                   check=True)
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
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--envs", default=",".join(ZOO))
    parser.add_argument("--scale", type=float, default=1.0, help="budget multiplier")
    parser.add_argument("--out", type=Path, default=OUT / "dqn_speed.md", help="the results table's file")
    parser.add_argument("--threads", type=int, default=1, help="torch CPU threads of each peer")
    parser.add_argument("--worker", nargs=5, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        env_id, steps, seed, out, threads = args.worker
        sb3_worker(env_id, int(steps), int(seed), Path(out), int(threads))
        return
    lines = ["| env | peer | env steps/s | wall s | steps to threshold | seconds to threshold | seconds to threshold, "
             "per seed | final greedy | steps/s ratio vs SB3 |", "|" + "---|" * 9]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for env_id in args.envs.split(","):
            hp = ZOO[env_id]
            steps = int(hp["steps"] * args.scale)
            res = {"SB3 DQN": [], "ours (same hp)": [], "ours (best)": []}
            for seed in range(args.seeds):  # alternate peers so machine noise hits both alike
                res["SB3 DQN"].append(summarise(run_sb3(env_id, steps, seed, work, args.threads), hp["threshold"]))
                res["ours (same hp)"].append(summarise(run_ours(env_id, hp, steps, seed, None, work, args.threads), hp["threshold"]))
                best = OURS_BEST[env_id]
                res["ours (best)"].append(summarise(run_ours(env_id, hp, int(steps * best["scale"]), seed, best, work,
                                                            args.threads),
                                                    hp["threshold"]))
            base = np.mean([r["sps"] for r in res["SB3 DQN"]])
            for peer, rows in res.items():
                sps = [r["sps"] for r in rows]
                lines.append(f"| {env_id} | {peer} | {fmt(sps)} | {fmt([r['wall'] for r in rows], 1)} | "
                             f"{fmt([r['to_steps'] for r in rows])} | {fmt([r['to_s'] for r in rows], 1)} | "
                             f"{per_seed([r['to_s'] for r in rows])} | "
                             f"{fmt([r['final'] for r in rows], 1)} | {np.mean(sps) / base:.2f}x |")
    table = "\n".join(lines)
    print(table)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(
        "# DQN speed: ours vs Stable-Baselines3 (same hyperparameters, rl-zoo's)\n\n"
        f"Command: `python benchmarks/dqn_speed.py --seeds {args.seeds} --envs {args.envs} --scale {args.scale}"
        + (f" --threads {args.threads}" if args.threads != 1 else "")
        + ("" if args.out.resolve() == OUT / "dqn_speed.md" else f" --out {shown(args.out)}") + "`; "
        f"2-core CPU, {'one torch thread' if args.threads == 1 else f'{args.threads} torch threads'} each, runs "
        "alternated. Threshold: rolling mean of 20 episodes "
        "(475 CartPole, -100 Acrobot). Final greedy: 20 deterministic episodes after training. "
        "'ours (best)' is `OURS_BEST` in the script, with its own budget: "
        + "; ".join(best_label(e) for e in OURS_BEST if e in args.envs)
        + ".\n\n" + table + "\n")


if __name__ == "__main__":
    main()
