"""Train on the embedded minigames with our best settings; 100 greedy test episodes each.

    python benchmarks/minigame_learning.py [--only mtb_grid,mtb_compass] [--episodes 100]
                                           [--train-episodes N]

Each task runs ``train.py experiment=<its best_* file>`` (``--train-episodes`` overrides its
budget), then ``evaluate.py checkpoint=best|latest episodes=100``, and writes mean, std and max
score, training env steps and wall time to ``benchmarks/results/minigame_learning.md`` beside
the report's and the published numbers (FACTS section 4). Rows of tasks not re-run are kept from
their last run (``minigame_learning.json``), each with the command that made it. Tasks without
best settings yet are listed as such, not run.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np
from _entry import read_rows, run_entry

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"

# task -> experiment file (None: no best settings yet), target, the report's result, published
TASKS = {
    "mtb_grid": ("best_grid_m2b", ">= 25", "~8 (84x64 grid)", "random 1, human 26, FullyConv 26"),
    "mtb_compass": ("best_compass_m2b", ">= 25", "~21-22 at best", "random 1, human 26, FullyConv 26"),
    "mtb_ppo": ("ppo_m2b", ">= 26", "~21-22 at best (compass DQN)", "random 1, human 26, FullyConv 26, Reaver 26.3"),
    "cms_grid": ("best_grid_cms", ">= 100", "~8 (20x20 grid)", "random 17, human 133, FullyConv 103"),
    "dr_grid": ("best_grid_dr", ">= 100", "~30 mean, max 250", "random 1, human 41, FullyConv 100"),
}


def bench(task: str, episodes: int, train_episodes: int | None) -> dict:
    experiment, target, report, published = TASKS[task]
    run_dir = OUT / "runs" / task
    shutil.rmtree(run_dir, ignore_errors=True)
    budget = [f"train.episodes={train_episodes}"] if train_episodes else []
    train_s = run_entry("train.py", f"experiment={experiment}", *budget, "train.progress=false", f"hydra.run.dir={run_dir}")
    last = read_rows(run_dir / "results" / "episodes.csv")[-1]
    which = "best" if (run_dir / "checkpoints" / "best.pt").exists() else "latest"
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={which}", f"episodes={episodes}", "seed=20000",
        "progress=false", f"hydra.run.dir={run_dir}/eval")
    scores = np.array([float(r["score"]) for r in read_rows(run_dir / "results" / "evaluations.csv")])
    return {"task": task, "experiment": experiment, "checkpoint": which, "mean": float(scores.mean()),
            "std": float(scores.std()), "max": float(scores.max()), "episodes": len(scores),
            "train_steps": int(last["step"]), "train_episodes": int(last["episode"]), "train_s": round(train_s),
            "target": target, "report": report, "published": published,
            "command": f"python benchmarks/minigame_learning.py --only {task} --episodes {episodes}"
                       + (f" --train-episodes {train_episodes}" if train_episodes else "")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=",".join(t for t, v in TASKS.items() if v[0]))
    parser.add_argument("--episodes", type=int, default=100, help="greedy test episodes")
    parser.add_argument("--train-episodes", type=int, default=None, help="override the experiment's budget")
    args = parser.parse_args()
    store = OUT / "minigame_learning.json"
    saved = json.loads(store.read_text()) if store.exists() else {}
    for task in filter(None, args.only.split(",")):  # --only "" rewrites the tables from the JSON
        if TASKS[task][0] is None:
            print(f"{task}: no best settings yet, skipped", file=sys.stderr)
            continue
        saved[task] = bench(task, args.episodes, args.train_episodes)
        OUT.mkdir(parents=True, exist_ok=True)
        store.write_text(json.dumps(saved, indent=1))
    lines = ["| task | experiment | test score (mean +- std) | max | test episodes | train env steps "
             "| train episodes | train wall s | target | report | published |", "|" + "---|" * 11]
    for task, (experiment, target, report, published) in TASKS.items():
        r = saved.get(task)
        if r is None:
            lines.append(f"| {task} | {experiment or '(none yet)'} | not run | | | | | | {target} | {report} | {published} |")
            continue
        lines.append(f"| {task} | {r['experiment']} ({r['checkpoint']}.pt) | {r['mean']:.2f} +- {r['std']:.2f} | "
                     f"{r['max']:.0f} | {r['episodes']} | {r['train_steps']} | {r['train_episodes']} | {r['train_s']} "
                     f"| {target} | {report} | {published} |")
    table = "\n".join(lines)
    print(table)
    commands = "\n".join(f"- {t}: `{r['command']}`" for t, r in saved.items())
    (OUT / "minigame_learning.md").write_text(
        "# Minigames on the embedded engine: best settings, greedy test episodes\n\n"
        f"Rows came from:\n{commands}\n\nScores are the game's own score (not the shaped reward); "
        "2-core CPU machine, test seeds 20000+.\n\n" + table + "\n")


if __name__ == "__main__":
    main()
