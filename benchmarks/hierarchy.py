"""Does hierarchy pay on the complex domain? Flat DQN vs HDRLN (DSN array, distilled network).

    python benchmarks/hierarchy.py [--seeds 0,1] [--max-steps 24000] [--episodes 50]
                                   [--only flat,array,distilled,scripted] [--retrain-skills]

1. Skills: ``train.py experiment=skill_beacon|skill_shards|skill_roaches`` on the minigames
   (kept in ``benchmarks/results/runs/hierarchy/`` and reused unless ``--retrain-skills``), each
   tested for ``--episodes`` greedy episodes on its own minigame.
2. ``distill.py`` distils the three skills into one student (its table: ``results/distill.md``).
3. ``train.py experiment=hdrln_<kind>`` for each kind and seed, all with the same env-step budget
   (``train.max_steps``); the last checkpoint of each run plays ``--episodes`` greedy test
   episodes on the complex domain (``evaluate.py``).

Writes ``benchmarks/results/hierarchy.md`` (tables), ``hierarchy.png`` (learning curves: game
score per training episode against env steps, mean over seeds) and ``hierarchy.json``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

import numpy as np
from _entry import read_rows, run_entry

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
RUNS = OUT / "runs" / "hierarchy"
SKILLS = ("skill_beacon", "skill_shards", "skill_roaches")
KINDS = {"flat": "flat DQN (4 compass attack-moves)", "array": "HDRLN, DSN array (moves + 3 trained skills)",
         "distilled": "HDRLN, distilled network (moves + 3 heads)",
         "scripted": "HDRLN, scripted skills (reference)"}


def test_score(run_dir: Path, episodes: int, checkpoint: str = "latest") -> tuple[float, float]:
    """Mean and std of the game score of greedy test episodes (seeds 20000+)."""
    run_entry("evaluate.py", f"run={run_dir}", f"checkpoint={checkpoint}", f"episodes={episodes}", "seed=20000",
        "progress=false", "num_envs=8", f"hydra.run.dir={run_dir}/eval")
    scores = np.array([float(r["score"]) for r in read_rows(run_dir / "results" / "evaluations.csv")])
    return float(scores.mean()), float(scores.std())


def skills(episodes: int, retrain: bool) -> dict:
    out = {}
    for name in SKILLS:
        run_dir = RUNS / name
        wall = None
        if retrain or not (run_dir / "checkpoints" / "latest.pt").exists():
            shutil.rmtree(run_dir, ignore_errors=True)
            wall = run_entry("train.py", f"experiment={name}", "train.progress=false", f"hydra.run.dir={run_dir}")
        which = "best" if (run_dir / "checkpoints" / "best.pt").exists() else "latest"
        mean, std = test_score(run_dir, episodes, which)
        last = read_rows(run_dir / "results" / "episodes.csv")[-1]
        out[name] = {"mean": mean, "std": std, "steps": int(last["step"]), "episodes": int(last["episode"]),
                     "wall_s": None if wall is None else round(wall), "checkpoint": which}
    return out


def distill(retrain: bool) -> str:
    student = RUNS / "student"
    if retrain or not (student / "checkpoints" / "student.pt").exists():
        shutil.rmtree(student, ignore_errors=True)
        runs = ",".join(str(RUNS / s) for s in SKILLS)
        run_entry("distill.py", f"skills=[{runs}]", "progress=false", f"hydra.run.dir={student}")
    return (student / "results" / "distill.md").read_text()


def growth(retrain: bool) -> str:
    """Distil beacon + shards, then add the roach skill with a frozen and with a free trunk;
    returns the Markdown of ``distill_growth.md`` (old heads before and after)."""
    base = RUNS / "student_2"
    if retrain or not (base / "checkpoints" / "student.pt").exists():
        shutil.rmtree(base, ignore_errors=True)
        run_entry("distill.py", f"skills=[{RUNS / SKILLS[0]},{RUNS / SKILLS[1]}]", "progress=false", f"hydra.run.dir={base}")
    parts = ["# Growing a distilled student by one skill\n",
             "`python benchmarks/hierarchy.py --growth`: `distill.py skills=[skill_beacon,skill_shards]`, then "
             "`distill.py student=<it> skills=[skill_roaches]` with `distill.freeze_trunk=true` and `false`. "
             "'before growing': the old heads measured in the same run before the new training, on the same "
             "held-out states and test seeds.\n"]
    for frozen in ("true", "false"):
        grown = RUNS / f"student_grown_frozen_{frozen}"
        shutil.rmtree(grown, ignore_errors=True)
        run_entry("distill.py", f"student={base}", f"skills=[{RUNS / SKILLS[2]}]", f"distill.freeze_trunk={frozen}",
            "progress=false", f"hydra.run.dir={grown}")
        table = (grown / "results" / "distill.md").read_text().lstrip("# ")
        parts.append(f"## freeze_trunk={frozen}\n{table}")
    return "\n".join(parts)


def hierarchy(kinds: list[str], seeds: list[int], max_steps: int, episodes: int) -> dict:
    out: dict[str, list] = {kind: [] for kind in kinds}
    for seed in seeds:  # kinds alternate within each seed, so machine load drifts hit all alike
        for kind in kinds:
            run_dir = RUNS / f"hdrln_{kind}_seed{seed}"
            shutil.rmtree(run_dir, ignore_errors=True)
            wall = run_entry("train.py", f"experiment=hdrln_{kind}", f"seed={seed}", f"train.max_steps={max_steps}",
                       "train.progress=false", f"hydra.run.dir={run_dir}")
            mean, std = test_score(run_dir, episodes)
            ep = read_rows(run_dir / "results" / "episodes.csv")
            out[kind].append({"seed": seed, "mean": mean, "std": std, "wall_s": round(wall),
                              "steps": [int(r["step"]) for r in ep], "scores": [float(r["score"]) for r in ep]})
    return out


def plot(results: dict, path: Path, max_steps: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = np.linspace(0, max_steps, 49)[1:]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for kind, runs in results.items():
        curves = []
        for r in runs:  # rolling mean of 10 episodes, on a common env-step grid
            s = np.asarray(r["scores"])
            smooth = np.convolve(s, np.ones(10) / 10, "valid") if len(s) >= 10 else s
            steps = np.asarray(r["steps"][len(s) - len(smooth):])
            curves.append(np.interp(grid, steps, smooth, left=np.nan))
        c = np.array(curves)
        mean = np.nanmean(c, axis=0)
        ax.plot(grid, mean, label=KINDS[kind])
        if len(runs) > 1:
            ax.fill_between(grid, np.nanmin(c, axis=0), np.nanmax(c, axis=0), alpha=0.2)
    ax.set_xlabel("env steps")
    ax.set_ylabel("game score per episode (rolling mean of 10)")
    ax.set_title("ComplexDomain: flat DQN vs HDRLN (mean over seeds; band: min-max)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="0,1")
    parser.add_argument("--max-steps", type=int, default=24000, help="env steps per complex-domain run")
    parser.add_argument("--episodes", type=int, default=50, help="greedy test episodes per run and per skill")
    parser.add_argument("--only", default="flat,array,distilled,scripted")
    parser.add_argument("--retrain-skills", action="store_true")
    parser.add_argument("--growth", action="store_true",
                        help="only the growth experiment (needs the skills): writes distill_growth.md")
    args = parser.parse_args()
    if args.growth:
        text = growth(args.retrain_skills)
        (OUT / "distill_growth.md").write_text(text)
        print(text)
        return
    seeds, kinds = [int(s) for s in args.seeds.split(",")], args.only.split(",")
    t0 = time.perf_counter()
    skill_results = skills(args.episodes, args.retrain_skills)
    distill_table = distill(args.retrain_skills) if "distilled" in kinds else ""
    results = hierarchy(kinds, seeds, args.max_steps, args.episodes)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "hierarchy.json").write_text(json.dumps({"skills": skill_results, "runs": results}, indent=1))
    plot(results, OUT / "hierarchy.png", args.max_steps)
    flat = np.mean([r["mean"] for r in results["flat"]]) if "flat" in results else float("nan")
    lines = [f"| agent | test score, mean over seeds | per seed (mean +- std of {args.episodes} episodes) "
             "| / flat | train wall s per run |", "|---|---|---|---|---|"]
    for kind, runs in results.items():
        m = float(np.mean([r["mean"] for r in runs]))
        per = ", ".join(f"{r['mean']:.1f} +- {r['std']:.1f}" for r in runs)
        ratio = f"{m / flat:.2f}" if flat and np.isfinite(flat) else ""
        lines.append(f"| {KINDS[kind]} | {m:.2f} | {per} | {ratio} | {np.mean([r['wall_s'] for r in runs]):.0f} |")
    skill_lines = ["| skill | minigame test score (mean +- std) | train env steps | train episodes | checkpoint |",
                   "|---|---|---|---|---|"]
    for name, r in skill_results.items():
        skill_lines.append(f"| {name} | {r['mean']:.2f} +- {r['std']:.2f} | {r['steps']} | {r['episodes']} | "
                           f"{r['checkpoint']} |")
    command = (f"python benchmarks/hierarchy.py --seeds {args.seeds} --max-steps {args.max_steps} "
               f"--episodes {args.episodes} --only {args.only}")
    text = (f"# Hierarchy on the complex domain (embedded engine, 2-core CPU)\n\n`{command}` "
            f"({(time.perf_counter() - t0) / 60:.0f} min in all). Every complex-domain run: {args.max_steps} env "
            f"steps, seeds {args.seeds}; test: the last checkpoint, {args.episodes} greedy episodes, seeds 20000+. "
            "Scores are the game's own (beacon +1, shard +1, roach +10, marine lost -1; at most 27 per cycle).\n\n"
            + "\n".join(lines) + "\n\n![learning curves](hierarchy.png)\n\n## The skills (on their own minigames)\n\n"
            + "\n".join(skill_lines) + "\n\n## The distilled student\n\n" + distill_table.lstrip("# "))
    (OUT / "hierarchy.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
