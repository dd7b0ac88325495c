"""Run every report_* experiment at the report's settings and set its result beside the report's.

    python benchmarks/report_reproduction.py [--only report_cartpole,...] [--minutes 30]
                                             [--episodes 100] [--fault-episodes 50] [--recount]
                                             [--toy-student]

For each ``conf/experiment/report_*.yaml`` (the report's appendix Tables 1-5, cited per file) it
trains ``train.py experiment=<name> seed=0`` for the report's budget or ``--minutes`` of wall time,
whichever ends first (a SIGTERM then stops the run the way Ctrl-C does: checkpoint saved; the table
says which fraction of the report's episodes ran), tests the best checkpoint (the last one where no test ran within the budget) in ``--episodes``
greedy episodes (the report: 1000; ``--episodes 1000`` reproduces that where time allows) with test
seeds kept apart from training, and counts the report's "fault states" (army stuck at an edge,
standing still, oscillating; :mod:`sc2hrl.loops.fault_states`) in ``--fault-episodes`` test
episodes of the minigame runs. Beside each: the report's figure (FACTS section 1) and ours at our
best settings (the rows of ``toy_learning.json`` and ``minigame_learning.json``, mean over seeds).
Writes ``benchmarks/results/report_reproduction/report_reproduction.md`` (+ ``.json``) and per run the progression
plot (test returns during training) and the histogram of test returns the report drew, under
``benchmarks/results/report_reproduction/``. Rows of runs not re-run are kept from their last run.
``--recount`` trains nothing: it counts the fault states of the kept run directories again (with
the greedy policy's action concentration, :mod:`sc2hrl.loops.fault_states`) into their rows.
``--toy-student`` distils the three kept toy-problem runs (CartPole, Acrobot, Pendulum: one
normalised 3-action space) into one MLP student with the report's primitive-action head, each head
tested on its own problem, into ``benchmarks/results/report_reproduction/report_toy_student.md``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _entry import ROOT, read_rows, run_entry
from omegaconf import OmegaConf

from sc2hrl.loops.fault_states import count_fault_states
from sc2hrl.runs.results import plot_histogram, plot_progression

OUT = ROOT / "benchmarks" / "results" / "report_reproduction"
FIGURES = OUT
REPORT_RUNS = OUT.parent / "runs" / "report"  # the run directories, kept for --recount and --toy-student
# experiment -> (the report's result, where our best settings' rows are: file, task prefixes)
RUNS = {
    "report_cartpole": ("1500 in all 1000 test runs after ~1500 episodes", "toy_learning/toy_learning", ("cartpole/",)),
    "report_acrobot": ("about -70; 10 outliers, 2 failures in 1000", "toy_learning/toy_learning", ("acrobot/",)),
    "report_pendulum": ("mostly swung up; zero-reward outliers from the down start", "toy_learning/toy_learning", ("pendulum5/",)),
    "report_compass_m2b": ("~21-22 beacons at best", "minigame_learning/rows", ("move2beacon/", "m2b/compass/", "m2b/ppo/")),
    "report_grid_m2b": ("~8 beacons on average", "minigame_learning/rows", ("move2beacon/", "m2b/grid/", "m2b/ppo/")),
    "report_grid_cms": ("~8 shards per episode, below random (17)", "minigame_learning/rows", ("collect_mineral_shards/", "cms/grid/", "cms/ppo/")),
    "report_grid_dr": ("~30 per episode on average, max 250", "minigame_learning/rows", ("defeat_roaches/", "dr/grid/", "dr/ppo/")),
}


def train_with_budget(name: str, run_dir: Path, minutes: float) -> float:
    """train.py for the report's budget or ``minutes``, whichever ends first; wall seconds."""
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), f"experiment={name}", "seed=0",
                             "train.progress=false", f"hydra.run.dir={run_dir}"], cwd=ROOT)
    try:
        proc.wait(timeout=minutes * 60)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGTERM)  # stops after the step, saves its checkpoint, exits 0
        proc.wait()
    if proc.returncode not in (0, -signal.SIGTERM):
        sys.exit(f"train.py experiment={name} failed with exit code {proc.returncode}")
    return time.perf_counter() - t0


