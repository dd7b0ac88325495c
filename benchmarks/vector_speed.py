"""Env steps/s of minigame façades stepped in this process (``env.vector=sync``) or one per subprocess
(``env.vector=async``, gymnasium's AsyncVectorEnv: what the real game needs, one game per process).

    python benchmarks/vector_speed.py [--envs 1,4,8] [--steps 400] [--env collect_mineral_shards]

Random actions of the compass agent's space, wall time (the subprocesses run beside this one), best of
2 runs each, both kinds in the same command. Writes benchmarks/results/vector_speed/README.md.
"""

from __future__ import annotations

import argparse
import datetime
import os
import time
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from sc2hrl.config.store import register_configs
from sc2hrl.wiring.envs import build_vector_env

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "vector_speed" / "README.md"


def rate(env_name: str, n: int, kind: str, steps: int) -> float:
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=["agent=compass", f"env={env_name}", f"env.num_envs={n}", f"env.vector={kind}"])
    env = build_vector_env(cfg)
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    best = 0.0
    for _ in range(2):
        t = time.perf_counter()
        for _ in range(steps):
            _, _, term, trunc, _ = env.step(rng.integers(0, env.single_action_space.n, n))
            done = term | trunc
            if done.any():
                env.reset(options={"reset_mask": done})
        best = max(best, steps * n / (time.perf_counter() - t))
    env.close()
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", default="1,4,8")
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--env", default="collect_mineral_shards")
    args = parser.parse_args()
    register_configs()
    lines = ["| envs | in this process (steps/s) | one subprocess each (steps/s) | ratio |", "|---|---|---|---|"]
    for n in (int(v) for v in args.envs.split(",")):
        sync, asyn = rate(args.env, n, "sync", args.steps), rate(args.env, n, "async", args.steps)
        lines.append(f"| {n} | {sync:.0f} | {asyn:.0f} | {asyn / sync:.2f}x |")
        print(lines[-1], flush=True)
    text = (f"# Façades in this process or in subprocesses\n\n`python benchmarks/vector_speed.py --envs {args.envs} "
            f"--steps {args.steps} --env {args.env}` on {os.cpu_count()} CPUs, {datetime.date.today().isoformat()}: "
            "env steps/s (wall time, best of 2), random compass actions, the embedded façade (a real game "
            "would be far slower per step, which is where subprocesses pay).\n\n" + "\n".join(lines) + "\n")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
