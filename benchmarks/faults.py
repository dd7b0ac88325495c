"""Fault injection, the long version of ``tests/faults/``: ``kill -9`` at random moments, then resume.

    python benchmarks/faults.py [--tries 20] [--seed 0] [--only train1,train4,sweep]

Scenarios (each a table row in ``benchmarks/results/faults/faults.md``):

- ``train1``: a CartPole run (1 env, ``train.save_replay=true``, a checkpoint every episode) killed
  ``--tries`` times at random moments (checkpoint writes included) and resumed after each kill;
  its rows must equal an uninterrupted run's.
- ``train4``: the same with ``env.num_envs=4`` (no replay in checkpoints: the other envs'
  unfinished episodes restart, so rows are checked for duplicates and gaps, not for equality).
- ``sweep``: an Optuna sweep (SQLite storage, heartbeats every second) killed mid-trial and run
  again; the study must end with its ``n_trials`` spent and the killed trials failed as stale
  (redone), none left RUNNING.

Counted after every kill: checkpoints that do not load; at the end: temporary files left,
duplicated and missing rows, rows unlike the uninterrupted run's. All must be 0.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _entry import ROOT, read_rows, run_entry

OUT = ROOT / "benchmarks" / "results" / "faults"
RUNS = OUT.parent / "runs" / "faults"
TRAIN = ["train.episodes=400", "agent.learning_starts=50", "agent.batch_size=16", "replay.capacity=20000",
         "train.model_save_period=1", "train.progress=false", "seed=7"]
COLUMNS = ("episode", "step", "return", "length", "epsilon", "loss", "mean_q", "score")


def start(args: list[str], env: dict | None = None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(ROOT / "train.py"), *args], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def kill_after(proc: subprocess.Popen, delay: float) -> bool:
    """kill -9 after ``delay`` s; True if the process was still running (the kill landed)."""
    deadline = time.time() + delay
    while time.time() < deadline and proc.poll() is None:
        time.sleep(0.01)
    alive = proc.poll() is None
    if alive:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=120)
    return alive


def loads(path: Path) -> bool:
    sys.path.insert(0, str(ROOT))
    from sc2hrl.runs import checkpoints as ckpt

    try:
        ckpt.load(path)
        return True
    except (ckpt.CheckpointError, FileNotFoundError):
        return False


def train_scenario(name: str, extra: list[str], tries: int, rng: np.random.Generator, exact: bool) -> dict:
    ref, run = RUNS / f"{name}_reference", RUNS / name
    for d in (ref, run):
        shutil.rmtree(d, ignore_errors=True)
    run_entry("train.py", *TRAIN, *extra, f"hydra.run.dir={ref}")
    kills = unloadable = resumes = 0
    for _ in range(tries):
        latest = run / "checkpoints" / "latest.pt"
        args = [f"resume={run}"] if latest.exists() else [f"hydra.run.dir={run}"]
        resumes += latest.exists()
        # the interpreter and the build take ~2 s; each life then trains up to 2 s more before its kill
        landed = kill_after(start([*TRAIN, *extra, *args]), float(rng.uniform(2.0, 4.0)))
        kills += landed
        if latest.exists() and not loads(latest):
            unloadable += 1
        if not landed:
            break  # the run finished before this kill
    if (run / "checkpoints" / "latest.pt").exists():
        run_entry("train.py", *TRAIN, *extra, f"resume={run}")
    else:
        run_entry("train.py", *TRAIN, *extra, f"hydra.run.dir={run}")
    got = [tuple(r[c] for c in COLUMNS) for r in read_rows(run / "results" / "episodes.csv")]
    want = [tuple(r[c] for c in COLUMNS) for r in read_rows(ref / "results" / "episodes.csv")]
    episodes = [int(r[0]) for r in got]
    n = int(TRAIN[0].split("=")[1])
    return {"scenario": name, "tries": tries, "kills": kills, "resumes": resumes, "unloadable": unloadable,
            "temp_files": len(list(run.rglob("*.tmp"))), "duplicated": len(episodes) - len(set(episodes)),
            "missing": len(set(range(1, n + 1)) - set(episodes)),
            "unlike_uninterrupted": (sum(a != b for a, b in zip(got, want)) + abs(len(got) - len(want)))
            if exact else "n/a (num_envs > 1)"}


def sweep_scenario(tries: int, rng: np.random.Generator) -> dict:
    import optuna

    sweep = RUNS / "sweep"
    shutil.rmtree(sweep, ignore_errors=True)
    cmd = ["-m", "+sweep=lr_eps_decay", f"hydra.sweep.dir={sweep}", "hydra.sweeper.n_trials=6",
           "hydra.sweeper.heartbeat_interval=1", "hydra.sweeper.plots=false", "train.episodes=150",
           "eval.every_episodes=20", "train.progress=false"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    kills = 0
    for _ in range(tries):
        kills += kill_after(start(cmd, env), float(rng.uniform(3.0, 8.0)))
        time.sleep(2.5)  # > 2 heartbeats: the killed trial is stale for the next process
    proc = start(cmd, env)
    proc.wait(timeout=1800)
    study = optuna.load_study(study_name="lr_eps_decay-cartpole-dqn", storage=f"sqlite:///{sweep / 'optuna.db'}")
    states = [t.state.name for t in study.trials]
    spent = sum(s == "COMPLETE" or s == "PRUNED" for s in states)
    stale = sum(s == "FAIL" and "fail_reason" not in t.user_attrs for s, t in zip(states, study.trials))
    return {"scenario": "sweep", "tries": tries, "kills": kills, "resumes": tries, "unloadable": 0,
            "temp_files": len(list(sweep.rglob("*.tmp"))), "duplicated": 0,
            "missing": 6 - spent + states.count("RUNNING"),
            "unlike_uninterrupted": f"{spent} spent, {stale} stale FAIL redone, {states.count('RUNNING')} RUNNING"}


def write(rows: list[dict], args) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "faults.json").write_text(json.dumps(rows, indent=1))
    lines = ["# Fault injection: kill -9 at random moments, then resume", "",
             f"`python benchmarks/faults.py --tries {args.tries} --seed {args.seed}` (2-core CPU machine). "
             "Every count but kills and resumes must be 0; `unlike uninterrupted` compares the rows of "
             "episodes.csv (all columns but wall time) with a run never killed.", "",
             "| scenario | tries | kills landed | resumes | unloadable checkpoints | temp files left | "
             "duplicated rows | missing rows | unlike uninterrupted |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scenario']} | {r['tries']} | {r['kills']} | {r['resumes']} | {r['unloadable']} | "
                     f"{r['temp_files']} | {r['duplicated']} | {r['missing']} | {r['unlike_uninterrupted']} |")
    text = "\n".join(lines) + "\n"
    (OUT / "faults.md").write_text(text)
    print(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tries", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--only", default="train1,train4,sweep")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    only = set(args.only.split(","))
    rows = []
    if "train1" in only:
        rows.append(train_scenario("train1", ["train.save_replay=true"], args.tries, rng, exact=True))
    if "train4" in only:
        rows.append(train_scenario("train4", ["env.num_envs=4"], args.tries, rng, exact=False))
    if "sweep" in only:
        rows.append(sweep_scenario(max(1, args.tries // 5), rng))
    write(rows, args)


if __name__ == "__main__":
    main()
