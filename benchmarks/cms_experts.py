"""CollectMineralShards' scripted experts through the 20 x 20 Move_screen grid, army as one or per unit.

    python benchmarks/cms_experts.py [--episodes 100]

The DQfD agents imitate the expert that plays their supervised episodes, so its level is about the ceiling
of what they learn (benchmarks/results/minigame_learning/notes.md). Three ways to play the same grid, each
on ``--episodes`` worlds of the batched engine core (test seeds 20000+, as the learning benchmark's tests)
and on 5 façade episodes (pysc2 calls, as ``evaluate.py`` plays):

- ``army``: NearestShardExpert moves both marines as one to the shard nearest to their centre
  (``experiment=ablations/dqfd_cms``'s demonstrations);
- ``per unit, nearest``: ``action_space.per_unit=true``, the marine in turn to the shard nearest to it;
- ``per unit, unclaimed``: the same with ``env.target=unclaimed_neutral``: the nearest shard that the
  other marine is not nearer to (task ``cms_dqn_fast_dqfd_units``).

Writes ``benchmarks/results/experts/cms_experts.md``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from _entry import facade_scores, write_table

from sc2hrl.agents.minigame_experts import NearestShardExpert
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.objectives import ObjectiveChannels
from sc2hrl.envs.view import see

OUT = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "experts"
WAYS = {"army": (False, "nearest_neutral"), "per unit, nearest": (True, "nearest_neutral"),
        "per unit, unclaimed": (True, "unclaimed_neutral")}
SCENE = ("army_xy", "target_xy", "action_space")


def parts(per_unit: bool):
    grid = GridActions(20, 20)
    grid.per_unit = per_unit  # each step commands the marine in turn (action_space.per_unit)
    return dict(action_space=grid, observation=ObjectiveChannels("shards", 20, 20))


def batched(per_unit: bool, target: str, episodes: int) -> np.ndarray:
    env = BatchedMinigameEnv("CollectMineralShards", episodes, target=target, seed=20000, info_scene=True,
                             **parts(per_unit))
    env = see(env, ["turn"] if per_unit else [])
    obs, infos = env.reset(seed=20000)
    expert, total, done = NearestShardExpert(), np.zeros(episodes), np.zeros(episodes, bool)
    while not done.all():
        actions = [expert(obs[w], {k: infos[k][w] for k in SCENE}) for w in range(episodes)]
        obs, _, terminated, truncated, infos = env.step(np.array(actions))
        total += np.where(done, 0.0, infos["score"])
        done |= terminated | truncated
    return total


def facade(per_unit: bool, target: str, episodes: int = 5) -> np.ndarray:
    env = make_minigame("CollectMineralShards", use_feature_units=per_unit, target=target, **parts(per_unit))
    env = see(env, ["turn"] if per_unit else [])
    return np.array(facade_scores(env, NearestShardExpert(), episodes))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=100)
    args = parser.parse_args()
    rows = []
    for way, (per_unit, target) in WAYS.items():
        start = time.perf_counter()
        b, f = batched(per_unit, target, args.episodes), facade(per_unit, target)
        rows.append(f"| {way} | {b.mean():.2f} +- {b.std():.2f} | {b.min():.0f} | {b.max():.0f} | "
                    f"{f.mean():.2f} ({', '.join(f'{x:.0f}' for x in f)}) | {time.perf_counter() - start:.0f} |")
        print(rows[-1], flush=True)
    write_table(OUT / "cms_experts.md", "CollectMineralShards: the scripted experts through the 20 x 20 grid",
                f"`python benchmarks/cms_experts.py --episodes {args.episodes}`: NearestShardExpert, batched core "
                f"({args.episodes} worlds, seeds 20000+) and 5 façade episodes (seeds 20000-20004). Published: "
                "random 17, human 133, FullyConv 103; pysc2's CollectMineralShardsFeatureUnits (a select and a move, "
                "two agent steps per command) 97.9 on this engine (`engine_fidelity/README.md`).",
                ["way", "batched mean +- std", "min", "max", "façade mean (episodes)", "wall s"], rows)


if __name__ == "__main__":
    main()
