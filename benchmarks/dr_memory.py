"""What the kiting expert needs to see: hit points as the observation shows them, and its last target.

    python benchmarks/dr_memory.py [--episodes 100] [--levels 0,16,4] [--targets kill_time,weakest]

``KiteExpert`` (the demonstrator of ``experiment=ablations/dqfd_dr_kite``) reads every roach's exact hit points.
A network sees them as the observation's HP channel does, ``round(ratio * hp_levels)`` (4 levels in the
preset), and has no memory of which roach it clicked last, unless a channel shows it
(``env.channels: target``). This script plays KiteExpert's rule through the same retreat grid
(20 x 20 Attack_screen cells, the no-op, the retreat; step_mul 2) on the batched engine core, test worlds
20000+, with the hit points it compares quantised to ``--levels`` (0: exact) and the ties among the
lowest broken in one of three ways:

- ``first``: the lowest unit slot (numpy's argmin; what the exact rule does when the roaches are unhurt);
- ``random``: a uniformly drawn roach among the tied ones, every step;
- ``last target``: the tied roach nearest to where the roach it clicked last stands (its memory).

The retreat's timing is KiteExpert's own in every row. Writes ``benchmarks/results/defeat_roaches/dr_memory.md``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sc2hrl.agents.minigame_experts import KiteExpert
from sc2hrl.engine.units import ENEMY, SELF
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.channels import weapon as wc
from sc2hrl.envs.observations import ScreenGeometry
from sc2hrl.envs.view import see

OUT = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "defeat_roaches"
ROACH_HP = 145.0
TIES = ("first", "random", "last target")
TARGETS = ("kill_time", "weakest")


def click(units: np.ndarray, expert: KiteExpert, levels: int, ties: str, last, rng) -> np.ndarray:
    """The pixel of the roach KiteExpert's rule attacks, seeing hit points in ``levels`` levels."""
    own = units[units[:, wc.ALLIANCE] == SELF]
    enemy = units[units[:, wc.ALLIANCE] == ENEMY]
    hp = enemy[:, wc.HEALTH]
    if levels:
        hp = np.rint(hp / ROACH_HP * levels)
    if expert.target == "kill_time":
        per_unit = 64 / 24  # pixels per world unit at screen 64
        d = np.linalg.norm(enemy[:, None, [wc.X, wc.Y]] - own[None, :, [wc.X, wc.Y]], axis=2) / per_unit
        hp = hp / np.maximum((d <= expert.near).sum(axis=1), 0.5)
    tied = np.flatnonzero(np.isclose(hp, hp.min()))
    if ties == "random":
        k = rng.choice(tied)
    elif ties == "last target" and last is not None:
        k = tied[np.argmin(np.linalg.norm(enemy[tied][:, [wc.X, wc.Y]] - last, axis=1))]
    else:
        k = tied[0]
    return enemy[k, [wc.X, wc.Y]]


def play(episodes: int, target: str, levels: int, ties: str, seed: int = 20000) -> np.ndarray:
    """The scores of ``episodes`` worlds, one episode each."""
    grid = GridActions(20, 20, "Attack_screen", noop=True, retreat=True).bind(ScreenGeometry(64))
    env = see(BatchedMinigameEnv("DefeatRoaches", episodes, seed=seed, step_mul=2, action_space=grid), ["weapon"])
    expert, rng = KiteExpert(target=target), np.random.default_rng(seed)
    _, info = env.reset(seed=seed)
    last = [None] * episodes
    scores, done = np.zeros(episodes), np.zeros(episodes, bool)
    while not done.all():
        acts = []
        for w, u in enumerate(info["units"]):
            retreat, attack = expert.choices({"action_space": grid, "units": u, "army_xy": None})
            fight = (u[:, wc.ALLIANCE] == ENEMY).any() and (u[:, wc.ALLIANCE] == SELF).any()
            if retreat is None and fight:
                last[w] = click(u, expert, levels, ties, last[w], rng)
                attack = int(grid.action_for(None, (last[w][0] + 0.5, last[w][1] + 0.5)))
            acts.append(retreat if retreat is not None else attack)
        _, _, terminated, truncated, info = env.step(np.array(acts))
        scores += np.where(done, 0.0, info["score"])
        done |= terminated | truncated
    return scores


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--levels", default="0,16,4", help="hit point levels to try, 0: exact")
    parser.add_argument("--targets", default=",".join(TARGETS), help="KiteExpert targets to try")
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error("--episodes must be >= 1")
    levels = [int(v) for v in args.levels.split(",")]
    targets = args.targets.split(",")
    if not set(targets) <= set(TARGETS):
        parser.error(f"--targets: choose among {list(TARGETS)}")
    lines = ["| target | hit points seen | " + " | ".join(f"ties: {t}" for t in TIES) + " |",
             "|---|---|" + "---|" * len(TIES)]
    for target in targets:
        for level in levels:
            cells = []
            for ties in TIES:
                s = play(args.episodes, target, level, ties)
                cells.append(f"{s.mean():.2f} +- {s.std():.1f}")
            lines.append(f"| {target} | {'exact' if not level else f'{level} levels'} | " + " | ".join(cells) + " |")
            print(lines[-1], flush=True)
    text = ("# DefeatRoaches: KiteExpert seeing hit points as the observation does, with and without memory\n\n"
            f"`python benchmarks/dr_memory.py --episodes {args.episodes} --levels {args.levels} --targets "
            f"{args.targets}`: KiteExpert's "
            "rule through the retreat grid (20 x 20 Attack_screen cells, no-op, retreat; step_mul 2) on "
            f"{args.episodes} batched-core worlds, test seeds 20000+, with the hit points it compares quantised "
            "as the observation's HP channel does (`round(ratio * levels)`) and the ties among the lowest broken "
            "by unit slot, at random every step, or towards the roach it clicked last (see the script's "
            "docstring). Mean +- std of the game score.\n\n" + "\n".join(lines) + "\n")
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "dr_memory.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