def best_settings(source: str, prefixes: tuple[str, ...]) -> str:
    """Our best settings' figure: the task with the highest mean over its seeds, as 'mean (task, n seeds)'."""
    path = OUT.parent / f"{source}.json"  # another series' rows
    if not path.exists():
        return "not run"
    rows = json.loads(path.read_text())
    best = None
    for prefix in prefixes:
        means = [r["mean"] for k, r in rows.items() if (k if "/" in k else f"{k}/s0").startswith(prefix)]
        if means and (best is None or np.mean(means) > best[0]):
            best = (float(np.mean(means)), prefix.rstrip("/"), len(means), min(means))
    if best is None:
        return "not run"
    return f"{best[0]:.2f} ({best[1]}, {best[2]} seed{'s' if best[2] > 1 else ''}, worst {best[3]:.2f})"


def bench(name: str, minutes: float, episodes: int, fault_episodes: int) -> dict:
    report, source, prefixes = RUNS[name]
    run_dir = REPORT_RUNS / name
    shutil.rmtree(run_dir, ignore_errors=True)
    wall = train_with_budget(name, run_dir, minutes)
    cfg = OmegaConf.load(run_dir / ".hydra" / "config.yaml")
    trained = read_rows(run_dir / "results" / "episodes.csv")
    done = int(trained[-1]["episode"]) if trained else 0
    which = "best" if (run_dir / "checkpoints" / "best.pt").exists() else "latest"  # best: a test ran in budget
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={which}", f"episodes={episodes}", "seed=20000",
              "progress=false", f"hydra.run.dir={run_dir}/eval")
    tests = read_rows(run_dir / "results" / "evaluations.csv")
    scores = np.array([float(r["score"]) for r in tests])
    FIGURES.mkdir(parents=True, exist_ok=True)
    plot_histogram(scores, FIGURES / f"{name}_histogram.png", f"{name}: {len(scores)} greedy test episodes")
    progress = read_rows(run_dir / "results" / "train_evaluations.csv") \
        if (run_dir / "results" / "train_evaluations.csv").exists() else []
    if progress:
        plot_progression([int(r["episode"]) for r in progress], [float(r["mean_score"]) for r in progress],
                         [float(r["std_return"]) for r in progress], FIGURES / f"{name}_progression.png",
                         f"{name}: {cfg.eval.episodes} test episodes every {cfg.eval.every_episodes}")
    faults = count_fault_states(run_dir, fault_episodes, which) if "map_name" in cfg.env and fault_episodes else None
    return {"name": name, "report": report, "mean": float(scores.mean()), "std": float(scores.std()),
            "max": float(scores.max()), "min": float(scores.min()), "test_episodes": len(scores), "checkpoint": which,
            "episodes_done": done, "episodes_report": int(cfg.train.episodes),
            "env_steps": int(trained[-1]["step"]) if trained else 0, "wall_s": round(wall),
            "best_settings": best_settings(source, prefixes), "faults": faults,
            "command": f"python benchmarks/report_reproduction.py --only {name} --minutes {minutes:g} "
                       f"--episodes {episodes} --fault-episodes {fault_episodes}"}


TOY = ("report_cartpole", "report_acrobot", "report_pendulum")


