"""Training speed on the embedded minigames: 1 env vs 16 envs (façades or the batched core) vs 64.

    python benchmarks/minigame_speed.py [--steps 9600] [--repeats 2] [--agent compass]
    python benchmarks/minigame_speed.py --agent ppo --extra "action_space=grid20 network.kind=fully_conv \
        network.grid=[20,20] env.observation.height=20 env.observation.width=20" --out minigame_speed_ppo.md

Each configuration trains ``python train.py agent=<agent> env=move2beacon`` for ``--steps`` env
steps (learning included: updates every ``agent.train_frequency`` env steps as configured), runs
alternated over ``--repeats`` rounds in one command; reports env steps per second of training
(from the run's own ``wall_time``) and the ratio to one env in the same command. Writes
``benchmarks/results/minigame_speed.md``.
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
CONFIGS = {
    "1 env": ["env.num_envs=1"],
    "16 envs, façades (SyncVectorEnv)": ["env.num_envs=16"],
    "16 envs, batched core": ["env.num_envs=16", "env.batched=true"],
    "64 envs, batched core": ["env.num_envs=64", "env.batched=true"],
}


def steps_per_s(agent: str, steps: int, extra: list[str], work: Path, i: int) -> float:
    run = work / f"run{i}"
    subprocess.run([sys.executable, str(ROOT / "train.py"), f"agent={agent}", "env=move2beacon",
                    f"train.max_steps={steps}", "train.episodes=100000", "train.progress=false",
                    "eval.every_episodes=0", "train.model_save_period=100000", *extra, f"hydra.run.dir={run}"],
                   cwd=ROOT, check=True, capture_output=True)
    rows = list(csv.DictReader(open(run / "results" / "episodes.csv", newline="")))
    return int(rows[-1]["step"]) / float(rows[-1]["wall_time"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=9600)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--agent", default="compass")
    parser.add_argument("--extra", default="", help="more train.py overrides, space-separated")
    parser.add_argument("--out", default="minigame_speed.md", help="results file under benchmarks/results")
    args = parser.parse_args()
    extra_overrides = args.extra.split()
    results: dict[str, list[float]] = {name: [] for name in CONFIGS}
    with tempfile.TemporaryDirectory() as tmp:
        i = 0
        for _ in range(args.repeats):  # alternate configurations, so load drifts hit all alike
            for name, extra in CONFIGS.items():
                results[name].append(steps_per_s(args.agent, args.steps, [*extra_overrides, *extra], Path(tmp), i))
                i += 1
    base = np.mean(results["1 env"])
    lines = ["| configuration | env steps/s of training (mean +- std) | ratio to 1 env |", "|---|---|---|"]
    for name, v in results.items():
        lines.append(f"| {name} | {np.mean(v):.0f} +- {np.std(v):.0f} | {np.mean(v) / base:.2f}x |")
    table = "\n".join(lines)
    print(table)
    OUT.mkdir(parents=True, exist_ok=True)
    extra = f' --extra "{args.extra}"' if args.extra else ""
    (OUT / args.out).write_text(
        f"# Minigame training speed: 1 vs 16 vs 64 embedded envs\n\n`python benchmarks/minigame_speed.py --steps "
        f"{args.steps} --repeats {args.repeats} --agent {args.agent}{extra}` (agent={args.agent}, MoveToBeacon, "
        "learning included; 2-core CPU, runs alternated, ratios from the same command).\n\n" + table + "\n")


if __name__ == "__main__":
    main()
