"""Scores of pysc2's own agents on the embedded engine beside the published real-game numbers.

    python benchmarks/engine_fidelity.py [--episodes 100]

Runs pysc2's RandomAgent and the scripted agents through ``pysc2.env.run_loop.run_loop`` on
each of the seven SC2LE minigames and our complex domain (64x64 features, step_mul 8): pysc2's own
scripts where pysc2 has one, ours (``sc2hrl.agents.sc2le_scripts``, pysc2 agents too) for the other
four, and writes benchmarks/results/engine_fidelity/README.md. The engine's parameters come from game
data; nothing here is fitted to these scores (the one calibrated constant, the workers' hand-in
time, is fitted to a measured gathering rate: sc2hrl/engine/economy.py).

    python benchmarks/engine_fidelity.py --only FindAndDefeatZerglings,BuildMarines --episodes 20
"""

from __future__ import annotations  # noqa: I001 - sc2hrl (pysc2 workarounds) before pysc2

import argparse
import contextlib
import io
import json
import time
from pathlib import Path

import numpy as np

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from pysc2.agents import random_agent, scripted_agent
from pysc2.env import run_loop

from sc2hrl.agents import sc2le_scripts
from sc2hrl.engine import make_env
from sc2hrl.loops.pysc2_agent import EpisodeScores

OUT = Path(__file__).resolve().parent / "results" / "engine_fidelity" / "README.md"
# map -> published (random, DeepMind human, GrandMaster) means (SC2LE paper, FACTS sections 4 and 7)
PUBLISHED = {"MoveToBeacon": (1, 26, 28), "CollectMineralShards": (17, 133, 177),
             "FindAndDefeatZerglings": (4, 46, 61), "DefeatRoaches": (1, 41, 215),
             "DefeatZerglingsAndBanelings": (23, 729, 727), "CollectMineralsAndGas": (12, 6880, 7566),
             "BuildMarines": ("< 1", 138, 133), "ComplexDomain": (None, None, None)}
# what the scripts of the new maps should score in the real game (EXPECTED_WHY says how it was estimated)
EXPECTED = {"FindAndDefeatZerglingsScript": "20-35", "DefeatZerglingsAndBanelingsScript": "150-300",
            "CollectMineralsAndGasScript": "4500-5800", "BuildMarinesScript": "100-140"}
# How those levels were estimated, from the game data (sc2hrl/engine/units.py), while the scripts were written.
EXPECTED_WHY = [
    "FindAndDefeatZerglings (20-35): the army tours the 44 x 32 region at the marines' 2.25 units/s, about 150 "
    "units a round, so a round takes some 70 of the 180 game seconds; three marines kill a zergling (35 HP, 6 "
    "damage) in about 2 s, and a zergling pack that reaches them costs a marine (-1). Two rounds, most zerglings "
    "found, some marines lost.",
    "DefeatZerglingsAndBanelings (150-300): split marines lose one or two to each baneling instead of the "
    "clump; focus fire kills the four banelings (30 HP) before they arrive and the six zerglings after, +50 a "
    "wave; each wave adds 4 marines, so the waves go faster until the clock ends them: 3-6 waves in 120 s.",
    "CollectMineralsAndGas (4500-5800): 12 SCVs grow to about 22 (one every 12 s from 50 minerals) on 16 "
    "fields at ~42 minerals a worker-minute (the measured 672 a minute for 16 on 8 fields), plus two "
    "refineries at ~114 gas a minute each once built (~60 s in), over 420 s.",
    "BuildMarines (100-140): the first depot at 100 minerals, the Barracks after it (46 s to build), up to "
    "five Barracks each training a Marine per 18 s while the income of 16 SCVs (~670 a minute) pays for "
    "marines (50), depots (100 per 8 supply) and SCVs; the DeepMind human made 138, the GrandMaster 133.",
]
RUNS = [
    ("MoveToBeacon", random_agent.RandomAgent, False),
    ("MoveToBeacon", scripted_agent.MoveToBeacon, False),
    ("CollectMineralShards", random_agent.RandomAgent, False),
    ("CollectMineralShards", scripted_agent.CollectMineralShards, False),
    ("CollectMineralShards", scripted_agent.CollectMineralShardsFeatureUnits, True),
    ("FindAndDefeatZerglings", random_agent.RandomAgent, False),
    ("FindAndDefeatZerglings", sc2le_scripts.FindAndDefeatZerglingsScript, True),
    ("DefeatRoaches", random_agent.RandomAgent, False),
    ("DefeatRoaches", scripted_agent.DefeatRoaches, False),
    ("DefeatZerglingsAndBanelings", random_agent.RandomAgent, False),
    ("DefeatZerglingsAndBanelings", sc2le_scripts.DefeatZerglingsAndBanelingsScript, True),
    ("CollectMineralsAndGas", random_agent.RandomAgent, False),
    ("CollectMineralsAndGas", sc2le_scripts.CollectMineralsAndGasScript, True),
    ("BuildMarines", random_agent.RandomAgent, False),
    ("BuildMarines", sc2le_scripts.BuildMarinesScript, True),
    ("ComplexDomain", random_agent.RandomAgent, False),
    ("ComplexDomain", scripted_agent.DefeatRoaches, False),
]


