"""Train on each toy problem with our best settings; test the best checkpoint.

    python benchmarks/toy_learning.py [--only cartpole,acrobot,pendulum5,cartpole_v1_ppo]
                                      [--seeds 0] [--episodes 1000]

For each problem and training seed it runs ``train.py experiment=<its file> seed=<s>`` and then
``evaluate.py checkpoint=best episodes=1000`` (the report tested its best model on 1000
episodes), and writes the table to ``benchmarks/results/toy_learning/toy_learning.md``. Pendulum is also
tested from the straight-down start (deterministic: one episode tells all of them).
``cartpole_v1_ppo`` is gymnasium's CartPole-v1 with PPO at CleanRL's settings, beside CleanRL's
published figure, which is the average return of its training episodes (a sampled policy): the
table shows that figure for our run too (its last 100 training episodes) beside the greedy test.
Run directories go to ``benchmarks/results/runs/`` (git-ignored).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np
from _entry import read_rows, run_entry

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "toy_learning"

# problem -> (experiment, failure rule, target in words, report's result)
PROBLEMS = {
    "cartpole": ("cartpole", lambda r, n: r < 1500, "1500 in every episode", "1500 in all 1000"),
    "acrobot": ("acrobot", lambda r, n: n >= 1500, "mean >= -70, none at the 1500 limit",
                "about -70; 10 outliers, 2 failures"),
    "pendulum5": ("pendulum", lambda r, n: r <= 0, "no zero-reward episode (down start incl.)",
                  "mostly swung up; zero-reward outliers from the down start"),
    "cartpole_v1_ppo": ("cartpole_v1", lambda r, n: r < 475, "CleanRL ppo.py: 488.75 +- 18.40 (training return)",
                        "(gymnasium CartPole-v1, not the report's toy)"),
}


def bench(name: str, episodes: int, seed: int) -> dict:
    experiment, failed, target, report = PROBLEMS[name]
    run_dir = OUT.parent / "runs" / f"{name}_s{seed}"
    shutil.rmtree(run_dir, ignore_errors=True)  # a fresh run every time
    train_s = run_entry("train.py", f"experiment={experiment}", f"seed={seed}", f"hydra.run.dir={run_dir}",
                        "train.progress=false")
    train_rows = read_rows(run_dir / "results" / "episodes.csv")
    last = train_rows[-1]
    run_entry("evaluate.py", f"run={run_dir}", "checkpoint=best", f"episodes={episodes}", "progress=false",
        f"hydra.run.dir={run_dir}/eval_random")
    rows = read_rows(run_dir / "results" / "evaluations.csv")
    returns = np.array([float(r["return"]) for r in rows])
    lengths = np.array([int(r["length"]) for r in rows])
    fails = int(sum(failed(r, n) for r, n in zip(returns, lengths)))
    row = {"problem": name, "seed": seed, "mean": returns.mean(), "std": returns.std(), "min": returns.min(),
           "failures": fails, "episodes": len(returns), "train_steps": int(last["step"]),
           "train_episodes": int(last["episode"]), "train_s": train_s, "best_at": rows[0]["train_episode"],
           "train_return_last100": float(np.mean([float(r["return"]) for r in train_rows[-100:]])),
           "target": target, "report": report, "down": ""}
    if name.startswith("pendulum"):
        run_entry("evaluate.py", f"run={run_dir}", "checkpoint=best", "episodes=1", "progress=false",
            "+reset_options.start=down", f"hydra.run.dir={run_dir}/eval_down")
        down = float(read_rows(run_dir / "results" / "evaluations.csv")[0]["return"])
        row["down"] = f"{down:.0f}"
        row["failures"] += int(down <= 0)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default="cartpole,acrobot,pendulum5", help="comma-separated problems")
    parser.add_argument("--seeds", default="0", help="training seeds, comma-separated")
    parser.add_argument("--episodes", type=int, default=1000, help="greedy test episodes")
    args = parser.parse_args()
    # results of problems not re-run this time are kept from the last run (each row says its command);
    # rows from before --seeds existed were trained with the default seed 0
    store = OUT / "toy_learning.json"
    saved = json.loads(store.read_text()) if store.exists() else {}
    saved = {(k if "/" in k else f"{k}/s0"): {"seed": 0, **r} for k, r in saved.items()}
    for name in filter(None, args.only.split(",")):
        if name not in PROBLEMS:
            raise SystemExit(f"unknown problem {name!r}; choose from {', '.join(PROBLEMS)}")
        for seed in (int(s) for s in args.seeds.split(",")):
            row = bench(name, args.episodes, seed)
            row["command"] = f"python benchmarks/toy_learning.py --only {name} --seeds {seed} --episodes {args.episodes}"
            saved[f"{name}/s{seed}"] = {k: (float(v) if isinstance(v, np.floating | np.integer) else v)
                                        for k, v in row.items()}
            OUT.mkdir(parents=True, exist_ok=True)
            store.write_text(json.dumps(saved, indent=1))
    rows = [r for name in PROBLEMS for k, r in sorted(saved.items()) if r["problem"] == name]
    head = ("| problem | seed | test mean | std | min | failures / episodes | down start | train env steps "
            "| train episodes | train wall s | best.pt at episode | train return, last 100 | target | report |")
    lines = [head, "|" + "---|" * 14]
    for r in rows:
        last100 = r.get("train_return_last100")
        lines.append(f"| {r['problem']} | {r['seed']} | {r['mean']:.1f} | {r['std']:.1f} | {r['min']:.0f} | "
                     f"{r['failures']} / {r['episodes']} | {r['down']} | {r['train_steps']} | {r['train_episodes']} "
                     f"| {r['train_s']:.0f} | {r['best_at']} | {'' if last100 is None else f'{last100:.1f}'} "
                     f"| {r['target']} | {r['report']} |")
    table = "\n".join(lines)
    print(table)
    OUT.mkdir(parents=True, exist_ok=True)
    commands = "\n".join(f"- {r['problem']} seed {r['seed']}: `{r['command']}`" for r in rows)
    (OUT / "toy_learning.md").write_text(
        "# Toy problems: best settings, greedy test episodes of best.pt\n\n"
        f"`python benchmarks/toy_learning.py` runs the report's three; each row came from:\n{commands}\n\n"
        f"2-core CPU machine, torch {__import__('torch').__version__}, experiment files "
        "`conf/experiment/{cartpole,acrobot,pendulum,cartpole_v1}.yaml`; test episodes are evaluate.py's "
        "seeds 12345 on, which no choice of settings looked at (sweeps and best.pt use seeds 10000 + training seed).\n"
        "Failures: CartPole below 1500 (CartPole-v1: below 475); Acrobot at the 1500-step limit; Pendulum a "
        "zero-reward episode (the straight-down start is deterministic, so one episode stands for all of them).\n\n"
        + table + "\n")


if __name__ == "__main__":
    main()
