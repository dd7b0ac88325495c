"""Build zoo/: trained agents of the recommended presets and the hierarchy's final skills, from the presets.

    python benchmarks/zoo.py                       # every zoo entry (about 2 hours on 2 cores)
    python benchmarks/zoo.py --only cartpole,move2beacon
    python benchmarks/zoo.py --report              # rewrite zoo/README.md from the entries' results

Each entry is ``train.py experiment=<preset> seed=0`` into a scratch run directory, then 100 greedy test
episodes of its best.pt on held-out seeds (``evaluate.py seed=20000``: 20000-20099, which no training
choice looks at), then the run directory without what only training needs (its latest.pt with the
optimiser, periodic checkpoints, TensorBoard logs): ``.hydra/``, ``checkpoints/best.pt`` and
``results/``. ``zoo/student`` is ``distill.py`` of the three skills. ``zoo/README.md`` lists every
entry (score, env steps, wall time, the command) and ``tests/test_zoo.py`` checks each against it.

    python evaluate.py run=zoo/defeat_roaches episodes=5 gif=1    # watch one
    python train.py experiment=hdrln_array                         # the hierarchy on zoo/'s skills
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import torch
from _entry import read_rows, run_entry

ROOT = Path(__file__).resolve().parents[1]
ZOO = ROOT / "zoo"
SCRATCH = ROOT / "benchmarks" / "results" / "runs" / "zoo"
TEST_SEED, TEST_EPISODES = 20000, 100
# entry -> (preset, what its score is, the level it is checked against in tests/test_zoo.py)
ENTRIES = {
    "cartpole": ("cartpole", "return (1500: the limit)"),
    "acrobot": ("acrobot", "return (-1 per step)"),
    "pendulum": ("pendulum", "return (+1 per upright step)"),
    "cartpole_v1": ("cartpole_v1", "return (500: the limit)"),
    "move2beacon": ("move2beacon", "game score"),
    "collect_mineral_shards": ("collect_mineral_shards", "game score"),
    "defeat_roaches": ("defeat_roaches", "game score"),
    "skill_beacon": ("skill_beacon", "game score"),
    "skill_shards": ("skill_shards", "game score"),
    "skill_roaches": ("skill_roaches", "game score"),
}
SKILLS = ("skill_beacon", "skill_shards", "skill_roaches")
KEEP = (".hydra/config.yaml", "checkpoints/best.pt", "checkpoints/student.pt", "results")


def commit() -> str:
    out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return out.stdout.strip() or "unknown"


def slim_checkpoint(path: Path) -> None:
    """Keep what acting needs: the networks, counters and rng states; drop the optimiser's moments."""
    state = torch.load(path, map_location="cpu", weights_only=False)
    agent = state.get("agent", {})
    agent.pop("optimizer", None)  # PPO's
    if isinstance(agent.get("policy"), dict):
        agent["policy"].pop("optimizer", None)  # the DQN policy module's
    tmp = path.with_suffix(".tmp")
    torch.save(state, tmp)
    tmp.replace(path)


def keep(run: Path, dest: Path) -> None:
    """Copy the files of ``run`` that acting and reading need into ``dest`` (replaced)."""
    shutil.rmtree(dest, ignore_errors=True)
    for rel in KEEP:
        src = run / rel
        if src.is_dir():
            shutil.copytree(src, dest / rel, ignore=shutil.ignore_patterns("*.gif", "episode_*"))
        elif src.exists():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    if (dest / "checkpoints" / "best.pt").exists():
        slim_checkpoint(dest / "checkpoints" / "best.pt")


def test(run: Path, column: str, checkpoint: str = "best") -> np.ndarray:
    """The ``column`` (score, return) of 100 greedy test episodes of ``checkpoint`` on the held-out seeds."""
    run_entry("evaluate.py", f"run={run}", f"checkpoint={checkpoint}", f"episodes={TEST_EPISODES}",
              f"seed={TEST_SEED}", "progress=false", f"hydra.run.dir={run}/eval")
    return np.array([float(r[column]) for r in read_rows(run / "results" / "evaluations.csv")])


