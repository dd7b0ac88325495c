"""Which pysc2 functions a generic-agent run (``experiment=sc2le``) samples on its own map.

    python benchmarks/sc2le_functions.py [--tasks sc2le/m2b,sc2le/cms] [--seeds 0,1,2] [--steps 64]
    python benchmarks/sc2le_functions.py            # every generic-agent run directory there is

For each run directory of ``benchmarks/minigame_learning.py`` (``runs/minigame_learning/<task>_s<seed>``)
it loads best.pt (latest.pt where a run has none, as the tests do), plays ``--steps`` steps on the run's own batched env (64 worlds, reset seed 123),
sampling as in the tests, and counts the function of every call. Where a seed stays far below the others,
this says what its policy does instead. Writes
benchmarks/results/minigame_learning/sc2le_functions.md.
"""

from __future__ import annotations  # noqa: I001 - sc2hrl (pysc2 workarounds) before pysc2

import argparse
from collections import Counter
from pathlib import Path

import numpy as np
import torch

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from pysc2.lib import actions
from sc2hrl.config.run_config import load_run_config
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_vector_env

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "benchmarks" / "results" / "runs" / "minigame_learning"
OUT = ROOT / "benchmarks" / "results" / "minigame_learning" / "sc2le_functions.md"


def functions(run: Path, steps: int) -> Counter:
    _, cfg = load_run_config(run)
    env = build_vector_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"), acting_only=True)
    path = ckpt.resolve(run, "best", best_falls_back=True)  # as tested: latest.pt where a run has no best.pt
    ckpt.restore_into(agent, ckpt.load(path)["agent"], path)
    obs, _ = env.reset(seed=123)
    count: Counter = Counter()
    for _ in range(steps):
        calls = agent.act_batch(obs)
        count.update(int(f) for f in np.asarray(calls)[:, 0])
        obs, _, term, trunc, _ = env.step(calls)
        done = term | trunc
        if done.any():
            obs, _ = env.reset(options={"reset_mask": done})
    env.close()
    return count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", default="all", help="comma-separated; all: every sc2le task with a run")
    parser.add_argument("--seeds", default="all", help="comma-separated; all: every seed a task has a run of")
    parser.add_argument("--steps", type=int, default=64)
    args = parser.parse_args()
    lines = ["| task | seed | the functions it samples (share of calls, the six most frequent) |", "|---|---|---|"]
    present = sorted(RUNS.glob("sc2le__*_s*"))
    tasks = (list(dict.fromkeys(p.name.rsplit("_s", 1)[0].replace("__", "/") for p in present))
             if args.tasks == "all" else args.tasks.split(","))
    for task in tasks:
        seeds = (sorted(p.name.rsplit("_s", 1)[1] for p in present if p.name.startswith(task.replace("/", "__") + "_s"))
                 if args.seeds == "all" else args.seeds.split(","))
        for seed in seeds:
            run = RUNS / f"{task.replace('/', '__')}_s{seed}"
            if not run.is_dir():
                raise SystemExit(f"{run} is not a directory: run benchmarks/minigame_learning.py --only {task} "
                                 f"--seeds {seed} first")
            count = functions(run, args.steps)
            total = sum(count.values())
            lines.append(f"| {task} | {seed} | " + ", ".join(f"{actions.FUNCTIONS[f].name} {n / total:.2f}"
                                                             for f, n in count.most_common(6)) + " |")
            print(lines[-1], flush=True)
    OUT.write_text("# The functions the generic agent's runs sample\n\n"
                   f"`python benchmarks/sc2le_functions.py --tasks {args.tasks} --seeds {args.seeds} --steps {args.steps}`: "
                   f"best.pt of each run (latest.pt without one), {args.steps} steps on its own batched env (reset seed 123), sampled calls.\n\n"
                   + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
