"""The README's "what works" table, generated from the results files so that it cannot go stale.

    python benchmarks/what_works.py            # rewrite the table between the README's markers
    python benchmarks/what_works.py --check    # exit 1 if the README's table differs (tests run this)

One row per recommended preset: the command, its test score over training seeds (mean over seeds and
the worst seed, each seed's score the mean of its held-out test episodes), the seeds, the env steps and
the wall time of one training run on the 2-core CPU machine, and the published level. The numbers are
read from the series' rows (``benchmarks/results/<series>/*.json``); a preset without rows says so.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import _stats
import numpy as np
from minigame_learning import MAPS, SC2LE, TASKS

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "README.md"
BEGIN, END = "<!-- what-works:begin (python benchmarks/what_works.py) -->", "<!-- what-works:end -->"

# task -> (command, series rows file, key prefix in it, published level)
TOY = {
    "CartPole (report's toy)": ("python train.py experiment=cartpole", "cartpole/", "report: 1500 in all 1000"),
    "Acrobot (report's toy)": ("python train.py experiment=acrobot", "acrobot/", "report: about -70"),
    "Pendulum, 5 torques (report's toy)": ("python train.py experiment=pendulum", "pendulum5/",
                                           "report: mostly swung up"),
    "CartPole-v1, PPO": ("python train.py experiment=cartpole_v1", "cartpole_v1_ppo/", "CleanRL: 488.8 (training)"),
}
MINIGAMES = {  # task -> (command, key prefix, key of minigame_learning.MAPS: its published levels)
    "MoveToBeacon": ("python train.py experiment=move2beacon", "move2beacon/", "m2b"),
    "CollectMineralShards": ("python train.py experiment=collect_mineral_shards", "collect_mineral_shards/", "cms"),
    "DefeatRoaches": ("python train.py experiment=defeat_roaches", "defeat_roaches/", "dr"),
}
# the generic agent's variants (minigame_learning.SC2LE_VARIANTS) that get a row on a map once 3 seeds ran
# there: prefix -> what the row's task adds to the map's name
SC2LE_ROWS = {"sc2le_1m": "1M env steps", "sc2le_val": "validated every 75k env steps"}
HIERARCHY_SERIES = "hierarchy/hierarchy_units.json"  # the skills of zoo/ and of the hdrln_* presets
HIERARCHY = {  # kind in the series -> (task, command)
    "flat": ("ComplexDomain, flat DQN", "python train.py experiment=hdrln_flat"),
    "flat_grid": ("ComplexDomain, flat DQN on the skills' grid", "python train.py experiment=hdrln_flat_grid"),
    "flat_ppo": ("ComplexDomain, flat PPO on the skills' grid", "python train.py experiment=hdrln_flat_ppo"),
    "flat_sc2le": ("ComplexDomain, the generic agent", "python train.py experiment=sc2le env=complex_domain train.max_steps=200000"),
    "array": ("ComplexDomain, HDRLN (DSN array)", "python train.py experiment=hdrln_array"),
    "distilled": ("ComplexDomain, HDRLN (distilled)", "python train.py experiment=hdrln_distilled"),
}


def _load(rel: str) -> dict:
    path = RESULTS / rel
    return json.loads(path.read_text()) if path.exists() else {}


def _minutes(seconds: list[float]) -> str:
    m = float(np.mean(seconds)) / 60
    return f"{m:.0f} min" if m >= 1.5 else f"{m * 60:.0f} s"


def _steps(steps: list[int]) -> str:
    s = float(np.mean(steps))
    return f"{s / 1e6:.1f}M" if s >= 999_500 else f"{s / 1e3:.0f}k"  # (999,936 steps: 1.0M)


IQM_SEEDS = 4  # from this many seeds a row also gives the IQM with its 95% bootstrap interval


def _score(scores: list[float]) -> str:
    """Mean over seeds (worst seed); from ``IQM_SEEDS`` seeds on, the IQM with its interval too
    (Agarwal et al. 2021, ``_stats``)."""
    text = f"{np.mean(scores):.2f} (worst {min(scores):.2f})"
    if len(scores) >= IQM_SEEDS:
        point, low, high = _stats.interval(scores, _stats.iqm)
        text += f"; IQM {point:.2f} [{low:.2f}, {high:.2f}]"
    return text


def _row(task, command, scores, steps, seconds, published) -> str:
    if not scores:
        return f"| {task} | `{command}` | not run | | | | {published} |"
    return (f"| {task} | `{command}` | {_score(scores)} | {len(scores)} | "
            f"{_steps(steps)} | {_minutes(seconds)} | {published} |")


def table() -> str:
    lines = [f"| task | command | test score: mean over seeds (worst seed; from {IQM_SEEDS} seeds the IQM [95% CI]) | seeds | env steps | train time, 2 CPU cores "
             "| published |", "|---|---|---|---|---|---|---|"]
    toy = _load("toy_learning/toy_learning.json")
    for task, (command, prefix, published) in TOY.items():
        rows = [r for k, r in toy.items() if k.startswith(prefix)]
        lines.append(_row(task, command, [r["mean"] for r in rows], [r["train_steps"] for r in rows],
                          [r["train_s"] for r in rows], published))
    mini = _load("minigame_learning/rows.json")
    for task, (command, prefix, map_key) in MINIGAMES.items():
        rows = [r for k, r in mini.items() if k.startswith(prefix)]
        published = MAPS[map_key].published
        lines.append(_row(task, command, [r["mean"] for r in rows], [r["train_steps"] for r in rows],
                          [r["train_s"] for r in rows], published))
    # the generic agent on the seven SC2LE maps (sampled tests), then its longer variants where 3 seeds ran
    for prefix, label in {"sc2le": "", **SC2LE_ROWS}.items():
        for key in SC2LE:
            rows = [r for k, r in mini.items() if k.startswith(f"{prefix}/{key}/")]
            if prefix != "sc2le" and len(rows) < 3:
                continue
            level = MAPS[key]
            published = f"FullyConv {level.fullyconv}" + (f", Reaver {level.reaver}" if level.reaver is not None else "")
            # the budget the rows ran with (minigame_learning.py --max-steps), so that the command reproduces them
            budgets = {m.group(1) for r in rows if (m := re.search(r"--max-steps (\d+)", r["command"]))}
            budget = [f"train.max_steps={budgets.pop()}"] if len(budgets) == 1 else []
            command = " ".join(["python train.py", *TASKS[f"{prefix}/{key}"].command(), *budget])
            lines.append(_row(f"{level.name}, generic agent" + (f", {label}" if label else ""), command,
                              [r["mean"] for r in rows], [r["train_steps"] for r in rows], [r["train_s"] for r in rows],
                              published))
    series = _load(HIERARCHY_SERIES)
    for kind, (task, command) in HIERARCHY.items():
        runs = [s["runs"][kind] for s in series.values() if kind in s.get("runs", {})]
        if not runs:  # an arm the series has not run yet
            continue
        steps = [max(r["steps"]) if isinstance(r.get("steps"), list) else r.get("steps", 0) for r in runs]
        lines.append(_row(task, command, [r["mean"] for r in runs], steps, [r["wall_s"] for r in runs],
                          "(our domain)" if kind.startswith("flat") else "(our domain; skills trained apart)"))
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="fail if the README's table is not the generated one")
    args = parser.parse_args()
    text = README.read_text()
    if BEGIN not in text or END not in text:
        sys.exit(f"README.md has no {BEGIN} ... {END} markers")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    new = f"{head}{BEGIN}\n{table()}\n{END}{tail}"
    if args.check:
        if new != text:
            sys.exit("README.md's what-works table is stale: run python benchmarks/what_works.py")
        return
    README.write_text(new)
    print(table())


if __name__ == "__main__":
    main()