def build(name: str) -> dict:
    preset, unit = ENTRIES[name]
    run = SCRATCH / name
    shutil.rmtree(run, ignore_errors=True)
    wall = run_entry("train.py", f"experiment={preset}", "seed=0", "train.progress=false", f"hydra.run.dir={run}")
    which = "best" if (run / "checkpoints" / "best.pt").exists() else "latest"
    if which == "latest":  # the zoo keeps best.pt: the last checkpoint stands in for it
        shutil.copy2(run / "checkpoints" / "latest.pt", run / "checkpoints" / "best.pt")
    scores = test(run, "score" if unit == "game score" else "return")
    last = read_rows(run / "results" / "episodes.csv")[-1]
    keep(run, ZOO / name)
    return {"entry": name, "preset": preset, "unit": unit, "mean": float(scores.mean()), "std": float(scores.std()),
            "min": float(scores.min()), "episodes": len(scores), "env_steps": int(last["step"]), "wall_s": round(wall),
            "checkpoint": which, "commit": commit(), "command": f"python train.py experiment={preset} seed=0"}


def build_student() -> dict:
    run = SCRATCH / "student"
    shutil.rmtree(run, ignore_errors=True)
    skills = ",".join(f"zoo/{s}" for s in SKILLS)  # relative to the repository: the student's config says so
    wall = run_entry("distill.py", f"skills=[{skills}]", "seed=0", f"distill.test_episodes={TEST_EPISODES}",
                     "progress=false", f"hydra.run.dir={run}")
    heads = read_rows(run / "results" / "distill.csv")
    keep(run, ZOO / "student")
    ratios = [float(h["score_ratio"]) for h in heads if h.get("score_ratio") not in (None, "")]
    return {"entry": "student", "preset": "distill.py skills=[zoo/skill_beacon,zoo/skill_shards,zoo/skill_roaches]",
            "unit": "each head's score / its teacher's", "mean": float(np.mean(ratios)) if ratios else float("nan"),
            "min": float(min(ratios)) if ratios else float("nan"), "heads": heads, "wall_s": round(wall),
            "commit": commit(), "command": f"python distill.py skills=[{','.join('zoo/' + s for s in SKILLS)}] seed=0"}


def size(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


def report(rows: dict) -> str:
    lines = ["| entry | preset | score on seeds 20000-20099 (mean +- std, min) | of what | env steps | train wall s "
             "| size | command |", "|" + "---|" * 8]
    for name, r in rows.items():
        score = (f"{r['mean']:.2f} +- {r['std']:.2f}, {r['min']:.2f}" if "std" in r else
                 f"heads {r['mean']:.2f} of their teachers (worst {r['min']:.2f})")
        lines.append(f"| zoo/{name} | {r['preset']} | {score} | {r['unit']} | {r.get('env_steps', '')} | "
                     f"{r['wall_s']} | {size(ZOO / name) / 1e6:.2f} MB | `{r['command']}` |")
    total = size(ZOO) / 1e6
    return ("# zoo/: trained agents\n\n"
            "Each directory is a run directory (`.hydra/config.yaml`, `checkpoints/best.pt` without the optimiser, "
            "`results/`) of the preset, seed 0, built by `python benchmarks/zoo.py`; the score is 100 greedy "
            "test episodes of best.pt on seeds 20000-20099. Watch one: `python evaluate.py run=zoo/<entry> "
            "episodes=5 gif=1`; `python train.py experiment=hdrln_array` (and `hdrln_distilled`) use the skills "
            "and the student.\n\n" + "\n".join(lines) + f"\n\n{total:.1f} MB in all.\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=",".join([*ENTRIES, "student"]))
    parser.add_argument("--report", action="store_true", help="rewrite zoo/README.md from zoo/entries.json only")
    args = parser.parse_args()
    store = ZOO / "entries.json"
    rows = json.loads(store.read_text()) if store.exists() else {}
    if not args.report:
        for name in filter(None, args.only.split(",")):
            if name not in ENTRIES and name != "student":
                sys.exit(f"unknown zoo entry {name!r}; choose from {', '.join([*ENTRIES, 'student'])}")
            rows[name] = build_student() if name == "student" else build(name)
            ZOO.mkdir(exist_ok=True)
            store.write_text(json.dumps(rows, indent=1))
    order = [*ENTRIES, "student"]
    rows = {k: rows[k] for k in order if k in rows}
    (ZOO / "README.md").write_text(report(rows))
    print(report(rows))


if __name__ == "__main__":
    main()
