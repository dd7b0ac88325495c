"""Train the DQN on each toy problem with our best settings; test the best checkpoint.

    python benchmarks/toy_learning.py [--only cartpole,acrobot,pendulum5] [--episodes 1000]

For each problem it runs ``train.py experiment=best_<problem>`` and then
``evaluate.py checkpoint=best episodes=1000`` (the report tested its best model on 1000
episodes), and writes the table to ``benchmarks/results/toy_learning.md``. Pendulum is also
tested from the straight-down start (deterministic: one episode tells all of them).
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
OUT = ROOT / "benchmarks" / "results"

# problem -> (experiment, failure rule, target in words, report's result)
PROBLEMS = {
    "cartpole": ("best_cartpole", lambda r, n: r < 1500, "1500 in every episode", "1500 in all 1000"),
    "acrobot": ("best_acrobot", lambda r, n: n >= 1500, "mean >= -75, none at the 1500 limit",
                "about -70; 10 outliers, 2 failures"),
    "pendulum5": ("best_pendulum5", lambda r, n: r <= 0, "no zero-reward episode (down start incl.)",
                  "mostly swung up; zero-reward outliers from the down start"),
}


def bench(name: str, episodes: int) -> dict:
    experiment, failed, target, report = PROBLEMS[name]
    run_dir = OUT / "runs" / name
    shutil.rmtree(run_dir, ignore_errors=True)  # a fresh run every time
    train_s = run_entry("train.py", f"experiment={experiment}", f"hydra.run.dir={run_dir}", "train.progress=false")
    last = read_rows(run_dir / "results" / "episodes.csv")[-1]
    run_entry("evaluate.py", f"run={run_dir}", "checkpoint=best", f"episodes={episodes}", "progress=false",
        f"hydra.run.dir={run_dir}/eval_random")
    rows = read_rows(run_dir / "results" / "evaluations.csv")
    returns = np.array([float(r["return"]) for r in rows])
    lengths = np.array([int(r["length"]) for r in rows])
    fails = int(sum(failed(r, n) for r, n in zip(returns, lengths)))
    row = {"problem": name, "mean": returns.mean(), "std": returns.std(), "min": returns.min(),
           "failures": fails, "episodes": len(returns), "train_steps": int(last["step"]),
           "train_episodes": int(last["episode"]), "train_s": train_s, "best_at": rows[0]["train_episode"],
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
    parser.add_argument("--only", default=",".join(PROBLEMS), help="comma-separated problems")
    parser.add_argument("--episodes", type=int, default=1000, help="greedy test episodes")
    args = parser.parse_args()
    # results of problems not re-run this time are kept from the last run (each row says its command)
    store = OUT / "toy_learning.json"
    saved = json.loads(store.read_text()) if store.exists() else {}
    for name in args.only.split(","):
        row = bench(name, args.episodes)
        row["command"] = f"python benchmarks/toy_learning.py --only {name} --episodes {args.episodes}"
        saved[name] = {k: (float(v) if isinstance(v, np.floating | np.integer) else v) for k, v in row.items()}
        OUT.mkdir(parents=True, exist_ok=True)
        store.write_text(json.dumps(saved, indent=1))
    rows = [saved[name] for name in PROBLEMS if name in saved]
    head = ("| problem | test mean | std | min | failures / episodes | down start | train env steps "
            "| train episodes | train wall s | best.pt at episode | target | report |")
    lines = [head, "|" + "---|" * 12]
    for r in rows:
        lines.append(f"| {r['problem']} | {r['mean']:.1f} | {r['std']:.1f} | {r['min']:.0f} | "
                     f"{r['failures']} / {r['episodes']} | {r['down']} | {r['train_steps']} | {r['train_episodes']} "
                     f"| {r['train_s']:.0f} | {r['best_at']} | {r['target']} | {r['report']} |")
    table = "\n".join(lines)
    print(table)
    OUT.mkdir(parents=True, exist_ok=True)
    commands = "\n".join(f"- {r['problem']}: `{r['command']}`" for r in rows)
    (OUT / "toy_learning.md").write_text(
        "# Toy problems: DQN, best settings, greedy test episodes of best.pt\n\n"
        f"`python benchmarks/toy_learning.py` runs all three; each row came from:\n{commands}\n\n"
        f"2-core CPU machine, torch {__import__('torch').__version__}, experiment files "
        "`conf/experiment/best_<problem>.yaml`.\n"
        "Failures: CartPole below 1500; Acrobot at the 1500-step limit; Pendulum a zero-reward episode "
        "(the straight-down start is deterministic, so one episode stands for all of them).\n\n"
        + table + "\n")


if __name__ == "__main__":
    main()