def run(map_name, agent_cls, feature_units, episodes, seed=0):
    """Per-episode scores of ``agent_cls`` on ``map_name``."""
    np.random.seed(seed)  # pysc2's RandomAgent draws from numpy's global generator
    env = make_env(map_name, random_seed=seed, use_feature_units=feature_units)
    agent = EpisodeScores(agent_cls())
    with contextlib.redirect_stdout(io.StringIO()):  # run_loop prints its fps
        run_loop.run_loop([agent], env, max_episodes=episodes)
    return np.array(agent.scores)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--only", default="", help="maps, comma-separated (default: all)")
    args = ap.parse_args()
    only = set(filter(None, args.only.split(",")))
    store = OUT.with_name("rows.json")
    rows = json.loads(store.read_text()) if store.exists() else {}
    for map_name, cls, fu in RUNS:
        if only and map_name not in only:
            continue
        t = time.time()
        s = run(map_name, cls, fu, args.episodes)
        rows[f"{map_name}/{cls.__name__}"] = {
            "map": map_name, "agent": cls.__name__, "episodes": len(s), "mean": float(s.mean()), "std": float(s.std()),
            "min": float(s.min()), "max": float(s.max()), "seconds": round(time.time() - t),
            "date": time.strftime("%Y-%m-%d", time.gmtime()),
            "command": f"python benchmarks/engine_fidelity.py --only {map_name} --episodes {args.episodes}"}
        print(rows[f"{map_name}/{cls.__name__}"], flush=True)
        OUT.parent.mkdir(parents=True, exist_ok=True)
        store.write_text(json.dumps(rows, indent=1))
    lines = ["# Embedded engine fidelity: pysc2's agents vs published real-game scores", "",
             "- **Status**: current. **Command**: `python benchmarks/engine_fidelity.py --episodes 100` (each row: "
             "`--only <map>`). 64x64 features, step_mul 8, random_seed 0, a 2-core CPU machine.",
             "- Random: pysc2's RandomAgent; the scripts: pysc2's own (MoveToBeacon, CollectMineralShards, "
             "DefeatRoaches) or ours for the four maps pysc2 has none for (`sc2hrl/agents/sc2le_scripts.py`), "
             "with their expected real-game level, estimated from the game data (below).",
             "", "| Map | Agent | episodes | mean | std | min | max | expected | published random | "
             "published DM human | published GrandMaster | wall s |", "|" + "---|" * 12]
    for map_name, cls, _ in RUNS:
        r = rows.get(f"{map_name}/{cls.__name__}")
        if r is None:
            continue
        pub = ["-" if v is None else str(v) for v in PUBLISHED[map_name]]
        lines.append(f"| {map_name} | {cls.__name__} | {r['episodes']} | {r['mean']:.1f} | {r['std']:.1f} | "
                     f"{r['min']:.0f} | {r['max']:.0f} | {EXPECTED.get(cls.__name__, '')} | {' | '.join(pub)} | "
                     f"{r['seconds']} |")
    lines += ["", "Published: SC2LE paper (Vinyals et al. 2017), mean score per episode. The scripted agents were "
              "not in the paper: compare them with the human columns. ComplexDomain is our own map.", "",
              "Expected levels of our scripts, estimated from the game data while they were written:", "",
              *(f"- {why}" for why in EXPECTED_WHY), ""]
    OUT.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
