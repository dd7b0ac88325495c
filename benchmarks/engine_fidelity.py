"""Scores of pysc2's own agents on the embedded engine beside the published real-game numbers.

    python benchmarks/engine_fidelity.py [--episodes 100]

Runs pysc2's RandomAgent and the scripted agents through ``pysc2.env.run_loop.run_loop`` on
each map (64x64 features, step_mul 8) and writes benchmarks/results/engine_fidelity.md. The
engine's parameters come from game data; nothing here is fitted to these scores.
"""

from __future__ import annotations  # noqa: I001 - sc2hrl (pysc2 workarounds) before pysc2

import argparse
import contextlib
import io
import time
from pathlib import Path

import numpy as np

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from pysc2.agents import base_agent, random_agent, scripted_agent
from pysc2.env import run_loop

from sc2hrl.engine import make_env

OUT = Path(__file__).resolve().parent / "results" / "engine_fidelity.md"
# map -> published (random, DeepMind human, GrandMaster) means (SC2LE paper, FACTS section 4)
PUBLISHED = {"MoveToBeacon": (1, 26, 28), "CollectMineralShards": (17, 133, 177),
             "DefeatRoaches": (1, 41, 215), "ComplexDomain": (None, None, None)}
RUNS = [
    ("MoveToBeacon", random_agent.RandomAgent, False),
    ("MoveToBeacon", scripted_agent.MoveToBeacon, False),
    ("CollectMineralShards", random_agent.RandomAgent, False),
    ("CollectMineralShards", scripted_agent.CollectMineralShards, False),
    ("CollectMineralShards", scripted_agent.CollectMineralShardsFeatureUnits, True),
    ("DefeatRoaches", random_agent.RandomAgent, False),
    ("DefeatRoaches", scripted_agent.DefeatRoaches, False),
    ("ComplexDomain", random_agent.RandomAgent, False),
    ("ComplexDomain", scripted_agent.DefeatRoaches, False),
]


class EpisodeScores(base_agent.BaseAgent):
    """Wraps an agent and records each episode's total reward."""

    def __init__(self, inner):
        super().__init__()
        self.inner, self.scores = inner, []

    def setup(self, obs_spec, action_spec):
        super().setup(obs_spec, action_spec)
        self.inner.setup(obs_spec, action_spec)

    def reset(self):
        super().reset()
        self.inner.reset()
        self.scores.append(0.0)

    def step(self, obs):
        self.scores[-1] += obs.reward
        return self.inner.step(obs)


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
    args = ap.parse_args()
    lines = ["# Embedded engine fidelity: pysc2's agents vs published real-game scores", "",
             f"`python benchmarks/engine_fidelity.py --episodes {args.episodes}`; "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; 64x64 features, step_mul 8, "
             "random_seed 0.", "",
             "| Map | Agent | episodes | mean | std | min | max | published random | "
             "published DM human | published GrandMaster |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for map_name, cls, fu in RUNS:
        t = time.time()
        s = run(map_name, cls, fu, args.episodes)
        pub = ["-" if v is None else str(v) for v in PUBLISHED[map_name]]
        row = (f"| {map_name} | {cls.__name__} | {len(s)} | {s.mean():.1f} | {s.std():.1f} | "
               f"{s.min():.0f} | {s.max():.0f} | {' | '.join(pub)} |")
        lines.append(row)
        print(row, f"({time.time() - t:.0f}s)", flush=True)
    lines += ["", "Published: SC2LE paper (Vinyals et al. 2017), mean score per episode. The "
              "scripted agents are pysc2's; the paper did not report them, so they are compared "
              "with the human columns. ComplexDomain is our own map (no published numbers).", ""]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
