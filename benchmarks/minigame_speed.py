"""Training speed on the embedded minigames: 1 env vs 16 envs (façades or the batched core) vs 64.

    python benchmarks/minigame_speed.py --experiments ppo_m2b,ppo_cms,ppo_dr,ppo_complex \
        [--steps 16384] [--repeats 1] [--configs "1 env,16 envs batched,64 envs batched"] [--kernels numba,numpy]
    python benchmarks/minigame_speed.py --agent compass [--extra "..."]   (agent=<agent> env=move2beacon)

Each experiment (or ``agent=<agent> env=move2beacon`` with ``--extra`` overrides) trains for
``--steps`` env steps in every configuration (learning included: the agent updates on its own
schedule), runs alternated over ``--repeats`` rounds in one command; reports env steps per second
of training (from the run's own ``wall_time``) and the ratio to one env of the same experiment in
the same command. One env trains ``--steps / 4`` steps (its rate settles as fast). ``--kernels``
runs every configuration with each of the engine's game loops (``engine_kernel=``, the same
results either way) and adds the ratio of the first to the others. Writes
``benchmarks/results/<--out>`` (default ``minigame_speed.md``).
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
OUT = ROOT / "benchmarks" / "results" / "minigame_speed"
CONFIGS = {
    "1 env": ["env.num_envs=1", "env.batched=false"],
    "16 envs façades": ["env.num_envs=16", "env.batched=false"],
    "16 envs batched": ["env.num_envs=16", "env.batched=true"],
    "64 envs batched": ["env.num_envs=64", "env.batched=true"],
}


def steps_per_s(base: list[str], steps: int, extra: list[str], work: Path, i: int) -> float:
    run = work / f"run{i}"
    proc = subprocess.run([sys.executable, str(ROOT / "train.py"), *base, f"train.max_steps={steps}",
                           "train.episodes=1000000", "train.progress=false", "eval.every_episodes=0",
                           "train.model_save_period=1000000", *extra, f"hydra.run.dir={run}"],
                          cwd=ROOT, capture_output=True, text=True)
    if proc.returncode:
        sys.exit(f"train.py {' '.join(base + extra)} failed:\n{proc.stderr[-2000:]}")
    rows = list(csv.DictReader(open(run / "results" / "episodes.csv", newline="")))
    return int(rows[-1]["step"]) / float(rows[-1]["wall_time"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiments", default="", help="experiment files, comma-separated")
    parser.add_argument("--agent", default="compass", help="without --experiments: agent=<agent> env=move2beacon")
    parser.add_argument("--extra", default="", help="more train.py overrides, space-separated")
    parser.add_argument("--configs", default=",".join(CONFIGS), help=f"comma-separated, of {list(CONFIGS)}")
    parser.add_argument("--steps", type=int, default=9600)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--out", default="minigame_speed.md", help="results file under benchmarks/results")
    parser.add_argument("--kernels", default="", help="engine_kernel values to compare, comma-separated "
                                                      "(default: the config's own, auto)")
    args = parser.parse_args()
    kernels = [k for k in args.kernels.split(",") if k] or [""]
    configs = [c.strip() for c in args.configs.split(",") if c.strip()]
    unknown = [c for c in configs if c not in CONFIGS]
    if unknown:
        sys.exit(f"unknown configuration(s) {unknown}; choose from {list(CONFIGS)}")
    bases = {e: [f"experiment={e}"] for e in args.experiments.split(",") if e} or \
        {f"agent={args.agent}": [f"agent={args.agent}", "env=move2beacon"]}
    extra = args.extra.split()
    results: dict[tuple[str, str, str], list[float]] = {(b, c, k): [] for b in bases for c in configs
                                                         for k in kernels}
    with tempfile.TemporaryDirectory() as tmp:
        i = 0
        for _ in range(args.repeats):  # alternate configurations, so load drifts hit all alike
            for (b, c, k), values in results.items():
                steps = args.steps // 4 if c == "1 env" else args.steps
                kernel = [f"engine_kernel={k}"] if k else []
                values.append(steps_per_s(bases[b], steps, [*extra, *CONFIGS[c], *kernel], Path(tmp), i))
                print(f"{b} | {c}{' | ' + k if k else ''}: {values[-1]:.0f} env steps/s", file=sys.stderr)
                i += 1
    compare = len(kernels) > 1
    lines = ["| run | configuration |" + (" game loop |" if compare else "")
             + " env steps/s of training (mean +- std) | ratio to 1 env |"
             + (f" {kernels[0]} / this loop |" if compare else ""),
             "|---|---|" + ("---|" if compare else "") + "---|---|" + ("---|" if compare else "")]
    for (b, c, k), v in results.items():
        one = results.get((b, "1 env", k))
        ratio = f"{np.mean(v) / np.mean(one):.2f}x" if one else ""
        row = f"| {b} | {c} |" + (f" {k} |" if compare else "") + f" {np.mean(v):.0f} +- {np.std(v):.0f} | {ratio} |"
        if compare:
            row += f" {np.mean(results[(b, c, kernels[0])]) / np.mean(v):.2f}x |"
        lines.append(row)
    table = "\n".join(lines)
    print(table)
    OUT.mkdir(parents=True, exist_ok=True)
    command = " ".join(["python benchmarks/minigame_speed.py", *(["--experiments", args.experiments]
                        if args.experiments else ["--agent", args.agent]),
                        *([f'--extra "{args.extra}"'] if args.extra else []), f'--configs "{args.configs}"',
                        *([f"--kernels {args.kernels}"] if args.kernels else []),
                        f"--steps {args.steps} --repeats {args.repeats}", f"--out {args.out}"])
    (OUT / args.out).write_text(
        f"# Minigame training speed: 1 vs 16 vs 64 embedded envs\n\n`{command}`\n\nLearning included; 2-core "
        "CPU, runs alternated, ratios to one env of the same run in the same command.\n\n" + table + "\n")


if __name__ == "__main__":
    main()
