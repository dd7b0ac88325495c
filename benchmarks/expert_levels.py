"""The scripted experts' levels: each map's expert through the learners' action spaces, 100 façade episodes.

    python benchmarks/expert_levels.py [--episodes 100] [--maps MoveToBeacon,CollectMineralShards,DefeatRoaches]

The experts play the DQfD agents' demonstrations and set the "beats our own expert" bars of the learning benchmark, so
their levels need the learning benchmark's protocol: ``--episodes`` façade episodes (pysc2 calls, as
``evaluate.py`` plays) on the test seeds 20000+, one expert action per agent step, the game's score summed.
The experts' table in benchmarks/results/minigame_learning/notes.md has one episode per seed 0-2
(DefeatRoaches: 46, 46, 36), too few on a map whose episodes range from 11 to 56.

Two action spaces per map: the 20 x 20 grid of the ``dqn_fast_*`` / ``dqfd_*`` agents and every
playable pixel (``screen``), with Move_screen, or Attack_screen on DefeatRoaches. The army moves as
one (the experts' and the hierarchy's mode; per-unit CollectMineralShards: ``cms_experts.py``).
DefeatRoaches has two more rows: ``KiteExpert`` (stutter-step) through the grid with its retreat and the
weapon-ready channel at step_mul 2, the demonstrator of ``experiment=ablations/dqfd_dr_kite``, firing at the soonest
kill (its default) and at the weakest roach (``target=weakest``).

Writes ``benchmarks/results/experts/expert_levels.md``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from _entry import facade_scores, write_table

from sc2hrl.agents.minigame_experts import FocusFireExpert, KiteExpert, MoveToBeaconExpert, NearestShardExpert
from sc2hrl.envs.action_spaces import GridActions, ScreenActions
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.view import see

OUT = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "experts"
EXPERTS = {"MoveToBeacon": (MoveToBeaconExpert, "Move_screen"),
           "CollectMineralShards": (NearestShardExpert, "Move_screen"),
           "DefeatRoaches": (FocusFireExpert, "Attack_screen")}
SPACES = {"grid 20 x 20": lambda function: GridActions(20, 20, function=function),
          "screen": lambda function: ScreenActions(function=function)}
# DefeatRoaches: the grid with action_space.snap_to_enemy (a click lands on the enemy pixel nearest to its cell's centre)
SNAP = {"grid 20 x 20 + snap_to_enemy": lambda function: GridActions(20, 20, function=function, snap=True)}
KITES = {"grid 20 x 20 + retreat, step_mul 2": "kill_time",  # DefeatRoaches' KiteExpert rows: its targets
         "grid 20 x 20 + retreat, step_mul 2, target=weakest": "weakest"}


def play(map_name: str, space: str, episodes: int, seed: int = 20000) -> np.ndarray:
    """The game score of each of ``episodes`` façade episodes of ``map_name``'s expert through ``space``."""
    expert_class, function = EXPERTS[map_name]
    if space in KITES:
        expert = KiteExpert(target=KITES[space])
        env = see(make_minigame(map_name, step_mul=2, use_feature_units=True,
                                action_space=GridActions(20, 20, function=function, retreat=True)), ["weapon"])
    else:
        expert = expert_class()
        env = make_minigame(map_name, action_space={**SPACES, **SNAP}[space](function))
    return np.array(facade_scores(env, expert, episodes, seed, desc=f"{map_name}, {space}"))


def spaces_of(map_name: str) -> list[str]:
    """The rows of one map: both spaces, and on DefeatRoaches the snapped grid and the kite rows."""
    return [*SPACES, *([*SNAP, *KITES] if map_name == "DefeatRoaches" else [])]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--maps", default=",".join(EXPERTS), help="comma-separated map names")
    parser.add_argument("--spaces", default="", help="only these rows' action spaces (;-separated; rows of "
                        "other spaces already in the results file are kept)")
    args = parser.parse_args()
    only = [x.strip() for x in args.spaces.split(";") if x.strip()]
    maps = [m.strip() for m in args.maps.split(",") if m.strip()]
    unknown = sorted(set(maps) - set(EXPERTS))
    if unknown:
        parser.error(f"--maps: unknown {unknown}, choose from {sorted(EXPERTS)}")
    rows = []
    for map_name in maps:
        for space in spaces_of(map_name):
            if only and space not in only:
                continue
            start = time.perf_counter()
            s = play(map_name, space, args.episodes)
            half = 1.96 * s.std(ddof=1) / np.sqrt(len(s)) if len(s) > 1 else float("nan")
            expert = KiteExpert if space in KITES else EXPERTS[map_name][0]
            rows.append(f"| {map_name} | {expert.__name__} | {space} | {s.mean():.2f} +- {s.std():.2f} "
                        f"| {s.mean() - half:.2f} - {s.mean() + half:.2f} | {s.min():.0f} | {s.max():.0f} "
                        f"| {time.perf_counter() - start:.0f} |")
            print(rows[-1], flush=True)
    write_table(OUT / "expert_levels.md", "The scripted experts' levels (façade, test seeds 20000+)",
                f"`python benchmarks/expert_levels.py --episodes {args.episodes} --maps {','.join(EXPERTS)}`: "
                f"{args.episodes} episodes per row, the army moved as one, the game's score. The interval is the "
                "mean's 95% (1.96 standard errors). `--maps` and `--spaces` rerun some rows; the others are kept.",
                ["map", "expert", "action space", "mean +- std", "95% interval of the mean", "min", "max", "wall s"],
                merged(OUT / "expert_levels.md", rows))


def merged(path: Path, rows: list[str]) -> list[str]:
    """``rows`` with the rows of ``path``'s table whose (map, expert, action space) they do not hold, in
    the order of the maps, then spaces, of this script."""
    def key(row: str) -> tuple[str, ...]:
        return tuple(cell.strip() for cell in row.strip("|").split("|")[:3])

    old = [line for line in path.read_text().splitlines() if line.startswith("| ")][1:] if path.exists() else []
    new = {key(r): r for r in rows}
    table = {**{key(r): r for r in old}, **new}
    order = [(m, (KiteExpert if s in KITES else EXPERTS[m][0]).__name__, s) for m in EXPERTS for s in spaces_of(m)]
    return [table[k] for k in order if k in table] + [r for k, r in table.items() if k not in order]


if __name__ == "__main__":
    main()
