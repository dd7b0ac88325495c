"""Why the DQN grid agents fail on DefeatRoaches: fixed targeting rules through the same action space.

    python benchmarks/dr_targeting.py [--episodes 100] [--grid 20] [--step-mul 8]

Each rule clicks one cell of the ``--grid`` x ``--grid`` Attack_screen grid per agent step
(``--step-mul`` game loops, 8 by default), the action space of ``best_grid_dr`` / ``dqn_fast_dr``, on the batched engine core
(test seeds 20000+). A click on a cell holding a roach focuses the squad's fire on it until it
dies or the next click; a click on an empty cell is an attack-move, on which each marine fires
at the roach nearest to it. The rules read the true unit positions and hit points:

- ``weakest``: the roach with the fewest hit points (the scripted ``FocusFireExpert``'s goal);
- ``first``: the roach in the lowest unit slot (one fixed roach until it dies);
- ``nearest``: the roach nearest to the squad's centre;
- ``random roach``: a uniformly drawn living roach, drawn again every step;
- ``centroid``: the cell under the roaches' centre (mostly an attack-move);
- ``random cell``: a uniformly drawn cell (the epsilon = 1 agent).

Writes ``benchmarks/results/dr_targeting.md``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sc2hrl.engine import camera, units
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv

OUT = Path(__file__).resolve().parents[1] / "benchmarks" / "results"
RULES = ("weakest", "first", "nearest", "random roach", "centroid", "random cell")


def choose(rule: str, world, w: int, actions: GridActions, rng: np.random.Generator) -> int:
    """The cell ``rule`` clicks in world ``w``."""
    enemy = world.alive[w] & (world.alliance[w] == units.ENEMY)
    if rule == "random cell":
        return int(rng.integers(actions.n))
    if not enemy.any():
        return actions.n // 2
    ex, ey = camera.world_to_screen(world.pos[w, enemy, 0], world.pos[w, enemy, 1], actions.geometry.size)
    own = world.alive[w] & (world.alliance[w] == units.SELF)
    if rule == "centroid":
        return actions.action_for(None, (ex.mean(), ey.mean()))
    if rule == "weakest":
        k = int(np.argmin(world.hp[w, enemy]))
    elif rule == "first":
        k = 0
    elif rule == "nearest" and own.any():
        ax, ay = camera.world_to_screen(world.pos[w, own, 0].mean(), world.pos[w, own, 1].mean(),
                                        actions.geometry.size)
        k = int(np.argmin((ex - ax) ** 2 + (ey - ay) ** 2))
    else:  # random roach (or nearest without a squad)
        k = int(rng.integers(len(ex)))
    return actions.action_for(None, (ex[k], ey[k]))


def play(rule: str, episodes: int, grid: int, step_mul: int = 8, seed: int = 20000) -> np.ndarray:
    """Game scores of ``episodes`` episodes of ``rule`` (all worlds stepped together)."""
    env = BatchedMinigameEnv("DefeatRoaches", episodes, seed=seed, step_mul=step_mul,
                             action_space=GridActions(grid, grid, function="Attack_screen"))
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    scores, done = np.zeros(episodes), np.zeros(episodes, bool)
    while not done.all():
        acts = np.array([choose(rule, env.world, w, env.actions, rng) for w in range(episodes)])
        _, _, terminated, truncated, info = env.step(acts)
        scores += np.where(done, 0.0, info["score"])
        done |= terminated | truncated
    return scores


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--grid", type=int, default=20)
    parser.add_argument("--step-mul", default="8", help="game loops per agent step; a list runs each")
    args = parser.parse_args()
    muls = [int(m) for m in args.step_mul.split(",")]
    lines = ["| rule | " + " | ".join(f"step_mul {m}: mean +- std (min, max)" for m in muls) + " |",
             "|---|" + "---|" * len(muls)]
    for rule in RULES:
        cells = []
        for m in muls:
            s = play(rule, args.episodes, args.grid, m)
            cells.append(f"{s.mean():.2f} +- {s.std():.1f} ({s.min():.0f}, {s.max():.0f})")
        lines.append(f"| {rule} | " + " | ".join(cells) + " |")
        print(lines[-1], flush=True)
    text = ("# DefeatRoaches: fixed targeting rules through the Attack_screen grid\n\n"
            f"`python benchmarks/dr_targeting.py --episodes {args.episodes} --grid {args.grid} "
            f"--step-mul {args.step_mul}`: "
            f"{args.episodes} episodes per rule on the batched engine core, test seeds {20000}+, one click of a "
            f"{args.grid} x {args.grid} Attack_screen grid per agent step (the DQN grid agents' action space); "
            "the rules read the true unit positions and hit points (see the script's docstring).\n\n"
            + "\n".join(lines) + "\n")
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "dr_targeting.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