def toy_student(episodes: int) -> None:
    """The kept toy runs distilled into one MLP student (zero-padded inputs, one head per problem)
    with the primitive-action head; the distillation table with a header naming the command."""
    runs = [REPORT_RUNS / name for name in TOY]
    missing = [str(r) for r in runs if not (r / "checkpoints").is_dir()]
    if missing:
        sys.exit(f"train the toy runs first (python benchmarks/report_reproduction.py --only {','.join(TOY)}): "
                 f"missing {missing}")
    student = REPORT_RUNS / "toy_student"
    shutil.rmtree(student, ignore_errors=True)
    wall = run_entry("distill.py", f"skills=[{','.join(map(str, runs))}]", "network.kind=mlp",
                     "distill.primitive_head=true", f"distill.test_episodes={episodes}", "progress=false",
                     f"hydra.run.dir={student}")
    table = (student / "results" / "distill.md").read_text()
    (OUT / "report_toy_student.md").write_text(
        "# The report's toy problems distilled into one student\n\n"
        f"`python benchmarks/report_reproduction.py --toy-student --episodes {episodes}` ({wall / 60:.1f} min): "
        "`distill.py` of the kept `report_cartpole`, `report_acrobot` and `report_pendulum` runs (their best "
        "checkpoints, else the latest) into one MLP student (`network.kind=mlp`; shorter observations "
        "zero-padded) with one head per problem and the primitive-action head (`distill.primitive_head=true`), "
        "every head tested on its own problem. Acrobot's returns are negative (-1 per step): there a "
        "student / teacher ratio above 1 means worse.\n\n" + table.split("\n", 1)[1].lstrip())
    print(table)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=",".join(RUNS), help="comma-separated report_* experiments")
    parser.add_argument("--minutes", type=float, default=30.0, help="wall-time budget of each training run")
    parser.add_argument("--episodes", type=int, default=100, help="greedy test episodes of the best checkpoint")
    parser.add_argument("--fault-episodes", type=int, default=50, help="test episodes scanned for fault states")
    parser.add_argument("--recount", action="store_true", help="only count the kept runs' fault states again")
    parser.add_argument("--toy-student", action="store_true",
                        help="only distil the kept toy runs into one student (report_toy_student.md)")
    args = parser.parse_args()
    if args.toy_student:
        toy_student(args.episodes)
        return
    store = OUT / "report_reproduction.json"
    saved = json.loads(store.read_text()) if store.exists() else {}
    for name in filter(None, args.only.split(",")):
        if name not in RUNS:
            sys.exit(f"unknown run {name!r}; choose from {', '.join(RUNS)}")
        if args.recount:
            if name not in saved or saved[name]["faults"] is None:
                continue  # never run, or a toy problem (no army on screen)
            saved[name]["faults"] = count_fault_states(REPORT_RUNS / name, args.fault_episodes,
                                                       saved[name]["checkpoint"])
            saved[name]["recount"] = (f"python benchmarks/report_reproduction.py --only {name} --recount "
                                      f"--fault-episodes {args.fault_episodes}")
        else:
            saved[name] = bench(name, args.minutes, args.episodes, args.fault_episodes)
        store.write_text(json.dumps(saved, indent=1))
    lines = ["| run | the report | ours, report's settings (mean +- std) | min / max | test episodes | budget run "
             "(episodes, fraction of the report's) | env steps | wall s | fault states (edge / stuck / oscillation "
             "/ any, of N) | ours, best settings |", "|" + "---|" * 10]
    for name in RUNS:
        r = saved.get(name)
        if r is None:
            lines.append(f"| {name} | {RUNS[name][0]} | not run | | | | | | | |")
            continue
        f = r["faults"]
        faults = "" if f is None else f"{f['edge']} / {f['stuck']} / {f['oscillation']} / {f['any']}, of {f['episodes']}"
        if f is not None and "top_action_share" in f:
            faults += f"; top action {f['top_action_share']:.0%} of steps, {f['distinct_actions']:.1f} actions used"
        lines.append(f"| {name} | {r['report']} | {r['mean']:.2f} +- {r['std']:.2f} | {r['min']:.0f} / {r['max']:.0f} "
                     f"| {r['test_episodes']} | {r['episodes_done']} of {r['episodes_report']} "
                     f"({r['episodes_done'] / r['episodes_report']:.1%}) | {r['env_steps']} | {r['wall_s']} | {faults} "
                     f"| {r['best_settings']} |")
    table = "\n".join(lines)
    print(table)
    commands = "\n".join(f"- {k}: `{r['command']}`" + (f", fault states: `{r['recount']}`" if "recount" in r else "")
                         for k, r in saved.items())
    (OUT / "report_reproduction.md").write_text(
        "# The 2019 report's runs at its settings, beside its figures\n\n"
        f"Rows came from:\n{commands}\n\nScores are the game's own score (toy problems: the return); 2-core CPU "
        "machine; one training seed (0); test seeds 20000+. Plots: `report_reproduction/<run>_progression.png` "
        "(test returns during training) and `_histogram.png` (the best checkpoint's test returns).\n\n"
        + table + "\n")


if __name__ == "__main__":
    main()
